#include "sim/FlightCheck.h"

#include "local/PlanCheck.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace auvplan::mission
{
FlightRequirements flightRequirements(const environment::World &world, const local::LocalPlanRequest &request,
                                      const local::LocalPlannerSettings &settings, double navigationError)
{
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const unsigned obstacles = environment::kScopeNet | environment::kScopeStatic;
    const double radius = settings.vehicleRadius;
    const double here = world.segmentClearance(request.position, request.position, radius, obstacles).clearance;
    double movingHere = kInf;
    for (const local::MovingObstacleEstimate &o : request.movingObstacles)
        movingHere = std::min(movingHere,
                              (request.position - o.predict(request.time)).norm() - o.radiusAt(request.time) - radius);
    FlightRequirements r;
    r.staticClearance =
        std::min(local::kStaticAcceptanceFraction * settings.safetyMargin + navigationError, here) - 1e-9;
    r.movingClearance = std::min(local::kMovingAcceptanceFraction * settings.movingObstacleMargin, movingHere) - 1e-9;
    return r;
}

bool breaksStatic(const environment::World &world, const Vec3 &a, const Vec3 &b, double vehicleRadius,
                  const FlightRequirements &required)
{
    return world.segmentClearance(a, b, vehicleRadius, environment::kScopeNet | environment::kScopeStatic).clearance <
               required.staticClearance ||
           environment::boundsMargin(world.bounds(), b) < 0.0;
}

FlightJudgement judgeFlight(const environment::World &world, const std::vector<Vec3> &samples, double sampleS,
                            double startS, const FlightRequirements &required, const local::LocalPlanRequest &request,
                            const local::LocalPlannerSettings &settings)
{
    FlightJudgement j;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    j.staticClearance = kInf;
    j.movingClearance = kInf;
    if (samples.empty())
    {
        j.room = -kInf;
        j.reason = "no flight predicted";
        return j;
    }
    const unsigned obstacles = environment::kScopeNet | environment::kScopeStatic;
    const double radius = settings.vehicleRadius;
    const double requiredStatic = required.staticClearance, requiredMoving = required.movingClearance;
    const double movingHorizon = required.movingHorizon.value_or(settings.commitTime);
    double bounds = kInf;
    // When the flight first breaks each requirement (s from request.time), and what it meets.
    double staticAt = -1.0, movingAt = -1.0, boundsAt = -1.0;
    std::string staticWhat;
    for (std::size_t i = 0; i < samples.size(); ++i)
    {
        const double t = startS + static_cast<double>(i) * sampleS;
        const Vec3 &a = samples[i == 0 ? 0 : i - 1];
        const environment::ClearanceResult c = world.segmentClearance(a, samples[i], radius, obstacles);
        j.staticClearance = std::min(j.staticClearance, c.clearance);
        if (c.clearance < requiredStatic && staticAt < 0.0)
        {
            staticAt = t;
            staticWhat = c.describe();
        }
        const double b = environment::boundsMargin(world.bounds(), samples[i]);
        bounds = std::min(bounds, b);
        if (b < 0.0 && boundsAt < 0.0)
            boundsAt = t;
        if (t <= movingHorizon + 1e-9)
            for (const local::MovingObstacleEstimate &o : request.movingObstacles)
            {
                const double m =
                    (samples[i] - o.predict(request.time + t)).norm() - o.radiusAt(request.time + t) - radius;
                j.movingClearance = std::min(j.movingClearance, m);
                if (m < requiredMoving && movingAt < 0.0)
                    movingAt = t;
            }
    }
    j.room = std::min({j.staticClearance - requiredStatic, j.movingClearance - requiredMoving, bounds});
    j.safe = j.room >= 0.0;
    if (!j.safe)
    {
        if (j.staticClearance < requiredStatic)
            j.reason = fmt::format("its flight comes too close {:.1f} s on ({}), {:.2f} m at the closest, needs {:.2f}",
                                   staticAt, staticWhat, j.staticClearance, std::max(0.0, requiredStatic));
        else if (bounds < 0.0)
            j.reason = fmt::format("its flight leaves the workspace bounds {:.1f} s on", boundsAt);
        else
            j.reason = fmt::format("its flight comes too close to a moving obstacle {:.1f} s on, {:.2f} m at the "
                                   "closest, needs {:.2f}",
                                   movingAt, j.movingClearance, std::max(0.0, requiredMoving));
    }
    return j;
}

std::vector<local::Path> escapeArcs(const Vec3 &position, const Vec3 &heading, const std::vector<double> &radii,
                                    const std::vector<double> &climbs, double length, double spacing, double minDepth,
                                    double maxDepth)
{
    std::vector<local::Path> out;
    Vec3 h(heading.x(), heading.y(), 0.0);
    if (!(h.norm() > 1e-9) || !(length > 0.0) || !(spacing > 0.0))
        return out;
    h.normalize();
    const Vec3 starboard(-h.y(), h.x(), 0.0); // NED: a quarter turn clockwise seen from above
    const int points = static_cast<int>(std::ceil(length / spacing));
    const auto arc = [&](double turnRadius, double side, double climb)
    {
        local::Path p;
        p.reserve(static_cast<std::size_t>(points) + 1);
        for (int k = 0; k <= points; ++k)
        {
            const double s = std::min(length, k * spacing);
            Vec3 q = position;
            if (turnRadius > 0.0)
            {
                const double phi = s / turnRadius;
                q += turnRadius * (std::sin(phi) * h + side * (1.0 - std::cos(phi)) * starboard);
            }
            else
                q += s * h;
            q.z() = std::clamp(position.z() + std::tan(climb) * s, std::min(minDepth, position.z()),
                               std::max(maxDepth, position.z()));
            p.push_back(q);
        }
        return p;
    };
    for (const double climb : climbs)
    {
        out.push_back(arc(0.0, 0.0, climb));
        for (const double r : radii)
        {
            out.push_back(arc(r, 1.0, climb));
            out.push_back(arc(r, -1.0, climb));
        }
    }
    return out;
}

} // namespace auvplan::mission
