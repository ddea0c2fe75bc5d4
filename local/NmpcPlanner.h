#pragma once
/**
 * @file NmpcPlanner.h
 * @brief Collision Avoidance (thesis Section 9.6, Algorithm 5 without its loop): the
 *        assembled NMPC cycle on Ipopt, made robust.
 *
 * One cycle:
 *  1. initial path update along the global path (Algorithm 1, InitialPathUpdate.h);
 *  2. collision prediction on the initial path (Algorithm 3): predicted collision points
 *     become static spheres;
 *  3. prediction-horizon extension (Algorithm 4) past anything x_N would sit in;
 *  4. path resolution (Algorithm 2): n states spaced |k| along the previous solution (warm
 *     start) or the straight line (cold);
 *  5. the NLP (NmpcProblem.h) with only the obstacles that can reach the horizon: an
 *     obstacle whose surface is farther than (n L + keep-out) from both ends in sum cannot
 *     touch any path of n segments of length <= L (sound culling, through the world's broad
 *     phase); the closed-form optimum (the straight line) is used when it is feasible;
 *  6. lazy constraints: the solve starts with the clearance terms near their bound at the
 *     initial path; the solution is checked against all of them, and violated ones are added
 *     and the NLP solved again from there (bounded), so the result satisfies the whole NLP;
 *  7. collision prediction along the optimised path; new conflicts are added and the NLP
 *     solved again (bounded);
 *  8. the exact checks (PlanCheck.h); on failure the fallback chain: previous plan shifted,
 *     cold re-solve, global-path segment, hold, evade.
 *
 * Clearance samples: with m samples per segment at alpha = 0, 1/m, ... (m = 2 is the thesis's
 * state + midpoint, eq. 5 and 6) every point of a segment of length <= L lies within L/(2m) of
 * a sample, and clearance is 1-Lipschitz, so keeping samples at safety + L/(2m) keeps the whole
 * segment at >= safety.
 */

#include "local/FastSolver.h"
#include "local/IpoptSolver.h"
#include "local/LocalPlanner.h"
#include "local/NlpSolver.h"
#include "local/NmpcProblem.h"

#include <memory>
#include <optional>

