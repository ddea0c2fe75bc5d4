#include "baselines/RrtReplanPlanner.h"

#include "baselines/ApfPlanner.h"
#include "local/InitialPathUpdate.h"
#include "local/PlanCheck.h"

#include <algorithm>
#include <chrono>

namespace auvplan::baselines
{
using environment::Vec3;

namespace
{
/// Deterministic runs: RRT* iterations (termination-condition evaluations) per cycle, the work
/// bound in place of the wall-clock share of the cycle period (the planner's convergence rule
/// usually ends planning first).
constexpr std::size_t kDeterministicIterations = 5000;
/// Deterministic runs: the time limit, a safety net only.
constexpr double kDeterministicTimeLimitS = 10.0;
} // namespace

RrtReplanPlanner::RrtReplanPlanner(environment::WorldPtr world, local::LocalPlannerSettings settings,
                                   const global::PlannerRegistry &globalPlanners, std::string globalPlanner)
  : local::LocalPlanner(std::move(world), std::move(settings))
  , globalPlanners_(globalPlanners)
  , globalPlanner_(std::move(globalPlanner))
{
}

void RrtReplanPlanner::setReference(const local::Path &reference)
{
    reference_ = local::Polyline(reference);
    progress_ = 0.0;
    progressMonitor_.reset();
}

local::LocalPlanResult RrtReplanPlanner::solve(const local::LocalPlanRequest &request)
{
    using local::LocalPlanStatus;
    const auto started = std::chrono::steady_clock::now();
    const local::LocalPlannerSettings &s = settings_;
    local::LocalPlanResult result;
    if (reference_.empty())
        setReference({request.position});
    progress_ = local::advanceProgress(request.position, reference_, progress_, s.step);
    result.stuck = progressMonitor_.update(progress_, request.time, s.stuckTime);
    const auto finish = [&](LocalPlanStatus status, local::Path path)
    {
        result.status = status;
        result.path = std::move(path);
        result.planningTimeS = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        return result;
    };

    const local::Path hold{request.position};
    if ((request.position - reference_.points().back()).norm() < 1e-6 &&
        local::checkPlan(*world_, hold, request, s).ok())
        return finish(LocalPlanStatus::ClosedForm, hold); // at the goal and safe there: stay

    // The world as this cycle sees it: moving obstacles swept over the commit time.
    environment::WorldDescription d = world_->description();
    d.movingObstacles.clear();
    for (const local::MovingObstacleEstimate &o : request.movingObstacles)
    {
        const Vec3 now = o.predict(request.time);
        const Vec3 later = o.predict(request.time + s.commitTime);
        d.obstacles.emplace_back(
            environment::Sphere{0.5 * (now + later), o.radius + 0.5 * (later - now).norm() + s.movingObstacleMargin});
    }
    const environment::WorldPtr snapshot = environment::World::create(std::move(d));

    // The goal N |k| ahead on the global path, moved back to the first free point.
    double s1 = std::min(reference_.length(), progress_ + s.horizon * s.step);
    Vec3 goal = reference_.pointAt(s1);
    while (s1 > progress_ && snapshot->clearance(goal, s.vehicleRadius).clearance < s.safetyMargin)
    {
        s1 -= 0.25 * s.step;
        goal = reference_.pointAt(s1);
    }
    std::string error;
    const auto planner = globalPlanners_.create(globalPlanner_, snapshot, &error);
    if (planner && (goal - request.position).norm() > 1e-3)
    {
        global::PlanRequest plan;
        plan.start = request.position;
        plan.goal = goal;
        plan.vehicleRadius = s.vehicleRadius;
        plan.clearance = s.safetyMargin;
        plan.step = s.step;
        plan.timeLimitS = s.deterministic ? kDeterministicTimeLimitS : s.solverTimeFraction * s.cyclePeriod();
        plan.seed = 1 + cycle_++;
        // Deterministic runs: iterations, not the clock, bound the work (LocalPlannerSettings).
        std::size_t iterations = 0;
        const global::StopCondition stop =
            s.deterministic ? global::StopCondition([&iterations] { return ++iterations > kDeterministicIterations; })
                            : global::StopCondition{};
        const global::PlanResult r = planner->plan(plan, stop);
        result.solves = 1;
        if (r.usable())
        {
            const local::PlanCheckResult check = local::checkPlan(*world_, r.waypoints, request, s);
            if (check.ok())
                return finish(LocalPlanStatus::Planned, r.waypoints);
            result.reason = "RRT* path rejected: " + check.reason;
        }
        else
        {
            result.reason = std::string("RRT*: ") + global::toString(r.status) + ": " + r.message;
        }
    }
    else if (!planner)
    {
        result.reason = error;
    }
    auto [status, path] = holdOrEvade(request, result.reason);
    return finish(status, std::move(path));
}

void registerBuiltinPlanners(local::LocalPlannerRegistry &registry, const global::PlannerRegistry &globalPlanners)
{
    registry.add(
        "apf",
        [](const environment::WorldPtr &world, const local::LocalPlannerSettings &settings)
        { return std::make_unique<ApfPlanner>(world, settings, ApfOptions::read(settings.options)); },
        "artificial potential field (baseline)", Capabilities{}, optionProblemsOf<ApfOptions>);
    registry.add(
        "rrt_replan",
        [&globalPlanners](const environment::WorldPtr &world, const local::LocalPlannerSettings &settings)
        { return std::make_unique<RrtReplanPlanner>(world, settings, globalPlanners); },
        "RRT* from scratch every cycle (baseline)", Capability::Sampling | Capability::Optimising);
}

} // namespace auvplan::baselines
