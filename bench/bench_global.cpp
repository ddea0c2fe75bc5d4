/**
 * @file bench_global.cpp
 * @brief Benchmark of the OMPL global planners on the cage scenarios (not a test).
 *
 * For every leg of every chosen scenario, every planner and every seed it measures
 *  - the time to the first solution (a run with costThreshold = +infinity), and
 *  - the best cost (path length, OMPL's raw solution before simplification) and the length
 *    after simplification and resampling, after each time budget (a run per budget with
 *    convergence stopping off, so that the planner uses the whole budget).
 * The straight-line shortcut is off: the planners plan every leg. Medians over the seeds
 * are printed as a table; --log PREFIX also runs ompl::tools::Benchmark on each leg and
 * writes OMPL's benchmark log (PREFIX_<scenario>_leg<k>.log, for Planner Arena via
 * ompl_benchmark_statistics.py). Timings depend on the machine's load, which is printed.
 *
 *   bench_global [--quick] [--seeds N] [--planners A,B] [--scenarios A,B] [--log PREFIX]
 */
#include "global/OmplPlanner.h"
#include "global/OmplPlanners.h"
#include "global/OmplProblem.h"
#include "global/OmplRandomSession.h"
#include "scenario/ScenarioLoader.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

using namespace auvplan;

namespace
{
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct Leg
{
    std::string scenario;
    std::string label;
    environment::WorldPtr world;
    global::PlanRequest request;
};

std::vector<std::string> splitList(const std::string &text)
{
    std::vector<std::string> items;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');)
    {
        if (!item.empty())
            items.push_back(item);
    }
    return items;
}

std::vector<Leg> legsOf(const mission::Scenario &scenario)
{
    std::vector<Leg> legs;
    for (const auto &vehicle : scenario.vehicles)
    {
        global::Vec3 from = vehicle.start;
        for (std::size_t i = 0; i < vehicle.goals.size(); ++i)
        {
            Leg leg;
            leg.scenario = scenario.name;
            leg.label = fmt::format("{} {} leg {}", scenario.name, vehicle.name, i);
            leg.world = scenario.world;
            leg.request.start = from;
            leg.request.goal = vehicle.goals[i];
            leg.request.vehicleRadius = vehicle.radius;
            leg.request.clearance = scenario.planner.global.clearance;
            leg.request.step = scenario.planner.step;
            legs.push_back(leg);
            from = vehicle.goals[i];
        }
    }
    return legs;
}

double median(std::vector<double> values)
{
    values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
                 values.end());
    if (values.empty())
        return kNan;
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string cell(double value, int precision = 2)
{
    return std::isfinite(value) ? fmt::format("{:.{}f}", value, precision) : std::string("-");
}

std::string machineLoad()
{
    std::ifstream in("/proc/loadavg");
    std::string one, five, fifteen;
    in >> one >> five >> fifteen;
    return in ? fmt::format("load average {} {} {}", one, five, fifteen) : std::string("load unknown");
}

const global::OmplPlannerInfo *findPlanner(const std::string &name)
{
    for (const auto &info : global::builtinOmplPlanners())
    {
        if (info.name == name)
            return &info;
    }
    return nullptr;
}

/// Per (leg, planner): the measurements over the seeds.
struct Measurements
{
    int solvedFirst{0};
    int runs{0};
    std::vector<double> firstSolutionS;
    std::vector<double> firstCost;
    std::vector<std::vector<double>> rawCostAt; // [budget][seed]
    std::vector<std::vector<double>> finalLengthAt;
    std::vector<int> solvedAt;
};

Measurements measure(const Leg &leg, const global::OmplPlannerInfo &info, int seeds, const std::vector<double> &budgets)
{
    Measurements m;
    m.rawCostAt.resize(budgets.size());
    m.finalLengthAt.resize(budgets.size());
    m.solvedAt.assign(budgets.size(), 0);

    global::OmplPlannerOptions firstOptions;
    firstOptions.tryStraightLine = false;
    global::OmplPlanner first(leg.world, info.name, info.allocator, firstOptions);
    global::OmplPlannerOptions budgetOptions = firstOptions;
    budgetOptions.stopOnConvergence = false;
    global::OmplPlanner anytime(leg.world, info.name, info.allocator, budgetOptions);

    for (int seed = 1; seed <= seeds; ++seed)
    {
        ++m.runs;
        global::PlanRequest request = leg.request;
        request.seed = static_cast<std::uint64_t>(seed);
        request.costThreshold = kInfinity;
        request.timeLimitS = budgets.back();
        const global::PlanResult result = first.plan(request);
        if (result.usable())
        {
            ++m.solvedFirst;
            m.firstSolutionS.push_back(first.lastStatistics().solveTimeS);
            m.firstCost.push_back(first.lastStatistics().rawCost.value_or(kNan));
        }
        for (std::size_t b = 0; b < budgets.size(); ++b)
        {
            request.costThreshold.reset();
            request.timeLimitS = budgets[b];
            const global::PlanResult timed = anytime.plan(request);
            if (timed.usable())
            {
                ++m.solvedAt[b];
                m.rawCostAt[b].push_back(anytime.lastStatistics().rawCost.value_or(kNan));
                m.finalLengthAt[b].push_back(timed.length);
            }
        }
    }
    return m;
}

/**
 * A BIT* (or ABIT*) whose progress properties are safe to read from another thread.
 * ompl::tools::Benchmark samples progress properties from a second thread while the planner
 * runs; BIT*'s "current graph vertices" lists its nearest-neighbour structure while the
 * planner changes it, which crashes OMPL 1.5.2 (segfault in NearestNeighborsGNATNoThreadSafety
 * ::list). Only the scalar properties are kept.
 */
template <typename Planner> class BenchmarkSafe : public Planner
{
public:
    BenchmarkSafe(const ompl::base::SpaceInformationPtr &si, const std::string &name)
      : Planner(si, name)
    {
        for (const char *unsafe : {"current free states INTEGER", "current graph vertices INTEGER",
                                   "number of segments in solution path INTEGER"})
            this->plannerProgressProperties_.erase(unsafe);
    }
};

ompl::base::PlannerPtr benchmarkPlanner(const global::OmplPlannerInfo &info, const ompl::base::SpaceInformationPtr &si)
{
    if (info.name == "BITstar")
        return std::make_shared<BenchmarkSafe<ompl::geometric::BITstar>>(si, "kBITstar");
    if (info.name == "ABITstar")
        return std::make_shared<BenchmarkSafe<ompl::geometric::ABITstar>>(si, "kABITstar");
    return info.allocator(si);
}

/// OMPL's own benchmark of the raw planners on one leg, written in its log format.
void writeOmplLog(const Leg &leg, std::size_t legIndex, const std::vector<const global::OmplPlannerInfo *> &planners,
                  int seeds, double maxTime, const std::string &prefix)
{
    namespace ob = ompl::base;
    const global::PlanningClearance rule(leg.world, leg.request.vehicleRadius, leg.request.clearance);
    global::OmplRandomSession session(1); // the runs draw their seeds from here on
    ompl::geometric::SimpleSetup setup(global::makeSpaceInformation(rule));
    ob::ScopedState<> start(setup.getStateSpace());
    ob::ScopedState<> goal(setup.getStateSpace());
    global::setState(start.get(), leg.request.start);
    global::setState(goal.get(), leg.request.goal);
    setup.setStartAndGoalStates(start, goal, 1e-6);
    setup.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(setup.getSpaceInformation()));
    ompl::tools::Benchmark benchmark(setup, fmt::format("auvplan {} leg {}", leg.scenario, legIndex));
    for (const auto *info : planners)
    {
        benchmark.addPlanner(benchmarkPlanner(*info, setup.getSpaceInformation())); // logged under OMPL's name
    }
    ompl::tools::Benchmark::Request request(maxTime, 4096.0, static_cast<unsigned>(seeds), 0.05, false, false, true);
    benchmark.benchmark(request);
    const std::string file = fmt::format("{}_{}_leg{}.log", prefix, leg.scenario, legIndex);
    benchmark.saveResultsToFile(file.c_str());
    fmt::print("wrote {}\n", file);
}

