#include "local/NmpcPlanner.h"

#include "local/FastSolver.h"
#include "local/HorizonExtension.h"
#include "local/InitialPathUpdate.h"
#include "local/IpoptSolver.h"
#include "local/NmpcConstraints.h"
#include "local/PathResolution.h"
#include "local/PlanCheck.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>

namespace auvplan::local
{
namespace
{
using Clock = std::chrono::steady_clock;

/// Feasibility tolerance for accepting the straight line as the closed-form optimum.
constexpr double kClosedFormTolerance = 1e-9;
/// Feasibility tolerance for a solver point that did not converge.
constexpr double kFeasibleTolerance = 1e-6;
/// m: a plan whose points all lie this close to its chord is straight (isStraight).
constexpr double kStraightTolerance = 1e-6;
/// Violation of the whole NLP accepted in a solution (Ipopt's default constr_viol_tol).
constexpr double kAcceptedViolation = 1e-4;
/// Predicted collision points closer than this to an existing one are the same conflict (m).
constexpr double kSameConflictDistance = 0.5;
/// A climbing arc keeps to this share of the climb limit's slope: its chords are a little
/// steeper than the arc (by at most 5 % at the turn limit's 60 degrees a knot).
constexpr double kClimbArcShare = 0.85;
/// How much steeper than the climb limit the way to the horizon's end, and the route to it, must
/// be for a climbing arc (rad).
constexpr double kClimbArcTrigger = 3.0 * M_PI / 180.0;
/// How much steeper than the climb limit a warm route's chords may be before the horizon takes
/// more of them (rad; the solver's own tolerance is well inside it).
constexpr double kClimbSlack = 0.1 * M_PI / 180.0;
/// The radius a finned vehicle's turning route turns at, over the tightest its fin rows allow
/// (turnRadius / finUse): a little wider, so the guess meets the rows in a light current too.
constexpr double kTurningRouteMargin = 1.1;
/// The steepest a finned vehicle's turning route may climb or dive on average (tan 20 degrees:
/// the REMUS 100 dives at 22-23 degrees with its pitch at the limit).
constexpr double kTurningRouteSlope = 0.364;
/// m: a finned vehicle's turning route comes to its end along a straight part at least this
/// long (its guidance looks 6 m ahead), going straight on first when the end is close beside it.
constexpr double kTurningRouteFinal = 6.0;
/// m: a way round is taken only where it keeps this far from obstacles and the net (in a small
/// cage a torpedo turning round near the net leaves itself no escape).
constexpr double kTurningRouteRoom = 1.0;
/// A finned vehicle keeps to the way round it set out on while it is this close to it (m) and
/// the horizon's end moved less than kTurningRouteSameEnd (m); searched this far along it (m);
/// kept as points this far apart (m).
constexpr double kTurningRouteOn = 1.5;
constexpr double kTurningRouteSameEnd = 1.0;
constexpr double kTurningRouteWindow = 4.0;
constexpr double kTurningRouteSpacing = 0.25;
/// m: the vehicle went on along the way round it keeps to by more than this since the last cycle
/// that kept to it: progress (the stuck rule waits), as ProgressMonitor's 5 cm along the reference.
constexpr double kTurningRouteProgress = 0.05;
/// Ways round planned to an end (one planned afresh after drifting 1.5 m off the last counts too)
/// whose flight counts as progress; after that many the stuck rule runs as for any vehicle (the
/// mission replans, which may find a better way in, and gives up an end it cannot come to).
constexpr int kMaxWaysRound = 3;

/// Distance of a clearance term from its bound at @p states (negative: violated).
double termSlack(const NmpcProblemSpec &spec, const ClearanceTerm &term, const Path &states)
{
    const NlpObstacle &o = spec.obstacles[static_cast<std::size_t>(term.obstacle)];
    const Vec3 p = (1.0 - term.alpha) * states[static_cast<std::size_t>(term.segment)] +
                   term.alpha * states[static_cast<std::size_t>(term.segment + 1)];
    if (o.shape == NlpObstacle::Shape::Sphere)
        return (p - o.center).norm() - o.keepOut;
    return environment::signedDistance(environment::Box{o.min, o.max}, p) - o.keepOut;
}

/// The part of @p full to solve first: clearance terms within @p activation of their bound
/// at @p at, and the segment bound only when @p at breaks it.
NmpcProblemSpec activeSubset(const NmpcProblemSpec &full, const Path &at, double activation)
{
    NmpcProblemSpec active = full;
    active.clearanceTerms.clear();
    for (const ClearanceTerm &t : full.clearanceTerms)
        if (termSlack(full, t, at) < activation)
            active.clearanceTerms.push_back(t);
    if (full.maxSegmentLength && !full.minSegmentLength)
    {
        bool needed = false;
        for (std::size_t i = 0; i + 1 < at.size(); ++i)
            needed = needed || (at[i + 1] - at[i]).norm() > *full.maxSegmentLength;
        if (!needed)
            active.maxSegmentLength.reset();
    }
    return active;
}

/// Adds to @p active what of @p full is violated (or within @p activation / 4) at @p at;
/// returns how many constraints were added.
int addViolated(const NmpcProblemSpec &full, const Path &at, double activation, NmpcProblemSpec &active)
{
    int added = 0;
    std::set<std::tuple<int, int, double>> present;
    for (const ClearanceTerm &t : active.clearanceTerms)
        present.insert({t.obstacle, t.segment, t.alpha});
    for (const ClearanceTerm &t : full.clearanceTerms)
    {
        if (present.count({t.obstacle, t.segment, t.alpha}) == 0 && termSlack(full, t, at) < 0.25 * activation)
        {
            active.clearanceTerms.push_back(t);
            ++added;
        }
    }
    if (full.maxSegmentLength && !active.maxSegmentLength)
    {
        for (std::size_t i = 0; i + 1 < at.size(); ++i)
        {
            if ((at[i + 1] - at[i]).norm() > *full.maxSegmentLength)
            {
                active.maxSegmentLength = full.maxSegmentLength;
                ++added;
                break;
            }
        }
    }
    return added;
}

/// A short move straight up the clearance gradient, out of the safety margin it is in.
std::optional<Path> escapePath(const environment::World &world, const Vec3 &x, double radius, double target,
                               double maxLength)
{
    const unsigned scope = environment::kScopeNet | environment::kScopeStatic;
    const double here = world.clearance(x, radius, 0.0, scope).clearance;
    const Vec3 gradient = clearanceGradient(world, x, radius, scope, 1e-3);
    if (gradient.norm() < 1e-6)
        return std::nullopt;
    const double length = std::min(maxLength, target - here + 0.02);
    return Path{x, x + length * gradient.normalized()};
}

double secondsSince(Clock::time_point start)
{
    return std::chrono::duration<double>(Clock::now() - start).count();
}

/// The fastest v with |v u - c| <= hold along unit direction u (0 when there is none).
double fastestThroughCurrent(const Vec3 &u, const Vec3 &c, double hold)
{
    const double b = u.dot(c);
    const double disc = b * b - c.squaredNorm() + hold * hold;
    return disc < 0.0 ? 0.0 : std::max(0.0, b + std::sqrt(disc));
}

/// A copy of @p request whose moving obstacles' radii grow with the look-ahead by @p spread of
/// their speed per second, by at most @p cap (known motion is exact and does not grow).
LocalPlanRequest withPredictionSpread(const LocalPlanRequest &request, double spread, double cap)
{
    LocalPlanRequest planning = request;
    for (MovingObstacleEstimate &o : planning.movingObstacles)
        if (!o.knownMotion)
        {
            o.radiusGrowth = spread * o.velocity.norm();
            o.radiusGrowthCap = cap;
        }
    return planning;
}

/// A copy of @p request whose moving obstacles' radii are larger by @p seconds of their speed,
/// by at most @p cap (known motion is exact and does not grow).
LocalPlanRequest withSpeedMargin(const LocalPlanRequest &request, double seconds, double cap)
{
    LocalPlanRequest widened = request;
    for (MovingObstacleEstimate &o : widened.movingObstacles)
        if (!o.knownMotion)
            o.radius += std::min(cap, seconds * o.velocity.norm());
    return widened;
}

/// The moving obstacles that can come near the horizon region during the plan.
std::vector<MovingObstacleEstimate> relevantMovingObstacles(const std::vector<MovingObstacleEstimate> &all,
                                                            const Vec3 &center, double radius, double t0, double t1)
{
    std::vector<MovingObstacleEstimate> out;
    for (const auto &o : all)
    {
        const environment::Aabb swept = o.sweptBounds(t0, t1).inflated(o.radius + o.radiusGrowthCap);
        const Vec3 nearest = center.cwiseMax(swept.min).cwiseMin(swept.max);
        if ((nearest - center).norm() <= radius)
            out.push_back(o);
    }
    return out;
}
/// True when every point of @p path lies within kStraightTolerance of the chord from its first
/// point to its last.
bool isStraight(const Path &path)
{
    if (path.size() < 2)
        return false;
    const Vec3 a = path.front();
    const Vec3 chord = path.back() - a;
    const double length = chord.norm();
    if (length < kStraightTolerance)
        return false;
    const Vec3 unit = chord / length;
    return std::all_of(path.begin(), path.end(),
                       [&](const Vec3 &p)
                       {
                           const Vec3 d = p - a;
                           return (d - d.dot(unit) * unit).norm() <= kStraightTolerance;
                       });
}

} // namespace

NmpcOptions NmpcOptions::thesis()
{
    NmpcOptions o;
    o.samplesPerSegment = 2; // the state (eq. 5) and the midpoint (eq. 6)
    o.segmentLengthFactor = 0.0;
    o.cullObstacles = false;
    o.perSampleCulling = false;
    o.chordMargin = false;
    o.warmStart = false;
    o.closedForm = false;
    o.maxPredictionRounds = 0;
    o.solve.tolerance = 1e-8; // Ipopt's defaults
    o.solve.acceptableTolerance = 1e-6;
    o.solve.maxIterations = 3000;
    o.ipopt = IpoptOptions::ipoptDefaults();
    o.fast = FastSolverOptions::ipoptDefaults();
    o.lazyConstraints = false;
    o.viewpointStop = 0.0;
    return o;
}

NmpcOptions NmpcOptions::read(const PlannerOptions &given, std::vector<OptionProblem> *problems)
{
    NmpcOptions o;
    OptionReader r(given);
    const double inf = std::numeric_limits<double>::infinity();
    r.integer("samples_per_segment", o.samplesPerSegment, 2);
    r.number("segment_length_factor", o.segmentLengthFactor, 0.0, inf);
    r.integer("max_resolution_factor", o.maxResolutionFactor, 1);
    r.integer("max_extension_factor", o.maxExtensionFactor, 1);
    r.integer("max_prediction_rounds", o.maxPredictionRounds, 0);
    r.boolean("cull_obstacles", o.cullObstacles);
    r.boolean("per_sample_culling", o.perSampleCulling);
    r.boolean("chord_margin", o.chordMargin);
    r.boolean("warm_start", o.warmStart);
    r.boolean("closed_form", o.closedForm);
    r.boolean("fallbacks", o.fallbacks);
    r.boolean("lazy_constraints", o.lazyConstraints);
    r.number("activation_distance", o.activationDistance, 0.0, inf);
    r.integer("max_lazy_rounds", o.maxLazyRounds, 0);
    r.number("perception_reach", o.perceptionReach, 0.0, inf);
    r.number("perception_weight", o.perceptionWeight, 0.0, inf);
    r.number("viewpoint_stop", o.viewpointStop, 0.0, 1.0);
    r.number("thrust_use", o.thrustUse, 1e-3, 1.0);
    r.number("water_speed_use", o.waterSpeedUse, 1e-3, 1.0);
    r.number("fin_use", o.finUse, 1e-3, 1.0);
    r.number("tracking_margin", o.trackingMargin, 0.0, inf);
    r.number("station_lookahead", o.stationLookahead, 0.0, inf);
    r.number("prediction_spread", o.predictionSpread, 0.0, inf);
    r.number("prediction_spread_cap", o.predictionSpreadCap, 0.0, inf);
    r.boolean("full_speed_evade", o.fullSpeedEvade);
    r.number("speed_margin", o.speedMargin, 0.0, inf);
    r.number("speed_margin_cap", o.speedMarginCap, 0.0, inf);
    r.integer("max_iterations", o.solve.maxIterations, 0);
    r.number("tolerance", o.solve.tolerance, 1e-14, inf);
    r.number("acceptable_tolerance", o.solve.acceptableTolerance, 1e-14, inf);
    r.boolean("adaptive_barrier", o.ipopt.adaptiveBarrier);
    r.boolean("lightweight_linear_algebra", o.ipopt.lightweightLinearAlgebra);
    r.finish(problems, o.validate());
    return o;
}

std::string NmpcOptions::validate() const
{
    std::string why;
    const auto complain = [&why](const std::string &what) { why += (why.empty() ? "" : "; ") + what; };
    const auto atLeast = [&complain](const char *name, int value, int least)
    {
        if (value < least)
            complain(fmt::format("{} must be >= {}, got {}", name, least, value));
    };
    atLeast("samplesPerSegment", samplesPerSegment, 2); // the state and the midpoint at least
    atLeast("maxResolutionFactor", maxResolutionFactor, 1);
    atLeast("maxExtensionFactor", maxExtensionFactor, 1);
    atLeast("maxPredictionRounds", maxPredictionRounds, 0);
    atLeast("maxLazyRounds", maxLazyRounds, 0);
    const auto nonNegative = [&complain](const char *name, double value)
    {
        if (!(std::isfinite(value) && value >= 0.0))
            complain(fmt::format("{} must be finite and >= 0, got {}", name, value));
    };
    nonNegative("segmentLengthFactor", segmentLengthFactor);
    nonNegative("activationDistance", activationDistance);
    nonNegative("perceptionReach", perceptionReach);
    nonNegative("perceptionWeight", perceptionWeight);
    nonNegative("trackingMargin", trackingMargin);
    nonNegative("stationLookahead", stationLookahead);
    nonNegative("predictionSpread", predictionSpread);
    nonNegative("predictionSpreadCap", predictionSpreadCap);
    nonNegative("speedMargin", speedMargin);
    nonNegative("speedMarginCap", speedMarginCap);
    if (!(thrustUse > 0.0 && thrustUse <= 1.0))
        complain(fmt::format("thrustUse must be in (0, 1], got {}", thrustUse));
    if (!(finUse > 0.0 && finUse <= 1.0))
        complain(fmt::format("finUse must be in (0, 1], got {}", finUse));
    if (!(waterSpeedUse > 0.0 && waterSpeedUse <= 1.0))
        complain(fmt::format("waterSpeedUse must be in (0, 1], got {}", waterSpeedUse));
    if (!(viewpointStop >= 0.0 && viewpointStop <= 1.0))
        complain(fmt::format("viewpointStop must be in [0, 1], got {}", viewpointStop));
    if (const std::string problem = solve.validate(); !problem.empty())
        complain("solve: " + problem);
    if (const std::string problem = fast.validate(); !problem.empty())
        complain("fast: " + problem);
    return why;
}

std::unique_ptr<NlpSolver> NmpcPlanner::makeSolver(NlpBackend backend, const NmpcOptions &options)
{
    if (backend == NlpBackend::Ipopt)
        return std::make_unique<IpoptSolver>(options.ipopt);
    return std::make_unique<FallbackSolver>(std::make_unique<FastSolver>(options.fast),
                                            std::make_unique<IpoptSolver>(options.ipopt));
}

NmpcPlanner::NmpcPlanner(environment::WorldPtr world, LocalPlannerSettings settings, NmpcOptions options,
                         std::unique_ptr<NlpSolver> solver)
  : LocalPlanner(std::move(world), std::move(settings))
  , options_(std::move(options))
  , cruiseSpeed_(settings_.speed)
  , solver_(solver ? std::move(solver) : makeSolver(settings_.solver, options_))
{
    if (const std::string problem = options_.validate(); !problem.empty())
        throw std::invalid_argument("NmpcPlanner: invalid options: " + problem);
    if (const std::string problem = settings_.validate(); !problem.empty())
        throw std::invalid_argument("NmpcPlanner: invalid settings: " + problem);
    if (settings_.model == PlanningModel::Dynamic)
    {
        // A vehicle with dynamics strays from its plans: keep that much more away.
        settings_.safetyMargin += options_.trackingMargin;
        settings_.movingObstacleMargin += options_.trackingMargin;
        // And from the bounds (the surface): a plan on the boundary is one the vehicle leaves.
        settings_.boundsMargin += options_.trackingMargin;
    }
    else
    {
        // The dynamic formulation's, as the tracking margin.
        options_.stationLookahead = 0.0;
        options_.predictionSpread = 0.0;
        options_.fullSpeedEvade = false;
        options_.speedMargin = 0.0;
    }
}

double NmpcPlanner::groundSpeedFor(const LocalPlanRequest &request) const
{
    if (settings_.model != PlanningModel::Dynamic || !settings_.dynamics)
        return cruiseSpeed_;
    const Vec3 &c = request.current;
    // In water it cannot hold no ground speed is kept in every direction: the plan is timed at the
    // cruise speed, which a vehicle that thrusts along the vertical apart (a shelter's descent)
    // still makes where the current does not push it.
    if (!canHoldIn(c))
        return cruiseSpeed_;
    const double hold = plannedWaterSpeed();
    double speed = cruiseSpeed_;
    const double reach = options_.maxExtensionFactor * settings_.horizon * settings_.step;
    Path ahead{request.position};
    if (!reference_.empty())
    {
        const Path rest = reference_.between(progress_, progress_ + reach);
        ahead.insert(ahead.end(), rest.begin(), rest.end());
    }
    for (std::size_t i = 0; i + 1 < ahead.size(); ++i)
    {
        const Vec3 d = ahead[i + 1] - ahead[i];
        if (d.norm() > 1e-6)
            speed = std::min(speed, fastestThroughCurrent(d.normalized(), c, hold));
    }
    return std::max(speed, 0.1 * cruiseSpeed_);
}

double NmpcPlanner::groundSpeedAlong(const Vec3 &direction, const Vec3 &current) const
{
    if (settings_.model != PlanningModel::Dynamic || !settings_.dynamics || !canHoldIn(current))
        return settings_.speed;
    return std::clamp(fastestThroughCurrent(direction, current, plannedWaterSpeed()), 0.1 * cruiseSpeed_, cruiseSpeed_);
}

double NmpcPlanner::evadeSpeedAlong(const Vec3 &direction, const Vec3 &current) const
{
    if (!options_.fullSpeedEvade || settings_.model != PlanningModel::Dynamic || !settings_.dynamics ||
        !canHoldIn(current))
        return groundSpeedAlong(direction, current);
    return std::max(fastestThroughCurrent(direction, current, plannedWaterSpeed()), 0.1 * cruiseSpeed_);
}

bool NmpcPlanner::canHoldIn(const Vec3 &current) const
{
    return current.norm() < options_.waterSpeedUse * settings_.dynamics->maxWaterSpeed;
}

double NmpcPlanner::plannedWaterSpeed() const
{
    // With 5 % to spare for the NLP to turn.
    return 0.95 * options_.waterSpeedUse * settings_.dynamics->maxWaterSpeed;
}

std::optional<NmpcPlanner::Evasion> NmpcPlanner::evade(const LocalPlanRequest &planning,
                                                       const LocalPlanRequest &request, double travelS,
                                                       double judgedS) const
{
    const auto speedAlong = [&](const Vec3 &u) { return evadeSpeedAlong(u, request.current); };
    const std::optional<Path> path = evadePath(*world_, planning, settings_, speedAlong, travelS, judgedS);
    if (!path)
        return std::nullopt;
    Evasion e;
    e.path = *path;
    const Vec3 d = e.path.back() - e.path.front();
    e.speed = d.norm() > 1e-9 ? speedAlong(d.normalized()) : settings_.speed;
    LocalPlannerSettings flown = settings_;
    flown.speed = e.speed;
    const PlanCheckResult check = checkPlan(*world_, e.path, request, flown);
    e.safe = check.ok();
    e.reason = check.reason;
    return e;
}

NmpcPlanner::~NmpcPlanner() = default;

void NmpcPlanner::setReference(const Path &reference)
{
    reference_ = Polyline(reference);
    progress_ = 0.0;
    progressMonitor_.reset();
    previous_.reset();
    warmStartValid_ = false;
    lastContext_.reset();
    lastTurn_.reset();
    turningRoute_.reset();
    turningAdvanced_ = false;
    // A new end: its ways round get their own grace from the stuck rule (a replan to the same
    // end does not).
    if (reference_.empty() || (reference_.points().back() - turningTarget_).norm() >= kTurningRouteSameEnd)
        waysRound_ = 0;
}

HorizonContext NmpcPlanner::prepareHorizon(const LocalPlanRequest &request, LocalPlanResult &result)
{
    const LocalPlannerSettings &s = settings_;
    HorizonContext ctx;
    ctx.time = request.time;
    ctx.start = request.position;
    ctx.heading = request.heading;
    ctx.pointsOfInterest = request.pointsOfInterest;
    ctx.speed = s.speed;
    ctx.velocity = request.velocity;
    ctx.current = request.current;
    ctx.fish = request.fish;
    ctx.followWeight = request.followWeight;

    // Algorithm 1 along the global path.
    const Path initial = referencePathUpdate(request.position, reference_, progress_, s.step);
    if (initial.size() < 2)
    {
        ctx.end = request.position;
        ctx.intervals = 0;
        ctx.baseIntervals = 0;
        return ctx;
    }
    const int last = static_cast<int>(initial.size()) - 1;
    int horizon = std::min(s.horizon, last);
    const int maxIndex = std::min(last, std::max(horizon, options_.maxExtensionFactor * s.horizon));
    // Stop at a viewpoint before the goal: the straight initial path would cut across the
    // detour the global path makes to it, and the goal reached first would end the leg with the
    // point unobserved. (Everywhere else active perception does it, with shorter paths.)
    if (options_.viewpointStop > 0.0 && !request.pointsOfInterest.empty() && horizon == last)
    {
        const double range = s.vehicleRadius + options_.viewpointStop * s.observationDistance;
        const auto near = [&](const Vec3 &p)
        {
            return std::any_of(request.pointsOfInterest.begin(), request.pointsOfInterest.end(),
                               [&](const PointOfInterestTarget &poi) { return (p - poi.point).norm() <= range; });
        };
        for (int i = 1; i < horizon; ++i)
            if (near(initial[static_cast<std::size_t>(i)]))
            {
                horizon = i;
                break;
            }
    }
    const Path lookahead(initial.begin(), initial.begin() + maxIndex + 1);

    // Algorithm 3 on the initial path: every predicted meeting becomes a static sphere.
    const double duration = pathLength(lookahead) / s.speed;
    const Vec3 middle = 0.5 * (lookahead.front() + lookahead.back());
    const double reach = 0.5 * pathLength(lookahead) + s.vehicleRadius + s.movingObstacleMargin + 2.0 * s.step;
    const std::vector<MovingObstacleEstimate> moving =
        relevantMovingObstacles(request.movingObstacles, middle, reach, request.time, request.time + duration);
    std::vector<PredictedCollision> collisions = collisionPrediction(
        lookahead, timeStamps(lookahead, s.speed, request.time), moving, s.vehicleRadius, s.movingObstacleMargin);
    const auto dense = predictCollisionsAlongPath(lookahead, request.time, s.speed, moving, s.vehicleRadius,
                                                  s.movingObstacleMargin, kPredictionTimeStep, duration);
    collisions.insert(collisions.end(), dense.begin(), dense.end());
    for (const PredictedCollision &c : collisions)
    {
        const bool known = std::any_of(ctx.predicted.begin(), ctx.predicted.end(),
                                       [&](const NlpObstacle &o) {
                                           return o.source == -(1 + c.obstacleId) &&
                                                  (o.center - c.obstaclePosition).norm() < kSameConflictDistance;
                                       });
        if (known)
            continue;
        NlpObstacle sphere;
        sphere.shape = NlpObstacle::Shape::Sphere;
        sphere.center = c.obstaclePosition;
        sphere.keepOut = c.obstacleRadius + s.movingObstacleMargin; // + vehicle radius and margins later
        sphere.source = -(1 + c.obstacleId);
        ctx.predicted.push_back(sphere);
    }
    result.predictedCollisions = collisions;

    // Algorithm 4: move x_N past anything it would sit in (static or predicted).
    const auto collides = [&](int index) { return !canEndAt(initial[static_cast<std::size_t>(index)], ctx); };
    const int extended = extendHorizon(initial, horizon, collides, maxIndex);
    cycle_.horizonExtension = extended - horizon;
    ctx.end = initial[static_cast<std::size_t>(extended)];
    ctx.baseIntervals = extended;

    const Path cold(initial.begin(), initial.begin() + extended + 1);
    ctx.route = cold;
    ctx.reference = cold;
    if (options_.warmStart && warmStartValid_ && previous_ && previous_->size() >= 2)
    {
        // The previous solution from where the vehicle is now, then on along the new initial
        // path to the new horizon end.
        const Polyline before(*previous_);
        Path route = before.between(before.project(request.position, 0.0, before.length()), before.length());
        route.front() = request.position;
        const Polyline ahead(cold);
        const Path tail = ahead.between(ahead.project(route.back(), 0.0, ahead.length()), ahead.length());
        route.insert(route.end(), tail.begin() + 1, tail.end());
        if (pathLength(route) <= 1.5 * pathLength(cold) + s.step)
        {
            ctx.route = route;
            ctx.warm = true;
        }
    }
    // Algorithm 2: n intervals spaced |k| along the route.
    const int maxIntervals = std::max(1, options_.maxResolutionFactor * std::max(1, extended));
    ctx.intervals = std::clamp(resolutionIntervals(ctx.route, s.step), 1, maxIntervals);
    fitToLimits(ctx);
    return ctx;
}

bool NmpcPlanner::canEndAt(const Vec3 &p, const HorizonContext &ctx) const
{
    const LocalPlannerSettings &s = settings_;
    // Outside the NLP's keep-out (safety margin plus the chord allowance), or the end's segment
    // could not satisfy the clearance samples next to it; and outside every predicted sphere.
    if (world_->clearance(p, s.vehicleRadius).clearance < s.safetyMargin + chordAllowance(options_, s))
        return false;
    const double keep = s.vehicleRadius + s.safetyMargin;
    return std::none_of(ctx.predicted.begin(), ctx.predicted.end(),
                        [&](const NlpObstacle &o) { return (p - o.center).norm() < o.keepOut + keep; });
}

void NmpcPlanner::fitToLimits(HorizonContext &ctx)
{
    const LocalPlannerSettings &s = settings_;
    // The end well above or below the vehicle, more steeply than the limit (the last step to a
    // goal, typically): no path along the route meets the limit. (A route only a little steeper,
    // a chord across a bend of a path at the limit, or a start beside the global path, the
    // solver bends within the horizon; a vehicle less than a quarter step above or below its
    // goal holds there, a loop would not bring it closer.) A horizon of one interval has no knot
    // to bend at: its one chord is the way to the end, and a chord any steeper than the limit
    // (the vehicle drifted below the last step of a plan at the limit, or a warm route round the
    // end of an arc resolved to a single step) needs the arc.
    const bool single = ctx.intervals == 1;
    const double trigger = single ? kClimbSlack : kClimbArcTrigger;
    if (s.maxClimbAngle && std::abs(ctx.end.z() - ctx.start.z()) >= 0.25 * s.step &&
        climbAngle(ctx.end - ctx.start) > *s.maxClimbAngle + trigger &&
        (single || maxClimbAngle(ctx.route) > *s.maxClimbAngle + trigger))
        climbToEnd(ctx);
    turnFromHeading(ctx);
    // Within a step of its end the vehicle holds or creeps: a straight step, or the hold that
    // the plan check falls back to, does (and an NLP over millimetres would not converge).
    const std::optional<double> turnLimit = s.turnLimit(s.step);
    if (ctx.climbing || ctx.turning || !turnLimit || pathLength(ctx.route) < s.step)
        return;
    const int cap = std::max(ctx.intervals, std::max(2, 2 * s.horizon));
    if (options_.warmStart && ctx.warm)
    {
        // Resolved too coarsely, a route that turns (the previous solution round a corner or up
        // an arc) is cut by chords that turn more than the limit at a knot, or climb more: one
        // interval more than its turning needs at the limit, up to 2 N.
        double turning = 0.0;
        Vec3 previous = Vec3::Zero();
        for (std::size_t i = 1; i < ctx.route.size(); ++i)
        {
            const Vec3 d = ctx.route[i] - ctx.route[i - 1];
            if (d.norm() < 1e-3)
                continue;
            turning += angleBetween(previous, d);
            previous = d;
        }
        if (turning > *turnLimit)
            ctx.intervals =
                std::max(ctx.intervals, std::min(cap, 1 + static_cast<int>(std::ceil(turning / *turnLimit - 1e-9))));
        // A last chord straight to the end that climbs more steeply than the route (a goal below
        // the arc the vehicle is on): a knot or two on the route instead.
        if (s.maxClimbAngle)
            for (int more = 0; more < 2 && ctx.intervals < cap &&
                               maxClimbAngle(resolveAlong(ctx.route, ctx.intervals)) > *s.maxClimbAngle + kClimbSlack;
                 ++more)
                ++ctx.intervals;
        return;
    }
    if (!ctx.heading || ctx.heading->norm() < 0.5 || (ctx.end - ctx.start).norm() < s.step)
        return;
    // The straight guess to an end further round from the heading than the turn limit (a goal
    // the vehicle is passing): a circle from the heading to it turns twice that angle, so the
    // horizon needs 2 alpha / theta intervals or more to keep each knot within it. (Closer than a
    // step, the vehicle holds instead, and sets off straight once nearly at rest.)
    const double alpha = angleBetween(*ctx.heading, ctx.end - ctx.start);
    if (alpha > *turnLimit)
        ctx.intervals = std::max(ctx.intervals, std::min(cap, static_cast<int>(std::ceil(2.0 * alpha / *turnLimit))));
}

void NmpcPlanner::climbToEnd(HorizonContext &ctx) const
{
    const LocalPlannerSettings &s = settings_;
    // The route climbs or dives more steeply than the vehicle may (the last step to a goal above
    // or below it, typically): no path spaced along it meets the climb limit, and the straight
    // initial guess gives the solver no side to turn to. The guess goes round instead, on the
    // side with the most room (and, when the vehicle moves, the one it turns to least).
    const double tangent = kClimbArcShare * std::tan(*s.maxClimbAngle);
    const double turn = s.turnLimit(s.step).value_or(M_PI / 3.0);
    const Vec3 chord(ctx.end.x() - ctx.start.x(), ctx.end.y() - ctx.start.y(), 0.0);
    std::vector<Vec3> sides;
    if (chord.norm() > 1e-3 * s.step)
    {
        const Vec3 across(-chord.y(), chord.x(), 0.0);
        sides = {across, -across};
    }
    else
        for (int k = 0; k < 8; ++k)
            sides.emplace_back(std::cos(k * M_PI / 4.0), std::sin(k * M_PI / 4.0), 0.0);
    std::optional<Path> best;
    double bestScore = -std::numeric_limits<double>::infinity();
    for (const Vec3 &side : sides)
    {
        const auto arc = climbingArc(ctx.start, ctx.end, tangent, std::max(0.5 * s.step, finTurnRadius()), side);
        if (!arc)
            return;
        const int n = std::clamp(std::max({2, static_cast<int>(std::ceil(arc->sweep / turn - 1e-9)),
                                           resolutionIntervals(arc->points(16), s.step)}),
                                 2, std::max(2, 2 * s.horizon));
        Path path = arc->points(n);
        // A finned vehicle's arc (at its fins' radius) longer than n segments may be: the
        // horizon ends partway round, where n steps end, when that point is free; the next
        // cycles go on round. (Any other vehicle's arc keeps its end, as before.)
        if (finTurnRadius() > 0.0 && options_.segmentLengthFactor > 0.0 &&
            pathLength(path) > 0.95 * n * options_.segmentLengthFactor * s.step)
        {
            const double share = n * s.step / pathLength(arc->points(64));
            Path part;
            for (int k = 0; k <= n; ++k)
                part.push_back(arc->point(share * k / n));
            if (canEndAt(part.back(), ctx))
                path = std::move(part);
        }
        double room = std::numeric_limits<double>::infinity();
        for (const Vec3 &p : path)
            room = std::min(room, world_->clearance(p, s.vehicleRadius).clearance);
        double score = std::min(room, 2.0 * s.step);
        if (ctx.heading && ctx.heading->norm() > 0.5)
            score += 0.5 * s.step * (path[1] - path[0]).normalized().dot(ctx.heading->normalized());
        if (score > bestScore)
        {
            bestScore = score;
            best = path;
        }
    }
    if (!best)
        return;
    ctx.route = *best;
    ctx.end = best->back();
    ctx.intervals = static_cast<int>(best->size()) - 1;
    ctx.climbing = true;
    ctx.warm = false; // the solver starts on the arc, not on the previous solution
}

double NmpcPlanner::finTurnRadius() const
{
    const LocalPlannerSettings &s = settings_;
    if (s.model != PlanningModel::Dynamic || !s.dynamics || !s.dynamics->turnRadius)
        return 0.0;
    return kTurningRouteMargin * *s.dynamics->turnRadius / options_.finUse;
}

void NmpcPlanner::turnFromHeading(HorizonContext &ctx)
{
    const LocalPlannerSettings &s = settings_;
    const std::optional<double> previousTurn = lastTurn_;
    const Vec3 target = ctx.end; // the horizon's end before any way round moves it
    // Only on the way to the reference's end (a goal, a viewpoint): a horizon's end partway
    // along the reference moves with the vehicle, and the route on from it turns anyway.
    if (reference_.empty() || (target - reference_.points().back()).norm() > 1e-6)
    {
        turningRoute_.reset();
        return;
    }
    if (ctx.climbing || s.model != PlanningModel::Dynamic || !s.dynamics || !s.dynamics->turnRadius ||
        ctx.intervals < 1 || ctx.current.norm() >= options_.waterSpeedUse * s.dynamics->maxWaterSpeed)
        return;
    // Where it moves: over ground when it does (the path's tangent), else where it heads.
    Vec3 along = Vec3::Zero();
    if (ctx.velocity && std::hypot(ctx.velocity->x(), ctx.velocity->y()) > 0.2)
        along = Vec3(ctx.velocity->x(), ctx.velocity->y(), 0.0);
    else if (ctx.heading && std::hypot(ctx.heading->x(), ctx.heading->y()) > 0.5)
        along = Vec3(ctx.heading->x(), ctx.heading->y(), 0.0);
    const Vec3 chord(ctx.end.x() - ctx.start.x(), ctx.end.y() - ctx.start.y(), 0.0);
    if (along.norm() < 1e-9 || chord.norm() < 1e-3)
        return;
    const double radius = finTurnRadius();
    // The straight guess's first segment as an arc tangent to the motion: radius l / (2 sin theta).
    const double theta = angleBetween(along, chord);
    const double first = chord.norm() / ctx.intervals;
    if (theta < 0.5 * M_PI && first >= 2.0 * std::sin(theta) * radius / kTurningRouteMargin)
    {
        lastTurn_.reset(); // lined up: the next way round may go either way
        turningRoute_.reset();
        return; // the straight guess turns within the fins already
    }
    // A warm start keeps the previous solution: it follows a way round already, or turns as the
    // solver found it may, or is the straight line at the end that the vehicle turns onto.
    // Not when that straight line (the plan this planner returned last: the mission's flight
    // check may have flown another) leads to an end inside the circle the vehicle turns on
    // towards it (the NLP's first fin row is relaxed to what its guess needs, so the straight
    // guess always meets the rows, and is flown in closed form): a vehicle that turned inside
    // it and passed the end got the same line from the next place each cycle, and orbited the
    // goal (the built-in mission flown by a REMUS 100: goal [-15, 0, 10] passed 0.9-2.2 m off,
    // lap after lap, until it was given up).
    const Vec3 left(-along.y(), along.x(), 0.0);
    if (options_.warmStart && ctx.warm)
    {
        const Vec3 towards = left.dot(chord) >= 0.0 ? left.normalized() : Vec3(-left.normalized());
        const Vec3 centre = ctx.start + radius * towards;
        const bool inside = std::hypot(ctx.end.x() - centre.x(), ctx.end.y() - centre.y()) < radius;
        if (!inside || !(previous_ && isStraight(*previous_)))
            return;
    }
    const double keepClearance = s.safetyMargin + chordAllowance(options_, s);
    const int cap = std::max(ctx.intervals, 2 * s.horizon);
    // The way round it set out on, while it is on it and goes to the same end: a way planned
    // afresh each cycle from where the vehicle is would need a lead or a long sweep again and
    // again (it turns inside the arc it follows), and it would circle.
    if (turningRoute_ && (target - turningTarget_).norm() < kTurningRouteSameEnd)
    {
        const Polyline committed(*turningRoute_);
        const double at = committed.project(ctx.start, turningProgress_,
                                            std::min(committed.length(), turningProgress_ + kTurningRouteWindow));
        if ((committed.pointAt(at) - ctx.start).norm() <= kTurningRouteOn && committed.length() - at > s.step)
        {
            Path rest = committed.between(at, committed.length());
            rest.front() = ctx.start;
            const Polyline ahead(rest);
            const double length = ahead.length();
            int n = std::max(ctx.intervals, static_cast<int>(std::ceil(length / s.step - 1e-9)));
            Path route;
            if (n > cap && canEndAt(ahead.pointAt(cap * s.step), ctx))
            {
                n = cap;
                route = resampleEqually(ahead.between(0.0, cap * s.step), n);
            }
            else
                route = resampleEqually(rest, std::min(n, cap));
            turningAdvanced_ = at > turningProgress_ + kTurningRouteProgress;
            turningProgress_ = at;
            ctx.end = route.back();
            ctx.route = std::move(route);
            ctx.intervals = static_cast<int>(ctx.route.size()) - 1;
            ctx.turning = true;
            ctx.warm = false; // the solver starts on the way round, not on the previous solution
            return;
        }
    }
    turningRoute_.reset();
    std::optional<TurningPath> best;
    double bestRoom = -std::numeric_limits<double>::infinity();
    bool bestClear = false;
    for (const Vec3 &side : {left, Vec3(-left)})
    {
        const std::optional<TurningPath> way = turningPath(ctx.start, along, ctx.end, radius, side, kTurningRouteFinal);
        if (!way)
            continue;
        const int samples = std::max(2, static_cast<int>(std::ceil(way->horizontalLength() / s.step)));
        double room = std::numeric_limits<double>::infinity();
        for (const Vec3 &p : way->points(samples))
            room = std::min(room, world_->clearance(p, s.vehicleRadius).clearance);
        const bool isClear = room >= std::max(keepClearance, kTurningRouteRoom);
        // The shorter of the ways with room (the side it turned to last cycle unless the other
        // is shorter by a quarter circle: an end behind it is as far either way round, and a
        // vehicle that changes sides each cycle flies straight on); without room, the most room.
        const auto length = [&](const TurningPath &p)
        { return p.horizontalLength() - (previousTurn && *previousTurn == p.turn ? 0.5 * M_PI * radius : 0.0); };
        const bool better = !best || (isClear && !bestClear) ||
                            (isClear == bestClear && (isClear ? length(*way) < length(*best) : room > bestRoom));
        if (better)
        {
            best = way;
            bestRoom = room;
            bestClear = isClear;
        }
    }
    if (!best || !bestClear)
        return; // no way round with room: straight at it, as before (a small cage)
    const double length = best->horizontalLength();
    // Only to an end it can reach level enough: one far above or below it, it reaches by going
    // straight at it (it spirals down at its own pitch limit; a way round at the fins' radius
    // would take it away).
    if (std::abs(ctx.end.z() - ctx.start.z()) > kTurningRouteSlope * chord.norm())
        return;
    int n = std::max(ctx.intervals, static_cast<int>(std::ceil(length / s.step - 1e-9)));
    Path route;
    if (n > cap)
    {
        // Longer than the horizon holds: it ends where cap steps along the way end (when free).
        const double cut = cap * s.step;
        n = cap;
        if (canEndAt(best->pointAt(cut), ctx))
        {
            for (int k = 0; k <= n; ++k)
                route.push_back(best->pointAt(cut * k / n));
            ctx.end = route.back();
        }
    }
    if (route.empty())
        route = best->points(n);
    ctx.route = std::move(route);
    ctx.intervals = n;
    ctx.turning = true;
    ctx.warm = false;
    lastTurn_ = best->turn;
    turningRoute_ = best->points(std::max(2, static_cast<int>(std::ceil(length / kTurningRouteSpacing))));
    turningProgress_ = 0.0;
    // Counted per end: the stuck rule waits while it keeps to one of its first kMaxWaysRound.
    waysRound_ = (target - turningTarget_).norm() < kTurningRouteSameEnd ? waysRound_ + 1 : 1;
    turningTarget_ = target;
}

NmpcProblemSpec NmpcPlanner::buildProblem(const HorizonContext &ctx, const NmpcOptions &options) const
{
    const LocalPlannerSettings &s = settings_;
    const environment::World &world = *world_;
    NmpcProblemSpec spec;
    spec.start = ctx.start;
    spec.end = ctx.end;
    spec.intervals = std::max(1, ctx.intervals);
    const int n = spec.intervals;
    spec.initialGuess = (options.warmStart && ctx.warm) || ctx.climbing || ctx.turning
                            ? resolveAlong(ctx.route, n)
                            : straightPath(ctx.start, ctx.end, n);

    const CullingRule rule = cullingRuleFor(options, s, n);
    if (rule.bounded)
        spec.maxSegmentLength = rule.segmentLength;
    addObstacleTerms(spec, ctx, world, rule);
    addWorldLimits(spec, ctx, world, s, rule);
    addVehicleLimits(spec, ctx, s);
    if (s.model == PlanningModel::Dynamic && s.dynamics)
        addDynamicTerms(spec, ctx, s, options);
    addDisturbance(spec, ctx, s, rule);
    if (ctx.followWeight > 0.0 && ctx.reference.size() >= 2)
    {
        spec.follow = FollowTerm{resolveAlong(ctx.reference, n), ctx.followWeight};
        if (!(options.warmStart && ctx.warm))
            spec.initialGuess = spec.follow->points; // start on the reference it is to hold
    }

    // Active perception (eq. 7).
    PerceptionSettings perception;
    perception.vehicleRadius = s.vehicleRadius;
    perception.observationDistance = s.observationDistance;
    perception.reach = options.perceptionReach;
    perception.weight = options.perceptionWeight;
    if (const auto choice = activePerception(spec.initialGuess, ctx.pointsOfInterest, perception, ctx.reference))
        spec.perception = choice->term;
    return spec;
}

std::optional<Path> NmpcPlanner::solveHorizon(HorizonContext &ctx, const LocalPlanRequest &request,
                                              const NmpcOptions &options, double deadlineS, LocalPlanResult &result,
                                              NmpcCycle &cycle)
{
    const LocalPlannerSettings &s = settings_;
    const auto started = Clock::now();
    std::optional<Path> candidate;
    for (int round = 0; round <= options.maxPredictionRounds; ++round)
    {
        const NmpcProblemSpec full = buildProblem(ctx, options);
        const NmpcProblem problem(full);
        if (round == 0)
        {
            cycle.intervals = problem.intervals();
            cycle.constraints = problem.numConstraints();
            cycle.obstaclesConsidered = static_cast<int>(full.obstacles.size());
            if (full.perception)
            {
                for (const auto &poi : ctx.pointsOfInterest)
                    if ((poi.point - full.perception->point).norm() < 1e-12)
                        result.perceptionTarget = poi.index;
            }
            lastContext_ = ctx;
        }
        candidate.reset();
        if (problem.intervals() == 1)
        {
            candidate = Path{ctx.start, ctx.end};
            cycle.closedForm = true;
        }
        else if (options.closedForm && !full.perception && !full.disturbance && !full.follow)
        {
            const Path straight = straightPath(ctx.start, ctx.end, problem.intervals());
            const std::vector<double> x = problem.variablesFor(straight);
            if (problem.maxViolation(x.data()) <= kClosedFormTolerance)
            {
                candidate = straight;
                cycle.closedForm = true;
            }
            else if (ctx.turning)
            {
                // A finned vehicle's way round (turnFromHeading) that meets every row is taken as it
                // is: feasible, if not the shortest (the solver on such a route is slow to converge).
                const std::vector<double> y = problem.variablesFor(full.initialGuess);
                if (problem.maxViolation(y.data()) <= kClosedFormTolerance)
                {
                    candidate = full.initialGuess;
                    cycle.closedForm = true;
                }
            }
        }
        if (!candidate)
        {
            // Lazy constraints: start with what is near its bound, add what the solution breaks.
            NmpcProblemSpec active =
                options.lazyConstraints ? activeSubset(full, full.initialGuess, options.activationDistance) : full;
            const int lazyRounds = options.lazyConstraints ? options.maxLazyRounds : 0;
            for (int lazy = 0; lazy <= lazyRounds; ++lazy)
            {
                const NmpcProblem subproblem(active);
                SolveOptions solve = options.solve;
                solve.wallTimeLimitS = std::max(1e-3, deadlineS - secondsSince(started));
                solve.warmStart = (options.warmStart && ctx.warm) || lazy > 0;
                const SolveReport report = solver_->solve(subproblem, solve);
                ++result.solves;
                result.iterations += report.iterations;
                result.solverFallbacks += report.fellBack ? 1 : 0;
                cycle.solverStatus = report.status;
                cycle.backendStatus = report.backendStatus;
                cycle.closedForm = false;
                if (!report.hasFeasiblePoint(kFeasibleTolerance))
                {
                    result.reason = std::string("solver: ") + toString(report.status) +
                                    (report.backendStatus.empty() ? "" : " (" + report.backendStatus + ")");
                    return std::nullopt;
                }
                candidate = subproblem.states(report.x.data());
                if (!options.lazyConstraints)
                    break;
                if (addViolated(full, *candidate, options.activationDistance, active) == 0)
                    break;
                active.initialGuess = *candidate;
                if (lazy == lazyRounds)
                {
                    result.reason = "constraints still violated after lazy rounds";
                    return std::nullopt;
                }
            }
            if (problem.maxViolation(problem.variablesFor(*candidate).data()) > kAcceptedViolation)
            {
                // The whole NLP must hold (the slack of active perception excepted: variablesFor sets it).
                result.reason = "the solution violates the NLP";
                return std::nullopt;
            }
        }
        if (round == options.maxPredictionRounds || request.movingObstacles.empty())
            break;
        // Collision prediction along the optimised path (thesis Section 16).
        const double duration = pathLength(*candidate) / s.speed;
        const auto collisions =
            predictCollisionsAlongPath(*candidate, request.time, s.speed, request.movingObstacles, s.vehicleRadius,
                                       s.movingObstacleMargin, kPredictionTimeStep, duration);
        bool added = false;
        for (const PredictedCollision &c : collisions)
        {
            const bool known = std::any_of(ctx.predicted.begin(), ctx.predicted.end(),
                                           [&](const NlpObstacle &o) {
                                               return o.source == -(1 + c.obstacleId) &&
                                                      (o.center - c.obstaclePosition).norm() < kSameConflictDistance;
                                           });
            if (known)
                continue;
            NlpObstacle sphere;
            sphere.center = c.obstaclePosition;
            sphere.keepOut = c.obstacleRadius + s.movingObstacleMargin;
            sphere.source = -(1 + c.obstacleId);
            ctx.predicted.push_back(sphere);
            result.predictedCollisions.push_back(c);
            added = true;
        }
        if (!added)
            break;
        ctx.route = *candidate;
        ctx.warm = true;
    }
    return candidate;
}

void NmpcPlanner::remember(const LocalPlanResult &result)
{
    if (result.path.size() >= 2)
        previous_ = result.path;
    // A solution warm-starts the next cycle; after a failed solve the next one starts cold.
    warmStartValid_ = !result.isFallback();
}

LocalPlanResult NmpcPlanner::solve(const LocalPlanRequest &given)
{
    const auto started = Clock::now();
    // The moving obstacles as every part of the cycle keeps clear of them: their radii larger by
    // the speed margin.
    std::optional<LocalPlanRequest> widened;
    if (options_.speedMargin > 0.0 && !given.movingObstacles.empty())
        widened = withSpeedMargin(given, options_.speedMargin, options_.speedMarginCap);
    const LocalPlanRequest &request = widened ? *widened : given;
    const LocalPlannerSettings &s = settings_;
    LocalPlanResult result;
    cycle_ = NmpcCycle{};
    const auto finish = [&](LocalPlanStatus status, Path path)
    {
        result.status = status;
        result.path = std::move(path);
        result.planningTimeS = secondsSince(started);
        remember(result);
        return result;
    };

    if (reference_.empty())
        setReference({request.position});
    // The dynamic model flies each plan at the ground speed the current allows; prediction,
    // the checks and the vehicle all use it (LocalPlanResult::speed).
    settings_.speed = groundSpeedFor(request);
    if (request.speedLimit && *request.speedLimit > 0.0)
        settings_.speed = std::min(settings_.speed, *request.speedLimit);
    result.speed = settings_.speed;
    // What the NLP, the prediction, the station look-ahead and the evade keep clear of: the
    // obstacles' radii grown with the look-ahead (the plan checks keep `request`'s).
    std::optional<LocalPlanRequest> spread;
    if (options_.predictionSpread > 0.0 && !request.movingObstacles.empty())
        spread = withPredictionSpread(request, options_.predictionSpread, options_.predictionSpreadCap);
    const LocalPlanRequest &planning = spread ? *spread : request;
    HorizonContext ctx = prepareHorizon(planning, result);
    const auto evadeWith = [&](const Evasion &e, LocalPlanStatus status)
    {
        result.speed = e.speed;
        return finish(status, e.path);
    };

    // A finned vehicle flying its way round to the reference's end (turnFromHeading) makes no
    // progress along the reference for up to a circle (40 s for a REMUS 100 at 1.2 m/s): the
    // stuck rule's 8 s replanned it off its way round again and again, and gave the goal up after
    // eight (the built-in mission flown by a REMUS 100 took 331.8 s so). It waits while the vehicle
    // keeps to one of its first kMaxWaysRound ways round to this end.
    if (turningAdvanced_ && waysRound_ <= kMaxWaysRound) // advanced: on a way round, so one was counted
        progressMonitor_.progressed(request.time);
    turningAdvanced_ = false;
    result.stuck = progressMonitor_.update(progress_, request.time, s.stuckTime);

    const Path hold{request.position};
    // Holding position (at the end of the reference, or within a step of it: a goal, station
    // keeping): when something will come by within the station look-ahead, step aside now, to
    // where more clearance is predicted over that look-ahead than holding has.
    if (options_.stationLookahead > s.commitTime &&
        (ctx.intervals == 0 || (reference_.length() - progress_ < s.step && pathLength(ctx.route) < s.step)))
    {
        const auto clearanceOf = [&](const Path &p, double speed)
        {
            return predictedClearance(p, request.time, speed, planning.movingObstacles, s.vehicleRadius,
                                      kPredictionTimeStep, options_.stationLookahead);
        };
        const double holding = clearanceOf(hold, s.speed);
        if (holding < s.movingObstacleMargin)
            if (const auto e = evade(planning, request); e && e->safe && clearanceOf(e->path, e->speed) > holding)
            {
                result.reason = fmt::format("stepping aside: holding is predicted {:.2f} m from a moving "
                                            "obstacle within {:g} s",
                                            holding, options_.stationLookahead);
                return evadeWith(*e, LocalPlanStatus::Evade);
            }
    }
    if (ctx.intervals == 0)
    {
        // At the end of the reference (the goal, or station keeping after the last one):
        // stay, unless something is predicted to come at the vehicle.
        cycle_.closedForm = true;
        const PlanCheckResult check = checkPlan(*world_, hold, request, s);
        if (check.ok())
            return finish(LocalPlanStatus::ClosedForm, hold);
        result.reason = "holding at the goal is not safe: " + check.reason;
        if (const auto e = evade(planning, request))
            return evadeWith(*e, e->safe ? LocalPlanStatus::Evade : LocalPlanStatus::Failed);
        return finish(LocalPlanStatus::Failed, hold);
    }

    // Recovery: a fallback or a disturbance left the vehicle inside the safety margin (the
    // NLP's plans never do); step out along the clearance gradient first.
    const double clearanceNow =
        world_->clearance(request.position, s.vehicleRadius, 0.0, environment::kScopeNet | environment::kScopeStatic)
            .clearance;
    if (clearanceNow < s.safetyMargin - 1e-6)
    {
        if (const auto escape = escapePath(*world_, request.position, s.vehicleRadius, s.safetyMargin, s.step))
        {
            const PlanCheckResult check = checkPlan(*world_, *escape, request, s);
            if (check.ok())
            {
                result.reason = fmt::format("recovering clearance: {:.3f} m, less than the safety margin {:.3f} m",
                                            clearanceNow, s.safetyMargin);
                return finish(LocalPlanStatus::Evade, *escape);
            }
        }
    }

    const double period = s.cyclePeriod();
    // Deterministic runs: no deadline that machine load could trip; iterations bound the work.
    const double unbounded = 3600.0;
    const double mainBudget = s.deterministic ? unbounded : s.solverTimeFraction * period;
    std::optional<Path> candidate = solveHorizon(ctx, planning, options_, mainBudget, result, cycle_);
    if (candidate)
    {
        const PlanCheckResult check = checkPlan(*world_, *candidate, request, s);
        if (check.ok())
        {
            LocalPlanStatus status = LocalPlanStatus::Optimal;
            if (cycle_.closedForm)
                status = LocalPlanStatus::ClosedForm;
            else if (!cycle_.solverStatus || !isConverged(*cycle_.solverStatus))
                status = LocalPlanStatus::Feasible;
            return finish(status, *candidate);
        }
        result.reason = "optimised path rejected: " + check.reason;
    }
    if (!options_.fallbacks)
        return finish(LocalPlanStatus::Failed, hold);

    // Fallback chain.
    if (previous_ && previous_->size() >= 2)
    {
        const Polyline before(*previous_);
        Path shifted = before.between(before.project(request.position, 0.0, before.length()), before.length());
        shifted.front() = request.position;
        if (pathLength(shifted) > 1e-3 && checkPlan(*world_, shifted, request, s).ok())
            return finish(LocalPlanStatus::PreviousPlan, shifted);
    }
    if (ctx.warm || options_.closedForm)
    {
        NmpcOptions cold = options_;
        cold.warmStart = false;
        cold.closedForm = false;
        HorizonContext coldContext = ctx;
        coldContext.warm = false;
        LocalPlanResult coldResult;
        NmpcCycle coldCycle;
        const double budget = s.deterministic ? unbounded : std::max(1e-3, 0.9 * period - secondsSince(started));
        if (const auto coldPath = solveHorizon(coldContext, planning, cold, budget, coldResult, coldCycle))
        {
            result.solves += coldResult.solves;
            result.iterations += coldResult.iterations;
            if (checkPlan(*world_, *coldPath, request, s).ok())
                return finish(LocalPlanStatus::ColdResolve, *coldPath);
        }
        else
        {
            result.solves += coldResult.solves;
            result.iterations += coldResult.iterations;
        }
    }
    {
        // The global path ahead, up to the first corner the vehicle cannot take at speed (the
        // global planner knows no turn limit): it stops there, and turns at rest.
        Path segment{request.position};
        const Path ahead = reference_.between(progress_, progress_ + s.horizon * s.step);
        for (const Vec3 &p : ahead)
        {
            if ((p - segment.back()).norm() <= 1e-6)
                continue;
            segment.push_back(p);
            if (!limitViolation(segment, request.heading, s).empty())
            {
                segment.pop_back();
                break;
            }
        }
        if (segment.size() >= 2 && checkPlan(*world_, segment, request, s).ok())
            return finish(LocalPlanStatus::GlobalSegment, segment);
    }
    // The end of every fallback chain (LocalPlanner::holdOrEvade), evading at the speed the
    // current allows each way.
    if (checkPlan(*world_, hold, request, s).ok())
        return finish(LocalPlanStatus::Hold, hold);
    if (const auto e = evade(planning, request))
    {
        if (!e->safe)
            result.reason += "; no motion predicted safe: " + e->reason;
        return evadeWith(*e, e->safe ? LocalPlanStatus::Evade : LocalPlanStatus::Failed);
    }
    result.reason += "; no statically free motion";
    return finish(LocalPlanStatus::Failed, hold);
}

} // namespace auvplan::local
