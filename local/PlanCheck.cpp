#include "local/PlanCheck.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace auvplan::local
{
PlanCheckResult checkPlan(const environment::World &world, const Path &path, const LocalPlanRequest &request,
                          const LocalPlannerSettings &settings)
{
    PlanCheckResult result;
    if (path.empty())
    {
        result.reason = "empty path";
        return result;
    }
    if ((path.front() - request.position).norm() > 1e-6)
    {
        result.reason = "the path does not start at the vehicle";
        return result;
    }
    for (const Vec3 &p : path)
    {
        if (!p.allFinite())
        {
            result.reason = "the path has a non-finite state";
            return result;
        }
    }
    // Static: exact, every segment (a single state: the point itself).
    result.staticClearance = std::numeric_limits<double>::infinity();
    std::ostringstream why;
    const std::size_t segments = path.size() == 1 ? 1 : path.size() - 1;
    for (std::size_t i = 0; i < segments; ++i)
    {
        const Vec3 &a = path[i];
        const Vec3 &b = path.size() == 1 ? path[i] : path[i + 1];
        const environment::ClearanceResult c = world.segmentClearance(a, b, settings.vehicleRadius);
        if (c.clearance < result.staticClearance)
            result.staticClearance = c.clearance;
        if (c.clearance < 0.0 && why.tellp() == 0)
            why << "segment " << i << " collides (" << c.describe() << ")";
    }
    result.staticFree = result.staticClearance >= 0.0;
    // Moving: predicted along the path as flown, over the commit time.
    result.movingClearance = predictedClearance(path, request.time, settings.speed, request.movingObstacles,
                                                settings.vehicleRadius, kPredictionTimeStep, settings.commitTime);
    result.movingFree = result.movingClearance >= 0.0;
    if (!result.movingFree)
    {
        if (why.tellp() > 0)
            why << "; ";
        why << "predicted to come within " << std::fixed;
        why.precision(2);
        why << -result.movingClearance << " m of a moving obstacle within " << settings.commitTime << " s";
    }
    result.reason = why.str();
    return result;
}

std::optional<Path> evadePath(const environment::World &world, const LocalPlanRequest &request,
                              const LocalPlannerSettings &settings)
{
    std::vector<Vec3> directions;
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
                if (x != 0 || y != 0 || z != 0)
                    directions.push_back(Vec3(x, y, z).normalized());
    // Straight away from the nearest predicted threat.
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto &o : request.movingObstacles)
    {
        const Vec3 away = request.position - o.predict(request.time);
        if (away.norm() < nearest && away.norm() > 1e-9)
        {
            nearest = away.norm();
            if (directions.size() == 26)
                directions.push_back(away.normalized());
            else
                directions.back() = away.normalized();
        }
    }
    const double distance = settings.speed * settings.commitTime;
    std::optional<Path> best;
    double bestClearance = -std::numeric_limits<double>::infinity();
    for (const Vec3 &u : directions)
    {
        const Path candidate{request.position, request.position + distance * u};
        if (!world.segmentIsFree(candidate[0], candidate[1], settings.vehicleRadius, 0.0))
            continue;
        const double c = predictedClearance(candidate, request.time, settings.speed, request.movingObstacles,
                                            settings.vehicleRadius, kPredictionTimeStep, settings.commitTime);
        if (c > bestClearance)
        {
            bestClearance = c;
            best = candidate;
        }
    }
    return best;
}

}  // namespace auvplan::local
