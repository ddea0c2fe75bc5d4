#pragma once
/**
 * @file PlanningClearance.h
 * @brief The clearance rule the global planners plan with, in one place.
 *
 * A vehicle centre p is free for planning when
 *  - it is inside the workspace bounds (bounds margin >= 0: the centre may touch a face, e.g.
 *    the water surface z = 0 where the case studies start), and
 *  - its clearance to the net and to every static obstacle is at least @c clearance
 *    (PlanRequest::clearance) beyond the vehicle radius.
 * Moving obstacles are the local planner's job and are not in scope.
 *
 * With World's conventions this is exactly the world's query for a vehicle of radius
 * (radius + clearance) with margin 0: bounds margins do not depend on the radius, net and
 * obstacle clearances drop by exactly the extra radius. So segments are checked with the
 * world's exact swept-sphere test World::segmentIsFree(a, b, radius + clearance, 0).
 * (Passing @c clearance as the margin instead would also demand it from the bounds faces
 * and reject every start on the surface.)
 */

#include "environment/World.h"

#include <cmath>
#include <optional>
#include <string>

namespace auvplan::global
{
using environment::Vec3;

/** @brief The planning clearance rule for one request: world, vehicle radius and extra clearance. */
class PlanningClearance
{
public:
    /** @brief The rule for a vehicle of radius @p radius keeping @p clearance beyond it. */
    PlanningClearance(environment::WorldPtr world, double radius, double clearance);

    /** @brief True when a vehicle centred at @p p is free for planning. */
    bool stateIsFree(const Vec3 &p) const;

    /** @brief Signed planning clearance at @p p (>= 0 when free): min(bounds margin, obstacle clearance - clearance).
     */
    double stateClearance(const Vec3 &p) const;

    /** @brief True when every point of [a, b] is free (exact swept-sphere check) and the
     *         segment climbs or dives no steeper than the climb limit, when there is one. */
    bool segmentIsFree(const Vec3 &a, const Vec3 &b) const;

    /** @brief Segments steeper than @p angle (rad from the horizontal) are not free; empty: no limit. */
    void setMaxClimbAngle(std::optional<double> angle)
    {
        maxClimbTangent_ = angle ? std::optional<double>(std::tan(*angle)) : std::nullopt;
    }
    /** @brief True when [a, b] is within the climb limit (always, without one). */
    bool climbIsAllowed(const Vec3 &a, const Vec3 &b) const;

    /**
     * @brief Empty when @p p is free, else why not, naming what it hits, e.g.
     *        "start [1.000, 2.000, 3.000] is 0.100 m from static obstacle 2, less than the
     *        required clearance 0.200 m". @p what names the point ("start", "goal", ...).
     */
    std::string pointProblem(const Vec3 &p, const std::string &what) const;

    const environment::WorldPtr &world() const { return world_; }
    double radius() const { return radius_; }
    double clearance() const { return clearance_; }

private:
    environment::WorldPtr world_;
    double radius_;
    double clearance_;
    std::optional<double> maxClimbTangent_;
};

} // namespace auvplan::global
