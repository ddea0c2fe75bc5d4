#pragma once
/**
 * @file WaypointPlanner.h
 * @brief The "waypoints" global planner: flies the route it is given.
 *
 * The plan is start -> request.viaPoints -> goal (a scenario's `vehicles[i].waypoints` for
 * the leg). Every point and every segment is checked with the world's exact check for the
 * vehicle radius; the first one that fails is named in a NoSolution (or InvalidStart /
 * InvalidGoal) result. A route that is collision-free but closer to something than
 * PlanRequest::clearance is still flown (the route is the user's), and the message says so.
 * The route is resampled at PlanRequest::step; every given point is kept.
 */

#include "global/GlobalPlanner.h"

namespace auvplan::global
{
/** @brief Returns the given waypoint route after checking it. */
class WaypointPlanner : public GlobalPlanner
{
public:
    /** @brief The registered name. */
    static constexpr const char *kName = "waypoints";

    explicit WaypointPlanner(environment::WorldPtr world)
      : GlobalPlanner(std::move(world))
    {
    }

    std::string name() const override { return kName; }

protected:
    PlanResult solve(const PlanRequest &request, const StopCondition &stop) override;
};

} // namespace auvplan::global