/// Runs measure() for every leg and planner and prints the table.
void printTable(const std::vector<Leg> &legs, const std::vector<const global::OmplPlannerInfo *> &planners, int seeds,
                const std::vector<double> &budgets)
{
    fmt::print("bench_global: {} seed(s), budgets {} s, straight-line shortcut off; {} at start\n", seeds,
               fmt::format("{}/{}/{}", budgets[0], budgets[1], budgets[2]), machineLoad());
    fmt::print("columns: solved = first-solution runs that succeeded; first ms = median time to the first solution "
               "(max in brackets);\n         m@t = median length of OMPL's best path after t s (before "
               "simplification); final = after simplification at {} s; bound = straight line\n\n",
               budgets.back());
    fmt::print("{:<42} {:<16} {:>6} {:>18} {:>8} {:>8} {:>8} {:>8} {:>8} {:>7}\n", "leg", "planner", "solved",
               "first ms", "first m", fmt::format("m@{}", budgets[0]), fmt::format("m@{}", budgets[1]),
               fmt::format("m@{}", budgets[2]), "final", "bound");
    for (const Leg &leg : legs)
    {
        for (const auto *info : planners)
        {
            const Measurements m = measure(leg, *info, seeds, budgets);
            const double maxFirst =
                m.firstSolutionS.empty() ? kNan : *std::max_element(m.firstSolutionS.begin(), m.firstSolutionS.end());
            fmt::print("{:<42} {:<16} {:>6} {:>18} {:>8} {:>8} {:>8} {:>8} {:>8} {:>7}\n", leg.label, info->name,
                       fmt::format("{}/{}", m.solvedFirst, m.runs),
                       fmt::format("{} ({})", cell(1e3 * median(m.firstSolutionS), 1), cell(1e3 * maxFirst, 1)),
                       cell(median(m.firstCost)), cell(median(m.rawCostAt[0])), cell(median(m.rawCostAt[1])),
                       cell(median(m.rawCostAt[2])), cell(median(m.finalLengthAt[2])),
                       cell((leg.request.goal - leg.request.start).norm()));
            std::fflush(stdout);
        }
    }
    fmt::print("\n{} at the end\n", machineLoad());
    std::fflush(stdout);
}
} // namespace

