#include "global/OmplPlannerRegistry.h"

#include <stdexcept>

namespace auvplan::global
{
void addOmpl(const std::string &name, ompl::base::PlannerAllocator allocator, const std::string &description,
             const OmplPlannerOptions &options, PlannerRegistry &registry, bool optimising)
{
    if (!allocator)
        throw std::invalid_argument("addOmpl: the allocator for '" + name + "' is empty");
    if (const std::string problem = options.validate(); !problem.empty())
        throw std::invalid_argument("addOmpl: options for '" + name + "': " + problem);
    registry.add(
        name,
        [name, allocator = std::move(allocator), options](const environment::WorldPtr &world)
        { return std::make_unique<OmplPlanner>(world, name, allocator, options); },
        description.empty() ? "OMPL planner (user allocator)" : description,
        optimising ? Capability::Sampling | Capability::Optimising : Capability::Sampling,
        optionProblemsOf<OmplPlannerOptions>);
}

} // namespace auvplan::global
