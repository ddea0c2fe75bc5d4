#include "global/PlannerRegistry.h"

#include "global/OmplPlanners.h"
#include "global/WaypointPlanner.h"

#include <stdexcept>

namespace auvplan::global
{
std::unique_ptr<GlobalPlanner> PlannerRegistry::create(const std::string &name, const environment::WorldPtr &world,
                                                       std::string *error) const
{
    if (!world)
        throw std::invalid_argument("PlannerRegistry::create: the world must not be null");
    const PlannerFactory factory = factoryOf(name, error);
    return factory ? factory(world) : nullptr;
}

void registerBuiltinPlanners(PlannerRegistry &registry)
{
    registerOmplPlanners(registry);
    registry.add(
        WaypointPlanner::kName,
        [](const environment::WorldPtr &world) { return std::make_unique<WaypointPlanner>(world); },
        "the given route start -> request.viaPoints -> goal, checked segment by segment, resampled at the step",
        Capability::FollowsViaPoints);
}

} // namespace auvplan::global
