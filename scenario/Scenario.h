#pragma once
/**
 * @file Scenario.h
 * @brief A scenario: the world, the vehicles and their goals, planner settings and limits,
 *        as read from a file in the auvplan-scenario/1 format (docs/scenario-format.md).
 */

#include "coverage/Coverage.h"
#include "dynamics/VehicleParameters.h"
#include "environment/World.h"
#include "fish/School.h"
#include "global/GlobalPlanner.h"
#include "global/OmplPlanners.h"
#include "local/LocalPlanner.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace auvplan::mission
{
using environment::Vec3;

/** @brief How the planners predict moving obstacles. */
enum class Prediction
{
    ConstantVelocity, ///< from observed position and velocity (the thesis's method)
    KnownMotion,      ///< the true motion model (for comparison)
    CoordinatedTurn,  ///< from observed position, velocity and rate of turn (auvplan extension)
    Periodic,         ///< coordinated turn, or a track that repeats itself by its history (auvplan extension)
};

/** @brief `planner.global`: which global planner and how long it may run. Every default is
 *         the planner request's own (global::PlanRequest), not written again here. */
struct GlobalPlannerSpec
{
    std::string algorithm{global::kDefaultGlobalPlanner}; ///< a registered global planner name, or "waypoints"
    double timeLimitS{global::PlanRequest{}.timeLimitS};  ///< planning time per leg
    std::uint64_t seed{global::PlanRequest{}.seed};       ///< seed of the sampling planners
    double clearance{global::PlanRequest{}.clearance};    ///< extra clearance beyond the vehicle radius
    /** `disturbance_weight` (issue 16, auvplan extension, >= 0): seconds of route a vehicle may
        give for each fish-second of disturbance it avoids; the route's cost is its length plus this
        weight times the fish expected within the reaction distance along it (fish::RingDensity).
        none = 0 (the length alone). */
    std::optional<double> disturbanceWeight;
    PlannerOptions options; ///< `planner.global.options`: the planner's own (OmplPlannerOptions::read)
};

/** @brief `planner.local`: options of the local planner (auvplan extension). A setting left
 *         empty is the planner's own default (local::LocalPlannerSettings). */
struct LocalPlannerSpec
{
    std::string algorithm{"nmpc"};                                   ///< a registered local planner name
    double safetyMargin{local::LocalPlannerSettings{}.safetyMargin}; ///< clearance kept beyond the vehicle radius (m)
    std::optional<double> maxTurnAngle;                              ///< rad, between consecutive segments
    std::optional<double> maxClimbAngle;                             ///< rad, from the horizontal
    std::optional<double> solverTimeFraction;                        ///< share of the cycle period the solver may use
    std::optional<double> commitTime;           ///< s a plan must be predicted free of moving obstacles
    std::optional<double> stuckTime;            ///< s without progress before the vehicle counts as stuck
    std::optional<double> movingObstacleMargin; ///< m of extra clearance to predicted moving obstacles
    /** `disturbance_weight`: the NMPC's fish disturbance cost (issue 16); none = kDefaultDisturbanceWeight
        when the scenario has `world.fish`, 0 without. */
    std::optional<double> disturbanceWeight;
    /** `model`: what the planner assumes; none = dynamic for a vehicle with dynamics, kinematic
        for a kinematic one (per vehicle). */
    std::optional<local::PlanningModel> model;
    /** `solver` (issue 18): the NMPC's NLP solver; none = fast (Ipopt as its fallback). */
    std::optional<local::NlpBackend> solver;
    PlannerOptions options; ///< `planner.local.options`: the planner's own (NmpcOptions::read, ApfOptions::read)
};

/** @brief planner.local.disturbance_weight when a scenario with fish leaves it out. */
inline constexpr double kDefaultDisturbanceWeight = 0.5;

/** @brief How points of interest are inspected (`planner.inspection`, auvplan extension). */
enum class Inspection
{
    Route,         ///< the global path visits a viewpoint of every point; active perception on each leg's own points
    Opportunistic, ///< the thesis: active perception on any unobserved point that comes in reach
    Coverage,      ///< the whole net between planner.coverage.depth: a sweep per vehicle first (issue 17)
};

/** @brief `planner`: every key optional; defaults are the planner's (thesis values). */
struct PlannerSpec
{
    int horizon{local::LocalPlannerSettings{}.horizon};                            ///< N, states in the horizon
    double step{local::LocalPlannerSettings{}.step};                               ///< |k|, distance between states
    double rateHz{local::LocalPlannerSettings{}.rateHz};                           ///< fz, replanning rate
    double observationDistance{local::LocalPlannerSettings{}.observationDistance}; ///< d_obsrv (active perception)
    Prediction prediction{Prediction::ConstantVelocity};
    Inspection inspection{Inspection::Route};
    /** `planner.coverage`: the camera and the band of net (used by inspection: coverage; the
        defaults when that leaves it out). */
    coverage::CoverageSpec coverage;
    /** `planner.coverage.follow_weight` (auvplan extension): how hard the NMPC holds the sweep's
        reference while following the net (LocalPlanRequest::followWeight). */
    double coverageFollowWeight{10.0};
    GlobalPlannerSpec global;
    LocalPlannerSpec local;
};

/** @brief `vehicle.model`: what the simulation flies (contract: kinematic | bluerov2_heavy |
 *         remus100 | a mapping of parameters). */
struct VehicleModelSpec
{
    std::string name{"kinematic"};                       ///< "kinematic", a published model, or the mapping's name
    std::optional<dynamics::VehicleParameters> dynamics; ///< none: kinematic (flies its plan exactly)
    std::optional<double> maxThrustSpeed;                ///< `max_thrust_speed`, m/s through the water
    /** The mapping as written (`model: {base: ..., mass: ...}`), for the writer; empty for a name. */
    std::string mappingYaml;

    bool kinematic() const { return !dynamics.has_value(); }
    /** @brief The speed through the water it can hold: max_thrust_speed, else what its thrust
     *         holds in surge (dynamics::maxSurgeSpeed); none for a kinematic vehicle. */
    std::optional<double> speedThroughWater() const;
};

/** @brief The published vehicle models, "bluerov2_heavy, remus100" (error messages). */
std::string publishedVehicleModels();

/** @brief `sensors`: what each vehicle perceives (absent: everything, exactly). */
struct SensorSpec
{
    double range{25.0};           ///< m: moving obstacles and other vehicles seen inside it
    double positionNoise{0.1};    ///< m, standard deviation of each observed position, per axis
    double rateHz{5.0};           ///< observation rate
    double navigationNoise{0.05}; ///< m, standard deviation of the vehicle's estimate of itself, per axis
    double navigationTauS{10.0};  ///< s, correlation time of the navigation error (auvplan extension)
    double dvlNoise{0.02};        ///< m/s, water-track velocity noise per axis (auvplan extension)
};

/** @brief One vehicle: where it starts and the goals it visits in order. */
struct VehicleSpec
{
    std::string name;
    Vec3 start{Vec3::Zero()};
    std::vector<Vec3> goals;
    /** Intermediate points per leg for the "waypoints" global planner (empty: none given). */
    std::vector<std::vector<Vec3>> waypoints;
    bool hasWaypoints{false};
    double radius{0.5};
    double speed{1.0};
    VehicleModelSpec model; ///< `vehicle.model` (or the vehicle's own `model`)
};

/** @brief `limits`. */
struct Limits
{
    double timeS{600.0};            ///< simulated-time limit for the whole mission
    double goalTolerance{0.5};      ///< a goal is reached when the centre is this close
    std::optional<double> legTimeS; ///< simulated-time limit per leg (auvplan extension)
};

/** @brief A whole scenario. */
struct Scenario
{
    std::string name;
    std::string description;
    std::string sourcePath; ///< the file it came from ("<built-in>" for the default)
    std::string sourceText; ///< the file's text, written next to the run's outputs for replay
    environment::WorldPtr world;
    std::vector<VehicleSpec> vehicles;
    PlannerSpec planner;
    Limits limits;
    std::optional<bool> expectSuccess;
    std::optional<SensorSpec> sensors;    ///< `sensors`; none: perfect perception and navigation
    std::optional<fish::SchoolSpec> fish; ///< `world.fish`: a school of individual fish in the cage
};

/**
 * @brief The climb limit the planners of @p vehicle keep (rad): the scenario's
 *        (planner.local.max_climb_angle), 2 degrees inside it for a vehicle with dynamics (its
 *        climb over ground strays from the plan's by up to that: velocity loops, current
 *        estimate; the motion check holds the scenario's own), never below half of it.
 */
std::optional<double> planningClimbAngle(const Scenario &scenario, const VehicleSpec &vehicle);

/** @brief The kinematic formulation keeps a finned vehicle's turns this much wider than its
 *         full-rudder turning circle (dynamics::fullRudderTurningRadius; the REMUS 100: 1.4 x
 *         4.25 = 6 m): at full rudder the guidance has nothing left to correct with. (The dynamic
 *         formulation judges the turn through the water and keeps the share fin_use of it.) */
inline constexpr double kTurnRadiusMargin = 1.4;

/** @brief The local-planner settings a scenario's vehicle gets: the scenario's planner
 *         settings, the vehicle's radius and speed, the planner's defaults for the rest. */
local::LocalPlannerSettings localSettingsFor(const Scenario &scenario, const VehicleSpec &vehicle);

} // namespace auvplan::mission
