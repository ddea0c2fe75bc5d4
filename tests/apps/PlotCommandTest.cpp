// `auvplan plot RUN_DIR` and `auvplan run ... --plot` as users call them: the figures and the
// replay page of a real run, and exit status 2 with a message on bad input.
#include "support/RunAuvplan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace
{
using auvplan::test::Outcome;
using auvplan::test::runAuvplan;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string scenario(const std::string &name)
{
    return std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/" + name;
}

fs::path temporary(const std::string &name)
{
    // The process id keeps builds that test at the same time apart.
    const auto dir = fs::temp_directory_path() / ("auvplan-plot-" + name + "-" + std::to_string(getpid()));
    fs::remove_all(dir);
    return dir;
}

std::string readFile(const fs::path &file)
{
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The figures and the page a plot of a run directory writes, each checked to be what its
/// name says and not empty.
void expectFiguresAndReplay(const fs::path &dir)
{
    const std::string pngSignature = "\x89PNG\r\n\x1a\n";
    for (const char *stem : {"overview", "time_panels"})
    {
        const fs::path png = dir / "figures" / (std::string(stem) + ".png");
        const fs::path svg = dir / "figures" / (std::string(stem) + ".svg");
        ASSERT_TRUE(fs::is_regular_file(png)) << png;
        ASSERT_TRUE(fs::is_regular_file(svg)) << svg;
        EXPECT_GT(fs::file_size(png), 20000U) << png; // a drawn figure, not an empty canvas
        EXPECT_EQ(readFile(png).substr(0, 8), pngSignature) << png;
        const std::string text = readFile(svg);
        EXPECT_THAT(text, HasSubstr("<svg")) << svg;
        EXPECT_GT(text.size(), 20000U) << svg;
    }
    // No per-cycle planning time in the run files yet: a note says what is missing.
    EXPECT_TRUE(fs::is_regular_file(dir / "figures" / "planning_time.png") ||
                fs::is_regular_file(dir / "figures" / "planning_time.txt"));
    const fs::path replay = dir / "replay.html";
    ASSERT_TRUE(fs::is_regular_file(replay)) << replay;
    const std::string page = readFile(replay);
    EXPECT_GT(page.size(), 100000U); // three.js is inlined
    EXPECT_THAT(page, HasSubstr("id=\"auvplan-run\""));
    EXPECT_THAT(page, HasSubstr("id=\"replay-time\""));
    EXPECT_THAT(page, HasSubstr("\"scenario\":\"case3_narrow_passage\""));
    // Self-contained: nothing is loaded from elsewhere.
    EXPECT_THAT(page, ::testing::Not(HasSubstr("<script src=")));
    EXPECT_THAT(page, ::testing::Not(HasSubstr("<link ")));
}
} // namespace

TEST(PlotCommand, RunWithPlotThenPlotAgainWriteFiguresAndReplay)
{
    const auto dir = temporary("case3");
    Outcome o = runAuvplan("run " + scenario("case3_narrow_passage.yaml") + " --quiet --plot --out " + dir.string());
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_EQ(o.output, ""); // --quiet holds for the plotting too
    expectFiguresAndReplay(dir);

    fs::remove_all(dir / "figures");
    fs::remove(dir / "replay.html");
    o = runAuvplan("plot " + dir.string());
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_THAT(o.output, HasSubstr("figures: " + (dir / "figures").string()));
    EXPECT_THAT(o.output, HasSubstr("replay page: " + (dir / "replay.html").string()));
    expectFiguresAndReplay(dir);

    fs::remove_all(dir);
}

TEST(PlotCommand, BadInputExitsTwoWithAMessage)
{
    Outcome o = runAuvplan("plot /nonexistent/auvplan-run");
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr("/nonexistent/auvplan-run: no such directory"));

    const auto dir = temporary("incomplete");
    fs::create_directories(dir);
    std::ofstream(dir / "summary.json") << "{}\n";
    o = runAuvplan("plot " + dir.string());
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr("not a complete run directory: missing trajectory.csv, global_path.csv, plans.csv, "
                                    "scenario.yaml"));

    o = runAuvplan("plot");
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr("RUN_DIR is required"));
    fs::remove_all(dir);
}

TEST(PlotCommand, BrokenRunFilesAndMissingPythonExitTwo)
{
    const auto dir = temporary("broken");
    Outcome o = runAuvplan("run " + scenario("case3_narrow_passage.yaml") + " --quiet --out " + dir.string());
    ASSERT_EQ(o.status, 0) << o.output;

    o = runAuvplan("plot " + dir.string() + " --scenario " + (dir / "no-such.yaml").string());
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr("missing " + (dir / "no-such.yaml").string()));

    o = runAuvplan("plot " + dir.string(), "AUVPLAN_PYTHON=/nonexistent/python3");
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr("needs python3 with numpy, matplotlib and yaml"));
    EXPECT_THAT(o.output, HasSubstr("/nonexistent/python3: not found"));

    // --scenario reaches the script, which reads that file instead of RUN_DIR/scenario.yaml.
    std::ofstream(dir / "other.yaml") << "world: [unclosed\n";
    o = runAuvplan("plot " + dir.string() + " --no-replay --scenario " + (dir / "other.yaml").string());
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr((dir / "other.yaml").string() + ": not valid YAML"));

    std::ofstream(dir / "plans.csv") << "vehicle,cycle\nauv1,0\n";
    o = runAuvplan("plot " + dir.string() + " --no-replay");
    EXPECT_EQ(o.status, 2);
    EXPECT_THAT(o.output, HasSubstr("plans.csv: missing column(s) t, index, x, y, z"));
    fs::remove_all(dir);
}
