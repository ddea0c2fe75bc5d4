#include "global/OmplPlanner.h"

#include "global/OmplProblem.h"
#include "global/OmplRandomSession.h"
#include "global/PathTools.h"
#include "global/PlanningClearance.h"

#include <ompl/base/Planner.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <utility>

namespace auvplan::global
{
namespace
{
namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

/// Distance (m) within which OMPL counts a state as reaching the goal state.
constexpr double kGoalThreshold = 1e-6;

/// Shortcutting rounds (each tries about as many shortcuts as the path has states).
constexpr int kShortcutRounds = 5;

/// B-spline smoothing passes; each subdivides the path once.
constexpr unsigned kSmoothingSteps = 3;

double secondsSince(Clock::time_point start)
{
    return std::chrono::duration<double>(Clock::now() - start).count();
}

Clock::time_point deadlineAfter(Clock::time_point start, double seconds)
{
    // Anything beyond a year is "no limit" (and +infinity must not overflow).
    if (!(seconds < 3.15e7))
        return Clock::time_point::max();
    return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

/// Why the termination condition fired first.
enum class StopReason : int
{
    None = 0,
    TimeLimit,
    IterationLimit,
    StopCondition,
    Converged,
};

const char *describe(StopReason reason)
{
    switch (reason)
    {
    case StopReason::None:
        return "planner returned";
    case StopReason::TimeLimit:
        return "time limit";
    case StopReason::IterationLimit:
        return "iteration limit";
    case StopReason::StopCondition:
        return "stop condition";
    case StopReason::Converged:
        return "converged";
    }
    return "unknown";
}

/// Every this many termination-condition evaluations, the planner's "best cost" progress
/// property is read (single-threaded planners only), for planners that report no solutions.
constexpr std::size_t kBestCostPollPeriod = 32;

/**
 * Records the solutions a planner finds (its intermediate-solution reports, or its "best
 * cost" progress property) and decides when planning has done enough:
 *  - a target cost is given (PlanRequest::costThreshold, or +infinity for planners that do
 *    not optimise): the best cost is at most the target (some planners, e.g. LBTRRT, do not
 *    stop by themselves);
 *  - convergence is enabled (optimising planner, no threshold): the best cost is within
 *    `tolerance` of the straight-line lower bound, or no solution improved on the reference
 *    cost by more than `tolerance` (relative) during `stallIterations` evaluations.
 * Iterations are counted, not seconds, so that the plan does not depend on the machine's
 * speed. Thread-safe (some planners report from a second thread).
 */
class SolutionMonitor
{
public:
    struct Rule
    {
        std::optional<double> targetCost;
        bool convergence{false};
        double lowerBound{0.0};
        double tolerance{0.01};
        std::size_t stallIterations{1};
    };

    SolutionMonitor(const Rule &rule, const std::atomic<std::size_t> &iterations)
      : rule_(rule)
      , iterations_(iterations)
    {
    }

    void start() { solveStart_ = Clock::now(); }

    /// A solution of length @p cost exists; ignored unless it improves on the best.
    void report(double cost)
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!(cost < best_))
            return;
        progress_.push_back({secondsSince(solveStart_), cost});
        best_ = cost;
        if (cost < reference_ * (1.0 - rule_.tolerance) || !(reference_ < std::numeric_limits<double>::infinity()))
        {
            reference_ = cost;
            iterationsAtReference_ = iterations_.load();
        }
    }

    bool done(std::size_t iterations) const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (progress_.empty())
            return false;
        if (rule_.targetCost && best_ <= *rule_.targetCost)
            return true;
        if (!rule_.convergence)
            return false;
        if (best_ <= rule_.lowerBound * (1.0 + rule_.tolerance))
            return true;
        return iterations - iterationsAtReference_ >= rule_.stallIterations;
    }

    std::vector<SolutionProgress> progress() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return progress_;
    }

private:
    const Rule rule_;
    const std::atomic<std::size_t> &iterations_;
    Clock::time_point solveStart_{Clock::now()};
    mutable std::mutex mutex_;
    std::vector<SolutionProgress> progress_;
    double best_{std::numeric_limits<double>::infinity()};
    double reference_{std::numeric_limits<double>::infinity()};
    std::size_t iterationsAtReference_{0};
};

/// The planner's "best cost" progress property, when it has one.
std::function<std::string()> bestCostProperty(const ob::Planner &planner)
{
    for (const auto &[name, property] : planner.getPlannerProgressProperties())
    {
        if (name.rfind("best cost", 0) == 0)
            return property;
    }
    return {};
}

