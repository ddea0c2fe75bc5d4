// A torpedo's plans judged by the flight it expects to make of them (sim/FlightCheck.h): its
// prediction of its own flight, the escape turns, the judgement, and a mission where a plan
// that turns at once would have taken it into the net.
#include "sim/FlightCheck.h"

#include "scenario/DefaultScenario.h"
#include "scenario/ScenarioLoader.h"
#include "sim/DynamicVehicle.h"
#include "sim/Mission.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <regex>
#include <vector>

namespace auvplan::mission
{
namespace
{
/// A REMUS 100 at 1.2 m/s, its DVL exact (the estimate is the current after the first ping).
DynamicVehicleOptions torpedoOptions()
{
    DynamicVehicleOptions o;
    o.cruiseSpeed = 1.2;
    o.lookahead = 6.0;
    return o;
}

/// A plan from @p from heading north that turns a right angle to the east after 8 m.
local::Path rightAngle(const Vec3 &from)
{
    return {from, from + Vec3(8, 0, 0), from + Vec3(8, 20, 0)};
}

/// The mission of scenario @p text (named @p name in messages), flown --deterministic; no
/// vehicles when the text does not load.
MissionResult flyDeterministic(const std::string &text, const char *name)
{
    const LoadResult loaded = loadScenarioText(text, name);
    EXPECT_TRUE(loaded.ok()) << loaded.errorText();
    if (!loaded.ok())
        return {};
    MissionOptions options;
    options.deterministic = true;
    return runMission(*loaded.scenario, options);
}

double farthest(const std::vector<Vec3> &a, const std::vector<Vec3> &b)
{
    double worst = 0.0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        worst = std::max(worst, (a[i] - b[i]).norm());
    return worst;
}
} // namespace

// What the vehicle expects is what it flies: the same model, guidance and controller, at a
// coarser RK4 step (0.05 s against 0.01), in the current it estimates (here exactly the
// current: a uniform one and an exact DVL). Flown from a cruise in a 0.3 m/s cross current,
// through a right-angle turn it cannot make at once, for 12 s; and in two parts (3 s of one plan,
// then another from where that ends) as the flight check asks for an escape.
TEST(DynamicVehicle, ItsPredictionOfItsOwnFlightIsWhatItFlies)
{
    environment::CurrentSpec spec;
    spec.velocity = Vec3(0.0, 0.3, 0.0);
    const environment::CurrentField current(spec);
    DynamicVehicle vehicle(dynamics::remus100(), Vec3(0, 0, 5), torpedoOptions(), &current);
    vehicle.step(0.0, 0.0, Vec3::Zero());
    vehicle.follow({vehicle.believedPosition(), Vec3(60, 0, 5)}, 1.2);
    double t = 0.0;
    for (; t < 20.0 - 1e-9; t += 0.05)
        vehicle.step(t, 0.05, Vec3::Zero());
    ASSERT_GT(vehicle.velocity()->norm(), 1.0); // cruising
    const local::Path plan = rightAngle(vehicle.believedPosition());
    const std::optional<ExpectedFlight> expected = vehicle.predictFlight(plan, 1.2, 12.0, 0.1);
    ASSERT_TRUE(expected);
    ASSERT_EQ(expected->positions.size(), 121u);
    EXPECT_EQ((expected->positions.front() - vehicle.believedPosition()).norm(), 0.0);
    // Predicting changes nothing: the same prediction again.
    EXPECT_EQ(farthest(vehicle.predictFlight(plan, 1.2, 12.0, 0.1)->positions, expected->positions), 0.0);

    // In two parts: 3 s of the plan, then a straight line north from where that ends.
    const std::optional<ExpectedFlight> first = vehicle.predictFlight(plan, 1.2, 3.0, 0.1);
    ASSERT_TRUE(first);
    const Vec3 turnFrom = first->positions.back();
    const local::Path after{turnFrom, turnFrom + Vec3(30, 0, 0)};
    const std::optional<ExpectedFlight> second = vehicle.predictFlight(after, 1.2, 5.0, 0.1, &*first);
    ASSERT_TRUE(second);
    EXPECT_EQ((second->positions.front() - turnFrom).norm(), 0.0);
    // Only its own predictions can be flown on from.
    DynamicVehicle other(dynamics::remus100(), Vec3(0, 0, 5), torpedoOptions(), &current);
    EXPECT_FALSE(other.predictFlight(after, 1.2, 5.0, 0.1, &*first));

    vehicle.follow(plan, 1.2);
    std::vector<Vec3> flown{vehicle.believedPosition()};
    for (int k = 0; k < 120; ++k, t += 0.1)
    {
        vehicle.step(t, 0.1, Vec3::Zero());
        flown.push_back(vehicle.believedPosition());
    }
    // The turn really is not flown as planned: at the corner's time it is metres off the plan.
    EXPECT_GT((flown[67] - (plan[0] + Vec3(8, 0, 0))).norm(), 1.0);
    EXPECT_LT(farthest(flown, expected->positions), 0.03) << farthest(flown, expected->positions);

    DynamicVehicle twice(dynamics::remus100(), Vec3(0, 0, 5), torpedoOptions(), &current);
    twice.step(0.0, 0.0, Vec3::Zero());
    twice.follow({twice.believedPosition(), Vec3(60, 0, 5)}, 1.2);
    double u = 0.0;
    for (; u < 20.0 - 1e-9; u += 0.05)
        twice.step(u, 0.05, Vec3::Zero());
    twice.follow(plan, 1.2);
    for (int k = 0; k < 30; ++k, u += 0.1)
        twice.step(u, 0.1, Vec3::Zero());
    twice.follow(after, 1.2);
    std::vector<Vec3> flownAfter{twice.believedPosition()};
    for (int k = 0; k < 50; ++k, u += 0.1)
    {
        twice.step(u, 0.1, Vec3::Zero());
        flownAfter.push_back(twice.believedPosition());
    }
    EXPECT_LT((flownAfter.front() - turnFrom).norm(), 0.02);
    EXPECT_LT(farthest(flownAfter, second->positions), 0.03) << farthest(flownAfter, second->positions);
}

TEST(FlightCheck, EscapeArcsLeaveAlongTheHeadingAtTheirRadius)
{
    const Vec3 start(1, 2, 10);
    const std::vector<local::Path> arcs = escapeArcs(start, Vec3(2, 0, 0), {5.0}, {0.0, 0.2}, 10.0, 0.5, 9.0, 11.0);
    ASSERT_EQ(arcs.size(), 6u); // per climb: straight, to starboard, to port
    for (const local::Path &a : arcs)
    {
        ASSERT_EQ(a.size(), 21u);
        EXPECT_EQ((a.front() - start).norm(), 0.0);
        EXPECT_NEAR((a[1] - a[0]).head<2>().normalized().x(), 1.0, 0.01); // leaves along the heading
    }
    // Straight on, 10 m north.
    EXPECT_NEAR((arcs[0].back() - (start + Vec3(10, 0, 0))).norm(), 0.0, 1e-12);
    // To starboard (east of a northward heading in NED) and to port, every point on a circle of
    // radius 5 about the centre 5 m to that side.
    for (const auto &[index, side] : {std::pair{1, 1.0}, std::pair{2, -1.0}})
    {
        const Vec3 centre = start + Vec3(0, side * 5.0, 0);
        for (const Vec3 &p : arcs[static_cast<std::size_t>(index)])
            EXPECT_NEAR((p - centre).head<2>().norm(), 5.0, 1e-9);
        EXPECT_GT(side * arcs[static_cast<std::size_t>(index)].back().y(), side * start.y() + 4.0);
    }
    // Heading east, to starboard is south (a clockwise turn seen from above, NED), to port north.
    const std::vector<local::Path> east = escapeArcs(start, Vec3(0, 1, 0), {5.0}, {0.0}, 10.0, 0.5, 9.0, 11.0);
    ASSERT_EQ(east.size(), 3u);
    EXPECT_NEAR((east[0].back() - (start + Vec3(0, 10, 0))).norm(), 0.0, 1e-12);
    for (const Vec3 &p : east[1])
        EXPECT_NEAR((p - (start + Vec3(-5, 0, 0))).head<2>().norm(), 5.0, 1e-9);
    EXPECT_LT(east[1].back().x(), start.x() - 4.0);
    EXPECT_GT(east[2].back().x(), start.x() + 4.0);
    // Diving (positive down) at tan(0.2) per metre, held to the deepest allowed, 11 m.
    EXPECT_NEAR(arcs[3][4].z(), 10.0 + std::tan(0.2) * 2.0, 1e-9);
    EXPECT_DOUBLE_EQ(arcs[3].back().z(), 11.0);
}

TEST(FlightCheck, JudgesTheClearanceOfTheFlightAndTheMovingObstaclesOverTheCommitTime)
{
    environment::WorldDescription d;
    d.bounds = {Vec3(-50, -50, 0), Vec3(50, 50, 30)};
    d.obstacles.push_back(environment::Box{Vec3(10, -2, 0), Vec3(12, 2, 20)});
    const environment::WorldPtr world = environment::World::create(std::move(d));
    local::LocalPlannerSettings s;
    s.vehicleRadius = 0.5;
    s.safetyMargin = 0.2;
    s.movingObstacleMargin = 0.4;
    s.commitTime = 2.0;
    local::LocalPlanRequest request;
    request.position = Vec3(0, 0, 5);
    local::MovingObstacleEstimate still; // perceived 8 m east, not moving
    still.radius = 0.5;
    still.position = Vec3(0, 8, 5);
    request.movingObstacles.push_back(still);
    const auto line = [](const Vec3 &from, const Vec3 &velocity, int samples)
    {
        std::vector<Vec3> out;
        for (int k = 0; k <= samples; ++k)
            out.push_back(from + 0.1 * k * velocity);
        return out;
    };
    const FlightRequirements required = flightRequirements(*world, request, s);
    EXPECT_NEAR(required.staticClearance, 0.1, 1e-6);
    // North into the box 10 m on, at 1 m/s over 12 s: unsafe, and it says where and when.
    const FlightJudgement into =
        judgeFlight(*world, line(request.position, Vec3(1, 0, 0), 120), 0.1, 0.0, required, request, s);
    EXPECT_FALSE(into.safe);
    EXPECT_LT(into.staticClearance, 0.0);
    EXPECT_LT(into.room, 0.0);
    EXPECT_NE(into.reason.find("9.5 s on (0.000 m to static obstacle 0), -1.50 m at the closest"), std::string::npos)
        << into.reason;
    // The same flight over 8 s stops 1.5 m short of the box: safe.
    EXPECT_TRUE(judgeFlight(*world, line(request.position, Vec3(1, 0, 0), 80), 0.1, 0.0, required, request, s).safe);
    // East towards the moving obstacle at 8 m: it is reached after the commit time (in 6.5 s),
    // so only what happens within 2 s counts ...
    const FlightJudgement east =
        judgeFlight(*world, line(request.position, Vec3(0, 1, 0), 70), 0.1, 0.0, required, request, s);
    EXPECT_TRUE(east.safe) << east.reason;
    EXPECT_NEAR(east.movingClearance, 8.0 - 2.0 - 1.0, 1e-9);
    // ... and a flight that starts 5 s on (an escape after a plan) is not judged against it.
    EXPECT_TRUE(
        judgeFlight(*world, line(request.position + Vec3(0, 6.5, 0), Vec3(0, 0, 0), 10), 0.1, 5.0, required, request, s)
            .safe);
    // Judged over 7 s instead (a vehicle that needs longer to get out of the way), the flight
    // east reaches it: 8 - 1 - 7 = 0 m against 0.2 needed, first less at 6.9 s.
    FlightRequirements longer = required;
    longer.movingHorizon = 7.0;
    const FlightJudgement eastLonger =
        judgeFlight(*world, line(request.position, Vec3(0, 1, 0), 70), 0.1, 0.0, longer, request, s);
    EXPECT_FALSE(eastLonger.safe);
    EXPECT_NEAR(eastLonger.movingClearance, 0.0, 1e-9);
    EXPECT_NE(eastLonger.reason.find("moving obstacle 6.9 s on"), std::string::npos) << eastLonger.reason;
    // Fast towards it: within 0.2 of its margin inside the commit time.
    const FlightJudgement fast =
        judgeFlight(*world, line(request.position, Vec3(0, 3.5, 0), 20), 0.1, 0.0, required, request, s);
    EXPECT_FALSE(fast.safe);
    EXPECT_NE(fast.reason.find("moving obstacle"), std::string::npos) << fast.reason;
}

// The built-in mission flown by a REMUS 100 at 1.2 m/s (its fins steer above about 0.5 m/s):
// active perception pulls it towards a point of interest on the net at 39 s, and a plan that
// turns away at once is one a torpedo cannot fly: without the flight check it went on into the
// net (0.027 m into it at 42.25 s, --deterministic, the build before the check). With it, no
// collision against the truth over the first 60 s, and the check is what turned it.
TEST(FinnedVehicle, ItsPlansAreJudgedByItsFlightSoItTurnsAwayFromTheNetInTime)
{
    std::string text = defaultScenarioText();
    text = std::regex_replace(text, std::regex("speed: 0\\.4, model: bluerov2_heavy"), "speed: 1.2, model: remus100");
    text = std::regex_replace(text, std::regex("limits: \\{time_s: 600"), "limits: {time_s: 60");
    ASSERT_NE(text.find("model: remus100"), std::string::npos);
    const MissionResult result = flyDeterministic(text, "remus_default.yaml");
    ASSERT_EQ(result.vehicles.size(), 1u);
    const VehicleOutcome &v = result.vehicles[0];
    EXPECT_FALSE(v.collided) << v.collisionDetail;
    EXPECT_GT(v.minClearance, 0.0);
    EXPECT_TRUE(v.goals[0].reached);
    const auto checks =
        std::count_if(result.events.begin(), result.events.end(),
                      [](const MissionEvent &e) { return e.detail.find("flight check:") != std::string::npos; });
    EXPECT_GT(checks, 0);
}

// A torpedo at rest 3.5 m from the net wall, its first goal 32 degrees outward of the wall's
// tangent, in a 0.42 m/s current straight at the net: heading for the goal, it is carried 0.046 m
// into the net at 5.2 s before its fins bite (--deterministic, the build before the start
// heading). It starts 45 degrees away from that heading instead, says so, and reaches both goals.
TEST(FinnedVehicle, StartsAtAHeadingFromWhichItCanTurnAway)
{
    const MissionResult result = flyDeterministic(R"(format: auvplan-scenario/1
name: torpedo_start_by_the_net
vehicle: {radius: 0.5, speed: 1.2, model: remus100}
planner: {global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 1}}
world:
  bounds: {min: [-21, -21, 0], max: [21, 21, 21]}
  current: {velocity: [0.0, 0.42, 0.0]}
  cage: {center: [0, 0], radius: 20, depth: 20, net_clearance: 1.0}
vehicles:
  - name: auv1
    start: [0.0, 15.0, 10.0]
    goals: [[4.0, 17.5, 10.0], [-10.0, -5.0, 10.0]]
limits: {time_s: 60, goal_tolerance: 0.5}
)",
                                                  "start.yaml");
    ASSERT_EQ(result.vehicles.size(), 1u);
    const VehicleOutcome &v = result.vehicles[0];
    EXPECT_FALSE(v.collided) << v.collisionDetail;
    const auto heading = std::find_if(result.events.begin(), result.events.end(),
                                      [](const MissionEvent &e) { return e.type == EventType::StartHeading; });
    ASSERT_NE(heading, result.events.end());
    EXPECT_EQ(heading->time, 0.0);
    EXPECT_NE(heading->detail.find("45 degrees to port of the first goal's heading"), std::string::npos)
        << heading->detail;
    EXPECT_TRUE(v.goals[0].reached);
    EXPECT_TRUE(v.goals[1].reached);
}

