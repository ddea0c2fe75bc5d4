#pragma once
/**
 * @file Scenario.h
 * @brief A scenario: the world, the vehicles and their goals, planner settings and limits,
 *        as read from a file in the auvplan-scenario/1 format (docs/scenario-format.md).
 */

#include "environment/World.h"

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
};

/** @brief `planner.global`: which global planner and how long it may run. */
struct GlobalPlannerSpec
{
    std::string algorithm{"RRTstar"}; ///< a registered global planner name, or "waypoints"
    double timeLimitS{1.0};           ///< planning time per leg
    std::uint64_t seed{1};            ///< seed of the sampling planners
    double clearance{0.2};            ///< extra clearance beyond the vehicle radius (auvplan extension)
};

/** @brief `planner.local`: options of the local planner (auvplan extension). */
struct LocalPlannerSpec
{
    std::string algorithm{"nmpc"};            ///< a registered local planner name
    double safetyMargin{0.05};                ///< clearance kept beyond the vehicle radius (m)
    std::optional<double> maxTurnAngle;       ///< rad, between consecutive segments
    std::optional<double> maxClimbAngle;      ///< rad, from the horizontal
    std::optional<double> solverTimeFraction; ///< share of the cycle period Ipopt may use
};

/** @brief How points of interest are inspected (`planner.inspection`, auvplan extension). */
enum class Inspection
{
    Route,         ///< the global path visits a viewpoint of every point; active perception on each leg's own points
    Opportunistic, ///< the thesis: active perception on any unobserved point that comes in reach
};

/** @brief `planner`: every key optional; defaults are the planner's (thesis values). */
struct PlannerSpec
{
    int horizon{10};                 ///< N, states in the prediction horizon
    double step{1.0};                ///< |k|, desired distance between path states
    double rateHz{5.0};              ///< fz, replanning rate
    double observationDistance{2.0}; ///< d_obsrv of the active-perception constraint
    Prediction prediction{Prediction::ConstantVelocity};
    Inspection inspection{Inspection::Route};
    GlobalPlannerSpec global;
    LocalPlannerSpec local;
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
};

} // namespace auvplan::mission
