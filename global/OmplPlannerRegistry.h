#pragma once
/**
 * @file OmplPlannerRegistry.h
 * @brief Plug any OMPL planner into the registry by name:
 * @code
 * #include <ompl/geometric/planners/est/EST.h>
 * addOmpl("EST", [](const ompl::base::SpaceInformationPtr &si)
 *                { return std::make_shared<ompl::geometric::EST>(si); }, "OMPL EST", {}, planners::globalPlanners());
 * @endcode
 * The planner then plans in the world's space with the exact motion validator, the
 * path-length objective, simplification and resampling, like the built-in ones (OmplPlanner.h).
 * This is the registry header that brings OMPL in; PlannerRegistry.h does not.
 */

#include "global/OmplPlanner.h"
#include "global/PlannerRegistry.h"

#include <ompl/base/Planner.h>

#include <string>

namespace auvplan::global
{
/**
 * @brief Registers @p allocator under @p name in @p registry (planners::globalPlanners() for
 *        the process-wide one); each created planner is an OmplPlanner with @p options, declared
 *        Sampling (and Optimising when @p optimising: OMPL's PlannerSpecs::optimizingPaths).
 * @throws std::invalid_argument as PlannerRegistry::add() does.
 */
void addOmpl(const std::string &name, ompl::base::PlannerAllocator allocator, const std::string &description,
             const OmplPlannerOptions &options, PlannerRegistry &registry, bool optimising = false);

} // namespace auvplan::global