namespace auvplan::local
{
/** @brief Options of the NMPC formulation and solve. */
struct NmpcOptions
{
    int samplesPerSegment{4};         ///< clearance samples per segment (2: the thesis's eq. 5 + 6)
    double segmentLengthFactor{1.25}; ///< L = factor * |k| bounds every segment (0: no bound)
    int maxResolutionFactor{2};       ///< path resolution keeps n <= factor * N
    int maxExtensionFactor{3};        ///< horizon extension looks up to factor * N states ahead
    int maxPredictionRounds{2};       ///< re-solves after collision prediction on the optimised path
    bool cullObstacles{true};         ///< only obstacles that can reach the horizon enter the NLP
    bool perSampleCulling{true};      ///< ... and only at the samples they can reach
    bool chordMargin{true};           ///< add L/(2m) to the keep-out (whole segments stay clear)
    bool warmStart{true};             ///< start from the previous solution, shifted
    bool closedForm{true};            ///< skip the solver when the straight path is feasible
    bool fallbacks{true};             ///< the fallback chain (off: report the failure as it is)
    bool lazyConstraints{true};       ///< solve with the constraints near the initial path, add the rest when violated
    double activationDistance{0.5};   ///< m: clearance terms this close to their bound at the start enter at once
    int maxLazyRounds{3};             ///< re-solves that add violated constraints
    double perceptionReach{6.0};      ///< m, points of interest this close to the path attract it
    double perceptionWeight{100.0};
    /// When the leg's goal is within the horizon, the horizon ends at the first state of the
    /// global path within this fraction of the observation distance of a point of interest not
    /// yet observed (0: never): the vehicle reaches the viewpoint before the goal, which would
    /// otherwise end the leg with the point unobserved (the straight initial path cuts across
    /// the viewpoint's detour, and the goal is reached first).
    double viewpointStop{0.9};
    /// Dynamic formulation (planner.local.model: dynamic): the share of the thrust limit a plan
    /// may use (the rest is the tracking controller's) and of the speed through the water.
    double thrustUse{0.7};
    double waterSpeedUse{0.9};
    /// Dynamic formulation, finned vehicle: the share of its fins' tightest turn
    /// (TranslationalModel::turnRadius) a plan may use (the rest is the tracking controller's).
    double finUse{0.7};
    /// Dynamic formulation: the clearance added to the safety margins (static and moving) for
    /// what the vehicle strays from its plans (tracking error; m).
    double trackingMargin{0.15};
    /// Holding position (at the end of the reference: a goal, station keeping): when a moving
    /// obstacle is predicted to come within the moving-obstacle margin this long ahead (s), the
    /// vehicle steps aside at once (the evade manoeuvre) instead of when it is within the commit
    /// time; 0: only the commit time. Dynamic formulation only (as trackingMargin): obstacles
    /// several times faster than the vehicle (fish schools) need a step aside seconds before
    /// they arrive.
    double stationLookahead{6.0};
    /// Dynamic formulation: a prediction is trusted less the further ahead it looks. The
    /// radius of every moving obstacle the NLP, the collision prediction, the station
    /// look-ahead and the evade manoeuvre keep clear of grows with the look-ahead past its
    /// observation by this share of the obstacle's speed per second (a cone of half-angle
    /// atan(spread) about the constant-velocity line: a school that turns, a track that lags),
    /// by at most predictionSpreadCap (m). The plan check keeps its radius (what it accepts
    /// is unchanged). 0: no growth (the default: 0.25 with a 1 m cap gave as many collisions
    /// on seeds 100001-100200, 4, and 3 fewer goals; docs/benchmarks.md section 7). Known
    /// motion (planner.prediction: known_motion) is exact and does not grow.
    double predictionSpread{0.0};
    double predictionSpreadCap{1.0};
    /// Dynamic formulation: an evade (stepping aside, holding where it is not safe, the end of
    /// the fallback chain) is flown at the fastest ground speed the vehicle's thrust gives in its
    /// direction through the estimated current (the plans' share of the speed through the water),
    /// not at the cruise speed: the cruise speed is the mission's pace, not the vehicle's limit,
    /// and an obstacle several times faster than the vehicle is stepped aside from in half the
    /// time at twice the speed. false: at most the cruise speed (as before this option).
    bool fullSpeedEvade{true};
    /// Dynamic formulation: every moving obstacle's radius is kept larger by this many seconds
    /// of its estimated speed (m per m/s), by at most speedMarginCap (m), in the NLP, the
    /// collision prediction, the plan check and the evade. A prediction's error grows with the
    /// obstacle's speed: a school at 1 m/s that turns by 30 degrees is 0.5 m off its
    /// constant-velocity line one second later. Unlike predictionSpread it does not grow with the
    /// look-ahead, so far predictions do not fill the horizon. 0: off. Known motion is exact and
    /// does not grow.
    double speedMargin{0.5};
    double speedMarginCap{1.0};
    SolveOptions solve;     ///< wallTimeLimitS is set per cycle from the settings
    IpoptOptions ipopt;     ///< Ipopt's options (planner.local.solver ipopt, and the fast solver's fallback)
    FastSolverOptions fast; ///< the fast solver's (planner.local.solver fast, the default)

    /** @brief The thesis's formulation as written: every obstacle at every state and
     *         midpoint, no segment bound, cold start, Ipopt's default options. */
    static NmpcOptions thesis();

    /**
     * @brief The defaults with @p given applied: `planner.local.options` of "nmpc", keys in
     *        snake case (samples_per_segment, segment_length_factor, ..., max_iterations,
     *        tolerance, acceptable_tolerance, adaptive_barrier, lightweight_linear_algebra;
     *        docs/scenario-format.md lists them). @p problems (if given) receives what is wrong;
     *        a wrong value leaves the default.
     */
    static NmpcOptions read(const PlannerOptions &given, std::vector<OptionProblem> *problems = nullptr);

