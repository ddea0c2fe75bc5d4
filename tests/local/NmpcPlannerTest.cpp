// The assembled NMPC cycle (thesis Algorithm 5 without its loop, Figure 6) and the
// receding-horizon behaviour, the fallback chain, culling and vehicle limits.
#include "local/NmpcPlanner.h"

#include "dynamics/TranslationalModel.h"
#include "dynamics/VehicleParameters.h"
#include "local/IpoptSolver.h"
#include "local/PlanCheck.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace auvplan::local
{
namespace
{
using environment::Box;
using environment::Sphere;
using environment::WorldDescription;

/// Settings for tests: no wall-clock deadline, so results do not depend on machine load
/// (the deadline itself is tested in IpoptSolverTest).
LocalPlannerSettings testSettings()
{
    LocalPlannerSettings s;
    s.deterministic = true;
    return s;
}

/// A BlueROV2 Heavy under the dynamic formulation at @p speed.
LocalPlannerSettings dynamicSettings(double speed)
{
    LocalPlannerSettings s = testSettings();
    s.model = PlanningModel::Dynamic;
    s.dynamics = dynamics::translationalModel(dynamics::blueRov2Heavy(), std::nullopt);
    s.speed = speed;
    return s;
}

environment::WorldPtr worldWith(std::vector<environment::StaticShape> obstacles,
                                std::vector<environment::MovingObstacle> moving = {})
{
    WorldDescription d;
    d.bounds = {Vec3(-5, -10, 0), Vec3(40, 10, 10)};
    d.obstacles = std::move(obstacles);
    d.movingObstacles = std::move(moving);
    return environment::World::create(std::move(d));
}

struct RunResult
{
    bool reached{false};
    double minStaticClearance{1e9};
    double minMovingDistance{1e9}; ///< centre distance minus radii, true motion
    int cycles{0};
    int iterations{0};
    int fallbacks{0};
    double maxTurn{0.0};
    double maxClimb{0.0};
};

/// Receding horizon: plan, fly 1/fz along the plan, repeat (the mission issue's loop, minimal).
RunResult fly(LocalPlanner &planner, const environment::World &world, Vec3 x, const Vec3 &goal, double timeLimit,
              bool knownMotion = true, const Path &reference = {})
{
    const LocalPlannerSettings &s = planner.settings();
    planner.setReference(reference.empty() ? Path{x, goal} : reference);
    RunResult out;
    double t = 0.0;
    const double dt = s.cyclePeriod();
    std::optional<Vec3> heading;
    while (t < timeLimit)
    {
        if ((x - goal).norm() < 0.3)
        {
            out.reached = true;
            break;
        }
        LocalPlanRequest request;
        request.time = t;
        request.position = x;
        request.heading = heading;
        for (std::size_t j = 0; j < world.movingObstacles().size(); ++j)
        {
            const auto &m = world.movingObstacles()[j];
            MovingObstacleEstimate e;
            e.id = static_cast<int>(j);
            e.radius = m.radius;
            e.position = m.motion.position(t);
            e.velocity = m.motion.velocity(t);
            e.observedAt = t;
            e.knownMotion = knownMotion ? &m.motion : nullptr;
            request.movingObstacles.push_back(e);
        }
        const LocalPlanResult r = planner.plan(request);
        ++out.cycles;
        out.iterations += r.iterations;
        out.fallbacks += r.isFallback() ? 1 : 0;
        out.maxTurn = std::max(out.maxTurn, maxTurnAngle(r.path, 0.2));
        out.maxClimb = std::max(out.maxClimb, maxClimbAngle(r.path, 1e-3));
        const Polyline line(r.path);
        // Fly in small steps and measure with the true world.
        for (int k = 1; k <= 10; ++k)
        {
            const double tau = t + dt * k / 10.0;
            const Vec3 p = line.pointAt(s.speed * dt * k / 10.0);
            out.minStaticClearance =
                std::min(out.minStaticClearance,
                         world.clearance(p, s.vehicleRadius, tau, environment::kScopeObstacles).clearance);
            for (const auto &m : world.movingObstacles())
                out.minMovingDistance =
                    std::min(out.minMovingDistance, (p - m.motion.position(tau)).norm() - m.radius - s.vehicleRadius);
        }
        const Vec3 next = line.pointAt(s.speed * dt);
        if ((next - x).norm() > 1e-6)
            heading = (next - x).normalized();
        x = next;
        t += dt;
    }
    return out;
}

/// A solver that always returns what it is told.
class ScriptedSolver final : public NlpSolver
{
public:
    ScriptedSolver(SolverStatus status, bool returnGuess)
      : status_(status)
      , returnGuess_(returnGuess)
    {
    }
    std::string name() const override { return "scripted"; }
    SolveReport solve(const NmpcProblem &problem, const SolveOptions &) override
    {
        ++calls;
        SolveReport r;
        r.status = status_;
        if (returnGuess_)
        {
            r.x.resize(static_cast<std::size_t>(problem.numVariables()));
            problem.initialPoint(r.x.data());
            r.maxViolation = problem.maxViolation(r.x.data());
        }
        return r;
    }
    int calls{0};

private:
    SolverStatus status_;
    bool returnGuess_;
};
/// Ipopt, except that the calls listed in @p failing report a restoration failure.
class FlakySolver final : public NlpSolver
{
public:
    explicit FlakySolver(std::set<int> failing)
      : failing_(std::move(failing))
    {
    }
    std::string name() const override { return "flaky"; }
    SolveReport solve(const NmpcProblem &problem, const SolveOptions &options) override
    {
        if (failing_.count(call_++))
        {
            SolveReport r;
            r.status = SolverStatus::NoConvergence;
            return r;
        }
        return ipopt_.solve(problem, options);
    }

private:
    std::set<int> failing_;
    int call_{0};
    IpoptSolver ipopt_;
};
} // namespace

TEST(NmpcPlanner, WarmStartIsDroppedAfterAFailure)
{
    const auto world = worldWith({Sphere{Vec3(6, 0.1, 3), 1.5}});
    LocalPlannerSettings s = testSettings();
    // Call 0: cycle 0 (cold). Call 1: cycle 1 warm, fails; call 2: its cold re-solve.
    NmpcPlanner planner(world, s, NmpcOptions{}, std::make_unique<FlakySolver>(std::set<int>{1}));
    planner.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
    std::vector<bool> warm;
    std::vector<LocalPlanStatus> statuses;
    Vec3 x(0, 0, 3);
    for (int cycle = 0; cycle < 4; ++cycle)
    {
        LocalPlanRequest request;
        request.time = 0.2 * cycle;
        request.position = x;
        const LocalPlanResult r = planner.plan(request);
        ASSERT_TRUE(planner.lastContext());
        warm.push_back(planner.lastContext()->warm);
        statuses.push_back(r.status);
        x = Polyline(r.path).pointAt(0.2);
    }
    EXPECT_FALSE(warm[0]);
    EXPECT_TRUE(warm[1]);
    EXPECT_EQ(statuses[1], LocalPlanStatus::PreviousPlan); // the fallback after the failure
    EXPECT_FALSE(warm[2]);                                 // no warm start from a failed cycle
    EXPECT_TRUE(warm[3]);
}

TEST(NmpcPlanner, ObstacleOnTheStraightPathIsAvoided)
{
    // Figure 6: an obstacle across the straight path to the goal.
    const auto world = worldWith({Sphere{Vec3(6, 0.1, 3), 1.5}});
    LocalPlannerSettings s = testSettings();
    NmpcPlanner planner(world, s);
    planner.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
    LocalPlanRequest request;
    request.position = Vec3(0, 0, 3);
    const LocalPlanResult r = planner.plan(request);
    ASSERT_EQ(r.status, LocalPlanStatus::Optimal) << r.reason;
    ASSERT_TRUE(planner.lastCycle().solverStatus.has_value());
    EXPECT_TRUE(isConverged(*planner.lastCycle().solverStatus));
    EXPECT_FALSE(planner.lastCycle().backendStatus.empty());
    EXPECT_GE(r.solves, 1);
    const PlanCheckResult check = checkPlan(*world, r.path, request, s);
    EXPECT_TRUE(check.ok()) << check.reason;
    EXPECT_GE(check.staticClearance, s.safetyMargin - 1e-3);
    EXPECT_EQ(r.path.front(), request.position);
    EXPECT_EQ(planner.lastCycle().obstaclesConsidered, 1);
}

TEST(NmpcPlanner, FreeWaterNeedsNoSolver)
{
    const auto world = worldWith({Sphere{Vec3(20, 8, 3), 1.0}});
    NmpcPlanner planner(world, testSettings());
    planner.setReference({Vec3(0, 0, 3), Vec3(30, 0, 3)});
    LocalPlanRequest request;
    request.position = Vec3(0, 0, 3);
    const LocalPlanResult r = planner.plan(request);
    EXPECT_EQ(r.status, LocalPlanStatus::ClosedForm);
    EXPECT_EQ(r.solves, 0);
    ASSERT_EQ(r.path.size(), 11u);
    EXPECT_TRUE(r.path.back().isApprox(Vec3(10, 0, 3)));
}

TEST(NmpcPlanner, HorizonEndInsideAnObstacleIsExtended)
{
    // N = 10 at |k| = 1 puts x_N at x = 10, inside the sphere: it moves past it (Figure 4).
    const auto world = worldWith({Sphere{Vec3(10, 0, 3), 1.5}});
    NmpcPlanner planner(world, testSettings());
    planner.setReference({Vec3(0, 0, 3), Vec3(30, 0, 3)});
    LocalPlanRequest request;
    request.position = Vec3(0, 0, 3);
    const LocalPlanResult r = planner.plan(request);
    EXPECT_GE(planner.lastCycle().horizonExtension, 2);
    ASSERT_TRUE(planner.lastContext());
    EXPECT_GT(world->clearance(planner.lastContext()->end, 0.5).clearance, 0.0);
    EXPECT_FALSE(r.isFallback()) << r.reason;
}

TEST(NmpcPlanner, RecedingHorizonThroughClutterReachesTheGoal)
{
    // The nine spheres of case study A.1.
    const auto world = worldWith({Sphere{Vec3(18, -1, 4.5), 2}, Sphere{Vec3(10, 0, 1.8), 1.5}, Sphere{Vec3(6, 1, 3), 1},
                                  Sphere{Vec3(5, 4, 4), 2}, Sphere{Vec3(5, -4, 4), 2}, Sphere{Vec3(25, 4, 4), 2},
                                  Sphere{Vec3(25, -4, 4), 2}, Sphere{Vec3(15, 4, 2), 1}, Sphere{Vec3(15, -4, 2), 1}});
    NmpcPlanner planner(world, testSettings());
    const RunResult run = fly(planner, *world, Vec3(0, 0, 1), Vec3(29, 0, 6), 120.0);
    EXPECT_TRUE(run.reached);
    EXPECT_GT(run.minStaticClearance, 0.0);
    EXPECT_EQ(run.fallbacks, 0);
}

TEST(NmpcPlanner, MovingObstacleOnACollisionCourseIsAvoided)
{
    // Crosses the straight path at x = 10 exactly when the vehicle would be there.
    const environment::MotionModel crossing(environment::ConstantVelocityMotion{Vec3(10, -10, 3), Vec3(0, 1, 0)});
    const auto world = worldWith({}, {environment::MovingObstacle{1.0, crossing}});
    for (const bool known : {true, false})
    {
        NmpcPlanner planner(world, testSettings());
        const RunResult run = fly(planner, *world, Vec3(0, 0, 3), Vec3(25, 0, 3), 120.0, known);
        EXPECT_TRUE(run.reached) << "known motion " << known;
        EXPECT_GT(run.minMovingDistance, 0.0) << "known motion " << known;
    }
    // Without prediction it would have hit it: the straight run at 1 m/s meets it at t = 10.
    EXPECT_LT((Vec3(10, 0, 3) - crossing.position(10.0)).norm(), 1.5);
}

TEST(NmpcPlanner, WarmStartSavesIterations)
{
    const auto world = worldWith({Sphere{Vec3(8, 0.3, 3), 1.5}, Sphere{Vec3(16, -0.4, 3), 1.5}});
    NmpcOptions cold;
    cold.warmStart = false;
    NmpcPlanner warmPlanner(world, testSettings());
    NmpcPlanner coldPlanner(world, testSettings(), cold);
    const RunResult warm = fly(warmPlanner, *world, Vec3(0, 0, 3), Vec3(25, 0, 3), 60.0);
    const RunResult coldRun = fly(coldPlanner, *world, Vec3(0, 0, 3), Vec3(25, 0, 3), 60.0);
    ASSERT_TRUE(warm.reached);
    ASSERT_TRUE(coldRun.reached);
    EXPECT_LT(warm.iterations, coldRun.iterations);
}

TEST(NmpcPlanner, CullingKeepsTheNlpIndependentOfWorldSize)
{
    std::vector<environment::StaticShape> near{Sphere{Vec3(6, 0.2, 3), 1.5}};
    std::vector<environment::StaticShape> many = near;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 10000; ++i) // far away from the horizon
        many.emplace_back(Sphere{Vec3(25 + 15 * u(rng), -10 + 20 * u(rng), 10 * u(rng)), 0.3});
    const auto small = worldWith(near);
    const auto big = worldWith(many);
    LocalPlanRequest request;
    request.position = Vec3(0, 0, 3);
    NmpcPlanner a(small, testSettings());
    NmpcPlanner b(big, testSettings());
    a.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
    b.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
    const LocalPlanResult ra = a.plan(request);
    const LocalPlanResult rb = b.plan(request);
    EXPECT_EQ(a.lastCycle().obstaclesConsidered, b.lastCycle().obstaclesConsidered);
    EXPECT_EQ(a.lastCycle().constraints, b.lastCycle().constraints);
    EXPECT_EQ(ra.path.size(), rb.path.size());
    // The thesis's formulation as written would put all 10,001 into the NLP.
    ASSERT_TRUE(b.lastContext());
    EXPECT_EQ(b.buildProblem(*b.lastContext(), NmpcOptions::thesis()).obstacles.size(), 10001u);
}

