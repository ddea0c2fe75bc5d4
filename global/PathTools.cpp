#include "global/PathTools.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace auvplan::global
{
namespace
{
/// Relative slack when counting pieces, so that a length of exactly n steps gives n pieces.
constexpr double kPieceSlack = 1e-9;

std::size_t piecesFor(double length, double step)
{
    const double pieces = std::ceil(length / step - kPieceSlack);
    return pieces < 1.0 ? 1u : static_cast<std::size_t>(pieces);
}

/// The point at arc length @p s along path[first..last] (s measured from path[first]).
Vec3 pointAtArcLength(const std::vector<Vec3> &path, std::size_t first, std::size_t last, double s)
{
    for (std::size_t i = first; i < last; ++i)
    {
        const double length = (path[i + 1] - path[i]).norm();
        if (s <= length)
            return length > 0.0 ? Vec3(path[i] + (s / length) * (path[i + 1] - path[i])) : path[i];
        s -= length;
    }
    return path[last];
}

/// Appends the points of [a, b] after a, cut into pieces no longer than step, ending with b.
void appendSubdivided(std::vector<Vec3> &out, const Vec3 &a, const Vec3 &b, double step)
{
    const std::size_t pieces = piecesFor((b - a).norm(), step);
    for (std::size_t k = 1; k < pieces; ++k)
    {
        const double t = static_cast<double>(k) / static_cast<double>(pieces);
        out.push_back(a + t * (b - a));
    }
    out.push_back(b);
}
} // namespace

std::string formatNumber(double value)
{
    if (std::isnan(value))
        return "nan";
    if (std::isinf(value))
        return value > 0.0 ? "inf" : "-inf";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.3f", value);
    return buffer;
}

std::vector<Vec3> removeDuplicatePoints(const std::vector<Vec3> &path, double tolerance)
{
    std::vector<Vec3> out;
    out.reserve(path.size());
    for (std::size_t i = 0; i < path.size(); ++i)
    {
        const bool last = i + 1 == path.size();
        if (out.empty() || (path[i] - out.back()).norm() >= tolerance)
            out.push_back(path[i]);
        else if (last && out.size() > 1)
            out.back() = path[i]; // keep the exact end point
        else if (last && path[i] != out.back())
            out.push_back(path[i]); // a tiny but real last segment: keep both end points exactly
    }
    return out;
}

std::vector<Vec3> subdivide(const std::vector<Vec3> &path, double step)
{
    if (path.size() < 2)
        return path;
    std::vector<Vec3> out{path.front()};
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
        appendSubdivided(out, path[i], path[i + 1], step);
    return out;
}

double turnAngle(const std::vector<Vec3> &path, std::size_t i)
{
    if (i == 0 || i + 1 >= path.size())
        return 0.0;
    const Vec3 in = path[i] - path[i - 1];
    const Vec3 out = path[i + 1] - path[i];
    const double norms = in.norm() * out.norm();
    if (norms <= 0.0)
        return 0.0;
    return std::acos(std::clamp(in.dot(out) / norms, -1.0, 1.0));
}

std::vector<Vec3> resample(const std::vector<Vec3> &path, double step, const SegmentCheck &isFree)
{
    const std::vector<Vec3> points = removeDuplicatePoints(path);
    if (points.size() < 2)
        return path;

    std::vector<std::size_t> corners{0};
    for (std::size_t i = 1; i + 1 < points.size(); ++i)
    {
        if (turnAngle(points, i) > kCornerAngle)
            corners.push_back(i);
    }
    corners.push_back(points.size() - 1);

    std::vector<Vec3> out{points.front()};
    for (std::size_t c = 0; c + 1 < corners.size(); ++c)
    {
        const std::size_t first = corners[c];
        const std::size_t last = corners[c + 1];
        if (last == first + 1)
        {
            appendSubdivided(out, points[first], points[last], step);
            continue;
        }
        double length = 0.0;
        for (std::size_t i = first; i < last; ++i)
            length += (points[i + 1] - points[i]).norm();
        const std::size_t pieces = piecesFor(length, step);
        std::vector<Vec3> stretch;
        stretch.reserve(pieces);
        for (std::size_t k = 1; k < pieces; ++k)
        {
            const double s = length * static_cast<double>(k) / static_cast<double>(pieces);
            stretch.push_back(pointAtArcLength(points, first, last, s));
        }
        stretch.push_back(points[last]);

        bool chordsFree = true;
        Vec3 from = points[first];
        for (const Vec3 &to : stretch)
        {
            if (!isFree(from, to))
            {
                chordsFree = false;
                break;
            }
            from = to;
        }
        if (chordsFree)
        {
            out.insert(out.end(), stretch.begin(), stretch.end());
        }
        else
        {
            for (std::size_t i = first; i < last; ++i)
                appendSubdivided(out, points[i], points[i + 1], step);
        }
    }
    return out;
}

} // namespace auvplan::global
