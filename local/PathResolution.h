#pragma once
/**
 * @file PathResolution.h
 * @brief Path Resolution (thesis Section 9.2, Algorithm 2): keep the spacing of the
 *        optimised states near |k| by choosing how many states the horizon holds.
 */

#include "local/Path.h"

#include <optional>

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

/**
 * @brief A way from @p from to @p to for a vehicle that may climb and dive no steeper than
 *        atan(@p climbTangent): an arc in the horizontal plane, bulging to the side @p bulge
 *        points to (horizontal; its part along the chord is ignored), long enough that z, linear
 *        along it, keeps to that slope. Its radius is the natural one for that length when that is
 *        at least @p minRadius; else the arc has @p minRadius and goes round as often as the
 *        length needs (a helix when the ends are above each other). Written by hand: no library
 *        we use builds climb-limited curves for a hovering vehicle.
 */
struct ClimbingArc
{
    Vec3 center{Vec3::Zero()}; ///< at the height of the start
    Vec3 u{Vec3::UnitX()};     ///< horizontal frame: along the chord
    Vec3 b{Vec3::UnitY()};     ///< horizontal frame: the bulge's side
    double radius{0.0};
    double startAngle{0.0}; ///< of the start about the centre, in the (u, b) frame
    double sweep{0.0};      ///< rad, travelled clockwise in the (u, b) frame; may exceed 2 pi
    Vec3 from{Vec3::Zero()};
    Vec3 to{Vec3::Zero()};

    /** @brief The point a share @p t in [0, 1] of the sweep along (the end exactly at 1). */
    Vec3 point(double t) const;
    /** @brief @p intervals + 1 points equally spaced in angle (and so in length). */
    Path points(int intervals) const;
    /** @brief Horizontal length (radius x sweep). */
    double horizontalLength() const { return radius * sweep; }
};

/** @brief The arc above, or none when the straight line from @p from to @p to keeps to the
 *         slope already (or the ends coincide, or @p climbTangent is not positive). */
std::optional<ClimbingArc> climbingArc(const Vec3 &from, const Vec3 &to, double climbTangent, double minRadius,
                                       const Vec3 &bulge);

} // namespace auvplan::local
