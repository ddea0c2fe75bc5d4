#pragma once
/**
 * @file PathTools.h
 * @brief Polyline helpers shared by the global planners: length, formatting, and resampling
 *        at the planner step |k| while keeping corners.
 */

#include "environment/Geometry.h"

#include <functional>
#include <string>
#include <vector>

namespace auvplan::global
{
using environment::Vec3;

/** @brief True when the straight segment [a, b] may be flown (the planner's exact motion check). */
using SegmentCheck = std::function<bool(const Vec3 &a, const Vec3 &b)>;

using environment::formatPoint; ///< "[1.000, 2.000, 3.000]" (environment/Geometry.h)

/** @brief A number with three decimals ("0.130"); "inf" and "nan" as such. */
std::string formatNumber(double value);

using environment::pathLength; ///< sum of the segment lengths (environment/Geometry.h)

/** @brief The path without consecutive duplicate points (closer than @p tolerance). */
std::vector<Vec3> removeDuplicatePoints(const std::vector<Vec3> &path, double tolerance = 1e-9);

/**
 * @brief Inserts evenly spaced points into every segment so that none is longer than
 *        @p step; every input point is kept. Sub-segments of a free segment are free.
 */
std::vector<Vec3> subdivide(const std::vector<Vec3> &path, double step);

/** @brief Turn angle (rad) at the interior vertex @p i: 0 on a straight line, pi on a reversal. */
double turnAngle(const std::vector<Vec3> &path, std::size_t i);

/** @brief Turns sharper than this are corners: resample() keeps them as waypoints. */
inline constexpr double kCornerAngle = 0.17453292519943295; // 10 degrees

/**
 * @brief Resamples a free polyline at @p step, keeping its corners.
 *
 * Corners (turns sharper than kCornerAngle), the first and the last point are kept exactly.
 * Between two corners the stretch of arc length L gets ceil(L / step) equal pieces, its
 * new points taken on the polyline at equal arc length; on a smoothed (curved) stretch the
 * chords between them are checked with @p isFree, and a stretch whose chords are not all free
 * keeps its original vertices instead (subdivided). No segment of the result is longer
 * than @p step (up to rounding), and every segment is a chord checked by @p isFree or a
 * piece of an input segment.
 */
std::vector<Vec3> resample(const std::vector<Vec3> &path, double step, const SegmentCheck &isFree);

} // namespace auvplan::global