TEST(NmpcPlanner, EverySolverFailureFallsBackWithoutCollision)
{
    const auto world = worldWith({Sphere{Vec3(5, 0, 3), 1.5}});
    LocalPlannerSettings s = testSettings();
    for (int code = 0; code <= static_cast<int>(SolverStatus::InvalidInput); ++code)
    {
        const auto status = static_cast<SolverStatus>(code);
        for (const bool returnGuess : {false, true})
        {
            auto solver = std::make_unique<ScriptedSolver>(status, returnGuess);
            NmpcPlanner planner(world, s, NmpcOptions{}, std::move(solver));
            planner.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
            LocalPlanRequest request;
            request.position = Vec3(0, 0, 3);
            const LocalPlanResult r = planner.plan(request);
            // The initial guess goes straight through the sphere: whatever the solver says,
            // the plan handed out is statically free.
            const PlanCheckResult check = checkPlan(*world, r.path, request, s);
            EXPECT_TRUE(check.staticFree) << toString(status) << ": " << check.reason;
            EXPECT_TRUE(r.isFallback()) << toString(status);
            EXPECT_FALSE(r.reason.empty());
        }
    }
}

TEST(NmpcPlanner, HoldsWhenNothingElseIsSafeAndEvadesWhenHoldingIsNot)
{
    // Walled in: the only free motion is none.
    const auto world = worldWith({Box{Vec3(1, -10, 0), Vec3(2, 10, 10)}});
    LocalPlannerSettings s = testSettings();
    NmpcPlanner planner(world, s, NmpcOptions{}, std::make_unique<ScriptedSolver>(SolverStatus::NoConvergence, false));
    planner.setReference({Vec3(0, 0, 3), Vec3(0.2, 0, 3)});
    LocalPlanRequest request;
    request.position = Vec3(0, 0, 3);
    LocalPlanResult r = planner.plan(request);
    EXPECT_TRUE(checkPlan(*world, r.path, request, s).staticFree);

    // Something is coming at the vehicle: holding is not safe, it moves away.
    MovingObstacleEstimate threat;
    threat.radius = 1.0;
    threat.position = Vec3(-4, 0, 3);
    threat.velocity = Vec3(1.5, 0, 0);
    request.movingObstacles = {threat};
    NmpcPlanner evading(worldWith({}), s, NmpcOptions{},
                        std::make_unique<ScriptedSolver>(SolverStatus::NoConvergence, false));
    evading.setReference({Vec3(0, 0, 3), Vec3(0.1, 0, 3)});
    r = evading.plan(request);
    EXPECT_EQ(r.status, LocalPlanStatus::Evade) << r.reason;
    EXPECT_GT(predictedClearance(r.path, 0.0, s.speed, request.movingObstacles, s.vehicleRadius, 0.05, s.commitTime),
              0.0);
}

