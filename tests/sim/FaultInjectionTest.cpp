// Fault injection at mission level: the NMPC's solver is replaced (MissionOptions::
// localPlannerFactory) by one that fails in every way Ipopt can, returns NaN, misses its
// deadline; the world starts the vehicle inside its safety margin or makes an obstacle jump.
// In each case the independent safety check decides, and the run must say what happened.
#include "local/IpoptSolver.h"
#include "local/NmpcPlanner.h"
#include "scenario/ScenarioLoader.h"
#include "sim/FailureReason.h"
#include "sim/Mission.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <thread>

namespace auvplan::mission
{
namespace
{
using local::NlpSolver;
using local::NmpcOptions;
using local::NmpcPlanner;
using local::NmpcProblem;
using local::SolveOptions;
using local::SolveReport;
using local::SolverStatus;

/// A corridor with a sphere and a wall piece across the straight line: the NMPC has work to
/// do on every leg, the global path goes around both.
constexpr const char *kCorridor = R"(format: auvplan-scenario/1
name: fault_corridor
vehicle: {radius: 0.5, speed: 1.0}
planner:
  horizon: 10
  step: 1.0
  rate_hz: 5.0
  global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 3}
{local}
world:
  bounds: {min: [-2, -8, 0], max: [32, 8, 10]}
  obstacles:
    - sphere: {center: [10, 0, 5], radius: 2.0}
    - box: {min: [17, -4, 0], max: [19, 1, 10]}
{moving}
vehicles:
  - {name: auv1, start: [0, 0, 5], goals: [[28, 0, 5]]}
limits: {time_s: 150, goal_tolerance: 0.5}
)";

Scenario corridor(const std::string &local = "", const std::string &moving = "")
{
    std::string text = kCorridor;
    text.replace(text.find("{local}"), 7, local);
    text.replace(text.find("{moving}"), 8, moving);
    LoadResult r = loadScenarioText(text, "fault_corridor.yaml");
    EXPECT_TRUE(r.ok()) << r.errorText();
    return r.ok() ? std::move(*r.scenario) : Scenario{};
}

Scenario fromText(const std::string &text)
{
    LoadResult r = loadScenarioText(text, "fault.yaml");
    EXPECT_TRUE(r.ok()) << r.errorText();
    return r.ok() ? std::move(*r.scenario) : Scenario{};
}

/// Every NLP solve is handed to @p make's solver.
MissionOptions withSolver(std::function<std::unique_ptr<NlpSolver>()> make, bool deterministic = true)
{
    MissionOptions o;
    o.deterministic = deterministic;
    o.localPlannerFactory = [make](const environment::WorldPtr &world, const local::LocalPlannerSettings &settings)
    { return std::make_unique<NmpcPlanner>(world, settings, NmpcOptions{}, make()); };
    return o;
}

/// What a solver may hand back besides its status.
enum class Point
{
    None,               ///< no point at all
    Guess,              ///< the initial point, unchanged (through the obstacles), with its true violation
    NaN,                ///< NaN everywhere, violation NaN
    NaNClaimedFeasible, ///< NaN everywhere, but it claims a violation of 0
    Wild,               ///< 1e6 everywhere, with its true violation
};

/// Returns @p status on every solve, with the point of the next mode in turn.
class FailingSolver final : public NlpSolver
{
public:
    FailingSolver(SolverStatus status, std::vector<Point> points)
      : status_(status)
      , points_(std::move(points))
    {
    }
    std::string name() const override { return "failing"; }
    SolveReport solve(const NmpcProblem &problem, const SolveOptions &) override
    {
        SolveReport r;
        r.status = status_;
        r.message = "injected";
        const Point point = points_[calls_++ % points_.size()];
        const auto n = static_cast<std::size_t>(problem.numVariables());
        switch (point)
        {
        case Point::None:
            break;
        case Point::Guess:
            r.x.resize(n);
            problem.initialPoint(r.x.data());
            r.maxViolation = problem.maxViolation(r.x.data());
            break;
        case Point::NaN:
            r.x.assign(n, std::numeric_limits<double>::quiet_NaN());
            r.maxViolation = std::numeric_limits<double>::quiet_NaN();
            break;
        case Point::NaNClaimedFeasible:
            r.x.assign(n, std::numeric_limits<double>::quiet_NaN());
            r.maxViolation = 0.0;
            break;
        case Point::Wild:
            r.x.assign(n, 1e6);
            r.maxViolation = problem.maxViolation(r.x.data());
            break;
        }
        return r;
    }

private:
    SolverStatus status_;
    std::vector<Point> points_;
    std::size_t calls_{0};
};