std::vector<Vec3> toPoints(const og::PathGeometric &path)
{
    std::vector<Vec3> points;
    points.reserve(path.getStateCount());
    for (std::size_t i = 0; i < path.getStateCount(); ++i)
        points.push_back(toVec3(path.getState(static_cast<unsigned>(i))));
    return points;
}

bool everySegmentFree(const std::vector<Vec3> &points, const PlanningClearance &rule)
{
    for (std::size_t i = 0; i + 1 < points.size(); ++i)
    {
        if (!rule.segmentIsFree(points[i], points[i + 1]))
            return false;
    }
    return true;
}

/// Spacing (m) of the trapezoids that integrate PlanRequest::costPerMetre along a motion.
constexpr double kCostSpacing = 0.5;
/// The largest cost per metre counted (+infinity, "keep out", counts as this: sums stay finite).
constexpr double kMostCostPerMetre = 1e9;

/**
 * The route's cost with PlanRequest::costPerMetre: the integral of 1 + costPerMetre along the
 * route, OMPL's state-cost integral. A motion's integral is taken by trapezoids at most
 * kCostSpacing long on the straight segment itself (no OMPL state is allocated or interpolated:
 * RRT* asks it for every neighbour it considers, twice). Never below the length, so the length is
 * an admissible heuristic.
 */
class RouteCostObjective final : public ob::StateCostIntegralObjective
{
public:
    RouteCostObjective(const ob::SpaceInformationPtr &si, std::function<double(const Vec3 &)> costPerMetre)
      : ob::StateCostIntegralObjective(si, true)
      , costPerMetre_(std::move(costPerMetre))
    {
        description_ = "route length plus PlanRequest::costPerMetre";
        setCostToGoHeuristic(ob::goalRegionCostToGo); // a lower bound: the cost is never below the length
    }

    ob::Cost stateCost(const ob::State *s) const override { return ob::Cost(1.0 + extra(toVec3(s))); }

    ob::Cost motionCost(const ob::State *s1, const ob::State *s2) const override
    {
        const Vec3 a = toVec3(s1), b = toVec3(s2);
        const double length = (b - a).norm();
        const int n = std::max(1, static_cast<int>(std::ceil(length / kCostSpacing)));
        double sum = 0.5 * (extra(a) + extra(b));
        for (int i = 1; i < n; ++i)
            sum += extra(a + (b - a) * (static_cast<double>(i) / n));
        return ob::Cost(length * (1.0 + sum / n));
    }

    ob::Cost motionCostHeuristic(const ob::State *s1, const ob::State *s2) const override
    {
        return ob::Cost(si_->distance(s1, s2));
    }

private:
    double extra(const Vec3 &p) const
    {
        const double e = costPerMetre_(p);
        return e > 0.0 ? std::min(e, kMostCostPerMetre) : 0.0; // NaN and <= 0: nothing; +inf: the most
    }

    std::function<double(const Vec3 &)> costPerMetre_;
};

/// The request's objective: the length, or the length and the cost per metre.
ob::OptimizationObjectivePtr objectiveFor(const ob::SpaceInformationPtr &si, const PlanRequest &request)
{
    if (request.costPerMetre)
        return std::make_shared<RouteCostObjective>(si, request.costPerMetre);
    return std::make_shared<ob::PathLengthOptimizationObjective>(si);
}

/// The request's objective along @p points.
double routeCost(const ob::SpaceInformationPtr &si, const ob::OptimizationObjective &objective,
                 const std::vector<Vec3> &points)
{
    ob::ScopedState<> a(si->getStateSpace()), b(si->getStateSpace());
    double cost = 0.0;
    for (std::size_t i = 0; i + 1 < points.size(); ++i)
    {
        setState(a.get(), points[i]);
        setState(b.get(), points[i + 1]);
        cost += objective.motionCost(a.get(), b.get()).value();
    }
    return cost;
}

/// Whether @p costPerMetre adds nothing along the segment a-b (sampled at a tenth of @p step).
bool costsNothingExtra(const std::function<double(const Vec3 &)> &costPerMetre, const Vec3 &a, const Vec3 &b,
                       double step)
{
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.1 * step))));
    try
    {
        for (int i = 0; i <= n; ++i)
            if (costPerMetre(a + (b - a) * (static_cast<double>(i) / n)) > 0.0)
                return false;
    }
    catch (const std::exception &)
    {
        return false; // planning then meets it again, inside solve()'s handler, and says so
    }
    return true;
}

