#pragma once
/**
 * @file PlannerRegistry.h
 * @brief Global planners chosen by name (a scenario's `planner.global.algorithm`, or
 *        `--global-planner NAME`).
 *
 * The process-wide registry, with the built-in planners (every OMPL planner that fits, see
 * OmplPlanners.h, and "waypoints"), is planners::globalPlanners() (planners/Planners.h). A
 * user planner needs one line:
 * @code
 * planners::globalPlanners().add("straight", [](const WorldPtr &w) { return std::make_unique<Straight>(w); },
 *                                "straight line or fail");
 * @endcode
 * An OMPL planner allocator is added with addOmpl() from OmplPlannerRegistry.h (the only
 * registry header that brings OMPL in).
 */

#include "common/Registry.h"
#include "global/GlobalPlanner.h"

#include <memory>
#include <string>

namespace auvplan::global
{
/** @brief Name -> factory of global planners (common/Registry.h). Thread-safe. */
class PlannerRegistry : public Registry<PlannerFactory>
{
public:
    /** @brief An empty registry (planners/Planners.h has the process-wide one). */
    PlannerRegistry()
      : Registry<PlannerFactory>("global planner")
    {
    }

    /**
     * @brief A new planner @p name for @p world, or nullptr when the name is unknown; then
     *        @p error (if given) receives unknownNameMessage(name).
     * @throws std::invalid_argument when @p world is null.
     */
    std::unique_ptr<GlobalPlanner> create(const std::string &name, const environment::WorldPtr &world,
                                          std::string *error = nullptr) const;
};

/** @brief Adds the global planners this library ships (the OMPL ones and "waypoints") to
 *         @p registry; planners/Planners.cpp calls it for the process-wide registry. */
void registerBuiltinPlanners(PlannerRegistry &registry);

} // namespace auvplan::global
