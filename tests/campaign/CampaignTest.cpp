// `auvplan campaign` end to end (the binary, as users and batch schedulers call it): the
// files it writes, shards (also a Slurm job array's) and merge, failing scenarios saved for
// replay, stopped runs, and usage errors.
#include "support/RunAuvplan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <utility>

namespace
{
using auvplan::test::Outcome;
using auvplan::test::runAuvplan;
namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;

fs::path scratch(const std::string &name)
{
    const fs::path dir = fs::temp_directory_path() / ("auvplan-campaign-" + std::to_string(getpid()) + "-" + name);
    fs::remove_all(dir);
    return dir;
}

json readJson(const fs::path &path)
{
    std::ifstream in(path);
    json j;
    in >> j;
    return j;
}

std::string readText(const fs::path &path)
{
    std::ifstream in(path);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// results.jsonl by seed.
std::map<std::uint64_t, json> rowsOf(const fs::path &dir)
{
    std::map<std::uint64_t, json> rows;
    std::ifstream in(dir / "results.jsonl");
    std::string line;
    while (std::getline(in, line))
        if (!line.empty())
        {
            const json row = json::parse(line);
            rows[row.at("seed").get<std::uint64_t>()] = row;
        }
    return rows;
}

std::size_t lines(const std::string &text)
{
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}
} // namespace

TEST(Campaign, WritesRowsSummaryAndScenariosAndShardsMergeToTheSame)
{
    const fs::path whole = scratch("whole");
    const Outcome o = runAuvplan("campaign --count 4 --seed 1000 --jobs 2 --out " + whole.string());
    ASSERT_TRUE(o.status == 0 || o.status == 1) << o.output;
    EXPECT_THAT(o.output, HasSubstr("campaign: 4 scenario(s)"));
    const json summary = readJson(whole / "summary.json");
    for (const char *key : {"count", "collisions", "goals_reached", "goals_total", "failures_by_reason", "targets",
                            "wall_time_s", "date", "failures"})
        EXPECT_TRUE(summary.contains(key)) << key;
    EXPECT_EQ(summary["count"], 4);
    EXPECT_EQ(o.status == 0, summary["targets"]["met"].get<bool>());
    // The 95 % upper bound on the share of scenarios with a collision: exact, 1 - 0.05^(1/n)
    // when none is seen (the rule of three, 3 / n, for large n).
    const int withCollisions = summary["scenarios_with_collisions"].get<int>();
    const double upper = summary["scenario_collision_rate"]["upper_95"].get<double>();
    if (withCollisions == 0)
        EXPECT_NEAR(upper, 1.0 - std::pow(0.05, 1.0 / 4.0), 1e-9);
    else
        EXPECT_GT(upper, withCollisions / 4.0);
    EXPECT_EQ(lines(readText(whole / "campaign.csv")), 5u); // header and a row per scenario
    EXPECT_THAT(readText(whole / "campaign.csv"), HasSubstr("index,seed,file,vehicles,goals_reached,goals_total"));
    const auto rows = rowsOf(whole);
    ASSERT_EQ(rows.size(), 4u);
    int missed = 0;
    for (std::uint64_t seed = 1000; seed < 1004; ++seed)
    {
        ASSERT_EQ(rows.count(seed), 1u) << seed;
        const json &row = rows.at(seed);
        EXPECT_TRUE(fs::exists(whole / row["file"].get<std::string>())) << row["file"];
        EXPECT_GE(row["goals_total"].get<int>(), row["vehicles"].get<int>());
        missed += row["goals_total"].get<int>() - row["goals_reached"].get<int>();
        if (row["reason"] != "none")
        {
            EXPECT_TRUE(fs::exists(whole / "failures" / ("random_" + std::to_string(seed) + ".yaml")));
            EXPECT_TRUE(fs::exists(whole / "runs" / ("random_" + std::to_string(seed)) / "events.jsonl"));
        }
        else
        {
            EXPECT_FALSE(fs::exists(whole / "runs" / ("random_" + std::to_string(seed)))); // passing runs are not kept
        }
    }
    // Missed goals add up by reason.
    int byReason = 0;
    for (const auto &[reason, n] : summary["failures_by_reason"].items())
        if (reason != "collision" && reason != "motion_check")
            byReason += n.get<int>();
    EXPECT_EQ(byReason, missed);
    // Points of interest add up too, and none is counted both observed and unreachable.
    int poisTotal = 0, poisObserved = 0;
    for (const auto &[seed, row] : rows)
    {
        EXPECT_LE(row["pois_observed"].get<int>() + row["pois_unreachable"].get<int>(), row["pois_total"].get<int>())
            << seed;
        EXPECT_THAT(row["inspection"].get<std::string>(), ::testing::AnyOf("route", "opportunistic")) << seed;
        poisTotal += row["pois_total"].get<int>();
        poisObserved += row["pois_observed"].get<int>();
    }
    EXPECT_GT(poisTotal, 0);
    EXPECT_EQ(summary["points_of_interest"]["all"]["total"].get<int>(), poisTotal);
    EXPECT_EQ(summary["points_of_interest"]["all"]["observed"].get<int>(), poisObserved);

    // Two shards, round robin, then merged: the same scenarios, the same totals.
    const fs::path first = scratch("shard1");
    const fs::path second = scratch("shard2");
    const fs::path merged = scratch("merged");
    EXPECT_LE(runAuvplan("campaign --count 4 --seed 1000 --shard 1/2 --quiet --out " + first.string()).status, 1);
    EXPECT_LE(runAuvplan("campaign --count 4 --seed 1000 --shard 2/2 --quiet --out " + second.string()).status, 1);
    const auto firstRows = rowsOf(first);
    ASSERT_EQ(firstRows.size(), 2u);
    EXPECT_EQ(firstRows.count(1000), 1u); // index 0
    EXPECT_EQ(firstRows.count(1002), 1u); // index 2
    const Outcome m =
        runAuvplan("campaign merge " + first.string() + " " + second.string() + " --out " + merged.string());
    ASSERT_LE(m.status, 1) << m.output;
    const json mergedSummary = readJson(merged / "summary.json");
    EXPECT_EQ(mergedSummary["count"], 4);
    EXPECT_EQ(mergedSummary["campaign_count"], 4);
    EXPECT_EQ(mergedSummary["goals_total"], summary["goals_total"]);
    EXPECT_EQ(mergedSummary["points_of_interest"], summary["points_of_interest"]);
    EXPECT_EQ(mergedSummary["shards"], json::array({"1/2", "2/2"}));
    const auto mergedRows = rowsOf(merged);
    ASSERT_EQ(mergedRows.size(), 4u);
    for (const auto &[seed, row] : mergedRows)
    {
        EXPECT_EQ(row["index"], rows.at(seed)["index"]);
        EXPECT_EQ(row["vehicles"], rows.at(seed)["vehicles"]);
        EXPECT_EQ(row["goals_total"], rows.at(seed)["goals_total"]);
        // A shard generates exactly the scenario the whole campaign did.
        EXPECT_EQ(readText(merged / row["file"].get<std::string>()), readText(whole / row["file"].get<std::string>()));
    }
    // Merging a part twice is an error (the same seed would count twice).
    EXPECT_EQ(
        runAuvplan("campaign merge " + first.string() + " " + first.string() + " --out " + scratch("twice").string())
            .status,
        2);
    for (const fs::path &d : {whole, first, second, merged})
        fs::remove_all(d);
}

TEST(Campaign, FailingScenariosAreSavedWithTheirReplay)
{
    // An unknown global planner makes every run refuse its input: every scenario fails with
    // the typed reason "invalid", is saved under failures/ and listed in replay.sh.
    const fs::path dir = scratch("failing");
    const Outcome o = runAuvplan("campaign --count 2 --seed 7 --global-planner NoSuchPlanner --out " + dir.string());
    EXPECT_EQ(o.status, 1) << o.output;
    EXPECT_THAT(o.output, HasSubstr("random_7: invalid"));
    const json summary = readJson(dir / "summary.json");
    EXPECT_EQ(summary["scenarios_failed"], 2);
    EXPECT_EQ(summary["goals_reached"], 0);
    EXPECT_EQ(summary["failures_by_reason"]["invalid"], summary["goals_total"]);
    EXPECT_FALSE(summary["targets"]["met"].get<bool>());
    ASSERT_EQ(summary["failures"].size(), 2u);
    const std::string replay = readText(dir / "failures" / "replay.sh");
    for (const char *seed : {"7", "8"})
    {
        const std::string name = std::string("random_") + seed;
        EXPECT_TRUE(fs::exists(dir / "failures" / (name + ".yaml"))) << name;
        EXPECT_THAT(replay, HasSubstr("failures/" + name + ".yaml"));
        EXPECT_TRUE(fs::exists(dir / "runs" / name / "log.txt")) << name;
    }
    EXPECT_THAT(replay, HasSubstr("--global-planner NoSuchPlanner"));
    // The saved file is an ordinary scenario: `auvplan check` takes it.
    EXPECT_EQ(runAuvplan("check " + (dir / "failures" / "random_7.yaml").string()).status, 0);
    fs::remove_all(dir);
}

TEST(Campaign, RunsOverTheirWallTimeAreStoppedAndReported)
{
    const fs::path dir = scratch("timeout");
    const Outcome o = runAuvplan("campaign --count 1 --seed 3 --run-timeout 0.001 --quiet --out " + dir.string());
    EXPECT_EQ(o.status, 1) << o.output;
    const json summary = readJson(dir / "summary.json");
    EXPECT_EQ(summary["failures_by_reason"]["run_timeout"], summary["goals_total"]);
    EXPECT_FALSE(summary["targets"]["no_crash_or_hang"].get<bool>());
    fs::remove_all(dir);
}

TEST(Campaign, ATaskOfASlurmJobArrayRunsItsShardUnlessOneIsGiven)
{
    // Task 5 of --array=4-5 is shard 2/2: of a campaign of 3, only index 1 (seed 201).
    const fs::path dir = scratch("slurm");
    const std::string task =
        "SLURM_ARRAY_TASK_ID=5 SLURM_ARRAY_TASK_MIN=4 SLURM_ARRAY_TASK_MAX=5 SLURM_ARRAY_TASK_COUNT=2";
    Outcome o = runAuvplan("campaign --count 3 --seed 200 --out " + dir.string(), task);
    ASSERT_LE(o.status, 1) << o.output;
    EXPECT_THAT(o.output, HasSubstr("auvplan campaign: shard 2/2 from the Slurm job array (SLURM_ARRAY_TASK_ID=5 of "
                                    "SLURM_ARRAY_TASK_COUNT=2, SLURM_ARRAY_TASK_MIN=4)"));
    const json summary = readJson(dir / "summary.json");
    EXPECT_EQ(summary["shards"], json::array({"2/2"}));
    EXPECT_THAT(summary["command"].get<std::string>(), HasSubstr("--shard 2/2"));
    const auto rows = rowsOf(dir);
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows.begin()->first, 201u);
    fs::remove_all(dir);