/// Start, goal (within kGoalThreshold) and the request's objective; its cost threshold is
/// the request's, or any cost for a planner that does not optimise (its first solution).
ob::ProblemDefinitionPtr problemFor(const ob::SpaceInformationPtr &si, const PlanRequest &request, bool optimizing)
{
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si->getStateSpace());
    ob::ScopedState<> goal(si->getStateSpace());
    setState(start.get(), request.start);
    setState(goal.get(), request.goal);
    pdef->setStartAndGoalStates(start, goal, kGoalThreshold);
    const ob::OptimizationObjectivePtr objective = objectiveFor(si, request);
    if (request.costThreshold)
        objective->setCostThreshold(ob::Cost(*request.costThreshold));
    else if (!optimizing)
        objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    // else: the default threshold is never met; the convergence monitor ends planning.
    pdef->setOptimizationObjective(objective);
    return pdef;
}

/// The termination condition of one OMPL solve: the time limit, the caller's stop condition,
/// and convergence of the solution cost (polled from the planner's best-cost property where
/// it has one, as well as reported by the intermediate-solution callback). Records what fired
/// first. Everything it refers to must outlive the solve.
class Termination
{
public:
    Termination(Clock::time_point deadline, std::optional<std::size_t> iterationLimit, const StopCondition &stop,
                std::function<std::string()> bestCost, SolutionMonitor &monitor, std::atomic<std::size_t> &iterations)
      : deadline_(deadline)
      , iterationLimit_(iterationLimit)
      , stop_(stop)
      , bestCost_(std::move(bestCost))
      , monitor_(monitor)
      , iterations_(iterations)
    {
    }

    ob::PlannerTerminationCondition condition()
    {
        return ob::PlannerTerminationCondition([this] { return shouldStop(); });
    }

    StopReason reason() const { return static_cast<StopReason>(reason_.load()); }

private:
    bool shouldStop()
    {
        const std::size_t iteration = ++iterations_;
        if (iterationLimit_ && iteration > *iterationLimit_)
            return fire(StopReason::IterationLimit);
        if (Clock::now() >= deadline_)
            return fire(StopReason::TimeLimit);
        {
            std::lock_guard<std::mutex> lock(stopMutex_);
            if (stop_())
                return fire(StopReason::StopCondition);
        }
        if (bestCost_ && iteration % kBestCostPollPeriod == 0)
        {
            const double cost = std::strtod(bestCost_().c_str(), nullptr);
            if (std::isfinite(cost))
                monitor_.report(cost);
        }
        if (monitor_.done(iteration))
            return fire(StopReason::Converged);
        return false;
    }

    bool fire(StopReason reason)
    {
        int none = static_cast<int>(StopReason::None);
        reason_.compare_exchange_strong(none, static_cast<int>(reason));
        return true;
    }

    Clock::time_point deadline_;
    std::optional<std::size_t> iterationLimit_;
    const StopCondition &stop_;
    std::function<std::string()> bestCost_;
    SolutionMonitor &monitor_;
    std::atomic<std::size_t> &iterations_;
    std::mutex stopMutex_; ///< the caller's condition may not be thread-safe; some planners run threads
    std::atomic<int> reason_{static_cast<int>(StopReason::None)};
};

/// When planning stops: at the request's cost threshold, at the first solution (a planner that
/// does not optimise), or when the cost converges.
SolutionMonitor::Rule stopRuleFor(const PlanRequest &request, bool optimizing, const OmplPlannerOptions &options)
{
    SolutionMonitor::Rule rule;
    if (request.costThreshold)
        rule.targetCost = *request.costThreshold;
    else if (!optimizing)
        rule.targetCost = std::numeric_limits<double>::infinity();
    else
        rule.convergence = options.stopOnConvergence;
    rule.lowerBound = (request.goal - request.start).norm();
    rule.tolerance = options.convergenceTolerance;
    rule.stallIterations = options.stallIterations;
    return rule;
}