// station_lookahead (dynamic formulation): a vehicle holding at its goal steps aside from a
// school that will pass through it in 5 s, not only once it is within the 2 s commit time; the
// kinematic formulation (and station_lookahead 0) holds until then.
TEST(NmpcPlanner, HoldingStepsAsideFromWhatWillComeWithinTheStationLookahead)
{
    const auto world = worldWith({});
    const LocalPlannerSettings s = dynamicSettings(0.4);
    LocalPlanRequest request;
    request.position = Vec3(10, 0, 5);
    MovingObstacleEstimate school;
    school.radius = 1.2;
    school.position = Vec3(4.5, 0, 5); // 5.5 m away at 1.1 m/s: through the vehicle in 5 s
    school.velocity = Vec3(1.1, 0, 0);
    request.movingObstacles = {school};
    const auto planAt = [&](const LocalPlannerSettings &settings, double lookahead)
    {
        NmpcOptions o;
        o.stationLookahead = lookahead;
        NmpcPlanner planner(world, settings, o);
        planner.setReference({request.position});
        return planner.plan(request);
    };
    const LocalPlanResult aside = planAt(s, 6.0);
    EXPECT_EQ(aside.status, LocalPlanStatus::Evade) << aside.reason;
    EXPECT_NE(aside.reason.find("stepping aside"), std::string::npos) << aside.reason;
    ASSERT_GE(aside.path.size(), 2u);
    // Out of the school's line, more clearance over the look-ahead than holding has.
    const double holding =
        predictedClearance(Path{request.position}, 0.0, s.speed, request.movingObstacles, s.vehicleRadius, 0.05, 6.0);
    EXPECT_GT(predictedClearance(aside.path, 0.0, aside.speed, request.movingObstacles, s.vehicleRadius, 0.05, 6.0),
              holding);
    EXPECT_EQ(planAt(s, 0.0).status, LocalPlanStatus::ClosedForm);
    LocalPlannerSettings kinematic = testSettings();
    kinematic.speed = 0.4;
    EXPECT_EQ(planAt(kinematic, 6.0).status, LocalPlanStatus::ClosedForm);
}

// prediction_spread (dynamic formulation): a school overtaking the vehicle 2.3 m to the side
// clears the point prediction by more than the margin, so without the spread the plan is the
// straight line; with it the school's radius has grown by 1 m when it comes alongside, and the
// plan moves out of the cone by what the grown radius needs.
TEST(NmpcPlanner, ThePredictionSpreadKeepsFarFuturePredictionsAtADistance)
{
    const auto world = worldWith({});
    const LocalPlannerSettings s = dynamicSettings(0.4);
    LocalPlanRequest request;
    request.position = Vec3(0, 0, 5);
    MovingObstacleEstimate school;
    school.radius = 1.0;
    school.position = Vec3(-4, 2.3, 5); // alongside the vehicle at t = 6.7 s
    school.velocity = Vec3(1.0, 0, 0);
    request.movingObstacles = {school};
    const auto planWith = [&](double spread)
    {
        NmpcOptions o;
        o.predictionSpread = spread;
        o.speedMargin = 0.0; // the spread alone
        NmpcPlanner planner(world, s, o);
        planner.setReference({request.position, Vec3(12, 0, 5)});
        return planner.plan(request);
    };
    const auto offset = [](const Path &p)
    {
        double most = 0.0;
        for (const Vec3 &x : p)
            most = std::max(most, -x.y());
        return most;
    };
    const LocalPlanResult point = planWith(0.0);
    const LocalPlanResult grown = planWith(0.25);
    ASSERT_FALSE(point.isFallback()) << point.reason;
    ASSERT_FALSE(grown.isFallback()) << grown.reason;
    EXPECT_LT(offset(point.path), 0.05);
    EXPECT_TRUE(point.predictedCollisions.empty());
    EXPECT_FALSE(grown.predictedCollisions.empty());
    // 2.3 - 1.0 - 1.0 (grown) - 0.5 (vehicle) leaves -0.2 m against a margin of 0.45 m.
    EXPECT_GT(offset(grown.path), 0.5);
    const double along = pathLength(grown.path) / grown.speed;
    EXPECT_GT(predictedClearance(grown.path, 0.0, grown.speed, request.movingObstacles, s.vehicleRadius, 0.05, along),
              predictedClearance(point.path, 0.0, point.speed, request.movingObstacles, s.vehicleRadius, 0.05, along) +
                  0.4);
}

