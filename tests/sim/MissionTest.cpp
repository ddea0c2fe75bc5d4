// Scenario tests: the six case studies of the thesis flown end to end, waypoint routes, and
// determinism. Every verdict comes from the independent safety check.
#include "sim/Mission.h"

#include "scenario/ScenarioLoader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

namespace auvplan::mission
{
namespace
{
Scenario load(const std::string &relative)
{
    const LoadResult r = loadScenarioFile(std::string(AUVPLAN_SOURCE_DIR) + "/" + relative);
    EXPECT_TRUE(r.ok()) << r.errorText();
    return *r.scenario;
}

/// Runs without wall-clock deadlines: the verdict must not depend on machine load.
MissionOptions deterministic()
{
    MissionOptions o;
    o.deterministic = true;
    return o;
}

/// Every goal reached, no collision, clearance positive; returns the result for more checks.
MissionResult expectMissionSucceeds(const std::string &relative)
{
    const Scenario scenario = load(relative);
    MissionResult result = runMission(scenario, deterministic());
    EXPECT_TRUE(result.success) << relative << ": " << result.failure;
    for (std::size_t i = 0; i < result.vehicles.size(); ++i)
    {
        const VehicleOutcome &v = result.vehicles[i];
        EXPECT_EQ(v.goalsReached, v.goals.size()) << v.name;
        EXPECT_FALSE(v.collided) << v.name << ": " << v.collisionDetail;
        EXPECT_GT(v.minClearance, 0.0) << v.name << ": " << v.minClearanceWhat;
        EXPECT_GT(v.pathLength, 0.0);
        if (v.trajectory.empty())
        {
            ADD_FAILURE() << v.name << ": empty trajectory";
            continue;
        }
        EXPECT_EQ(v.trajectory.front().position, scenario.vehicles[i].start);
        EXPECT_DOUBLE_EQ(v.trajectory.front().time, 0.0);
        for (std::size_t k = 1; k < v.trajectory.size(); ++k)
            EXPECT_LE(v.trajectory[k].time - v.trajectory[k - 1].time, 0.05 + 1e-9);
    }
    return result;
}

void expectEveryPointObserved(const MissionResult &result, std::size_t pois)
{
    std::vector<int> seen;
    for (const VehicleOutcome &v : result.vehicles)
        seen.insert(seen.end(), v.poisObserved.begin(), v.poisObserved.end());
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
    EXPECT_EQ(seen.size(), pois);
}
} // namespace

TEST(Mission, CaseStudy1ClutteredEnvironment)
{
    expectMissionSucceeds("scenarios/case1_cluttered.yaml");
}

TEST(Mission, CaseStudy2TwoVehiclesNeverMeet)
{
    const MissionResult result = expectMissionSucceeds("scenarios/case2_multi_robot.yaml");
    ASSERT_EQ(result.vehicles.size(), 2u);
    // The straight routes cross: without coordination they would meet mid-way.
    for (const VehicleOutcome &v : result.vehicles)
        EXPECT_GE(v.minClearance, 0.0);
    // Independently: the closest approach of the two vehicles, sample by sample.
    const auto &a = result.vehicles[0].trajectory;
    const auto &b = result.vehicles[1].trajectory;
    double closest = 1e9;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
        closest = std::min(closest, (a[k].position - b[k].position).norm());
    EXPECT_GT(closest, result.vehicles[0].radius + result.vehicles[1].radius);
}

TEST(Mission, CaseStudy3NarrowPassage)
{
    const MissionResult result = expectMissionSucceeds("scenarios/case3_narrow_passage.yaml");
    // It went through the passage: at x = 5 it was inside the 1.4 m tunnel.
    bool inside = false;
    for (const auto &s : result.vehicles[0].trajectory)
        if (std::abs(s.position.x() - 5.0) < 0.05)
            inside = std::abs(s.position.y()) < 0.7 && s.position.z() > 0.13 && s.position.z() < 1.53;
    EXPECT_TRUE(inside);
}

TEST(Mission, CaseStudy4InspectFishCage)
{
    const MissionResult result = expectMissionSucceeds("scenarios/case4_inspect_cage.yaml");
    expectEveryPointObserved(result, 5);
}

TEST(Mission, CaseStudy5InspectFishCageWithObstacles)
{
    const MissionResult result = expectMissionSucceeds("scenarios/case5_inspect_cage_obstacles.yaml");
    expectEveryPointObserved(result, 3);
}

TEST(Mission, CaseStudy6MovingObstaclesAndPointsOfInterest)
{
    const MissionResult result = expectMissionSucceeds("scenarios/case6_obstacle_rich.yaml");
    expectEveryPointObserved(result, 2);
    EXPECT_EQ(result.vehicles[0].goals.size(), 3u);
}

TEST(Mission, TheDefaultMissionInADeformingNetWithASchoolOfFish)
{
    // Issue 16: the built-in mission in the contract's net (calibrated: it gives up about an
    // eighth of the cage at 0.2 m/s) with 1,000 fish: every goal, no collision with the true net
    // (the safety check measures the mesh), no fish contact, and the vehicle stays inside the
    // bounds the file widens round the bulging downstream wall.
    const Scenario scenario = load("scenarios/default_net_fish.yaml");
    ASSERT_TRUE(scenario.fish.has_value());
    EXPECT_EQ(scenario.fish->count, 1000);
    const MissionResult result = expectMissionSucceeds("scenarios/default_net_fish.yaml");
    ASSERT_TRUE(result.net.has_value());
    EXPECT_GT(result.net->maxVolumeLoss, 0.05);
    EXPECT_EQ(result.net->calibration, environment::NetCalibration::FullScale);
    ASSERT_TRUE(result.fish.has_value());
    EXPECT_EQ(result.fish->contacts, 0);
    // The wall the vehicle flew beside bulges beyond the rigid cage, and the bounds hold it.
    ASSERT_FALSE(result.net->shapes.empty());
    const environment::NetShape &shape = *result.net->shapes.front().second;
    EXPECT_GT(shape.maxRadius(), scenario.world->cage()->radius + 1.0);
    EXPECT_LT(shape.maxRadius(), scenario.world->bounds().max.x());
}

TEST(Mission, TheDefaultMissionFlownByAREMUS100)
{
    // Issue 15: the built-in mission flown by a torpedo (1.2 m/s, a 4.3 m turning circle): every
    // goal, no collision (the flight check judges every plan by its flight), and no cycle without
    // a safe flight. Before the way round on warm cycles (2e44225) it orbited goal [-15, 0, 10]
    // and gave it up; before the stuck rule waited for its ways round, it took 331.8 s.
    const Scenario scenario = load("scenarios/default_remus100.yaml");
    ASSERT_EQ(scenario.vehicles.size(), 1u);
    ASSERT_TRUE(scenario.vehicles[0].model.dynamics.has_value());
    const MissionResult result = expectMissionSucceeds("scenarios/default_remus100.yaml");
    ASSERT_EQ(result.vehicles.size(), 1u);
    EXPECT_EQ(result.vehicles[0].unsafeFlightCycles, std::optional<int>(0));
    EXPECT_LT(result.simulatedTime, 300.0);
}

TEST(Mission, CaseStudy9FarmSiteMeshesAndSonarMap)
{
    // Issue 19: a feed barge and a collar ring from STL, the seabed from an OctoMap.
    const Scenario scenario = load("scenarios/case9_farm_site.yaml");
    const MissionResult result = expectMissionSucceeds("scenarios/case9_farm_site.yaml");
    ASSERT_EQ(result.vehicles.size(), 1u);
    const VehicleOutcome &v = result.vehicles[0];
    // Measured against the exact meshes and cells at every step: the whole way clear.
    double closestMesh = std::numeric_limits<double>::infinity();
    double closestMap = std::numeric_limits<double>::infinity();
    bool crossedTheRing = false;
    const environment::Vec3 ring(-4, 6, 0);
    for (const auto &sample : v.trajectory)
    {
        const auto &p = sample.position;
        for (const auto &mesh : scenario.world->meshes())
            closestMesh = std::min(closestMesh, mesh.shape->signedDistance(p) - scenario.vehicles[0].radius);
        closestMap = std::min(
            closestMap,
            scenario.world->clearance(p, scenario.vehicles[0].radius, 0.0, environment::kScopeStatic).clearance);
        const double fromPipe = std::hypot(p.x() - ring.x(), p.y() - ring.y()) - 12.0;
        if (std::abs(fromPipe) < 0.25)
        {
            crossedTheRing = true;
            EXPECT_GT(p.z(), 0.25 + scenario.vehicles[0].radius) << "over the collar pipe at t = " << sample.time;
        }
    }
    EXPECT_TRUE(crossedTheRing);
    EXPECT_GT(closestMesh, 0.0);
    EXPECT_GT(closestMap, 0.0);
    // The last goal is 2 m above a mooring block: the map was near, and cleared.
    EXPECT_LT(closestMap, 3.0);
}

TEST(Mission, DefaultMission)
{
    const LoadResult r = loadScenarioFile(std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/default_inspection.yaml");
    ASSERT_TRUE(r.ok());
    const MissionResult result = runMission(*r.scenario, deterministic());
    EXPECT_TRUE(result.success) << result.failure;
    expectEveryPointObserved(result, r.scenario->world->pointsOfInterest().size());
}

TEST(Mission, WaypointRouteIsFlown)
{
    const Scenario scenario = load("tests/data/case1_waypoints.yaml");
    const MissionResult result = runMission(scenario, deterministic());
    ASSERT_TRUE(result.success) << result.failure;
    // The global path is the given route: start, the four points, the goal (resampled).
    const auto &route = result.vehicles[0].routes.at(0).waypoints;
    for (const Vec3 &w : scenario.vehicles[0].waypoints[0])
    {
        double nearest = 1e9;
        for (const Vec3 &p : route)
            nearest = std::min(nearest, (p - w).norm());
        EXPECT_LT(nearest, 1e-9);
        // ... and the vehicle went near each of them.
        double flown = 1e9;
        for (const auto &s : result.vehicles[0].trajectory)
            flown = std::min(flown, (s.position - w).norm());
        EXPECT_LT(flown, 2.5); // the NMPC shortens the corners of the route
    }
}

TEST(Mission, WaypointRouteWithTwoLegs)
{
    const MissionResult result = runMission(load("tests/data/case6_waypoints.yaml"), deterministic());
    EXPECT_TRUE(result.success) << result.failure;
    ASSERT_EQ(result.vehicles[0].routes.size(), 2u);
    EXPECT_EQ(result.vehicles[0].goalsReached, 2u);
}

TEST(Mission, ACollidingRouteFailsTheGoalWithTheReason)
{
    Scenario scenario = load("tests/data/case6_waypoints.yaml");
    scenario.vehicles[0].waypoints[1].clear(); // leg 2 straight through o_0 and o_1
    const MissionResult result = runMission(scenario, deterministic());
    EXPECT_FALSE(result.success);
    EXPECT_EQ(result.vehicles[0].goalsReached, 1u);
    EXPECT_NE(result.vehicles[0].goals[1].detail.find("static obstacle"), std::string::npos)
        << result.vehicles[0].goals[1].detail;
    EXPECT_EQ(result.vehicles[0].goals[1].reason, FailureReason::GlobalPlanningFailed);
    EXPECT_FALSE(result.vehicles[0].collided);
}

TEST(Mission, SameSeedSameTrajectory)
{
    const Scenario scenario = load("scenarios/case1_cluttered.yaml");
    MissionOptions options = deterministic();
    options.seed = 42;
    const MissionResult a = runMission(scenario, options);
    const MissionResult b = runMission(scenario, options);
    ASSERT_EQ(a.vehicles[0].trajectory.size(), b.vehicles[0].trajectory.size());
    for (std::size_t k = 0; k < a.vehicles[0].trajectory.size(); ++k)
        ASSERT_EQ(a.vehicles[0].trajectory[k].position, b.vehicles[0].trajectory[k].position) << k;
    EXPECT_EQ(a.seed, 42u);
}

TEST(Mission, UnknownPlannerIsReportedNotRun)
{
    MissionOptions options;
    options.globalPlanner = "NoSuchPlanner";
    const MissionResult result = runMission(load("scenarios/case1_cluttered.yaml"), options);
    EXPECT_FALSE(result.success);
    EXPECT_NE(result.failure.find("NoSuchPlanner"), std::string::npos);
    options.globalPlanner.clear();
    options.localPlanner = "nope";
    EXPECT_NE(runMission(load("scenarios/case1_cluttered.yaml"), options).failure.find("unknown local planner"),
              std::string::npos);
}

TEST(Mission, TimeLimitEndsTheRunWithAReason)
{
    Scenario scenario = load("scenarios/case1_cluttered.yaml");
    scenario.limits.timeS = 5.0;
    const MissionResult result = runMission(scenario, deterministic());
    EXPECT_FALSE(result.success);
    EXPECT_NEAR(result.simulatedTime, 5.0, 1e-9);
    EXPECT_NE(result.vehicles[0].goals[0].detail.find("time limit"), std::string::npos);
    EXPECT_EQ(result.vehicles[0].goals[0].reason, FailureReason::TimeLimit);
    EXPECT_NE(result.failure.find("time limit"), std::string::npos);
}

TEST(Mission, LegTimeLimitFailsTheLegAndGoesOn)
{
    Scenario scenario = load("scenarios/case6_obstacle_rich.yaml");
    scenario.limits.legTimeS = 8.0; // leg 1 needs about 19 s
    const MissionResult result = runMission(scenario, deterministic());
    EXPECT_FALSE(result.success);
    const auto &goals = result.vehicles[0].goals;
    ASSERT_EQ(goals.size(), 3u);
    EXPECT_FALSE(goals[0].reached);
    EXPECT_NE(goals[0].detail.find("leg time limit (8 s)"), std::string::npos) << goals[0].detail;
    EXPECT_EQ(goals[0].reason, FailureReason::LegTimeLimit);
    EXPECT_NEAR(goals[0].time, 8.0, 0.06);
    EXPECT_FALSE(result.vehicles[0].collided);
}

// Random scenarios where a vehicle was hit once: after its last goal by a moving obstacle
// (random_95, random_530: the parked vehicle did not plan any more; it now keeps station and
// gets out of the way), and by a faster fish school whose turns the constant-velocity
// prediction misses (random_650: plans that only just cleared the prediction were accepted;
// now half the moving-obstacle margin is required); and where a goal was missed because
// active perception held the vehicle near a point it could not observe (random_61, random_645)
// or fallbacks had left it inside the safety margin with no plan accepted (random_585).
class CampaignRegression : public ::testing::TestWithParam<const char *>
{
};

TEST_P(CampaignRegression, NoCollision)
{
    const MissionResult result = runMission(load(std::string("tests/data/regression/") + GetParam()), deterministic());
    for (const VehicleOutcome &v : result.vehicles)
    {
        EXPECT_FALSE(v.collided) << v.name << ": " << v.collisionDetail;
        EXPECT_EQ(v.goalsReached, v.goals.size()) << v.name;
    }
}

INSTANTIATE_TEST_SUITE_P(Seeds, CampaignRegression,
                         ::testing::Values("random_95.yaml", "random_530.yaml", "random_650.yaml", "random_61.yaml",
                                           "random_585.yaml", "random_645.yaml"));

// Held-out sea scenarios (`auvplan campaign --sea`) that failed before, flown in full:
// random_100767, where a BlueROV2 Heavy, slowed to 0.15 m/s by a 0.47 m/s current, looked 7.6 s
// ahead and cut the corner of its plan into the sphere it was bending round (its lookahead is
// now 2 s at the speed it flies); random_100117 and random_100961, where it climbed 0.1-0.5 degrees
// over the limit while gathering way after a goal (the vertical speed it took to get going came on
// top of the limit's share of its horizontal speed), and random_100039, which lost a goal when
// that speed was only the larger of the two (left too steep under its goal to reach it); belief_rising_tide, where a
// rising tide moved the net a vehicle believes in onto it and the plan check refused every way out (see the file);
// random_100067 and random_100346, where a vehicle held a metre from a goal steeply below it (the last step to it
// broke the climb limit; the horizon now goes round a climbing arc) until its global planner gave up, and
// random_100246, where a vehicle set off from rest and turned 64 degrees while the check judged its turns (it is
// given no heading only below half the speed the check judges turns from); random_100063_net_fish (`--sea --net
// --fish`), where a vehicle held just beside a goal below it, a single interval to it 1-2 degrees steeper than the
// climb limit (now a climbing arc too), until its global planner gave up; random_100962, which set off
// 0.6 degree steeper than the limit because its first DVL ping was 0.019 m/s off vertically (the cap now keeps the
// estimate's error in hand while it is young), and random_100961_coordinated_turn (the campaign's prediction), which
// climbed 63.2 against 63.0 degrees while its horizontal speed fell faster than its vertical speed could follow (the
// cap is now taken at the speed one velocity-loop time constant ahead); random_200610_periodic,
// random_200953_periodic and random_200349_periodic (fresh sea seeds with `planner.prediction: periodic`), where
// an ROV or a school going back and forth, or a school circling, faster than the vehicle caught it because its
// coordinated-turn track ran it on through its turn-round points or cut its corners.
class SeaRegression : public ::testing::TestWithParam<const char *>
{
};

TEST_P(SeaRegression, EveryGoalWithNoCollisionAndWithinTheMotionLimits)
{
    const MissionResult result = runMission(load(std::string("tests/data/regression/") + GetParam()), deterministic());
    EXPECT_TRUE(result.success) << result.failure;
    for (const VehicleOutcome &v : result.vehicles)
    {
        EXPECT_FALSE(v.collided) << v.name << ": " << v.collisionDetail;
        EXPECT_EQ(v.goalsReached, v.goals.size()) << v.name;
    }
}

INSTANTIATE_TEST_SUITE_P(Seeds, SeaRegression,
                         ::testing::Values("random_100767.yaml", "random_100117.yaml", "random_100961.yaml",
                                           "random_100039.yaml", "belief_rising_tide.yaml", "random_100067.yaml",
                                           "random_100346.yaml", "random_100246.yaml", "random_100063_net_fish.yaml",
                                           "random_100962.yaml", "random_100961_coordinated_turn.yaml",
                                           "random_200610_periodic.yaml", "random_200953_periodic.yaml",
                                           "random_200349_periodic.yaml"));

/// Route inspection in random scenarios: every point of interest that has a free viewpoint is
/// observed (random_2035: viewpoint detours shorter than the horizon; random_16: points on the
/// net bottom, nearer the net than the vehicle may go at the nominal viewpoint distance;
/// random_181 and random_63: a viewpoint just before the goal, which was reached first).
class InspectionRegression : public ::testing::TestWithParam<const char *>
{
};

TEST_P(InspectionRegression, EveryPointWithAViewpointIsObserved)
{
    const Scenario scenario = load(std::string("tests/data/regression/") + GetParam());
    ASSERT_EQ(scenario.planner.inspection, Inspection::Route);
    const MissionResult result = runMission(scenario, deterministic());
    EXPECT_TRUE(result.success) << result.failure;
    EXPECT_TRUE(result.unreachablePois.empty());
    std::set<int> observed;
    for (const VehicleOutcome &v : result.vehicles)
    {
        EXPECT_FALSE(v.collided) << v.name << ": " << v.collisionDetail;
        observed.insert(v.poisObserved.begin(), v.poisObserved.end());
    }
    EXPECT_EQ(observed.size(), scenario.world->pointsOfInterest().size());
}

INSTANTIATE_TEST_SUITE_P(Seeds, InspectionRegression,
                         ::testing::Values("random_16.yaml", "random_2035.yaml", "random_181.yaml", "random_63.yaml"));

} // namespace auvplan::mission
