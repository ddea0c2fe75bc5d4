#pragma once
/**
 * @file OmplPlanners.h
 * @brief The OMPL geometric planners auvplan ships by name (no OMPL include here).
 *
 * Registered: RRTstar (the default), InformedRRTstar, SORRTstar, RRTsharp, RRTXstatic,
 * BITstar, ABITstar, AITstar, PRMstar, LazyPRMstar, PRM, LazyPRM, FMT, BFMT, RRTConnect,
 * RRT, LazyRRT, LBTRRT, TRRT, BiTRRT, SPARS, SPARStwo, KPIECE1, BKPIECE1, LBKPIECE1,
 * SBL, STRIDE, PDST, SST, RLRT, BiRLRT.
 * Left out: the parallel planners (pRRT, pSBL, CForest: not reproducible), planners that
 * need more than a state space (TSRRT needs a task space, VFRRT a vector field, XXL a
 * decomposition, QRRT a hierarchy of spaces), LazyLBTRRT (OMPL 1.5.2 aborts the process on
 * an internal assertion, LPAstarOnGraph::removeEdge, e.g. on case study 1 with seed 17), and
 * the EST family, which examples/custom_global_planner.cpp plugs in through an allocator.
 *
 * Within 1 s, first solution, 3 seeds a leg, straight-line shortcut off, every one solves
 * every leg of case studies 1, 2, 4, 5 and 6 and the default mission (SST 8 of 9 legs on
 * case 6 and the default mission). The narrow passage of case study 3 is beyond some of
 * them: LazyRRT, BKPIECE1, LBKPIECE1 and SBL solve it for none of the 3 seeds, AITstar and
 * LazyPRM for 1, BITstar, ABITstar and SST for 2; RRTConnect takes a few milliseconds.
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
    /** Asymptotically (near-)optimal in path length: OMPL's PlannerSpecs::optimizingPaths
        (tests/global/PlannerRegistryTest.cpp checks the two agree). */
    bool optimising{false};
};

/** @brief The built-in OMPL planners, in registration order. */
const std::vector<OmplPlannerInfo> &builtinOmplPlanners();

/** @brief Adds every builtinOmplPlanners() entry to @p registry as an OmplPlanner (capabilities:
 *         Sampling, and Optimising where OmplPlannerInfo::optimising). */
void registerOmplPlanners(PlannerRegistry &registry);

} // namespace auvplan::global