// speed_margin (dynamic formulation): a school overtaking the vehicle 2.3 m to the side at 1 m/s
// clears the vehicle by 0.8 m, more than the 0.45 m margin, so without the speed margin the plan
// is the straight line; with 0.5 s of its speed (0.5 m) it does not, and the plan moves out by
// what the larger radius needs. A slow obstacle on the same line adds 0.05 m and changes nothing.
TEST(NmpcPlanner, TheSpeedMarginKeepsFastObstaclesFurtherAway)
{
    const auto world = worldWith({});
    const LocalPlannerSettings s = dynamicSettings(0.4);
    const auto planPast = [&](double margin, double obstacleSpeed)
    {
        LocalPlanRequest request;
        request.position = Vec3(0, 0, 5);
        MovingObstacleEstimate school;
        school.radius = 1.0;
        school.position = Vec3(-4.0 * obstacleSpeed, 2.3, 5); // alongside at t = 6.7 s
        school.velocity = Vec3(obstacleSpeed, 0, 0);
        request.movingObstacles = {school};
        NmpcOptions o;
        o.speedMargin = margin;
        NmpcPlanner planner(world, s, o);
        planner.setReference({request.position, Vec3(12, 0, 5)});
        const LocalPlanResult r = planner.plan(request);
        EXPECT_FALSE(r.isFallback()) << r.reason;
        double offset = 0.0;
        for (const Vec3 &x : r.path)
            offset = std::max(offset, -x.y());
        const double along = pathLength(r.path) / r.speed;
        return std::pair{
            offset, predictedClearance(r.path, 0.0, r.speed, request.movingObstacles, s.vehicleRadius, 0.05, along)};
    };
    const auto [straight, straightClearance] = planPast(0.0, 1.0);
    const auto [widened, widenedClearance] = planPast(0.5, 1.0);
    const auto [slow, slowClearance] = planPast(0.5, 0.1);
    EXPECT_LT(straight, 0.05);
    EXPECT_GT(widened, 0.1);
    EXPECT_GT(widenedClearance, straightClearance + 0.1);
    EXPECT_LT(slow, 0.05);
}

// The evade manoeuvre in a current: each direction is flown at the ground speed the vehicle
// makes that way. Across a 0.5 m/s current a BlueROV2 Heavy makes 0.37 m/s with it and 0.12
// m/s against it; stepping aside from a school coming head-on, it steps with the current.
TEST(NmpcPlanner, AnEvadeInACurrentGoesTheWayTheVehicleIsFast)
{
    const auto world = worldWith({});
    const LocalPlannerSettings s = dynamicSettings(0.4);
    NmpcPlanner planner(world, s);
    const Vec3 current(0, 0.5, 0);
    const double hold = 0.95 * planner.options().waterSpeedUse * s.dynamics->maxWaterSpeed;
    EXPECT_NEAR(planner.groundSpeedAlong(Vec3(0, -1, 0), current), hold - 0.5, 1e-9);
    EXPECT_NEAR(planner.groundSpeedAlong(Vec3(1, 0, 0), current), std::sqrt(hold * hold - 0.25), 1e-9);
    EXPECT_DOUBLE_EQ(planner.groundSpeedAlong(Vec3(0, 1, 0), current), 0.4); // the cruise speed at most

    LocalPlanRequest request;
    request.position = Vec3(10, 0, 5);
    request.current = current;
    MovingObstacleEstimate school;
    school.radius = 1.2;
    school.position = Vec3(14.5, 0, 5); // head-on at 1.1 m/s: through the vehicle in 4 s
    school.velocity = Vec3(-1.1, 0, 0);
    request.movingObstacles = {school};
    const auto speedAlong = [&](const Vec3 &u) { return planner.groundSpeedAlong(u, current); };
    const std::optional<Path> aside = evadePath(*world, request, s, speedAlong);
    ASSERT_TRUE(aside);
    const Vec3 d = aside->back() - aside->front();
    EXPECT_GT(d.y(), 0.5 * d.norm()); // with the current
    EXPECT_NEAR(d.norm(), speedAlong(d.normalized()) * 2.0 * s.commitTime, 1e-9);
    // Flown at the speed it really makes, it keeps more clearance than the way against the current.
    const Vec3 against = request.position + speedAlong(Vec3(0, -1, 0)) * 2.0 * s.commitTime * Vec3(0, -1, 0);
    EXPECT_GT(predictedClearance(*aside, 0.0, speedAlong(d.normalized()), request.movingObstacles, s.vehicleRadius,
                                 0.05, 2.0 * s.commitTime),
              predictedClearance(Path{request.position, against}, 0.0, speedAlong(Vec3(0, -1, 0)),
                                 request.movingObstacles, s.vehicleRadius, 0.05, 2.0 * s.commitTime));
}

// full_speed_evade (dynamic formulation): stepping aside from a school 2.75 times faster than
// the cruise speed is flown at the fastest ground speed the plans' share of the water speed
// gives that way, not at the cruise speed; it ends further from the school's line and keeps
// more clearance over the look-ahead than the same step aside at the cruise speed.
TEST(NmpcPlanner, AFullSpeedEvadeStepsAsideFasterThanTheCruiseSpeed)
{
    const auto world = worldWith({});
    const LocalPlannerSettings s = dynamicSettings(0.4);
    LocalPlanRequest request;
    request.position = Vec3(10, 0, 5);
    MovingObstacleEstimate school;
    school.radius = 1.2;
    school.position = Vec3(4.5, 0, 5); // through the vehicle in 5 s
    school.velocity = Vec3(1.1, 0, 0);
    request.movingObstacles = {school};
    const auto planWith = [&](bool full)
    {
        NmpcOptions o;
        o.fullSpeedEvade = full;
        NmpcPlanner planner(world, s, o);
        planner.setReference({request.position});
        const double hold = 0.95 * o.waterSpeedUse * s.dynamics->maxWaterSpeed;
        // Still water: the fastest is the plans' share of the water speed, every way.
        EXPECT_NEAR(planner.evadeSpeedAlong(Vec3(0, 1, 0), Vec3::Zero()), full ? hold : 0.4, 1e-9);
        return planner.plan(request);
    };
    const LocalPlanResult full = planWith(true);
    const LocalPlanResult cruise = planWith(false);
    ASSERT_EQ(full.status, LocalPlanStatus::Evade) << full.reason;
    ASSERT_EQ(cruise.status, LocalPlanStatus::Evade) << cruise.reason;
    EXPECT_GT(full.speed, 0.4 * 1.3);
    EXPECT_DOUBLE_EQ(cruise.speed, 0.4);
    const auto clearance = [&](const LocalPlanResult &r)
    { return predictedClearance(r.path, 0.0, r.speed, request.movingObstacles, s.vehicleRadius, 0.05, 6.0); };
    EXPECT_GT(clearance(full), clearance(cruise) + 0.3);
    // The kinematic formulation keeps to the cruise speed.
    LocalPlannerSettings kinematic = testSettings();
    kinematic.speed = 0.4;
    NmpcPlanner planner(world, kinematic);
    EXPECT_DOUBLE_EQ(planner.evadeSpeedAlong(Vec3(0, 1, 0), Vec3::Zero()), 0.4);
}

TEST(NmpcPlanner, VehicleLimitsAreRespected)
{
    const auto world = worldWith({Sphere{Vec3(8, 0.2, 3), 1.5}});
    LocalPlannerSettings s = testSettings();
    s.maxTurnAngle = 0.35;  // 20 degrees
    s.maxClimbAngle = 0.26; // 15 degrees
    NmpcPlanner planner(world, s);
    const RunResult run = fly(planner, *world, Vec3(0, 0, 3), Vec3(20, 0, 3), 60.0);
    EXPECT_TRUE(run.reached);
    EXPECT_GT(run.minStaticClearance, 0.0);
    EXPECT_LT(run.maxTurn, 0.35 + 1e-2);
    EXPECT_LT(run.maxClimb, 0.26 + 1e-2);
    // Unconstrained, the same detour turns harder.
    NmpcPlanner free(world, testSettings());
    const RunResult freeRun = fly(free, *world, Vec3(0, 0, 3), Vec3(20, 0, 3), 60.0);
    EXPECT_GT(freeRun.maxTurn, run.maxTurn);
}