int main(int argc, char **argv)
{
    CLI::App app{"bench_global: OMPL global planners on the cage scenarios (time to first solution, cost over time)"};
    bool quick = false;
    int seeds = 10;
    std::string plannerList = "RRTstar,InformedRRTstar,BITstar,PRMstar";
    std::string scenarioList = "case1_cluttered,case4_inspect_cage,case5_inspect_cage_obstacles,default_inspection";
    std::string logPrefix;
    bool skipTable = false;
    std::string scenarioDir = std::string(AUVPLAN_SOURCE_DIR) + "/scenarios";
    app.add_flag("--quick", quick, "one seed and budgets 0.02/0.05/0.1 s (a smoke run for CI)");
    app.add_option("--seeds", seeds, "seeds per planner and leg")->check(CLI::PositiveNumber);
    app.add_option("--planners", plannerList, "comma-separated planner names");
    app.add_option("--scenarios", scenarioList, "comma-separated scenario names (files in --scenario-dir)");
    app.add_option("--scenario-dir", scenarioDir, "where the scenario files are");
    app.add_option("--log", logPrefix, "also write OMPL benchmark logs PREFIX_<scenario>_leg<k>.log");
    app.add_flag("--skip-table", skipTable, "with --log: only write the OMPL benchmark logs");
    CLI11_PARSE(app, argc, argv);

    std::vector<double> budgets{0.1, 0.5, 1.0};
    if (quick)
    {
        seeds = 1;
        budgets = {0.02, 0.05, 0.1};
    }
    std::vector<const global::OmplPlannerInfo *> planners;
    for (const std::string &name : splitList(plannerList))
    {
        const auto *info = findPlanner(name);
        if (!info)
        {
            fmt::print(stderr, "bench_global: '{}' is not a built-in OMPL planner\n", name);
            return 2;
        }
        planners.push_back(info);
    }
    std::vector<Leg> legs;
    for (const std::string &name : splitList(scenarioList))
    {
        const mission::LoadResult loaded = mission::loadScenarioFile(scenarioDir + "/" + name + ".yaml");
        if (!loaded.ok())
        {
            fmt::print(stderr, "{}", loaded.errorText());
            return 2;
        }
        for (Leg &leg : legsOf(*loaded.scenario))
            legs.push_back(std::move(leg));
    }

    if (!skipTable)
        printTable(legs, planners, seeds, budgets);

    if (!logPrefix.empty())
    {
        std::map<std::string, std::size_t> legIndex;
        for (const Leg &leg : legs)
            writeOmplLog(leg, legIndex[leg.scenario]++, planners, seeds, budgets.back(), logPrefix);
    }
    return 0;
}
