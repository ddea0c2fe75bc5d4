/**
 * @file PlotCommand.cpp
 * @brief `auvplan plot RUN_DIR [--scenario FILE]`: the figures of a run (tools/plot_run.py,
 *        python3 + matplotlib) and its 3-D replay page (tools/make_replay.py with the
 *        three.js bundle built in the build tree). Also used by `auvplan run --plot`.
 */
#include "apps/Commands.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <sys/wait.h>
#include <vector>

#ifndef AUVPLAN_TOOLS_DIR
#error "AUVPLAN_TOOLS_DIR (the tools/ folder with plot_run.py) must be defined by the build"
#endif
#ifndef AUVPLAN_REPLAY_BUNDLE
#error "AUVPLAN_REPLAY_BUNDLE (the three.js replay bundle in the build tree) must be defined by the build"
#endif

namespace auvplan::apps
{
namespace
{
namespace fs = std::filesystem;

/// The files `auvplan run` writes that the figures need (docs/scenario-format.md).
constexpr std::array<const char *, 4> kRunFiles{"summary.json", "trajectory.csv", "global_path.csv", "plans.csv"};
/// Exit status of the scripts when python3 lacks numpy, matplotlib or yaml.
constexpr int kScriptMissingModule = 3;

struct PlotArguments
{
    std::string runDir;
    std::string scenario;
    bool noReplay{false};
};

std::string shellQuote(const std::string &text)
{
    std::string out = "'";
    for (const char c : text)
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

/// Runs a shell command line; returns its exit status (-1 when it did not exit normally) and
/// what it printed on stdout and stderr when @p output is given.
int runShell(const std::string &command, std::string *output = nullptr)
{
    if (!output)
    {
        std::fflush(stdout);
        std::fflush(stderr);
        const int raw = std::system(command.c_str());
        return raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    }
    FILE *pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe)
        return -1;
    std::array<char, 1024> buffer{};
    while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe))
        *output += buffer.data();
    const int raw = pclose(pipe);
    return raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::string lastLine(std::string text)
{
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r'))
        text.pop_back();
    const auto at = text.find_last_of('\n');
    return at == std::string::npos ? text : text.substr(at + 1);
}

/// The first python3 that imports numpy, matplotlib and yaml: $AUVPLAN_PYTHON when set, else
/// python3 on PATH, else Debian's /usr/bin/python3 (what scripts/install-deps.sh installs
/// into). Empty, with the reasons in @p why, when there is none.
std::string findPython(std::string &why)
{
    std::vector<std::string> candidates;
    if (const char *chosen = std::getenv("AUVPLAN_PYTHON"); chosen && *chosen)
        candidates.emplace_back(chosen);
    else
        candidates = {"python3", "/usr/bin/python3"};
    for (const auto &python : candidates)
    {
        std::string output;
        const int status = runShell(shellQuote(python) + " -c 'import numpy, matplotlib, yaml'", &output);
        if (status == 0)
            return python;
        why += fmt::format("\n  {}: {}", python,
                           status == 127              ? "not found"
                           : lastLine(output).empty() ? "failed"
                                                      : lastLine(output));
    }
    return {};
}

std::string toolsDir()
{
    if (const char *dir = std::getenv("AUVPLAN_TOOLS_DIR"); dir && *dir)
        return dir;
    return AUVPLAN_TOOLS_DIR;
}

int plotCommand(const PlotArguments &args)
{
    return plotRunDirectory(args.runDir, args.scenario, !args.noReplay);
}
} // namespace

int plotRunDirectory(const std::string &runDir, const std::string &scenarioFile, bool replay, bool quiet)
{
    std::error_code error;
    if (!fs::is_directory(runDir, error))
    {
        fmt::print(stderr, "auvplan plot: {}: no such directory (write one with `auvplan run SCENARIO --out DIR`)\n",
                   runDir);
        return kExitInvalidInput;
    }
    std::vector<std::string> missing;
    for (const char *name : kRunFiles)
        if (!fs::is_regular_file(fs::path(runDir) / name, error))
            missing.emplace_back(name);
    const std::string scenario = scenarioFile.empty() ? (fs::path(runDir) / "scenario.yaml").string() : scenarioFile;
    if (!fs::is_regular_file(scenario, error))
        missing.push_back(scenarioFile.empty() ? "scenario.yaml" : scenarioFile);
    if (!missing.empty())
    {
        fmt::print(stderr,
                   "auvplan plot: {} is not a complete run directory: missing {} (write one with "
                   "`auvplan run SCENARIO --out DIR`)\n",
                   runDir, fmt::join(missing, ", "));
        return kExitInvalidInput;
    }
    const std::string script = (fs::path(toolsDir()) / "plot_run.py").string();
    if (!fs::is_regular_file(script, error))
    {
        fmt::print(stderr,
                   "auvplan plot: the plotting script {} is missing (set AUVPLAN_TOOLS_DIR to the tools/ folder)\n",
                   script);
        return kExitInvalidInput;
    }
    std::string why;
    const std::string python = findPython(why);
    if (python.empty())
    {
        fmt::print(stderr,
                   "auvplan plot: needs python3 with numpy, matplotlib and yaml (Debian: python3-numpy "
                   "python3-matplotlib python3-yaml, installed by scripts/install-deps.sh; or set AUVPLAN_PYTHON); "
                   "tried:{}\n",
                   why);
        return kExitInvalidInput;
    }

    std::string command = shellQuote(python) + " " + shellQuote(script) + " " + shellQuote(runDir);
    if (!scenarioFile.empty())
        command += " --scenario " + shellQuote(scenarioFile);
    if (replay)
        command += " --replay-bundle " + shellQuote(AUVPLAN_REPLAY_BUNDLE);
    else
        command += " --no-replay";
    if (quiet)
        command += " --quiet";
    const int status = runShell(command);
    if (status == 0)
        return kExitSuccess;
    if (status == kScriptMissingModule)
        fmt::print(stderr, "auvplan plot: {} lacks a module the figures need (see above)\n", python);
    else if (status != kExitInvalidInput)
        fmt::print(stderr, "auvplan plot: {} failed (exit status {})\n", script, status);
    return kExitInvalidInput;
}

void addPlotCommand(CLI::App &app, int &exitCode)
{
    auto args = std::make_shared<PlotArguments>();
    CLI::App *plot = app.add_subcommand(
        "plot", "Figures (PNG, SVG) of a run into RUN_DIR/figures/ and its 3-D replay RUN_DIR/replay.html");
    plot->add_option("RUN_DIR", args->runDir, "Directory written by `auvplan run ... --out DIR`")->required();
    plot->add_option("--scenario", args->scenario, "Scenario file (default: RUN_DIR/scenario.yaml)");
    plot->add_flag("--no-replay", args->noReplay, "Only the figures, no replay.html");
    plot->callback([args, &exitCode] { exitCode = plotCommand(*args); });
}

} // namespace auvplan::apps