TEST(NmpcPlanner, TheClimbLimitShapesTheWayOver)
{
    // A wall across the whole corridor, higher than the path clears: the vehicle must climb
    // over it, along a global path that does (1 m up over 1 m before the wall, as a global
    // planner that knows no climb limit would draw it). Unconstrained, the NMPC climbs steeper
    // than 15 degrees; limited, it never does.
    const auto world = worldWith({Box{Vec3(8, -10, 0), Vec3(10, 10, 3.4)}});
    const Path over{Vec3(0, 0, 3),      Vec3(6.5, 0, 3),  Vec3(7.5, 0, 4.2),
                    Vec3(10.5, 0, 4.2), Vec3(11.5, 0, 3), Vec3(20, 0, 3)};
    LocalPlannerSettings s = testSettings();
    s.maxClimbAngle = 0.26; // 15 degrees
    NmpcPlanner limited(world, s);
    const RunResult run = fly(limited, *world, Vec3(0, 0, 3), Vec3(20, 0, 3), 60.0, true, over);
    EXPECT_TRUE(run.reached);
    EXPECT_GT(run.minStaticClearance, 0.0);
    EXPECT_GT(run.maxClimb, 0.05); // it did climb
    EXPECT_LT(run.maxClimb, 0.26 + 1e-3);
    NmpcPlanner free(world, testSettings());
    const RunResult freeRun = fly(free, *world, Vec3(0, 0, 3), Vec3(20, 0, 3), 60.0, true, over);
    EXPECT_TRUE(freeRun.reached);
    EXPECT_GT(freeRun.maxClimb, 0.26 + 0.05);
}

/// The first plan from @p start at rest towards @p goal, and a flight there by a fresh planner.
struct ToAGoal
{
    LocalPlanRequest request;
    LocalPlanResult first;
    RunResult run;
};

ToAGoal planAndFly(const environment::WorldPtr &world, const LocalPlannerSettings &s, const Vec3 &start,
                   const Vec3 &goal)
{
    ToAGoal out;
    NmpcPlanner planner(world, s);
    planner.setReference({start, goal});
    out.request.position = start;
    out.first = planner.plan(out.request);
    NmpcPlanner flying(world, s);
    out.run = fly(flying, *world, start, goal, 60.0);
    return out;
}

TEST(NmpcPlanner, AGoalSteeperThanTheClimbLimitIsReachedRoundAnArc)
{
    // The last metre to a goal 1 m below and 1 m beside a vehicle at rest, with a climb limit of
    // 35 degrees: one step straight to it dives 45 degrees, which the plan check refuses, so the
    // vehicle held where it was. Now the horizon goes round, and each plan keeps to the limits.
    const auto world = worldWith({});
    for (const bool dynamic : {false, true})
    {
        LocalPlannerSettings s = dynamic ? dynamicSettings(0.4) : testSettings();
        s.maxTurnAngle = 1.05;
        s.maxClimbAngle = 0.61;
        const Vec3 start(10, 0, 4), goal(11, 0, 5);
        const ToAGoal to = planAndFly(world, s, start, goal);
        const LocalPlanResult &first = to.first;
        const RunResult &run = to.run;
        EXPECT_FALSE(first.isFallback()) << (dynamic ? "dynamic: " : "kinematic: ") << first.reason;
        EXPECT_TRUE(checkPlan(*world, first.path, to.request, s).ok());
        EXPECT_LE(maxClimbAngle(first.path, 1e-3), 0.61 + 1e-3);
        EXPECT_TRUE(run.reached) << (dynamic ? "dynamic" : "kinematic");
        EXPECT_LE(run.maxClimb, 0.61 + 1e-3);
        EXPECT_LE(run.fallbacks, 5); // a few holds within a step of the goal, where it creeps
    }
}

// The last step of a plan at the climb limit, with the vehicle drifted a little below it: the
// goal 0.7 m ahead and 0.61 m below is 41 degrees down, 1.7 degrees steeper than the limit. The
// route is within a step, one interval, which no solver can bend; the vehicle held there until
// its global planner gave up (random_100063 of the net-and-fish campaign). Now it goes round.
TEST(NmpcPlanner, ASingleStepJustSteeperThanTheClimbLimitGoesRoundAnArc)
{
    const auto world = worldWith({});
    for (const bool dynamic : {false, true})
    {
        LocalPlannerSettings s = dynamic ? dynamicSettings(0.4) : testSettings();
        s.maxTurnAngle = 1.05;
        s.maxClimbAngle = 0.686; // 39.3 degrees
        const Vec3 start(10, 0, 4), goal(10.7, 0, 4 - 0.7 * std::tan(41.0 * M_PI / 180.0));
        ASSERT_GT(climbAngle(goal - start), *s.maxClimbAngle + 0.02);
        const ToAGoal to = planAndFly(world, s, start, goal);
        const LocalPlanResult &first = to.first;
        const RunResult &run = to.run;
        EXPECT_FALSE(first.isFallback()) << (dynamic ? "dynamic: " : "kinematic: ") << first.reason;
        EXPECT_TRUE(checkPlan(*world, first.path, to.request, s).ok());
        EXPECT_GE(first.path.size(), 3U); // round, not straight down
        EXPECT_TRUE(run.reached) << (dynamic ? "dynamic" : "kinematic");
        EXPECT_LE(run.maxClimb, *s.maxClimbAngle + 1e-3);
    }
}

// A dynamic vehicle a few centimetres off its goal, mostly above it (navigation noise and heave
// put it there): the one step back is steeper than the climb limit. It was refused and the
// vehicle held where it was, cycle after cycle, drifting (of the fallbacks in the first 100
// held-out sea scenarios, 73 % were such refusals). A vehicle whose guidance holds its climb over
// ground to the limit takes the step; a segment as long as a tenth of the step is still judged.
TEST(NmpcPlanner, AGuidedVehicleStepsBackToItsGoalThoughTheStepIsSteep)
{
    const auto world = worldWith({});
    LocalPlannerSettings s = dynamicSettings(0.4);
    s.maxClimbAngle = 0.7; // 40 degrees
    const Vec3 goal(10, 0, 4);
    const Vec3 off = goal + Vec3(0.01, 0.02, -0.05); // 5 cm above it: the step down dives 66 degrees
    ASSERT_GT(climbAngle(goal - off), *s.maxClimbAngle + 0.3);
    for (const bool guided : {false, true})
    {
        s.guidedClimb = guided;
        NmpcPlanner planner(world, s);
        planner.setReference({Vec3(5, 0, 4), goal});
        LocalPlanRequest request;
        request.position = off;
        const LocalPlanResult r = planner.plan(request);
        ASSERT_FALSE(r.path.empty());
        if (guided)
        {
            EXPECT_FALSE(r.isFallback()) << r.reason;
            EXPECT_LT((r.path.back() - goal).norm(), 1e-6) << "it must step back to the goal";
        }
        else
        {
            EXPECT_EQ(r.status, LocalPlanStatus::Hold) << r.reason;
            EXPECT_NE(r.reason.find("climbs"), std::string::npos) << r.reason;
        }
    }
    // The exemption is for station-keeping corrections only: a segment as long as a tenth of the
    // step, as steep, is refused for a guided vehicle too.
    s.guidedClimb = true;
    const Vec3 d = (goal - off).normalized() * (kStationSegmentFraction * s.step);
    EXPECT_TRUE(limitViolation({off, off + 0.99 * d}, std::nullopt, s).empty());
    EXPECT_NE(limitViolation({off, off + 1.01 * d}, std::nullopt, s).find("climbs"), std::string::npos);
    EXPECT_NE(limitViolation({off, off + 10.0 * d}, std::nullopt, s).find("climbs"), std::string::npos);
}

