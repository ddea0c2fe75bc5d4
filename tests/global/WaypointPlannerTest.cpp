// The "waypoints" planner: the given route, checked segment by segment, resampled.
#include "global/WaypointPlanner.h"

#include "global/PlannerRegistry.h"
#include "planners/Planners.h"
#include "tests/global/GlobalTestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace auvplan::global
{
namespace
{
using ::testing::HasSubstr;

class WaypointPlannerTest : public ::testing::Test
{
protected:
    WaypointPlanner planner{test::sphereWorld()};
    PlanRequest request = []
    {
        PlanRequest r;
        r.start = {2, 2, 5};
        r.goal = {18, 18, 5};
        r.viaPoints = {{2, 18, 5}, {10, 18, 2.5}};
        r.step = 1.0;
        return r;
    }();
};

TEST_F(WaypointPlannerTest, AFreeRouteIsReturnedResampledWithEveryGivenPoint)
{
    const PlanResult result = planner.plan(request);
    test::expectFlyable(*planner.world(), request, result, "route");
    std::size_t next = 0;
    for (const Vec3 &p : result.waypoints)
    {
        if (next < request.viaPoints.size() && p == request.viaPoints[next])
            ++next;
    }
    EXPECT_EQ(next, request.viaPoints.size()) << "the via points, in order";
    EXPECT_EQ(planner.name(), "waypoints");
    EXPECT_EQ(result.planner, "waypoints");
}

TEST_F(WaypointPlannerTest, ARouteThroughAnObstacleIsNoSolutionNamingTheSegment)
{
    request.viaPoints = {{2, 18, 5}, {18, 2, 5}};
    const PlanResult result = planner.plan(request);
    EXPECT_EQ(result.status, PlanStatus::NoSolution);
    EXPECT_THAT(result.message, HasSubstr("route segment 1"));
    EXPECT_THAT(result.message, HasSubstr("static obstacle 0"));
    EXPECT_TRUE(result.waypoints.empty());
}

TEST_F(WaypointPlannerTest, AViaPointInCollisionIsNamed)
{
    request.viaPoints = {{10, 10, 5}};
    const PlanResult result = planner.plan(request);
    EXPECT_EQ(result.status, PlanStatus::NoSolution);
    EXPECT_THAT(result.message, HasSubstr("waypoint 0"));
}

TEST_F(WaypointPlannerTest, InvalidStartAndGoal)
{
    request.start = {10, 10, 5};
    EXPECT_EQ(planner.plan(request).status, PlanStatus::InvalidStart);
    request.start = {2, 2, 5};
    request.goal = {18, 18, -1};
    const PlanResult result = planner.plan(request);
    EXPECT_EQ(result.status, PlanStatus::InvalidGoal);
    EXPECT_THAT(result.message, HasSubstr("workspace bounds"));
    request.step = 0.0;
    EXPECT_EQ(planner.plan(request).status, PlanStatus::InvalidRequest);
}

TEST_F(WaypointPlannerTest, ARouteCloserThanTheClearanceIsFlownAndSaysSo)
{
    // 0.1 m beyond the vehicle radius from the sphere; clearance 0.2 asked.
    request.start = {2, 12.6, 5};
    request.goal = {18, 12.6, 5};
    request.viaPoints.clear();
    const PlanResult result = planner.plan(request);
    test::expectFlyable(*planner.world(), request, result, "close");
    EXPECT_THAT(result.message, HasSubstr("closer than the requested clearance"));
}

TEST_F(WaypointPlannerTest, NoViaPointsIsTheStraightLine)
{
    request.viaPoints.clear();
    request.start = {2, 2, 5};
    request.goal = {18, 2, 5};
    const PlanResult result = planner.plan(request);
    test::expectFlyable(*planner.world(), request, result, "straight");
    EXPECT_EQ(result.waypoints.size(), 17u);
}

TEST(WaypointScenarioTest, EveryLegOfAScenarioWithWaypointSequencesFollowsItsRoute)
{
    const std::string text = R"(format: auvplan-scenario/1
name: waypoint_route
vehicle: {radius: 0.5, speed: 1.0}
planner:
  step: 1.5
  global: {algorithm: waypoints, time_limit_s: 1.0, seed: 1}
world:
  bounds: {min: [-1, -8, 0], max: [30, 8, 8]}
  obstacles:
    - sphere: {center: [10, 0, 2], radius: 2.0}
    - box: {min: [18, -8, 0], max: [20, 4, 8]}
vehicles:
  - name: auv1
    start: [0, 0, 1]
    goals: [[25, 0, 2], [25, 6, 6]]
    waypoints:
      - [[5, 4, 1], [15, 4, 1], [19, 6, 2]]
      - []
)";
    const mission::LoadResult loaded = mission::loadScenarioText(text, "waypoint_route.yaml");
    ASSERT_TRUE(loaded.ok()) << loaded.errorText();
    const mission::Scenario &scenario = *loaded.scenario;
    const auto planner = planners::globalPlanners().create(scenario.planner.global.algorithm, scenario.world);
    ASSERT_NE(planner, nullptr);
    const std::vector<test::Leg> legs = test::legsOf(scenario);
    ASSERT_EQ(legs.size(), 2u);
    for (const test::Leg &leg : legs)
    {
        const PlanResult result = planner->plan(leg.request);
        test::expectFlyable(*scenario.world, leg.request, result, leg.label);
        for (const Vec3 &via : leg.request.viaPoints)
            EXPECT_NE(std::find(result.waypoints.begin(), result.waypoints.end(), via), result.waypoints.end());
    }
}

} // namespace
} // namespace auvplan::global
