#include "planners/Planners.h"

#include "baselines/RrtReplanPlanner.h"

namespace auvplan::planners
{
// Registered here, explicitly: registration from static initialisers in a static library is
// dropped by the linker when nothing else references the object file. Never destroyed, so
// that they stay usable during static destruction.
global::PlannerRegistry &globalPlanners()
{
    static global::PlannerRegistry *registry = []
    {
        auto *created = new global::PlannerRegistry;
        global::registerBuiltinPlanners(*created);
        return created;
    }();
    return *registry;
}

local::LocalPlannerRegistry &localPlanners()
{
    static local::LocalPlannerRegistry *registry = []
    {
        auto *created = new local::LocalPlannerRegistry;
        local::registerBuiltinPlanners(*created);
        baselines::registerBuiltinPlanners(*created, globalPlanners());
        return created;
    }();
    return *registry;
}

} // namespace auvplan::planners
