#include "sim/FailureReason.h"

#include <array>
#include <utility>

namespace auvplan::mission
{
namespace
{
constexpr std::array<std::pair<FailureReason, const char *>, 14> kNames{{
    {FailureReason::None, "none"},
    {FailureReason::TimeLimit, "time_limit"},
    {FailureReason::LegTimeLimit, "leg_time_limit"},
    {FailureReason::Stuck, "stuck"},
    {FailureReason::GlobalPlanningFailed, "global_planning_failed"},
    {FailureReason::CurrentTooStrong, "current_too_strong"},
    {FailureReason::Collision, "collision"},
    {FailureReason::FishContact, "fish_contact"},
    {FailureReason::CoverageTarget, "coverage_target"},
    {FailureReason::MotionCheck, "motion_check"},
    {FailureReason::InvalidInput, "invalid"},
    {FailureReason::Crash, "crash"},
    {FailureReason::RunTimeout, "run_timeout"},
    {FailureReason::Unexplained, "unexplained"},
}};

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

} // namespace auvplan::mission
