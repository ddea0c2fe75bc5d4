#pragma once
/**
 * @file PathResolution.h
 * @brief Path Resolution (thesis Section 9.2, Algorithm 2): keep the spacing of the
 *        optimised states near |k| by choosing how many states the horizon holds.
 */

#include "local/Path.h"

namespace auvplan::local
{
/**
 * @brief eq. (11)-(12): the number of intervals n = l_f / |k| (rounded up) that spaces a
 *        path of length l_f (the previous locally optimal path) |k| apart; at least 1.
 */
int resolutionIntervals(const Path &previousOptimal, double step);

/**
 * @brief Algorithm 2: the initial path inside the horizon, n + 1 states on the straight line
 *        from @p horizonStart (x_0) to @p horizonEnd (x_N), with k = (x_N - x_0) / n (eq. 13)
 *        and n = resolutionIntervals(previousOptimal, step).
 */
Path pathResolution(const Vec3 &horizonStart, const Vec3 &horizonEnd, const Path &previousOptimal, double step);

/** @brief @p intervals + 1 states equally spaced on the straight line from @p from to @p to
 *         (both exact): Algorithm 2's initial path once n is chosen; the NMPC's cold start. */
Path straightPath(const Vec3 &from, const Vec3 &to, int intervals);

/**
 * @brief The warm-start counterpart of Algorithm 2: @p intervals + 1 states equally spaced
 *        along @p route (the previous locally optimal path from the vehicle, joined to the new
 *        horizon end), so the solver starts from the previous solution instead of a line.
 */
Path resolveAlong(const Path &route, int intervals);

} // namespace auvplan::local
