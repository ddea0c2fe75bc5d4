// Smoke runs of `auvplan bench ...`: small, but they check what the full benchmarks report
// (their figures come from scripts/benchmarks.sh, never from a timed test).
#include "support/RunAuvplan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace
{
using auvplan::test::Outcome;
using auvplan::test::runAuvplan;
using ::testing::HasSubstr;

std::filesystem::path scratch(const std::string &name)
{
    const auto dir = std::filesystem::temp_directory_path() / ("auvplan-bench-smoke-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

std::string readFile(const std::filesystem::path &path)
{
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The cells of the Markdown table rows of @p text whose first cell is @p first.
std::vector<std::vector<std::string>> tableRows(const std::string &text, const std::string &first)
{
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
    {
        if (line.rfind("| ", 0) != 0)
            continue;
        std::vector<std::string> cells;
        std::size_t at = 1;
        while (at < line.size())
        {
            const std::size_t next = line.find('|', at);
            if (next == std::string::npos)
                break;
            std::string cell = line.substr(at, next - at);
            cell.erase(0, cell.find_first_not_of(' '));
            cell.erase(cell.find_last_not_of(' ') + 1);
            cells.push_back(cell);
            at = next + 1;
        }
        if (!cells.empty() && cells[0] == first)
            rows.push_back(cells);
    }
    return rows;
}
} // namespace

TEST(BenchSmoke, NmpcRowsAreLikeForLikeAndRecordTheirOptions)
{
    const auto dir = scratch("nmpc");
    const Outcome o = runAuvplan("bench nmpc --quick --no-slsqp --json " + (dir / "nmpc.json").string());
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_THAT(o.output, HasSubstr("like-for-like"));
    const nlohmann::json rows = nlohmann::json::parse(readFile(dir / "nmpc.json"));
    ASSERT_TRUE(rows.is_array());
    using Key = std::tuple<int, int, std::string, std::string, std::string, std::string>;
    std::map<Key, nlohmann::json> at;
    for (const auto &r : rows)
    {
        for (const char *key : {"formulation", "options", "options_detail", "N", "obstacles", "states", "p50_ms",
                                "p95_ms", "mean_ms", "cycles", "success_rate", "solver", "model", "fallbacks"})
            ASSERT_TRUE(r.contains(key)) << key << " missing in " << r.dump();
        at[{r["N"].get<int>(), r["obstacles"].get<int>(), r["formulation"].get<std::string>(),
            r["options"].get<std::string>(), r["solver"].get<std::string>(), r["model"].get<std::string>()}] = r;
    }
    // --quick: N = 10 and 20, 0 and 9 obstacles, eight rows each: auvplan's formulation on the
    // fast solver and on Ipopt (auvplan's options), on Ipopt's defaults, the seed on both option
    // sets, the thesis as written, and the dynamic formulation on both solvers.
    ASSERT_EQ(rows.size(), 32u);
    ASSERT_EQ(at.size(), 32u); // no two rows share a key
    for (const int n : {10, 20})
        for (const int obstacles : {0, 9})
        {
            SCOPED_TRACE("N = " + std::to_string(n) + ", obstacles = " + std::to_string(obstacles));
            const auto ours = at.at({n, obstacles, "auvplan", "auvplan", "fast", "kinematic"});
            for (const auto &[formulation, options, solver, model] :
                 std::vector<std::tuple<std::string, std::string, std::string, std::string>>{
                     {"auvplan", "auvplan", "fast", "kinematic"},
                     {"auvplan", "auvplan", "ipopt", "kinematic"},
                     {"auvplan", "default", "ipopt", "kinematic"},
                     {"seed", "auvplan", "ipopt", "kinematic"},
                     {"seed", "default", "ipopt", "kinematic"},
                     {"thesis", "auvplan", "ipopt", "kinematic"},
                     {"auvplan", "auvplan", "fast", "dynamic"},
                     {"auvplan", "auvplan", "ipopt", "dynamic"}})
            {
                SCOPED_TRACE(formulation + " on " + solver + " with " + options + " options, " + model);
                const auto it = at.find({n, obstacles, formulation, options, solver, model});
                ASSERT_NE(it, at.end());
                const auto &r = it->second;
                EXPECT_GT(r["cycles"].get<int>(), 0);
                EXPECT_GT(r["success_rate"].get<double>(), 0.0);
                EXPECT_GT(r["p50_ms"].get<double>(), 0.0);
                // The option set is named and spelled out: Ipopt's defaults are tol 1e-8.
                EXPECT_THAT(r["options_detail"].get<std::string>(),
                            HasSubstr(options == "default" ? "tol 1e-08" : "tol 0.0001"));
                if (solver == "fast")
                {
                    EXPECT_THAT(r["options_detail"].get<std::string>(), HasSubstr("fallback"));
                }
                // The route is longer than the horizon: N is a real horizon, and both
                // formulations solve problems of the same size in the same cycles.
                EXPECT_GE(r["states"].get<double>(), n);
                if (formulation == "seed" || formulation == "thesis")
                {
                    EXPECT_DOUBLE_EQ(r["states"].get<double>(), ours["states"].get<double>());
                }
            }
        }
    // The scaling table: both solvers on one NLP per n, to the same objective.
    EXPECT_THAT(o.output, HasSubstr("growth over the previous n"));
    EXPECT_THAT(o.output, HasSubstr("| yes |"));
    EXPECT_THAT(o.output, ::testing::Not(HasSubstr("| no |"))) << o.output;
    std::filesystem::remove_all(dir);
}

TEST(BenchSmoke, ScalingKeepsFarObstaclesOutOfTheNlp)
{
    const Outcome o = runAuvplan("bench scaling --quick");
    ASSERT_EQ(o.status, 0) << o.output;
    const auto small = tableRows(o.output, "10");
    const auto large = tableRows(o.output, "1000");
    ASSERT_EQ(small.size(), 1u) << o.output;
    ASSERT_EQ(large.size(), 1u) << o.output;
    for (const auto &row : {small[0], large[0]})
    {
        ASSERT_EQ(row.size(), 8u);
        EXPECT_GT(std::stoi(row[1]), 0);                // cycles
        EXPECT_GT(std::stod(row[2]), 0.0);              // p50 ms
        EXPECT_TRUE(row[6] == "yes" || row[6] == "no"); // goal reached (20 cycles only: not yet)
        EXPECT_GT(std::stod(row[7]), 0.0);              // min clearance
    }
    // A world of 1,000 obstacles puts no more into the NLP than one of 10 (sound culling).
    EXPECT_LE(std::stod(large[0][4]), std::stod(small[0][4]) + 1.0);
}

TEST(BenchSmoke, LocalPlannersAreComparedOnTheSameMissions)
{
    const Outcome o = runAuvplan("bench local --quick");
    ASSERT_EQ(o.status, 0) << o.output;
    for (const std::string planner : {"nmpc", "apf", "rrt_replan"})
    {
        SCOPED_TRACE(planner);
        const auto summary = tableRows(o.output, planner);
        ASSERT_EQ(summary.size(), 1u) << o.output;
        ASSERT_EQ(summary[0].size(), 6u);
        const std::string &missions = summary[0][1]; // "k/n"
        EXPECT_NE(missions.find('/'), std::string::npos);
        EXPECT_NE(missions.substr(missions.find('/') + 1), "0");
        if (planner == "nmpc")
        {
            EXPECT_EQ(missions.substr(0, missions.find('/')), missions.substr(missions.find('/') + 1));
            EXPECT_EQ(summary[0][3], "0"); // collisions
        }
    }
}

// Route weights pair with the NMPC's disturbance weights, one each: anything else is refused
// before a mission is flown.
TEST(BenchSmoke, RouteDisturbanceWeightsAreRefusedUnlessOnePerDisturbanceWeight)
{
    const Outcome alone = runAuvplan("bench local --route-disturbance 1");
    EXPECT_EQ(alone.status, 2) << alone.output;
    EXPECT_NE(alone.output.find("--route-disturbance requires --disturbance"), std::string::npos) << alone.output;
    const Outcome uneven = runAuvplan("bench local --disturbance 0,1 --route-disturbance 1");
    EXPECT_EQ(uneven.status, 2) << uneven.output;
    EXPECT_NE(uneven.output.find("1 weights for the 2 of --disturbance"), std::string::npos) << uneven.output;
}

// The planning models side by side on the default mission (in the sea): both fly it, the
// summary has a row per model with its collisions and the dynamic model's cycle time.
TEST(BenchSmoke, PlanningModelsAreComparedOnTheSameMission)
{
    const Outcome o = runAuvplan("bench local --models kinematic,dynamic --quick");
    ASSERT_EQ(o.status, 0) << o.output;
    for (const std::string model : {"kinematic", "dynamic"})
    {
        SCOPED_TRACE(model);
        const auto summary = tableRows(o.output, model);
        ASSERT_EQ(summary.size(), 1u) << o.output;
        ASSERT_EQ(summary[0].size(), 10u);
        EXPECT_EQ(summary[0][1], "1/1");          // missions succeeded
        EXPECT_EQ(summary[0][3], "0");            // collisions
        EXPECT_GT(std::stod(summary[0][8]), 0.0); // cycle p95 ms
    }
}

TEST(BenchSmoke, CoveragePatternsAreComparedOnTheSameScenario)
{
    const std::string scenario = std::string(AUVPLAN_SOURCE_DIR) + "/tests/data/coverage_small.yaml";
    const Outcome o = runAuvplan("bench coverage --quick --scenario " + scenario);
    ASSERT_EQ(o.status, 0) << o.output;
    const auto lawnmower = tableRows(o.output, "lawnmower");
    const auto circles = tableRows(o.output, "circles");
    ASSERT_EQ(lawnmower.size(), 1u) << o.output;
    ASSERT_EQ(circles.size(), 1u) << o.output;
    for (const auto &row : {lawnmower[0], circles[0]})
    {
        ASSERT_EQ(row.size(), 12u);
        EXPECT_EQ(row[1], "1");                       // --quick: one vehicle
        EXPECT_EQ(row[9], "no");                      // no collision
        EXPECT_GT(std::stod(row[2]), 50.0) << row[2]; // covered %
    }
    // In a rigid cage both sweeps keep the standoff; the lawnmower covers the whole band.
    EXPECT_GE(std::stod(lawnmower[0][2]), 95.0);
}

TEST(BenchSmoke, MissionsRunFasterThanRealTime)
{
    const Outcome o = runAuvplan("bench missions --quick");
    ASSERT_EQ(o.status, 0) << o.output;
    int rows = 0;
    std::istringstream in(o.output);
    std::string line;
    while (std::getline(in, line))
    {
        if (line.rfind("| ", 0) != 0 || line.find("x |") == std::string::npos)
            continue;
        ++rows;
        EXPECT_NE(line.find("| yes |"), std::string::npos) << line;
        const auto factor = line.substr(0, line.find("x |"));
        EXPECT_GT(std::stod(factor.substr(factor.rfind('|') + 1)), 1.0) << line;
    }
    EXPECT_GE(rows, 1) << o.output;
}

TEST(BenchSmoke, GeometryMissionsPlanAroundTheMeshAndTheMap)
{
    // Issue 19: a 10,000-triangle collar and a 100,000+ leaf OctoMap; every leg's straight line
    // is blocked, so the global planner works, and the NMPC flies among the boxes.
    const Outcome o = runAuvplan("bench geometry --quick");
    ASSERT_EQ(o.status, 0) << o.output;
    const auto mesh = tableRows(o.output, "mesh");
    const auto map = tableRows(o.output, "octomap");
    ASSERT_EQ(mesh.size(), 1u) << o.output;
    ASSERT_EQ(map.size(), 1u) << o.output;
    EXPECT_EQ(mesh[0][1], "10000 triangles");
    EXPECT_GE(std::stol(map[0][1]), 100000L) << map[0][1]; // occupied leaves
    for (const auto &row : {mesh[0], map[0]})
    {
        ASSERT_EQ(row.size(), 16u);
        EXPECT_EQ(row[5], "3/3");                    // every leg planned, exactly
        EXPECT_GT(std::stod(row[6]), 0.0) << row[6]; // by the global planner (the lines are blocked)
        EXPECT_EQ(row[7], "yes");                    // every goal
        EXPECT_EQ(row[8], "no");                     // no collision with the exact geometry
        EXPECT_GT(std::stod(row[9]), 0.0);           // min clearance
        EXPECT_GT(std::stoi(row[14]), 100);          // the NMPC saw the geometry's boxes
    }
}
