#pragma once
/**
 * @file OmplPlanner.h
 * @brief A GlobalPlanner backed by any OMPL geometric planner (RRT* by default).
 *
 * The problem (OmplProblem.h): a RealVectorStateSpace(3) bounded by the workspace and the
 * reachable part of the cage, validity from the world's clearance with the vehicle radius
 * plus PlanRequest::clearance (moving obstacles are the local planner's job), the world's
 * exact segment check as motion validator, and a path-length objective.
 *
 * Planning ends at the first of: the request's time limit, the caller's StopCondition, and
 *  - with PlanRequest::costThreshold set: a solution at most that long (+infinity: the first
 *    solution);
 *  - without: for a planner that does not optimise, its first solution; for an optimising
 *    one, convergence (OmplPlannerOptions: within convergenceTolerance of the straight-line
 *    lower bound, or no relative improvement above convergenceTolerance for stallIterations
 *    iterations), so that an easy leg does not use the whole time limit.
 * The solution is then simplified (vertex reduction and shortcutting, then B-spline
 * smoothing; every change is checked with the exact motion validator, and the result again
 * segment by segment), resampled at PlanRequest::step keeping corners, and checked with
 * GlobalPlanner::checkPath() before it is returned.
 *
 * Reproducibility: see OmplRandomSession.h. The same seed gives the same path, in one
 * process and across processes, when planning does not end by the clock and the planner is
 * single-threaded. OMPL plans in one process run one at a time.
 *
 * OMPL stays out of this header: the allocator type is spelled with forward declarations
 * and is the same type as ompl::base::PlannerAllocator.
 */

#include "common/PlannerOptions.h"
#include "global/GlobalPlanner.h"

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ompl::base
{
class Planner;
class SpaceInformation;
} // namespace ompl::base

namespace auvplan::global
{
/** @brief Makes an OMPL planner for a space information: the same type as ompl::base::PlannerAllocator. */
using OmplPlannerAllocator =
    std::function<std::shared_ptr<ompl::base::Planner>(const std::shared_ptr<ompl::base::SpaceInformation> &)>;

/** @brief Settings of the OMPL planner adapter (aggregate with defaults and validate()). */
struct OmplPlannerOptions
{
    /** Return the straight segment start -> goal without planning when it is free (it is optimal). */
    bool tryStraightLine{true};
    /** Shorten the solution (vertex reduction, shortcutting) before resampling. */
    bool simplify{true};
    /** Smooth the shortened solution with B-splines (every change checked). */
    bool smooth{true};
    /** Optimising planners without a cost threshold: stop when the cost has converged. */
    bool stopOnConvergence{true};
    /** Relative cost improvement below which the cost counts as converged. */
    double convergenceTolerance{0.01};
    /** Termination-condition evaluations (about one per planner iteration) without an
        improvement above convergenceTolerance after which the cost counts as converged. */
    std::size_t stallIterations{1500};
    /** Return OMPL's approximate solutions as ApproximateSolution (the path ends short of the
        goal). Off: an approximate solution when time runs out is reported as Timeout. */
    bool approximateSolutions{false};

    /** @brief Empty when the options are well formed, else what is wrong. */
    std::string validate() const;

    /** @brief The defaults with @p given applied (`planner.global.options` of an OMPL planner:
     *         try_straight_line, simplify, smooth, stop_on_convergence, convergence_tolerance,
     *         stall_iterations, approximate_solutions); @p problems receives what is wrong. */
    static OmplPlannerOptions read(const PlannerOptions &given, std::vector<OptionProblem> *problems = nullptr);
};

/** @brief One solution the planner reported while planning (raw, before simplification). */
struct SolutionProgress
{
    double timeS{0.0}; ///< since solve() started
    double cost{0.0};  ///< path length
};

/** @brief What happened in the last plan() of an OmplPlanner, for diagnostics and benchmarks. */
struct OmplPlanStatistics
{
    std::string omplStatus;    ///< OMPL's PlannerStatus as text ("" when OMPL was not run)
    std::string stopReason;    ///< "time limit", "stop condition", "converged", "planner returned", "straight line"
    double solveTimeS{0.0};    ///< time in ompl::base::Planner::solve()
    double simplifyTimeS{0.0}; ///< time spent simplifying and resampling
    std::optional<double> firstSolutionS;   ///< time to the first solution (from the progress, else solve end)
    std::optional<double> rawCost;          ///< length of OMPL's solution before simplification
    std::optional<double> firstCost;        ///< length of the first solution reported
    std::vector<SolutionProgress> progress; ///< every improving solution reported (planners that report them)
    std::size_t iterations{0};              ///< termination-condition evaluations
    bool optimizing{false};                 ///< the OMPL planner optimises paths
    bool multithreaded{false};              ///< the OMPL planner runs threads (not reproducible)
    bool simplificationKept{false};         ///< the simplified path was used (else the raw one)
};

/** @brief GlobalPlanner over an OMPL geometric planner. Not thread-safe per instance. */
class OmplPlanner : public GlobalPlanner
{
public:
    /** @brief A planner named @p name whose OMPL planner @p allocator makes. */
    OmplPlanner(environment::WorldPtr world, std::string name, OmplPlannerAllocator allocator,
                OmplPlannerOptions options = {});
    ~OmplPlanner() override;

    std::string name() const override { return name_; }

    const OmplPlannerOptions &options() const { return options_; }
    /** @brief @throws std::invalid_argument when @p options do not validate(). */
    void setOptions(const OmplPlannerOptions &options);
    /** @brief setOptions(OmplPlannerOptions::read(options)): the defaults with @p options applied. */
    void configure(const PlannerOptions &options) override { setOptions(OmplPlannerOptions::read(options)); }

    /** @brief Diagnostics of the last plan(). */
    const OmplPlanStatistics &lastStatistics() const { return statistics_; }

protected:
    PlanResult solve(const PlanRequest &request, const StopCondition &stop) override;

private:
    std::string name_;
    OmplPlannerAllocator allocator_;
    OmplPlannerOptions options_;
    OmplPlanStatistics statistics_;
};

} // namespace auvplan::global
