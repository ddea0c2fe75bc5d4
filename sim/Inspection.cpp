#include "sim/Inspection.h"

#include "environment/Geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace auvplan::mission
{
std::optional<Vec3> findViewpoint(const environment::World &world, const Vec3 &poi, double radius, double clearance,
                                  double observationDistance, const Vec3 &preferred, double fraction)
{
    const double distance = radius + fraction * observationDistance;
    std::vector<Vec3> directions;
    const auto addDirection = [&](const Vec3 &d)
    {
        if (d.norm() > 1e-9)
            directions.push_back(d.normalized());
    };
    addDirection(preferred - poi);
    if (const auto &cage = world.cage())
        addDirection(Vec3(cage->center.x() - poi.x(), cage->center.y() - poi.y(), 0.0));
    // Blends of the preferred direction with the grid, then the grid itself.
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
                if (x != 0 || y != 0 || z != 0)
                    addDirection(Vec3(x, y, z).normalized() + (directions.empty() ? Vec3::Zero() : directions.front()));
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
                if (x != 0 || y != 0 || z != 0)
                    addDirection(Vec3(x, y, z));
    const auto freeAt = [&](const Vec3 &candidate)
    {
        // The global planner's rule: inside the bounds, `clearance` from the net and obstacles.
        const bool insideBounds = environment::boundsMargin(world.bounds(), candidate) >= 0.0;
        const double obstacleClearance =
            world.clearance(candidate, radius, 0.0, environment::kScopeNet | environment::kScopeStatic).clearance;
        return insideBounds && obstacleClearance >= clearance;
    };
    for (const Vec3 &d : directions)
    {
        // Try the full distance, then closer (never closer than touching).
        for (const double scale : {1.0, 0.8, 0.6})
        {
            const Vec3 candidate = poi + d * std::max(radius + 0.15, distance * scale);
            if (freeAt(candidate))
                return candidate;
        }
    }
    // A point on the net (or next to an obstacle) can be nearer its surface than the vehicle
    // may go: farther viewpoints, still within observation distance, in every direction.
    for (const double far : {0.7, 0.8, 0.9})
    {
        if (far <= fraction)
            continue;
        for (const Vec3 &d : directions)
        {
            const Vec3 candidate = poi + d * (radius + far * observationDistance);
            if (freeAt(candidate))
                return candidate;
        }
    }
    return std::nullopt;
}

InspectionPlan planInspection(const Scenario &scenario, bool plannerFollowsViaPoints)
{
    const auto fixedRoute = [&](const VehicleSpec &v) { return plannerFollowsViaPoints && v.hasWaypoints; };
    InspectionPlan plan;
    plan.legs.resize(scenario.vehicles.size());
    for (std::size_t v = 0; v < scenario.vehicles.size(); ++v)
        plan.legs[v].resize(scenario.vehicles[v].goals.size());
    const auto &pois = scenario.world->pointsOfInterest();
    if (scenario.planner.inspection == Inspection::Opportunistic)
    {
        for (std::size_t k = 0; k < pois.size(); ++k)
            plan.unrouted.push_back(static_cast<int>(k));
        return plan;
    }
    for (std::size_t k = 0; k < pois.size(); ++k)
    {
        double best = std::numeric_limits<double>::infinity();
        std::size_t bestVehicle = 0;
        std::size_t bestLeg = 0;
        std::optional<Vec3> bestView;
        for (std::size_t v = 0; v < scenario.vehicles.size(); ++v)
        {
            const VehicleSpec &vehicle = scenario.vehicles[v];
            if (fixedRoute(vehicle))
                continue; // a fixed route: points are only observed on the way
            Vec3 from = vehicle.start;
            for (std::size_t leg = 0; leg < vehicle.goals.size(); ++leg)
            {
                const Vec3 to = vehicle.goals[leg];
                const double t = environment::closestParameterOnSegment(pois[k], from, to);
                const Vec3 nearest = from + t * (to - from);
                const auto view =
                    findViewpoint(*scenario.world, pois[k], vehicle.radius, scenario.planner.global.clearance,
                                  scenario.planner.observationDistance, nearest);
                if (view)
                {
                    const double detour = (*view - from).norm() + (to - *view).norm() - (to - from).norm();
                    if (detour < best)
                    {
                        best = detour;
                        bestVehicle = v;
                        bestLeg = leg;
                        bestView = view;
                    }
                }
                from = to;
            }
        }
        if (!bestView)
        {
            const bool anyRoutable = !std::all_of(scenario.vehicles.begin(), scenario.vehicles.end(), fixedRoute);
            (anyRoutable ? plan.unreachable : plan.unrouted).push_back(static_cast<int>(k));
            continue;
        }
        plan.legs[bestVehicle][bestLeg].viewpoints.push_back({static_cast<int>(k), *bestView});
    }
    // Order each leg's viewpoints by a nearest-neighbour tour from the leg's start.
    for (std::size_t v = 0; v < scenario.vehicles.size(); ++v)
    {
        Vec3 from = scenario.vehicles[v].start;
        for (std::size_t leg = 0; leg < plan.legs[v].size(); ++leg)
        {
            auto &views = plan.legs[v][leg].viewpoints;
            std::vector<Viewpoint> ordered;
            Vec3 at = from;
            while (!views.empty())
            {
                const auto next = std::min_element(views.begin(), views.end(),
                                                   [&](const Viewpoint &a, const Viewpoint &b)
                                                   { return (a.position - at).norm() < (b.position - at).norm(); });
                at = next->position;
                ordered.push_back(*next);
                views.erase(next);
            }
            views = std::move(ordered);
            from = scenario.vehicles[v].goals[leg];
        }
    }
    return plan;
}

} // namespace auvplan::mission
