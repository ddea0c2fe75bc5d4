/**
 * @file CampaignCommand.cpp
 * @brief `auvplan campaign`: many random scenarios (campaign/ScenarioGenerator.h), each flown
 *        by a separate `auvplan run` process, summarised with typed failure reasons.
 *
 *   auvplan campaign --count N --seed S [--jobs J] [--shard I/K] --out DIR
 *   auvplan campaign merge DIR1 DIR2 ... --out DIR
 *
 * Scenario i (0-based) has seed S + i. `--shard I/K` runs the indices i with i % K == I - 1,
 * so K shards on K machines together run the whole campaign with the same seeds; `merge`
 * combines their directories. Runs are processes, not threads: Ipopt 3.11's MUMPS is not
 * thread-safe, and a crash or hang of one run must not take the campaign with it.
 *
 * DIR gets:
 *   campaign.csv          a row per scenario
 *   results.jsonl         the same rows as JSON (what merge reads)
 *   summary.json          count, collisions, goals_reached, goals_total, failures_by_reason, ...
 *   scenarios/random_<seed>.yaml   every generated scenario
 *   failures/random_<seed>.yaml    every failing scenario, and failures/replay.sh to replay them
 *   runs/random_<seed>/   the run files of failing scenarios (all with --keep-runs)
 * Every file is rewritten after each run, so an interrupted campaign leaves what it did.
 */
#include "apps/Commands.h"
#include "campaign/ScenarioGenerator.h"
#include "report/RunOutput.h"
#include "sim/FailureReason.h"

#include <CLI/CLI.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

extern char **environ;

namespace auvplan::apps
{
namespace
{
namespace fs = std::filesystem;
using mission::FailureReason;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

/// The share of goals the campaign must reach (issue 8's target), in percent.
constexpr double kDefaultGoalTarget = 98.0;

struct CampaignArguments
{
    std::optional<std::size_t> count;
    std::uint64_t seed{1};
    int jobs{1};
    std::string shard{"1/1"};
    std::string out;
    std::string globalPlanner;
    bool wallClock{false};
    double runTimeoutS{1800.0};
    bool keepRuns{false};
    bool quiet{false};
    double goalTarget{kDefaultGoalTarget};
    std::vector<std::string> mergeDirs;
};

/// One scenario's outcome: a row of campaign.csv and a line of results.jsonl.
struct Row
{
    std::size_t index{0};
    std::uint64_t seed{0};
    std::string file; ///< relative to the campaign directory
    int vehicles{0};
    int goalsReached{0};
    int goalsTotal{0};
    int collidedVehicles{0};
    int collidedAfterLastGoal{0}; ///< of those, vehicles hit after they had reached every goal (parked)
    double minClearance{std::numeric_limits<double>::quiet_NaN()};
    double duration{0.0};                ///< s, the longest vehicle's mission (simulated)
    double simulatedTime{0.0};           ///< s
    double wallTime{0.0};                ///< s, of the run process
    int exitStatus{-1};                  ///< of the run; -1 when it ended on a signal or did not run
    std::string reason{"none"};          ///< the scenario's first failure class
    std::map<std::string, int> failures; ///< missed goals by class, collided vehicles as "collision"
    std::string detail;                  ///< the run's one-line failure
    int fallbacks{0};
    int globalReplans{0};
    int poisObserved{0};    ///< points of interest observed by some vehicle
    int poisTotal{0};       ///< points of interest in the world
    int poisUnreachable{0}; ///< of those, points with no free viewpoint (cannot be observed)
    std::string inspection; ///< planner.inspection of the scenario: route or opportunistic

    bool failed() const { return reason != "none"; }

    json toJson() const
    {
        return {{"index", index},
                {"seed", seed},
                {"file", file},
                {"vehicles", vehicles},
                {"goals_reached", goalsReached},
                {"goals_total", goalsTotal},
                {"collided_vehicles", collidedVehicles},
                {"collided_after_last_goal", collidedAfterLastGoal},
                {"min_clearance_m", std::isfinite(minClearance) ? json(minClearance) : json(nullptr)},
                {"duration_s", duration},
                {"simulated_time_s", simulatedTime},
                {"wall_time_s", wallTime},
                {"exit_status", exitStatus},
                {"reason", reason},
                {"failures", failures},
                {"detail", detail},
                {"fallbacks", fallbacks},
                {"global_replans", globalReplans},
                {"pois_observed", poisObserved},
                {"pois_total", poisTotal},
                {"pois_unreachable", poisUnreachable},
                {"inspection", inspection}};
    }

