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
    const int n = resolutionIntervals(previousOptimal, step);
    const Vec3 k = (horizonEnd - horizonStart) / n; // eq. (13)
    Path path;
    path.reserve(static_cast<std::size_t>(n + 1));
    for (int i = 0; i <= n; ++i)
        path.push_back(horizonStart + i * k);
    path.back() = horizonEnd;
    return path;
}

Path resolveAlong(const Path &route, int intervals)
{
    return resampleEqually(route, intervals);
}

} // namespace auvplan::local
