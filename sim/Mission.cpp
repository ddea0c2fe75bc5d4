#include "sim/Mission.h"

#include "fish/Ring.h"
#include "local/ActivePerception.h"
#include "local/PlanCheck.h"
#include "planners/Planners.h"
#include "sim/DynamicVehicle.h"
#include "sim/FlightCheck.h"
#include "sim/Inspection.h"
#include "sim/NetBelief.h"
#include "sim/Observer.h"
#include "sim/Scoring.h"
#include "sim/VehicleModel.h"
#include "verify/SafetyCheck.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace auvplan::mission
{
namespace
{
using Clock = std::chrono::steady_clock;

/// Deterministic runs: the global planner's iteration limit (convergence ends most plans far
/// sooner; RRT* failing to reach a goal in a generated sea scenario made 100,000 iterations in
/// 6.0 s on a core of the 2-core development machine, so this is about 9 s of it there), and a
/// wall-clock safety net far above that, so that the machine's load cannot decide a plan (a
/// planner that counts no iterations stops on the net).
constexpr std::size_t kDeterministicGlobalIterations = 150000;
constexpr double kDeterministicGlobalLimitS = 60.0;
/// Global replans per leg before the goal is given up.
constexpr int kMaxGlobalReplans = 8;
/// Share of the speed a vehicle can hold through the water that holding station may need: the
/// rest is for gusts and the controller (the NMPC's water_speed_use default).
constexpr double kShelterUse = 0.9;
/// Depth step of the search for water a vehicle can hold its position in (m).
constexpr double kShelterDepthStep = 0.5;
/// The current forecast is sampled this often over a leg or a stay (s).
constexpr double kForecastSampleS = 30.0;
/// Currents closer than this (m/s) are the same water to the shelter search.
constexpr double kShelterGain = 0.02;

/// How far along the sweep ahead of its last sweep point a vehicle's position is looked for (m):
/// more than it flies between two steps, less than the way round a pass (the bottom of a pass
/// and the bottom's first arc can be a metre apart and 16 m apart along the sweep).
constexpr double kSweepWindowM = 3.0;
/// A vehicle is following the net (its standoff error counts) from the first time it is this
/// close to a pass of its sweep after the transit or a link (m): the transit ends within the
/// goal tolerance of the sweep's start, and a link's end is approached across.
constexpr double kOnSweepDistance = 0.2;
/// Sweep points skipped ahead when a stuck vehicle is rerouted back onto its sweep.
constexpr std::size_t kSweepSkip = 6;

/// The flight check of a finned vehicle's plans (FlightCheck.h): its expected flight is
/// sampled this often (s) ...
constexpr double kFlightSampleS = 0.1;
/// ... over this commit time (s; several planning cycles) ...
constexpr double kFlightCommitS = 1.0;
/// ... and then over the time half its full-rudder circle takes at its cruise speed and this
/// much more (s) along an escape turn: it can still turn away from what lies ahead.
constexpr double kFlightExtraS = 1.0;
/// Its flights are judged against the moving obstacles over this long from now (s), not the
/// planners' commit time (2 s): a torpedo cannot stop and needs longer to get out of the way
/// (random_100009 of the REMUS campaign: a 1.1 m/s school caught two of them); over the whole
/// flight (13 s) the predictions of where they go weigh on every choice (docs/vehicle-models.md).
constexpr double kFlightMovingS = 5.0;
/// Its flights keep this many standard deviations of its navigation's error more from
/// obstacles and the net than the plan check asks of a path.
constexpr double kFlightNavigationSigmas = 2.0;
/// Its escape turns: arcs of these multiples of the full-rudder radius to either side ...
constexpr std::array<double, 2> kEscapeRadii{1.15, 2.0};
/// ... and straight on, level and climbing or diving at this share of its climb limit.
constexpr double kEscapeClimbShare = 0.5;
/// The climb of an escape when the scenario sets no climb limit (rad).
constexpr double kEscapeClimb = 15.0 * M_PI / 180.0;
/// When no escape at the cruise speed is safe and one fails on the moving obstacles alone, the
/// escapes are tried at the fastest it can go through the water, then at this share of the
/// cruise speed (never below kEscapeSlowest): a torpedo cannot stop, but it can get ahead of, or
/// fall behind, what crosses its way (random_100009 of the REMUS campaign: a loitering
/// torpedo's turns all met a 1.1 m/s school).
constexpr double kEscapeSlowShare = 0.5;
/// m/s through the water: the slowest escape (the tracking controller's fins steer down to 0.5).
constexpr double kEscapeSlowest = 0.6;
/// m a finned vehicle's plan goes on past its goal beyond its braking distance (flyThroughGoal).
constexpr double kThroughGoalExtraM = 1.0;
/// The step of the start headings a finned vehicle tries (rad; chooseStartHeading).
constexpr double kStartHeadingStep = 15.0 * M_PI / 180.0;
/// A finned vehicle done with its goals loiters on a level circle (loiterCircle) of the first of
/// these multiples of its full-rudder radius that fits (the NLP's fin rows turn no tighter than
/// 1 / fin_use = 1.43 times it) ...
constexpr std::array<double, 2> kLoiterRadii{2.0, 1.6};
/// ... whose every point, and the way onto it, keeps this much (m) more than the safety margin
/// and twice the navigation noise from obstacles, the net and the bounds ...
constexpr double kLoiterRoom = 1.0;
/// ... its centre the nearest such to the circle it would fly on from its heading, searched this
/// far (m) on a grid of kLoiterGrid (m).
constexpr double kLoiterSearch = 25.0;
constexpr double kLoiterGrid = 1.0;

/// Where a vehicle is with its coverage sweep (planner.inspection: coverage).
enum class SweepPhase
{
    None,    ///< no sweep (another inspection, or it ended)
    Transit, ///< on its way to the sweep's first point
    Sweep,   ///< flying the sweep, following the net
};

/// "[1.00, 2.00, 3.00]" (two decimals in events and failures).
std::string formatPoint(const Vec3 &p)
{
    return environment::formatPoint(p, 2);
}
/// One vehicle during the run.
struct VehicleRun
{
    const VehicleSpec *spec{nullptr};
    std::size_t index{0};
    std::unique_ptr<global::GlobalPlanner> globalPlanner;
    std::unique_ptr<local::LocalPlanner> localPlanner;
    local::LocalPlannerSettings settings;
    double atRestStep{1e-9}; ///< m: a simulation step no longer than this is nearly at rest (requestAt)
    VehicleOutcome outcome;
    environment::WorldPtr world;        ///< what its planners see: the truth, or its belief of the net
    std::optional<NetBelief> netBelief; ///< world.cage.net.belief: current_estimate, with a deforming net
    double beliefLoss{0.0};             ///< the share of the cage its belief gives up now
    double beliefSince{0.0};            ///< since when
    double beliefLossSeconds{0.0};      ///< that share integrated over the time before
    double beliefLossMax{0.0};          ///< the largest share it gave up
    int beliefCycles{0};                ///< planning cycles with its belief
    int beliefMisses{0};                ///< of those, with the true speed outside the belief

    std::unique_ptr<VehicleModel> vehicle;     ///< the simulated vehicle, flying its current local plan
    Vec3 position{Vec3::Zero()};               ///< the vehicle's true position after the last step
    Vec3 believed{Vec3::Zero()};               ///< where it believes it is (its navigation): what it plans from
    std::optional<NavigationError> navigation; ///< the error of its navigation (none: exact)
    local::Polyline flown;                     ///< the plan it flies (for the tracking error)
    std::optional<double> holdSpeed;           ///< m/s through the water it can hold (dynamic models)
    /// m: a finned vehicle's full-rudder turning circle at its cruise speed; with it, every plan
    /// is judged by the flight the vehicle expects to make of it (checkFlight)
    std::optional<double> turningRadius;
    bool flightUnsafe{false};                            ///< its flight check found no safe flight in its last cycle
    std::optional<DynamicVehicleOptions> dynamicOptions; ///< what its DynamicVehicle was made with
    double trackingSquares{0.0};                         ///< sum of squared tracking errors over the steps
    long trackingSamples{0};
    Vec3 lastStep{Vec3::Zero()}; ///< movement of the last simulation step
    std::size_t leg{0};
    bool done{false};
    std::optional<Vec3> shelter; ///< water it can hold its position in, on its way there (done, not finished)
    double shelterUntil{0.0};    ///< when it gives up getting there
    double shelterRouted{0.0};   ///< when its route there was last planned
    double nextPlanTime{0.0};
    int cycle{0};
    int replansThisLeg{0};
    double legStartTime{0.0};
    std::vector<Viewpoint> legViewpoints; ///< still to visit on this leg
    std::set<int> lastPredicted;          ///< obstacle ids predicted in the last cycle
    std::optional<int> lastPerception;    ///< point of interest the last plan was pulled to
    std::set<int> skippedPois;            ///< points given up on this leg (the vehicle got stuck on them)
    // Coverage (planner.inspection: coverage): the sweep it flies before its goals.
    SweepPhase sweepPhase{SweepPhase::None};
    std::vector<Vec3> sweep;        ///< the sweep, runs joined by links
    std::vector<char> sweepOnNet;   ///< per sweep point: on a wall pass (1), over the bottom (2), a link (0)
    std::vector<double> sweepTilts; ///< per sweep point: the camera's tilt down to its aim (rad; links: 0)
    std::size_t sweepIndex{0};      ///< the sweep point it was last nearest to
    bool following{false};          ///< it has come within kOnSweepDistance of the sweep
    int sweepReplans{0};
    double sweepEnded{0.0};
};

class MissionRunner
{
public:
    MissionRunner(const Scenario &scenario, const MissionOptions &options)
      : scenario_(scenario)
      , options_(options)
      , world_(*scenario.world)
      , planningWorld_(scenario.world)
    {
        if (world_.description().current)
            current_.emplace(*world_.description().current);
        if (world_.netDeforms() && world_.cage()->net->belief == environment::NetBeliefMode::CurrentEstimate)
            beliefPerVehicle_ = true; // each vehicle plans on its own net (createVehicles, refreshBelief)
        else if (world_.netDeforms())
        {
            // Every planner keeps to the net's envelope over the mission (World.h, NetView); the
            // truth (world_) changes with the current and is what the independent check uses.
            environment::WorldDescription belief = world_.description();
            belief.netView = environment::NetView::Envelope;
            belief.netEnvelopeSpanS = scenario.limits.timeS;
            planningWorld_ = environment::World::create(std::move(belief));
        }
    }

    MissionResult run()
    {
        const auto started = Clock::now();
        result_.scenario = scenario_.name;
        result_.seed = options_.seed.value_or(scenario_.planner.global.seed);
        result_.globalPlanner =
            options_.globalPlanner.empty() ? scenario_.planner.global.algorithm : options_.globalPlanner;
        result_.localPlanner =
            options_.localPlanner.empty() ? scenario_.planner.local.algorithm : options_.localPlanner;
        if (const std::string why = options_.validate(); !why.empty())
        {
            fail(FailureReason::InvalidInput, "invalid mission options: " + why);
            return std::move(result_);
        }
        if (!createVehicles())
            return std::move(result_);
        if (scenario_.sensors)
        {
            SensorModel sensors;
            sensors.range = scenario_.sensors->range;
            sensors.positionNoise = scenario_.sensors->positionNoise;
            sensors.rateHz = scenario_.sensors->rateHz;
            sensors.seed = result_.seed * 6364136223846793005ull + 1442695040888963407ull;
            sensors.coordinatedTurn = scenario_.planner.prediction == Prediction::CoordinatedTurn ||
                                      scenario_.planner.prediction == Prediction::Periodic;
            sensors.periodic = scenario_.planner.prediction == Prediction::Periodic;
            observer_ = std::make_unique<SensorObserver>(world_, sensors, vehicles_.size());
        }
        else
            observer_ = std::make_unique<ExactObserver>(world_, options_.simulationStep, scenario_.planner.prediction);

        if (scenario_.fish && world_.cage())
        {
            school_ = std::make_unique<fish::School>(*scenario_.fish, *world_.cage(), current_ ? &*current_ : nullptr,
                                                     result_.seed * 2862933555777941757ull + 3037000493ull);
            // Vehicles have been in the cage before the run starts: the fish are not in them
            // (they keep the reaction distance, or a body length beyond the largest vehicle).
            std::vector<Vec3> starts;
            double largest = 0.0;
            for (const VehicleRun &v : vehicles_)
            {
                starts.push_back(v.position);
                largest = std::max(largest, v.spec->radius);
            }
            school_->startAwayFrom(starts,
                                   std::max(scenario_.fish->reactionDistance, largest + scenario_.fish->bodyLength));
            if (world_.netDeforms()) // the fish swim in the true net, as it is at each time
                school_->followNet([this](double time) { return world_.netShape(time); });
            FishOutcome f;
            f.count = scenario_.fish->count;
            f.contactsAllowed = scenario_.fish->allowContacts;
            f.stride = std::max(1, (f.count + kFishRecorded - 1) / kFishRecorded);
            result_.fish = f;
            recordFish(0.0, 0);
        }

        if (world_.netDeforms())
        {
            result_.net = NetOutcome{};
            result_.net->belief = world_.cage()->net->belief;
            result_.net->calibration = world_.cage()->net->calibration;
            if (!beliefPerVehicle_)
                result_.net->plannedLossMax = result_.net->plannedLossMean = volumeLoss(*planningWorld_);
            recordNet(0.0);
        }

        const InspectionPlan inspection = planInspection(
            scenario_,
            planners::globalPlanners().capabilities(result_.globalPlanner).has(Capability::FollowsViaPoints));
        result_.unreachablePois = inspection.unreachable;
        for (const int k : inspection.unreachable)
            event(0.0, "", EventType::PoiUnreachable, fmt::format("point of interest {} has no free viewpoint", k));
        inspection_ = inspection;
        if (scenario_.planner.inspection == Inspection::Coverage && world_.cage())
            planCoverage();

        for (VehicleRun &v : vehicles_)
        {
            v.outcome.trajectory.push_back({0.0, v.position});
            if (const auto state = v.vehicle->state())
                v.outcome.states.push_back(*state);
        }
        observer_->sense(0.0, truth());
        for (VehicleRun &v : vehicles_)
            startLeg(v, 0.0);
        observePointsOfInterest(0.0);

        const double dt = options_.simulationStep;
        const double limit = scenario_.limits.timeS;
        double t = 0.0;
        const auto finished = [&] {
            return std::all_of(vehicles_.begin(), vehicles_.end(),
                               [](const VehicleRun &v) { return v.done && !v.shelter; });
        };
        const bool somethingMoves = !world_.movingObstacles().empty() || vehicles_.size() > 1;
        long step = 0;
        while (!finished() && t < limit - 1e-9)
        {
            for (VehicleRun &v : vehicles_)
                if ((!v.done || v.shelter || somethingMoves) && t >= v.nextPlanTime - 1e-9)
                    planCycle(v, t);
            ++step;
            const double next = std::min(limit, step * dt);
            for (VehicleRun &v : vehicles_)
                move(v, t, next - t);
            t = next;
            for (VehicleRun &v : vehicles_)
                record(v, t);
            if (school_)
                stepFish(t, dt, (step - 1) % kFishSteps == 0 ? kFishSteps * dt : 0.0);
            if (result_.net && std::floor(t + 1e-9) > std::floor(t - dt + 1e-9)) // a whole second passed
                recordNet(t);
            observer_->sense(t, truth());
            observePointsOfInterest(t);
            if (coverage_ && t >= nextFrame_ - 1e-9)
            {
                observeNet(t);
                nextFrame_ += 1.0 / scenario_.planner.coverage.frameRateHz;
            }
            for (VehicleRun &v : vehicles_)
                checkGoal(v, t);
        }
        result_.simulatedTime = t;
        if (coverage_)
            finishCoverage(t);
        for (VehicleRun &v : vehicles_)
        {
            for (std::size_t g = v.leg; g < v.outcome.goals.size() && !v.done; ++g)
            {
                GoalOutcome &goal = v.outcome.goals[g];
                if (!goal.reached && goal.reason == FailureReason::None)
                {
                    goal.reason = FailureReason::TimeLimit;
                    goal.detail = fmt::format("mission time limit ({:g} s) reached", limit);
                    goal.time = t;
                    event(t, v.outcome.name, EventType::GoalFailed, fmt::format("goal {}: {}", g, goal.detail));
                }
            }
            if (!v.done)
                v.outcome.duration = t;
            if (v.trackingSamples > 0)
                v.outcome.trackingErrorRms = std::sqrt(v.trackingSquares / static_cast<double>(v.trackingSamples));
            v.outcome.energyJ = v.vehicle->energy();
            v.outcome.currentEstimate = v.vehicle->currentEstimate();
            finishBelief(v, t);
        }
        // The independent check, against the true world and the other vehicles, then the verdict.
        std::vector<VehicleTrack> tracks;
        for (const VehicleRun &v : vehicles_)
            tracks.push_back({v.outcome.name, v.spec->radius, &v.outcome.trajectory,
                              motionLimitsFor(scenario_, *v.spec, options_.simulationStep)});
        const std::vector<SafetyReport> safety = checkTrajectories(world_, tracks, options_.safetySubStep);
        std::vector<VehicleOutcome> outcomes;
        for (VehicleRun &v : vehicles_)
            outcomes.push_back(std::move(v.outcome));
        scoreRun(result_, std::move(outcomes), safety);
        result_.wallTime = std::chrono::duration<double>(Clock::now() - started).count();
        return std::move(result_);
    }

private:
    bool createVehicles()
    {
        for (std::size_t i = 0; i < scenario_.vehicles.size(); ++i)
        {
            VehicleRun v;
            v.spec = &scenario_.vehicles[i];
            v.index = i;
            v.position = v.spec->start;
            if (!createVehicleModel(v))
                return false;
            v.believed = v.vehicle->believedPosition();
            v.outcome.name = v.spec->name;
            v.outcome.radius = v.spec->radius;
            for (const Vec3 &g : v.spec->goals)
                v.outcome.goals.push_back({g, false, 0.0, FailureReason::None, ""});
            startBelief(v);
            std::string error;
            v.globalPlanner = planners::globalPlanners().create(result_.globalPlanner, v.world, &error);
            if (!v.globalPlanner)
            {
                fail(FailureReason::InvalidInput, error);
                return false;
            }
            const PlannerOptions &globalOptions = scenario_.planner.global.options;
            if (const auto problems = planners::globalPlanners().optionProblems(result_.globalPlanner, globalOptions);
                !problems.empty())
            {
                fail(FailureReason::InvalidInput,
                     fmt::format("invalid options for global planner {}: {}: {}", result_.globalPlanner,
                                 problems.front().key, problems.front().message));
                return false;
            }
            if (!globalOptions.empty()) // else the planner keeps the options it was registered with
                v.globalPlanner->configure(globalOptions);
            v.settings = localSettingsFor(scenario_, *v.spec);
            v.settings.deterministic = options_.deterministic;
            // Nearly at rest: half the share of its speed limit the independent check judges turns
            // from (kMovingStepFraction), so that a vehicle turning as it sets off has turned
            // before it is judged.
            v.atRestStep =
                std::max(0.5 * kMovingStepFraction *
                             motionLimitsFor(scenario_, *v.spec, options_.simulationStep).speed.value_or(0.0) *
                             options_.simulationStep,
                         1e-9);
            if (const std::string why = v.settings.validate(); !why.empty())
            {
                fail(FailureReason::InvalidInput, "invalid local planner settings: " + why);
                return false;
            }
            if (!options_.localPlannerFactory)
            {
                const auto problems =
                    planners::localPlanners().optionProblems(result_.localPlanner, v.settings.options);
                if (!problems.empty())
                {
                    fail(FailureReason::InvalidInput,
                         fmt::format("invalid options for local planner {}: {}: {}", result_.localPlanner,
                                     problems.front().key, problems.front().message));
                    return false;
                }
            }
            if (v.turningRadius)
                chooseStartHeading(v);
            v.localPlanner = options_.localPlannerFactory
                                 ? options_.localPlannerFactory(v.world, v.settings)
                                 : planners::localPlanners().create(result_.localPlanner, v.world, v.settings, &error);
            if (!v.localPlanner)
            {
                fail(FailureReason::InvalidInput, error.empty() ? "the local planner factory made no planner" : error);
                return false;
            }
            vehicles_.push_back(std::move(v));
        }
        return true;
    }

    /// The world @p v's planners start with: the shared one, or its own belief of the net at t = 0.
    void startBelief(VehicleRun &v)
    {
        v.world = planningWorld_;
        if (!beliefPerVehicle_)
            return;
        NetBeliefSettings settings;
        if (v.vehicle->currentEstimate())
        {
            CurrentEstimator estimator; // the vehicle's (createVehicleModel)
            estimator.noise = scenario_.sensors ? scenario_.sensors->dvlNoise : 0.0;
            settings.estimateError = currentEstimateError(estimator, world_.description().current->gaussMarkov,
                                                          1.0 / scenario_.planner.rateHz);
        }
        v.netBelief.emplace(scenario_.world, *current_, settings);
        v.netBelief->update(0.0, v.vehicle->currentEstimate(), v.believed.z());
        v.world = v.netBelief->world();
        v.beliefLoss = beliefLoss(*v.netBelief);
        v.beliefLossMax = v.beliefLoss;
    }

    /**
     * @p v's belief of the net brought up to @p t (NetBelief::update, from its current estimate
     * now). When it changed, both its planners get the new world before they plan again.
     */
    bool refreshBelief(VehicleRun &v, double t)
    {
        if (!v.netBelief || !v.netBelief->update(t, v.vehicle->currentEstimate(), v.believed.z()))
            return false;
        v.beliefLossSeconds += v.beliefLoss * (t - v.beliefSince);
        v.beliefSince = t;
        v.beliefLoss = beliefLoss(*v.netBelief);
        v.beliefLossMax = std::max(v.beliefLossMax, v.beliefLoss);
        v.world = v.netBelief->world();
        v.globalPlanner->setWorld(v.world);
        v.localPlanner->setWorld(v.world);
        const auto &speed = v.netBelief->estimatedSpeed();
        event(t, v.outcome.name, EventType::NetBelief,
              fmt::format("{}: the net of {:.3f}-{:.3f} m/s, {:.1f} % of the cage given up",
                          speed ? fmt::format("current estimate {:.3f} m/s at the surface", *speed)
                                : std::string("no current estimate: the forecast"),
                          v.netBelief->speeds().low, v.netBelief->speeds().high, 100.0 * v.beliefLoss));
        return true;
    }

    /**
     * Where the rest of @p v's leg route goes into the net @p v now believes in (a description),
     * or nothing. The route was checked against the belief it was planned on; a belief that moved
     * the net can put the rest of it through the net. Only the net changed, so only the net is
     * checked, from where the vehicle is along the route to the goal. A vehicle the net has moved
     * onto is not sent round again for its way out: only a route that goes further in than the
     * vehicle is counts.
     */
    std::string routeThroughBelievedNet(const VehicleRun &v) const
    {
        if (v.done || v.shelter || v.sweepPhase != SweepPhase::None || v.outcome.routes.empty() ||
            v.outcome.routes.back().leg != v.leg)
            return {};
        const local::Polyline route(v.outcome.routes.back().waypoints);
        if (route.points().size() < 2)
            return {};
        const double r = v.spec->radius;
        const local::Path rest = route.between(route.project(v.believed, 0.0, route.length()), route.length());
        const double limit =
            std::min(0.0, v.world->segmentClearance(v.believed, v.believed, r, environment::kScopeNet).clearance) -
            0.01;
        for (std::size_t k = 1; k < rest.size(); ++k)
            if (const double c = v.world->segmentClearance(rest[k - 1], rest[k], r, environment::kScopeNet).clearance;
                c < limit)
                return fmt::format("the net it believes in now comes {:.2f} m into the rest of its route, between "
                                   "[{:.2f}, {:.2f}, {:.2f}] and [{:.2f}, {:.2f}, {:.2f}]",
                                   -c, rest[k - 1].x(), rest[k - 1].y(), rest[k - 1].z(), rest[k].x(), rest[k].y(),
                                   rest[k].z());
        return {};
    }

    /// The share of the cage @p belief gives up (computed once per range of speeds).
    double beliefLoss(const NetBelief &belief)
    {
        const environment::NetSpeedRange &r = belief.speeds();
        const std::pair<long, long> key{std::lround(r.low * 1e4), std::lround(r.high * 1e4)};
        if (const auto found = beliefLosses_.find(key); found != beliefLosses_.end())
            return found->second;
        return beliefLosses_[key] = volumeLoss(*belief.world());
    }

    /// @p v's belief over the run, into its outcome and the run's net.
    void finishBelief(VehicleRun &v, double t)
    {
        if (!v.netBelief)
            return;
        v.beliefLossSeconds += v.beliefLoss * (t - v.beliefSince);
        NetBeliefOutcome b;
        b.rebuilds = v.netBelief->rebuilds();
        b.speeds = v.netBelief->speeds();
        b.lossMean = t > 0.0 ? v.beliefLossSeconds / t : v.beliefLoss;
        b.lossMax = v.beliefLossMax;
        b.cycles = v.beliefCycles;
        b.truthOutside = v.beliefMisses;
        v.outcome.netBelief = b;
        NetOutcome &n = *result_.net;
        n.plannedLossMax = std::max(n.plannedLossMax, b.lossMax);
        n.plannedLossMean += b.lossMean / static_cast<double>(vehicles_.size());
    }

    /// The simulated vehicle of @p v (kinematic or dynamic) and its navigation.
    bool createVehicleModel(VehicleRun &v)
    {
        const VehicleSpec &spec = *v.spec;
        if (scenario_.sensors && scenario_.sensors->navigationNoise > 0.0)
            v.navigation.emplace(scenario_.sensors->navigationNoise, scenario_.sensors->navigationTauS,
                                 result_.seed + 1000003u * (v.index + 1));
        const Vec3 error = navigationError(v);
        v.outcome.model = spec.model.name;
        if (spec.model.kinematic())
        {
            v.vehicle = std::make_unique<KinematicVehicle>(spec.start, spec.speed, error);
            return true;
        }
        v.holdSpeed = spec.model.speedThroughWater();
        DynamicVehicleOptions o;
        o.cruiseSpeed = spec.speed;
        o.maxThrustSpeed = spec.model.maxThrustSpeed;
        o.estimator.noise = scenario_.sensors ? scenario_.sensors->dvlNoise : 0.0;
        o.estimator.seed = result_.seed + 2000003u * (v.index + 1);
        const Vec3 toGoal = spec.goals.front() - spec.start;
        o.initialYaw = toGoal.head<2>().norm() > 1e-6 ? std::atan2(toGoal.y(), toGoal.x()) : 0.0;
        // LOS lookahead: a hover-capable vehicle looks 2 s ahead at the speed each plan is flown
        // at, at least 0.5 m (it cuts corners by less than that; against a current it flies
        // slower than its cruise speed), a torpedo needs room to turn.
        if (spec.model.dynamics->fullyActuated())
        {
            o.lookahead = 0.5;
            o.lookaheadTimeS = 2.0;
        }
        else
            o.lookahead = 6.0;
        // The climb limit holds for the motion, not only the plan: the planners keep 2 degrees
        // inside it (planningClimbAngle), guidance 1 degree (never less steep than the plans).
        if (const auto climb = scenario_.planner.local.maxClimbAngle)
        {
            o.maxClimbAngle = std::max(0.75 * *climb, *climb - 1.0 * M_PI / 180.0);
            o.climbLimit = *climb;
        }
        v.dynamicOptions = o;
        try
        {
            v.vehicle =
                std::make_unique<DynamicVehicle>(*spec.model.dynamics, spec.start, o, current_ ? &*current_ : nullptr);
        }
        catch (const std::invalid_argument &e)
        {
            fail(FailureReason::InvalidInput, fmt::format("vehicle {}: {}", spec.name, e.what()));
            return false;
        }
        v.vehicle->step(0.0, 0.0, error);
        if (!spec.model.dynamics->fullyActuated())
        {
            v.turningRadius = dynamics::fullRudderTurningRadius(*spec.model.dynamics, spec.speed);
            if (v.turningRadius)
                v.outcome.unsafeFlightCycles = 0; // its flights are checked (checkFlight)
        }
        return true;
    }

    /// m a finned vehicle's flights and loiter circle keep from what it could hit for its
    /// navigation's error: kFlightNavigationSigmas of it (none without sensors).
    double navigationAllowance() const
    {
        return scenario_.sensors ? kFlightNavigationSigmas * scenario_.sensors->navigationNoise : 0.0;
    }

    /// What @p v's expected flights must keep at @p request (flightRequirements): they are
    /// predicted where it believes it is, so kFlightNavigationSigmas of its navigation's error
    /// more from what it could hit (the plan check's half margin is less than the error of a
    /// generated scenario's navigation: random_100005 grazed a box so), and the moving obstacles over
    /// kFlightMovingS (or the commit time when longer).
    FlightRequirements flightRequirementsFor(const VehicleRun &v, const local::LocalPlanRequest &request) const
    {
        FlightRequirements required = flightRequirements(*v.world, request, v.settings, navigationAllowance());
        required.movingHorizon = std::max(kFlightMovingS, v.settings.commitTime);
        return required;
    }

    /**
     * A finned vehicle starts at rest heading towards its first goal (a scenario gives no
     * heading). When no escape turn from there is safe (its flight from rest, over kFlightCommitS
     * and half its turning circle, meets the net or an obstacle, or leaves the bounds: a current
     * carries it before its fins bite), it starts at the heading nearest to that, in steps of
     * kStartHeadingStep either way, from which one is; a `start_heading` event says so. When no
     * heading has one, it keeps the first. Moving obstacles are not judged (none is perceived yet).
     */
    void chooseStartHeading(VehicleRun &v)
    {
        const double cruise = v.spec->speed;
        const double durationS = kFlightCommitS + M_PI * *v.turningRadius / cruise + kFlightExtraS;
        local::LocalPlanRequest request;
        request.position = v.believed;
        const FlightRequirements required = flightRequirementsFor(v, request);
        const auto breaks = [&](const Vec3 &a, const Vec3 &b)
        { return breaksStatic(*v.world, a, b, v.settings.vehicleRadius, required); };
        const double first = v.dynamicOptions->initialYaw;
        const int steps = static_cast<int>(std::lround(M_PI / kStartHeadingStep));
        for (int k = 0; k <= 2 * steps - 1; ++k)
        {
            const double yaw = first + ((k + 1) / 2) * kStartHeadingStep * (k % 2 == 1 ? 1.0 : -1.0);
            std::unique_ptr<VehicleModel> candidate;
            if (k > 0)
            {
                DynamicVehicleOptions o = *v.dynamicOptions;
                o.initialYaw = yaw;
                candidate = std::make_unique<DynamicVehicle>(*v.spec->model.dynamics, v.spec->start, o,
                                                             current_ ? &*current_ : nullptr);
                candidate->step(0.0, 0.0, navigationError(v));
            }
            const VehicleModel &vehicle = k > 0 ? *candidate : *v.vehicle;
            for (const local::Path &e : escapesFrom(v, v.believed, yaw, durationS))
            {
                const std::optional<ExpectedFlight> f =
                    vehicle.predictFlight(e, cruise, durationS, kFlightSampleS, nullptr, breaks);
                if (!f || !judgeFlight(*v.world, f->positions, kFlightSampleS, 0.0, required, request, v.settings).safe)
                    continue;
                if (k > 0)
                {
                    v.vehicle = std::move(candidate);
                    v.dynamicOptions->initialYaw = yaw;
                    // Its belief of the net came from the first vehicle's current estimate.
                    startBelief(v);
                    v.globalPlanner->setWorld(v.world);
                    event(0.0, v.spec->name, EventType::StartHeading,
                          fmt::format("{:.0f} degrees to {} of the first goal's heading: from there no escape turn "
                                      "is safe, from here one is",
                                      std::abs(yaw - first) * 180.0 / M_PI, yaw > first ? "starboard" : "port"));
                }
                return;
            }
        }
    }

    /// How far the vehicle's belief of its position is off the truth now.
    Vec3 navigationError(const VehicleRun &v) const
    {
        return (v.navigation ? v.navigation->value() : Vec3::Zero()) + options_.navigationBias;
    }

    /// The truth of every vehicle, for the sensors.
    std::vector<VehicleTruth> truth() const
    {
        std::vector<VehicleTruth> all;
        all.reserve(vehicles_.size());
        for (const VehicleRun &other : vehicles_)
            all.push_back(
                {other.index, other.spec->radius, other.position, &other.outcome.trajectory, navigationError(other)});
        return all;
    }

    /// After a step: the true position, the state, the tracking error.
    void record(VehicleRun &v, double t)
    {
        v.outcome.trajectory.push_back({t, v.position});
        if (const auto state = v.vehicle->state())
            v.outcome.states.push_back(*state);
        const auto &points = v.flown.points();
        const double e = points.size() >= 2
                             ? (v.flown.pointAt(v.flown.project(v.position, 0.0, v.flown.length())) - v.position).norm()
                             : (points.empty() ? 0.0 : (points.front() - v.position).norm());
        v.trackingSquares += e * e;
        ++v.trackingSamples;
        v.outcome.trackingErrorMax = std::max(v.outcome.trackingErrorMax, e);
    }

    void event(double t, const std::string &vehicle, EventType type, const std::string &detail)
    {
        MissionEvent e{t, vehicle, type, detail};
        if (options_.onEvent)
            options_.onEvent(e);
        result_.events.push_back(std::move(e));
    }

    global::PlanRequest requestFor(const VehicleRun &v) const
    {
        global::PlanRequest r;
        r.vehicleRadius = v.spec->radius;
        r.clearance = scenario_.planner.global.clearance;
        r.step = scenario_.planner.step;
        r.maxClimbAngle = planningClimbAngle(scenario_, *v.spec);
        // Deterministic runs: no wall-clock limit may decide a plan; the planners stop on their
        // own rule (first solution or cost convergence), with a generous safety net.
        r.timeLimitS = options_.deterministic
                           ? std::max(scenario_.planner.global.timeLimitS, kDeterministicGlobalLimitS)
                           : scenario_.planner.global.timeLimitS;
        if (options_.deterministic)
            r.iterationLimit = kDeterministicGlobalIterations;
        r.seed = result_.seed + 7919u * v.index + 104729u * static_cast<std::uint64_t>(v.outcome.globalReplans);
        // Fish that do not react (reaction distance 0) cannot be disturbed: nothing to avoid.
        if (const double weight = scenario_.planner.global.disturbanceWeight.value_or(0.0);
            school_ && weight > 0.0 && world_.cage() && scenario_.fish->reactionDistance > 0.0)
        {
            const auto ring = fishRing(v);
            r.costPerMetre = [ring, weight](const Vec3 &p) { return weight * ring->within(p); };
        }
        return r;
    }

    /// Where @p v expects the school it perceives to pass (fish::RingDensity): the fish within
    /// its sensors' range of where it believes it is (all without `sensors`), round the cage's
    /// axis, within the reaction distance (what the disturbance metric counts).
    std::shared_ptr<const fish::RingDensity> fishRing(const VehicleRun &v) const
    {
        const environment::Cage &cage = *world_.cage();
        std::vector<Vec3> seen;
        std::optional<fish::Viewpoint> from;
        if (scenario_.sensors)
            from = fish::Viewpoint{v.believed, scenario_.sensors->range};
        for (const Vec3 &p : school_->positions())
            if (perceives(v, p))
                seen.push_back(p);
        const double reach = scenario_.fish->reactionDistance;
        return std::make_shared<const fish::RingDensity>(seen, Vec3(cage.center.x(), cage.center.y(), 0.0), cage.radius,
                                                         cage.depth, reach, from,
                                                         fish::RingDensity::cellFor(cage.radius, cage.depth));
    }

    /// Plans start -> via -> target, retrying without the extra clearance when the ends are
    /// too close to something for it.
    global::PlanResult planSegment(VehicleRun &v, const Vec3 &from, const Vec3 &to, const std::vector<Vec3> &via,
                                   double timeLimit)
    {
        global::PlanRequest request = requestFor(v);
        request.start = from;
        request.goal = to;
        request.viaPoints = via;
        request.timeLimitS = options_.deterministic ? std::max(timeLimit, kDeterministicGlobalLimitS) : timeLimit;
        global::PlanResult result = v.globalPlanner->plan(request);
        if (!result.usable() && request.clearance > 0.0 &&
            (result.status == global::PlanStatus::InvalidStart || result.status == global::PlanStatus::InvalidGoal ||
             result.status == global::PlanStatus::NoSolution || result.status == global::PlanStatus::Timeout))
        {
            request.clearance = 0.0;
            global::PlanResult retry = v.globalPlanner->plan(request);
            v.outcome.globalPlanningS += retry.planningTimeS;
            if (retry.usable())
            {
                retry.message += " (planned without the extra clearance: " + result.message + ")";
                result = std::move(retry);
            }
        }
        v.outcome.globalPlanningS += result.planningTimeS;
        global::LegPlan record;
        record.vehicle = v.outcome.name;
        record.leg = v.leg;
        record.request = request;
        record.result = result;
        v.outcome.globalPlans.push_back(std::move(record));
        return result;
    }

    /**
     * Where a route of @p v's from @p from can start: there, or, when the net @p v believes in
     * comes closer to it than the global planner's clearance (a belief that moved the net towards
     * the vehicle, its own tracking, or the end of an approximate path to a viewpoint), the
     * nearest point up the net's clearance gradient that keeps that clearance with 0.05 m to
     * spare, at most 3 m off and reached without coming closer to anything than @p from is.
     * @p from itself when there is none, or when it is not the net (the global planner then says
     * why).
     */
    Vec3 routeStart(const VehicleRun &v, const Vec3 &from) const
    {
        constexpr double kStep = 0.05, kReach = 3.0, kSpare = 0.05, kProbe = 0.02, kTolerance = 0.01; // m
        const double need = scenario_.planner.global.clearance;
        const double r = v.spec->radius;
        const unsigned obstacles = environment::kScopeNet | environment::kScopeStatic;
        const double here = v.world->clearance(from, r, 0.0, obstacles).clearance;
        if (here >= need || !v.world->netDeforms() ||
            v.world->clearance(from, r, 0.0, environment::kScopeNet).clearance >= need)
            return from;
        Vec3 p = from;
        for (double moved = 0.0; moved < kReach; moved += kStep)
        {
            const Vec3 gradient = local::clearanceGradient(*v.world, p, r, environment::kScopeNet, kProbe);
            if (gradient.norm() < 1e-9 / (2.0 * kProbe))
                break;
            p += kStep * gradient.normalized();
            if (v.world->clearance(p, r).clearance >= need + kSpare)
                return v.world->segmentClearance(from, p, r, obstacles).clearance >= std::min(here, 0.0) - kTolerance
                           ? p
                           : from;
        }
        return from;
    }

    /// @p route's end, with a step inward first where the net @p v believes in is too close to it
    /// for the global planner (routeStart; the event says so).
    const Vec3 &stepInward(VehicleRun &v, double t, std::vector<Vec3> &route, EventType why)
    {
        const Vec3 from = route.back();
        if (const Vec3 start = routeStart(v, from); start != from)
        {
            route.push_back(start);
            event(t, v.outcome.name, why,
                  fmt::format(
                      "[{:.2f}, {:.2f}, {:.2f}] is {:.3f} m from the net it believes in, less than the global "
                      "planner's clearance {:.3f} m: the route steps {:.2f} m inward first",
                      from.x(), from.y(), from.z(),
                      v.world->clearance(from, v.spec->radius, 0.0, environment::kScopeNet | environment::kScopeStatic)
                          .clearance,
                      scenario_.planner.global.clearance, (start - from).norm()));
        }
        return route.back();
    }

    /// A global path from the vehicle through the leg's remaining viewpoints to its goal.
    bool planLegRoute(VehicleRun &v, double t, EventType why)
    {
        refreshBelief(v, t);
        const Vec3 goal = v.spec->goals[v.leg];
        std::vector<Vec3> route{v.believed};
        const bool waypointRoute =
            planners::globalPlanners().capabilities(result_.globalPlanner).has(Capability::FollowsViaPoints);
        if (waypointRoute)
        {
            const std::vector<Vec3> via = v.leg < v.spec->waypoints.size() && v.outcome.globalReplans == 0
                                              ? v.spec->waypoints[v.leg]
                                              : std::vector<Vec3>{};
            const global::PlanResult r =
                planSegment(v, stepInward(v, t, route, why), goal, via, scenario_.planner.global.timeLimitS);
            if (!r.usable())
                return failGoal(
                    v, t, FailureReason::GlobalPlanningFailed,
                    fmt::format("global planner {}: {}: {}", result_.globalPlanner, toString(r.status), r.message));
            route.insert(route.end(), r.waypoints.begin() + 1, r.waypoints.end());
        }
        else
        {
            std::vector<Viewpoint> kept;
            const double share = scenario_.planner.global.timeLimitS / static_cast<double>(v.legViewpoints.size() + 1);
            for (const Viewpoint &view : v.legViewpoints)
            {
                if (observed_.count(view.poi))
                    continue;
                const global::PlanResult r = planSegment(v, stepInward(v, t, route, why), view.position, {}, share);
                if (!r.usable())
                {
                    event(t, v.outcome.name, EventType::ViewpointSkipped,
                          fmt::format("point of interest {}: {}: {}", view.poi, toString(r.status), r.message));
                    continue;
                }
                route.insert(route.end(), r.waypoints.begin() + 1, r.waypoints.end());
                kept.push_back(view);
            }
            v.legViewpoints = kept;
            const global::PlanResult r = planSegment(v, stepInward(v, t, route, why), goal, {}, share);
            if (!r.usable())
                return failGoal(
                    v, t, FailureReason::GlobalPlanningFailed,
                    fmt::format("global planner {}: {}: {}", result_.globalPlanner, toString(r.status), r.message));
            route.insert(route.end(), r.waypoints.begin() + 1, r.waypoints.end());
        }
        if (const std::string tooStrong = currentTooStrong(v, route, t); !tooStrong.empty())
            return failGoal(v, t, FailureReason::CurrentTooStrong, tooStrong);
        v.localPlanner->setReference(route);
        v.outcome.routes.push_back({v.leg, v.replansThisLeg, t, route});
        holdUntilNextPlan(v, t);
        event(t, v.outcome.name, why,
              fmt::format("leg {}: {} waypoints, {:.1f} m, {} viewpoint(s)", v.leg, route.size(),
                          environment::pathLength(route), v.legViewpoints.size()));
        return true;
    }

    /**
     * Why @p route cannot be flown by @p v, or nothing: the current forecast (the field without
     * its random part: a site's current model) somewhere on it, over the time the leg takes
     * (twice its length at the cruise speed, every 30 s), is at least what the vehicle can hold
     * through the water. Only dynamic vehicles are asked (a kinematic one ignores the water).
     */
    std::string currentTooStrong(const VehicleRun &v, const std::vector<Vec3> &route, double t) const
    {
        if (!v.holdSpeed || !current_)
            return "";
        const double duration = 2.0 * environment::pathLength(route) / v.spec->speed;
        double worst = 0.0;
        Vec3 where = route.front();
        double when = t;
        for (double s = 0.0; s <= duration + 1e-9; s += kForecastSampleS)
            for (std::size_t k = 0; k < route.size(); ++k)
            {
                const Vec3 from = k == 0 ? route[0] : route[k - 1];
                for (int i = 0; i <= 4; ++i) // the waypoints and points between them
                {
                    const Vec3 p = from + (route[k] - from) * (i / 4.0);
                    const double speed = current_->forecast(p, t + s).norm();
                    if (speed > worst)
                    {
                        worst = speed;
                        where = p;
                        when = t + s;
                    }
                }
            }
        if (worst < *v.holdSpeed)
            return "";
        return fmt::format("current {:.2f} m/s at {} ({:.1f} m deep, t = {:.0f} s) exceeds what {} can hold "
                           "({:.2f} m/s through the water)",
                           worst, formatPoint(where), where.z(), when, v.outcome.name, *v.holdSpeed);
    }

    /// The strongest current forecast at @p p over [t, t + span], sampled every kForecastSampleS.
    double worstForecast(const Vec3 &p, double t, double span) const
    {
        double worst = 0.0;
        for (double s = 0.0; s <= span + 1e-9; s += kForecastSampleS)
            worst = std::max(worst, current_->forecast(p, t + s).norm());
        return worst;
    }

    /**
     * A vehicle with nothing left to fly, in water it cannot hold its position in (the current
     * forecast where it is, over the rest of the mission, above kShelterUse of what it can hold
     * through the water), goes to water where it can: the nearest depth below or above it (the
     * site's current model varies with depth and time, not across the cage) whose forecast stays
     * within that, through a route of its global planner, flown by its local planner as usual.
     * When no depth in reach is good enough, it goes to the depth with the weakest current and
     * drifts there as slowly as it can (the event says so). Returns false when it stays.
     */
    bool goToShelter(VehicleRun &v, double t)
    {
        if (!v.holdSpeed || !current_)
            return false;
        const double span = std::max(0.0, scenario_.limits.timeS - t);
        const double limit = kShelterUse * *v.holdSpeed;
        const double here = worstForecast(v.believed, t, span);
        if (here <= limit)
            return false;
        refreshBelief(v, t);
        const environment::Aabb &bounds = world_.bounds();
        const double r = v.spec->radius;
        std::optional<Vec3> best;
        double bestSpeed = std::numeric_limits<double>::infinity();
        bool holdable = false;
        for (double z = bounds.min.z() + r; z <= bounds.max.z() - r + 1e-9; z += kShelterDepthStep)
        {
            const Vec3 p(v.believed.x(), v.believed.y(), z);
            if (v.world->clearance(p, r).clearance < scenario_.planner.global.clearance)
                continue;
            const double speed = worstForecast(p, t, span);
            const bool ok = speed <= limit;
            const bool nearer = best && std::abs(z - v.believed.z()) < std::abs(best->z() - v.believed.z());
            // The nearest holdable depth; until one is found, the weakest water (the nearer of
            // two within kShelterGain of each other).
            const bool weaker = speed < bestSpeed - kShelterGain || (speed < bestSpeed + kShelterGain && nearer);
            if ((ok && (!holdable || nearer)) || (!holdable && !ok && (!best || weaker)))
            {
                best = p;
                bestSpeed = speed;
                holdable = ok;
            }
        }
        // Water no better than here by kShelterGain is not worth the trip.
        if (!best || (*best - v.believed).norm() < scenario_.limits.goalTolerance ||
            (!holdable && bestSpeed > here - kShelterGain))
        {
            event(t, v.outcome.name, EventType::Shelter,
                  fmt::format("current {:.2f} m/s at {:.1f} m exceeds what it can hold ({:.2f} m/s through the "
                              "water) and no depth in reach is weaker: it holds as best it can",
                              here, v.believed.z(), *v.holdSpeed));
            return false;
        }
        if (const std::string why = routeToShelter(v, *best, t); !why.empty())
        {
            event(t, v.outcome.name, EventType::Shelter,
                  fmt::format("current {:.2f} m/s at {:.1f} m exceeds what it can hold; no route to {}: {}", here,
                              v.believed.z(), formatPoint(*best), why));
            return false;
        }
        v.shelter = best;
        // Time to get there at a tenth of the cruise speed, and a minute more.
        v.shelterUntil = t + 60.0 + 10.0 * (*best - v.believed).norm() / v.spec->speed;
        holdUntilNextPlan(v, t);
        event(t, v.outcome.name, EventType::Shelter,
              fmt::format("current {:.2f} m/s at {:.1f} m exceeds what it can hold ({:.2f} m/s through the water): "
                          "going to {} ({:.1f} m deep, current {:.2f} m/s{})",
                          here, v.believed.z(), *v.holdSpeed, formatPoint(*best), best->z(), bestSpeed,
                          holdable ? "" : ", the weakest in reach: it will drift"));
        return true;
    }

    /// The route of its global planner to @p target, as the local planner's reference; else why not.
    std::string routeToShelter(VehicleRun &v, const Vec3 &target, double t)
    {
        const global::PlanResult route = planSegment(v, v.believed, target, {}, scenario_.planner.global.timeLimitS);
        if (!route.usable())
            return fmt::format("{}: {}", toString(route.status), route.message);
        v.localPlanner->setReference(route.waypoints);
        v.shelterRouted = t;
        return "";
    }

    /**
     * On the way to its shelter: arrived at its depth (it holds there), or out of time for it. In
     * water it cannot hold the vehicle drifts off the route, and the shelter is a depth, not a
     * place: every kShelterReroute s, a vehicle carried more than kShelterDrift m off it gets
     * a new route from where it is to that depth.
     */
    void checkShelter(VehicleRun &v, double t)
    {
        constexpr double kShelterReroute = 5.0;
        constexpr double kShelterDrift = 2.0;
        const bool arrived = std::abs(v.believed.z() - v.shelter->z()) <= scenario_.limits.goalTolerance;
        if (!arrived && t < v.shelterUntil)
        {
            refreshBelief(v, t);
            const Vec3 below(v.believed.x(), v.believed.y(), v.shelter->z());
            if (t >= v.shelterRouted + kShelterReroute && (below - *v.shelter).norm() > kShelterDrift &&
                v.world->clearance(below, v.spec->radius).clearance >= scenario_.planner.global.clearance &&
                routeToShelter(v, below, t).empty())
                v.shelter = below;
            return;
        }
        event(t, v.outcome.name, EventType::Shelter,
              arrived ? fmt::format("holding at {}", formatPoint(*v.shelter))
                      : fmt::format("did not reach {} by t = {:.0f} s; holds where it is", formatPoint(*v.shelter),
                                    v.shelterUntil));
        // It holds at the shelter's depth, below or above where it is now.
        const Vec3 below(v.believed.x(), v.believed.y(), v.shelter->z());
        v.localPlanner->setReference(arrived ? local::Path{v.believed, below} : local::Path{v.believed});
        v.shelter.reset();
    }

    /// The run failed: the reason and its words, together.
    void fail(FailureReason reason, std::string detail)
    {
        result_.failureReason = reason;
        result_.failure = std::move(detail);
    }

    /// The vehicle holds where it is until its local planner's next cycle, now.
    void holdUntilNextPlan(VehicleRun &v, double t)
    {
        v.vehicle->follow(local::Path{v.believed}, v.spec->speed);
        v.flown = local::Polyline(local::Path{v.believed});
        v.nextPlanTime = t;
    }

    bool failGoal(VehicleRun &v, double t, FailureReason reason, const std::string &detail)
    {
        GoalOutcome &goal = v.outcome.goals[v.leg];
        goal.reason = reason;
        goal.detail = detail;
        goal.time = t;
        event(t, v.outcome.name, EventType::GoalFailed, fmt::format("goal {}: {}", v.leg, detail));
        // Go on with the next goal from where the vehicle is.
        ++v.leg;
        startLeg(v, t);
        return false;
    }

    void startLeg(VehicleRun &v, double t)
    {
        if (v.leg >= v.spec->goals.size())
        {
            // Done: the vehicle keeps station where it is, and keeps planning while anything
            // moves, so that it can get out of the way of moving obstacles and other vehicles.
            // Where the current is more than it can hold, it first goes to water where it can.
            v.done = true;
            if (goToShelter(v, t))
                return;
            holdUntilNextPlan(v, t);
            if (std::optional<local::Path> circle = loiterCircle(v, t))
                v.localPlanner->setReference(*circle);
            else
                v.localPlanner->setReference({v.believed});
            return;
        }
        v.replansThisLeg = 0;
        v.legStartTime = t;
        v.skippedPois.clear();
        v.legViewpoints = inspection_.legs[v.index][v.leg].viewpoints;
        if (v.sweepPhase == SweepPhase::Transit)
        {
            startSweepTransit(v, t); // when there is no route to it, the sweep ends and the leg starts
            return;
        }
        planLegRoute(v, t, EventType::GlobalPlan);
    }

    local::LocalPlanRequest requestAt(const VehicleRun &v, double t) const
    {
        local::LocalPlanRequest request;
        request.time = t;
        request.position = v.believed;
        // The turn limit holds from the way the vehicle moves: nearly at rest it may set off in
        // any direction.
        if (v.lastStep.norm() > v.atRestStep)
            request.heading = v.lastStep.normalized();
        // A dynamic vehicle measures its velocity and estimates the current (the planner's dynamic model).
        request.velocity = v.vehicle->velocity();
        request.current = v.vehicle->currentEstimate().value_or(Vec3::Zero());
        // What the vehicle perceives of the moving world (the observer; the truth stays here).
        request.movingObstacles = observer_->observe(v.index, t, truth(), v.settings.cyclePeriod());
        // Route inspection: the leg's own points (and those nobody can route to); the thesis's
        // opportunistic inspection: every point not yet observed.
        const auto &pois = world_.pointsOfInterest();
        // A vehicle sweeping the net is not pulled to points of interest (its goals' legs are).
        for (std::size_t k = 0; k < pois.size() && v.sweepPhase == SweepPhase::None; ++k)
        {
            const int id = static_cast<int>(k);
            if (observed_.count(id))
                continue;
            const bool mine = std::any_of(v.legViewpoints.begin(), v.legViewpoints.end(),
                                          [id](const Viewpoint &view) { return view.poi == id; });
            const auto listed = [id](const std::vector<int> &list)
            { return std::find(list.begin(), list.end(), id) != list.end(); };
            // Points with no free viewpoint at all cannot be observed: they would only pull the
            // path towards something it cannot reach. Points given up on this leg are left out.
            if ((mine || listed(inspection_.unrouted)) && !listed(inspection_.unreachable) && !v.skippedPois.count(id))
                request.pointsOfInterest.push_back({id, pois[k]});
        }
        if (school_ && v.settings.disturbanceWeight > 0.0)
            request.fish = perceivedFish(v);
        if (v.sweepPhase == SweepPhase::Sweep)
        {
            // Net following: hold the sweep's reference (at the standoff from the net as the
            // vehicle believes it) at the sweep's speed.
            request.followWeight = scenario_.planner.coverageFollowWeight;
            request.speedLimit = scenario_.planner.coverage.speed;
        }
        return request;
    }

    /// Whether @p v perceives a fish at @p p: within its sensors' range of where it believes it
    /// is (every fish without `sensors`).
    bool perceives(const VehicleRun &v, const Vec3 &p) const
    {
        return !scenario_.sensors || (p - v.believed).norm() <= scenario_.sensors->range;
    }

    /// The fish @p v perceives (perceives()), gathered by 1 m cell (their mean position and how many).
    std::vector<local::FishCell> perceivedFish(const VehicleRun &v) const
    {
        std::map<std::array<long, 3>, std::pair<Vec3, int>> cells;
        for (const Vec3 &p : school_->positions())
        {
            if (!perceives(v, p))
                continue;
            const std::array<long, 3> key{std::lround(std::floor(p.x() / kFishCell)),
                                          std::lround(std::floor(p.y() / kFishCell)),
                                          std::lround(std::floor(p.z() / kFishCell))};
            auto found = cells.try_emplace(key, Vec3::Zero(), 0).first; // Eigen leaves a Vec3 uninitialised
            found->second.first += p;
            ++found->second.second;
        }
        std::vector<local::FishCell> out;
        out.reserve(cells.size());
        for (const auto &[key, cell] : cells)
            out.push_back({cell.first / cell.second, cell.second});
        return out;
    }

    /// One cycle of the local planner: plan, record, tell, and react when the vehicle is stuck.
    void planCycle(VehicleRun &v, double t)
    {
        // A belief that moved the net onto the rest of the route: a new route now (from a start
        // the global planner accepts, planLegRoute), not after the stuck rule's 8 s. Not counted
        // towards the leg's replan limit.
        if (refreshBelief(v, t))
            if (const std::string why = routeThroughBelievedNet(v); !why.empty())
            {
                event(t, v.outcome.name, EventType::Replan, why);
                ++v.outcome.globalReplans;
                if (!planLegRoute(v, t, EventType::Replan))
                    return;
            }
        if (v.netBelief) // how often the truth is outside what it believes (the summary says; nothing acts on it)
        {
            const double truth = current_->spec().velocity.norm() + current_->speedVariation(t);
            ++v.beliefCycles;
            v.beliefMisses += v.netBelief->speeds().contains({truth, truth}) ? 0 : 1;
        }
        const local::LocalPlanRequest request = requestAt(v, t);
        local::LocalPlanResult r = v.localPlanner->plan(request);
        // Any planner's plan, a user's own included, must start where the vehicle is.
        if (const std::string why = local::planStartProblem(r.path, v.believed); !why.empty())
            fallBackFromRefusedPlan(v, request, why, r);
        if (v.turningRadius)
            flyThroughGoal(v, r);
        if (v.turningRadius)
        {
            // A run of cycles with no safe flight is reported once, when it starts. The check is
            // part of the cycle: its time counts in the cycle's planning time.
            const Clock::time_point checkStart = Clock::now();
            const std::string unsafe = checkFlight(v, request, r);
            r.planningTimeS += std::chrono::duration<double>(Clock::now() - checkStart).count();
            if (!unsafe.empty() && !v.flightUnsafe)
                event(t, v.outcome.name, EventType::UnsafeFlight, unsafe);
            v.flightUnsafe = !unsafe.empty();
            *v.outcome.unsafeFlightCycles += v.flightUnsafe ? 1 : 0;
        }
        const double ms = recordCycle(v, t, r);
        reportCycle(v, t, r);
        if (v.done)
            return; // station keeping: no progress to show, no replanning
        if (options_.onProgress)
        {
            MissionProgress p;
            p.time = t;
            p.vehicle = v.outcome.name;
            p.leg = v.leg;
            p.legs = v.spec->goals.size();
            p.distanceToGoal = (v.believed - v.spec->goals[v.leg]).norm();
            p.planningMs = ms;
            p.status = local::toString(r.status);
            options_.onProgress(p);
        }
        if (r.stuck)
            reactToStuck(v, t, r);
    }

    /// The cycle's plan goes to the vehicle and into the outcome; the next cycle is scheduled.
    /// Returns the planning time (ms).
    double recordCycle(VehicleRun &v, double t, const local::LocalPlanResult &r)
    {
        const double ms = 1000.0 * r.planningTimeS;
        v.outcome.planningMs.push_back(ms);
        ++v.outcome.cycleStatuses[local::toString(r.status)];
        v.outcome.solverCalls += r.solves;
        v.outcome.solverIterations += r.iterations;
        v.outcome.solverFallbacks += r.solverFallbacks;
        v.outcome.plans.push_back({v.cycle, t, r.path, r.status, ms, r.speed});
        ++v.cycle;
        ++v.outcome.cycles;
        v.vehicle->follow(r.path, r.speed);
        v.flown = local::Polyline(r.path);
        v.nextPlanTime += v.settings.cyclePeriod();
        if (v.nextPlanTime <= t)
            v.nextPlanTime = t + v.settings.cyclePeriod();
        if (r.isFallback())
            ++v.outcome.fallbacks;
        return ms;
    }

    /// The cycle's events: a fallback, newly predicted collisions, a new perception target.
    void reportCycle(VehicleRun &v, double t, const local::LocalPlanResult &r)
    {
        if (r.isFallback())
            event(t, v.outcome.name, EventType::Fallback, fmt::format("{}: {}", local::toString(r.status), r.reason));
        std::set<int> predicted;
        for (const auto &c : r.predictedCollisions)
            predicted.insert(c.obstacleId);
        if (!predicted.empty() && predicted != v.lastPredicted)
        {
            std::string ids;
            for (const int id : predicted)
                ids += (ids.empty() ? "" : ", ") +
                       (id >= kVehicleIdBase
                            ? fmt::format("vehicle {}",
                                          vehicles_[static_cast<std::size_t>(id - kVehicleIdBase)].outcome.name)
                            : fmt::format("moving obstacle {}", id));
            event(t, v.outcome.name, EventType::PredictedCollision, fmt::format("with {}", ids));
        }
        v.lastPredicted = predicted;
        if (r.perceptionTarget != v.lastPerception)
        {
            if (r.perceptionTarget)
                event(
                    t, v.outcome.name, EventType::Perception,
                    fmt::format("pulled towards point of interest {} ({:.2f} m away)", *r.perceptionTarget,
                                (v.believed - world_.pointsOfInterest()[static_cast<std::size_t>(*r.perceptionTarget)])
                                    .norm()));
            v.lastPerception = r.perceptionTarget;
        }
    }

    /// A stuck vehicle gives up the point of interest it is pulled to, or gets a new global
    /// route, or, after kMaxGlobalReplans of them, fails the goal.
    void reactToStuck(VehicleRun &v, double t, const local::LocalPlanResult &r)
    {
        if (v.sweepPhase != SweepPhase::None)
        {
            rerouteSweep(v, t);
            return;
        }
        if (r.perceptionTarget)
        {
            // Active perception holds the vehicle where it cannot observe the point: give the
            // point up for this leg rather than the goal.
            v.skippedPois.insert(*r.perceptionTarget);
            v.legViewpoints.erase(std::remove_if(v.legViewpoints.begin(), v.legViewpoints.end(),
                                                 [&](const Viewpoint &view)
                                                 { return view.poi == *r.perceptionTarget; }),
                                  v.legViewpoints.end());
            event(t, v.outcome.name, EventType::PoiSkipped,
                  fmt::format("point of interest {}: no progress while pulled towards it; given up on this leg",
                              *r.perceptionTarget));
            ++v.outcome.globalReplans;
            planLegRoute(v, t, EventType::Replan);
            return;
        }
        if (v.replansThisLeg >= kMaxGlobalReplans)
        {
            failGoal(v, t, FailureReason::Stuck,
                     fmt::format("stuck: no progress after {} global replans", kMaxGlobalReplans));
            return;
        }
        ++v.replansThisLeg;
        ++v.outcome.globalReplans;
        planLegRoute(v, t, EventType::Replan);
    }

    /**
     * The mission's own fallback chain for a plan it refuses (local::planStartProblem): the rest of the
     * previous plan when it still checks, else hold when predicted safe, else evade, else hold.
     */
    void fallBackFromRefusedPlan(const VehicleRun &v, const local::LocalPlanRequest &request, const std::string &why,
                                 local::LocalPlanResult &r)
    {
        r.reason = fmt::format("refused {} plan of {}: {}", local::toString(r.status), v.localPlanner->name(), why);
        const local::LocalPlannerSettings &s = v.settings;
        {
            local::Path rest = v.vehicle->remainingPlan();
            if (rest.size() >= 2 && local::checkPlan(*v.world, rest, request, s).ok())
            {
                r.status = local::LocalPlanStatus::PreviousPlan;
                r.path = std::move(rest);
                return;
            }
        }
        const local::Path hold{v.believed};
        if (local::checkPlan(*v.world, hold, request, s).movingFree)
        {
            r.status = local::LocalPlanStatus::Hold;
            r.path = hold;
            return;
        }
        if (auto evade = local::evadePath(*v.world, request, s))
        {
            r.status = local::LocalPlanStatus::Evade;
            r.path = std::move(*evade);
            return;
        }
        r.status = local::LocalPlanStatus::Failed;
        r.path = hold;
    }

    /// A finned vehicle's plan that ends at its goal goes on past it, straight on, for as far as
    /// its guidance would brake in: a torpedo that slows for a goal loses its steering (below
    /// about 0.5 m/s) before it gets there and passes it by; it flies through the goal instead
    /// (a torpedo's waypoints are flown through). The extension is held here to what the plan
    /// check asks of a path's static clearance (half the safety margin from obstacles and the
    /// net) and the bounds; the flight check then judges what the vehicle flies, moving
    /// obstacles included (when only the extension fails it, the whole plan gives way).
    void flyThroughGoal(const VehicleRun &v, local::LocalPlanResult &r) const
    {
        if (v.done || v.sweepPhase != SweepPhase::None || v.leg >= v.spec->goals.size() || r.path.size() < 2 ||
            (r.path.back() - v.spec->goals[v.leg]).norm() > 1e-6)
            return;
        const Vec3 last = r.path.back() - r.path[r.path.size() - 2];
        if (last.norm() < 1e-6)
            return;
        const double speed = std::max(r.speed, v.spec->speed);
        const double braking = speed * speed / (2.0 * dynamics::LineOfSightGuidance{}.deceleration);
        const Vec3 beyond = r.path.back() + (braking + kThroughGoalExtraM) * last.normalized();
        // Only where the plan check would let it go (half the safety margin from obstacles and the net).
        const unsigned obstacles = environment::kScopeNet | environment::kScopeStatic;
        if (v.world->segmentClearance(r.path.back(), beyond, v.settings.vehicleRadius, obstacles).clearance <
                local::kStaticAcceptanceFraction * v.settings.safetyMargin ||
            environment::boundsMargin(v.world->bounds(), beyond) < 0.0)
            return;
        r.path.push_back(beyond);
    }

    /**
     * Where a finned vehicle @p v done with its goals at @p t keeps station: it cannot hover, and
     * holding the point where it is sent it on through that point and round in loops as wide as
     * the cage, into the net beside a goal near it (random_100003 of the REMUS campaign). Instead
     * it loiters on a level circle at its depth (kLoiterRadii, kLoiterRoom): the one it would fly
     * on from its heading when that keeps clear, else the nearest centre that does, from where it
     * is straight onto it, the way round it keeps as it turns now; laps enough for the rest of
     * the mission time at its cruise speed (and a half more). None when it is not finned or no
     * circle fits (it holds where it is, as before).
     */
    std::optional<local::Path> loiterCircle(const VehicleRun &v, double t) const
    {
        const std::optional<VehicleState> state = v.vehicle->state();
        if (!v.turningRadius || !state)
            return std::nullopt;
        const Vec3 from = v.believed;
        const double yaw = state->eta[5];
        const Vec3 heading(std::cos(yaw), std::sin(yaw), 0.0), starboard(-heading.y(), heading.x(), 0.0);
        const double need = v.settings.safetyMargin + navigationAllowance() + kLoiterRoom;
        const double radius = v.settings.vehicleRadius;
        const environment::World &world = *v.world;
        constexpr int kPerLap = 36;
        const auto ringClear = [&](const Vec3 &c, double r)
        {
            for (int k = 0; k < kPerLap; ++k)
            {
                const double a = 2.0 * M_PI * k / kPerLap;
                if (world.clearance(c + r * Vec3(std::cos(a), std::sin(a), 0.0), radius, t).clearance < need)
                    return false;
            }
            return true;
        };
        for (const double factor : kLoiterRadii)
        {
            const double r = factor * *v.turningRadius;
            // The circles it would fly on from its heading, to starboard and to port, first.
            std::optional<Vec3> centre;
            double sign = 1.0; // clockwise seen from above (NED: to starboard)
            for (const double side : {1.0, -1.0})
                if (!centre && ringClear(from + side * r * starboard, r))
                {
                    centre = from + side * r * starboard;
                    sign = side;
                }
            if (!centre)
            {
                // Else the nearest centre on a grid round them whose circle and way onto it keep clear.
                double nearest = std::numeric_limits<double>::infinity();
                const int n = static_cast<int>(std::ceil(kLoiterSearch / kLoiterGrid));
                for (int i = -n; i <= n; ++i)
                    for (int j = -n; j <= n; ++j)
                    {
                        const Vec3 c = from + kLoiterGrid * Vec3(i, j, 0.0);
                        const double d =
                            std::min((c - (from + r * starboard)).norm(), (c - (from - r * starboard)).norm());
                        if (d >= nearest || (c - from).head<2>().norm() < 1e-9 || !ringClear(c, r))
                            continue;
                        const Vec3 out = (from - c).normalized();
                        if (world.segmentClearance(from, c + r * out, radius).clearance < need)
                            continue;
                        nearest = d;
                        centre = c;
                    }
                if (centre)
                {
                    const Vec3 out = from - *centre;
                    sign = out.x() * heading.y() - out.y() * heading.x() >= 0.0 ? 1.0 : -1.0;
                }
            }
            if (!centre)
                continue;
            const Vec3 out = (from - *centre).normalized();
            const double start = std::atan2(out.y(), out.x());
            const double lap = 2.0 * M_PI * r;
            const double span = std::max(60.0, scenario_.limits.timeS - t);
            const int laps = std::min(500, static_cast<int>(std::ceil(1.5 * span * v.spec->speed / lap)));
            local::Path circle{from};
            for (int k = 0; k <= laps * kPerLap; ++k)
            {
                const double a = start + sign * 2.0 * M_PI * k / kPerLap;
                const Vec3 p = *centre + r * Vec3(std::cos(a), std::sin(a), 0.0);
                if ((p - circle.back()).norm() > 1e-9)
                    circle.push_back(p);
            }
            return circle;
        }
        return std::nullopt;
    }

    /// The escape turns of a finned vehicle @p v from @p position heading @p yaw (escapeArcs).
    std::vector<local::Path> escapesFrom(const VehicleRun &v, const Vec3 &position, double yaw, double durationS,
                                         std::optional<double> speed = std::nullopt) const
    {
        const double cruise = speed.value_or(v.spec->speed);
        const double climb = v.settings.maxClimbAngle ? kEscapeClimbShare * *v.settings.maxClimbAngle : kEscapeClimb;
        std::vector<double> radii;
        for (const double k : kEscapeRadii)
            radii.push_back(k * *v.turningRadius);
        const environment::Aabb &bounds = v.world->bounds();
        const double keep = v.settings.vehicleRadius + v.settings.safetyMargin;
        // Long enough that the guidance does not slow for its end within the duration.
        const double length = cruise * durationS + 6.0 + cruise * cruise / 0.4;
        return escapeArcs(position, Vec3(std::cos(yaw), std::sin(yaw), 0.0), radii, {0.0, climb, -climb}, length, 0.5,
                          bounds.min.z() + keep, bounds.max.z() - keep);
    }

    /**
     * A finned vehicle's plan judged by the flight it expects to make of it (FlightCheck.h): its
     * flight over kFlightCommitS must be safe, and from where that ends one of its escape turns
     * must be safe for half its turning circle and kFlightExtraS (it can still turn away from
     * whatever lies ahead). When the plan fails, the rest of the previous plan when it passes,
     * else the escape turn from here whose flight over both keeps the most room, safe or not: an
     * unsafe plan is never kept for the room it would have if the vehicle turned away a second
     * on, since each cycle would then put the turn off by another (random_100001 of the REMUS
     * campaign flew through the net so, random_100008 into a box). Returns empty when what @p r
     * now holds passed, else what fails (no flight the vehicle can make is safe: it flies the
     * least unsafe).
     */
    std::string checkFlight(const VehicleRun &v, const local::LocalPlanRequest &request,
                            local::LocalPlanResult &r) const
    {
        const double cruise = v.spec->speed;
        const double escapeS = M_PI * *v.turningRadius / cruise + kFlightExtraS;
        const FlightRequirements required = flightRequirementsFor(v, request);
        const auto judge = [&](const ExpectedFlight &f, double startS)
        { return judgeFlight(*v.world, f.positions, kFlightSampleS, startS, required, request, v.settings); };
        // A flight that meets an obstacle or leaves the bounds is not safe, whatever follows: a
        // prediction may stop there (most of the cost of the check is these predictions).
        const auto breaks = [&](const Vec3 &a, const Vec3 &b)
        { return breaksStatic(*v.world, a, b, v.settings.vehicleRadius, required); };
        // Its flight over the commit time, then the first escape that is safe from there.
        const auto passes = [&](const local::Path &path, double speed) -> FlightJudgement
        {
            const std::optional<ExpectedFlight> f =
                v.vehicle->predictFlight(path, speed, kFlightCommitS, kFlightSampleS);
            if (!f)
            {
                FlightJudgement none;
                none.room = -std::numeric_limits<double>::infinity();
                none.reason = "no flight predicted";
                return none;
            }
            FlightJudgement j = judge(*f, 0.0);
            if (!j.safe)
                return j;
            FlightJudgement best;
            best.room = -std::numeric_limits<double>::infinity();
            for (const local::Path &e : escapesFrom(v, f->positions.back(), f->yaw, escapeS))
            {
                const std::optional<ExpectedFlight> g =
                    v.vehicle->predictFlight(e, cruise, escapeS, kFlightSampleS, &*f, breaks);
                if (!g)
                    continue;
                const FlightJudgement k = judge(*g, kFlightCommitS);
                if (k.safe)
                {
                    j.room = std::min(j.room, k.room);
                    return j;
                }
                if (k.room > best.room)
                    best = k;
            }
            best.safe = false;
            best.reason =
                fmt::format("no escape turn after {:.1f} s of it is safe: the best {}", kFlightCommitS, best.reason);
            return best;
        };
        const FlightJudgement planned = passes(r.path, r.speed);
        if (planned.safe)
            return {};
        const std::string why = fmt::format("flight check: the {} plan: {}", local::toString(r.status), planned.reason);
        // The rest of what the vehicle flies (the previous cycle's plan, or the escape it is on),
        // whatever the planner's status: a planner's own "previous plan" is what it remembers,
        // which may be what was just refused. (Until unsafe plans stopped being kept, trying it
        // so did worse on the REMUS campaign, 4 of 10 with a contact against 3; since, better:
        // 2 of 10 against 3, docs/vehicle-models.md.)
        if (!v.outcome.plans.empty())
        {
            local::Path rest = v.vehicle->remainingPlan();
            const double speed = v.outcome.plans.back().speed;
            if (rest.size() >= 2 && passes(rest, speed).safe)
            {
                r.status = local::LocalPlanStatus::PreviousPlan;
                r.reason = why + "; the rest of the previous plan";
                r.path = std::move(rest);
                r.speed = speed;
                return {};
            }
        }
        const std::optional<VehicleState> state = v.vehicle->state();
        const double yaw = state ? state->eta[5] : 0.0;
        // The escapes at the cruise speed first, then faster and slower (kEscapeSlowShare).
        std::vector<double> speeds{cruise};
        if (v.holdSpeed && *v.holdSpeed > cruise + 0.1)
            speeds.push_back(*v.holdSpeed);
        if (const double slow = std::max(kEscapeSlowest, kEscapeSlowShare * cruise); slow < cruise - 0.1)
            speeds.push_back(slow);
        std::vector<std::vector<local::Path>> escapes; // per speed, made when that speed is first tried
        double bestRoom = -std::numeric_limits<double>::infinity();
        std::optional<std::pair<std::size_t, std::size_t>> best; // (speed, escape)
        bool bestSafe = false;
        // Another speed gets away from what moves, not from what stands: it is tried only when an
        // escape at the cruise speed fails on the moving obstacles alone (sprinting at the net
        // only comes nearer it sooner).
        bool movingAlone = false;
        // The safe escape with the most room at the first speed that has one (a safe flight never
        // stops early); when none is safe at any, the one whose whole flight keeps the most room.
        for (const bool early : {true, false})
        {
            for (std::size_t s = 0; s < speeds.size() && !(early && bestSafe) && (s == 0 || movingAlone); ++s)
            {
                if (escapes.size() == s)
                    escapes.push_back(escapesFrom(v, v.believed, yaw, kFlightCommitS + escapeS, speeds[s]));
                for (std::size_t i = 0; i < escapes[s].size(); ++i)
                {
                    const std::optional<ExpectedFlight> f = v.vehicle->predictFlight(
                        escapes[s][i], speeds[s], kFlightCommitS + escapeS, kFlightSampleS, nullptr,
                        early ? breaks : std::function<bool(const Vec3 &, const Vec3 &)>{});
                    if (!f)
                        continue;
                    const FlightJudgement j = judge(*f, 0.0);
                    if (s == 0 && !j.safe && j.staticClearance >= required.staticClearance &&
                        j.movingClearance - required.movingClearance <= j.room)
                        movingAlone = true;
                    if ((!early || j.safe) && j.room > bestRoom)
                    {
                        bestRoom = j.room;
                        best = std::make_pair(s, i);
                        bestSafe = j.safe;
                    }
                }
            }
            if (bestSafe)
                break;
        }
        if (!best) // no escape's flight could be predicted (not seen: only bad arguments do that): the plan stands
            return fmt::format("no flight is safe; the {} plan stands: {}", local::toString(r.status), planned.reason);
        // escapeArcs' order: per climb, straight on, then each radius to starboard and to port.
        constexpr std::size_t kPerClimb = 1 + 2 * kEscapeRadii.size();
        const auto [s, i] = *best;
        const std::size_t way = i % kPerClimb, level = i / kPerClimb;
        r.status = local::LocalPlanStatus::Evade;
        r.reason = fmt::format(
            "{}; escape turn {}{}{}{} ({})", why,
            way == 0 ? "straight on" : (way % 2 == 1 ? "to starboard" : "to port"),
            way == 0 ? "" : fmt::format(" at {:.1f} m", kEscapeRadii[(way - 1) / 2] * *v.turningRadius),
            level == 0 ? "" : (level == 1 ? ", diving" : ", climbing"),
            s == 0 ? "" : fmt::format(", {} to {:.2f} m/s", speeds[s] > cruise ? "speeding up" : "slowing", speeds[s]),
            bestSafe ? "its flight is safe" : "the least unsafe flight");
        r.path = escapes[s][i];
        r.speed = speeds[s];
        return bestSafe ? std::string{} : fmt::format("no flight is safe; {}", r.reason);
    }

    /// The school's step over the last @p dt to @p t, measured against where the vehicles truly
    /// are; when @p decideOver > 0 the fish first decide for that long, reacting to them.
    void stepFish(double t, double dt, double decideOver)
    {
        std::vector<fish::VehicleNearby> nearby;
        for (const VehicleRun &v : vehicles_)
            nearby.push_back({v.position, v.lastStep / options_.simulationStep, v.spec->radius});
        const fish::Exposure e = school_->step(t - dt, dt, nearby, decideOver);
        FishOutcome &f = *result_.fish;
        f.contacts += e.newContacts;
        f.disturbance += e.withinReaction * dt;
        for (const auto &[fishIndex, vehicleIndex] : e.contacts)
        {
            const VehicleRun &v = vehicles_[static_cast<std::size_t>(vehicleIndex)];
            event(t, v.outcome.name, EventType::FishContact,
                  fmt::format("fish {} at {} inside the vehicle at {} ({:.2f} m/s{})", fishIndex,
                              environment::formatPoint(school_->positions()[static_cast<std::size_t>(fishIndex)], 2),
                              environment::formatPoint(v.position, 2), v.lastStep.norm() / options_.simulationStep,
                              v.done ? ", after its last goal" : ""));
        }
        if (std::floor(t + 1e-9) > std::floor(t - dt + 1e-9)) // a whole second passed
            recordFish(t, e.withinReaction);
    }

    /// The true net at @p t: kept when a node moved more than kNetRecordMove since the last kept.
    void recordNet(double t)
    {
        NetOutcome &n = *result_.net;
        auto shape = world_.netShape(t);
        const double loss = shape->volumeLoss();
        n.maxVolumeLoss = std::max(n.maxVolumeLoss, loss);
        ++netSamples_;
        n.meanVolumeLoss += (loss - n.meanVolumeLoss) / static_cast<double>(netSamples_);
        if (n.shapes.empty() || shape->maxNodeDistance(*n.shapes.back().second) > kNetRecordMove)
            n.shapes.emplace_back(t, std::move(shape));
    }

    /// The share of the rigid cage's volume outside @p world's net (as its tables give it).
    static double volumeLoss(const environment::World &world)
    {
        const environment::Cage &cage = *world.cage();
        return 1.0 - world.netShape()->tableVolume() / (M_PI * cage.radius * cage.radius * cage.depth);
    }

    void recordFish(double t, int withinReaction)
    {
        FishOutcome &f = *result_.fish;
        FishSnapshot snapshot;
        snapshot.time = t;
        const auto &p = school_->positions();
        for (std::size_t i = 0; i < p.size(); i += static_cast<std::size_t>(f.stride))
            snapshot.positions.push_back(p[i]);
        f.snapshots.push_back(std::move(snapshot));
        f.withinReaction.emplace_back(t, withinReaction);
    }

    void move(VehicleRun &v, double t, double dt)
    {
        if (v.navigation)
            v.navigation->advance(dt);
        v.vehicle->step(t, dt, navigationError(v));
        v.position = v.vehicle->position();
        v.believed = v.vehicle->believedPosition();
        v.lastStep = v.vehicle->lastStep();
    }

    void checkGoal(VehicleRun &v, double t)
    {
        if (v.shelter)
            checkShelter(v, t);
        if (v.done)
            return;
        if (v.sweepPhase != SweepPhase::None)
        {
            checkSweep(v, t);
            return;
        }
        if (scenario_.limits.legTimeS && t - v.legStartTime > *scenario_.limits.legTimeS + 1e-9)
        {
            failGoal(v, t, FailureReason::LegTimeLimit,
                     fmt::format("leg time limit ({:g} s) reached", *scenario_.limits.legTimeS));
            return;
        }
        if ((v.believed - v.spec->goals[v.leg]).norm() <= scenario_.limits.goalTolerance)
        {
            GoalOutcome &goal = v.outcome.goals[v.leg];
            goal.reached = true;
            goal.time = t;
            event(t, v.outcome.name, EventType::GoalReached, fmt::format("goal {} {}", v.leg, formatPoint(goal.goal)));
            ++v.leg;
            if (v.leg >= v.spec->goals.size())
                v.outcome.duration = t;
            startLeg(v, t);
        }
    }

    // ---- Coverage (planner.inspection: coverage; coverage/Coverage.h, docs/coverage.md) ----

    /// Every vehicle's sweep of its sector, on the net as the planners believe it; the map of patches.
    void planCoverage()
    {
        const coverage::CoverageSpec &spec = scenario_.planner.coverage;
        auto map = std::make_shared<coverage::CoverageMap>(coverage::PatchGrid(*world_.cage(), spec), spec);
        // The net as the vehicles expect it: the forecast current's shape, whose material points
        // the sweep aims at (each vehicle's belief, an envelope, which keeps no material points,
        // is what every point and segment of its sweep is checked against).
        const auto belief = world_.forecastNetShape(0.0);
        result_.coverage = CoverageOutcome{};
        const int count = static_cast<int>(vehicles_.size());
        for (VehicleRun &v : vehicles_)
        {
            const double radius = v.spec->radius;
            const double margin = v.settings.safetyMargin + coverage::kSweepClearance;
            const auto admissible = [&](const Vec3 &p) { return v.world->clearance(p, radius).clearance >= margin; };
            const auto free = [&](const Vec3 &a, const Vec3 &b)
            { return v.world->segmentIsFree(a, b, radius, margin); };
            const auto runs = coverage::planSweep(*belief, spec, coverage::sectorOf(static_cast<int>(v.index), count),
                                                  v.position, admissible, free, std::min(0.5, scenario_.planner.step));
            std::vector<Vec3> sweep;
            std::vector<char> onNet;
            std::vector<double> tilts;
            int linked = 0;
            int dropped = 0;
            for (const auto &run : runs)
            {
                if (!sweep.empty() && free(sweep.back(), run.front().position))
                {
                    // A straight join: its inner points (every step) are a link, not a pass.
                    const Vec3 from = sweep.back();
                    const Vec3 to = run.front().position;
                    const int pieces = static_cast<int>(std::ceil((to - from).norm() / scenario_.planner.step - 1e-9));
                    for (int k = 1; k < pieces; ++k)
                    {
                        sweep.push_back(from + (to - from) * (static_cast<double>(k) / pieces));
                        onNet.push_back(0);
                        tilts.push_back(0.0);
                    }
                }
                else if (!sweep.empty())
                {
                    const global::PlanResult r =
                        planSegment(v, sweep.back(), run.front().position, {}, scenario_.planner.global.timeLimitS);
                    if (!r.usable())
                    {
                        ++dropped;
                        continue;
                    }
                    for (std::size_t k = 1; k + 1 < r.waypoints.size(); ++k)
                    {
                        sweep.push_back(r.waypoints[k]);
                        onNet.push_back(0);
                        tilts.push_back(0.0);
                    }
                    ++linked;
                }
                for (const coverage::SweepPoint &p : run)
                {
                    sweep.push_back(p.position);
                    onNet.push_back(p.onBottom ? 2 : 1);
                    tilts.push_back(coverage::tiltTowards(p));
                    map->plan(coverage::facingNet(*belief, p.position, tilts.back()), *belief);
                }
            }
            event(0.0, v.outcome.name, EventType::Coverage,
                  fmt::format("sweep of azimuth {:.0f}-{:.0f} deg ({}): {} points, {:.0f} m, {} run(s), {} linked by "
                              "the global planner, {} dropped (no route)",
                              coverage::sectorOf(static_cast<int>(v.index), count).from * 180.0 / M_PI,
                              coverage::sectorOf(static_cast<int>(v.index), count).to * 180.0 / M_PI,
                              coverage::toString(spec.pattern), sweep.size(), environment::pathLength(sweep),
                              runs.size(), linked, dropped));
            v.sweep = sweep;
            v.sweepOnNet = onNet;
            v.sweepTilts = tilts;
            v.sweepPhase = sweep.empty() ? SweepPhase::None : SweepPhase::Transit;
            result_.coverage->sweeps.push_back(sweep);
            std::vector<std::string> kinds;
            for (const char k : onNet)
                kinds.emplace_back(k == 2 ? "bottom" : (k == 1 ? "wall" : "link"));
            result_.coverage->sweepKinds.push_back(std::move(kinds));
        }
        coverage_ = std::move(map);
        nextFrame_ = 0.0;
    }

    /// The route to the sweep's first point; false when there is none (the sweep is given up).
    bool startSweepTransit(VehicleRun &v, double t)
    {
        refreshBelief(v, t);
        const global::PlanResult r =
            planSegment(v, v.believed, v.sweep.front(), {}, scenario_.planner.global.timeLimitS);
        if (!r.usable())
        {
            endSweep(v, t,
                     fmt::format("no route to the sweep: global planner {}: {}: {}", result_.globalPlanner,
                                 toString(r.status), r.message));
            return false;
        }
        v.localPlanner->setReference(r.waypoints);
        holdUntilNextPlan(v, t);
        event(t, v.outcome.name, EventType::Coverage,
              fmt::format("to the sweep's start {}: {:.1f} m", formatPoint(v.sweep.front()),
                          environment::pathLength(r.waypoints)));
        return true;
    }

    /// The sweep from point @p from on, starting where the vehicle is.
    void flySweepFrom(VehicleRun &v, std::size_t from)
    {
        std::vector<Vec3> route{v.believed};
        route.insert(route.end(), v.sweep.begin() + static_cast<std::ptrdiff_t>(from), v.sweep.end());
        v.localPlanner->setReference(route);
        v.sweepIndex = from;
        v.following = false; // until it is on a pass again
    }

    void endSweep(VehicleRun &v, double t, const std::string &why)
    {
        v.sweepPhase = SweepPhase::None;
        v.sweepEnded = t;
        event(t, v.outcome.name, EventType::Coverage, why);
        startLeg(v, t); // on to its goals
    }

    /// The sweep's progress: at its first point the vehicle starts following the net; at its
    /// last it goes on to its goals.
    void checkSweep(VehicleRun &v, double t)
    {
        const double tolerance = scenario_.limits.goalTolerance;
        if (v.sweepPhase == SweepPhase::Transit)
        {
            if ((v.believed - v.sweep.front()).norm() <= tolerance)
            {
                v.sweepPhase = SweepPhase::Sweep;
                flySweepFrom(v, 0);
                holdUntilNextPlan(v, t);
                event(t, v.outcome.name, EventType::Coverage, "sweep started: following the net");
            }
            return;
        }
        // The nearest sweep point in a window ahead of the last one.
        std::size_t best = v.sweepIndex;
        double nearest = std::numeric_limits<double>::infinity();
        double along = 0.0;
        for (std::size_t k = v.sweepIndex; k < v.sweep.size() && along <= kSweepWindowM; ++k)
        {
            if (k > v.sweepIndex)
                along += (v.sweep[k] - v.sweep[k - 1]).norm();
            if (const double d = (v.believed - v.sweep[k]).norm(); d < nearest)
            {
                nearest = d;
                best = k;
            }
        }
        v.sweepIndex = best;
        // Following the net (its standoff error counts) from the first time within
        // kOnSweepDistance of a pass after the transit or a link.
        if (!v.sweepOnNet[v.sweepIndex])
            v.following = false;
        else if (nearest <= kOnSweepDistance)
            v.following = true;
        if (v.sweepIndex + 1 >= v.sweep.size() && nearest <= tolerance)
            endSweep(v, t,
                     fmt::format("sweep done ({:.1f} % of the net's band seen so far)", 100.0 * coverage_->fraction()));
    }

    /// A vehicle stuck on its sweep gets a route a few points further on, or, after
    /// kMaxGlobalReplans, gives the sweep up.
    void rerouteSweep(VehicleRun &v, double t)
    {
        // Not counted as the leg's global replans (its via-points and replan limit are its own).
        if (++v.sweepReplans > kMaxGlobalReplans)
        {
            endSweep(v, t, fmt::format("sweep given up: stuck after {} reroutes", kMaxGlobalReplans));
            return;
        }
        if (v.sweepPhase == SweepPhase::Transit)
        {
            startSweepTransit(v, t);
            return;
        }
        refreshBelief(v, t);
        const std::size_t target = std::min(v.sweep.size() - 1, v.sweepIndex + kSweepSkip);
        const global::PlanResult r =
            planSegment(v, v.believed, v.sweep[target], {}, scenario_.planner.global.timeLimitS);
        if (!r.usable())
        {
            endSweep(v, t, fmt::format("sweep given up: no route back to it ({})", r.message));
            return;
        }
        std::vector<Vec3> route = r.waypoints;
        route.insert(route.end(), v.sweep.begin() + static_cast<std::ptrdiff_t>(target) + 1, v.sweep.end());
        v.localPlanner->setReference(route);
        v.sweepIndex = target;
        v.following = false; // it is off the net on the way back: no standoff, no tilt until it is on a pass
        holdUntilNextPlan(v, t);
        event(t, v.outcome.name, EventType::Coverage,
              fmt::format("stuck on the sweep: rerouted to its point {} of {}", target, v.sweep.size()));
    }

    /// One camera frame per vehicle against the true net and everything truly in the way; the
    /// standoff error of the vehicles following the net.
    void observeNet(double t)
    {
        const coverage::CoverageSpec &spec = scenario_.planner.coverage;
        const auto truthShape = world_.netShape(t);
        const auto belief = world_.forecastNetShape(t);
        for (const VehicleRun &v : vehicles_)
        {
            // The camera is where the vehicle truly is; it is pointed by what the vehicle believes:
            // at the net, tilted down as its sweep point says on a pass.
            const bool onPass = v.sweepPhase == SweepPhase::Sweep && v.following && v.sweepOnNet[v.sweepIndex];
            coverage::CameraPose camera =
                coverage::facingNet(*belief, v.believed, onPass ? v.sweepTilts[v.sweepIndex] : 0.0);
            camera.position = v.position;
            std::vector<Vec3> fish;
            if (school_)
                for (const Vec3 &p : school_->positions())
                    if ((p - v.position).norm() <= spec.cameraRange + 1.0)
                        fish.push_back(p);
            const double fishRadius = scenario_.fish ? 0.25 * scenario_.fish->bodyLength : 0.0;
            const auto occlusion = [&](const Vec3 &a, const Vec3 &b)
            {
                if (world_.hasStaticObstacles() &&
                    world_.segmentClearance(a, b, 0.0, environment::kScopeStatic).clearance < 0.0)
                    return coverage::Gap::Obstacle;
                for (const auto &m : world_.movingObstacles())
                    if (environment::distancePointSegment(m.motion.position(t), a, b) < m.radius)
                        return coverage::Gap::Obstacle;
                for (const VehicleRun &u : vehicles_)
                    if (u.index != v.index && environment::distancePointSegment(u.position, a, b) < u.spec->radius)
                        return coverage::Gap::Obstacle;
                for (const Vec3 &p : fish)
                    if (environment::distancePointSegment(p, a, b) < fishRadius)
                        return coverage::Gap::Fish;
                return coverage::Gap::None;
            };
            coverage_->observe(t, camera, *truthShape, occlusion);
            if (onPass)
            {
                const double distance = (v.sweepOnNet[v.sweepIndex] == 2 ? truthShape->bottomMargin(v.position, 0.0)
                                                                         : truthShape->wallMargin(v.position, 0.0)) +
                                        world_.cage()->netClearance;
                result_.coverage->standoff.push_back({v.index, t, distance});
            }
        }
    }

    void finishCoverage(double t)
    {
        CoverageOutcome &c = *result_.coverage;
        c.map = coverage_;
        // The standoff error's figures, from its samples.
        double squares = 0.0;
        for (const CoverageOutcome::StandoffSample &s : c.standoff)
        {
            const double e = s.distance - scenario_.planner.coverage.standoff;
            squares += e * e;
            c.standoffErrorMax = std::max(c.standoffErrorMax, std::abs(e));
        }
        c.standoffSamples = static_cast<long>(c.standoff.size());
        c.standoffErrorRms = c.standoffSamples > 0 ? std::sqrt(squares / c.standoffSamples) : 0.0;
        double ended = 0.0;
        for (const VehicleRun &v : vehicles_)
            ended = std::max(ended, v.sweepPhase == SweepPhase::None ? v.sweepEnded : t);
        c.timeS = ended;
    }

    void observePointsOfInterest(double t)
    {
        const auto &pois = world_.pointsOfInterest();
        for (VehicleRun &v : vehicles_)
        {
            for (std::size_t k = 0; k < pois.size(); ++k)
            {
                const int id = static_cast<int>(k);
                if (std::find(v.outcome.poisObserved.begin(), v.outcome.poisObserved.end(), id) !=
                    v.outcome.poisObserved.end())
                    continue;
                if (local::isObserved(v.position, pois[k], v.spec->radius, scenario_.planner.observationDistance))
                {
                    v.outcome.poisObserved.push_back(id);
                    if (observed_.insert(id).second)
                        event(t, v.outcome.name, EventType::PoiObserved,
                              fmt::format("point of interest {} {} at {:.2f} m", k, formatPoint(pois[k]),
                                          (v.position - pois[k]).norm()));
                }
            }
        }
    }

    const Scenario &scenario_;
    const MissionOptions &options_;
    const environment::World &world_; ///< the truth
    /** What every vehicle's planners see unless each has its own belief (beliefPerVehicle_): the
        truth, or the net's envelope when it deforms (world.cage.net.belief: envelope). */
    environment::WorldPtr planningWorld_;
    bool beliefPerVehicle_{false}; ///< world.cage.net.belief: current_estimate with a deforming net
    std::map<std::pair<long, long>, double> beliefLosses_; ///< volume loss by belief speeds (0.1 mm/s)
    std::vector<VehicleRun> vehicles_;
    InspectionPlan inspection_;
    std::unique_ptr<Observer> observer_;               ///< what each vehicle perceives of the moving world
    std::optional<environment::CurrentField> current_; ///< the true current (none: still water)
    std::unique_ptr<fish::School> school_;             ///< world.fish (none: no school)
    std::shared_ptr<coverage::CoverageMap> coverage_;  ///< planner.inspection: coverage (none: another)
    double nextFrame_{0.0};                            ///< when the cameras are next evaluated
    static constexpr double kNetRecordMove = 0.05;     ///< m: net.csv keeps a shape when a node moved this far
    long netSamples_{0};
    static constexpr double kFishCell = 1.0;   ///< m: perceived fish are gathered by cells this big
    static constexpr int kFishSteps = 4;       ///< the fish decide every 4 simulation steps (0.2 s) and move every step
    static constexpr int kFishRecorded = 1000; ///< at most this many fish in fish.csv
    std::set<int> observed_;
    MissionResult result_;
};
} // namespace

std::string MissionOptions::validate() const
{
    if (!(simulationStep > 0.0 && simulationStep <= 0.05))
        return fmt::format("simulationStep must be in (0, 0.05] s, got {}", simulationStep);
    if (!(safetySubStep > 0.0 && safetySubStep <= simulationStep))
        return fmt::format("safetySubStep must be in (0, simulationStep], got {}", safetySubStep);
    return "";
}

const char *toString(EventType type)
{
    switch (type)
    {
    case EventType::GlobalPlan:
        return "global_plan";
    case EventType::Replan:
        return "replan";
    case EventType::ViewpointSkipped:
        return "viewpoint_skipped";
    case EventType::PoiUnreachable:
        return "poi_unreachable";
    case EventType::PoiSkipped:
        return "poi_skipped";
    case EventType::PoiObserved:
        return "poi_observed";
    case EventType::Perception:
        return "perception";
    case EventType::Fallback:
        return "fallback";
    case EventType::PredictedCollision:
        return "predicted_collision";
    case EventType::GoalReached:
        return "goal_reached";
    case EventType::GoalFailed:
        return "goal_failed";
    case EventType::Shelter:
        return "shelter";
    case EventType::FishContact:
        return "fish_contact";
    case EventType::Coverage:
        return "coverage";
    case EventType::NetBelief:
        return "net_belief";
    case EventType::UnsafeFlight:
        return "unsafe_flight";
    case EventType::StartHeading:
        return "start_heading";
    }
    return "unknown";
}

MissionResult runMission(const Scenario &scenario, const MissionOptions &options)
{
    MissionRunner runner(scenario, options);
    return runner.run();
}

} // namespace auvplan::mission
