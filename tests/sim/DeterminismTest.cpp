// Determinism: a scenario and a seed give byte-identical run files (trajectory.csv, plans.csv,
// global_path.csv, global_replans.csv, events.jsonl) with `deterministic`, run after run in
// one process and across processes (the `auvplan run --deterministic` binary, twice).
#include "campaign/ScenarioGenerator.h"
#include "report/RunOutput.h"
#include "scenario/ScenarioLoader.h"
#include "sim/Mission.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace auvplan::mission
{
namespace
{
namespace fs = std::filesystem;

/// The files that depend only on the scenario and the seed (summary.json has timings).
constexpr std::array<const char *, 5> kReproducibleFiles{"trajectory.csv", "plans.csv", "global_path.csv",
                                                         "global_replans.csv", "events.jsonl"};

std::string readFile(const fs::path &path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

fs::path scratch(const std::string &name)
{
    const fs::path dir = fs::temp_directory_path() / ("auvplan-determinism-" + std::to_string(getpid()) + "-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

int runBinary(const std::string &arguments)
{
    const std::string command = std::string(AUVPLAN_BINARY_DIR) + "/auvplan " + arguments + " > /dev/null 2>&1";
    const int raw = std::system(command.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

/// The first generated scenario from @p seed on with several vehicles, moving obstacles
/// and structures: the cases where anything order- or time-dependent would show.
GeneratedScenario busyScenario(std::uint64_t seed)
{
    for (;; ++seed)
    {
        GeneratedScenario g = generateScenario(seed);
        const auto &world = *g.scenario.world;
        if (g.scenario.vehicles.size() >= 2 && world.movingObstacles().size() >= 2 && world.obstacles().size() >= 3)
            return g;
    }
}

void expectSameFiles(const fs::path &a, const fs::path &b)
{
    for (const char *file : kReproducibleFiles)
    {
        SCOPED_TRACE(file);
        ASSERT_TRUE(fs::exists(a / file));
        ASSERT_TRUE(fs::exists(b / file));
        const std::string left = readFile(a / file);
        const std::string right = readFile(b / file);
        EXPECT_FALSE(left.empty());
        // Not EXPECT_EQ: a difference would print megabytes; say where it starts instead.
        if (left != right)
        {
            std::size_t at = 0;
            while (at < left.size() && at < right.size() && left[at] == right[at])
                ++at;
            ADD_FAILURE() << a / file << " and " << b / file << " differ from byte " << at << ": \""
                          << left.substr(at, 80) << "\" vs \"" << right.substr(at, 80) << "\"";
        }
    }
}

/// Case study 6 and a busy generated scenario. (With deterministic runs still stopping global
/// planning on planner.global.time_limit_s of wall clock, the in-process test failed once under
/// heavy load: case 6, seed 11, both runs on one core shared with 12 busy loops, leg 1's route
/// 20.2 m against 19.7 m. Fixed in 1e3fb95: convergence, not the wall clock, ends global
/// planning in deterministic runs.)
std::vector<Scenario> scenarios()
{
    std::vector<Scenario> list;
    const LoadResult case6 = loadScenarioFile(std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/case6_obstacle_rich.yaml");
    EXPECT_TRUE(case6.ok()) << case6.errorText();
    if (case6.ok())
        list.push_back(*case6.scenario);
    list.push_back(busyScenario(1).scenario);
    return list;
}
} // namespace

TEST(Determinism, SameScenarioAndSeedGiveIdenticalFilesInOneProcess)
{
    for (const Scenario &scenario : scenarios())
    {
        SCOPED_TRACE(scenario.name);
        MissionOptions options;
        options.deterministic = true;
        options.seed = 11;
        const fs::path dir = scratch("inprocess-" + scenario.name);
        for (const char *run : {"a", "b"})
        {
            const MissionResult result = runMission(scenario, options);
            ASSERT_FALSE(result.vehicles.empty()) << result.failure;
            ASSERT_EQ(writeRunFiles(result, scenario, (dir / run).string()), "");
        }
        expectSameFiles(dir / "a", dir / "b");
        fs::remove_all(dir);
    }
}

TEST(Determinism, SameScenarioAndSeedGiveIdenticalFilesAcrossProcesses)
{
    for (const Scenario &scenario : scenarios())
    {
        SCOPED_TRACE(scenario.name);
        const fs::path dir = scratch("processes-" + scenario.name);
        const fs::path file = dir / (scenario.name + ".yaml");
        std::ofstream(file) << scenario.sourceText;
        for (const char *run : {"a", "b"})
        {
            const int status =
                runBinary("run " + file.string() + " --deterministic --quiet --seed 11 --out " + (dir / run).string());
            ASSERT_TRUE(status == 0 || status == 1) << "exit status " << status;
        }
        expectSameFiles(dir / "a", dir / "b");
        // And the library run in this process wrote the very same bytes as the binary.
        MissionOptions options;
        options.deterministic = true;
        options.seed = 11;
        ASSERT_EQ(writeRunFiles(runMission(scenario, options), scenario, (dir / "library").string()), "");
        expectSameFiles(dir / "a", dir / "library");
        fs::remove_all(dir);
    }
}

} // namespace auvplan::mission
