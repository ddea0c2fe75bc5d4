#pragma once
/**
 * @file Geometry.h
 * @brief Shapes of the world and the closed-form distance queries the planners use.
 *
 * Frame NED: x north, y east, z down (z is depth, z >= 0 under water). Metres.
 * Distances here are exact; the FCL-based broad phase in World narrows down which
 * shapes to evaluate, and tests cross-check these closed forms against FCL and brute force.
 */

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace auvplan::environment
{
/** @brief A point or vector in R^3 (NED). */
using Vec3 = Eigen::Vector3d;

/** @brief Axis-aligned bounding box. */
struct Aabb
{
    Vec3 min{Vec3::Zero()};
    Vec3 max{Vec3::Zero()};

    /** @brief True when @p p lies inside or on the box. */
    bool contains(const Vec3 &p) const;
    /** @brief True when the two boxes overlap (touching counts). */
    bool intersects(const Aabb &other) const;
    /** @brief The box grown by @p margin on every side. */
    Aabb inflated(double margin) const;
    /** @brief The smallest box containing this one and @p p. */
    Aabb extended(const Vec3 &p) const;
    /** @brief The smallest box containing both points. */
    static Aabb fromPoints(const Vec3 &a, const Vec3 &b);
};

/** @brief A sphere: a static obstacle, a moving obstacle at an instant, or a vehicle. */
struct Sphere
{
    Vec3 center{Vec3::Zero()};
    double radius{0.0};
};

/** @brief An axis-aligned box obstacle. */
struct Box
{
    Vec3 min{Vec3::Zero()};
    Vec3 max{Vec3::Zero()};
};

/** @brief Shapes a static obstacle can have. */
using StaticShape = std::variant<Sphere, Box>;

/**
 * @brief The fish-cage net: a vertical cylinder from the surface (z = 0) to @c depth.
 *
 * The vehicle stays inside it: the radial gap between the vehicle surface and the net,
 * and the gap between the vehicle surface and the net bottom, are at least netClearance.
 */
/**
 * @brief `world.cage.net`: the netting and its weighting, for the net that deforms with the
 *        current (Net.h). Defaults: a clean farm net (solidity 0.15-0.3 in aquaculture.md) and
 *        40 kN, 26 kg/m of a 157 m circumference in water (sinker rings of 25-50 kg/m were
 *        studied by Lopez et al. 2015, Lat. Am. J. Aquat. Res. 43(2)).
 */
/** @brief What the vehicles plan on when the net deforms (`world.cage.net.belief`, docs/net.md). */
enum class NetBeliefMode
{
    CurrentEstimate, ///< each vehicle its own: the shapes of the speeds its current estimate allows
    Envelope,        ///< every vehicle the same: every shape the current can give over the mission
};

/** @brief "current_estimate", "envelope". */
const char *toString(NetBeliefMode mode);

/** @brief How the net's loads are scaled (`world.cage.net.calibration`, docs/net.md). */
enum class NetCalibration
{
    FullScale,  ///< the loads scaled so that the volume loss is the full-scale cages' (Lader 2008, Klebert 2014)
    Mechanical, ///< Loland's loads as they are: the model alone, uncalibrated
};

/** @brief "full_scale", "mechanical". */
const char *toString(NetCalibration calibration);

struct NetSpec
{
    double solidity{0.25};                                 ///< Sn of the netting, 0 < Sn < 1
    double sinkerWeightN{40000.0};                         ///< total submerged weight holding the net down, N
    NetBeliefMode belief{NetBeliefMode::CurrentEstimate};  ///< what the vehicles plan on
    NetCalibration calibration{NetCalibration::FullScale}; ///< how the loads are scaled (docs/net.md)

    /** @brief Empty when valid, else every problem. */
    std::string validate() const;
};

struct Cage
{
    Eigen::Vector2d center{Eigen::Vector2d::Zero()};
    double radius{0.0};
    double depth{0.0};
    double netClearance{0.0};
    std::optional<NetSpec> net; ///< present: the net deforms with the current (else rigid)
};

/** @brief Euclidean distance from @p p to the segment [a, b]. */
double distancePointSegment(const Vec3 &p, const Vec3 &a, const Vec3 &b);

/** @brief The point of [a, b] closest to @p p, as the parameter t in [0, 1]. */
double closestParameterOnSegment(const Vec3 &p, const Vec3 &a, const Vec3 &b);

/** @brief Signed distance from @p p to the sphere surface (negative inside). */
double signedDistance(const Sphere &sphere, const Vec3 &p);

/**
 * @brief Signed distance from @p p to the box surface.
 *
 * Outside: the Euclidean distance to the box. Inside: minus the distance to the nearest
 * face. The function is continuously differentiable outside the box and across its faces.
 * When @p gradient is given it receives the gradient of the signed distance at @p p.
 */
double signedDistance(const Box &box, const Vec3 &p, Vec3 *gradient = nullptr);

/** @brief Signed distance from @p p to either shape. */
double signedDistance(const StaticShape &shape, const Vec3 &p);

/** @brief Exact minimum signed distance from the segment [a, b] to the sphere surface. */
double segmentDistance(const Sphere &sphere, const Vec3 &a, const Vec3 &b);

/**
 * @brief Exact minimum distance from the segment [a, b] to the box.
 *
 * Exact (piecewise-quadratic minimisation) when the segment misses the box; when it
 * crosses the box the result is negative (minus the deepest penetration along the
 * segment, found by golden-section search on the convex signed distance).
 */
double segmentDistance(const Box &box, const Vec3 &a, const Vec3 &b);

/** @brief Exact minimum signed distance from the segment to either shape. */
double segmentDistance(const StaticShape &shape, const Vec3 &a, const Vec3 &b);

/** @brief True when the segment [a, b] intersects the closed box. */
bool segmentIntersectsBox(const Box &box, const Vec3 &a, const Vec3 &b);

/** @brief The axis-aligned bounding box of a shape. */
Aabb boundingBox(const StaticShape &shape);

/**
 * @brief Radial gap between a vehicle surface and the net, minus the net clearance.
 *
 * Negative when the vehicle of radius @p vehicleRadius centred at @p p is closer to the
 * net wall than netClearance (or outside it). The bottom is handled by cageBottomMargin().
 */
double cageWallMargin(const Cage &cage, const Vec3 &p, double vehicleRadius);

/** @brief Gap between the vehicle surface and the net bottom, minus the net clearance. */
double cageBottomMargin(const Cage &cage, const Vec3 &p, double vehicleRadius);

/** @brief Signed distance from @p p to the faces of @p bounds (negative outside). */
double boundsMargin(const Aabb &bounds, const Vec3 &p);

/** @brief Sum of the segment lengths of a polyline (0 for fewer than two points). */
double pathLength(const std::vector<Vec3> &path);

/** @brief "[1.000, 2.000, 3.000]" with @p decimals after the point ("nan", "inf" as such);
 *         @p decimals < 0: the shortest form a person would write, "[1, 2.5, 3]" (%g). */
std::string formatPoint(const Vec3 &p, int decimals = 3);

} // namespace auvplan::environment