/// The status and words for an OMPL outcome that has no path to post-process; nothing for
/// an exact or approximate solution.
std::optional<std::pair<PlanStatus, std::string>> unsolved(const ob::PlannerStatus &status, bool stoppedFromOutside,
                                                           const std::string &limitText, const std::string &omplSays,
                                                           const PlanRequest &request)
{
    switch (static_cast<ob::PlannerStatus::StatusType>(status))
    {
    case ob::PlannerStatus::EXACT_SOLUTION:
    case ob::PlannerStatus::APPROXIMATE_SOLUTION:
        return std::nullopt;
    case ob::PlannerStatus::TIMEOUT:
        if (stoppedFromOutside)
            return std::pair{PlanStatus::Timeout, "no path found " + limitText + omplSays};
        return std::pair{PlanStatus::NoSolution, "the planner ended without a path" + omplSays};
    case ob::PlannerStatus::INVALID_START:
        return std::pair{PlanStatus::InvalidStart, "OMPL rejects the start " + formatPoint(request.start) + omplSays};
    case ob::PlannerStatus::INVALID_GOAL:
        return std::pair{PlanStatus::InvalidGoal, "OMPL rejects the goal " + formatPoint(request.goal) + omplSays};
    default: // UNKNOWN, UNRECOGNIZED_GOAL_TYPE, CRASH, ABORT
        return std::pair{PlanStatus::NoSolution, "no path" + omplSays};
    }
}

/// Shortens and smooths @p path; every change goes through the exact motion validator. Under a
/// cost per metre (@p objective not the length) only OMPL's cost-aware shortcuts are used:
/// reduceVertices() keeps any valid shortcut, however much it costs.
og::PathGeometric simplifyPath(const ob::SpaceInformationPtr &si, const og::PathGeometric &path, bool smooth,
                               const ob::OptimizationObjectivePtr &objective, bool lengthOnly)
{
    og::PathGeometric work(path);
    og::PathSimplifier simplifier(si, ob::GoalPtr(), objective);
    if (lengthOnly)
        simplifier.reduceVertices(work);
    for (int round = 0; round < kShortcutRounds && simplifier.shortcutPath(work); ++round)
    {
    }
    if (lengthOnly)
        simplifier.reduceVertices(work);
    simplifier.collapseCloseVertices(work);
    if (smooth)
        simplifier.smoothBSpline(work, kSmoothingSteps, work.length() / 100.0);
    return work;
}

/// The solution's points, simplified (and smoothed) when the options ask and the result still
/// runs between the same ends through free segments, at no more cost under a cost per metre;
/// @p kept says whether it was used.
std::vector<Vec3> simplified(const ob::SpaceInformationPtr &si, const og::PathGeometric &solution,
                             const PlanningClearance &rule, const OmplPlannerOptions &options,
                             const ob::OptimizationObjectivePtr &objective, bool lengthOnly, bool &kept)
{
    std::vector<Vec3> points = toPoints(solution);
    if (!options.simplify || solution.getStateCount() <= 2)
        return points;
    std::vector<Vec3> shorter = toPoints(simplifyPath(si, solution, options.smooth, objective, lengthOnly));
    if (shorter.size() >= 2 && shorter.front() == points.front() && shorter.back() == points.back() &&
        everySegmentFree(shorter, rule) &&
        (lengthOnly || routeCost(si, *objective, shorter) <= routeCost(si, *objective, points)))
    {
        kept = true;
        return shorter;
    }
    return points;
}
} // namespace

OmplPlannerOptions OmplPlannerOptions::read(const PlannerOptions &given, std::vector<OptionProblem> *problems)
{
    OmplPlannerOptions o;
    OptionReader r(given);
    r.boolean("try_straight_line", o.tryStraightLine);
    r.boolean("simplify", o.simplify);
    r.boolean("smooth", o.smooth);
    r.boolean("stop_on_convergence", o.stopOnConvergence);
    r.number("convergence_tolerance", o.convergenceTolerance, 0.0, 0.999999);
    int stall = static_cast<int>(o.stallIterations);
    r.integer("stall_iterations", stall, 1);
    o.stallIterations = static_cast<std::size_t>(stall);
    r.boolean("approximate_solutions", o.approximateSolutions);
    r.finish(problems, o.validate());
    return o;
}

std::string OmplPlannerOptions::validate() const
{
    if (!(std::isfinite(convergenceTolerance) && convergenceTolerance >= 0.0 && convergenceTolerance < 1.0))
        return "convergenceTolerance must be in [0, 1), got " + formatNumber(convergenceTolerance);
    if (stallIterations == 0)
        return "stallIterations must be > 0";
    return {};
}