// A turn radius limits each corner to the chord angle of a circle of that radius, judged at
// the shorter of its two segments (the first, from the heading, to half that): a polyline on
// a circle of 5 m passes at R = 5 m and is refused at R = 6 m with the radius named; the same
// corners on shorter chords are tighter turns and are refused.
TEST(NmpcPlanner, ATurnRadiusLimitsEveryCornerOfAPlan)
{
    LocalPlannerSettings s = testSettings();
    s.minTurnRadius = 5.0;
    ASSERT_EQ(s.validate(), "");
    EXPECT_NEAR(*s.turnLimit(1.0), 2.0 * std::asin(0.1), 1e-12);
    s.maxTurnAngle = 0.1;
    EXPECT_NEAR(*s.turnLimit(1.0), 0.1, 1e-12); // the tighter of the two
    EXPECT_NEAR(*s.turnLimit(100.0), 0.1, 1e-12);
    s.maxTurnAngle.reset();
    EXPECT_NEAR(*s.turnLimit(100.0), M_PI, 1e-12); // a chord across the whole circle
    const auto arc = [](double rho, double chord, int n)
    {
        const double step = 2.0 * std::asin(0.5 * chord / rho) * 0.999;
        Path p;
        for (int k = 0; k <= n; ++k)
            p.emplace_back(rho * std::sin(step * k), rho * (1.0 - std::cos(step * k)), 5.0);
        return p;
    };
    const Path onFive = arc(5.0, 1.0, 8);
    const std::optional<Vec3> heading = Vec3(1.0, 0.0, 0.0);
    EXPECT_EQ(limitViolation(onFive, heading, s), "");
    s.minTurnRadius = 6.0;
    const std::string why = limitViolation(onFive, heading, s);
    EXPECT_NE(why.find("turns"), std::string::npos) << why;
    EXPECT_NE(why.find("6.0 m turn radius"), std::string::npos) << why;
    s.minTurnRadius = 5.0;
    // The corners of the 1 m chords on 0.5 m chords: twice the turn per length.
    Path doubled;
    const double corner = 2.0 * std::asin(0.1) * 0.999;
    for (int k = 0; k <= 8; ++k)
        doubled.emplace_back(0.5 * k, 0.0, 5.0);
    for (std::size_t k = 1; k < doubled.size(); ++k)
        doubled[k] = doubled[k - 1] + 0.5 * Vec3(std::cos(corner * static_cast<double>(k - 1)),
                                                 std::sin(corner * static_cast<double>(k - 1)), 0.0);
    EXPECT_NE(limitViolation(doubled, heading, s), "");
    // From the heading the vehicle is on the circle, tangent to it: a first segment may turn
    // half a chord's corner, asin(l / 2R).
    EXPECT_NEAR(*s.headingTurnLimit(1.0), std::asin(0.1), 1e-12);
    const auto first = [](double angle) { return Path{Vec3(0, 0, 5), Vec3(std::cos(angle), std::sin(angle), 5)}; };
    EXPECT_EQ(limitViolation(first(0.99 * std::asin(0.1)), heading, s), "");
    EXPECT_NE(limitViolation(first(1.1 * std::asin(0.1)), heading, s).find("from the heading"), std::string::npos);
    LocalPlannerSettings bad = testSettings();
    bad.minTurnRadius = -1.0;
    EXPECT_NE(bad.validate().find("minTurnRadius"), std::string::npos);
}

namespace
{
/// Settings with a turn limit of 36 degrees (of the evade's grid, only straight on is within it)
/// and a climb limit, for the evade tests.
LocalPlannerSettings turnLimitedSettings()
{
    LocalPlannerSettings s = testSettings();
    s.maxTurnAngle = 0.63;
    s.maxClimbAngle = 0.7;
    return s;
}

/// A vehicle at (10, 0, 5) heading along x.
LocalPlanRequest headingAlongX()
{
    LocalPlanRequest request;
    request.position = Vec3(10, 0, 5);
    request.heading = Vec3(1, 0, 0);
    return request;
}

/// The predicted clearance over @p over seconds of the evade's straight motion along @p u (flown
/// at the cruise speed for twice the commit time), as evadePath judges it.
double evadeClearance(const LocalPlanRequest &request, const LocalPlannerSettings &s, const Vec3 &u, double over)
{
    const double travel = 2.0 * s.commitTime;
    return predictedClearance(Path{request.position, request.position + s.speed * travel * u}, 0.0, s.speed,
                              request.movingObstacles, s.vehicleRadius, kPredictionTimeStep, over);
}
} // namespace

// The within-limits stage of the evade accepts a direction only when it is predicted to keep
// clear over the whole look-ahead, not only over the commit time: random_100398 of the sea
// campaign flew, cycle after cycle, the only directions within its turn limit (upstream, at 0.2
// m/s) that were clear for 2 s and 0.25-0.42 m inside a school 1.1 m/s fast within 4 s, until it
// was caught; an emergency direction (downstream, up) kept 0.7 m.
TEST(NmpcPlanner, AnEvadeWithinTheLimitsMustKeepClearOverItsWholeLookahead)
{
    const auto world = worldWith({});
    const LocalPlannerSettings s = turnLimitedSettings();
    LocalPlanRequest request = headingAlongX();
    MovingObstacleEstimate school;
    school.radius = 0.8;
    school.velocity = Vec3(-1.0, 0, 0); // head-on
    // Met going straight on after three seconds: clear within the commit time, not within twice it.
    const double closing = s.speed + 1.0;
    school.position = Vec3(10.0 + s.vehicleRadius + school.radius + 1.5 * s.commitTime * closing, 0, 5);
    request.movingObstacles = {school};
    const double travel = 2.0 * s.commitTime;
    const auto clearance = [&](const Vec3 &u, double over) { return evadeClearance(request, s, u, over); };
    ASSERT_GE(clearance(Vec3(1, 0, 0), s.commitTime), 0.0);
    ASSERT_LT(clearance(Vec3(1, 0, 0), travel), 0.0);

    const std::optional<Path> aside = evadePath(*world, request, s);
    ASSERT_TRUE(aside);
    const Vec3 chosen = (aside->back() - aside->front()).normalized();
    EXPECT_GT(angleBetween(*request.heading, chosen), *s.maxTurnAngle); // an emergency: out of the limit
    EXPECT_GE(clearance(chosen, s.commitTime), s.movingObstacleMargin);
    EXPECT_GE(clearance(chosen, travel), s.movingObstacleMargin);
}