    static Row fromJson(const json &j)
    {
        Row r;
        r.index = j.at("index").get<std::size_t>();
        r.seed = j.at("seed").get<std::uint64_t>();
        r.file = j.at("file").get<std::string>();
        r.vehicles = j.at("vehicles").get<int>();
        r.goalsReached = j.at("goals_reached").get<int>();
        r.goalsTotal = j.at("goals_total").get<int>();
        r.collidedVehicles = j.at("collided_vehicles").get<int>();
        r.collidedAfterLastGoal = j.value("collided_after_last_goal", 0);
        if (j.at("min_clearance_m").is_number())
            r.minClearance = j.at("min_clearance_m").get<double>();
        r.duration = j.at("duration_s").get<double>();
        r.simulatedTime = j.at("simulated_time_s").get<double>();
        r.wallTime = j.at("wall_time_s").get<double>();
        r.exitStatus = j.at("exit_status").get<int>();
        r.reason = j.at("reason").get<std::string>();
        r.failures = j.at("failures").get<std::map<std::string, int>>();
        r.detail = j.at("detail").get<std::string>();
        r.fallbacks = j.value("fallbacks", 0);
        r.globalReplans = j.value("global_replans", 0);
        r.poisObserved = j.value("pois_observed", 0);
        r.poisTotal = j.value("pois_total", 0);
        r.poisUnreachable = j.value("pois_unreachable", 0);
        r.inspection = j.value("inspection", "");
        return r;
    }
};

std::string csvField(const std::string &text)
{
    if (text.find_first_of(",\"\n") == std::string::npos)
        return text;
    std::string quoted = "\"";
    for (const char c : text)
    {
        if (c == '"')
            quoted += '"';
        quoted += c == '\n' ? ' ' : c;
    }
    return quoted + "\"";
}

std::string scenarioName(std::uint64_t seed)
{
    return fmt::format("random_{}", seed);
}

std::string writeFile(const fs::path &path, const std::string &text)
{
    const fs::path temporary = path.string() + ".tmp";
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out << text;
        if (!out)
            return fmt::format("cannot write {}: {}", temporary.string(), std::strerror(errno));
    }
    std::error_code ec;
    fs::rename(temporary, path, ec); // readers never see half a file
    return ec ? fmt::format("cannot write {}: {}", path.string(), ec.message()) : "";
}

std::string isoDate()
{
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return text;
}

std::string hostName()
{
    char name[256] = {};
    if (gethostname(name, sizeof name - 1) != 0)
        return "unknown";
    return name;
}

std::string formatDuration(double seconds)
{
    const auto s = static_cast<long>(std::max(0.0, seconds));
    if (s >= 3600)
        return fmt::format("{}h{:02}m", s / 3600, (s / 60) % 60);
    if (s >= 60)
        return fmt::format("{}m{:02}s", s / 60, s % 60);
    return fmt::format("{}s", s);
}

/// How the campaign was run (what summary.json records besides the rows).
struct CampaignInfo
{
    std::size_t campaignCount{0};     ///< scenarios of the whole campaign (all shards)
    std::vector<std::uint64_t> seeds; ///< campaign seeds
    std::vector<std::string> shards;  ///< "I/K" of every part
    int jobs{1};
    bool deterministic{true};
    std::string globalPlanner;
    double wallTimeS{0.0}; ///< campaign wall time (sum over merged parts)
    std::string command;
    double goalTarget{kDefaultGoalTarget};
};

/// The replay command of a failure, relative to the campaign directory @p dir.
std::string replayCommand(const Row &row, const std::string &dir, const CampaignInfo &info)
{
    std::string command = fmt::format("auvplan run {}/failures/{}.yaml --out {}/replay/{}", dir, scenarioName(row.seed),
                                      dir, scenarioName(row.seed));
    if (info.deterministic)
        command += " --deterministic";
    if (!info.globalPlanner.empty())
        command += " --global-planner " + info.globalPlanner;
    return command;
}

/// One-sided 95 % upper confidence bound on a rate seen @p k times in @p n trials (exact,
/// Clopper-Pearson: about 3 / n when k = 0, the "rule of three").
double upperBound95(int k, int n)
{
    if (n <= 0)
        return 1.0;
    if (k >= n)
        return 1.0;
    return boost::math::ibeta_inv(static_cast<double>(k + 1), static_cast<double>(n - k), 0.95);
}

json summaryOf(const std::vector<Row> &rows, const CampaignInfo &info, const std::string &dir)
{
    int goalsReached = 0;
    int goalsTotal = 0;
    int collisions = 0;
    int collisionsAfterLastGoal = 0;
    int scenariosWithCollisions = 0;
    int failed = 0;
    int unexplained = 0;
    double minClearance = std::numeric_limits<double>::infinity();
    double simulated = 0.0;
    std::map<std::string, int> failures;
    std::map<std::string, int> scenariosByReason;
    std::vector<double> wall;
    json failureList = json::array();
    // Points of interest, by inspection mode.
    struct PoiTally
    {
        int observed{0};
        int total{0};
        int unreachable{0}; ///< without a free viewpoint

        void add(int o, int t, int u)
        {
            observed += o;
            total += t;
            unreachable += u;
        }
        json toJson() const { return {{"observed", observed}, {"total", total}, {"unreachable", unreachable}}; }
    };
    std::map<std::string, PoiTally> pois;
    for (const Row &r : rows)
    {
        pois[r.inspection.empty() ? "unknown" : r.inspection].add(r.poisObserved, r.poisTotal, r.poisUnreachable);
        goalsReached += r.goalsReached;
        goalsTotal += r.goalsTotal;
        collisions += r.collidedVehicles;
        collisionsAfterLastGoal += r.collidedAfterLastGoal;
        scenariosWithCollisions += r.collidedVehicles > 0 ? 1 : 0;
        if (std::isfinite(r.minClearance))
            minClearance = std::min(minClearance, r.minClearance);
        simulated += r.simulatedTime;
        wall.push_back(r.wallTime);
        for (const auto &[reason, n] : r.failures)
        {
            failures[reason] += n;
            if (reason == mission::toString(FailureReason::Unexplained))
                unexplained += n;
        }
        if (r.failed())
        {
            ++failed;
            ++scenariosByReason[r.reason];
            failureList.push_back({{"seed", r.seed},
                                   {"file", fmt::format("failures/{}.yaml", scenarioName(r.seed))},
                                   {"run", fmt::format("runs/{}", scenarioName(r.seed))},
                                   {"reason", r.reason},
                                   {"failures", r.failures},
                                   {"detail", r.detail},
                                   {"replay", replayCommand(r, dir, info)}});
        }
    }
    json poiSummary = json::object();
    PoiTally allPois;
    for (const auto &[mode, tally] : pois)
    {
        allPois.add(tally.observed, tally.total, tally.unreachable);
        poiSummary[mode] = tally.toJson();
    }
    poiSummary["all"] = allPois.toJson();
    const double percent = goalsTotal > 0 ? 100.0 * goalsReached / goalsTotal : 100.0;
    const mission::Percentiles p = mission::percentiles(wall);
    double wallTotal = 0.0;
    for (const double w : wall)
        wallTotal += w;
    const bool typed = unexplained == 0;
    const bool noCrash = failures.count("crash") == 0 && failures.count("run_timeout") == 0;
    const auto rounded = [](double v, double unit) { return std::round(v / unit) * unit; };
    json summary = {
        {"count", rows.size()},
        {"campaign_count", info.campaignCount},
        {"seeds", info.seeds},
        {"shards", info.shards},
        {"generator_version", mission::kGeneratorVersion},
        {"scenarios_failed", failed},
        {"collisions", collisions},
        {"collisions_after_last_goal", collisionsAfterLastGoal},
        {"scenarios_with_collisions", scenariosWithCollisions},
        {"scenario_collision_rate",
         {{"observed",
           rows.empty() ? 0.0 : static_cast<double>(scenariosWithCollisions) / static_cast<double>(rows.size())},
          {"upper_95", upperBound95(scenariosWithCollisions, static_cast<int>(rows.size()))},
          {"method", "one-sided 95 % Clopper-Pearson upper bound on the share of scenarios with a collision "
                     "(about 3 / count when none is seen)"}}},
        {"motion_check_failures", failures.count("motion_check") ? failures.at("motion_check") : 0},
        {"goals_reached", goalsReached},
        {"goals_total", goalsTotal},
        {"goals_reached_percent", rounded(percent, 0.01)},
        {"failures_by_reason", failures},
        {"scenarios_by_reason", scenariosByReason},
        {"min_clearance_m", std::isfinite(minClearance) ? json(minClearance) : json(nullptr)},
        {"points_of_interest", poiSummary},
        {"targets",
         {{"zero_collisions", collisions == 0},
          {"goals_reached_percent_at_least", info.goalTarget},
          {"goals_reached", percent >= info.goalTarget},
          {"every_miss_typed", typed},
          {"no_crash_or_hang", noCrash},
          {"motion_checks_passed", failures.count("motion_check") == 0},
          {"met",
           collisions == 0 && percent >= info.goalTarget && typed && noCrash && failures.count("motion_check") == 0}}},
        {"simulated_time_s", rounded(simulated, 0.001)},
        {"run_wall_time_s",
         {{"p50", rounded(p.p50, 0.001)},
          {"p95", rounded(p.p95, 0.001)},
          {"max", rounded(p.max, 0.001)},
          {"total", rounded(wallTotal, 0.001)}}},
        {"wall_time_s", rounded(info.wallTimeS, 0.001)},
        {"jobs", info.jobs},
        {"deterministic", info.deterministic},
        {"global_planner", info.globalPlanner.empty() ? "scenario's (RRTstar)" : info.globalPlanner},
        {"date", isoDate()},
        {"host", hostName()},
        {"command", info.command},
        {"failures", failureList},
        {"notes",
         "failures_by_reason counts missed goals by class (they add up to goals_total - goals_reached), collided "
         "vehicles as \"collision\" and vehicles that failed the motion check (a jump, or a turn or climb above the "
         "scenario's limits) as \"motion_check\"; scenarios_by_reason counts failed scenarios by their first failure; "
         "points_of_interest counts points observed by some vehicle, by the scenarios' planner.inspection (route: "
         "every point gets a viewpoint on a global path; opportunistic: the thesis's, only points in reach), and "
         "those with no free viewpoint (unreachable: they cannot be observed)."}};
    return summary;
}

std::string csvOf(const std::vector<Row> &rows)
{
    std::string csv = "index,seed,file,vehicles,goals_reached,goals_total,collided,collided_vehicles,"
                      "collided_after_last_goal,min_clearance_m,duration_s,simulated_time_s,wall_time_s,exit_status,"
                      "reason,failures,fallbacks,global_replans,pois_observed,pois_total,pois_unreachable,inspection,"
                      "detail\n";
    for (const Row &r : rows)
    {
        std::string failures;
        for (const auto &[reason, n] : r.failures)
            failures += fmt::format("{}{}:{}", failures.empty() ? "" : ";", reason, n);
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{:.3f},{:.3f},{:.3f},{},{},{},{},{},{},{},{},{},{}\n",
                           r.index, r.seed, csvField(r.file), r.vehicles, r.goalsReached, r.goalsTotal,
                           r.collidedVehicles > 0, r.collidedVehicles, r.collidedAfterLastGoal,
                           std::isfinite(r.minClearance) ? fmt::format("{:.4f}", r.minClearance) : "", r.duration,
                           r.simulatedTime, r.wallTime, r.exitStatus, r.reason, failures, r.fallbacks, r.globalReplans,
                           r.poisObserved, r.poisTotal, r.poisUnreachable, r.inspection, csvField(r.detail));
    }
    return csv;
}

