#pragma once
/**
 * @file FailureReason.h
 * @brief Why a goal or a run failed, as a type: the classes campaign statistics count.
 *
 * Typed where it happens (GoalOutcome::reason, MissionResult::failureReason), with the words
 * beside it (GoalOutcome::detail, MissionResult::failure); summary.json carries the code
 * (goals[].reason_code, failure_reason), which is all a campaign reads. A failure without a
 * known code is Unexplained, which a campaign reports as a defect.
 */

#include <optional>
#include <string>
#include <string_view>

namespace auvplan::mission
{
/** @brief The class of a failure. */
enum class FailureReason
{
    None,                 ///< no failure
    TimeLimit,            ///< the mission's simulated-time limit ran out before the goal was reached
    LegTimeLimit,         ///< the leg's simulated-time limit (limits.leg_time_s) ran out
    Stuck,                ///< the local planner made no progress, even after every global replan
    GlobalPlanningFailed, ///< the global planner found no route for the leg
    CurrentTooStrong,     ///< refused: the current forecast on the leg exceeds what the vehicle can hold
    Collision,            ///< the independent safety check found a collision
    FishContact,          ///< a fish came inside a vehicle's radius (world.fish, unless allow_contacts)
    CoverageTarget,       ///< inspection: coverage ended below planner.coverage.target
    MotionCheck,          ///< the independent check found a jump, or a turn or climb above the limits
    InvalidInput,         ///< the scenario or the options were refused (exit status 2)
    Crash,                ///< the run ended on a signal or without its files
    RunTimeout,           ///< the run exceeded its wall-clock allowance and was stopped
    Unexplained,          ///< a failure whose text no class recognises (a defect to report)
};

/** @brief "none", "time_limit", "leg_time_limit", "stuck", "global_planning_failed", "current_too_strong", "collision",
 * "fish_contact", "coverage_target", "motion_check",
 * "invalid", "crash", "run_timeout", "unexplained". */
const char *toString(FailureReason reason);

/** @brief The reason named @p name (as toString() writes it); nothing when unknown. */
std::optional<FailureReason> failureReasonFromString(std::string_view name);

} // namespace auvplan::mission
