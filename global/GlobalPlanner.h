#pragma once
/**
 * @file GlobalPlanner.h
 * @brief The global planner contract: turn a start and a goal into collision-free
 *        waypoints through the world. The local planner refines them later.
 *
 * Like ompl::base::Planner: one pure virtual solve() under a stop condition, a name, and a
 * typed status with the result. plan() is not virtual: it validates the request, calls
 * solve(), and checks what comes back, so a planner never returns waypoints that fail the
 * world's exact segment check. Planners are not copyable; hold them in a std::unique_ptr.
 */

#include "common/PlannerOptions.h"
#include "environment/World.h"

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace auvplan::global
{
using environment::Vec3;

/** @brief Outcome of a global planning request (one to one with what happened). */
enum class PlanStatus
{
    ExactSolution,       ///< a valid path from start to goal
    ApproximateSolution, ///< a valid path that ends short of the goal (waypoints end where it stopped)
    Timeout,             ///< the stop condition fired before any path was found
    NoSolution,          ///< the planner gave up (or proved) there is no path
    InvalidStart,        ///< the start is in collision, outside the bounds or the net clearance
    InvalidGoal,         ///< the goal is in collision, outside the bounds or the net clearance
    InvalidRequest,      ///< the request breaks its contract (non-finite numbers, radius <= 0, ...)
};

/** @brief "exact solution", "timeout", ... */
const char *toString(PlanStatus status);

/** @brief What to plan. Settings are an aggregate with defaults and a validate(). */
struct PlanRequest
{
    Vec3 start{Vec3::Zero()};
    Vec3 goal{Vec3::Zero()};
    double vehicleRadius{0.5};
    /** Clearance the path keeps beyond the vehicle radius (m); validity uses radius + clearance. */
    double clearance{0.2};
    /** Spacing |k| the returned waypoints are resampled at (m); corners are kept. */
    double step{1.0};
    /** Planning time limit (s), on top of any caller stop condition. */
    double timeLimitS{1.0};
    /** Planner iterations (termination-condition evaluations, about one per iteration) after
        which planning stops as at the time limit; unset: none. Unlike the time limit, the
        machine's load cannot move it: deterministic runs stop on it (planners that count
        iterations, the OMPL adapter; others ignore it). */
    std::optional<std::size_t> iterationLimit;
    /** Stop as soon as a path at most this long is found (with costPerMetre: a route of at most
        this cost); unset: run to the time limit (anytime planners) or to the first solution
        (single-query planners). */
    std::optional<double> costThreshold;
    /** Seed of every random choice; the same seed gives the same path. */
    std::uint64_t seed{1};
    /** Intermediate points, used by planners that follow a given route ("waypoints"). */
    std::vector<Vec3> viaPoints;
    /** The vehicle's climb limit (rad from the horizontal): the sampling planners keep every
        segment within it; a given route ("waypoints") is flown as given. */
    std::optional<double> maxClimbAngle;
    /** A cost per metre of route on top of its length, where the route passes (>= 0; e.g. the
        fish a route would disturb, planner.global.disturbance_weight): the planners that optimise
        minimise the integral of 1 + costPerMetre along the route instead of its length, and a free
        straight line is taken at once only where it costs nothing extra, else when it costs no more
        than the route found (the OMPL adapter; planners that follow a given route, and Python
        planners, ignore it). NaN counts as 0 and +infinity as 1e9. Multi-threaded planners
        (PRM*, SPARS) may call it from several threads at once. Unset: the length alone. */
    std::function<double(const Vec3 &)> costPerMetre;

    /** @brief Empty when the request is well formed, else what is wrong. */
    std::string validate() const;
};

/** @brief What a planner returns. */
struct PlanResult
{
    PlanStatus status{PlanStatus::NoSolution};
    std::string message;         ///< why, in words (always set)
    std::vector<Vec3> waypoints; ///< start .. goal, resampled at request.step; empty unless usable
    double length{0.0};          ///< path length (m)
    double planningTimeS{0.0};   ///< wall time spent
    std::string planner;         ///< name of the planner that produced it
    std::uint64_t seed{0};       ///< the seed used, for replay

    /** @brief True when the waypoints may be flown: ExactSolution (checked). */
    bool usable() const { return status == PlanStatus::ExactSolution && !waypoints.empty(); }
};

/**
 * @brief When to stop planning. Evaluated often; must be cheap. Combine with
 *        StopCondition::after() for a time limit.
 */
class StopCondition
{
public:
    /** @brief Never stops by itself (the request's time limit still applies). */
    StopCondition() = default;
    /** @brief Stops when @p shouldStop returns true. */
    explicit StopCondition(std::function<bool()> shouldStop)
      : shouldStop_(std::move(shouldStop))
    {
    }

    /** @brief Stops @p seconds after construction. */
    static StopCondition after(double seconds);

    /** @brief True when planning must stop now. */
    bool operator()() const { return shouldStop_ && shouldStop_(); }

private:
    std::function<bool()> shouldStop_;
};

/** @brief The global planner interface. Implement solve() and name(); register a factory. */
class GlobalPlanner
{
public:
    explicit GlobalPlanner(environment::WorldPtr world)
      : world_(std::move(world))
    {
    }
    virtual ~GlobalPlanner() = default;
    GlobalPlanner(const GlobalPlanner &) = delete;
    GlobalPlanner &operator=(const GlobalPlanner &) = delete;

    /** @brief The registered name ("RRTstar", "waypoints", ...). */
    virtual std::string name() const = 0;

    /** @brief Applies the planner's own options (`planner.global.options`), which the registry
     *         has checked (Registry::optionProblems); a planner without options ignores none
     *         because the registry refuses any for it. */
    virtual void configure(const PlannerOptions & /*options*/) {}

    /**
     * @brief Plan from request.start to request.goal until a path is found (see
     *        PlanRequest::costThreshold), request.timeLimitS passes, or @p stop fires.
     *
     * A request that fails PlanRequest::validate() gets InvalidRequest without solve() being
     * called. What solve() returns is checked: waypoints of an exact (approximate) solution
     * that do not run from the start to the goal (to where they end) through free segments,
     * by checkPath(), are not returned (NoSolution, saying why). Other statuses return no
     * waypoints. The result carries the planner's name, the seed and the wall time.
     */
    PlanResult plan(const PlanRequest &request, const StopCondition &stop);

    /** @brief plan() with only the request's time limit. */
    PlanResult plan(const PlanRequest &request) { return plan(request, StopCondition{}); }

    const environment::WorldPtr &world() const { return world_; }

    /**
     * @brief The world every later plan() plans in and checks against: a vehicle whose belief
     *        of the world changed (its estimate of the deforming net, docs/net.md) hands it over
     *        between plans. The validity and motion checks are built from world() in each plan(),
     *        and the returned path is checked against it. Not during plan().
     *        @throws std::invalid_argument when @p world is null.
     */
    void setWorld(environment::WorldPtr world);

protected:
    /** @brief The planner's own work, for a valid request; see plan(). */
    virtual PlanResult solve(const PlanRequest &request, const StopCondition &stop) = 0;

    /**
     * @brief The exact check every returned path passes: every segment free for a vehicle
     *        of the request's radius (no collision by the world's exact segment check).
     *        Returns an empty string when valid, else which segment fails and why.
     */
    std::string checkPath(const std::vector<Vec3> &path, const PlanRequest &request) const;

private:
    environment::WorldPtr world_;
};

/** @brief Makes a planner for a world. */
using PlannerFactory = std::function<std::unique_ptr<GlobalPlanner>(const environment::WorldPtr &)>;

} // namespace auvplan::global