/// Ipopt, except every @p period-th call, which reports the next failure status of @p statuses.
class FlakyIpopt final : public NlpSolver
{
public:
    FlakyIpopt(std::vector<SolverStatus> statuses, int period)
      : statuses_(std::move(statuses))
      , period_(period)
    {
    }
    std::string name() const override { return "flaky"; }
    SolveReport solve(const NmpcProblem &problem, const SolveOptions &options) override
    {
        if (++calls_ % period_ == 0)
        {
            SolveReport r;
            r.status = statuses_[injected_++ % statuses_.size()];
            return r;
        }
        return ipopt_.solve(problem, options);
    }
    std::size_t injected() const { return injected_; }

private:
    std::vector<SolverStatus> statuses_;
    int period_;
    int calls_{0};
    std::size_t injected_{0};
    local::IpoptSolver ipopt_;
};

/// Sleeps past its deadline, then says so.
class SleepingSolver final : public NlpSolver
{
public:
    std::string name() const override { return "sleeping"; }
    SolveReport solve(const NmpcProblem &, const SolveOptions &options) override
    {
        std::this_thread::sleep_for(std::chrono::duration<double>(options.wallTimeLimitS + 1e-3));
        SolveReport r;
        r.status = SolverStatus::Timeout;
        r.wallTimeS = options.wallTimeLimitS + 1e-3;
        return r;
    }
};

/// Every status a solver can report (the auvplan-only ClosedForm is not a solver's to give).
std::vector<SolverStatus> everyStatus()
{
    std::vector<SolverStatus> all;
    for (int code = 0; code <= static_cast<int>(SolverStatus::InvalidInput); ++code)
        all.push_back(static_cast<SolverStatus>(code));
    return all;
}

int countEvents(const MissionResult &r, EventType type, const std::string &part = "")
{
    int n = 0;
    for (const MissionEvent &e : r.events)
        n += e.type == type && e.detail.find(part) != std::string::npos ? 1 : 0;
    return n;
}

/// The verdict of the independent check: no collision, clearance >= 0, finite trajectories,
/// and every goal either reached or failed with a typed reason.
void expectSafeAndExplained(const MissionResult &r)
{
    ASSERT_FALSE(r.vehicles.empty()) << r.failure;
    for (const VehicleOutcome &v : r.vehicles)
    {
        EXPECT_FALSE(v.collided) << v.name << ": " << v.collisionDetail;
        EXPECT_GE(v.minClearance, 0.0) << v.name << ": " << v.minClearanceWhat;
        for (const TrajectorySample &s : v.trajectory)
            ASSERT_TRUE(s.position.allFinite()) << v.name << " at t = " << s.time;
        EXPECT_TRUE(v.motion.ok()) << v.name << ": " << v.motion.firstViolation;
        for (const GoalOutcome &g : v.goals)
        {
            if (!g.reached)
            {
                EXPECT_NE(g.reason, FailureReason::None) << g.detail;
                EXPECT_NE(g.reason, FailureReason::Unexplained) << g.detail;
                EXPECT_FALSE(g.detail.empty()) << toString(g.reason);
            }
        }
    }
}
} // namespace