OmplPlanner::OmplPlanner(environment::WorldPtr world, std::string name, OmplPlannerAllocator allocator,
                         OmplPlannerOptions options)
  : GlobalPlanner(std::move(world))
  , name_(std::move(name))
  , allocator_(std::move(allocator))
{
    if (!this->world())
        throw std::invalid_argument("OmplPlanner '" + name_ + "': the world must not be null");
    if (!allocator_)
        throw std::invalid_argument("OmplPlanner '" + name_ + "': the planner allocator is empty");
    setOptions(options);
    quietOmplConsole();
}

OmplPlanner::~OmplPlanner() = default;

void OmplPlanner::setOptions(const OmplPlannerOptions &options)
{
    if (const std::string problem = options.validate(); !problem.empty())
        throw std::invalid_argument("OmplPlanner '" + name_ + "': " + problem);
    options_ = options;
}

PlanResult OmplPlanner::solve(const PlanRequest &request, const StopCondition &stop)
{
    const Clock::time_point started = Clock::now();
    statistics_ = OmplPlanStatistics{};
    PlanResult result;
    const auto finish = [&](PlanStatus status, std::string message)
    {
        result.status = status;
        result.message = name_ + ": " + std::move(message);
        return result;
    };
    PlanningClearance rule(world(), request.vehicleRadius, request.clearance);
    rule.setMaxClimbAngle(request.maxClimbAngle);
    if (const std::string problem = rule.pointProblem(request.start, "start"); !problem.empty())
        return finish(PlanStatus::InvalidStart, problem);
    if (const std::string problem = rule.pointProblem(request.goal, "goal"); !problem.empty())
        return finish(PlanStatus::InvalidGoal, problem);

    const auto accept =
        [&](std::vector<Vec3> waypoints, PlanStatus status, const PlanRequest &checkedAs, std::string message)
    {
        waypoints.front() = checkedAs.start;
        waypoints.back() = checkedAs.goal; // plan() checks them (checkPath)
        result.waypoints = std::move(waypoints);
        result.length = pathLength(result.waypoints);
        return finish(status, std::move(message));
    };

    // A free straight segment is the shortest path: no need to sample for it. Under a cost per
    // metre it is the answer at once only where that adds nothing; otherwise it is the answer
    // when it costs no more than what the planner finds (below).
    const bool startIsGoal = request.start == request.goal;
    const bool straightFree = options_.tryStraightLine && rule.segmentIsFree(request.start, request.goal);
    if (startIsGoal || (straightFree && (!request.costPerMetre || costsNothingExtra(request.costPerMetre, request.start,
                                                                                    request.goal, request.step))))
    {
        statistics_.stopReason = "straight line";
        statistics_.rawCost = (request.goal - request.start).norm();
        std::vector<Vec3> waypoints = subdivide({request.start, request.goal}, request.step);
        return accept(std::move(waypoints), PlanStatus::ExactSolution, request,
                      "exact solution: the straight line is free, " + formatNumber(*statistics_.rawCost) + " m");
    }

    try
    {
        OmplRandomSession session(request.seed);
        const ob::SpaceInformationPtr si = makeSpaceInformation(rule, [&session] { return session.samplerSeed(); });

        const ob::PlannerPtr planner = allocator_(si);
        if (!planner)
            return finish(PlanStatus::NoSolution, "the OMPL planner allocator returned no planner");
        statistics_.optimizing = planner->getSpecs().optimizingPaths;
        statistics_.multithreaded = planner->getSpecs().multithreaded;
        const ob::ProblemDefinitionPtr pdef = problemFor(si, request, statistics_.optimizing);

        std::atomic<std::size_t> iterations{0};
        const SolutionMonitor::Rule stopRule = stopRuleFor(request, statistics_.optimizing, options_);
        SolutionMonitor monitor(stopRule, iterations);
        pdef->setIntermediateSolutionCallback([&monitor](const ob::Planner *, const std::vector<const ob::State *> &,
                                                         const ob::Cost cost) { monitor.report(cost.value()); });
        // Reading the property races with a planner's second thread: single-threaded planners only.
        const std::function<std::string()> bestCost =
            statistics_.multithreaded ? std::function<std::string()>{} : bestCostProperty(*planner);

        planner->setProblemDefinition(pdef);
        planner->setup();

        Termination termination(deadlineAfter(started, request.timeLimitS), request.iterationLimit, stop, bestCost,
                                monitor, iterations);
        monitor.start();
        const Clock::time_point solveStarted = Clock::now();
        const ob::PlannerStatus status = planner->solve(termination.condition());
        statistics_.solveTimeS = secondsSince(solveStarted);
        statistics_.omplStatus = status.asString();
        statistics_.iterations = iterations.load();
        statistics_.progress = monitor.progress();
        const StopReason reason = termination.reason();
        statistics_.stopReason = describe(reason);
        if (reason == StopReason::Converged && stopRule.targetCost)
            statistics_.stopReason = std::isinf(*stopRule.targetCost) ? "first solution" : "cost threshold met";
        if (!statistics_.progress.empty())
        {
            statistics_.firstSolutionS = statistics_.progress.front().timeS;
            statistics_.firstCost = statistics_.progress.front().cost;
        }

        const auto omplSays = " (OMPL: " + status.asString() + ", " + statistics_.stopReason + " after " +
                              formatNumber(statistics_.solveTimeS) + " s, " + std::to_string(statistics_.iterations) +
                              " iterations)";
        const bool stoppedFromOutside = reason == StopReason::TimeLimit || reason == StopReason::IterationLimit ||
                                        reason == StopReason::StopCondition;
        const auto limitText = [&]
        {
            if (reason == StopReason::TimeLimit)
                return "within the time limit of " + formatNumber(request.timeLimitS) + " s";
            if (reason == StopReason::IterationLimit)
                return "within the iteration limit of " + std::to_string(*request.iterationLimit);
            return std::string("before the stop condition fired");
        };

        if (const auto failed = unsolved(status, stoppedFromOutside, limitText(), omplSays, request))
            return finish(failed->first, failed->second);

        const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;
        const auto solution = std::dynamic_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
        if (!solution || solution->getStateCount() == 0)
            return finish(PlanStatus::NoSolution, "OMPL reported a solution but returned no geometric path" + omplSays);
        statistics_.rawCost = solution->length();
        if (!statistics_.firstSolutionS)
        {
            statistics_.firstSolutionS = statistics_.solveTimeS;
            statistics_.firstCost = statistics_.rawCost;
        }
        if (!exact)
        {
            const std::string shortBy = formatNumber(pdef->getSolutionDifference());
            if (!options_.approximateSolutions)
            {
                if (stoppedFromOutside)
                    return finish(PlanStatus::Timeout, "no path to the goal found " + limitText() +
                                                           "; the best partial path ends " + shortBy +
                                                           " m from the goal" + omplSays);
                return finish(PlanStatus::NoSolution,
                              "the planner ended with a partial path " + shortBy + " m short of the goal" + omplSays);
            }
        }

        const Clock::time_point simplifyStarted = Clock::now();
        std::vector<Vec3> points = simplified(si, *solution, rule, options_, pdef->getOptimizationObjective(),
                                              !request.costPerMetre, statistics_.simplificationKept);
        PlanRequest checkedAs = request;
        if (exact)
            points.back() = request.goal; // within kGoalThreshold of it
        else
            checkedAs.goal = points.back();
        if (exact && straightFree &&
            routeCost(si, *pdef->getOptimizationObjective(), {request.start, request.goal}) <=
                routeCost(si, *pdef->getOptimizationObjective(), points))
            points = {request.start, request.goal}; // e.g. a first-solution planner's detour
        std::vector<Vec3> waypoints =
            resample(points, request.step, [&rule](const Vec3 &a, const Vec3 &b) { return rule.segmentIsFree(a, b); });
        statistics_.simplifyTimeS = secondsSince(simplifyStarted);

        std::string message = std::string(exact ? "exact solution" : "approximate solution") + ", " +
                              formatNumber(pathLength(waypoints)) + " m in " + std::to_string(waypoints.size()) +
                              " waypoints; first solution " + formatNumber(*statistics_.firstCost) +
                              (request.costPerMetre ? " (cost)" : " m") + " after " +
                              formatNumber(*statistics_.firstSolutionS) + " s, OMPL's best " +
                              formatNumber(*statistics_.rawCost) + " m";
        if (!exact)
            message += ", ending " + formatNumber((request.goal - points.back()).norm()) + " m from the goal";
        message += omplSays;
        return accept(std::move(waypoints), exact ? PlanStatus::ExactSolution : PlanStatus::ApproximateSolution,
                      checkedAs, message);
    }
    catch (const std::exception &e)
    {
        return finish(PlanStatus::NoSolution, std::string("the OMPL planner failed: ") + e.what());
    }
}

} // namespace auvplan::global