    /** @brief Empty when valid, else every problem ("samplesPerSegment must be >= 2, got 1; ..."),
     *         the solve options' included. */
    std::string validate() const;
};

/** @brief Everything a cycle's NLP is built from (kept for benchmarks and diagnostics). */
struct HorizonContext
{
    double time{0.0};
    Vec3 start{Vec3::Zero()};           ///< x_0
    Vec3 end{Vec3::Zero()};             ///< x_N
    int baseIntervals{1};               ///< N (after extension), before path resolution
    int intervals{1};                   ///< n, after path resolution
    Path route;                         ///< what the warm start follows (x_0 .. x_N)
    Path reference;                     ///< the global path's part the horizon covers (x_0 .. x_N)
    bool warm{false};                   ///< route comes from the previous solution
    bool climbing{false};               ///< route is a climbing arc (climbingArc): the initial guess follows it
    bool turning{false};                ///< route turns from the heading first (turnFromHeading): the guess follows it
    std::vector<NlpObstacle> predicted; ///< spheres from collision prediction
    std::optional<Vec3> heading;
    std::vector<PointOfInterestTarget> pointsOfInterest;
    double speed{0.0};            ///< m/s over ground the plan is flown at (the dynamic model: per cycle)
    std::optional<Vec3> velocity; ///< the vehicle's, over ground (dynamic model)
    Vec3 current{Vec3::Zero()};   ///< the current it estimates (dynamic model)
    std::vector<FishCell> fish;   ///< the fish it perceives (the disturbance cost)
    double followWeight{0.0};     ///< LocalPlanRequest::followWeight: hold the reference (FollowTerm)
};

/** @brief What the NMPC did inside its last cycle: its own diagnostics (benchmarks, tests),
 *         not part of the local planner contract. */
struct NmpcCycle
{
    std::optional<SolverStatus> solverStatus; ///< of the last solve of the main NLP; empty: no solver call
    std::string backendStatus;                ///< the backend's own status of that solve
    bool closedForm{false};                   ///< the straight path was feasible, hence optimal: no solver call
    int intervals{0};                         ///< n, after path resolution
    int horizonExtension{0};                  ///< states added by horizon extension
    int obstaclesConsidered{0};               ///< obstacles in the NLP after culling
    int constraints{0};                       ///< NLP constraint rows
};

/** @brief The NMPC local planner. */
class NmpcPlanner final : public LocalPlanner
{
public:
    /** @brief The solver @p backend names: Ipopt, or the fast solver with Ipopt as its fallback
     *         (FallbackSolver), on @p options' fast and ipopt options. */
    static std::unique_ptr<NlpSolver> makeSolver(NlpBackend backend, const NmpcOptions &options);

    /** @brief @p solver defaults to makeSolver(settings.solver, options).
     *  @throws std::invalid_argument when @p options do not validate(). */
    NmpcPlanner(environment::WorldPtr world, LocalPlannerSettings settings, NmpcOptions options = {},
                std::unique_ptr<NlpSolver> solver = nullptr);
    ~NmpcPlanner() override;

    std::string name() const override { return "nmpc"; }
    void setReference(const Path &reference) override;

protected:
    LocalPlanResult solve(const LocalPlanRequest &request) override;

public:
    const NmpcOptions &options() const { return options_; }
    /** @brief The context of the last cycle's main NLP (empty before the first solve). */
    const std::optional<HorizonContext> &lastContext() const { return lastContext_; }
    /** @brief What the last cycle did inside (see NmpcCycle). */
    const NmpcCycle &lastCycle() const { return cycle_; }

    /**
     * @brief The NLP a cycle with @p context would solve under @p options (warm start when
     *        options.warmStart and the context has a warm route).
     */
    NmpcProblemSpec buildProblem(const HorizonContext &context, const NmpcOptions &options) const;

    /**
     * @brief The dynamic model's ground speed for a cycle at @p request: the cruise speed, or
     *        less where the current the vehicle estimates would push its speed through the water
     *        past waterSpeedUse of what it can hold on some segment of the global path within
     *        the horizon's reach (with 5 % to spare for the NLP to turn; never below a tenth of
     *        the cruise speed). The cruise speed for the kinematic model.
     */
    double groundSpeedFor(const LocalPlanRequest &request) const;

    /**
     * @brief The dynamic model's fastest ground speed along unit @p direction in @p current:
     *        the v with |v direction - current| at the share of the water speed groundSpeedFor
     *        keeps, at most the cruise speed and at least a tenth of it. The cycle's speed for
     *        the kinematic model, or in water the vehicle cannot hold.
     */
    double groundSpeedAlong(const Vec3 &direction, const Vec3 &current) const;