TEST(FaultInjection, EverySolverStatusDuringAMissionIsSurvived)
{
    // Whatever the solver says and whatever it returns (nothing, the infeasible initial
    // point, NaN, wild values), the plan flown has passed the exact checks: the fallback
    // chain flies the global path's segments, and each fallback is an event naming the status.
    const Scenario scenario = corridor();
    for (const SolverStatus status : everyStatus())
    {
        SCOPED_TRACE(local::toString(status));
        const MissionResult r = runMission(
            scenario, withSolver(
                          [status]
                          {
                              return std::make_unique<FailingSolver>(
                                  status, std::vector<Point>{Point::None, Point::Guess, Point::NaN, Point::Wild});
                          }));
        expectSafeAndExplained(r);
        EXPECT_EQ(r.vehicles[0].goalsReached, 1u) << r.failure;
        EXPECT_GT(r.vehicles[0].solverCalls, 0);
        EXPECT_GT(r.vehicles[0].fallbacks, 0);
        EXPECT_GT(countEvents(r, EventType::Fallback), 0);
        if (!local::isConverged(status))
        {
            EXPECT_GT(countEvents(r, EventType::Fallback, std::string("solver: ") + local::toString(status)), 0);
        }
        else
        {
            // A "success" with the wrong point: rejected by the checks, not believed.
            EXPECT_GT(countEvents(r, EventType::Fallback, "rejected") + countEvents(r, EventType::Fallback, "violates"),
                      0);
        }
    }
}

TEST(FaultInjection, NaNClaimedFeasibleIsNeverFlown)
{
    // A solver that returns NaN and claims it is feasible: the planner must not hand out NaN.
    const Scenario scenario = corridor();
    for (const SolverStatus status : {SolverStatus::Converged, SolverStatus::NoConvergence})
    {
        SCOPED_TRACE(local::toString(status));
        const MissionResult r = runMission(scenario, withSolver(
                                                         [status] {
                                                             return std::make_unique<FailingSolver>(
                                                                 status, std::vector<Point>{Point::NaNClaimedFeasible});
                                                         }));
        expectSafeAndExplained(r);
        for (const PlanRecord &p : r.vehicles[0].plans)
            for (const Vec3 &x : p.path)
                ASSERT_TRUE(x.allFinite()) << "cycle " << p.cycle << " (" << local::toString(p.status) << ")";
        EXPECT_GT(r.vehicles[0].fallbacks, 0);
    }
}

TEST(FaultInjection, IntermittentFailuresStillReachTheGoal)
{
    // Every third solve fails with the next failure status in turn; the others are Ipopt's.
    std::vector<SolverStatus> failures;
    for (const SolverStatus s : everyStatus())
        if (!local::isConverged(s))
            failures.push_back(s);
    const MissionResult r =
        runMission(corridor(), withSolver([failures] { return std::make_unique<FlakyIpopt>(failures, 3); }));
    expectSafeAndExplained(r);
    EXPECT_TRUE(r.success) << r.failure;
    EXPECT_GT(countEvents(r, EventType::Fallback, "solver: "), 0);
    // The planner is not left degraded: optimal cycles keep coming between the failures.
    EXPECT_GT(r.vehicles[0].cycleStatuses.count("optimal"), 0u);
}

TEST(FaultInjection, NaNInEvaluationsDuringAMission)
{
    for (const local::EvaluationFault fault :
         {local::EvaluationFault::NanInObjective, local::EvaluationFault::NanInConstraints,
          local::EvaluationFault::EvaluationFails})
    {
        SCOPED_TRACE(static_cast<int>(fault));
        const MissionResult r = runMission(corridor(), withSolver(
                                                           [fault]
                                                           {
                                                               auto ipopt = std::make_unique<local::IpoptSolver>();
                                                               ipopt->injectFault(fault);
                                                               return ipopt;
                                                           }));
        expectSafeAndExplained(r);
        EXPECT_EQ(r.vehicles[0].goalsReached, 1u) << r.failure;
        EXPECT_GT(countEvents(r, EventType::Fallback, "solver: "), 0);
    }
}

