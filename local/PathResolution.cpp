#include "local/PathResolution.h"

#include <algorithm>
#include <cmath>

namespace auvplan::local
{
int resolutionIntervals(const Path &previousOptimal, double step)
{
    const double lf = pathLength(previousOptimal);                     // eq. (11)
    return std::max(1, static_cast<int>(std::ceil(lf / step - 1e-9))); // eq. (12)
}

Path pathResolution(const Vec3 &horizonStart, const Vec3 &horizonEnd, const Path &previousOptimal, double step)
{
    return straightPath(horizonStart, horizonEnd, resolutionIntervals(previousOptimal, step)); // k: eq. (13)
}

Path straightPath(const Vec3 &from, const Vec3 &to, int intervals)
{
    Path path;
    path.reserve(static_cast<std::size_t>(intervals + 1));
    for (int i = 0; i <= intervals; ++i)
        path.push_back(from + (to - from) * (static_cast<double>(i) / intervals));
    path.back() = to;
    return path;
}

Path resolveAlong(const Path &route, int intervals)
{
    return resampleEqually(route, intervals);
}

Vec3 ClimbingArc::point(double t) const
{
    if (t <= 0.0)
        return from;
    if (t >= 1.0)
        return to;
    const double a = startAngle - t * sweep;
    Vec3 p = center + radius * (std::cos(a) * u + std::sin(a) * b);
    p.z() = from.z() + t * (to.z() - from.z());
    return p;
}

Path ClimbingArc::points(int intervals) const
{
    intervals = std::max(1, intervals);
    Path path;
    path.reserve(static_cast<std::size_t>(intervals + 1));
    for (int i = 0; i <= intervals; ++i)
        path.push_back(point(static_cast<double>(i) / intervals));
    return path;
}

std::optional<ClimbingArc> climbingArc(const Vec3 &from, const Vec3 &to, double climbTangent, double minRadius,
                                       const Vec3 &bulge)
{
    const Vec3 d = to - from;
    const double dz = std::abs(d.z());
    const double c = std::hypot(d.x(), d.y());
    if (!(climbTangent > 0.0) || dz <= climbTangent * c)
        return std::nullopt;
    const double length = dz / climbTangent; // the horizontal length the slope needs (> c)
    ClimbingArc arc;
    arc.from = from;
    arc.to = to;
    // The frame: u along the chord, b across it towards the bulge.
    Vec3 side(bulge.x(), bulge.y(), 0.0);
    if (c > 1e-9)
    {
        arc.u = Vec3(d.x() / c, d.y() / c, 0.0);
        side -= side.dot(arc.u) * arc.u;
        if (side.norm() < 1e-9)
            side = Vec3(-arc.u.y(), arc.u.x(), 0.0);
        arc.b = side.normalized();
    }
    else
    {
        if (side.norm() < 1e-9)
            side = Vec3::UnitY();
        arc.b = side.normalized();
        arc.u = Vec3(arc.b.y(), -arc.b.x(), 0.0);
    }
    // The natural arc: chord c, length `length`, so sin(sweep / 2) / (sweep / 2) = c / length,
    // sweep in (0, 2 pi]; bisection (the ratio falls monotonically on that interval).
    const double ratio = c / length;
    double lo = 0.0, hi = 2.0 * M_PI;
    for (int k = 0; k < 60; ++k)
    {
        const double mid = 0.5 * (lo + hi);
        const double x = 0.5 * mid;
        (std::sin(x) / x > ratio ? lo : hi) = mid;
    }
    double sweep = 0.5 * (lo + hi);
    double radius = length / sweep;
    double reduced = sweep; // the sweep modulo full turns, in (0, 2 pi]
    if (radius < minRadius)
    {
        // The smallest sweep at minRadius that is long enough: the short arc, the long one, then
        // each again with full turns added.
        radius = minRadius;
        const double shortArc = 2.0 * std::asin(std::min(1.0, c / (2.0 * radius)));
        const double needed = length / radius;
        for (int turns = 0;; ++turns)
        {
            const double base = 2.0 * M_PI * turns;
            if (shortArc > 1e-12 && base + shortArc >= needed)
            {
                sweep = base + shortArc;
                reduced = shortArc;
                break;
            }
            if (base + 2.0 * M_PI - shortArc >= needed)
            {
                sweep = base + 2.0 * M_PI - shortArc;
                reduced = 2.0 * M_PI - shortArc;
                break;
            }
        }
    }
    arc.radius = radius;
    arc.sweep = sweep;
    const Vec3 middle(from.x() + 0.5 * d.x(), from.y() + 0.5 * d.y(), from.z());
    arc.center = middle - arc.b * (radius * std::cos(0.5 * reduced));
    const Vec3 r0 = from - arc.center;
    arc.startAngle = std::atan2(r0.dot(arc.b), r0.dot(arc.u));
    return arc;
}

} // namespace auvplan::local
