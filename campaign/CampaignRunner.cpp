/**
 * @file CampaignRunner.cpp
 * @brief The campaign's process pool: scenarios generated, run processes spawned, stopped
 *        when over time, their outcomes recorded and the directory rewritten after each.
 */
#include "campaign/CampaignRunner.h"

#include "campaign/RunSummary.h"
#include "campaign/ScenarioGenerator.h"
#include "dynamics/VehicleParameters.h"
#include "sim/FailureReason.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <optional>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <utility>
#include <vector>

extern char **environ;

namespace auvplan::campaign
{
namespace
{
namespace fs = std::filesystem;
using mission::FailureReason;
using Clock = std::chrono::steady_clock;

/// The exit status of `auvplan run` for a refused scenario or option (docs/scenario-format.md).
constexpr int kRunExitInvalidInput = 2;

/// @p seconds as "42s", "3m07s" or "2h05m".
std::string formatDuration(double seconds)
{
    const auto s = static_cast<long>(std::max(0.0, seconds));
    if (s >= 3600)
        return fmt::format("{}h{:02}m", s / 3600, (s / 60) % 60);
    if (s >= 60)
        return fmt::format("{}m{:02}s", s / 60, s % 60);
    return fmt::format("{}s", s);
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

/// The runs of one shard of a campaign, at most options.jobs at a time.
class Campaign
{
public:
    Campaign(const CampaignOptions &args, std::vector<std::size_t> indices, const Shard &shard)
      : args_(args)
      , indices_(std::move(indices))
      , dir_(args.out)
      , live_(!args.quiet && isatty(fileno(stderr)))
    {
        info_.campaignCount = *args.count;
        info_.seeds = {args.seed};
        info_.shards = {fmt::format("{}/{}", shard.index, shard.count)};
        info_.jobs = args.jobs;
        info_.deterministic = !args.wallClock;
        info_.globalPlanner = args.globalPlanner;
        info_.goalTarget = args.goalTarget;
        info_.command =
            fmt::format("auvplan campaign --count {} --seed {} --jobs {} --shard {}/{} --out {}{}{}", *args.count,
                        args.seed, args.jobs, shard.index, shard.count, args.out, args.wallClock ? " --wall-clock" : "",
                        args.globalPlanner.empty() ? "" : " --global-planner " + args.globalPlanner);
        if (!args.solver.empty())
            info_.command += " --solver " + args.solver;
        if (args.sea)
        {
            const mission::GeneratorOptions g = generatorOptions();
            dynamics::VehicleParameters model;
            const bool finned = dynamics::vehicleByName(g.sea.vehicleModel, model) && !model.fullyActuated();
            info_.command +=
                fmt::format(" --sea --max-current {:g} --sea-vehicle {}{}{}", g.sea.maxCurrent, g.sea.vehicleModel,
                            args.planningModel.empty() ? "" : " --planning-model " + args.planningModel,
                            args.prediction.empty() ? "" : " --prediction " + args.prediction);
            info_.sea = fmt::format("currents 0-{:g} m/s (profile {:g} %, tide {:g} %, Gauss-Markov {:g} %), {} at "
                                    "{:g}-{:g} m/s, sensors (range 10-30 m, noise 0-0.2 m, 2/5/10 Hz, navigation "
                                    "0-0.1 m)",
                                    g.sea.maxCurrent, 100.0 * g.sea.profileShare, 100.0 * g.sea.tidalShare,
                                    100.0 * g.sea.gaussMarkovShare, g.sea.vehicleModel,
                                    finned ? g.sea.finnedMinSpeed : g.sea.minSpeed,
                                    finned ? g.sea.finnedMaxSpeed : g.sea.maxSpeed);
        }
        if (args.fish)
        {
            info_.command += " --fish";
            info_.sea += std::string(info_.sea.empty() ? "" : "; ") + "a school of 1,000 fish in every cage";
        }
        if (args.net)
        {
            info_.command += " --net";
            if (!args.netCalibration.empty())
                info_.command += " --net-calibration " + args.netCalibration;
            info_.sea +=
                std::string(info_.sea.empty() ? "" : "; ") +
                "a deforming net in every cage (solidity 0.15-0.3, at least 25 kg/m, weighted so that at the "
                "strongest current the planners give up at most 10-40 % of the cage and the wall keeps 60 % "
                "of the radius; calibration " +
                (args.netCalibration.empty() ? std::string("full_scale") : args.netCalibration) +
                (args.netCalibration != "mechanical"
                     ? ", where the heaviest weight, 64 times the lightest, does not bring the wall to 60 % it "
                       "keeps the calibration's half radius"
                     : "") +
                ")";
        }
    }

    /// The generator's options of this campaign.
    mission::GeneratorOptions generatorOptions() const
    {
        mission::GeneratorOptions g;
        g.sea.enabled = args_.sea;
        g.fish = args_.fish;
        g.net = args_.net;
        if (args_.netCalibration == "mechanical")
            g.netCalibration = environment::NetCalibration::Mechanical;
        if (args_.maxCurrent)
            g.sea.maxCurrent = *args_.maxCurrent;
        if (!args_.seaVehicleModel.empty())
            g.sea.vehicleModel = args_.seaVehicleModel;
        if (args_.planningModel == "kinematic")
            g.sea.planningModel = local::PlanningModel::Kinematic;
        else if (args_.planningModel == "dynamic")
            g.sea.planningModel = local::PlanningModel::Dynamic;
        if (args_.solver == "fast")
            g.solver = local::NlpBackend::Fast;
        else if (args_.solver == "ipopt")
            g.solver = local::NlpBackend::Ipopt;
        if (args_.prediction == "constant_velocity")
            g.sea.prediction = mission::Prediction::ConstantVelocity;
        else if (args_.prediction == "coordinated_turn")
            g.sea.prediction = mission::Prediction::CoordinatedTurn;
        else if (args_.prediction == "periodic")
            g.sea.prediction = mission::Prediction::Periodic;
        else if (args_.prediction == "drawn")
            g.sea.prediction.reset();
        return g;
    }

    /// Runs every scenario of the shard and writes the directory.
    CampaignResult run()
    {
        const auto started = started_;
        if (const std::string error = prepare(); !error.empty())
            return failedCampaign(error);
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
            // Only the campaign's own children: the caller may have others.
            int status = 0;
            pid_t pid = 0;
            for (const Job &j : running)
                if ((pid = waitpid(j.pid, &status, WNOHANG)) != 0)
                    break;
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
                return failedCampaign(fmt::format("waitpid: {}", std::strerror(errno)));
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
            return failedCampaign(error);
        clearProgress();
        return writtenCampaign(dir_, rows_, info_);
    }

private:
    /// Creates the directory, clears what an earlier campaign left and writes the empty files.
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
        if (access(args_.executable.c_str(), X_OK) != 0)
            return fmt::format("cannot execute {}: {}", args_.executable, std::strerror(errno));
        return writeCampaignFiles(dir_, rows_, info_);
    }

    /// Generates scenario @p index and starts its run; nothing when it could not start (the row is recorded).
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
            generated = mission::generateScenario(job.row.seed, generatorOptions());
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
        std::string error = writeFileAtomically(scenarioFile, generated->text);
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

    /// Starts `auvplan run` of @p scenarioFile, output to RUN_DIR/log.txt; empty, or why not.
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
        const int rc = posix_spawn(&job.pid, args_.executable.c_str(), &actions, nullptr, cargv.data(), environ);
        posix_spawn_file_actions_destroy(&actions);
        return rc == 0 ? "" : fmt::format("posix_spawn {}: {}", args_.executable, std::strerror(rc));
    }

