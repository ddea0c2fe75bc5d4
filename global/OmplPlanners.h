#pragma once
/**
 * @file OmplPlanners.h
 * @brief The OMPL geometric planners auvplan ships by name (no OMPL include here).
 *
 * Registered: RRTstar (the default), InformedRRTstar, SORRTstar, RRTsharp, RRTXstatic,
 * BITstar, ABITstar, AITstar, PRMstar, LazyPRMstar, PRM, LazyPRM, FMT, BFMT, RRTConnect,
 * RRT, LazyRRT, LBTRRT, LazyLBTRRT, TRRT, BiTRRT, SPARS, SPARStwo, KPIECE1, BKPIECE1,
 * LBKPIECE1, SBL, STRIDE, PDST, SST, RLRT, BiRLRT.
 * Left out: the parallel planners (pRRT, pSBL, CForest: not reproducible), planners that
 * need more than a state space (TSRRT needs a task space, VFRRT a vector field, XXL a
 * decomposition, QRRT a hierarchy of spaces), and the EST family, which the example
 * examples/custom_global_planner.cpp plugs in through an allocator.
 */

#include "global/OmplPlanner.h"

#include <string>
#include <vector>

namespace auvplan::global
{
class PlannerRegistry;

/** @brief The default global planner. */
inline constexpr const char *kDefaultGlobalPlanner = "RRTstar";

/** @brief One built-in OMPL planner. */
struct OmplPlannerInfo
{
    std::string name;
    std::string description;
    OmplPlannerAllocator allocator;
};

/** @brief The built-in OMPL planners, in registration order. */
const std::vector<OmplPlannerInfo> &builtinOmplPlanners();

/** @brief Adds every builtinOmplPlanners() entry to @p registry as an OmplPlanner. */
void registerOmplPlanners(PlannerRegistry &registry);

}  // namespace auvplan::global