// random_100008 of the REMUS campaign, its first 14 s: auv2 at 1.07 m/s, in a 0.32 m/s current,
// round a box. When no escape a second on was safe, the build before (9567ef8) kept the plan for
// the room it would have if the vehicle turned away a second on; each cycle put the turn off by
// another, and auv2 went 0.65 m into the box at 10.4 s (and so it did with the moving obstacles
// judged over 5 s but the plan kept: that is not what saves it). Now the escape with the most
// room from where it is flies, and nothing is hit.
TEST(FinnedVehicle, NeverKeepsAnUnsafePlanForATurnItPutsOff)
{
    const LoadResult loaded =
        loadScenarioFile(std::string(AUVPLAN_SOURCE_DIR) + "/tests/data/regression/random_100008_remus100.yaml");
    ASSERT_TRUE(loaded.ok()) << loaded.errorText();
    MissionOptions options;
    options.deterministic = true;
    const MissionResult result = runMission(*loaded.scenario, options);
    ASSERT_EQ(result.vehicles.size(), 2u);
    for (const VehicleOutcome &v : result.vehicles)
        EXPECT_FALSE(v.collided) << v.name << ": " << v.collisionDetail;
    EXPECT_GT(result.vehicles[1].minClearance, 0.0);
}

// A torpedo in a cage narrower than its turning circle (4 m of radius against about 4.3 m): no
// flight it can make keeps clear of the net, so it says so (an unsafe_flight event, from the
// first cycle), once for the run of such cycles, not every cycle (it flies the least unsafe).
TEST(FinnedVehicle, SaysWhenNoFlightItCanMakeIsSafe)
{
    const MissionResult result = flyDeterministic(R"(format: auvplan-scenario/1
name: torpedo_in_a_small_cage
vehicle: {radius: 0.5, speed: 1.2, model: remus100}
planner: {global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 1}}
world:
  bounds: {min: [-6, -6, 0], max: [6, 6, 21]}
  cage: {center: [0, 0], radius: 4, depth: 20, net_clearance: 0.5}
vehicles:
  - name: auv1
    start: [0.0, 0.0, 10.0]
    goals: [[0.0, 2.5, 10.0], [0.0, -2.5, 10.0]]
limits: {time_s: 20, goal_tolerance: 0.5}
)",
                                                  "small_cage.yaml");
    ASSERT_EQ(result.vehicles.size(), 1u);
    std::vector<MissionEvent> unsafe;
    std::copy_if(result.events.begin(), result.events.end(), std::back_inserter(unsafe),
                 [](const MissionEvent &e) { return e.type == EventType::UnsafeFlight; });
    ASSERT_FALSE(unsafe.empty());
    EXPECT_EQ(unsafe.front().time, 0.0);
    EXPECT_NE(unsafe.front().detail.find("no flight is safe"), std::string::npos) << unsafe.front().detail;
    const VehicleOutcome &v = result.vehicles[0];
    ASSERT_TRUE(v.unsafeFlightCycles.has_value());
    EXPECT_LT(static_cast<int>(unsafe.size()), *v.unsafeFlightCycles);
}