// An emergency evade (no direction within the turn limit is predicted safe) takes, of the
// directions predicted to keep the moving-obstacle margin, the one that turns least from the
// heading, not the one that keeps furthest from the threat (straight back, 180 degrees: the
// vehicle cannot turn that fast, and the independent motion check fails it).
TEST(NmpcPlanner, AnEmergencyEvadeTurnsNoMoreThanItMust)
{
    const auto world = worldWith({});
    const LocalPlannerSettings s = turnLimitedSettings();
    LocalPlanRequest request = headingAlongX();
    MovingObstacleEstimate school;
    school.radius = 0.8;
    school.position = Vec3(12.5, 0, 5); // head-on, slower than the vehicle
    school.velocity = Vec3(-0.3, 0, 0);
    request.movingObstacles = {school};
    const std::optional<Path> aside = evadePath(*world, request, s);
    ASSERT_TRUE(aside);
    const Vec3 chosen = (aside->back() - aside->front()).normalized();
    const double travel = 2.0 * s.commitTime;
    const auto clearance = [&](const Vec3 &u, double over) { return evadeClearance(request, s, u, over); };
    // Nothing within the limit keeps clear: the straight line is the only grid direction there.
    EXPECT_LT(clearance(Vec3(1, 0, 0), s.commitTime), 0.0);
    EXPECT_GE(clearance(chosen, travel), s.movingObstacleMargin);
    const Vec3 back(-1, 0, 0);
    EXPECT_GT(clearance(back, travel), clearance(chosen, travel)); // the old choice, further away
    EXPECT_LT(angleBetween(*request.heading, chosen), 0.5 * M_PI + 1e-9);
    // No grid direction that keeps the margin turns less.
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
            {
                const Vec3 u = Vec3(x, y, z).normalized();
                const bool keeps = (x != 0 || y != 0 || z != 0) &&
                                   clearance(u, s.commitTime) >= s.movingObstacleMargin &&
                                   clearance(u, travel) >= s.movingObstacleMargin;
                if (keeps)
                {
                    EXPECT_GE(angleBetween(*request.heading, u) + 1e-9, angleBetween(*request.heading, chosen))
                        << u.transpose();
                }
            }
}

namespace
{
/// 80 m x 80 m x 20 m of open water.
environment::WorldPtr openWater()
{
    WorldDescription d;
    d.bounds = {Vec3(-40, -40, 0), Vec3(40, 40, 20)};
    return environment::World::create(std::move(d));
}

/// A REMUS 100 at 1.2 m/s under the dynamic formulation, its full-rudder turn known.
LocalPlannerSettings remusSettings()
{
    LocalPlannerSettings s = testSettings();
    s.model = PlanningModel::Dynamic;
    s.dynamics = dynamics::translationalModel(dynamics::remus100(), std::nullopt);
    s.dynamics->turnRadius = dynamics::fullRudderTurningRadius(dynamics::remus100(), 1.2);
    s.speed = 1.2;
    s.horizon = 12;
    s.step = 1.0;
    s.deterministic = true;
    return s;
}
} // namespace

// A finned vehicle flies the straight plan at its goal in closed form (the NLP's first fin row
// is relaxed to what the straight guess needs). One that turned inside that line and passed the
// goal, with the goal now inside the circle it turns on towards it, used to get the same straight
// line from there, warm-started on the last one: lap after lap it passed the goal 0.9-2.2 m off (the
// built-in mission flown by a REMUS 100, goal [-15, 0, 10], given up after eight replans). Now
// that plan goes round (turnFromHeading), as a cold cycle's does.
TEST(NmpcPlanner, AFinnedVehicleThatPassedItsGoalGoesRoundInsteadOfAimingStraightAtIt)
{
    const auto world = openWater();
    const LocalPlannerSettings s = remusSettings();
    ASSERT_TRUE(s.dynamics->turnRadius.has_value());
    NmpcPlanner planner(world, s);
    const Vec3 goal(0, 0, 5);
    planner.setReference({Vec3(-12, 0, 5), goal});
    LocalPlanRequest request;
    request.time = 0.0;
    request.position = Vec3(-6, 0, 5);
    request.heading = Vec3::UnitX();
    request.velocity = Vec3(1.2, 0, 0);
    const LocalPlanResult lined = planner.plan(request);
    ASSERT_EQ(lined.status, LocalPlanStatus::ClosedForm) << lined.reason;
    ASSERT_LT((lined.path.back() - goal).norm(), 1e-9);
    // Later: it turned inside the line and passed the goal on its right, the goal now behind it
    // on its left, 2.5 m away: inside the circle it turns on towards it.
    request.time = 0.2;
    request.position = Vec3(0.5, -2.4, 5);
    request.heading = Vec3(1, -0.3, 0).normalized();
    request.velocity = 1.2 * *request.heading;
    const LocalPlanResult passed = planner.plan(request);
    ASSERT_GE(passed.path.size(), 3u) << toString(passed.status) << ": " << passed.reason;
    ASSERT_TRUE(planner.lastContext().has_value());
    EXPECT_TRUE(planner.lastContext()->turning); // the way round, not the warm straight line
    // Not the straight line at the goal: its first step turns no more than the fins allow at
    // once (the straight line's turns 118 degrees), and it goes on round.
    const Vec3 first = passed.path[1] - passed.path[0];
    const double turn = std::acos(std::clamp(first.normalized().dot(*request.heading), -1.0, 1.0));
    EXPECT_LT(turn, 0.6) << toString(passed.status);
    EXPECT_GT(pathLength(passed.path), 2.0 * (goal - request.position).norm());
}

// The way round takes a torpedo away from its goal for up to a circle (40 s for a REMUS 100 at
// 1.2 m/s), with no progress along the reference; the stuck rule's 8 s replanned it off its way
// round again and again, and gave the goal up after eight (the built-in mission flown by a REMUS
// 100 took 331.8 s so). Flying its way round is progress, on its first three ways round to an end
// (a new end gets its own three); flying nowhere still is not.
TEST(NmpcPlanner, AFinnedVehicleFlyingItsWayRoundIsNotStuck)
{
    const auto world = openWater();
    const LocalPlannerSettings s = remusSettings();
    ASSERT_TRUE(s.dynamics->turnRadius.has_value());
    ASSERT_EQ(s.stuckTime, 8.0);
    // From 2.5 m past a goal, the goal behind it on its left, as in the test above; it flies each
    // plan 0.2 s on (or stands). Returns whether it was reported stuck, and how long from t0 its
    // route was a way round.
    const auto fly = [&](NmpcPlanner &planner, const Vec3 &goal, bool alongThePlan, double t0, double until)
    {
        planner.setReference({goal + Vec3(-12, 0, 0), goal});
        LocalPlanRequest request;
        request.position = goal + Vec3(0.5, -2.4, 0);
        request.heading = Vec3(1, -0.3, 0).normalized();
        bool stuck = false;
        double turningFor = 0.0;
        for (double t = 0.0; t <= until + 1e-9 && !stuck; t += 0.2)
        {
            request.time = t0 + t;
            request.velocity = s.speed * *request.heading;
            const LocalPlanResult r = planner.plan(request);
            stuck = r.stuck;
            if (turningFor >= t - 1e-9 && planner.lastContext() && planner.lastContext()->turning)
                turningFor = t + 0.2;
            if (alongThePlan && r.path.size() >= 2)
            {
                const Polyline plan(r.path);
                const Vec3 next = plan.pointAt(0.2 * s.speed);
                request.heading = (plan.pointAt(0.2 * s.speed + 0.5) - next).normalized();
                request.position = next;
            }
        }
        return std::make_pair(stuck, turningFor);
    };
    const Vec3 goal(0, 0, 5), other(20, 20, 5);
    NmpcPlanner flying(world, s);
    const auto [flyingStuck, flyingTurning] = fly(flying, goal, true, 0.0, 20.0);
    EXPECT_GT(flyingTurning, s.stuckTime + 5.0); // on its way round, away from the goal
    EXPECT_FALSE(flyingStuck);
    NmpcPlanner standing(world, s); // the same plans, but it never moves along them
    const auto [standingStuck, standingTurning] = fly(standing, goal, false, 0.0, 20.0);
    EXPECT_GT(standingTurning, s.stuckTime); // a way round all the while, and no progress on it
    EXPECT_TRUE(standingStuck);
    // Another end, then back to the first: a new end, a new grace. The same end replanned once
    // its three ways round are flown: none.
    EXPECT_FALSE(fly(flying, other, true, 100.0, 20.0).first);
    EXPECT_FALSE(fly(flying, goal, true, 200.0, 20.0).first);
    const auto [lateStuck, lateTurning] = fly(flying, goal, true, 260.0, 20.0);
    EXPECT_GT(lateTurning, s.stuckTime);
    EXPECT_TRUE(lateStuck);
}

