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

} // namespace auvplan::local
