// The command line as users and external test suites call it: exit statuses and files.
#include "support/RunAuvplan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace
{
using auvplan::test::Outcome;
using auvplan::test::runAuvplan;
using ::testing::HasSubstr;

std::string scenario(const std::string &name)
{
    return std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/" + name;
}

std::filesystem::path temporary(const std::string &name)
{
    const auto dir = std::filesystem::temp_directory_path() / ("auvplan-cli-" + name);
    std::filesystem::remove_all(dir);
    return dir;
}
} // namespace

TEST(CommandLine, CheckPrintsOneLinePerFileAndExitsZero)
{
    const Outcome o =
        runAuvplan("check " + scenario("case1_cluttered.yaml") + " " + scenario("case6_obstacle_rich.yaml"));
    EXPECT_EQ(o.status, 0) << o.output;
    EXPECT_THAT(o.output, HasSubstr("case1_cluttered.yaml: ok"));
    EXPECT_THAT(o.output, HasSubstr("case6_obstacle_rich.yaml: ok"));
}

TEST(CommandLine, InvalidScenarioExitsTwoNamingLineAndKey)
{
    const auto dir = temporary("bad");
    std::filesystem::create_directories(dir);
    const auto file = dir / "bad.yaml";
    std::ofstream(file)
        << "format: auvplan-scenario/1\nname: bad\nworld:\n  bounds: {min: [0, 0, 0], max: [10, 10, 10]}\n"
           "  obstacles:\n    - sphere: {center: [5, 5, 5], radius: -1}\nvehicles:\n"
           "  - {name: a, start: [1, 1, 1], goals: [[9, 9, 9]]}\n";
    Outcome o = runAuvplan("check " + file.string());
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr(file.string() + ":6: world.obstacles[0].sphere.radius must be > 0, got -1"));
    o = runAuvplan("run " + file.string() + " --quiet");
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr("must be > 0, got -1"));
    std::filesystem::remove_all(dir);
}

TEST(CommandLine, ADirectoryGivenAsScenarioExitsTwoSayingSo)
{
    const std::string dir = std::string(AUVPLAN_SOURCE_DIR) + "/scenarios";
    Outcome o = runAuvplan("run " + dir + " --quiet");
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr(dir + ": is a directory, not a scenario file"));
    o = runAuvplan("check " + dir);
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr("is a directory"));
}

TEST(CommandLine, UsageErrorsExitTwo)
{
    EXPECT_EQ(runAuvplan("").status, 2);
    EXPECT_EQ(runAuvplan("frobnicate").status, 2);
    EXPECT_EQ(runAuvplan("run --no-such-flag").status, 2);
    EXPECT_EQ(runAuvplan("check").status, 2);
    const Outcome o = runAuvplan("run " + scenario("case1_cluttered.yaml") + " --global-planner rrtstar --quiet");
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr("RRTstar")); // the suggestion
    EXPECT_EQ(runAuvplan("run /nonexistent.yaml").status, 2);
    EXPECT_EQ(runAuvplan("--help").status, 0);
}

TEST(CommandLine, RunWritesTheContractFilesAndExitsZero)
{
    const auto out = temporary("run");
    const Outcome o = runAuvplan("run " + scenario("case1_cluttered.yaml") + " --out " + out.string() + " --seed 3");
    EXPECT_EQ(o.status, 0) << o.output;
    for (const char *file :
         {"summary.json", "trajectory.csv", "global_path.csv", "plans.csv", "events.jsonl", "scenario.yaml"})
        EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
    EXPECT_THAT(o.output, HasSubstr("SUCCESS"));
    std::filesystem::remove_all(out);
}

TEST(CommandLine, FailedMissionExitsOneAndStillWritesItsFiles)
{
    const auto dir = temporary("fail");
    std::filesystem::create_directories(dir);
    std::ifstream in(scenario("case1_cluttered.yaml"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("time_s: 300"), 11, "time_s: 3");
    std::ofstream(dir / "short.yaml") << text;
    const Outcome o = runAuvplan("run " + (dir / "short.yaml").string() + " --out " + (dir / "out").string());
    EXPECT_EQ(o.status, 1) << o.output;
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.json"));
    EXPECT_THAT(o.output, HasSubstr("time limit"));
    EXPECT_THAT(o.output, HasSubstr("replay: auvplan run"));
    std::filesystem::remove_all(dir);
}

TEST(CommandLine, DefaultMissionRunsWithoutAScenario)
{
    const auto out = temporary("default");
    const Outcome o = runAuvplan("run --quiet --out " + out.string());
    EXPECT_EQ(o.status, 0) << o.output;
    std::ifstream summary(out / "summary.json");
    std::string text((std::istreambuf_iterator<char>(summary)), std::istreambuf_iterator<char>());
    EXPECT_THAT(text, HasSubstr("\"scenario\": \"default_inspection\""));
    std::filesystem::remove_all(out);
}