std::string replayScript(const std::vector<Row> &rows, const std::string &dir, const CampaignInfo &info)
{
    std::string script =
        "#!/bin/sh\n# Replays every failing scenario of the campaign (auvplan on PATH, or set AUVPLAN).\n";
    script += "AUVPLAN=${AUVPLAN:-auvplan}\n";
    for (const Row &r : rows)
        if (r.failed())
        {
            std::string command = replayCommand(r, dir, info);
            command.replace(0, std::string("auvplan").size(), "\"$AUVPLAN\"");
            script += fmt::format("# {}: {}\n{}\n", r.reason, r.detail, command);
        }
    return script;
}

/// Writes campaign.csv, results.jsonl, summary.json and failures/replay.sh of @p dir.
std::string writeCampaignFiles(const fs::path &dir, std::vector<Row> rows, const CampaignInfo &info)
{
    std::sort(rows.begin(), rows.end(), [](const Row &a, const Row &b) { return a.index < b.index; });
    std::string jsonl;
    for (const Row &r : rows)
        jsonl += r.toJson().dump() + "\n";
    for (const auto &[name, text] : std::vector<std::pair<fs::path, std::string>>{
             {dir / "campaign.csv", csvOf(rows)},
             {dir / "results.jsonl", jsonl},
             {dir / "summary.json", summaryOf(rows, info, dir.string()).dump(2) + "\n"},
             {dir / "failures" / "replay.sh", replayScript(rows, dir.string(), info)}})
    {
        if (const std::string error = writeFile(name, text); !error.empty())
            return error;
    }
    return "";
}

