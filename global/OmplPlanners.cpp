#include "global/OmplPlanners.h"

#include "global/PlannerRegistry.h"

#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/prm/SPARS.h>
#include <ompl/geometric/planners/prm/SPARStwo.h>
#include <ompl/geometric/planners/rlrt/BiRLRT.h>
#include <ompl/geometric/planners/rlrt/RLRT.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTXstatic.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/sst/SST.h>
#include <ompl/geometric/planners/stride/STRIDE.h>

namespace auvplan::global
{
namespace
{
namespace ob = ompl::base;
namespace og = ompl::geometric;

template <typename Planner> OmplPlannerAllocator allocate()
{
    return [](const ob::SpaceInformationPtr &si) -> ob::PlannerPtr { return std::make_shared<Planner>(si); };
}

/// BIT* and ABIT* default to their k-nearest variants but to the r-disc name, and warn
/// about it on every setup; name them as the variant they are.
template <typename Planner> OmplPlannerAllocator allocateNamed(const char *omplName)
{
    return [omplName](const ob::SpaceInformationPtr &si) -> ob::PlannerPtr
    { return std::make_shared<Planner>(si, omplName); };
}
} // namespace

const std::vector<OmplPlannerInfo> &builtinOmplPlanners()
{
    static const std::vector<OmplPlannerInfo> planners{
        {"RRTstar", "OMPL RRT*: asymptotically optimal rapidly-exploring random tree (default)",
         allocate<og::RRTstar>(), true},
        {"InformedRRTstar", "OMPL Informed RRT*: RRT* sampling the ellipsoid that can improve the solution",
         allocate<og::InformedRRTstar>(), true},
        {"SORRTstar", "OMPL Sorted RRT*: Informed RRT* with samples ordered by heuristic cost",
         allocate<og::SORRTstar>(), true},
        {"RRTsharp", "OMPL RRT#: RRT* with cost-to-come propagation", allocate<og::RRTsharp>(), true},
        {"RRTXstatic", "OMPL RRTX (static): RRT* with rewiring cascades", allocate<og::RRTXstatic>(), true},
        {"BITstar", "OMPL BIT*: batch informed trees", allocateNamed<og::BITstar>("kBITstar"), true},
        {"ABITstar", "OMPL ABIT*: advanced batch informed trees", allocateNamed<og::ABITstar>("kABITstar"), true},
        {"AITstar", "OMPL AIT*: adaptively informed trees", allocate<og::AITstar>(), true},
        {"PRMstar", "OMPL PRM*: asymptotically optimal roadmap (runs threads)", allocate<og::PRMstar>(), true},
        {"LazyPRMstar", "OMPL Lazy PRM*: PRM* checking edges only on candidate paths", allocate<og::LazyPRMstar>(),
         true},
        {"PRM", "OMPL PRM: probabilistic roadmap (runs threads)", allocate<og::PRM>(), true},
        {"LazyPRM", "OMPL Lazy PRM", allocate<og::LazyPRM>(), true},
        {"FMT", "OMPL FMT*: fast marching tree over a fixed batch of samples", allocate<og::FMT>()},
        {"BFMT", "OMPL BFMT*: bidirectional FMT*", allocate<og::BFMT>()},
        {"RRTConnect", "OMPL RRT-Connect: bidirectional RRT, first solution", allocate<og::RRTConnect>()},
        {"RRT", "OMPL RRT: rapidly-exploring random tree, first solution", allocate<og::RRT>()},
        {"LazyRRT", "OMPL Lazy RRT: RRT checking edges only on candidate paths", allocate<og::LazyRRT>()},
        {"LBTRRT", "OMPL LBT-RRT: lower-bound tree RRT, near-optimal", allocate<og::LBTRRT>()},
        {"TRRT", "OMPL T-RRT: transition-based RRT", allocate<og::TRRT>()},
        {"BiTRRT", "OMPL Bi-T-RRT: bidirectional T-RRT", allocate<og::BiTRRT>()},
        {"SPARS", "OMPL SPARS: sparse roadmap spanner (runs threads)", allocate<og::SPARS>(), true},
        {"SPARStwo", "OMPL SPARS2: sparse roadmap spanner (runs threads)", allocate<og::SPARStwo>(), true},
        {"KPIECE1", "OMPL KPIECE: projection-based exploration", allocate<og::KPIECE1>()},
        {"BKPIECE1", "OMPL BKPIECE: bidirectional KPIECE", allocate<og::BKPIECE1>()},
        {"LBKPIECE1", "OMPL LBKPIECE: lazy bidirectional KPIECE", allocate<og::LBKPIECE1>()},
        {"SBL", "OMPL SBL: single-query bidirectional lazy planner", allocate<og::SBL>()},
        {"STRIDE", "OMPL STRIDE: search tree with resolution-independent density estimation", allocate<og::STRIDE>()},
        {"PDST", "OMPL PDST: path-directed subdivision tree", allocate<og::PDST>()},
        {"SST", "OMPL SST: stable sparse RRT, near-optimal", allocate<og::SST>()},
        {"RLRT", "OMPL RLRT: range-limited random tree", allocate<og::RLRT>()},
        {"BiRLRT", "OMPL BiRLRT: bidirectional range-limited random tree", allocate<og::BiRLRT>()},
    };
    return planners;
}

void registerOmplPlanners(PlannerRegistry &registry)
{
    for (const OmplPlannerInfo &info : builtinOmplPlanners())
    {
        registry.add(
            info.name,
            [name = info.name, allocator = info.allocator](const environment::WorldPtr &world)
            { return std::make_unique<OmplPlanner>(world, name, allocator); },
            info.description, info.optimising ? Capability::Sampling | Capability::Optimising : Capability::Sampling,
            optionProblemsOf<OmplPlannerOptions>);
    }
}

} // namespace auvplan::global