    // An explicit --shard wins: the variables are not even read (here they are bad).
    o = runAuvplan("campaign --count 1 --seed 200 --shard 2/2 --out " + dir.string(),
                   "SLURM_ARRAY_TASK_ID=x SLURM_ARRAY_TASK_COUNT=4");
    EXPECT_LE(o.status, 1) << o.output;
    EXPECT_THAT(o.output, Not(HasSubstr("SLURM")));
    EXPECT_EQ(readJson(dir / "summary.json")["shards"], json::array({"2/2"}));
    fs::remove_all(dir);
}

TEST(Campaign, BadSlurmArrayVariablesExitTwoNamingThem)
{
    const fs::path dir = scratch("slurm-bad");
    const std::pair<const char *, const char *> cases[] = {
        {"SLURM_ARRAY_TASK_ID=x SLURM_ARRAY_TASK_COUNT=4",
         "SLURM_ARRAY_TASK_ID must be a non-negative integer, got \"x\""},
        {"SLURM_ARRAY_TASK_ID=4 SLURM_ARRAY_TASK_COUNT=4", "SLURM_ARRAY_TASK_ID = 4 is not a task of the array"},
        {"SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_MAX=7",
         "the Slurm job array is not a range"},
        {"SLURM_ARRAY_TASK_ID=1", "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not"}};
    for (const auto &[environment, error] : cases)
    {
        const Outcome o = runAuvplan("campaign --count 2 --quiet --out " + dir.string(), environment);
        EXPECT_EQ(o.status, 2) << environment << "\n" << o.output;
        EXPECT_THAT(o.output, HasSubstr(std::string("auvplan campaign: ") + error)) << environment;
        EXPECT_THAT(o.output, HasSubstr("or give --shard I/K")) << environment;
        EXPECT_FALSE(fs::exists(dir)) << environment; // refused before anything is written
    }
}

TEST(Campaign, UsageErrorsExitTwo)
{
    EXPECT_EQ(runAuvplan("campaign --out " + scratch("usage").string()).status, 2); // no --count
    EXPECT_EQ(runAuvplan("campaign --count 2").status, 2);                          // no --out
    EXPECT_EQ(runAuvplan("campaign --count 2 --shard 3/2 --out " + scratch("usage").string()).status, 2);
    EXPECT_EQ(runAuvplan("campaign --count 2 --shard x --out " + scratch("usage").string()).status, 2);
    EXPECT_EQ(runAuvplan("campaign --count 2 --jobs 0 --out " + scratch("usage").string()).status, 2);
    EXPECT_EQ(runAuvplan("campaign merge /nonexistent-campaign --out " + scratch("usage").string()).status, 2);
    fs::remove_all(scratch("usage"));
}