/// What a finished run's summary.json says, into @p row.
void readRunSummary(const fs::path &runDir, Row &row)
{
    std::ifstream in(runDir / "summary.json");
    json summary;
    try
    {
        if (!in)
            throw std::runtime_error("no summary.json");
        in >> summary;
    }
    catch (const std::exception &e)
    {
        row.reason = mission::toString(FailureReason::Crash);
        row.failures[row.reason] += row.goalsTotal;
        row.detail =
            fmt::format("the run wrote no readable summary.json ({}); exit status {}", e.what(), row.exitStatus);
        return;
    }
    const std::string failure = summary.value("failure", "");
    row.detail = failure;
    row.simulatedTime = summary.value("simulated_time_s", 0.0);
    row.goalsReached = 0;
    row.goalsTotal = 0;
    row.minClearance = std::numeric_limits<double>::infinity();
    std::optional<std::string> first;
    const auto fail = [&](FailureReason reason)
    {
        const std::string name = mission::toString(reason);
        ++row.failures[name];
        if (!first)
            first = name;
    };
    const json vehicles = summary.value("vehicles", json::array());
    row.vehicles = static_cast<int>(vehicles.size());
    row.poisTotal = summary.value("points_of_interest", 0);
    row.poisUnreachable = static_cast<int>(summary.value("unreachable_pois", json::array()).size());
    row.inspection = summary.value("inspection", "");
    std::set<int> observed;
    for (const json &v : vehicles)
        for (const json &k : v.value("pois_observed", json::array()))
            observed.insert(k.get<int>());
    row.poisObserved = static_cast<int>(observed.size());
    for (const json &v : vehicles)
    {
        row.minClearance = std::min(row.minClearance, v.value("min_clearance_m", 0.0));
        row.duration = std::max(row.duration, v.value("duration_s", 0.0));
        row.fallbacks += v.value("fallbacks", 0);
        row.globalReplans += v.value("global_replans", 0);
        bool allReached = true;
        double lastGoal = 0.0;
        for (const json &g : v.value("goals", json::array()))
        {
            ++row.goalsTotal;
            if (g.value("reached", false))
            {
                ++row.goalsReached;
                lastGoal = std::max(lastGoal, g.value("time_s", 0.0));
                continue;
            }
            allReached = false;
            const std::string reason = g.value("reason", "");
            fail(reason.empty() ? mission::classifyRunFailure(failure) : mission::classifyGoalFailure(reason));
        }
        if (v.contains("motion_violation"))
            fail(FailureReason::MotionCheck);
        if (v.value("collided", false))
        {
            ++row.collidedVehicles;
            fail(FailureReason::Collision);
            // "... at t = 12.87 s": a vehicle hit while parked at its last goal.
            const std::string what = v.value("collision", "");
            const auto at = what.rfind("at t = ");
            if (allReached && at != std::string::npos && std::strtod(what.c_str() + at + 7, nullptr) > lastGoal)
                ++row.collidedAfterLastGoal;
        }
    }
    if (vehicles.empty())
        row.minClearance = std::numeric_limits<double>::quiet_NaN();
    if (!summary.value("success", false) && !first)
        fail(failure.empty() ? FailureReason::Unexplained : mission::classifyRunFailure(failure));
    row.reason = first.value_or(mission::toString(FailureReason::None));
    // Collisions come first: they are what a campaign must never see.
    if (row.collidedVehicles > 0)
        row.reason = mission::toString(FailureReason::Collision);
}