TEST(NmpcPlanner, ReportsStuckWhenThereIsNoProgress)
{
    const auto world = worldWith({Box{Vec3(1, -10, 0), Vec3(2, 10, 10)}});
    LocalPlannerSettings s = testSettings();
    s.stuckTime = 2.0;
    NmpcPlanner planner(world, s);
    planner.setReference({Vec3(0, 0, 3), Vec3(5, 0, 3)}); // straight through the wall
    LocalPlanResult r;
    for (double t = 0.0; t <= 3.0; t += 0.2)
    {
        LocalPlanRequest request;
        request.time = t;
        request.position = Vec3(0, 0, 3);
        r = planner.plan(request);
        EXPECT_TRUE(checkPlan(*world, r.path, request, s).staticFree);
    }
    EXPECT_TRUE(r.stuck);
}

TEST(NmpcPlanner, SettingsValidation)
{
    LocalPlannerSettings s = testSettings();
    EXPECT_EQ(s.validate(), "");
    s.horizon = 1;
    s.speed = 0;
    const std::string why = s.validate();
    EXPECT_NE(why.find("horizon"), std::string::npos);
    EXPECT_NE(why.find("speed"), std::string::npos);
}

} // namespace auvplan::local

namespace auvplan::local
{
namespace
{
/// A planner that hands out whatever it is told, claiming it is optimal.
class CarelessPlanner final : public LocalPlanner
{
public:
    CarelessPlanner(environment::WorldPtr world, LocalPlannerSettings settings, Path path)
      : LocalPlanner(std::move(world), std::move(settings))
      , path_(std::move(path))
    {
    }
    std::string name() const override { return "careless"; }
    void setReference(const Path &) override {}

protected:
    LocalPlanResult solve(const LocalPlanRequest &) override
    {
        LocalPlanResult r;
        r.status = LocalPlanStatus::Optimal;
        r.path = path_;
        return r;
    }

private:
    Path path_;
};
} // namespace

// plan() is not virtual: whatever a planner's solve() returns is checked before anyone sees it.
TEST(LocalPlannerContract, NoPlannerCanHandOutAnUncheckedPath)
{
    const auto world = worldWith({Sphere{Vec3(5, 0, 3), 1.5}});
    LocalPlanRequest request;
    request.position = Vec3(0, 0, 3);

    // Through the obstacle: refused, the vehicle holds (holding is safe here).
    CarelessPlanner through(world, testSettings(), {Vec3(0, 0, 3), Vec3(5, 0, 3), Vec3(10, 0, 3)});
    const LocalPlanResult r = through.plan(request);
    EXPECT_EQ(r.status, LocalPlanStatus::Hold);
    EXPECT_EQ(r.path, Path{request.position});
    EXPECT_NE(r.reason.find("refused the optimal plan of careless"), std::string::npos) << r.reason;

    // Not starting at the vehicle: refused too.
    CarelessPlanner elsewhere(world, testSettings(), {Vec3(0, 2, 3), Vec3(1, 2, 3)});
    EXPECT_EQ(elsewhere.plan(request).status, LocalPlanStatus::Hold);

    // A free path is handed out as it is.
    CarelessPlanner free(world, testSettings(), {Vec3(0, 0, 3), Vec3(0, -1, 3)});
    const LocalPlanResult ok = free.plan(request);
    EXPECT_EQ(ok.status, LocalPlanStatus::Optimal) << ok.reason;
    EXPECT_TRUE(ok.reason.empty());

    // A request without a finite position is refused before the planner runs.
    request.position.x() = std::nan("");
    const LocalPlanResult invalid = free.plan(request);
    EXPECT_EQ(invalid.status, LocalPlanStatus::Failed);
    EXPECT_TRUE(invalid.path.empty());
}

} // namespace auvplan::local

namespace auvplan::local
{
TEST(NmpcOptions, ValidateNamesEveryProblemAndThePlannerRefusesThem)
{
    EXPECT_EQ(NmpcOptions{}.validate(), "");
    EXPECT_EQ(NmpcOptions::thesis().validate(), "");
    NmpcOptions bad;
    bad.samplesPerSegment = 1;
    bad.viewpointStop = 1.5;
    bad.perceptionWeight = std::nan("");
    bad.solve.maxIterations = -1;
    const std::string why = bad.validate();
    EXPECT_NE(why.find("samplesPerSegment must be >= 2, got 1"), std::string::npos) << why;
    EXPECT_NE(why.find("viewpointStop must be in [0, 1], got 1.5"), std::string::npos) << why;
    EXPECT_NE(why.find("perceptionWeight must be finite and >= 0"), std::string::npos) << why;
    EXPECT_NE(why.find("solve: maxIterations must be >= 0"), std::string::npos) << why;
    EXPECT_THROW(NmpcPlanner(worldWith({}), testSettings(), bad), std::invalid_argument);
}
} // namespace auvplan::local

namespace auvplan::local
{
TEST(NmpcOptions, ReadAppliesTheGivenOptionsAndNamesWhatIsWrong)
{
    std::vector<OptionProblem> problems;
    const NmpcOptions o = NmpcOptions::read({{"samples_per_segment", "3"},
                                             {"cull_obstacles", "false"},
                                             {"viewpoint_stop", "0.5"},
                                             {"max_iterations", "40"},
                                             {"lightweight_linear_algebra", "false"}},
                                            &problems);
    EXPECT_TRUE(problems.empty());
    EXPECT_EQ(o.samplesPerSegment, 3);
    EXPECT_FALSE(o.cullObstacles);
    EXPECT_DOUBLE_EQ(o.viewpointStop, 0.5);
    EXPECT_EQ(o.solve.maxIterations, 40);
    EXPECT_FALSE(o.ipopt.lightweightLinearAlgebra);
    EXPECT_EQ(NmpcOptions::read({}).samplesPerSegment, NmpcOptions{}.samplesPerSegment);

    const NmpcOptions bad = NmpcOptions::read({{"viewpoint_stop", "2"}, {"warm_start", "yes"}}, &problems);
    ASSERT_EQ(problems.size(), 2u);
    EXPECT_EQ(problems[0].key, "warm_start"); // in the order they are read
    EXPECT_EQ(problems[1].key, "viewpoint_stop");
    EXPECT_DOUBLE_EQ(bad.viewpointStop, NmpcOptions{}.viewpointStop); // a wrong value leaves the default

    // The registered planner reads them: three samples per segment make more clearance rows.
    const auto world = worldWith({Sphere{Vec3(5, 0.2, 3), 1.0}});
    LocalPlannerSettings s = testSettings();
    LocalPlanRequest request;
    request.position = Vec3(0, 0, 3);
    NmpcPlanner plain(world, s);
    plain.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
    plain.plan(request);
    NmpcPlanner denser(world, s, NmpcOptions::read({{"samples_per_segment", "8"}}));
    denser.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
    denser.plan(request);
    EXPECT_GT(denser.lastCycle().constraints, plain.lastCycle().constraints);
}
} // namespace auvplan::local
