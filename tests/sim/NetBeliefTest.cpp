// A vehicle's belief of the deforming net (NetBelief.h): from its own current estimate, rebuilt
// with hysteresis, and the planners checking against the belief they are handed.
#include "sim/NetBelief.h"

#include "global/GlobalPlanner.h"
#include "local/LocalPlanner.h"
#include "local/PlanCheck.h"
#include "planners/Planners.h"
#include "scenario/ScenarioLoader.h"
#include "sim/Mission.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace auvplan::mission
{
namespace
{
using environment::NetSpeedRange;
using environment::World;
using environment::WorldPtr;

/// A 20 m cage, 15 m deep, whose net a 0.3 m/s current along x (gusts of 0.03 m/s) deforms: the
/// mechanical model, whose shape changes with every speed (the default, full_scale, holds this
/// cage at its half-radius limit from about 0.1 m/s, one shape for every speed there).
environment::WorldDescription netWorld()
{
    environment::WorldDescription d;
    d.bounds = {Vec3(-25, -25, 0), Vec3(25, 25, 16)};
    environment::Cage cage;
    cage.radius = 20.0;
    cage.depth = 15.0;
    cage.netClearance = 1.0;
    cage.net = environment::NetSpec{};
    cage.net->calibration = environment::NetCalibration::Mechanical;
    d.cage = cage;
    environment::CurrentSpec current;
    current.velocity = Vec3(0.3, 0.0, 0.0);
    current.gaussMarkov = environment::GaussMarkovVariation{0.03, 60.0, 4};
    d.current = current;
    return d;
}

/// The upstream wall's radius (azimuth 180 degrees) at 10 m in @p world's net.
double upstreamWall(const World &world)
{
    return world.netShape()->wallRadius(M_PI, 10.0);
}

/// A point on the upstream side at 10 m depth, @p rho from the axis.
Vec3 upstreamPoint(double rho)
{
    return Vec3(-rho, 0.0, 10.0);
}

/// The estimate a vehicle at the surface (profile factor 1) has of a current of @p speed along x.
Vec3 estimateOf(double speed)
{
    return Vec3(speed, 0.0, 0.0);
}
} // namespace

TEST(NetBelief, TwoVehiclesWithDifferentCurrentEstimatesBelieveDifferentNets)
{
    const WorldPtr truth = World::create(netWorld());
    const environment::CurrentField field(*truth->description().current);
    NetBeliefSettings settings;
    settings.estimateError = 0.005;
    settings.hysteresis = 0.01;
    NetBelief slow(truth, field, settings);
    NetBelief fast(truth, field, settings);
    ASSERT_TRUE(slow.update(0.0, estimateOf(0.26), 0.0));
    ASSERT_TRUE(fast.update(0.0, estimateOf(0.34), 0.0));
    ASSERT_TRUE(slow.world() && fast.world());
    EXPECT_NE(slow.world().get(), fast.world().get());
    EXPECT_NEAR(*slow.estimatedSpeed(), 0.26, 1e-12);
    EXPECT_NEAR(*fast.estimatedSpeed(), 0.34, 1e-12);
    // Each covers its estimate, its error and the hysteresis (on the 0.005 m/s grid), inside
    // what the current can do (0.3 +- 3 x 0.03).
    EXPECT_NEAR(slow.speeds().low, 0.245, 1e-9);
    EXPECT_NEAR(slow.speeds().high, 0.275, 1e-9);
    EXPECT_NEAR(fast.speeds().low, 0.325, 1e-9);
    EXPECT_NEAR(fast.speeds().high, 0.355, 1e-9);
    EXPECT_TRUE(slow.possible(0.0).contains(slow.speeds()));
    // The one that estimates more current believes the upstream wall further in, and both
    // believe less of the cage lost than the envelope over everything the current can do.
    EXPECT_LT(upstreamWall(*fast.world()), upstreamWall(*slow.world()) - 0.2);
    environment::WorldDescription all = netWorld();
    all.netView = environment::NetView::Envelope;
    all.netEnvelopeSpanS = 600.0;
    const World envelope(all);
    EXPECT_GT(upstreamWall(*fast.world()), upstreamWall(envelope) + 0.05);
    // The belief is inside every shape of the speeds it covers: at the slow belief's ends.
    for (const double speed : {0.245, 0.275})
    {
        const WorldPtr one = World::withNetEnvelope(truth, {speed, speed});
        for (double theta = 0.0; theta < 2.0 * M_PI; theta += 0.3)
            for (double z = 0.0; z <= 15.0; z += 2.5)
                EXPECT_LE(slow.world()->netShape()->wallRadius(theta, z), one->netShape()->wallRadius(theta, z) + 1e-9);
    }
    // A vehicle with no estimate believes the forecast and the gusts' clamp.
    NetBelief blind(truth, field, settings);
    ASSERT_TRUE(blind.update(0.0, std::nullopt, 5.0));
    EXPECT_FALSE(blind.estimatedSpeed().has_value());
    EXPECT_NEAR(blind.speeds().low, 0.21, 1e-9);
    EXPECT_NEAR(blind.speeds().high, 0.39, 1e-9);
}

TEST(NetBelief, IsRebuiltWhenTheEstimateLeavesItsRangeAndNotOtherwise)
{
    const WorldPtr truth = World::create(netWorld());
    const environment::CurrentField field(*truth->description().current);
    NetBeliefSettings settings;
    settings.estimateError = 0.005;
    settings.hysteresis = 0.01;
    NetBelief belief(truth, field, settings);
    ASSERT_TRUE(belief.update(0.0, estimateOf(0.30), 0.0));
    EXPECT_EQ(belief.rebuilds(), 0);
    const WorldPtr first = belief.world();
    const NetSpeedRange built = belief.speeds(); // 0.30 +- (0.005 + 0.01)
    EXPECT_NEAR(built.low, 0.285, 1e-9);
    EXPECT_NEAR(built.high, 0.315, 1e-9);
    // Within the hysteresis (0.01 m/s): kept, however often it is asked, and past the look-ahead
    // (no tide: the same speeds again).
    double t = 0.0;
    for (const double delta : {0.002, -0.004, 0.009, -0.009, 0.0, 0.005})
    {
        t += 0.2;
        EXPECT_FALSE(belief.update(t, estimateOf(0.30 + delta), 0.0)) << delta;
    }
    EXPECT_FALSE(belief.update(500.0, estimateOf(0.30), 0.0));
    EXPECT_EQ(belief.world().get(), first.get());
    EXPECT_EQ(belief.rebuilds(), 0);
    // Beyond it: rebuilt around the new estimate.
    ASSERT_TRUE(belief.update(500.2, estimateOf(0.325), 0.0));
    EXPECT_EQ(belief.rebuilds(), 1);
    EXPECT_NE(belief.world().get(), first.get());
    EXPECT_FALSE(belief.speeds() == built);
    EXPECT_TRUE(belief.speeds().contains({0.32, 0.33}));
    EXPECT_NEAR(*belief.estimatedSpeed(), 0.325, 1e-12);
    // And kept there.
    EXPECT_FALSE(belief.update(500.4, estimateOf(0.327), 0.0));
    EXPECT_EQ(belief.rebuilds(), 1);
    // Down again: rebuilt.
    EXPECT_TRUE(belief.update(500.6, estimateOf(0.29), 0.0));
    EXPECT_EQ(belief.rebuilds(), 2);
    // The same estimate deeper, where the current is weaker by the profile, is the same
    // surface speed: no profile here, so try a world with one.
    environment::WorldDescription profiled = netWorld();
    profiled.current->profile = {{0.0, 1.0}, {20.0, 0.5}};
    const WorldPtr truth2 = World::create(profiled);
    const environment::CurrentField field2(*truth2->description().current);
    NetBelief deep(truth2, field2, settings);
    ASSERT_TRUE(deep.update(0.0, estimateOf(0.3 * field2.profileFactor(10.0)), 10.0));
    EXPECT_NEAR(*deep.estimatedSpeed(), 0.3, 1e-12);
    EXPECT_FALSE(deep.update(0.2, estimateOf(0.3 * field2.profileFactor(12.0)), 12.0));
}

TEST(NetBelief, APlannersChecksUseTheWorldItWasLastHanded)
{
    const WorldPtr truth = World::create(netWorld());
    const WorldPtr calm = World::withNetEnvelope(truth, {0.20, 0.22});
    const WorldPtr strong = World::withNetEnvelope(truth, {0.28, 0.30});
    const double radius = 0.5;
    // A goal on the upstream side that is free in the calm belief and inside the net in the strong.
    std::optional<Vec3> goal;
    for (double rho = 19.0; rho > 5.0 && !goal; rho -= 0.25)
    {
        const Vec3 p = upstreamPoint(rho);
        if (calm->clearance(p, radius).clearance > 0.3 && strong->clearance(p, radius).clearance < -0.3)
            goal = p;
    }
    ASSERT_TRUE(goal.has_value());
    const Vec3 start(0.0, 5.0, 5.0);
    ASSERT_GT(strong->clearance(start, radius).clearance, 1.0);

    // The global planner: its validity and motion checks are the world's it was last handed.
    std::unique_ptr<global::GlobalPlanner> planner = planners::globalPlanners().create("RRTConnect", calm);
    ASSERT_TRUE(planner);
    global::PlanRequest request;
    request.start = start;
    request.goal = *goal;
    request.vehicleRadius = radius;
    request.clearance = 0.0;
    request.timeLimitS = 2.0;
    const global::PlanResult calmPlan = planner->plan(request);
    ASSERT_TRUE(calmPlan.usable()) << calmPlan.message;
    EXPECT_FALSE(strong->pathIsFree(calmPlan.waypoints, radius)); // it ends where the strong belief has net
    planner->setWorld(strong);
    EXPECT_EQ(planner->world().get(), strong.get());
    const global::PlanResult strongPlan = planner->plan(request);
    EXPECT_FALSE(strongPlan.usable());
    EXPECT_EQ(strongPlan.status, global::PlanStatus::InvalidGoal) << strongPlan.message;
    planner->setWorld(calm);
    EXPECT_TRUE(planner->plan(request).usable());
    EXPECT_THROW(planner->setWorld(nullptr), std::invalid_argument);

    // The local planner: a path towards the goal, refused in the strong belief once handed it.
    local::LocalPlannerSettings settings;
    settings.vehicleRadius = radius;
    settings.speed = 1.0;
    settings.deterministic = true;
    std::unique_ptr<local::LocalPlanner> nmpc = planners::localPlanners().create("nmpc", calm, settings);
    ASSERT_TRUE(nmpc);
    // The nearest point in from the goal that is free in the strong belief too (the horizon reaches the goal).
    Vec3 near = *goal;
    while (strong->clearance(near, radius).clearance < 0.5 && near.x() < 0.0)
        near.x() += 0.25;
    ASSERT_GT(strong->clearance(near, radius).clearance, 0.5);
    ASSERT_LT((near - *goal).norm(), 8.0);
    nmpc->setReference({near, *goal});
    local::LocalPlanRequest cycle;
    cycle.position = near;
    const local::LocalPlanResult calmCycle = nmpc->plan(cycle);
    ASSERT_GE(calmCycle.path.size(), 2u);
    double deepest = std::numeric_limits<double>::infinity();
    for (const Vec3 &p : calmCycle.path)
        deepest = std::min(deepest, strong->clearance(p, radius).clearance);
    EXPECT_LT(deepest, 0.0); // the calm plan goes where the strong belief has net
    nmpc->setWorld(strong);
    nmpc->setReference({near, *goal});
    const local::LocalPlanResult strongCycle = nmpc->plan(cycle);
    for (const Vec3 &p : strongCycle.path)
        EXPECT_GE(strong->clearance(p, radius).clearance, 0.0) << local::toString(strongCycle.status);
    EXPECT_THROW(nmpc->setWorld(nullptr), std::invalid_argument);
}

TEST(NetBelief, TheEstimatesErrorGrowsWithTheNoiseAndTheGusts)
{
    CurrentEstimator e;
    e.noise = 0.02;
    const double quiet = currentEstimateError(e, std::nullopt, 0.2);
    // 3 sigma of a first-order filter's noise: 0.02 sqrt(k / (2 - k)), k = 1 - exp(-1 / 25).
    const double k = 1.0 - std::exp(-1.0 / 25.0);
    EXPECT_NEAR(quiet, 3.0 * 0.02 * std::sqrt(k / (2.0 - k)), 1e-12);
    const environment::GaussMarkovVariation gusts{0.02, 60.0, 1};
    const double gusty = currentEstimateError(e, gusts, 0.2);
    EXPECT_GT(gusty, quiet);
    // The filter's lag behind the gusts, sigma^2 tau_f / (tau_f + tau_g), and a cycle's change.
    const double lag = 0.02 * std::sqrt(5.0 / 65.0 + 1.0 - std::exp(-0.4 / 60.0));
    EXPECT_NEAR(gusty, 3.0 * std::hypot(0.02 * std::sqrt(k / (2.0 - k)), lag), 1e-12);
    e.noise = 0.0;
    EXPECT_EQ(currentEstimateError(e, std::nullopt, 0.2), 0.0);
}

TEST(NetBelief, AMissionPlansOnEachVehiclesOwnBeliefAndTheEnvelopeStaysSelectable)
{
    std::ifstream file(std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/case7_upstream_wall.yaml");
    std::stringstream text;
    text << file.rdbuf();
    const std::string own = text.str();
    const std::string net = "net: {solidity: 0.25, sinker_weight_n: 40000}";
    ASSERT_NE(own.find(net), std::string::npos);
    std::string shared = own;
    shared.replace(shared.find(net), net.size(), "net: {solidity: 0.25, sinker_weight_n: 40000, belief: envelope}");
    MissionOptions options;
    options.deterministic = true;
    const LoadResult a = loadScenarioText(own, "case7.yaml");
    const LoadResult b = loadScenarioText(shared, "case7_envelope.yaml");
    ASSERT_TRUE(a.ok() && b.ok()) << a.errorText() << b.errorText();
    const MissionResult estimate = runMission(*a.scenario, options);
    const MissionResult envelope = runMission(*b.scenario, options);
    for (const MissionResult *r : {&estimate, &envelope})
    {
        ASSERT_TRUE(r->net.has_value());
        EXPECT_TRUE(r->success) << r->failure;
        EXPECT_FALSE(r->vehicles.front().collided); // against the true net
    }
    EXPECT_EQ(estimate.net->belief, environment::NetBeliefMode::CurrentEstimate);
    EXPECT_EQ(envelope.net->belief, environment::NetBeliefMode::Envelope);
    // Its own belief: around what it estimated of the 0.35 m/s current (gusts of 0.01 m/s), and no
    // more of the cage given up than the envelope over the mission. Calibrated (the default), case
    // 7's net is held at its half-radius limit at every speed of either, one shape, so the two give
    // up the same (the mechanical model's own belief gives up less: TwoVehicles... above).
    const auto &ownBelief = estimate.vehicles.front().netBelief;
    ASSERT_TRUE(ownBelief.has_value());
    EXPECT_GE(ownBelief->speeds.low, 0.35 - 0.03 - 1e-9);
    EXPECT_LE(ownBelief->speeds.high, 0.35 + 0.03 + 1e-9);
    EXPECT_LT(ownBelief->speeds.high - ownBelief->speeds.low, 0.06 - 1e-9);
    EXPECT_LE(ownBelief->lossMean, ownBelief->lossMax + 1e-12); // a mean of equal losses may round up
    EXPECT_DOUBLE_EQ(estimate.net->plannedLossMax, ownBelief->lossMax);
    EXPECT_NEAR(estimate.net->plannedLossMax, envelope.net->plannedLossMax, 1e-9);
    EXPECT_FALSE(envelope.vehicles.front().netBelief.has_value());
    EXPECT_DOUBLE_EQ(envelope.net->plannedLossMean, envelope.net->plannedLossMax);
}

// A vehicle inside the safety margin of a deforming net may always leave it. The plan check
// measures where the vehicle is as it measures the segments: a deformed net's sphere tracing
// keeps 1 mm below the point's clearance, so measured at the point, every plan away from the net
// was refused by that millimetre, and a vehicle the believed net had moved onto stayed there
// (a tide rising from 0.1 to 0.35 m/s, its belief rebuilt as it rose).
TEST(PlanCheck, APlanAwayFromADeformingNetIsAcceptedInsideTheMargin)
{
    const WorldPtr world = World::create(netWorld());
    ASSERT_TRUE(world->netDeforms());
    local::LocalPlannerSettings s;
    s.deterministic = true;
    s.vehicleRadius = 0.5;
    s.safetyMargin = 0.2;
    // On the upstream side at 10 m, 0.05 m from the net: inside half the margin.
    const auto net = [&](double x)
    { return world->clearance(Vec3(x, 0, 10), s.vehicleRadius, 0.0, environment::kScopeNet).clearance; };
    double inside = 0.0, outside = -20.0;
    for (int i = 0; i < 60; ++i)
        (net(0.5 * (inside + outside)) > 0.05 ? inside : outside) = 0.5 * (inside + outside);
    local::LocalPlanRequest request;
    request.position = Vec3(inside, 0, 10);
    ASSERT_NEAR(net(inside), 0.05, 1e-3);
    const local::PlanCheckResult away =
        local::checkPlan(*world, {request.position, request.position + Vec3(1, 0, 0)}, request, s);
    EXPECT_TRUE(away.staticFree) << away.reason;
    const local::PlanCheckResult along = local::checkPlan(*world, {request.position}, request, s);
    EXPECT_TRUE(along.staticFree) << along.reason; // holding where it is does not get closer either
    const local::PlanCheckResult towards =
        local::checkPlan(*world, {request.position, request.position - Vec3(0.3, 0, 0)}, request, s);
    EXPECT_FALSE(towards.staticFree);
}

// The planners measure a belief of a deforming net first-order (fast), which near a strongly
// deformed side wall says more than the distance to the belief's surface. The plan check, the
// gate every plan passes, measures the belief exactly on its tables' surface, so a plan the
// first-order distance lets come within half the safety margin of the net is refused. Found on
// the calibrated net (the default): a 20 x 15 m cage in 0.3 m/s, held at its half-radius limit,
// its side walls swept downstream.
TEST(PlanCheck, MeasuresABeliefOfADeformedNetExactlyWhereTheFirstOrderDistanceSaysMore)
{
    environment::WorldDescription d = netWorld();
    d.cage->net->calibration = environment::NetCalibration::FullScale;
    d.netView = environment::NetView::Envelope;
    d.netEnvelopeSpanS = 120.0;
    const WorldPtr world = World::create(d);
    ASSERT_TRUE(world->netDeforms());
    local::LocalPlannerSettings s;
    s.deterministic = true;
    s.vehicleRadius = 0.5;
    s.safetyMargin = 0.2; // the check asks 0.1 m
    const unsigned firstOrder = environment::kScopeNet, exact = firstOrder | environment::kScopeExactNet;
    // Along rays from the axis at the side walls: the point where the first-order distance says
    // 0.15 m (more than the check asks); refused where the exact one says less than 0.1 m.
    int refused = 0, accepted = 0;
    for (double azimuth = 60.0; azimuth <= 120.0; azimuth += 5.0)
    {
        for (const double depth : {4.0, 6.0, 8.0, 9.0}) // the bottom's centre is at 11.5 m
        {
            const Vec3 direction(std::cos(azimuth * M_PI / 180.0), std::sin(azimuth * M_PI / 180.0), 0.0);
            const auto net = [&](double rho, unsigned scope)
            { return world->clearance(rho * direction + Vec3(0, 0, depth), s.vehicleRadius, 0.0, scope).clearance; };
            double inside = 0.0, outside = 25.0;
            if (net(inside, firstOrder) < 0.15)
                continue;
            for (int i = 0; i < 50; ++i)
                (net(0.5 * (inside + outside), firstOrder) > 0.15 ? inside : outside) = 0.5 * (inside + outside);
            const Vec3 end = inside * direction + Vec3(0, 0, depth);
            local::LocalPlanRequest request;
            request.position = end - 2.0 * direction; // 2 m further in
            ASSERT_GT(net(inside - 2.0, exact), 0.5);
            // The first-order tracing of the segment says it keeps 0.1 m: the planners' view.
            ASSERT_GE(world->segmentClearance(request.position, end, s.vehicleRadius, firstOrder).clearance, 0.1);
            const local::PlanCheckResult check = local::checkPlan(*world, {request.position, end}, request, s);
            if (net(inside, exact) < 0.1 - 1e-3)
            {
                ++refused;
                EXPECT_FALSE(check.staticFree) << "azimuth " << azimuth << " depth " << depth;
                EXPECT_NE(check.reason.find("net"), std::string::npos) << check.reason;
            }
            else if (net(inside, exact) > 0.1 + 2e-3)
            {
                ++accepted;
                EXPECT_TRUE(check.staticFree) << check.reason;
            }
        }
    }
    EXPECT_GE(refused, 5); // 11 of the 52 rays; the exact clearance down to -0.23 m there
    EXPECT_GE(accepted, 1);
}

// A route that starts closer to the net the vehicle believes in than the global planner's
// clearance steps inward first. In the default mission in a deforming net with 1,000 fish, the
// approximate path to leg 1's viewpoint ended 0.195 m from the believed net (the clearance is
// 0.2 m), and the leg failed on that: "invalid start". Stepping inward, the leg fails for its
// own reason, which is the right one: its goal lies where the vehicle believes the net is. The
// net is the mechanical model this was found on (the default, full_scale, puts that goal inside
// the true net, which the loader refuses).
TEST(NetBelief, ARouteCloserToTheBelievedNetThanTheClearanceStepsInwardFirst)
{
    std::ifstream file(std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/default_inspection.yaml");
    std::stringstream text;
    text << file.rdbuf();
    std::string yaml = text.str();
    const std::string cage = "cage: {center: [0, 0], radius: 20, depth: 20, net_clearance: 1.0}";
    ASSERT_NE(yaml.find(cage), std::string::npos);
    yaml.replace(yaml.find(cage), cage.size(),
                 "cage: {center: [0, 0], radius: 20, depth: 20, net_clearance: 1.0, net: {solidity: 0.25, "
                 "sinker_weight_n: 40000, calibration: mechanical}}\n  fish: {count: 1000, body_length: 0.5, "
                 "speed_bl_s: 0.6, depth: [2, 12], reaction_distance: 3.0}");
    const LoadResult loaded = loadScenarioText(yaml, "default_net_fish.yaml");
    ASSERT_TRUE(loaded.ok()) << loaded.errorText();
    MissionOptions options;
    options.deterministic = true;
    const MissionResult result = runMission(*loaded.scenario, options);
    const VehicleOutcome &v = result.vehicles.front();
    EXPECT_FALSE(v.collided) << v.collisionDetail; // against the true net
    ASSERT_EQ(v.goals.size(), 3u);
    EXPECT_TRUE(v.goals[0].reached);
    EXPECT_TRUE(v.goals[2].reached);
    EXPECT_EQ(v.goals[1].reason, FailureReason::GlobalPlanningFailed);
    EXPECT_EQ(v.goals[1].detail.find("invalid start"), std::string::npos) << v.goals[1].detail;
    EXPECT_NE(v.goals[1].detail.find("invalid goal"), std::string::npos) << v.goals[1].detail;
    const bool stepped =
        std::any_of(result.events.begin(), result.events.end(),
                    [](const MissionEvent &e) { return e.detail.find("the route steps") != std::string::npos; });
    EXPECT_TRUE(stepped);
}

// The route is checked again whenever the vehicle's belief of the net changes. A tide rising from
// 0.1 to 0.35 m/s moves the believed upstream wall (the vehicle's estimate and 120 s of forecast)
// onto the end of a route along it: the leg is replanned at that rebuild, and its goal, now
// inside the believed net, is refused then with its reason. Without the check the vehicle flew on
// a route through its believed net until the stuck rule replanned.
TEST(NetBelief, TheRouteIsCheckedAgainWhenTheBeliefChanges)
{
    const std::string yaml = R"(format: auvplan-scenario/1
name: belief_route_check
vehicle: {radius: 0.5, speed: 0.12, model: bluerov2_heavy}
planner: {horizon: 12, step: 1.0, rate_hz: 5.0, global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 7}}
world:
  current: {velocity: [0.1, 0.0, 0.0], tidal: {amplitude: 0.25, period_s: 1200, phase: 0.0}}
  bounds: {min: [-21, -21, 0], max: [24, 21, 21]}
  cage: {center: [0, 0], radius: 20, depth: 20, net_clearance: 1.0, net: {solidity: 0.25, sinker_weight_n: 40000, calibration: mechanical}}
vehicles:
  - {name: auv1, start: [-10.0, -6.0, 10.0], goals: [[-10.0, 6.0, 10.0]]}
limits: {time_s: 600, goal_tolerance: 0.5}
)";
    const LoadResult loaded = loadScenarioText(yaml, "belief_route_check.yaml");
    ASSERT_TRUE(loaded.ok()) << loaded.errorText();
    MissionOptions options;
    options.deterministic = true;
    const MissionResult result = runMission(*loaded.scenario, options);
    const auto check = std::find_if(result.events.begin(), result.events.end(),
                                    [](const MissionEvent &e)
                                    { return e.detail.find("into the rest of its route") != std::string::npos; });
    ASSERT_NE(check, result.events.end());
    EXPECT_EQ(check->type, EventType::Replan);
    // At a rebuild of the belief, not after the stuck rule's 8 s.
    EXPECT_TRUE(std::any_of(result.events.begin(), result.events.end(),
                            [&](const MissionEvent &e)
                            { return e.type == EventType::NetBelief && e.time == check->time; }));
    const VehicleOutcome &v = result.vehicles.front();
    EXPECT_FALSE(v.collided) << v.collisionDetail;
    ASSERT_EQ(v.goals.size(), 1u);
    EXPECT_FALSE(v.goals[0].reached);
    EXPECT_EQ(v.goals[0].reason, FailureReason::GlobalPlanningFailed);
    EXPECT_NE(v.goals[0].detail.find("invalid goal"), std::string::npos) << v.goals[0].detail;
    EXPECT_DOUBLE_EQ(v.goals[0].time, check->time);
}

} // namespace auvplan::mission
