#pragma once
/**
 * @file LocalPlanner.h
 * @brief The local planner contract: every cycle, refine the global path near the vehicle
 *        into a locally optimal path x_0 .. x_N that avoids static and moving obstacles.
 *
 * The NMPC of the thesis (NmpcPlanner) implements it; so can baselines (potential fields,
 * sampling-based replanning), switched with `planner.local.algorithm`. A local planner never
 * hands out a path it has not checked: every returned path passes the world's exact static
 * check, and the moving-obstacle check over the commit time unless its status says Failed.
 */

#include "common/Registry.h"
#include "dynamics/TranslationalModel.h"
#include "environment/World.h"
#include "local/ActivePerception.h"
#include "local/CollisionPrediction.h"
#include "local/Path.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace auvplan::local
{
/** @brief What the local planner assumes of the vehicle (`planner.local.model`). */
enum class PlanningModel
{
    Kinematic, ///< the thesis: the vehicle flies any plan exactly at the cruise speed
    Dynamic,   ///< the vehicle's dynamics and the current it estimates (NmpcDynamics.h)
};

/** @brief "kinematic", "dynamic". */
const char *toString(PlanningModel model);

/** @brief Which solver the NMPC's NLP goes to (`planner.local.solver`, issue 18). */
enum class NlpBackend
{
    Fast,  ///< FastSolver (block-tridiagonal interior point), Ipopt as its fallback
    Ipopt, ///< Ipopt alone
};

/** @brief "fast", "ipopt". */
const char *toString(NlpBackend backend);

/** @brief Settings every local planner shares. Aggregate with defaults; validate() explains. */
struct LocalPlannerSettings
{
    int horizon{10};                    ///< N, states in the prediction horizon
    double step{1.0};                   ///< |k|, desired distance between path states (m)
    double rateHz{5.0};                 ///< fz, replanning rate
    double observationDistance{2.0};    ///< d_obsrv
    double vehicleRadius{0.5};          ///< r_robot
    double speed{1.0};                  ///< cruise speed along the plan (m/s over ground)
    double safetyMargin{0.05};          ///< clearance kept beyond the vehicle radius (m)
    double movingObstacleMargin{0.3};   ///< extra clearance to predicted moving obstacles (m)
    double boundsMargin{0.0};           ///< the NMPC's states keep this far inside world.bounds (m)
    double commitTime{2.0};             ///< a plan must be predicted free of moving obstacles this long (s)
    std::optional<double> maxTurnAngle; ///< rad, between consecutive segments
    /** m: the tightest radius the vehicle can turn at (a finned vehicle; mission::localSettingsFor
        sets it from its full-rudder turning circle); none: it turns on the spot. With it the
        turn between consecutive segments is held to what a circle of that radius through
        their ends turns (turnLimit). */
    std::optional<double> minTurnRadius;
    std::optional<double> maxClimbAngle; ///< rad, from the horizontal
    double solverTimeFraction{0.5};      ///< share of the cycle period the solver may use
    double stuckTime{8.0};               ///< no progress along the reference this long: report stuck (s)
    /** The vehicle flies plans through guidance that holds its climb over ground to the limit
        (a dynamic vehicle, sim/DynamicVehicle): the climb of a segment shorter than
        kStationSegmentFraction x step (a station-keeping correction) is not judged (limitViolation). */
    bool guidedClimb{false};
    /** No wall-clock deadlines (solver iterations bound the work instead): the same inputs give
        the same plans on any machine under any load. For replay, tests and profiling; a real
        vehicle wants the deadline. */
    bool deterministic{false};
    /** The fish disturbance cost's weight (`planner.local.disturbance_weight`, issue 16): the
        NMPC adds weight x (1 + speed in m/s) x fish for every state within the fish's reaction
        distance of a perceived fish (DisturbanceTerm); 0: off. */
    double disturbanceWeight{0.0};
    double fishReactionDistance{0.0}; ///< `world.fish.reaction_distance` (m); 0: no school
    PlanningModel model{PlanningModel::Kinematic};
    /** The NLP's solver (`planner.local.solver`); planners without an NLP ignore it. */
    NlpBackend solver{NlpBackend::Fast};
    /** The reduced model of the vehicle (PlanningModel::Dynamic needs it). */
    std::optional<dynamics::TranslationalModel> dynamics;
    /** The planner's own options (`planner.local.options`), read by the planner itself
        (NmpcOptions::read, ApfOptions::read); the registry checks them (Registry::optionProblems). */
    PlannerOptions options;

    double cyclePeriod() const { return 1.0 / rateHz; }
    /**
     * @brief The largest turn (rad) between consecutive segments the shorter of which is
     *        @p segmentLength long: maxTurnAngle, and with minTurnRadius R the chord angle
     *        2 asin(l / 2R) of a circle of radius R (so a polyline of such chords, each at least
     *        l long, never turns tighter than R), whichever is less; none when neither is set.
     */
    std::optional<double> turnLimit(double segmentLength) const;
    /** @brief The largest turn (rad) of a segment @p segmentLength long from the vehicle's
     *         heading: maxTurnAngle, and with minTurnRadius R the tangent-chord angle
     *         asin(l / 2R) (the vehicle is on the circle, tangent to it: half a chord's corner). */
    std::optional<double> headingTurnLimit(double segmentLength) const;
    /** @brief Empty when valid, else what is wrong. */
    std::string validate() const;
};

/** @brief What a cycle gets. */
/** @brief Perceived fish, gathered by cell: where they are on average and how many. */
struct FishCell
{
    Vec3 position{Vec3::Zero()};
    int count{0};
};

struct LocalPlanRequest
{
    double time{0.0};                                    ///< simulated time now (s)
    Vec3 position{Vec3::Zero()};                         ///< x_0: the vehicle now
    std::optional<Vec3> heading;                         ///< unit direction of travel, when moving
    std::vector<MovingObstacleEstimate> movingObstacles; ///< what the vehicle perceives
    std::vector<PointOfInterestTarget> pointsOfInterest; ///< not yet observed
    std::optional<Vec3> velocity;                        ///< over ground, NED (m/s), as the vehicle measures it
    Vec3 current{Vec3::Zero()};                          ///< the current the vehicle estimates (NED, m/s)
    std::vector<FishCell> fish;                          ///< the fish it perceives, by cell (issue 16)
    /** Hold the reference, not only its horizon end (issue 17's net following): the NMPC adds
        followWeight x the squared distance of each state to the reference's point at the same
        share of the horizon (FollowTerm); 0: the thesis's objective. Planners without it ignore it. */
    double followWeight{0.0};
    /** A cap on the cruise speed for this cycle (m/s; a coverage sweep's speed along the net);
        none: the settings' speed. The NMPC keeps it; planners without it ignore it. */
    std::optional<double> speedLimit;
};

/** @brief How a cycle's path came about (the fallback chain, in order). */
enum class LocalPlanStatus
{
    Optimal,       ///< the solver's locally optimal path
    Planned,       ///< the planner's own path, checked, without an optimality certificate (the baselines)
    ClosedForm,    ///< the straight path is feasible, hence optimal; no solver call
    Feasible,      ///< the solver stopped early (iterations, time) at a feasible, checked point
    PreviousPlan,  ///< fallback: the previous plan, shifted, still valid
    ColdResolve,   ///< fallback: solved again from a straight initial path, no warm start
    GlobalSegment, ///< fallback: the global path's next segment, valid as it is
    Hold,          ///< fallback: stay in place (predicted safe)
    Evade,         ///< fallback: move away from a predicted collision
    Failed,        ///< nothing predicted safe: the least bad statically valid motion
};

/** @brief "optimal", "closed form", "hold", ... */
const char *toString(LocalPlanStatus status);

/** @brief What a cycle returns. */
struct LocalPlanResult
{
    LocalPlanStatus status{LocalPlanStatus::Failed};
    std::string reason; ///< why a fallback was taken; empty for Optimal/ClosedForm
    Path path;          ///< x_0 .. x_N; a single state means hold
    double speed{0.0};  ///< m/s over ground to fly it at (0: the settings' speed)
    double planningTimeS{0.0};
    int iterations{0};      ///< iterations of the planner's solver or search, this cycle
    int solves{0};          ///< solver (or search) calls this cycle
    int solverFallbacks{0}; ///< ... where the fast solver did not converge in time and Ipopt took over
    std::vector<PredictedCollision> predictedCollisions; ///< what collision prediction found
    std::optional<int> perceptionTarget;                 ///< point of interest the path was pulled to
    bool stuck{false}; ///< no progress for stuckTime: the global path should be replanned

    bool isFallback() const
    {
        return status != LocalPlanStatus::Optimal && status != LocalPlanStatus::Planned &&
               status != LocalPlanStatus::ClosedForm && status != LocalPlanStatus::Feasible;
    }
};

/**
 * @brief Whether a vehicle still makes progress along its global path: stuck when the
 *        progress (arc length) has not grown by more than 5 cm for longer than stuckTime.
 */
class ProgressMonitor
{
public:
    void reset() { started_ = false; }
    /** @brief Progress made another way at @p time (a finned vehicle flying its way round to the
     *         reference's end): the clock starts again. */
    void progressed(double time)
    {
        if (started_)
            since_ = time;
    }
    /** @brief Records @p progress at @p time; returns true when stuck. */
    bool update(double progress, double time, double stuckTime)
    {
        if (!started_ || progress > best_ + kProgressEpsilon)
        {
            best_ = started_ ? std::max(best_, progress) : progress;
            since_ = time;
            started_ = true;
        }
        return time - since_ > stuckTime;
    }

private:
    static constexpr double kProgressEpsilon = 0.05; ///< m
    bool started_{false};
    double best_{0.0};
    double since_{0.0};
};

/**
 * @brief The local planner interface. Not copyable.
 *
 * plan() is not virtual: it checks the request, calls the planner's own solve(), and checks
 * what comes back, so no planner can hand out an unchecked path: a path that does not start
 * at the vehicle, or that fails checkPlan() (PlanCheck.h) while its status claims it is safe,
 * is refused and replaced by the shared end of every fallback chain, holdOrEvade().
 */
class LocalPlanner
{
public:
    LocalPlanner(environment::WorldPtr world, LocalPlannerSettings settings)
      : world_(std::move(world))
      , settings_(std::move(settings))
    {
    }
    virtual ~LocalPlanner() = default;
    LocalPlanner(const LocalPlanner &) = delete;
    LocalPlanner &operator=(const LocalPlanner &) = delete;

    virtual std::string name() const = 0;

    /** @brief A new reference (the global path of a leg, start .. goal); forgets the previous plan. */
    virtual void setReference(const Path &reference) = 0;

    /** @brief One cycle: solve(), checked (see the class comment). */
    LocalPlanResult plan(const LocalPlanRequest &request);

    const LocalPlannerSettings &settings() const { return settings_; }
    const environment::WorldPtr &world() const { return world_; }

    /**
     * @brief The world every later plan() plans in and checks against: a vehicle whose belief
     *        of the world changed (its estimate of the deforming net, docs/net.md) hands it over
     *        between cycles. plan() checks each path against world() (see the class comment),
     *        so no path is handed out unchecked against the world the vehicle believes now.
     *        Not during plan(). @throws std::invalid_argument when @p world is null.
     */
    void setWorld(environment::WorldPtr world);

protected:
    /** @brief The planner's own cycle. Its path need not be safe when its status is Failed. */
    virtual LocalPlanResult solve(const LocalPlanRequest &request) = 0;

    /**
     * @brief The shared end of every fallback chain: hold when holding is predicted safe, else
     *        evade (Evade when the evasion passes the check, Failed when it is only statically
     *        free), else Failed holding. Appends to @p reason why the last resorts fell short.
     */
    std::pair<LocalPlanStatus, Path> holdOrEvade(const LocalPlanRequest &request, std::string &reason) const;

    environment::WorldPtr world_;
    LocalPlannerSettings settings_;
};

/** @brief Makes a local planner. */
using LocalPlannerFactory =
    std::function<std::unique_ptr<LocalPlanner>(const environment::WorldPtr &, const LocalPlannerSettings &)>;

/** @brief Name -> factory of local planners (common/Registry.h); planners::localPlanners()
 *         (planners/Planners.h) is the process-wide one with every built-in planner. */
class LocalPlannerRegistry : public Registry<LocalPlannerFactory>
{
public:
    LocalPlannerRegistry()
      : Registry<LocalPlannerFactory>("local planner")
    {
    }

    /** @brief A new planner @p name, or nullptr when unknown (then @p error, if given, says so
     *         and lists the known ones). */
    std::unique_ptr<LocalPlanner> create(const std::string &name, const environment::WorldPtr &world,
                                         const LocalPlannerSettings &settings, std::string *error = nullptr) const
    {
        const LocalPlannerFactory factory = factoryOf(name, error);
        return factory ? factory(world, settings) : nullptr;
    }
};

/** @brief Adds the local planners this library ships ("nmpc") to @p registry. */
void registerBuiltinPlanners(LocalPlannerRegistry &registry);

} // namespace auvplan::local