// A torpedo at 1.2 m/s meets a 1.5 m sphere crossing its way from the side at 1.5 m/s, seen
// only 8 m off. No turn at the cruise speed gets out of the way in time: the build before turned
// only, and went 0.002 m into it at 14.89 s (--deterministic; 0.28 m at the deepest). Now, when
// every escape at the cruise speed fails on the moving obstacle alone, its escapes are tried at
// full speed and at half speed too: it speeds up out of the way and hits nothing.
TEST(FinnedVehicle, GetsOutOfTheWayOfAFastCrossingObstacleByChangingSpeed)
{
    const MissionResult result = flyDeterministic(R"(format: auvplan-scenario/1
name: crossing_torpedo
planner:
  global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 1}
world:
  bounds: {min: [-40, -40, 0], max: [40, 40, 30]}
  cage: {center: [0, 0], radius: 35, depth: 28, net_clearance: 1}
  moving_obstacles:
    - radius: 1.5
      motion:
        constant_velocity: {start: [-5.0, -23.25, 10], velocity: [0.0, 1.5, 0]}
vehicles:
  - name: auv1
    start: [-20, 0, 10]
    goals: [[20, 0, 10]]
    radius: 0.4
    speed: 1.2
    model: remus100
sensors: {range: 8, position_noise: 0.02, rate_hz: 5, navigation_noise: 0, navigation_tau_s: 10, dvl_noise: 0.02}
limits: {time_s: 25, goal_tolerance: 0.5}
)",
                                                  "crossing.yaml");
    ASSERT_EQ(result.vehicles.size(), 1u);
    const VehicleOutcome &v = result.vehicles[0];
    EXPECT_FALSE(v.collided) << v.collisionDetail;
    EXPECT_GT(v.minClearance, 0.0);
    const auto changed = std::count_if(result.events.begin(), result.events.end(),
                                       [](const MissionEvent &e)
                                       {
                                           return e.type == EventType::Fallback &&
                                                  (e.detail.find(", speeding up to 2.50 m/s") != std::string::npos ||
                                                   e.detail.find(", slowing to") != std::string::npos);
                                       });
    EXPECT_GT(changed, 0);
}

