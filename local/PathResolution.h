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

/**
 * @brief The way a vehicle that turns no tighter than a radius reaches a point from where it is
 *        and where it heads: an arc from its heading to one side, then straight on to the point
 *        (point-to-point Dubins, the terminal heading free), in the horizontal plane, z linear
 *        along the length. Written by hand: OMPL's Dubins space joins two headings; this is the
 *        free-end case's closed form (the tangent from the point to the turning circle).
 */
struct TurningPath
{
    Vec3 from{Vec3::Zero()};
    Vec3 to{Vec3::Zero()};
    Vec3 center{Vec3::Zero()}; ///< of the turning circle, at the height of the start
    double radius{0.0};
    double startAngle{0.0};      ///< of the start about the centre (rad, in the horizontal x-y frame)
    double sweep{0.0};           ///< rad turned, in [0, 2 pi)
    double turn{1.0};            ///< +1: the angle grows along the arc (x towards y), -1: it falls
    double straight{0.0};        ///< horizontal length of the straight part
    double lead{0.0};            ///< horizontal length straight on along the heading before the arc
    Vec3 forward{Vec3::UnitX()}; ///< the heading (horizontal unit)

    /** @brief Horizontal length: the lead's, the arc's and the straight part's. */
    double horizontalLength() const { return lead + radius * sweep + straight; }
    /** @brief The point at horizontal length @p s along it (clamped; the end exactly at the end). */
    Vec3 pointAt(double s) const;
    /** @brief @p intervals + 1 points equally spaced by horizontal length. */
    Path points(int intervals) const;
};

/** @brief The way above from @p from heading along @p heading (its horizontal part) to @p to,
 *         turning at @p radius towards @p side (horizontal; its part along the heading is
 *         ignored); none when @p to lies inside that turning circle (the other side reaches it),
 *         the heading is vertical or the radius not positive. With @p finalStraight > 0, the
 *         straight part is at least that long: a point inside the circle or close outside it is
 *         reached by going straight on first (TurningPath::lead), the way a vehicle that turns
 *         no tighter reaches a point close beside it and comes to it lined up. */
std::optional<TurningPath> turningPath(const Vec3 &from, const Vec3 &heading, const Vec3 &to, double radius,
                                       const Vec3 &side, double finalStraight = 0.0);

} // namespace auvplan::local
