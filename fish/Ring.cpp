#include "fish/Ring.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace auvplan::fish
{
namespace
{
/// Fish closer than this to the axis (m) count as on it (their circle is a point).
constexpr double kOnAxis = 1e-6;
/// A fish whose circle is seen less than this share is weighted as if seen this much (bounds
/// the weight of a fish glimpsed at the edge of the range).
constexpr double kLeastShareSeen = 0.05;
/// The most grid nodes a density may have (RingDensity::cellFor keeps within it).
constexpr double kMostNodes = 4e6;
} // namespace

double RingDensity::cellFor(double radius, double depth, double finest)
{
    return std::max(finest, std::sqrt(radius * depth / (0.25 * kMostNodes)));
}

double RingDensity::shareWithin(double r, double z, double ringRadius, double ringDepth, double distance)
{
    const double dz = z - ringDepth;
    if (r < kOnAxis || ringRadius < kOnAxis) // one of the two on the axis: all or nothing
        return std::hypot(r - ringRadius, dz) <= distance ? 1.0 : 0.0;
    const double c = (r * r + ringRadius * ringRadius + dz * dz - distance * distance) / (2.0 * r * ringRadius);
    return std::acos(std::clamp(c, -1.0, 1.0)) / M_PI;
}

RingDensity::RingDensity(const std::vector<Vec3> &seen, const Vec3 &axisXY, double radius, double depth, double reach,
                         std::optional<Viewpoint> from, double cell)
  : axis_(axisXY.x(), axisXY.y(), 0.0)
  , radius_(radius)
  , depth_(depth)
  , reach_(reach)
  , cell_(cell)
{
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (!positive(radius) || !positive(depth) || !positive(reach) || !positive(cell) || !axisXY.allFinite() ||
        (from && (!positive(from->range) || !from->position.allFinite())))
        throw std::invalid_argument("RingDensity: the axis must be finite and the radius, depth, reach, cell and "
                                    "range finite and > 0");
    if (radius / cell * (depth / cell) > kMostNodes)
        throw std::invalid_argument("RingDensity: a grid of " + std::to_string(radius / cell) + " x " +
                                    std::to_string(depth / cell) + " cells is too fine (cell " + std::to_string(cell) +
                                    " m); at most " + std::to_string(kMostNodes) + " nodes");
    nr_ = static_cast<int>(std::ceil(radius / cell)) + 1;
    nz_ = static_cast<int>(std::ceil(depth / cell)) + 1;
    grid_.assign(static_cast<std::size_t>(nr_) * static_cast<std::size_t>(nz_), 0.0);

    // The fish by circle (to the grid's spacing), with their weights: fewer circles to spread.
    std::map<std::pair<long, long>, std::pair<Vec3, double>> circles; // (r, z) sums and weight
    double fromR = 0.0;
    if (from)
        fromR = std::hypot(from->position.x() - axis_.x(), from->position.y() - axis_.y());
    for (const Vec3 &p : seen)
    {
        if (!p.allFinite())
            continue;
        const double r = std::hypot(p.x() - axis_.x(), p.y() - axis_.y());
        double weight = 1.0;
        if (from)
            weight = 1.0 / std::max(kLeastShareSeen, shareWithin(fromR, from->position.z(), r, p.z(), from->range));
        fish_ += weight;
        auto &sum = circles.try_emplace({std::lround(r / cell), std::lround(p.z() / cell)}, Vec3::Zero(), 0.0)
                        .first->second; // Eigen leaves a Vec3 uninitialised
        sum.first += weight * Vec3(r, p.z(), 0.0);
        sum.second += weight;
    }
    for (const auto &[key, sum] : circles)
    {
        const double ringR = sum.first.x() / sum.second, ringZ = sum.first.y() / sum.second;
        const int i0 = std::max(0, static_cast<int>(std::floor((ringR - reach) / cell)));
        const int i1 = std::min(nr_ - 1, static_cast<int>(std::ceil((ringR + reach) / cell)));
        const int j0 = std::max(0, static_cast<int>(std::floor((ringZ - reach) / cell)));
        const int j1 = std::min(nz_ - 1, static_cast<int>(std::ceil((ringZ + reach) / cell)));
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i)
                grid_[static_cast<std::size_t>(i + nr_ * j)] +=
                    sum.second * shareWithin(i * cell, j * cell, ringR, ringZ, reach);
    }
    int iLo = nr_, jLo = nz_, jHi = -1;
    for (int j = 0; j < nz_; ++j)
        for (int i = 0; i < nr_; ++i)
            if (grid_[static_cast<std::size_t>(i + nr_ * j)] > 0.0)
            {
                iLo = std::min(iLo, i);
                jLo = std::min(jLo, j);
                jHi = std::max(jHi, j);
            }
    if (jHi >= 0) // a node's neighbours (one cell) read it bilinearly
    {
        zLo_ = (jLo - 1) * cell;
        zHi_ = (jHi + 1) * cell;
        const double rLo = std::max(0.0, (iLo - 1) * cell);
        rLo2_ = rLo * rLo;
    }
}

double RingDensity::within(const Vec3 &p) const
{
    if (!(p.z() > zLo_ && p.z() < zHi_ && p.z() >= 0.0 && p.z() <= depth_))
        return 0.0;
    const double dx = p.x() - axis_.x(), dy = p.y() - axis_.y(), r2 = dx * dx + dy * dy;
    if (r2 < rLo2_)
        return 0.0;
    const double r = std::sqrt(r2);
    if (!(r <= radius_))
        return 0.0;
    const double u = r / cell_, v = p.z() / cell_;
    const int i = std::min(nr_ - 2, static_cast<int>(u)), j = std::min(nz_ - 2, static_cast<int>(v));
    const double a = u - i, b = v - j;
    const auto at = [this](int ii, int jj) { return grid_[static_cast<std::size_t>(ii + nr_ * jj)]; };
    return (1.0 - b) * ((1.0 - a) * at(i, j) + a * at(i + 1, j)) +
           b * ((1.0 - a) * at(i, j + 1) + a * at(i + 1, j + 1));
}

} // namespace auvplan::fish
