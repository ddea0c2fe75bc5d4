#include "local/InitialPathUpdate.h"

#include <algorithm>
#include <cmath>

namespace auvplan::local
{
Path initialPathUpdate(const Vec3 &state, const Vec3 &goal, double step)
{
    const Vec3 delta = goal - state; // eq. (8)
    const double distance = delta.norm();
    if (distance <= 0.0 || !(step > 0.0))
        return {state};
    // eq. (9): n states from x_0 to the goal, rounded up so that no step exceeds |k|.
    const int n = static_cast<int>(std::ceil(distance / step - 1e-9)) + 1;
    const Vec3 k = delta / (n - 1); // eq. (10)
    Path path;
    path.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
        path.push_back(state + i * k);
    path.back() = goal;
    return path;
}

double advanceProgress(const Vec3 &state, const Polyline &reference, double progress, double step)
{
    // Search a window ahead of the last progress: the vehicle moves forward along the
    // reference, and a window keeps the projection from jumping to a later pass of a
    // path that folds back on itself.
    const double window = std::max(10.0 * step, 2.0 * (state - reference.pointAt(progress)).norm() + step);
    const double s = reference.project(state, progress - step, progress + window);
    return std::max(progress - step, s);
}

Path referencePathUpdate(const Vec3 &state, const Polyline &reference, double &progress, double step)
{
    if (reference.points().size() < 2)
        return initialPathUpdate(state, reference.empty() ? state : reference.points().back(), step);
    progress = advanceProgress(state, reference, progress, step);
    const double join = std::min(progress + step, reference.length());
    Path route{state};
    const Path rest = reference.between(join, reference.length());
    route.insert(route.end(), rest.begin(), rest.end());
    // Drop a duplicate first point (the vehicle already on the reference).
    if (route.size() > 2 && (route[1] - route[0]).norm() < 1e-9)
        route.erase(route.begin() + 1);
    return resampleAtStep(route, step);
}

} // namespace auvplan::local
