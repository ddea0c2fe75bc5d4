#include "global/WaypointPlanner.h"

#include "global/PathTools.h"
#include "global/PlanningClearance.h"

#include <chrono>

namespace auvplan::global
{
PlanResult WaypointPlanner::solve(const PlanRequest &request, const StopCondition & /*stop*/)
{
    PlanResult result;
    const auto finish = [&](PlanStatus status, std::string message)
    {
        result.status = status;
        result.message = std::move(message);
        return result;
    };

    // The route is the user's: it must be collision-free (margin 0); the requested clearance
    // is only reported.
    const PlanningClearance collision(world(), request.vehicleRadius, 0.0);
    if (const std::string problem = collision.pointProblem(request.start, "start"); !problem.empty())
        return finish(PlanStatus::InvalidStart, problem);
    if (const std::string problem = collision.pointProblem(request.goal, "goal"); !problem.empty())
        return finish(PlanStatus::InvalidGoal, problem);

    std::vector<Vec3> route;
    route.reserve(request.viaPoints.size() + 2);
    route.push_back(request.start);
    route.insert(route.end(), request.viaPoints.begin(), request.viaPoints.end());
    route.push_back(request.goal);

    for (std::size_t i = 0; i < request.viaPoints.size(); ++i)
    {
        const std::string what = "waypoint " + std::to_string(i);
        if (const std::string problem = collision.pointProblem(request.viaPoints[i], what); !problem.empty())
            return finish(PlanStatus::NoSolution, problem);
    }
    double smallestClearance = std::numeric_limits<double>::infinity();
    std::string closest;
    for (std::size_t i = 0; i + 1 < route.size(); ++i)
    {
        const auto clearance = world()->segmentClearance(route[i], route[i + 1], request.vehicleRadius);
        if (!world()->segmentIsFree(route[i], route[i + 1], request.vehicleRadius, 0.0))
        {
            return finish(PlanStatus::NoSolution, "route segment " + std::to_string(i) + " (" + formatPoint(route[i]) +
                                                      " -> " + formatPoint(route[i + 1]) +
                                                      ") is not free: " + clearance.describe());
        }
        if (clearance.clearance < smallestClearance)
        {
            smallestClearance = clearance.clearance;
            closest = "segment " + std::to_string(i) + " keeps " + clearance.describe();
        }
    }

    std::vector<Vec3> waypoints = subdivide(removeDuplicatePoints(route), request.step);
    if (waypoints.size() == 1)
        waypoints.push_back(request.goal); // start == goal: a zero-length leg
    waypoints.front() = request.start;
    waypoints.back() = request.goal;
    result.waypoints = std::move(waypoints);
    result.length = pathLength(result.waypoints);
    std::string message = "route of " + std::to_string(route.size()) + " points, " + formatNumber(result.length) +
                          " m, " + std::to_string(result.waypoints.size()) + " waypoints";
    if (smallestClearance < request.clearance)
        message += "; closer than the requested clearance " + formatNumber(request.clearance) + " m: " + closest;
    return finish(PlanStatus::ExactSolution, message);
}

} // namespace auvplan::global
