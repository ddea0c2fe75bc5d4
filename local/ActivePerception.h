#pragma once
/**
 * @file ActivePerception.h
 * @brief Active Perception (thesis Sections 8.1 and 9.5, eq. 7): pull the path towards a
 *        point of interest in reach, to within r_robot + d_obsrv, without touching it.
 *
 * Well-posed form: one point of interest at a time, and one state: the state of the initial
 * path nearest to the point at the start of the solve. The upper bound of eq. 7 is soft (an
 * exact L1 penalty on a slack), so an unreachable point never makes the NLP infeasible; the
 * lower bound (do not touch) is hard.
 */

#include "local/NmpcProblem.h"
#include "local/Path.h"

#include <optional>
#include <vector>

namespace auvplan::local
{
/** @brief A point of interest not yet observed. */
struct PointOfInterestTarget
{
    int index{0}; ///< index in world.points_of_interest
    Vec3 point{Vec3::Zero()};
};

/** @brief The chosen point and the constraint for it. */
struct PerceptionChoice
{
    int poi{0};
    PerceptionTerm term;
};

/** @brief Settings of the active-perception constraint. */
struct PerceptionSettings
{
    double vehicleRadius{0.5};
    double observationDistance{2.0}; ///< d_obsrv
    double reach{6.0};               ///< only points this close to the initial path attract it (m)
    double touchMargin{0.1};         ///< the state keeps r_robot + this from the point
    double target{0.8};              ///< aim for this fraction of d_obsrv (observed with margin)
    double weight{100.0};            ///< exact-penalty weight of the slack
};

/**
 * @brief The point of interest in reach of @p guess (states 1 .. n-1) that the path passes
 *        first (smallest index of its nearest state), and the eq. (7) term on that state;
 *        nothing when none is in reach or n < 2.
 *
 * @p reference, when given, is the part of the global path the horizon covers (x_0 .. x_N):
 * a point within reach of it is in reach too, even when the initial path cuts across the
 * detour the global path makes to the point's viewpoint (a detour shorter than the horizon is
 * a chord away from the straight initial path, and the point would otherwise never attract).
 */
std::optional<PerceptionChoice> activePerception(const Path &guess, const std::vector<PointOfInterestTarget> &pois,
                                                 const PerceptionSettings &settings, const Path &reference = {});

/** @brief A point is observed when the vehicle centre comes within r_robot + d_obsrv of it. */
bool isObserved(const Vec3 &vehicle, const Vec3 &poi, double vehicleRadius, double observationDistance);

} // namespace auvplan::local
