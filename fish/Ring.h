#pragma once
/**
 * @file Ring.h
 * @brief Where a circling school will be, for a route that has to keep out of its way
 *        (`planner.global.disturbance_weight`, issue 16).
 *
 * Salmon in a sea cage circle the cage axis in a ring (Johansson et al. 2014, PLoS One
 * 9(5):e97635; fish/School.h): where a fish is now says at which radius and depth fish will
 * pass, not at which azimuth. So a fish seen at radius r_i from the cage axis and depth z_i
 * counts as spread evenly round the circle (r_i, z_i). The expected number of fish within a
 * distance R of a point x at (r, z) is then
 *
 *     N_R(x) = sum_i w_i * acos(clamp((r^2 + r_i^2 + (z - z_i)^2 - R^2) / (2 r r_i), -1, 1)) / pi,
 *
 * the share of each fish's circle inside the sphere of radius R round x (exact for fish spread
 * evenly round the axis). A vehicle that sees only as far as its sensors' range S sees only
 * part of a circle: a fish seen counts with weight w_i = 1 / (the share of its circle within S
 * of the vehicle), the Horvitz-Thompson estimator of the whole ring's count from what can be
 * seen (a fish whose circle is all within S counts once). Azimuth-free, so it does not go stale
 * as the school turns; it leaves out that fish flee the vehicle (they move off its route).
 *
 * N_R is tabulated on a grid of (r, z) once (every fish's circle only touches the nodes within
 * R of it) and read bilinearly, so a query costs a few nanoseconds: the global planner asks it
 * at every interpolated state of every motion. Written by hand: no Debian package does this.
 */

#include "environment/Geometry.h"

#include <optional>
#include <string>
#include <vector>

namespace auvplan::fish
{
using environment::Vec3;

/** @brief Where the fish were seen from, and how far (for the weights; see the file comment). */
struct Viewpoint
{
    Vec3 position{Vec3::Zero()};
    double range{0.0}; ///< m, > 0
};

/** @brief The expected number of fish within a distance of a point (the file comment). */
class RingDensity
{
public:
    /**
     * @brief From the fish @p seen (NED positions) round the vertical axis through
     *        @p axisXY, for points within @p radius of the axis and between depth 0 and
     *        @p depth, within @p reach of them; the fish seen from @p from (none: every fish
     *        was seen). @p cell is the grid's spacing. Throws std::invalid_argument on a
     *        non-finite or non-positive size, or a grid of more than 4 million nodes (cellFor).
     */
    RingDensity(const std::vector<Vec3> &seen, const Vec3 &axisXY, double radius, double depth, double reach,
                std::optional<Viewpoint> from = std::nullopt, double cell = 0.25);

    /** @brief N_R at @p p (fish); 0 outside the grid's radius and depths. */
    double within(const Vec3 &p) const;

    /** @brief The fish the estimate stands for (the sum of the weights). */
    double fish() const { return fish_; }
    double reach() const { return reach_; }

    /** @brief A grid spacing for a cage @p radius by @p depth: @p finest, or coarser where that
     *         would make more than a million nodes (a quarter of what the constructor accepts). */
    static double cellFor(double radius, double depth, double finest = 0.25);

    /** @brief The share of the horizontal circle (radius @p ringRadius round the axis, depth
     *         @p ringDepth) within @p distance of the point at @p r from the axis and depth @p z. */
    static double shareWithin(double r, double z, double ringRadius, double ringDepth, double distance);

private:
    Vec3 axis_;
    double radius_, depth_, reach_, cell_;
    int nr_, nz_;
    std::vector<double> grid_; ///< N_R at (i * cell, j * cell), i + nr_ * j
    double fish_{0.0};
    /// Where the grid is not 0: depths [zLo_, zHi_], radii from rLo_ (a query outside is 0 at once).
    double zLo_{1.0}, zHi_{-1.0}, rLo2_{0.0};
};

} // namespace auvplan::fish
