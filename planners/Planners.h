#pragma once
/**
 * @file Planners.h
 * @brief The one composition point: the process-wide registries of global and local
 *        planners, every built-in planner registered at first use, in one place
 *        (Planners.cpp). Add your own with one line:
 * @code
 * planners::globalPlanners().add("gridAstar", GridAStarPlanner::factory(), "A* on a grid");
 * @endcode
 */

#include "global/PlannerRegistry.h"
#include "local/LocalPlanner.h"

namespace auvplan::planners
{
/** @brief Global planners: every OMPL planner that fits (global/OmplPlanners.h), "waypoints". */
global::PlannerRegistry &globalPlanners();

/** @brief Local planners: "nmpc" (the thesis), the baselines "apf" and "rrt_replan". */
local::LocalPlannerRegistry &localPlanners();

} // namespace auvplan::planners
