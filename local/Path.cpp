#include "local/Path.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace auvplan::local
{
Polyline::Polyline(Path points)
  : points_(std::move(points))
{
    cumulative_.reserve(points_.size());
    double s = 0.0;
    for (std::size_t i = 0; i < points_.size(); ++i)
    {
        if (i > 0)
            s += (points_[i] - points_[i - 1]).norm();
        cumulative_.push_back(s);
    }
}

Vec3 Polyline::pointAt(double s) const
{
    if (points_.empty())
        return Vec3::Zero();
    if (s <= 0.0)
        return points_.front();
    if (s >= length())
        return points_.back();
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
    const std::size_t i = static_cast<std::size_t>(std::distance(cumulative_.begin(), it)) - 1;
    const double segment = cumulative_[i + 1] - cumulative_[i];
    const double t = segment > 0.0 ? (s - cumulative_[i]) / segment : 0.0;
    return points_[i] + t * (points_[i + 1] - points_[i]);
}

double Polyline::project(const Vec3 &p, double sMin, double sMax) const
{
    if (points_.size() < 2)
        return 0.0;
    sMin = std::clamp(sMin, 0.0, length());
    sMax = std::clamp(sMax, sMin, length());
    double bestS = sMin;
    double bestD = (pointAt(sMin) - p).squaredNorm();
    for (std::size_t i = 0; i + 1 < points_.size(); ++i)
    {
        const double s0 = cumulative_[i];
        const double s1 = cumulative_[i + 1];
        if (s1 < sMin || s0 > sMax || s1 <= s0)
            continue;
        const Vec3 a = points_[i];
        const Vec3 b = points_[i + 1];
        double t = environment::closestParameterOnSegment(p, a, b);
        double s = s0 + t * (s1 - s0);
        s = std::clamp(s, sMin, sMax);
        const double d = (pointAt(s) - p).squaredNorm();
        if (d < bestD)
        {
            bestD = d;
            bestS = s;
        }
    }
    return bestS;
}

Path Polyline::between(double s0, double s1) const
{
    Path out;
    if (points_.empty())
        return out;
    s0 = std::clamp(s0, 0.0, length());
    s1 = std::clamp(s1, s0, length());
    out.push_back(pointAt(s0));
    for (std::size_t i = 0; i < points_.size(); ++i)
        if (cumulative_[i] > s0 && cumulative_[i] < s1)
            out.push_back(points_[i]);
    out.push_back(pointAt(s1));
    return out;
}

Path resampleEqually(const Path &path, int intervals)
{
    Path out;
    if (path.empty())
        return out;
    intervals = std::max(intervals, 1);
    const Polyline line(path);
    out.reserve(static_cast<std::size_t>(intervals + 1));
    for (int i = 0; i <= intervals; ++i)
        out.push_back(line.pointAt(line.length() * i / intervals));
    out.back() = path.back();
    return out;
}

Path resampleAtStep(const Path &path, double step)
{
    const double length = pathLength(path);
    const int intervals = std::max(1, static_cast<int>(std::ceil(length / step - 1e-9)));
    return resampleEqually(path, intervals);
}

std::vector<double> timeStamps(const Path &path, double speed, double startTime)
{
    std::vector<double> times;
    times.reserve(path.size());
    double t = startTime;
    for (std::size_t i = 0; i < path.size(); ++i)
    {
        if (i > 0)
            t += (path[i] - path[i - 1]).norm() / speed; // eq. (14)
        times.push_back(t);
    }
    return times;
}

double angleBetween(const Vec3 &a, const Vec3 &b)
{
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

double climbAngle(const Vec3 &d)
{
    return std::atan2(std::abs(d.z()), std::hypot(d.x(), d.y()));
}

double maxTurnAngle(const Path &path, double minSegment)
{
    double worst = 0.0;
    Vec3 previous = Vec3::Zero();
    bool havePrevious = false;
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
    {
        const Vec3 d = path[i + 1] - path[i];
        if (d.norm() < minSegment)
            continue;
        if (havePrevious)
            worst = std::max(worst, std::acos(std::clamp(previous.normalized().dot(d.normalized()), -1.0, 1.0)));
        previous = d;
        havePrevious = true;
    }
    return worst;
}

double maxClimbAngle(const Path &path, double minSegment)
{
    double worst = 0.0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
    {
        const Vec3 d = path[i + 1] - path[i];
        if (d.norm() < minSegment)
            continue;
        worst = std::max(worst, climbAngle(d));
    }
    return worst;
}

} // namespace auvplan::local
