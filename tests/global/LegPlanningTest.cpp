// Multi-goal missions: one plan per leg, and the global_path.csv rows.
#include "global/LegPlanning.h"

#include "global/PlannerRegistry.h"
#include "planners/Planners.h"
#include "tests/global/GlobalTestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

namespace auvplan::global
{
namespace
{
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(LegPlanningTest, EveryLegOfAMultiGoalMissionGetsItsOwnPlan)
{
    const mission::Scenario scenario = test::loadScenario("case6_obstacle_rich");
    const auto planner = planners::globalPlanners().create("RRTstar", scenario.world);
    const mission::VehicleSpec &vehicle = scenario.vehicles.front();
    PlanRequest settings;
    settings.vehicleRadius = vehicle.radius;
    settings.clearance = scenario.planner.global.clearance;
    settings.step = scenario.planner.step;
    settings.timeLimitS = 5.0;
    settings.seed = scenario.planner.global.seed;
    const std::vector<LegPlan> plans = planLegs(*planner, vehicle.name, vehicle.start, vehicle.goals, {}, settings);
    ASSERT_EQ(plans.size(), 3u);
    Vec3 from = vehicle.start;
    for (std::size_t i = 0; i < plans.size(); ++i)
    {
        EXPECT_EQ(plans[i].leg, i);
        EXPECT_EQ(plans[i].vehicle, "auv1");
        EXPECT_EQ(plans[i].request.start, from);
        EXPECT_EQ(plans[i].request.goal, vehicle.goals[i]);
        test::expectFlyable(*scenario.world, plans[i].request, plans[i].result, "leg " + std::to_string(i));
        from = vehicle.goals[i];
    }

    std::ostringstream csv;
    csv << kGlobalPathCsvHeader << '\n';
    writeGlobalPathRows(csv, plans);
    std::istringstream lines(csv.str());
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line, "vehicle,leg,index,x,y,z");
    std::size_t rows = 0;
    while (std::getline(lines, line))
    {
        EXPECT_THAT(line, StartsWith("auv1,"));
        ++rows;
    }
    EXPECT_EQ(rows,
              plans[0].result.waypoints.size() + plans[1].result.waypoints.size() + plans[2].result.waypoints.size());
    EXPECT_THAT(csv.str(), HasSubstr("auv1,0,0,0.000000,1.000000,0.000000\n"));
}

TEST(LegPlanningTest, ViaPointsGoToTheirLegAndFailedLegsWriteNoRows)
{
    const auto planner = planners::globalPlanners().create("waypoints", test::sphereWorld());
    const std::vector<Vec3> goals{{18, 2, 5}, {18, 18, 5}};
    // Leg 0 has its via point inside the sphere (no solution); leg 1 goes straight.
    const std::vector<std::vector<Vec3>> via{{{10, 10, 5}}};
    const std::vector<LegPlan> plans = planLegs(*planner, "auv", {2, 2, 5}, goals, via, PlanRequest{});
    ASSERT_EQ(plans.size(), 2u);
    EXPECT_EQ(plans[0].request.viaPoints, via[0]);
    EXPECT_EQ(plans[0].result.status, PlanStatus::NoSolution);
    EXPECT_TRUE(plans[1].request.viaPoints.empty());
    EXPECT_TRUE(plans[1].result.usable()) << plans[1].result.message;
    std::ostringstream csv;
    writeGlobalPathRows(csv, plans);
    EXPECT_THAT(csv.str(), StartsWith("auv,1,0,18.000000,2.000000,5.000000\n"));
}

} // namespace
} // namespace auvplan::global
