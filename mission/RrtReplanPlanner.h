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
 * global planner, by name) within the solver's share of the cycle period. It lives in
 * mission/ because it uses the global planners (local/ does not depend on global/).
 */

#include "global/GlobalPlanner.h"
#include "local/LocalPlanner.h"

namespace auvplan::mission
{
class RrtReplanPlanner final : public local::LocalPlanner
{
public:
    RrtReplanPlanner(environment::WorldPtr world, local::LocalPlannerSettings settings,
                     std::string globalPlanner = "RRTstar");

    std::string name() const override { return "rrt_replan"; }
    void setReference(const local::Path &reference) override;
    local::LocalPlanResult plan(const local::LocalPlanRequest &request) override;

private:
    std::string globalPlanner_;
    local::Polyline reference_;
    double progress_{0.0};
    local::ProgressMonitor progressMonitor_;
    std::uint64_t cycle_{0};
};

/** @brief Registers the local planners that live in mission/ ("rrt_replan"); idempotent. */
void registerMissionLocalPlanners();

} // namespace auvplan::mission