TEST(FaultInjection, WallTimeLimitDuringAMission)
{
    // A solver that sleeps past its deadline on every call, with the real deadlines on
    // (not deterministic): every solve is a WallTimeExceeded, reported, and survived.
    const Scenario tiny = corridor("  local: {solver_time_fraction: 0.01}");
    MissionResult r = runMission(tiny, withSolver([] { return std::make_unique<SleepingSolver>(); }, false));
    expectSafeAndExplained(r);
    EXPECT_EQ(r.vehicles[0].goalsReached, 1u) << r.failure;
    EXPECT_GT(countEvents(r, EventType::Fallback, "solver: timeout"), 0);

    // Ipopt itself under a 2 ms deadline (1 % of the 0.2 s cycle): some solves end on the
    // deadline, whatever this machine's speed; the mission stays safe.
    r = runMission(tiny, withSolver([] { return std::make_unique<local::IpoptSolver>(); }, false));
    expectSafeAndExplained(r);
}

namespace
{
/// Valid starts (clearance >= 0, so the loader takes them) but closer than the planner's
/// safety margin (0.05 m) to a sphere, a box and the net, and closer than the moving-obstacle
/// margin (0.3 m) to a drifting obstacle.
struct TightStart
{
    const char *what;
    Scenario scenario;
    double startClearance;
};

std::vector<TightStart> tightStarts()
{
    const std::string header = R"(format: auvplan-scenario/1
name: tight_start
vehicle: {radius: 0.5, speed: 1.0}
planner: {horizon: 10, step: 1.0, rate_hz: 5.0, global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 2}}
)";
    const std::vector<std::array<const char *, 3>> cases{
        {"sphere", "  obstacles: [{sphere: {center: [5, 0, 5], radius: 2.0}}]\n", "[2.48, 0, 5]"}, // clearance 0.02
        {"box", "  obstacles: [{box: {min: [3, -3, 0], max: [6, 3, 10]}}]\n", "[2.48, 0, 5]"},     // clearance 0.02
        {"net", "  cage: {center: [10, 0], radius: 10, depth: 10, net_clearance: 1.0}\n",
         "[1.52, 0, 5]"}, // 0.02 past the net clearance
        {"moving obstacle",
         "  moving_obstacles: [{radius: 1.0, motion: {constant_velocity: {start: [3.6, 0, 5], velocity: [0.05, 0, "
         "0]}}}]\n",
         "[2.0, 0, 5]"}, // gap 0.1 m at t = 0, drifting away slowly
    };
    std::vector<TightStart> out;
    for (const auto &[what, world, start] : cases)
    {
        const std::string text =
            header + "world:\n  bounds: {min: [0, -10, 0], max: [20, 10, 10]}\n" + world +
            fmt::format("vehicles:\n  - {{name: auv1, start: {}, goals: [[15, 4, 5]]}}\nlimits: {{time_s: 120}}\n",
                        start);
        Scenario s = fromText(text);
        if (!s.world)
            continue;
        const double clearance = s.world->clearance(s.vehicles[0].start, 0.5, 0.0, environment::kScopeAll).clearance;
        out.push_back({what, std::move(s), clearance});
    }
    return out;
}
} // namespace

TEST(FaultInjection, StartInsideTheSafetyMargin)
{
    // The vehicle gets away from where it started and reaches its goal, never in collision.
    const std::vector<TightStart> cases = tightStarts();
    ASSERT_EQ(cases.size(), 4u);
    for (const TightStart &c : cases)
    {
        SCOPED_TRACE(c.what);
        EXPECT_GE(c.startClearance, 0.0);
        EXPECT_LT(c.startClearance, 0.3);
        MissionOptions options;
        options.deterministic = true;
        const MissionResult r = runMission(c.scenario, options);
        expectSafeAndExplained(r);
        EXPECT_TRUE(r.success) << r.failure;
    }
}

