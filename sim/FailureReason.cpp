#include "sim/FailureReason.h"

#include <array>
#include <utility>

namespace auvplan::mission
{
namespace
{
constexpr std::array<std::pair<FailureReason, const char *>, 11> kNames{{
    {FailureReason::None, "none"},
    {FailureReason::TimeLimit, "time_limit"},
    {FailureReason::LegTimeLimit, "leg_time_limit"},
    {FailureReason::Stuck, "stuck"},
    {FailureReason::GlobalPlanningFailed, "global_planning_failed"},
    {FailureReason::Collision, "collision"},
    {FailureReason::MotionCheck, "motion_check"},
    {FailureReason::InvalidInput, "invalid"},
    {FailureReason::Crash, "crash"},
    {FailureReason::RunTimeout, "run_timeout"},
    {FailureReason::Unexplained, "unexplained"},
}};

bool startsWith(std::string_view text, std::string_view prefix)
{
    return text.substr(0, prefix.size()) == prefix;
}

bool contains(std::string_view text, std::string_view part)
{
    return text.find(part) != std::string_view::npos;
}
} // namespace

const char *toString(FailureReason reason)
{
    for (const auto &[value, name] : kNames)
        if (value == reason)
            return name;
    return "unexplained";
}

std::optional<FailureReason> failureReasonFromString(std::string_view name)
{
    for (const auto &[value, text] : kNames)
        if (name == text)
            return value;
    return std::nullopt;
}

FailureReason classifyGoalFailure(std::string_view reason)
{
    // The texts sim/Mission.cpp writes into GoalOutcome::reason.
    if (reason.empty())
        return FailureReason::Unexplained;
    if (startsWith(reason, "mission time limit"))
        return FailureReason::TimeLimit;
    if (startsWith(reason, "leg time limit"))
        return FailureReason::LegTimeLimit;
    if (startsWith(reason, "stuck"))
        return FailureReason::Stuck;
    if (startsWith(reason, "global planner"))
        return FailureReason::GlobalPlanningFailed;
    return FailureReason::Unexplained;
}

FailureReason classifyRunFailure(std::string_view failure)
{
    // The texts of MissionResult::failure: "<vehicle> collided: ...", "<vehicle> did not reach
    // goal [..]: <goal reason>", or why the run could not start.
    if (failure.empty())
        return FailureReason::None;
    if (const auto at = failure.find(" did not reach goal "); at != std::string_view::npos)
    {
        const auto colon = failure.find("]: ", at);
        if (colon != std::string_view::npos)
            return classifyGoalFailure(failure.substr(colon + 3));
        return FailureReason::Unexplained;
    }
    if (contains(failure, " collided: "))
        return FailureReason::Collision;
    if (contains(failure, " failed the motion check: "))
        return FailureReason::MotionCheck;
    if (startsWith(failure, "invalid ") || startsWith(failure, "unknown ") || contains(failure, "known planners"))
        return FailureReason::InvalidInput;
    return FailureReason::Unexplained;
}

} // namespace auvplan::mission
