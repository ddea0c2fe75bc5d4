// Path Resolution (Algorithm 2, thesis Figure 2).
#include "local/PathResolution.h"

#include <gtest/gtest.h>

namespace auvplan::local
{
TEST(PathResolution, MoreStatesWhenTheOptimalPathBends)
{
    // Figure 2: the optimal path went around an obstacle and is longer than the straight
    // 3 m horizon; at |k| = 1 the next horizon gets a state more.
    const Path previous{Vec3(0, 0, 0), Vec3(1, 0.9, 0), Vec3(2, 0.9, 0), Vec3(3, 0, 0)};
    const double lf = pathLength(previous); // eq. (11)
    ASSERT_GT(lf, 3.5);
    EXPECT_EQ(resolutionIntervals(previous, 1.0), 4); // eq. (12), rounded up
    const Path p = pathResolution(Vec3(0, 0, 0), Vec3(3, 0, 0), previous, 1.0);
    ASSERT_EQ(p.size(), 5u);
    for (std::size_t i = 0; i + 1 < p.size(); ++i)
        EXPECT_NEAR((p[i + 1] - p[i]).norm(), 0.75, 1e-12); // eq. (13): k = (x_N - x_0) / n
}

TEST(PathResolution, StraightPreviousPathKeepsTheCount)
{
    const Path previous{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
    EXPECT_EQ(resolutionIntervals(previous, 1.0), 2);
    EXPECT_EQ(resolutionIntervals(Path{Vec3(0, 0, 0)}, 1.0), 1);
}

TEST(PathResolution, WarmStartStatesFollowThePreviousSolution)
{
    const Path route{Vec3(0, 0, 0), Vec3(2, 2, 0), Vec3(4, 0, 0)};
    const Path p = resolveAlong(route, 4);
    ASSERT_EQ(p.size(), 5u);
    EXPECT_TRUE(p[2].isApprox(Vec3(2, 2, 0)));
    EXPECT_NEAR((p[1] - p[0]).norm(), (p[2] - p[1]).norm(), 1e-12);
}
} // namespace auvplan::local
