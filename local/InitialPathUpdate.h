#pragma once
/**
 * @file InitialPathUpdate.h
 * @brief Initial Path Update (thesis Section 9.1, Algorithm 1): the path the optimisation
 *        starts from, recomputed from the vehicle's current state every cycle.
 */

#include "local/Path.h"

namespace auvplan::local
{
/**
 * @brief Algorithm 1: the straight path from @p state to @p goal with states about
 *        @p step apart.
 *
 * n = ||goal - x_0|| / |k| + 1 states (eq. 9, rounded up so no step exceeds |k|) and
 * k = (goal - x_0) / (n - 1) (eq. 10); x_i = x_0 + i k. A single state when state == goal.
 */
Path initialPathUpdate(const Vec3 &state, const Vec3 &goal, double step);

/**
 * @brief The vehicle's progress (arc length) along @p reference: its projection searched in
 *        a window ahead of @p progress, never more than one @p step behind it (so that a path
 *        folding back on itself does not make the vehicle jump to a later pass).
 */
double advanceProgress(const Vec3 &state, const Polyline &reference, double progress, double step);

/**
 * @brief Algorithm 1 along a reference (the global path) instead of the straight line.
 *
 * The vehicle is projected onto @p reference at or after @p progress (updated: the new
 * progress never moves backwards by more than one step); the path runs from @p state to
 * the reference one step ahead of the projection, then along the reference to its end, with
 * states equally spaced about @p step apart. With a straight reference this is Algorithm 1.
 */
Path referencePathUpdate(const Vec3 &state, const Polyline &reference, double &progress, double step);

} // namespace auvplan::local
