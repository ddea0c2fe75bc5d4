// world.fish in a mission: the school reacts to the vehicles' true motion, contacts fail the run
// unless the scenario allows them, disturbance is counted, fish.csv's snapshots are taken.
#include "scenario/ScenarioLoader.h"
#include "sim/Mission.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace auvplan::mission
{
namespace
{
/// A vehicle crossing a 10 m cage through its ring of fish (1,500, 3 to 9 m deep).
std::string crossing(double reaction, bool allow)
{
    return std::string(R"(format: auvplan-scenario/1
name: fish_crossing
vehicle: {radius: 0.5, speed: 0.5}
planner: {global: {algorithm: waypoints}}
world:
  bounds: {min: [-11, -11, 0], max: [11, 11, 12]}
  cage: {center: [0, 0], radius: 10, depth: 12, net_clearance: 0.5}
  fish:
    count: 1500
    body_length: 0.5
    speed_bl_s: 0.6
    depth: [3, 9]
    reaction_distance: )") +
           std::to_string(reaction) + (allow ? "\n    allow_contacts: true\n" : "\n") + R"(vehicles:
  - name: auv
    start: [-7.5, 0, 6]
    goals: [[7.5, 0, 6]]
limits: {time_s: 60}
)";
}

MissionResult fly(double reaction, bool allow)
{
    const LoadResult loaded = loadScenarioText(crossing(reaction, allow), "fish.yaml");
    EXPECT_TRUE(loaded.ok()) << loaded.errorText();
    MissionOptions options;
    options.deterministic = true;
    options.seed = 3;
    return runMission(*loaded.scenario, options);
}
} // namespace

TEST(Fish, AContactFailsTheRunUnlessTheScenarioAllowsIt)
{
    // Fish that do not react (reaction distance 0): the vehicle flies into some of them.
    const MissionResult blind = fly(0.0, false);
    ASSERT_TRUE(blind.fish.has_value());
    EXPECT_GT(blind.fish->contacts, 0);
    EXPECT_FALSE(blind.success);
    EXPECT_EQ(blind.failureReason, FailureReason::FishContact) << blind.failure;
    ASSERT_EQ(blind.vehicles.size(), 1u);
    EXPECT_EQ(blind.vehicles[0].goalsReached, 1u); // the goal itself was reached
    EXPECT_FALSE(blind.vehicles[0].collided);      // fish are not obstacles
    // Every contact is an event that says which fish, where, and where the vehicle was.
    const auto contactEvents = std::count_if(blind.events.begin(), blind.events.end(),
                                             [](const MissionEvent &e) { return e.type == EventType::FishContact; });
    EXPECT_EQ(contactEvents, blind.fish->contacts);
    for (const MissionEvent &e : blind.events)
        if (e.type == EventType::FishContact)
        {
            EXPECT_EQ(e.vehicle, blind.vehicles[0].name);
            EXPECT_NE(e.detail.find("inside the vehicle at ["), std::string::npos) << e.detail;
        }
    EXPECT_STREQ(toString(EventType::FishContact), "fish_contact");

    const MissionResult allowed = fly(0.0, true);
    EXPECT_EQ(allowed.fish->contacts, blind.fish->contacts);
    EXPECT_TRUE(allowed.success) << allowed.failure;

    // Fish that flee at 3 m: fewer contacts, and the time they spent that close is counted.
    const MissionResult shy = fly(3.0, true);
    EXPECT_LT(shy.fish->contacts, blind.fish->contacts);
    EXPECT_GT(shy.fish->disturbance, 0.0);
    EXPECT_DOUBLE_EQ(blind.fish->disturbance, 0.0); // within a reaction distance of 0: none
}

TEST(Fish, SnapshotsEverySecondOfEveryStrideThFish)
{
    const MissionResult r = fly(3.0, true);
    ASSERT_TRUE(r.fish.has_value());
    EXPECT_EQ(r.fish->count, 1500);
    EXPECT_EQ(r.fish->stride, 2); // at most 1,000 recorded
    ASSERT_GE(r.fish->snapshots.size(), 2u);
    EXPECT_EQ(r.fish->snapshots.front().positions.size(), 750u);
    EXPECT_DOUBLE_EQ(r.fish->snapshots.front().time, 0.0);
    EXPECT_NEAR(r.fish->snapshots[1].time, 1.0, 1e-9);
    EXPECT_NEAR(static_cast<double>(r.fish->snapshots.size()), std::floor(r.simulatedTime) + 1.0, 1.0);
    EXPECT_EQ(r.fish->withinReaction.size(), r.fish->snapshots.size());
}
} // namespace auvplan::mission