    /**
     * @brief The ground speed an evade along unit @p direction is flown at in @p current: with
     *        NmpcOptions::fullSpeedEvade the fastest the share of the water speed groundSpeedFor
     *        keeps allows (not capped by the cruise speed; at least a tenth of it), else
     *        groundSpeedAlong.
     */
    double evadeSpeedAlong(const Vec3 &direction, const Vec3 &current) const;

private:
    /** @brief Whether the vehicle can hold its position through @p current at all (the water
     *         speed the plans may use exceeds it; the dynamic model's settings). */
    bool canHoldIn(const Vec3 &current) const;
    /** @brief The water speed a plan's ground speed is chosen for: that share, less 5 %. */
    double plannedWaterSpeed() const;
    /** @brief An evade manoeuvre, the ground speed it is flown at and whether the plan check
     *         (on @p request, the obstacles' own radii) passes it. */
    struct Evasion
    {
        Path path;
        double speed{0.0};
        bool safe{false};
        std::string reason; ///< why the check refuses it
    };
    /** @brief The evade manoeuvre chosen on @p planning (the radii grown by the prediction
     *         spread), each direction flown at the speed the current allows that way, for
     *         @p travelS and judged over @p judgedS (evadePath's defaults when 0). */
    std::optional<Evasion> evade(const LocalPlanRequest &planning, const LocalPlanRequest &request,
                                 double travelS = 0.0, double judgedS = 0.0) const;

    HorizonContext prepareHorizon(const LocalPlanRequest &request, LocalPlanResult &result);
    /** @brief Room in @p ctx for the vehicle's limits: a climbing arc when its route is steeper
     *         than the climb limit (climbToEnd), enough intervals to turn to an end behind the
     *         heading. */
    void fitToLimits(HorizonContext &ctx);
    /** @brief Whether the horizon may end at @p p (Algorithm 4's test): outside the NLP's
     *         keep-out from obstacles and the net, and outside @p ctx's predicted spheres. */
    bool canEndAt(const Vec3 &p, const HorizonContext &ctx) const;
    /** @brief A climbing arc to @p ctx's end as its route (ClimbingArc), with the intervals it
     *         needs to keep to the turn limit, on the side with the most room. */
    void climbToEnd(HorizonContext &ctx) const;
    /** @brief A finned vehicle (the dynamic formulation's fin rows) whose straight way to
     *         @p ctx's end turns at once more than its fins allow: the route turns from its
     *         motion first (TurningPath), to the side that is shorter with room, and the horizon
     *         ends where the route's intervals end when it is longer than they reach. */
    void turnFromHeading(HorizonContext &ctx);
    /** @brief The radius a finned vehicle's routes turn at (its fin rows' tightest, a little
     *         wider); 0 for any other. */
    double finTurnRadius() const;
    std::optional<Path> solveHorizon(HorizonContext &context, const LocalPlanRequest &request,
                                     const NmpcOptions &options, double deadlineS, LocalPlanResult &result,
                                     NmpcCycle &cycle);
    void remember(const LocalPlanResult &result);

    NmpcOptions options_;
    double cruiseSpeed_{1.0}; ///< settings' speed; settings_.speed is the cycle's
    std::unique_ptr<NlpSolver> solver_;
    Polyline reference_;
    double progress_{0.0};
    ProgressMonitor progressMonitor_;
    std::optional<Path> previous_;
    bool warmStartValid_{false};
    std::optional<HorizonContext> lastContext_;
    NmpcCycle cycle_;
    /** The side the last cycle's turning route turned to (TurningPath::turn; turnFromHeading). */
    std::optional<double> lastTurn_;
    /** The way round it keeps to (turnFromHeading), the end it was planned to, and how far along
        it the vehicle is (m). */
    std::optional<Path> turningRoute_;
    Vec3 turningTarget_{Vec3::Zero()};
    double turningProgress_{0.0};
    bool turningAdvanced_{false}; ///< this cycle went on along the way round it keeps to
    /** Ways round planned to turningTarget_ since the reference's end last changed (0: none): the
        stuck rule waits while it keeps to one of the first kMaxWaysRound. */
    int waysRound_{0};
};

} // namespace auvplan::local