// Found by this test and fixed in 1e3fb95 (recovery out of the safety margin): started 0.02 m
// from the sphere, the NMPC's plans used to slide along it with the clearance shrinking to
// 0.0015 m over 2.6 s, because the plan check only required clearance >= 0.
TEST(FaultInjection, StartInsideTheSafetyMarginNeverGetsCloser)
{
    for (const TightStart &c : tightStarts())
    {
        SCOPED_TRACE(c.what);
        MissionOptions options;
        options.deterministic = true;
        const MissionResult r = runMission(c.scenario, options);
        EXPECT_GE(r.vehicles[0].minClearance, c.startClearance - 1e-3) << r.vehicles[0].minClearanceWhat;
    }
}

TEST(FaultInjection, MovingObstacleThatJumpsAhead)
{
    // A 1 m obstacle sits off to the side, then at t = 4 s jumps 6 m in 0.05 s (120 m/s) to
    // 1.5 m beside the vehicle's straight course, 5 m ahead of it, and stays there. No
    // planner can predict a jump; after it, the vehicle sees the obstacle where it is and
    // keeps clear (the huge finite-difference velocity of the jump lasts one cycle).
    const std::string text = R"(format: auvplan-scenario/1
name: jumping_obstacle
vehicle: {radius: 0.5, speed: 1.0}
planner: {horizon: 10, step: 1.0, rate_hz: 5.0, global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 5}}
world:
  bounds: {min: [-2, -10, 0], max: [30, 10, 10]}
  moving_obstacles:
    - radius: 1.0
      motion:
        waypoints: [[0, 9, 7, 5], [4, 9, 7, 5], [4.05, 9, 1.5, 5], [1000, 9, 1.5, 5]]
vehicles:
  - {name: auv1, start: [0, 0, 5], goals: [[25, 0, 5]]}
limits: {time_s: 120}
)";
    MissionOptions options;
    options.deterministic = true;
    const MissionResult r = runMission(fromText(text), options);
    expectSafeAndExplained(r);
    EXPECT_TRUE(r.success) << r.failure;
    EXPECT_LT(r.vehicles[0].minClearance, 2.0); // it did pass close by, not a detour far away
}

TEST(FaultInjection, MovingObstacleThatJumpsOntoTheVehicleIsReportedHonestly)
{
    // The obstacle (3 m radius) appears at t = 5 s over the whole corridor where the vehicle
    // is: physically unavoidable. The independent check must report the collision (a
    // teleport between two of its samples must not slip through), and the run goes on: the
    // vehicle gets out and the mission ends with its verdict, no crash, no NaN.
    const std::string text = R"(format: auvplan-scenario/1
name: jump_onto_vehicle
vehicle: {radius: 0.5, speed: 1.0}
planner: {horizon: 10, step: 1.0, rate_hz: 5.0, global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 5}}
world:
  bounds: {min: [-2, -3, 0], max: [30, 3, 6]}
  moving_obstacles:
    - radius: 3.0
      motion:
        waypoints: [[0, 5, 40, 3], [5, 5, 40, 3], [5.01, 5, 0, 3], [6, 5, 0, 3], [6.01, 5, 40, 3]]
vehicles:
  - {name: auv1, start: [0, 0, 3], goals: [[25, 0, 3]]}
limits: {time_s: 120}
)";
    MissionOptions options;
    options.deterministic = true;
    const MissionResult r = runMission(fromText(text), options);
    ASSERT_EQ(r.vehicles.size(), 1u);
    const VehicleOutcome &v = r.vehicles[0];
    EXPECT_TRUE(v.collided);
    EXPECT_LT(v.minClearance, 0.0);
    EXPECT_NE(v.collisionDetail.find("moving obstacle 0"), std::string::npos) << v.collisionDetail;
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.failureReason, FailureReason::Collision) << r.failure;
    for (const TrajectorySample &s : v.trajectory)
        ASSERT_TRUE(s.position.allFinite());
    EXPECT_EQ(v.goalsReached, 1u); // once the obstacle is gone, the mission goes on
}

