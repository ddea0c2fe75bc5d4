/**
 * @file CampaignCommand.cpp
 * @brief `auvplan campaign`: many random scenarios, each flown by a separate `auvplan run`
 *        process (campaign/CampaignRunner.h), and `auvplan campaign merge` of shards
 *        (campaign/CampaignMerge.h).
 *
 *   auvplan campaign --count N --seed S [--jobs J] [--shard I/K] --out DIR
 *   auvplan campaign merge DIR1 DIR2 ... --out DIR
 *
 * Without --shard, a task of a Slurm job array (SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT
 * set) runs its own shard (campaign/SlurmArray.h) and says so; an explicit --shard wins and the
 * Slurm variables are then ignored (scripts/campaign.sbatch).
 *
 * DIR gets campaign.csv, results.jsonl, summary.json, scenarios/, failures/ (with replay.sh)
 * and runs/ (campaign/CampaignDirectory.h). Exit status: 0 when the summary's targets are met,
 * 1 when not, 2 for invalid options or a directory that cannot be written or merged.
 */
#include "apps/Commands.h"
#include "campaign/CampaignMerge.h"
#include "campaign/CampaignRunner.h"
#include "campaign/CampaignStatistics.h"
#include "campaign/SlurmArray.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace auvplan::apps
{
namespace
{
/// What the command line sets: the campaign's options and the directories of a merge.
struct CampaignArguments
{
    campaign::CampaignOptions options;
    std::vector<std::string> mergeDirs;
};

/// Prints the outcome (an error after @p program, or the report unless @p quiet); the exit status.
int finish(const campaign::CampaignResult &result, const char *program, bool quiet)
{
    if (result.status == campaign::CampaignStatus::Failed)
    {
        fmt::print(stderr, "{}: {}\n", program, result.error);
        return kExitInvalidInput;
    }
    if (!quiet)
        fmt::print("{}", campaign::reportText(result.summary, result.dir));
    return result.status == campaign::CampaignStatus::TargetsMet ? kExitSuccess : kExitMissionFailed;
}

/// The campaign of @p options; without --shard (@p shardGiven false), the shard of the Slurm
/// job-array task this process is, when it is one.
int runCommand(campaign::CampaignOptions options, bool shardGiven)
{
    constexpr const char *program = "auvplan campaign";
    const campaign::SlurmArrayShard slurm =
        shardGiven ? campaign::SlurmArrayShard{} : campaign::slurmArrayShard(campaign::processEnvironment());
    if (!slurm.error.empty())
    {
        fmt::print(stderr, "{}: {}; or give --shard I/K\n", program, slurm.error);
        return kExitInvalidInput;
    }
    if (slurm.shard)
    {
        options.shard = fmt::format("{}/{}", slurm.shard->index, slurm.shard->count);
        if (!options.quiet)
            fmt::print(stderr, "{}: shard {} from the Slurm job array ({})\n", program, options.shard, slurm.origin);
    }
    // The runs execute this very binary through /proc/self/exe, which stays valid even when
    // the file is rebuilt or replaced during a long campaign.
    options.executable = "/proc/self/exe";
    return finish(campaign::runCampaign(options), program, options.quiet);
}

int mergeCommand(const CampaignArguments &args)
{
    return finish(campaign::mergeCampaigns(args.mergeDirs, args.options.out), "auvplan campaign merge",
                  args.options.quiet);
}
} // namespace

void addCampaignCommand(CLI::App &app, int &exitCode)
{
    auto args = std::make_shared<CampaignArguments>();
    campaign::CampaignOptions &o = args->options;
    CLI::App *command = app.add_subcommand(
        "campaign", "Fly N random fish-farm scenarios, J processes at a time; CSV, summary.json and every failure");
    command->add_option("--count", o.count, "Number of scenarios of the whole campaign (all shards)");
    command->add_option("--seed", o.seed, "Campaign seed: scenario i gets seed S + i (default 1)");
    command->add_option("--jobs", o.jobs, "Runs at a time, each a separate process (default 1)")
        ->check(CLI::Range(1, campaign::kMaxJobs));
    CLI::Option *shard = command->add_option(
        "--shard", o.shard,
        "Run only the scenarios with index % K == I - 1 (default 1/1, or in a Slurm job array the task's: "
        "SLURM_ARRAY_TASK_ID, _MIN and _COUNT); merge the shards' directories");
    command->add_option("--out", o.out, "Output directory (required)");
    command->add_option("--global-planner", o.globalPlanner, "Global planner of every run (default: the scenario's)");
    command->add_flag("--wall-clock", o.wallClock,
                      "Run with the local planner's wall-clock deadlines (default: --deterministic runs)");
    command
        ->add_option("--run-timeout", o.runTimeoutS,
                     "Wall-clock seconds a run may take before it is stopped (default 1800)")
        ->check(CLI::PositiveNumber);
    command->add_option("--goal-target", o.goalTarget, "Percent of goals to reach for exit status 0 (default 98)")
        ->check(CLI::Range(0.0, 100.0));
    command->add_flag("--keep-runs", o.keepRuns, "Keep the run files of passing scenarios too");
    command->add_flag("--sea", o.sea,
                      "Scenarios in the sea: currents (some with profile, tide, Gauss-Markov), dynamic vehicles, "
                      "sensors with range and noise (the same cages, obstacles and goals as without)");
    command->add_flag("--fish", o.fish,
                      "A school of 1,000 fish in every cage (world.fish; the NMPC's disturbance cost at its default)");
    command->add_flag(
        "--net", o.net,
        "With --sea: a deforming net in every cage (world.cage.net; solidity 0.15-0.3, at least 25 kg/m, "
        "weighted so that at the strongest current the planners give up at most 10-40 % of the cage and the wall "
        "keeps 60 % of the radius)");
    command
        ->add_option("--net-calibration", o.netCalibration,
                     "With --net: world.cage.net.calibration of every net (default full_scale: the loads scaled to "
                     "the full-scale cages' volume loss, docs/net.md; mechanical: Loland's loads as they are; where "
                     "the heaviest weight, 64 times "
                     "the lightest, does not keep the wall at 60 % of the radius, it keeps the calibration's half)")
        ->check(CLI::IsMember({"full_scale", "mechanical"}));
    command->add_option("--max-current", o.maxCurrent, "With --sea: the fastest surface current, m/s (default 0.5)")
        ->check(CLI::Range(0.0, 3.0));
    command
        ->add_option("--sea-vehicle", o.seaVehicleModel,
                     "With --sea: every vehicle's model (default bluerov2_heavy; remus100)")
        ->check(CLI::IsMember({"bluerov2_heavy", "remus100"}));
    command
        ->add_option("--planning-model", o.planningModel,
                     "With --sea: what the NMPC assumes, planner.local.model (default dynamic; kinematic: the thesis)")
        ->check(CLI::IsMember({"kinematic", "dynamic"}));
    command
        ->add_option("--solver", o.solver,
                     "planner.local.solver of every scenario: fast (the default; Ipopt its fallback) or ipopt")
        ->check(CLI::IsMember({"fast", "ipopt"}));
    command
        ->add_option("--prediction", o.prediction,
                     "With --sea: how the planners predict moving obstacles, planner.prediction (default: "
                     "periodic, tracks that estimate a rate of turn and, for one that repeats itself, its "
                     "history; coordinated_turn, those tracks alone; constant_velocity; drawn: as the generator "
                     "draws it without --sea)")
        ->check(CLI::IsMember({"constant_velocity", "coordinated_turn", "periodic", "drawn"}));
    command->add_flag("--quiet", o.quiet, "No progress and no report");
    CLI::App *merge = command->add_subcommand("merge", "Combine the directories of campaign shards into one");
    merge->add_option("DIRS", args->mergeDirs, "Campaign directories (one per shard)")->required();
    merge->add_option("--out", o.out, "Output directory")->required();
    merge->add_flag("--quiet", o.quiet, "No report");
    command->callback(
        [args, command, merge, shard, &exitCode] {
            exitCode =
                command->got_subcommand(merge) ? mergeCommand(*args) : runCommand(args->options, shard->count() > 0);
        });
}

} // namespace auvplan::apps
