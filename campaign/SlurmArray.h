#pragma once
/**
 * @file SlurmArray.h
 * @brief The shard of a campaign from the variables Slurm sets in each task of a job array
 *        (`sbatch --array=...`; scripts/campaign.sbatch), for `auvplan campaign` without --shard.
 *
 * A task of `--array=A-B[:S]` has SLURM_ARRAY_TASK_ID (A, A + S, ..., B),
 * SLURM_ARRAY_TASK_COUNT (the number of tasks), SLURM_ARRAY_TASK_MIN (A),
 * SLURM_ARRAY_TASK_MAX (B) and SLURM_ARRAY_TASK_STEP (S). Task ID is shard
 * I = (ID - MIN) / STEP + 1 of K = COUNT, so `--array=0-3`, `--array=1-4` and `--array=0-6:2`
 * all give the shards 1/4 .. 4/4. MIN defaults to 0 and STEP to 1 when they are not set.
 * A list such as `--array=1,3,7` (not a range: MAX != MIN + (COUNT - 1) * STEP) is refused,
 * as is an ID that is not in the range: the shards would not cover the campaign once.
 */

#include "campaign/CampaignRunner.h"

#include <functional>
#include <optional>
#include <string>

namespace auvplan::campaign
{
/** @brief An environment: the value of the variable @p name, or nothing when it is not set. */
using Environment = std::function<std::optional<std::string>(const std::string &name)>;

/** @brief The environment of this process (std::getenv). */
Environment processEnvironment();

/** @brief What the Slurm job-array variables of an environment say about the shard. */
struct SlurmArrayShard
{
    std::optional<Shard> shard; ///< the task's shard; nothing when not in an array or when invalid
    std::string error;          ///< what is wrong, naming the variables; empty when valid or not set
    std::string origin;         ///< with a shard: the variables it comes from, in words
};

/**
 * @brief The shard of the job-array task that @p env describes (SlurmArray.h's rules).
 * @return no shard and no error when neither SLURM_ARRAY_TASK_ID nor SLURM_ARRAY_TASK_COUNT is
 *         set; an error when only one of them is, when a variable is not a non-negative
 *         integer (STEP and COUNT: positive), when the array is not a range of COUNT tasks or
 *         when the ID is not one of its tasks; else the shard and where it comes from.
 */
SlurmArrayShard slurmArrayShard(const Environment &env);

} // namespace auvplan::campaign