// A torpedo done with its goal 6 m from the net wall while another vehicle flies on: it cannot
// hover, and holding the point where it was sent it on through that point and round in loops as
// wide as the cage; the build before came within 0.028 m of the net clearance at 62.85 s
// (--deterministic). Now it loiters on a circle that keeps a metre more than its margins from it.
TEST(FinnedVehicle, LoitersOnACircleClearOfTheNetWhenDone)
{
    const MissionResult result = flyDeterministic(R"(format: auvplan-scenario/1
name: torpedo_done_by_the_net
planner: {global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 1}}
world:
  bounds: {min: [-16, -16, 0], max: [16, 16, 21]}
  current: {velocity: [0.0, 0.2, 0.0]}
  cage: {center: [0, 0], radius: 15, depth: 20, net_clearance: 1.0}
vehicles:
  - name: auv1
    start: [-8.0, 0.0, 6.0]
    goals: [[9.0, 0.0, 6.0]]
    radius: 0.4
    speed: 1.2
    model: remus100
  - name: auv2
    start: [0.0, -8.0, 15.0]
    goals: [[0.0, 8.0, 15.0], [0.0, -8.0, 15.0], [0.0, 8.0, 15.0], [0.0, -8.0, 15.0]]
    radius: 0.4
    speed: 1.0
    model: remus100
limits: {time_s: 120, goal_tolerance: 0.5}
)",
                                                  "done_by_the_net.yaml");
    ASSERT_EQ(result.vehicles.size(), 2u);
    const VehicleOutcome &v = result.vehicles[0];
    EXPECT_FALSE(v.collided) << v.collisionDetail;
    ASSERT_TRUE(v.goals[0].reached);
    EXPECT_GE(result.simulatedTime, 119.0); // the other vehicle flies on: it loiters for 90 s and more
    // From 10 s after its goal (on its way onto the circle) to the end: a metre and more beyond
    // the net clearance (the build before: 0.028 m).
    double nearest = std::numeric_limits<double>::infinity();
    for (const TrajectorySample &s : v.trajectory)
        if (s.time >= v.goals[0].time + 10.0)
            nearest = std::min(nearest, 15.0 - s.position.head<2>().norm() - 0.4 - 1.0);
    EXPECT_GE(nearest, 1.0);
}

