// Initial Path Update (Algorithm 1, thesis Figure 1).
#include "local/InitialPathUpdate.h"

#include <gtest/gtest.h>

namespace auvplan::local
{
TEST(InitialPathUpdate, StraightPathWithStepsOfAtMostK)
{
    // eq. (9): ||goal - x0|| = 10, |k| = 1 -> n = 11 states; eq. (10): k = 1 m along x.
    const Path p = initialPathUpdate(Vec3(0, 0, 1), Vec3(10, 0, 1), 1.0);
    ASSERT_EQ(p.size(), 11u);
    for (std::size_t i = 0; i < p.size(); ++i)
        EXPECT_TRUE(p[i].isApprox(Vec3(static_cast<double>(i), 0, 1), 1e-12));
    // A distance that is not a multiple of |k|: the steps shrink to fit, never exceed |k|.
    const Path q = initialPathUpdate(Vec3(0, 0, 0), Vec3(3.5, 0, 0), 1.0);
    ASSERT_EQ(q.size(), 5u);
    for (std::size_t i = 0; i + 1 < q.size(); ++i)
        EXPECT_NEAR((q[i + 1] - q[i]).norm(), 0.875, 1e-12);
    EXPECT_EQ(q.back(), Vec3(3.5, 0, 0));
}

TEST(InitialPathUpdate, RecomputedFromTheVehicleAsItMoves)
{
    // Figure 1: as the vehicle moves off the first initial path, the next initial path
    // starts at its new state and still ends at the goal.
    const Vec3 goal(20, 0, 2);
    const Path first = initialPathUpdate(Vec3(0, 0, 2), goal, 1.0);
    const Vec3 moved(2, 1.5, 2.5); // pushed sideways by an obstacle
    const Path second = initialPathUpdate(moved, goal, 1.0);
    EXPECT_EQ(second.front(), moved);
    EXPECT_EQ(second.back(), goal);
    EXPECT_EQ(first.size(), 21u);
    EXPECT_EQ(second.size(), static_cast<std::size_t>(std::ceil((goal - moved).norm())) + 1);
}

TEST(InitialPathUpdate, AtTheGoalIsASingleState)
{
    EXPECT_EQ(initialPathUpdate(Vec3(1, 1, 1), Vec3(1, 1, 1), 1.0).size(), 1u);
}

TEST(InitialPathUpdate, AlongAReferenceFollowsItsCorners)
{
    // An L-shaped global path; the vehicle a little beside it.
    const Polyline reference(Path{Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 10, 0)});
    double progress = 0.0;
    const Path p = referencePathUpdate(Vec3(3, 0.4, 0), reference, progress, 1.0);
    EXPECT_NEAR(progress, 3.0, 1e-9);
    EXPECT_EQ(p.front(), Vec3(3, 0.4, 0));
    EXPECT_TRUE(p.back().isApprox(Vec3(10, 10, 0)));
    for (std::size_t i = 0; i + 1 < p.size(); ++i)
        EXPECT_LE((p[i + 1] - p[i]).norm(), 1.0 + 1e-9);
    // It passes near the corner rather than cutting straight to the goal.
    double nearest = 1e9;
    for (const Vec3 &s : p)
        nearest = std::min(nearest, (s - Vec3(10, 0, 0)).norm());
    EXPECT_LT(nearest, 1.0);
    // Progress only moves forward (within a step) as the vehicle advances.
    referencePathUpdate(Vec3(9.5, 2, 0), reference, progress, 1.0);
    EXPECT_GT(progress, 10.0);
    const double before = progress;
    referencePathUpdate(Vec3(3, 0, 0), reference, progress, 1.0);
    EXPECT_GE(progress, before - 1.0);
}
} // namespace auvplan::local
