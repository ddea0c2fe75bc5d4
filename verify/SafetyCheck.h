#pragma once
/**
 * @file SafetyCheck.h
 * @brief The independent safety check of a run: every executed trajectory, at a fine
 *        sub-step, against the true world (static obstacles by the exact swept-sphere check,
 *        the net, the bounds, the true positions of the moving obstacles) and against the
 *        other vehicles. It uses nothing the planners predicted.
 *
 *        It also checks the motion itself: no executed step longer than the vehicle's speed
 *        allows (a jump: a planner that moved the vehicle from somewhere it was not), and,
 *        when the scenario sets them, no turn or climb above the vehicle's limits.
 */

#include "environment/World.h"

#include <optional>
#include <string>
#include <vector>

namespace auvplan::mission
{
/** @brief One sample of an executed trajectory. */
struct TrajectorySample
{
    double time{0.0};
    environment::Vec3 position{environment::Vec3::Zero()};
};

/** @brief What the motion of a vehicle may do (a limit left empty is not checked). */
struct MotionLimits
{
    std::optional<double> speed;         ///< m/s: a step longer than speed * dt is a jump
    std::optional<double> maxTurnAngle;  ///< rad, between consecutive executed steps
    std::optional<double> maxClimbAngle; ///< rad, of an executed step from the horizontal (not of a
                                         ///< step that cuts a corner: a chord, steeper than both sides)
};

/** @brief A vehicle's executed trajectory. */
struct VehicleTrack
{
    std::string name;
    double radius{0.5};
    const std::vector<TrajectorySample> *trajectory{nullptr}; ///< time-ordered
    MotionLimits limits;
};

/** @brief Slack of the motion checks: 1e-6 relative on step length, 1e-3 rad on angles. */
inline constexpr double kStepTolerance = 1e-6;
inline constexpr double kAngleTolerance = 1e-3;

/** @brief Turns and climbs are measured on steps at least this share of speed * dt long (a
 *         vehicle at rest, or nearly, may turn on the spot). */
inline constexpr double kMovingStepFraction = 0.1;

/** @brief The verdict for one vehicle. */
struct SafetyReport
{
    bool collided{false};
    double minClearance{0.0};     ///< to static and moving obstacles, the net and other vehicles (m)
    std::string minClearanceWhat; ///< e.g. "static obstacle 3 at t = 12.35 s"
    std::string firstCollision;   ///< what and when, when collided
    bool leftBounds{false};

    // The motion check (MotionLimits):
    double maxStep{0.0};              ///< longest executed step (m)
    double maxTurnAngle{0.0};         ///< largest turn between consecutive moving steps (rad)
    double maxClimbAngle{0.0};        ///< steepest moving step from the horizontal (rad), corner chords left out
    int jumps{0};                     ///< steps longer than the speed allows
    int turnViolations{0};            ///< steps turning more than the limit
    int climbViolations{0};           ///< steps climbing or diving more than the limit
    std::string firstMotionViolation; ///< what and when, the first of the three

    bool motionOk() const { return jumps == 0 && turnViolations == 0 && climbViolations == 0; }
};

/**
 * @brief Check every track; the trajectory between samples is linear in time, sampled every
 *        @p subStep seconds for moving obstacles and vehicles, exact for static geometry.
 */
std::vector<SafetyReport> checkTrajectories(const environment::World &world, const std::vector<VehicleTrack> &tracks,
                                            double subStep);

} // namespace auvplan::mission