// A goal close beside a torpedo, inside the circle it turns on: turning towards it at once never
// leaves that circle (the orbit of pure pursuit). Before the turning route the REMUS 100 here,
// its second goal 2 m on and 5 m beside the first, circled it 3.6-4.8 m off until it was
// declared stuck at 143.65 s (--deterministic). Now its plans go straight on first, turn back
// at the fins' radius and come to the goal along 6 m of straight line, and go on past it for
// as far as its guidance would brake in (a torpedo that slows for its goal loses its steering):
// it reaches it.
TEST(FinnedVehicle, ReachesAGoalInsideItsTurningCircleByGoingOnFirstAndFliesThroughIt)
{
    const MissionResult result = flyDeterministic(R"(format: auvplan-scenario/1
name: goal_beside_a_torpedo
planner:
  horizon: 9
  step: 1.2
  rate_hz: 5
  global: {algorithm: RRTstar, time_limit_s: 1, seed: 1, clearance: 0.2}
  local: {algorithm: nmpc, safety_margin: 0.05}
world:
  bounds: {min: [-40, -40, 0], max: [40, 40, 30]}
  cage: {center: [0, 0], radius: 35, depth: 28, net_clearance: 1}
vehicles:
  - name: auv1
    start: [-10, 0, 10]
    goals: [[10, 0, 10], [12, 5, 10]]
    radius: 0.5
    speed: 1.2
    model: remus100
limits: {time_s: 150, goal_tolerance: 0.5}
)",
                                                  "goal_beside.yaml");
    ASSERT_EQ(result.vehicles.size(), 1u);
    const VehicleOutcome &v = result.vehicles[0];
    EXPECT_FALSE(v.collided) << v.collisionDetail;
    ASSERT_EQ(v.goals.size(), 2u);
    EXPECT_TRUE(v.goals[0].reached);
    EXPECT_TRUE(v.goals[1].reached);
    // The plans that end at a goal go on past it, straight on, at least the braking distance
    // (1.2^2 / (2 * 0.2) = 3.6 m).
    int through = 0;
    for (const PlanRecord &plan : v.plans)
        for (const Vec3 &goal : {Vec3(10, 0, 10), Vec3(12, 5, 10)})
            if (plan.path.size() >= 3 && (plan.path[plan.path.size() - 2] - goal).norm() < 1e-9)
            {
                ++through;
                EXPECT_GE((plan.path.back() - goal).norm(), 3.6);
                const Vec3 in = goal - plan.path[plan.path.size() - 3], on = plan.path.back() - goal;
                EXPECT_NEAR(in.normalized().dot(on.normalized()), 1.0, 1e-9);
            }
    EXPECT_GT(through, 0);
}

} // namespace auvplan::mission