/// A run process.
struct Job
{
    Row row;
    fs::path runDir;
    pid_t pid{-1};
    Clock::time_point started;
    bool killed{false};
};

class Campaign
{
public:
    Campaign(const CampaignArguments &args, std::vector<std::size_t> indices, int shardIndex, int shardCount)
      : args_(args)
      , indices_(std::move(indices))
      , dir_(args.out)
      , live_(!args.quiet && isatty(fileno(stderr)))
    {
        info_.campaignCount = *args.count;
        info_.seeds = {args.seed};
        info_.shards = {fmt::format("{}/{}", shardIndex, shardCount)};
        info_.jobs = args.jobs;
        info_.deterministic = !args.wallClock;
        info_.globalPlanner = args.globalPlanner;
        info_.goalTarget = args.goalTarget;
        info_.command =
            fmt::format("auvplan campaign --count {} --seed {} --jobs {} --shard {}/{} --out {}{}{}", *args.count,
                        args.seed, args.jobs, shardIndex, shardCount, args.out, args.wallClock ? " --wall-clock" : "",
                        args.globalPlanner.empty() ? "" : " --global-planner " + args.globalPlanner);
    }

    int run()
    {
        const auto started = started_;
        if (const std::string error = prepare(); !error.empty())
        {
            fmt::print(stderr, "auvplan campaign: {}\n", error);
            return kExitInvalidInput;
        }
        std::size_t next = 0;
        std::vector<Job> running;
        while (next < indices_.size() || !running.empty())
        {
            while (next < indices_.size() && static_cast<int>(running.size()) < args_.jobs)
            {
                std::optional<Job> job = launch(indices_[next++]);
                if (job)
                    running.push_back(std::move(*job));
            }
            if (running.empty())
                continue;
            int status = 0;
            const pid_t pid = waitpid(-1, &status, WNOHANG);
            if (pid > 0)
            {
                const auto it =
                    std::find_if(running.begin(), running.end(), [pid](const Job &j) { return j.pid == pid; });
                if (it != running.end())
                {
                    Job job = std::move(*it);
                    running.erase(it);
                    complete(job, status);
                }
                continue;
            }
            if (pid < 0 && errno != EINTR)
            {
                fmt::print(stderr, "auvplan campaign: waitpid: {}\n", std::strerror(errno));
                return kExitInvalidInput;
            }
            for (Job &job : running)
                if (!job.killed &&
                    std::chrono::duration<double>(Clock::now() - job.started).count() > args_.runTimeoutS)
                {
                    kill(job.pid, SIGKILL);
                    job.killed = true;
                }
            info_.wallTimeS = std::chrono::duration<double>(Clock::now() - started).count();
            progress(running.size());
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        info_.wallTimeS = std::chrono::duration<double>(Clock::now() - started).count();
        if (const std::string error = writeCampaignFiles(dir_, rows_, info_); !error.empty())
        {
            fmt::print(stderr, "auvplan campaign: {}\n", error);
            return kExitInvalidInput;
        }
        clearProgress();
        return report(summaryOf(rows_, info_, dir_.string()), dir_, args_.quiet);
    }

private:
    std::string prepare()
    {
        std::error_code ec;
        for (const char *sub : {"scenarios", "runs", "failures"})
        {
            fs::create_directories(dir_ / sub, ec);
            if (ec)
                return fmt::format("cannot create {}: {}", (dir_ / sub).string(), ec.message());
        }
        // What an earlier campaign left in the same directory would mix with this one.
        for (const char *sub : {"runs", "failures", "scenarios"})
            for (const auto &entry : fs::directory_iterator(dir_ / sub, ec))
                if (entry.path().filename().string().rfind("random_", 0) == 0)
                    fs::remove_all(entry.path(), ec);
        // The runs execute this very binary through /proc/self/exe, which stays valid even
        // when the file is rebuilt or replaced during a long campaign.
        if (access("/proc/self/exe", X_OK) != 0)
            return fmt::format("cannot execute /proc/self/exe: {}", std::strerror(errno));
        executable_ = "/proc/self/exe";
        return writeCampaignFiles(dir_, rows_, info_);
    }

    std::optional<Job> launch(std::size_t index)
    {
        Job job;
        job.row.index = index;
        job.row.seed = mission::campaignScenarioSeed(args_.seed, index);
        const std::string name = scenarioName(job.row.seed);
        job.row.file = "scenarios/" + name + ".yaml";
        std::optional<mission::GeneratedScenario> generated;
        try
        {
            generated = mission::generateScenario(job.row.seed);
        }
        catch (const std::exception &e)
        {
            job.row.reason = mission::toString(FailureReason::InvalidInput);
            job.row.failures[job.row.reason] = 1;
            job.row.detail = std::string("the scenario generator failed: ") + e.what();
            finishRow(job.row, false);
            return std::nullopt;
        }
        job.row.vehicles = static_cast<int>(generated->scenario.vehicles.size());
        for (const auto &v : generated->scenario.vehicles)
            job.row.goalsTotal += static_cast<int>(v.goals.size());
        const fs::path scenarioFile = dir_ / job.row.file;
        job.runDir = dir_ / "runs" / name;
        std::error_code ec;
        fs::create_directories(job.runDir, ec);
        std::string error = writeFile(scenarioFile, generated->text);
        if (error.empty() && ec)
            error = ec.message();
        if (error.empty())
            error = spawn(scenarioFile, job);
        if (!error.empty())
        {
            job.row.reason = mission::toString(FailureReason::Crash);
            job.row.failures[job.row.reason] = job.row.goalsTotal;
            job.row.detail = "could not start the run: " + error;
            finishRow(job.row, true);
            return std::nullopt;
        }
        return job;
    }

    std::string spawn(const fs::path &scenarioFile, Job &job)
    {
        std::vector<std::string> argv{"auvplan", "run", scenarioFile.string(), "--out", job.runDir.string(), "--quiet"};
        if (!args_.wallClock)
            argv.emplace_back("--deterministic");
        if (!args_.globalPlanner.empty())
        {
            argv.emplace_back("--global-planner");
            argv.push_back(args_.globalPlanner);
        }
        std::vector<char *> cargv;
        for (std::string &a : argv)
            cargv.push_back(a.data());
        cargv.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        const std::string log = (job.runDir / "log.txt").string();
        posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(&actions, 1, 2);
        job.started = Clock::now();
        const int rc = posix_spawn(&job.pid, executable_.c_str(), &actions, nullptr, cargv.data(), environ);
        posix_spawn_file_actions_destroy(&actions);
        return rc == 0 ? "" : fmt::format("posix_spawn {}: {}", executable_, std::strerror(rc));
    }

    void complete(Job &job, int status)
    {
        Row &row = job.row;
        row.wallTime = std::chrono::duration<double>(Clock::now() - job.started).count();
        if (WIFEXITED(status))
            row.exitStatus = WEXITSTATUS(status);
        if (job.killed)
        {
            row.reason = mission::toString(FailureReason::RunTimeout);
            row.failures[row.reason] = row.goalsTotal;
            row.detail = fmt::format("the run took longer than {:g} s of wall time and was stopped", args_.runTimeoutS);
        }
        else if (WIFSIGNALED(status))
        {
            row.reason = mission::toString(FailureReason::Crash);
            row.failures[row.reason] = row.goalsTotal;
            row.detail = fmt::format("the run ended on signal {} ({}); see {}/log.txt", WTERMSIG(status),
                                     strsignal(WTERMSIG(status)), (fs::path("runs") / scenarioName(row.seed)).string());
        }
        else if (row.exitStatus == kExitInvalidInput)
        {
            row.reason = mission::toString(FailureReason::InvalidInput);
            row.failures[row.reason] = row.goalsTotal;
            std::ifstream log(job.runDir / "log.txt");
            std::string first;
            std::getline(log, first);
            row.detail = "the run refused its input: " + first;
        }
        else
            readRunSummary(job.runDir, row);
        finishRow(row, true);
        if (!row.failed() && !args_.keepRuns)
        {
            std::error_code ec;
            fs::remove_all(job.runDir, ec);
        }
    }

    void finishRow(const Row &row, bool hasFile)
    {
        if (row.failed() && hasFile)
        {
            std::error_code ec;
            fs::copy_file(dir_ / row.file, dir_ / "failures" / (scenarioName(row.seed) + ".yaml"),
                          fs::copy_options::overwrite_existing, ec);
        }
        rows_.push_back(row);
        goalsReached_ += row.goalsReached;
        goalsTotal_ += row.goalsTotal;
        collisions_ += row.collidedVehicles;
        failed_ += row.failed() ? 1 : 0;
        if (const std::string error = writeCampaignFiles(dir_, rows_, info_); !error.empty())
            fmt::print(stderr, "auvplan campaign: {}\n", error);
        if (row.failed() && !args_.quiet)
        {
            clearProgress();
            fmt::print(stderr, "{}: {}: {}\n", scenarioName(row.seed), row.reason, row.detail);
        }
        const std::size_t done = rows_.size();
        info_.wallTimeS = std::chrono::duration<double>(Clock::now() - started_).count();
        // Without a terminal: a line every tenth of the campaign, nothing in between.
        if (!live_ && !args_.quiet && indices_.size() >= 10 && done % (indices_.size() / 10) == 0 &&
            done < indices_.size())
            fmt::print(stderr, "campaign: {}/{} done, {} failed, goals {}/{}, collisions {}, {} elapsed\n", done,
                       indices_.size(), failed_, goalsReached_, goalsTotal_, collisions_,
                       formatDuration(info_.wallTimeS));
    }

    void progress(std::size_t running)
    {
        if (!live_)
            return;
        const auto now = Clock::now();
        if (now - lastDraw_ < std::chrono::milliseconds(200))
            return;
        lastDraw_ = now;
        const std::size_t done = rows_.size();
        const double elapsed = info_.wallTimeS;
        const std::string eta = done > 0 ? "~" +
                                               formatDuration(elapsed / static_cast<double>(done) *
                                                              static_cast<double>(indices_.size() - done)) +
                                               " left"
                                         : "";
        fmt::print(stderr, "\r\033[Kcampaign {}/{} | {} running | {} failed | goals {}/{} | collisions {} | {} {}",
                   done, indices_.size(), running, failed_, goalsReached_, goalsTotal_, collisions_,
                   formatDuration(elapsed), eta);
        std::fflush(stderr);
        drawn_ = true;
    }

    void clearProgress()
    {
        if (live_ && drawn_)
        {
            fmt::print(stderr, "\r\033[K");
            std::fflush(stderr);
            drawn_ = false;
        }
    }

public:
    /// The closing report; the exit status says whether the targets were met.
    static int report(const json &summary, const fs::path &dir, bool quiet)
    {
        const bool met = summary["targets"]["met"].get<bool>();
        if (!quiet)
        {
            std::string reasons;
            for (const auto &[reason, n] : summary["failures_by_reason"].items())
                reasons += fmt::format("{}{} {}", reasons.empty() ? "" : ", ", reason, n.get<int>());
            fmt::print(
                "campaign: {} scenario(s), {} failed; goals {}/{} ({:.2f} %); collisions {} (scenario collision rate "
                "<= {:.4f} at 95 %); failures by reason: {}; wall time {:.1f} s; targets {}; {}\n",
                summary["count"].get<std::size_t>(), summary["scenarios_failed"].get<int>(),
                summary["goals_reached"].get<int>(), summary["goals_total"].get<int>(),
                summary["goals_reached_percent"].get<double>(), summary["collisions"].get<int>(),
                summary["scenario_collision_rate"]["upper_95"].get<double>(), reasons.empty() ? "none" : reasons,
                summary["wall_time_s"].get<double>(), met ? "met" : "NOT met", (dir / "summary.json").string());
            const json &all = summary["points_of_interest"]["all"];
            fmt::print("points of interest: {}/{} observed, {} with no free viewpoint\n", all["observed"].get<int>(),
                       all["total"].get<int>(), all["unreachable"].get<int>());
            if (summary["scenarios_failed"].get<int>() > 0)
                fmt::print("failing scenarios: {}/failures/ (replay: sh {}/failures/replay.sh)\n", dir.string(),
                           dir.string());
        }
        return met ? kExitSuccess : kExitMissionFailed;
    }

private:
    const CampaignArguments &args_;
    std::vector<std::size_t> indices_;
    fs::path dir_;
    bool live_;
    bool drawn_{false};
    Clock::time_point lastDraw_{};
    Clock::time_point started_{Clock::now()};
    std::string executable_;
    CampaignInfo info_;
    std::vector<Row> rows_;
    int goalsReached_{0};
    int goalsTotal_{0};
    int collisions_{0};
    int failed_{0};
};

/// "I/K" with 1 <= I <= K.
std::optional<std::pair<int, int>> parseShard(const std::string &text)
{
    const auto slash = text.find('/');
    if (slash == std::string::npos)
        return std::nullopt;
    try
    {
        std::size_t used = 0;
        const int i = std::stoi(text.substr(0, slash), &used);
        if (used != slash)
            return std::nullopt;
        const std::string rest = text.substr(slash + 1);
        const int k = std::stoi(rest, &used);
        if (used != rest.size() || k < 1 || i < 1 || i > k)
            return std::nullopt;
        return std::pair{i, k};
    }
    catch (const std::exception &)
    {
        return std::nullopt;
    }
}

int runCampaign(const CampaignArguments &args)
{
    if (!args.count)
    {
        fmt::print(stderr,
                   "auvplan campaign: --count is required (or use `auvplan campaign merge DIR... --out DIR`)\n");
        return kExitInvalidInput;
    }
    if (args.out.empty())
    {
        fmt::print(stderr, "auvplan campaign: --out is required\n");
        return kExitInvalidInput;
    }
    const auto shard = parseShard(args.shard);
    if (!shard)
    {
        fmt::print(stderr, "auvplan campaign: --shard must be I/K with 1 <= I <= K, got \"{}\"\n", args.shard);
        return kExitInvalidInput;
    }
    std::vector<std::size_t> indices;
    for (std::size_t i = 0; i < *args.count; ++i)
        if (static_cast<int>(i % static_cast<std::size_t>(shard->second)) == shard->first - 1)
            indices.push_back(i);
    Campaign campaign(args, std::move(indices), shard->first, shard->second);
    return campaign.run();
}

int mergeCampaigns(const CampaignArguments &args)
{
    if (args.out.empty())
    {
        fmt::print(stderr, "auvplan campaign merge: --out is required\n");
        return kExitInvalidInput;
    }
    const fs::path out(args.out);
    std::error_code ec;
    for (const char *sub : {"failures", "runs", "scenarios"})
        fs::create_directories(out / sub, ec);
    if (ec)
    {
        fmt::print(stderr, "auvplan campaign merge: cannot create {}: {}\n", out.string(), ec.message());
        return kExitInvalidInput;
    }
    CampaignInfo info;
    std::vector<Row> rows;
    std::set<std::uint64_t> seen;
    std::set<std::uint64_t> campaignSeeds;
    for (const std::string &part : args.mergeDirs)
    {
        const fs::path dir(part);
        json summary;
        try
        {
            std::ifstream in(dir / "summary.json");
            if (!in)
                throw std::runtime_error("cannot open " + (dir / "summary.json").string());
            in >> summary;
            info.campaignCount = std::max(info.campaignCount, summary.at("campaign_count").get<std::size_t>());
            for (const auto &s : summary.at("seeds"))
                campaignSeeds.insert(s.get<std::uint64_t>());
            for (const auto &s : summary.at("shards"))
                info.shards.push_back(s.get<std::string>());
            info.jobs = std::max(info.jobs, summary.value("jobs", 1));
            info.deterministic = summary.value("deterministic", true);
            info.wallTimeS += summary.value("wall_time_s", 0.0);
            info.goalTarget = summary["targets"].value("goals_reached_percent_at_least", kDefaultGoalTarget);
            const std::string planner = summary.value("global_planner", "");
            if (planner.rfind("scenario's", 0) != 0)
                info.globalPlanner = planner;
        }
        catch (const std::exception &e)
        {
            fmt::print(stderr, "auvplan campaign merge: {}: not a campaign directory ({})\n", part, e.what());
            return kExitInvalidInput;
        }
        std::ifstream results(dir / "results.jsonl");
        std::string line;
        int lineNumber = 0;
        while (std::getline(results, line))
        {
            ++lineNumber;
            if (line.empty())
                continue;
            Row row;
            try
            {
                row = Row::fromJson(json::parse(line));
            }
            catch (const std::exception &e)
            {
                fmt::print(stderr, "auvplan campaign merge: {}:{}: {}\n", (dir / "results.jsonl").string(), lineNumber,
                           e.what());
                return kExitInvalidInput;
            }
            if (!seen.insert(row.seed).second)
            {
                fmt::print(stderr, "auvplan campaign merge: seed {} is in more than one part (overlapping shards?)\n",
                           row.seed);
                return kExitInvalidInput;
            }
            const std::string name = scenarioName(row.seed);
            fs::copy_file(dir / row.file, out / row.file, fs::copy_options::overwrite_existing, ec);
            if (row.failed())
            {
                fs::copy_file(dir / "failures" / (name + ".yaml"), out / "failures" / (name + ".yaml"),
                              fs::copy_options::overwrite_existing, ec);
                if (fs::exists(dir / "runs" / name))
                    fs::copy(dir / "runs" / name, out / "runs" / name,
                             fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
            }
            rows.push_back(std::move(row));
        }
    }
    info.seeds.assign(campaignSeeds.begin(), campaignSeeds.end());
    std::string dirs;
    for (const std::string &d : args.mergeDirs)
        dirs += " " + d;
    info.command = fmt::format("auvplan campaign merge{} --out {}", dirs, args.out);
    if (const std::string error = writeCampaignFiles(out, rows, info); !error.empty())
    {
        fmt::print(stderr, "auvplan campaign merge: {}\n", error);
        return kExitInvalidInput;
    }
    std::sort(rows.begin(), rows.end(), [](const Row &a, const Row &b) { return a.index < b.index; });
    return Campaign::report(summaryOf(rows, info, out.string()), out, args.quiet);
}
} // namespace

void addCampaignCommand(CLI::App &app, int &exitCode)
{
    auto args = std::make_shared<CampaignArguments>();
    CLI::App *campaign = app.add_subcommand(
        "campaign", "Fly N random fish-farm scenarios, J processes at a time; CSV, summary.json and every failure");
    campaign->add_option("--count", args->count, "Number of scenarios of the whole campaign (all shards)");
    campaign->add_option("--seed", args->seed, "Campaign seed: scenario i gets seed S + i (default 1)");
    campaign->add_option("--jobs", args->jobs, "Runs at a time, each a separate process (default 1)")
        ->check(CLI::Range(1, 256));
    campaign->add_option("--shard", args->shard,
                         "Run only the scenarios with index % K == I - 1 (default 1/1); merge the shards' directories");
    campaign->add_option("--out", args->out, "Output directory (required)");
    campaign->add_option("--global-planner", args->globalPlanner,
                         "Global planner of every run (default: the scenario's)");
    campaign->add_flag("--wall-clock", args->wallClock,
                       "Run with the local planner's wall-clock deadlines (default: --deterministic runs)");
    campaign
        ->add_option("--run-timeout", args->runTimeoutS,
                     "Wall-clock seconds a run may take before it is stopped (default 1800)")
        ->check(CLI::PositiveNumber);
    campaign->add_option("--goal-target", args->goalTarget, "Percent of goals to reach for exit status 0 (default 98)")
        ->check(CLI::Range(0.0, 100.0));
    campaign->add_flag("--keep-runs", args->keepRuns, "Keep the run files of passing scenarios too");
    campaign->add_flag("--quiet", args->quiet, "No progress and no report");
    CLI::App *merge = campaign->add_subcommand("merge", "Combine the directories of campaign shards into one");
    merge->add_option("DIRS", args->mergeDirs, "Campaign directories (one per shard)")->required();
    merge->add_option("--out", args->out, "Output directory")->required();
    merge->add_flag("--quiet", args->quiet, "No report");
    campaign->callback([args, campaign, merge, &exitCode]
                       { exitCode = campaign->got_subcommand(merge) ? mergeCampaigns(*args) : runCampaign(*args); });
}

} // namespace auvplan::apps
