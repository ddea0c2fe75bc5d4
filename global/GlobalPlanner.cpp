#include "global/GlobalPlanner.h"

#include "global/PathTools.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace auvplan::global
{
const char *toString(PlanStatus status)
{
    switch (status)
    {
    case PlanStatus::ExactSolution:
        return "exact solution";
    case PlanStatus::ApproximateSolution:
        return "approximate solution";
    case PlanStatus::Timeout:
        return "timeout";
    case PlanStatus::NoSolution:
        return "no solution";
    case PlanStatus::InvalidStart:
        return "invalid start";
    case PlanStatus::InvalidGoal:
        return "invalid goal";
    case PlanStatus::InvalidRequest:
        return "invalid request";
    }
    return "unknown status";
}

std::string PlanRequest::validate() const
{
    std::ostringstream problems;
    const auto complain = [&problems](const std::string &what)
    {
        if (problems.tellp() > 0)
            problems << "; ";
        problems << what;
    };
    if (!start.allFinite())
        complain("start must be finite, got " + formatPoint(start));
    if (!goal.allFinite())
        complain("goal must be finite, got " + formatPoint(goal));
    if (!(std::isfinite(vehicleRadius) && vehicleRadius > 0.0))
        complain("vehicleRadius must be finite and > 0, got " + formatNumber(vehicleRadius));
    if (!(std::isfinite(clearance) && clearance >= 0.0))
        complain("clearance must be finite and >= 0, got " + formatNumber(clearance));
    if (!(std::isfinite(step) && step > 0.0))
        complain("step must be finite and > 0, got " + formatNumber(step));
    // +infinity is allowed: the caller's stop condition then ends planning.
    if (!(timeLimitS > 0.0))
        complain("timeLimitS must be > 0, got " + formatNumber(timeLimitS));
    if (iterationLimit && *iterationLimit == 0)
        complain("iterationLimit must be > 0 when set, got 0");
    if (costThreshold && !(*costThreshold > 0.0))
        complain("costThreshold must be > 0 (or +infinity to stop at the first solution), got " +
                 formatNumber(*costThreshold));
    if (maxClimbAngle && !(*maxClimbAngle > 0.0 && *maxClimbAngle <= M_PI / 2))
        complain("maxClimbAngle must be in (0, pi/2], got " + formatNumber(*maxClimbAngle));
    for (std::size_t i = 0; i < viaPoints.size(); ++i)
    {
        if (!viaPoints[i].allFinite())
            complain("viaPoints[" + std::to_string(i) + "] must be finite, got " + formatPoint(viaPoints[i]));
    }
    return problems.str();
}

StopCondition StopCondition::after(double seconds)
{
    using Clock = std::chrono::steady_clock;
    if (!(seconds < std::chrono::duration<double>(Clock::duration::max()).count() / 2.0))
        return StopCondition{}; // effectively never (also for +infinity)
    const Clock::time_point deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    return StopCondition([deadline] { return Clock::now() >= deadline; });
}

void GlobalPlanner::setWorld(environment::WorldPtr world)
{
    if (!world)
        throw std::invalid_argument("GlobalPlanner::setWorld: the world must not be null");
    world_ = std::move(world);
}

PlanResult GlobalPlanner::plan(const PlanRequest &request, const StopCondition &stop)
{
    const auto started = std::chrono::steady_clock::now();
    PlanResult result;
    if (const std::string problem = request.validate(); !problem.empty())
    {
        result.status = PlanStatus::InvalidRequest;
        result.message = name() + ": " + problem;
    }
    else
    {
        result = solve(request, stop);
    }
    result.planner = name();
    result.seed = request.seed;
    const bool solution =
        result.status == PlanStatus::ExactSolution || result.status == PlanStatus::ApproximateSolution;
    if (solution)
    {
        PlanRequest checkedAs = request;
        if (result.status == PlanStatus::ApproximateSolution && !result.waypoints.empty())
            checkedAs.goal = result.waypoints.back();
        if (const std::string problem = checkPath(result.waypoints, checkedAs); !problem.empty())
        {
            result.status = PlanStatus::NoSolution;
            result.message = name() + ": the path fails the exact check, not returned: " + problem;
        }
    }
    if (result.status != PlanStatus::ExactSolution && result.status != PlanStatus::ApproximateSolution)
    {
        result.waypoints.clear();
        result.length = 0.0;
    }
    result.planningTimeS = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return result;
}

std::string GlobalPlanner::checkPath(const std::vector<Vec3> &path, const PlanRequest &request) const
{
    if (!world_)
        return "the planner has no world";
    if (path.empty())
        return "the path is empty";
    for (std::size_t i = 0; i < path.size(); ++i)
    {
        if (!path[i].allFinite())
            return "waypoint " + std::to_string(i) + " is not finite: " + formatPoint(path[i]);
    }
    if (path.front() != request.start)
        return "the path starts at " + formatPoint(path.front()) + ", not at the start " + formatPoint(request.start);
    if (path.back() != request.goal)
        return "the path ends at " + formatPoint(path.back()) + ", not at the goal " + formatPoint(request.goal);

    const double radius = request.vehicleRadius;
    if (path.size() == 1)
    {
        if (!world_->segmentIsFree(path.front(), path.front(), radius, 0.0))
        {
            return "waypoint 0 " + formatPoint(path.front()) + " is in collision (" +
                   world_->segmentClearance(path.front(), path.front(), radius).describe() + ")";
        }
        return {};
    }
    const std::size_t segments = path.size() - 1;
    for (std::size_t i = 0; i < segments; ++i)
    {
        if (!world_->segmentIsFree(path[i], path[i + 1], radius, 0.0))
        {
            return "segment " + std::to_string(i) + " of " + std::to_string(segments) + " (" + formatPoint(path[i]) +
                   " -> " + formatPoint(path[i + 1]) + ") is not free for a vehicle of radius " + formatNumber(radius) +
                   " m: " + world_->segmentClearance(path[i], path[i + 1], radius).describe();
        }
    }
    return {};
}

} // namespace auvplan::global