namespace auvplan::mission
{
namespace
{
/// A leg from above the school's band to below it, a quarter of the way round the cage: the
/// straight line runs through the ring (1,500 fish, 4 to 9 m deep, circling 4.5-10 m from the
/// axis).
std::string throughTheRing(double routeWeight)
{
    return R"(format: auvplan-scenario/1
name: fish_route
vehicle: {radius: 0.4, speed: 0.5}
planner:
  global: {algorithm: RRTstar, seed: 4, disturbance_weight: )" +
           std::to_string(routeWeight) + R"(}
  local: {disturbance_weight: 0}
world:
  bounds: {min: [-11, -11, 0], max: [11, 11, 20]}
  cage: {center: [0, 0], radius: 10, depth: 20, net_clearance: 0.5}
  fish: {count: 1500, body_length: 0.5, speed_bl_s: 0.6, depth: [4, 9], reaction_distance: 2.0}
vehicles:
  - name: auv
    start: [-7, 0, 1]
    goals: [[0, -7, 15]]
limits: {time_s: 200}
)";
}

/// m of @p path inside the school's ring (4.5-10 m from the axis, 2-11 m deep: its band and
/// the reaction distance round it).
double inTheRing(const std::vector<Vec3> &path)
{
    double inside = 0.0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
        for (int k = 0; k < 50; ++k)
        {
            const Vec3 p = path[i] + (path[i + 1] - path[i]) * ((k + 0.5) / 50.0);
            const double r = std::hypot(p.x(), p.y());
            if (r >= 4.5 && p.z() >= 2.0 && p.z() <= 11.0)
                inside += (path[i + 1] - path[i]).norm() / 50.0;
        }
    return inside;
}
} // namespace

TEST(Fish, ARouteDisturbanceWeightTakesTheLegRoundTheSchoolsRing)
{
    // Without the weight the global path is the straight line through the ring (11 m of it
    // inside); with it, the route goes in towards the axis, where salmon do not swim, to pass the
    // band (the school the vehicle sees at the start, spread round the axis: fish::RingDensity):
    // 20.0 m instead of 16.6, none of it inside (measured at this commit).
    const auto fly = [](double weight)
    {
        const LoadResult loaded = loadScenarioText(throughTheRing(weight), "route.yaml");
        EXPECT_TRUE(loaded.ok()) << loaded.errorText();
        if (!loaded.ok())
            return MissionResult{}; // no vehicles: the checks below fail without a crash
        MissionOptions options;
        options.deterministic = true;
        options.seed = 5;
        return runMission(*loaded.scenario, options);
    };
    const MissionResult straight = fly(0.0), round = fly(2.0);
    for (const MissionResult *r : {&straight, &round})
    {
        ASSERT_EQ(r->vehicles.size(), 1u);
        EXPECT_TRUE(r->success) << r->failure;
        ASSERT_FALSE(r->vehicles[0].globalPlans.empty());
    }
    const std::vector<Vec3> &direct = straight.vehicles[0].globalPlans.front().result.waypoints;
    const std::vector<Vec3> &avoiding = round.vehicles[0].globalPlans.front().result.waypoints;
    EXPECT_GT(inTheRing(direct), 5.0);
    EXPECT_LT(inTheRing(avoiding), 0.35 * inTheRing(direct));
    EXPECT_LT(environment::pathLength(avoiding), 2.0 * environment::pathLength(direct));
    // What the vehicle really flew keeps out of the ring too (the NMPC rounds the route's corners).
    const auto flown = [](const MissionResult &r)
    {
        std::vector<Vec3> path;
        for (const TrajectorySample &s : r.vehicles[0].trajectory)
            path.push_back(s.position);
        return path;
    };
    EXPECT_LT(inTheRing(flown(round)), 0.35 * inTheRing(flown(straight)));
    EXPECT_TRUE(round.vehicles[0].globalPlans.front().request.costPerMetre);
    EXPECT_FALSE(straight.vehicles[0].globalPlans.front().request.costPerMetre);
}
} // namespace auvplan::mission
