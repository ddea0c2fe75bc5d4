/**
 * @file SlurmArray.cpp
 * @brief The shard of a Slurm job-array task.
 */
#include "campaign/SlurmArray.h"

#include <fmt/format.h>

#include <cstdlib>
#include <limits>

namespace auvplan::campaign
{
namespace
{
constexpr const char *kId = "SLURM_ARRAY_TASK_ID";
constexpr const char *kCount = "SLURM_ARRAY_TASK_COUNT";
constexpr const char *kMin = "SLURM_ARRAY_TASK_MIN";
constexpr const char *kMax = "SLURM_ARRAY_TASK_MAX";
constexpr const char *kStep = "SLURM_ARRAY_TASK_STEP";

/// A variable's value as a non-negative int (decimal digits only), or the error naming it.
struct Parsed
{
    std::optional<int> value;
    std::string error;
};

Parsed parseCount(const char *name, const std::string &text)
{
    long long value = 0;
    bool digits = !text.empty() && text.size() <= 10;
    for (const char c : text)
    {
        if (c < '0' || c > '9')
        {
            digits = false;
            break;
        }
        value = value * 10 + (c - '0');
    }
    if (!digits || value > std::numeric_limits<int>::max())
        return {std::nullopt, fmt::format("{} must be a non-negative integer, got \"{}\"", name, text)};
    return {static_cast<int>(value), ""};
}

SlurmArrayShard failed(std::string error)
{
    SlurmArrayShard s;
    s.error = std::move(error);
    return s;
}
} // namespace

Environment processEnvironment()
{
    return [](const std::string &name) -> std::optional<std::string>
    {
        if (const char *value = std::getenv(name.c_str()))
            return std::string(value);
        return std::nullopt;
    };
}

SlurmArrayShard slurmArrayShard(const Environment &env)
{
    const std::optional<std::string> idText = env(kId);
    const std::optional<std::string> countText = env(kCount);
    if (!idText && !countText)
        return {};
    if (!idText || !countText)
        return failed(fmt::format("{} is set but {} is not (not a task of a Slurm job array?)", idText ? kId : kCount,
                                  idText ? kCount : kId));
    // Every variable, parsed; the first bad one is the error.
    int values[5] = {0, 0, 0, 0, 1}; // id, count, min, max, step
    bool set[5] = {true, true, false, false, false};
    const char *names[5] = {kId, kCount, kMin, kMax, kStep};
    for (int v = 0; v < 5; ++v)
    {
        const std::optional<std::string> text = v == 0 ? idText : v == 1 ? countText : env(names[v]);
        if (!text)
            continue;
        const Parsed p = parseCount(names[v], *text);
        if (!p.value)
            return failed(p.error);
        values[v] = *p.value;
        set[v] = true;
    }
    const int id = values[0], count = values[1], min = values[2], max = values[3], step = values[4];
    if (count < 1)
        return failed(fmt::format("{} must be at least 1, got {}", kCount, count));
    if (step < 1)
        return failed(fmt::format("{} must be at least 1, got {}", kStep, step));
    const long long last = static_cast<long long>(min) + static_cast<long long>(count - 1) * step;
    if (set[3] && max != last)
        return failed(fmt::format("the Slurm job array is not a range of {} = {} tasks from {} = {} by {} = {} "
                                  "({} = {}, not {}; a list such as --array=1,3,7?): submit --array=0-{}",
                                  kCount, count, kMin, min, kStep, step, kMax, max, last, count - 1));
    if (id < min || id > last || (id - min) % step != 0)
        return failed(fmt::format("{} = {} is not a task of the array of {} = {} tasks from {} = {}{}{}", kId, id,
                                  kCount, count, kMin, min, step == 1 ? "" : fmt::format(" by {} = {}", kStep, step),
                                  set[2] ? "" : fmt::format(" ({} is not set: 0)", kMin)));
    SlurmArrayShard s;
    s.shard = Shard{(id - min) / step + 1, count};
    s.origin =
        fmt::format("{}={} of {}={}{}{}", kId, id, kCount, count, set[2] ? fmt::format(", {}={}", kMin, min) : "",
                    set[4] && step != 1 ? fmt::format(", {}={}", kStep, step) : "");
    return s;
}

} // namespace auvplan::campaign
