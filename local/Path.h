#pragma once
/**
 * @file Path.h
 * @brief Polylines in R^3 parameterised by arc length: the global reference path, the
 *        initial paths and the locally optimal paths of the NMPC.
 */

#include "environment/Geometry.h"

#include <vector>

namespace auvplan::local
{
using environment::Vec3;

/** @brief A sequence of states. */
using Path = std::vector<Vec3>;

using environment::pathLength; ///< total length of a path (environment/Geometry.h)

/** @brief A polyline with its cumulative arc length; immutable. */
class Polyline
{
public:
    Polyline() = default;
    explicit Polyline(Path points);

    const Path &points() const { return points_; }
    bool empty() const { return points_.empty(); }
    double length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }

    /** @brief The point at arc length @p s (clamped to [0, length()]). */
    Vec3 pointAt(double s) const;

    /** @brief Arc length of the point of the polyline closest to @p p, searched in [sMin, sMax]. */
    double project(const Vec3 &p, double sMin, double sMax) const;

    /** @brief The part between arc lengths @p s0 and @p s1 (s0 <= s1), corners included. */
    Path between(double s0, double s1) const;

private:
    Path points_;
    std::vector<double> cumulative_;
};

/**
 * @brief @p intervals + 1 states equally spaced by arc length along @p path (both ends kept).
 */
Path resampleEqually(const Path &path, int intervals);

/**
 * @brief States at most @p step apart along @p path: ceil(length / step) equal intervals.
 */
Path resampleAtStep(const Path &path, double step);

/**
 * @brief eq. (14): the time each state is reached, from @p startTime at constant @p speed.
 */
std::vector<double> timeStamps(const Path &path, double speed, double startTime);

/** @brief The angle between directions @p a and @p b (rad, in [0, pi]; 0 when either is zero). */
double angleBetween(const Vec3 &a, const Vec3 &b);

/** @brief The angle of direction @p d from the horizontal (rad, in [0, pi/2]), up or down. */
double climbAngle(const Vec3 &d);

/** @brief The largest angle between consecutive segments (rad); 0 for fewer than 3 states. */
double maxTurnAngle(const Path &path, double minSegment = 1e-6);

/** @brief The steepest segment angle from the horizontal (rad). */
double maxClimbAngle(const Path &path, double minSegment = 1e-6);

} // namespace auvplan::local
