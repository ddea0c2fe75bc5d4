#pragma once
/**
 * @file RrtReplanPlanner.h
 * @brief A sampling-based local planner baseline: RRT* from scratch every cycle
 *        (`planner.local.algorithm: rrt_replan`), behind the same LocalPlanner interface as
 *        the NMPC.
 *
 * Each cycle: a goal N |k| ahead on the global path (moved back along it while it is not
 * free), a world made of the static obstacles plus every moving obstacle as a sphere swept
 * over the commit time at its predicted velocity, and an OMPL RRT* plan (any registered
 * global planner, by name, from the registry it is given) within the solver's share of the
 * cycle period (in deterministic mode within an iteration bound instead, so that no wall-clock
 * deadline decides a plan). It is a baseline, not part of local/, because it uses the global
 * planners (local/ does not depend on global/).
 */

#include "global/PlannerRegistry.h"
#include "local/LocalPlanner.h"

namespace auvplan::baselines
{
class RrtReplanPlanner final : public local::LocalPlanner
{
public:
    /** @brief Plans with @p globalPlanner from @p globalPlanners (which must outlive it). */
    RrtReplanPlanner(environment::WorldPtr world, local::LocalPlannerSettings settings,
                     const global::PlannerRegistry &globalPlanners, std::string globalPlanner = "RRTstar");

    std::string name() const override { return "rrt_replan"; }
    void setReference(const local::Path &reference) override;

protected:
    local::LocalPlanResult solve(const local::LocalPlanRequest &request) override;

private:
    const global::PlannerRegistry &globalPlanners_;
    std::string globalPlanner_;
    local::Polyline reference_;
    double progress_{0.0};
    local::ProgressMonitor progressMonitor_;
    std::uint64_t cycle_{0};
};

/** @brief Adds the baseline local planners ("apf", "rrt_replan", the latter planning with
 *         @p globalPlanners, which must outlive @p registry) to @p registry. */
void registerBuiltinPlanners(local::LocalPlannerRegistry &registry, const global::PlannerRegistry &globalPlanners);

} // namespace auvplan::baselines
