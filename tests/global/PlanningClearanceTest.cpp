// The planning clearance rule: bounds with margin 0, net and obstacles with the clearance.
#include "global/PlanningClearance.h"

#include "tests/global/GlobalTestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace auvplan::global
{
namespace
{
using ::testing::HasSubstr;

TEST(PlanningClearanceTest, TheCentreMayTouchTheBoundsButKeepsTheClearanceFromObstacles)
{
    const PlanningClearance rule(test::sphereWorld(), 0.5, 0.2);
    EXPECT_TRUE(rule.stateIsFree({2, 2, 0})); // on the surface z = 0, like case4's start
    EXPECT_EQ(rule.pointProblem({2, 2, 0}, "start"), "");
    EXPECT_FALSE(rule.stateIsFree({2, 2, -0.01}));
    // 2.6 m from the sphere centre: 0.1 m beyond the vehicle radius, less than 0.2.
    EXPECT_FALSE(rule.stateIsFree({12.6, 10, 5}));
    EXPECT_TRUE(rule.stateIsFree({12.75, 10, 5}));
    EXPECT_NEAR(rule.stateClearance({12.75, 10, 5}), 0.05, 1e-12);
}

TEST(PlanningClearanceTest, PointProblemsSayWhatIsHit)
{
    const PlanningClearance rule(test::sphereWorld(), 0.5, 0.2);
    EXPECT_THAT(rule.pointProblem({2, 2, -1}, "start"),
                HasSubstr("start [2.000, 2.000, -1.000] is outside the workspace bounds"));
    EXPECT_THAT(rule.pointProblem({10, 10, 5}, "goal"), HasSubstr("goal [10.000, 10.000, 5.000] is in collision"));
    EXPECT_THAT(rule.pointProblem({10, 10, 5}, "goal"), HasSubstr("static obstacle 0"));
    EXPECT_THAT(rule.pointProblem({12.6, 10, 5}, "start"), HasSubstr("less than the required clearance 0.200 m"));

    const PlanningClearance inCage(test::cageWorld(), 0.5, 0.2);
    EXPECT_THAT(inCage.pointProblem({8.6, 0, 2}, "goal"), HasSubstr("net wall"));
    EXPECT_THAT(inCage.pointProblem({0, 0, 8.6}, "goal"), HasSubstr("net bottom"));
    EXPECT_EQ(inCage.pointProblem({8.2, 0, 2}, "goal"), "");
}

TEST(PlanningClearanceTest, SegmentsUseTheWorldsExactCheckWithTheClearanceAddedToTheRadius)
{
    const auto world = test::sphereWorld();
    const PlanningClearance rule(world, 0.5, 0.2);
    for (const double y : {12.6, 12.69, 12.71, 12.8, 13.0})
    {
        const Vec3 a{2, y, 5};
        const Vec3 b{18, y, 5};
        EXPECT_EQ(rule.segmentIsFree(a, b), world->segmentIsFree(a, b, 0.7, 0.0)) << y;
    }
    EXPECT_FALSE(rule.segmentIsFree({2, 12.69, 5}, {18, 12.69, 5}));
    EXPECT_TRUE(rule.segmentIsFree({2, 12.71, 5}, {18, 12.71, 5}));
    EXPECT_TRUE(rule.segmentIsFree({2, 2, 0}, {18, 2, 0})); // along the surface
}

TEST(PlanningClearanceTest, NeedsAWorld)
{
    EXPECT_THROW(PlanningClearance(nullptr, 0.5, 0.2), std::invalid_argument);
}

} // namespace
} // namespace auvplan::global