    /// Records the run that ended with wait status @p status.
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
        else if (row.exitStatus == kRunExitInvalidInput)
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

    /// Adds @p row (a failure's scenario saved when @p hasFile), rewrites the files, reports progress.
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

    /// Redraws the live progress line (a terminal only, at most 5 times a second).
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

    /// Erases the live progress line.
    void clearProgress()
    {
        if (live_ && drawn_)
        {
            fmt::print(stderr, "\r\033[K");
            std::fflush(stderr);
            drawn_ = false;
        }
    }

    const CampaignOptions &args_;
    std::vector<std::size_t> indices_;
    fs::path dir_;
    bool live_;
    bool drawn_{false};
    Clock::time_point lastDraw_{};
    Clock::time_point started_{Clock::now()};
    CampaignInfo info_;
    std::vector<Row> rows_;
    int goalsReached_{0};
    int goalsTotal_{0};
    int collisions_{0};
    int failed_{0};
};
} // namespace

std::optional<Shard> parseShard(const std::string &text)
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
        return Shard{i, k};
    }
    catch (const std::exception &)
    {
        return std::nullopt;
    }
}

std::vector<std::size_t> shardIndices(std::size_t count, const Shard &shard)
{
    std::vector<std::size_t> indices;
    for (std::size_t i = 0; i < count; ++i)
        if (static_cast<int>(i % static_cast<std::size_t>(shard.count)) == shard.index - 1)
            indices.push_back(i);
    return indices;
}

std::string CampaignOptions::validate() const
{
    if (!count)
        return "--count is required (or use `auvplan campaign merge DIR... --out DIR`)";
    if (out.empty())
        return "--out is required";
    if (!parseShard(shard))
        return fmt::format("--shard must be I/K with 1 <= I <= K, got \"{}\"", shard);
    if (jobs < 1 || jobs > kMaxJobs)
        return fmt::format("--jobs must be in [1, {}], got {}", kMaxJobs, jobs);
    if (!(runTimeoutS > 0.0))
        return fmt::format("--run-timeout must be a positive number of seconds, got {}", runTimeoutS);
    if (!(goalTarget >= 0.0 && goalTarget <= 100.0))
        return fmt::format("--goal-target must be in [0, 100], got {}", goalTarget);
    if (executable.empty())
        return "no auvplan executable to run the scenarios with";
    if (net && !sea)
        return "--net needs --sea: the net deforms with the sea's current";
    if (!netCalibration.empty() && !net)
        return "--net-calibration needs --net";
    if (!netCalibration.empty() && netCalibration != "full_scale" && netCalibration != "mechanical")
        return fmt::format("--net-calibration must be full_scale or mechanical, got \"{}\"", netCalibration);
    return "";
}

CampaignResult runCampaign(const CampaignOptions &options)
{
    if (const std::string error = options.validate(); !error.empty())
        return failedCampaign(error);
    const Shard shard = *parseShard(options.shard);
    Campaign campaign(options, shardIndices(*options.count, shard), shard);
    return campaign.run();
}

} // namespace auvplan::campaign
