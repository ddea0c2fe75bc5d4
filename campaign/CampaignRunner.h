#pragma once
/**
 * @file CampaignRunner.h
 * @brief A campaign: many random scenarios (campaign/ScenarioGenerator.h), each flown by a
 *        separate `auvplan run` process, summarised with typed failure reasons into a
 *        campaign directory (campaign/CampaignDirectory.h).
 *
 * Scenario i (0-based) has seed S + i. Shard I/K runs the indices i with i % K == I - 1, so K
 * shards on K machines together run the whole campaign with the same seeds; mergeCampaigns()
 * (campaign/CampaignMerge.h) combines their directories. Runs are processes, not threads:
 * Ipopt 3.11's MUMPS is not thread-safe, and a crash or hang of one run must not take the
 * campaign with it. A run over its wall-time allowance is killed ("run_timeout"), one that
 * ends on a signal or without its files is a "crash", one that refuses its input "invalid".
 */

#include "campaign/CampaignDirectory.h"
#include "campaign/CampaignStatistics.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace auvplan::campaign
{
/** @brief The most runs a campaign runs at a time. */
inline constexpr int kMaxJobs = 256;

/** @brief Part I of K of a campaign (1 <= I <= K). */
struct Shard
{
    int index{1}; ///< I, 1-based
    int count{1}; ///< K
};

/** @brief The shard "I/K" with 1 <= I <= K (integers); nothing when @p text is not one. */
std::optional<Shard> parseShard(const std::string &text);

/** @brief The indices of a campaign of @p count scenarios that @p shard runs (i % K == I - 1), in order. */
std::vector<std::size_t> shardIndices(std::size_t count, const Shard &shard);

/** @brief How to run a campaign (`auvplan campaign`). Aggregate with defaults; validate() explains. */
struct CampaignOptions
{
    std::optional<std::size_t> count;      ///< scenarios of the whole campaign (all shards); required
    std::uint64_t seed{1};                 ///< campaign seed: scenario i gets seed + i
    int jobs{1};                           ///< runs at a time, 1 .. kMaxJobs
    std::string shard{"1/1"};              ///< "I/K": the part of the campaign to run (parseShard)
    std::string out;                       ///< the campaign directory; required
    std::string globalPlanner;             ///< global planner of every run; empty: the scenario's
    bool wallClock{false};                 ///< runs keep wall-clock deadlines (else `--deterministic`)
    double runTimeoutS{1800.0};            ///< wall-clock seconds a run may take before it is killed
    bool keepRuns{false};                  ///< keep the run files of passing scenarios too
    bool sea{false};                       ///< scenarios in the sea (mission::SeaOptions' defaults)
    bool fish{false};                      ///< a school of fish in every cage (GeneratorOptions::fish)
    bool net{false};                       ///< a deforming net in every cage (GeneratorOptions::net)
    std::string netCalibration;            ///< with net: world.cage.net.calibration (empty: the default, full_scale)
    std::optional<double> maxCurrent;      ///< m/s, the sea's fastest surface current (default 0.5)
    std::string seaVehicleModel;           ///< the sea's vehicle model (default bluerov2_heavy)
    std::string planningModel;             ///< with sea: planner.local.model (empty: the default, dynamic)
    std::string solver;                    ///< planner.local.solver of every scenario (empty: the default, fast)
    std::string prediction;                ///< with sea: planner.prediction (empty: periodic; "drawn")
    bool quiet{false};                     ///< no progress and no failure lines on stderr
    double goalTarget{kDefaultGoalTarget}; ///< percent of goals to reach for TargetsMet
    std::string executable;                ///< the `auvplan` program each run executes; required

    /** @brief Empty when valid, else what is wrong (naming the command-line option). */
    std::string validate() const;
};

/**
 * @brief Runs the campaign @p options describes into options.out: every scenario of its shard
 *        generated, flown by `EXECUTABLE run SCENARIO --out RUN_DIR --quiet [--deterministic]
 *        [--global-planner NAME]` and recorded; the directory's files are rewritten after each
 *        run. Unless options.quiet, prints progress and each failure on stderr (a live line on
 *        a terminal, else a line every tenth of the campaign).
 * @return TargetsMet or TargetsMissed with the rows and the summary; Failed when the options
 *         are invalid (validate()), the directory cannot be written or the executable cannot
 *         be run.
 */
CampaignResult runCampaign(const CampaignOptions &options);

} // namespace auvplan::campaign
