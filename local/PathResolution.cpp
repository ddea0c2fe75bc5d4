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

Vec3 TurningPath::pointAt(double s) const
{
    const double arc = radius * sweep;
    const double total = horizontalLength();
    if (s <= 0.0)
        return from;
    if (s >= total)
        return to;
    Vec3 p;
    const double along = s;
    if (s < lead)
    {
        p = from + s * forward;
        p.z() = from.z() + (along / total) * (to.z() - from.z());
        return p;
    }
    s -= lead;
    if (s <= arc)
    {
        const double a = startAngle + turn * s / radius;
        p = center + radius * Vec3(std::cos(a), std::sin(a), 0.0);
    }
    else
    {
        const double a = startAngle + turn * sweep;
        const Vec3 tangent = turn * Vec3(-std::sin(a), std::cos(a), 0.0);
        p = center + radius * Vec3(std::cos(a), std::sin(a), 0.0) + (s - arc) * tangent;
    }
    p.z() = from.z() + (along / total) * (to.z() - from.z());
    return p;
}

Path TurningPath::points(int intervals) const
{
    intervals = std::max(1, intervals);
    const double total = horizontalLength();
    Path path;
    path.reserve(static_cast<std::size_t>(intervals + 1));
    for (int i = 0; i <= intervals; ++i)
        path.push_back(pointAt(total * static_cast<double>(i) / intervals));
    path.back() = to;
    return path;
}

std::optional<TurningPath> turningPath(const Vec3 &from, const Vec3 &heading, const Vec3 &to, double radius,
                                       const Vec3 &side, double finalStraight)
{
    const Vec3 h(heading.x(), heading.y(), 0.0);
    if (!(radius > 0.0) || h.norm() < 1e-9)
        return std::nullopt;
    const Vec3 forward = h.normalized();
    const Vec3 left(-forward.y(), forward.x(), 0.0); // the angle grows turning this way
    const double towards = side.x() * left.x() + side.y() * left.y();
    TurningPath p;
    p.from = from;
    p.to = to;
    p.radius = radius;
    p.forward = forward;
    p.turn = towards >= 0.0 ? 1.0 : -1.0;
    // The point in the frame (along the heading, towards the turn) is (x, y), the circle's centre
    // after a lead l is (l, r), and the tangent from the point to it is f long when the point is
    // sqrt(r^2 + f^2) from the centre: l >= x + sqrt(r^2 + f^2 - (y - r)^2) makes it so.
    const Vec3 d = to - from;
    const double x = d.x() * forward.x() + d.y() * forward.y();
    const double y = p.turn * (d.x() * left.x() + d.y() * left.y());
    const double needed = std::hypot(radius, std::max(0.0, finalStraight));
    if (std::hypot(x, y - radius) < needed)
    {
        if (!(finalStraight > 0.0))
            return std::nullopt;
        p.lead = std::max(0.0, x + std::sqrt(std::max(0.0, needed * needed - (y - radius) * (y - radius))));
    }
    const Vec3 start = from + p.lead * forward;
    p.center = start + p.turn * radius * left;
    const Vec3 r0 = start - p.center;
    p.startAngle = std::atan2(r0.y(), r0.x());
    const double dx = to.x() - p.center.x(), dy = to.y() - p.center.y();
    const double distance = std::hypot(dx, dy);
    if (distance < radius)
        return std::nullopt;
    // The tangent point: its radius makes the angle acos(r / D) with the direction to the point,
    // behind it in the sense of the turn.
    const double tangentAngle = std::atan2(dy, dx) - p.turn * std::acos(radius / distance);
    double sweep = p.turn * (tangentAngle - p.startAngle);
    sweep = std::fmod(sweep, 2.0 * M_PI);
    if (sweep < 0.0)
        sweep += 2.0 * M_PI;
    if (sweep > 2.0 * M_PI - 1e-9) // a point dead ahead on the tangent: no turn at all
        sweep = 0.0;
    p.sweep = sweep;
    p.straight = std::sqrt(std::max(0.0, distance * distance - radius * radius));
    return p;
}

} // namespace auvplan::local