namespace
{
/// What a misbehaving local planner does to every third plan of the NMPC it wraps.
enum class Misplan
{
    Offset, ///< the whole plan shifted 2 m sideways: it starts where the vehicle is not
    NaN,    ///< one state not a number
    Empty,  ///< no state at all
};

/// A user's local planner that is wrong every third cycle (the NMPC otherwise).
class MisbehavingPlanner final : public local::LocalPlanner
{
public:
    MisbehavingPlanner(const environment::WorldPtr &world, const local::LocalPlannerSettings &settings, Misplan how)
      : LocalPlanner(world, settings)
      , inner_(world, settings)
      , how_(how)
    {
    }
    std::string name() const override { return "misbehaving"; }
    void setReference(const local::Path &reference) override { inner_.setReference(reference); }
    local::LocalPlanResult solve(const local::LocalPlanRequest &request) override
    {
        local::LocalPlanResult r = inner_.plan(request);
        if (++calls_ % 3 != 0)
            return r;
        switch (how_)
        {
        case Misplan::Offset:
            for (Vec3 &p : r.path)
                p += Vec3(0.0, 2.0, 0.0);
            break;
        case Misplan::NaN:
            r.path.back().x() = std::nan("");
            break;
        case Misplan::Empty:
            r.path.clear();
            break;
        }
        ++misplans;
        return r;
    }
    int misplans{0};

private:
    NmpcPlanner inner_;
    Misplan how_;
    int calls_{0};
};
} // namespace

// The mission never lets a planner (a user's own included) move the vehicle from somewhere it
// is not: such a plan is refused, the mission's fallback flies instead, and the independent
// motion check finds no jump.
TEST(FaultInjection, APlanThatDoesNotStartAtTheVehicleIsRefused)
{
    for (const Misplan how : {Misplan::Offset, Misplan::NaN, Misplan::Empty})
    {
        SCOPED_TRACE(static_cast<int>(how));
        MissionOptions options;
        options.deterministic = true;
        int *misplans = nullptr;
        options.localPlannerFactory =
            [how, &misplans](const environment::WorldPtr &world, const local::LocalPlannerSettings &settings)
        {
            auto planner = std::make_unique<MisbehavingPlanner>(world, settings, how);
            misplans = &planner->misplans;
            return planner;
        };
        const MissionResult r = runMission(corridor(), options);
        expectSafeAndExplained(r);
        EXPECT_TRUE(r.success) << r.failure;
        ASSERT_NE(misplans, nullptr);
        EXPECT_GT(*misplans, 10);
        const VehicleOutcome &v = r.vehicles[0];
        EXPECT_EQ(v.motion.jumps, 0) << v.motion.firstViolation;
        EXPECT_LE(v.motion.maxStep, 1.0 * 0.05 * (1 + 1e-6));
        EXPECT_GE(v.fallbacks, *misplans);
        const int refused = static_cast<int>(std::count_if(r.events.begin(), r.events.end(),
                                                           [](const MissionEvent &e) {
                                                               return e.type == EventType::Fallback &&
                                                                      e.detail.find("refused") != std::string::npos;
                                                           }));
        EXPECT_EQ(refused, *misplans);
        // Every plan flown starts where the vehicle is at that time.
        int matched = 0;
        for (const PlanRecord &plan : v.plans)
        {
            ASSERT_FALSE(plan.path.empty());
            for (const Vec3 &p : plan.path)
                ASSERT_TRUE(p.allFinite());
            const auto at =
                std::find_if(v.trajectory.begin(), v.trajectory.end(),
                             [&](const TrajectorySample &s) { return std::abs(s.time - plan.time) < 1e-9; });
            if (at == v.trajectory.end())
                continue;
            ++matched;
            EXPECT_LE((plan.path.front() - at->position).norm(), 1e-6) << "cycle " << plan.cycle;
        }
        EXPECT_GT(matched, static_cast<int>(v.plans.size()) / 2);
    }
}

} // namespace auvplan::mission
