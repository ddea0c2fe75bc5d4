#pragma once
/**
 * @file Inspection.h
 * @brief Which vehicle looks at which point of interest, and from where.
 *
 * The thesis's active perception only attracts the path to points that happen to lie near
 * it. auvplan also routes the global path past every point of interest: each point gets a
 * viewpoint (a free position within observation distance of it) and is assigned to the
 * vehicle and leg where visiting the viewpoint costs the least detour (cheapest insertion);
 * the leg's global path then runs through its viewpoints in order. Near the point the NMPC's
 * active-perception constraint (eq. 7) keeps the path within observation distance.
 */

#include "scenario/Scenario.h"

#include <optional>
#include <string>
#include <vector>

namespace auvplan::mission
{
/** @brief A place to look at a point of interest from. */
struct Viewpoint
{
    int poi{0}; ///< index in world.points_of_interest
    Vec3 position{Vec3::Zero()};
};

/** @brief The viewpoints of one leg, in the order they are visited. */
struct LegInspection
{
    std::vector<Viewpoint> viewpoints;
};

/** @brief Inspection plan of every vehicle: per vehicle, per leg. */
struct InspectionPlan
{
    std::vector<std::vector<LegInspection>> legs; ///< [vehicle][leg]
    std::vector<int> unreachable;                 ///< points with no free viewpoint
    std::vector<int> unrouted; ///< points left to active perception alone (fixed routes, opportunistic inspection)
};

/**
 * @brief A free viewpoint for @p poi for a vehicle of radius @p radius keeping @p clearance:
 *        at distance radius + @p fraction * observationDistance from the point, towards
 *        @p preferred first, then the cage axis, then 26 grid directions, each also closer;
 *        then, for points nearer the net or an obstacle than the vehicle may go, farther
 *        (0.7, 0.8, 0.9 of the observation distance) in the same directions. Nothing when none
 *        is free.
 */
std::optional<Vec3> findViewpoint(const environment::World &world, const Vec3 &poi, double radius, double clearance,
                                  double observationDistance, const Vec3 &preferred, double fraction = 0.5);

/**
 * @brief Assign every point of interest to a vehicle's leg by cheapest insertion. Vehicles
 *        that fly a fixed route (the global planner follows given via-points,
 *        @p plannerFollowsViaPoints, and they give waypoints) are not routed.
 */
InspectionPlan planInspection(const Scenario &scenario, bool plannerFollowsViaPoints);

} // namespace auvplan::mission
