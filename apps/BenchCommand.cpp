#include "apps/Commands.h"
#include "bench/CoverageBenchmark.h"
#include "bench/GeometryBenchmark.h"
#include "bench/NetBenchmark.h"
#include "bench/NmpcBenchmark.h"
#include "bench/SuiteBenchmarks.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

namespace auvplan::apps
{
namespace
{
struct NmpcArguments
{
    std::string json;
    std::string markdown;
    bool quick{false};
    bool noSlsqp{false};
    bool noDynamic{false};
    std::vector<int> horizons;
    std::vector<int> obstacles;
};

/// Arguments of the other benchmarks: a Markdown output and a quick (smoke) mode.
struct SuiteArguments
{
    std::string markdown;
    bool quick{false};
    std::vector<std::string> scenarios;
    std::vector<std::string> planners{"nmpc", "apf", "rrt_replan"};
    int repetitions{3};
    int random{10};
    std::uint64_t seed{2026};
    std::vector<std::string> models; ///< bench local: compare planning models instead of planners
    double maxCurrent{0.5};
    int horizon{0};
    std::vector<double> disturbance;      ///< bench local: compare disturbance weights instead of planners
    std::vector<double> routeDisturbance; ///< ... with these route weights (planner.global.disturbance_weight)
};

bool writeText(const std::string &path, const std::string &text)
{
    if (path.empty())
        return true;
    std::ofstream out(path);
    out << text;
    if (!out)
    {
        fmt::print(stderr, "auvplan bench: cannot write {}: {}\n", path, std::strerror(errno));
        return false;
    }
    return true;
}

std::vector<std::string> caseStudyFiles()
{
    std::vector<std::string> files;
    for (const char *name : {"case1_cluttered", "case2_multi_robot", "case3_narrow_passage", "case4_inspect_cage",
                             "case5_inspect_cage_obstacles", "case6_obstacle_rich", "default_inspection"})
        files.push_back(std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    return files;
}

std::string machineLine()
{
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string line;
    std::string model = "unknown CPU";
    while (std::getline(cpuinfo, line))
    {
        if (line.rfind("model name", 0) == 0)
        {
            model = line.substr(line.find(':') + 2);
            break;
        }
    }
    return fmt::format("{}, {} hardware threads", model, std::thread::hardware_concurrency());
}

int runNmpcBench(const NmpcArguments &args)
{
    bench::NmpcBenchmarkOptions options;
    if (args.quick)
    {
        options.horizons = {10, 20};
        options.obstacleCounts = {0, 9};
        options.maxCycles = 20;
        options.startDistance = 18.0; // just before the first spheres (x = 22 and 27 m)
    }
    if (!args.horizons.empty())
        options.horizons = args.horizons;
    if (!args.obstacles.empty())
        options.obstacleCounts = args.obstacles;
    options.withSlsqp = !args.noSlsqp;
    options.withDynamic = !args.noDynamic;
    fmt::print(stderr,
               "auvplan bench nmpc: {} (N x obstacles), receding horizon along a {:g} m route among case study A.1's "
               "spheres\n",
               machineLine(), bench::kNmpcBenchRouteLength);
    const auto rows = bench::runNmpcBenchmark(
        options,
        [](const bench::NmpcBenchmarkRow &r)
        {
            fmt::print(
                stderr,
                "  {:7} {:9} {:5} {:7} N={:3} obstacles={} states={:5.1f} cycles={:3} p50 {:8.3f} ms p95 {:8.3f} "
                "ms mean {:8.3f} ms iterations {:6.1f} success {:3.0f} % fallbacks {}\n",
                r.formulation, r.model, r.solver, r.options, r.horizon, r.obstacles, r.states, r.cycles, r.p50Ms,
                r.p95Ms, r.meanMs, r.iterations, 100.0 * r.successRate, r.fallbacks);
        });
    std::string table = bench::toMarkdown(rows);
    // How a solve's cost grows with n (issue 18), both solvers on one synthetic NLP per size.
    const auto scaling = args.quick ? bench::runNmpcScaling({10, 20}, 5) : bench::runNmpcScaling();
    table += "\nA solve's cost against the horizon: a straight leg of n 1 m segments past a sphere every 4 m "
             "(alternately 0.3 m left and right of the line), solved cold from the straight line on auvplan's "
             "options; medians of 30 solves (5 with --quick).\n\n" +
             bench::scalingMarkdown(scaling);
    fmt::print("{}", table);
    if (!writeText(args.json, bench::toJson(rows)) || !writeText(args.markdown, table))
        return kExitInvalidInput;
    return kExitSuccess;
}
int runNetBench(const SuiteArguments &args, const bench::NetBenchCage &cage)
{
    fmt::print(stderr, "auvplan bench net: {}\n", machineLine());
    const auto loss = bench::runNetLossBenchmark(cage);
    const auto timing = bench::runNetTimingBenchmark(cage, args.quick);
    const std::string table = bench::toMarkdown(cage, loss, timing);
    fmt::print("{}", table);
    return writeText(args.markdown, table) ? kExitSuccess : kExitInvalidInput;
}

int runGeometryBench(const SuiteArguments &args, const std::vector<std::uint64_t> &seeds, int horizon)
{
    fmt::print(stderr, "auvplan bench geometry: {}\n", machineLine());
    try
    {
        std::vector<bench::GeometryTimingRow> timing;
        const auto rows = bench::runGeometryBenchmark(args.quick ? std::vector<std::uint64_t>{seeds.front()} : seeds,
                                                      horizon, args.quick, timing);
        const std::string table = bench::toMarkdown(rows, timing);
        fmt::print("{}", table);
        return writeText(args.markdown, table) ? kExitSuccess : kExitInvalidInput;
    }
    catch (const std::exception &e)
    {
        fmt::print(stderr, "auvplan bench geometry: {}\n", e.what());
        return kExitInvalidInput;
    }
}

int runCoverageBench(const SuiteArguments &args, const std::vector<std::string> &patterns,
                     const std::vector<int> &vehicles)
{
    fmt::print(stderr, "auvplan bench coverage: {}\n", machineLine());
    const std::string file = args.scenarios.empty()
                                 ? std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/case8_net_coverage.yaml"
                                 : args.scenarios.front();
    try
    {
        const auto rows = bench::runCoverageBenchmark(file, patterns, args.quick ? std::vector<int>{1} : vehicles);
        const std::string table = bench::toMarkdown(file, rows);
        fmt::print("{}", table);
        return writeText(args.markdown, table) ? kExitSuccess : kExitInvalidInput;
    }
    catch (const std::exception &e)
    {
        fmt::print(stderr, "auvplan bench coverage: {}\n", e.what());
        return kExitInvalidInput;
    }
}

int runScalingBench(const SuiteArguments &args)
{
    fmt::print(stderr, "auvplan bench scaling: {}\n", machineLine());
    const std::vector<int> sizes = args.quick ? std::vector<int>{10, 1000} : std::vector<int>{10, 100, 1000, 10000};
    const auto rows = bench::runScalingBenchmark(sizes, args.quick ? 20 : 0);
    const std::string table = bench::toMarkdown(rows);
    fmt::print("{}", table);
    return writeText(args.markdown, table) ? kExitSuccess : kExitInvalidInput;
}

int runDisturbanceBench(const SuiteArguments &args)
{
    if (!args.routeDisturbance.empty() && args.routeDisturbance.size() != args.disturbance.size())
    {
        fmt::print(stderr,
                   "auvplan bench local: --route-disturbance has {} weights for the {} of --disturbance: give "
                   "one each, or none\n",
                   args.routeDisturbance.size(), args.disturbance.size());
        return kExitInvalidInput;
    }
    fmt::print(stderr, "auvplan bench local --disturbance: {}\n", machineLine());
    std::vector<std::string> files =
        args.scenarios.empty()
            ? std::vector<std::string>{std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/default_inspection.yaml"}
            : args.scenarios;
    const int random = args.quick ? 1 : args.random;
    const auto rows = bench::runDisturbanceBenchmark(
        args.disturbance, args.routeDisturbance, files, random, args.seed,
        [](const bench::DisturbanceRow &r)
        {
            fmt::print(
                stderr,
                "  {:28} weight {:<5g} route {:<5g} {} goals {}/{} contacts {} disturbance {:.1f} fish-s {:.1f} s\n",
                r.scenario, r.weight, r.routeWeight, r.success ? "ok    " : "FAILED", r.goalsReached, r.goalsTotal,
                r.contacts, r.disturbance, r.missionTimeS);
        });
    const std::string table = bench::toMarkdown(rows);
    fmt::print("{}", table);
    return writeText(args.markdown, table) ? kExitSuccess : kExitInvalidInput;
}

int runPlanningModelBench(const SuiteArguments &args)
{
    fmt::print(stderr, "auvplan bench local --models: {}\n", machineLine());
    std::vector<std::string> files =
        args.scenarios.empty()
            ? std::vector<std::string>{std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/default_inspection.yaml"}
            : args.scenarios;
    const int random = args.quick ? 0 : args.random;
    const auto rows = bench::runPlanningModelBenchmark(
        args.models, files, random, args.seed, args.maxCurrent, args.horizon,
        [](const bench::PlanningModelRow &r)
        {
            fmt::print(stderr,
                       "  {:28} {:17} {} goals {}/{} min clearance {:.3f} m tracking rms {:.3f} m p95 {:.2f} ms\n",
                       r.scenario, r.model, r.success ? "ok    " : "FAILED", r.goalsReached, r.goalsTotal,
                       r.minClearance, r.trackingRms, r.p95Ms);
        });
    const std::string table = bench::toMarkdown(rows);
    fmt::print("{}", table);
    return writeText(args.markdown, table) ? kExitSuccess : kExitInvalidInput;
}

int runLocalBench(const SuiteArguments &args)
{
    if (!args.models.empty())
        return runPlanningModelBench(args);
    if (!args.disturbance.empty())
        return runDisturbanceBench(args);
    fmt::print(stderr, "auvplan bench local: {}\n", machineLine());
    std::vector<std::string> files = args.scenarios.empty() ? caseStudyFiles() : args.scenarios;
    if (args.quick)
        files.resize(1);
    const int random = args.quick ? 0 : args.random;
    const auto rows = bench::runLocalPlannerBenchmark(
        args.planners, files, random, args.seed,
        [](const bench::LocalPlannerRow &r)
        {
            fmt::print(stderr, "  {:28} {:10} {} goals {}/{} path {:.1f} m min clearance {:.3f} m\n", r.scenario,
                       r.planner, r.success ? "ok    " : "FAILED", r.goalsReached, r.goalsTotal, r.pathLength,
                       r.minClearance);
        });
    const std::string table = bench::toMarkdown(rows);
    fmt::print("{}", table);
    return writeText(args.markdown, table) ? kExitSuccess : kExitInvalidInput;
}

int runMissionsBench(const SuiteArguments &args)
{
    fmt::print(stderr, "auvplan bench missions: {}\n", machineLine());
    std::vector<std::string> files = args.scenarios.empty() ? caseStudyFiles() : args.scenarios;
    if (args.quick)
        files.resize(1);
    const auto rows = bench::runMissionBenchmark(
        "/proc/self/exe", files, args.quick ? 1 : args.repetitions,
        [](const bench::MissionRow &r)
        { fmt::print(stderr, "  {:28} {:.0f}x real time, {:.1f} MB\n", r.scenario, r.realTimeFactor, r.peakRssMb); });
    const std::string table = bench::toMarkdown(rows);
    fmt::print("{}", table);
    return writeText(args.markdown, table) ? kExitSuccess : kExitInvalidInput;
}
} // namespace

void addBenchCommand(CLI::App &app, int &exitCode)
{
    CLI::App *bench = app.add_subcommand("bench", "Benchmarks (timing on this machine; not tests)");
    bench->require_subcommand(1);
    auto nmpc = std::make_shared<NmpcArguments>();
    CLI::App *n = bench->add_subcommand(
        "nmpc", "NMPC solve time against horizon length and obstacles, auvplan vs the thesis's formulation");
    n->add_option("--json", nmpc->json, "Write the rows as JSON");
    n->add_option("--markdown", nmpc->markdown, "Write the table as Markdown");
    n->add_flag(
        "--quick", nmpc->quick,
        "20 cycles of N = 10, 20 and 0, 9 obstacles from 18 m along the route, among the first spheres (a smoke test)");
    n->add_flag("--no-slsqp", nmpc->noSlsqp, "Leave out NLopt's SLSQP (the slowest column)");
    n->add_flag("--no-dynamic", nmpc->noDynamic, "Leave out the dynamic formulation's rows");
    n->add_option("--horizons", nmpc->horizons, "Only these horizons N (default 10 20 50 100)")
        ->check(CLI::Range(2, 200));
    n->add_option("--obstacles", nmpc->obstacles, "Only these obstacle counts (default 0 1 4 9)")
        ->check(CLI::Range(0, 9));
    n->callback([nmpc, &exitCode] { exitCode = runNmpcBench(*nmpc); });

    const auto suite = [bench](const char *name, const char *help)
    {
        auto args = std::make_shared<SuiteArguments>();
        CLI::App *c = bench->add_subcommand(name, help);
        c->add_option("--markdown", args->markdown, "Write the table as Markdown");
        c->add_flag("--quick", args->quick, "A small smoke run");
        return std::make_pair(c, args);
    };
    {
        auto [c, args] = suite("scaling", "Per-cycle planning time against world size (10 .. 10,000 obstacles)");
        c->callback([args = args, &exitCode] { exitCode = runScalingBench(*args); });
    }
    {
        auto [c, args] = suite("local", "Local planners (nmpc, apf, rrt_replan) on the same missions");
        c->add_option("--scenario", args->scenarios,
                      "Scenario files (default: the six case studies and the default mission)");
        c->add_option("--planners", args->planners, "Local planners by name")->delimiter(',');
        c->add_option("--random", args->random, "Random scenarios from the generator, besides the files (default 10)");
        c->add_option("--seed", args->seed, "Seed of the random scenarios (default 2026)");
        c->add_option("--models", args->models,
                      "Compare what the NMPC assumes instead: kinematic, kinematic+margin (the dynamic model's "
                      "tracking margin alone), dynamic; on the default mission and --random sea scenarios")
            ->delimiter(',')
            ->check(CLI::IsMember({"kinematic", "kinematic+margin", "dynamic"}));
        c->add_option("--max-current", args->maxCurrent, "With --models: the sea scenarios' fastest current (m/s)")
            ->check(CLI::Range(0.0, 3.0));
        c->add_option("--horizon", args->horizon, "With --models: N for every scenario (default: the scenario's)")
            ->check(CLI::PositiveNumber);
        CLI::Option *disturbance =
            c->add_option("--disturbance", args->disturbance,
                          "Compare the NMPC's fish disturbance weights instead (planner.local.disturbance_weight, e.g. "
                          "0,0.5): on the default mission with a school and --random sea scenarios with fish")
                ->delimiter(',')
                ->check(CLI::NonNegativeNumber);
        c->add_option("--route-disturbance", args->routeDisturbance,
                      "With --disturbance: the global route's disturbance weight beside each of them "
                      "(planner.global.disturbance_weight, one each, e.g. 0,0,10; default 0)")
            ->delimiter(',')
            ->check(CLI::NonNegativeNumber)
            ->needs(disturbance);
        c->callback([args = args, &exitCode] { exitCode = runLocalBench(*args); });
    }
    {
        auto [c, args] = suite("net", "The deforming net: volume loss against the published figures, query costs");
        auto cage = std::make_shared<bench::NetBenchCage>();
        c->add_option("--radius", cage->radius, "Cage radius (m)")->check(CLI::PositiveNumber);
        c->add_option("--depth", cage->depth, "Net depth (m)")->check(CLI::PositiveNumber);
        c->add_option("--solidity", cage->solidity, "Solidity of the netting")->check(CLI::Range(0.01, 0.99));
        c->add_option("--weight", cage->sinkerWeightN, "Total submerged sinker weight (N)")->check(CLI::PositiveNumber);
        c->callback([args = args, cage, &exitCode] { exitCode = runNetBench(*args, *cage); });
    }
    {
        auto [c, args] =
            suite("coverage", "Net inspection coverage: sweep patterns and numbers of vehicles side by side");
        auto patterns = std::make_shared<std::vector<std::string>>(std::vector<std::string>{"lawnmower", "circles"});
        auto vehicles = std::make_shared<std::vector<int>>(std::vector<int>{1, 2, 3});
        c->add_option("--scenario", args->scenarios, "A coverage scenario (default scenarios/case8_net_coverage.yaml)");
        c->add_option("--patterns", *patterns, "Sweep patterns (lawnmower, circles)")
            ->delimiter(',')
            ->check(CLI::IsMember({"lawnmower", "circles"}));
        c->add_option("--vehicles", *vehicles, "Numbers of vehicles")->delimiter(',')->check(CLI::Range(1, 8));
        c->callback([args = args, patterns, vehicles, &exitCode]
                    { exitCode = runCoverageBench(*args, *patterns, *vehicles); });
    }
    {
        auto [c, args] = suite("geometry", "Missions among a 10,000-triangle mesh and a 100,000-cell OctoMap: global "
                                           "planning against its time limit, the NMPC per cycle, query costs");
        auto seeds = std::make_shared<std::vector<std::uint64_t>>(std::vector<std::uint64_t>{1, 2, 3, 4, 5});
        auto horizon = std::make_shared<int>(20);
        c->add_option("--seeds", *seeds, "Global planner seeds, one mission each per world")->delimiter(',');
        c->add_option("--horizon", *horizon, "N of the NMPC")->check(CLI::Range(2, 200));
        c->callback([args = args, seeds, horizon, &exitCode] { exitCode = runGeometryBench(*args, *seeds, *horizon); });
    }
    {
        auto [c, args] = suite("missions", "Whole missions: real-time factor and peak memory, each in its own process");
        c->add_option("--scenario", args->scenarios,
                      "Scenario files (default: the six case studies and the default mission)");
        c->add_option("--repetitions", args->repetitions, "Runs per scenario (the median wall time is reported)");
        c->callback([args = args, &exitCode] { exitCode = runMissionsBench(*args); });
    }
}

} // namespace auvplan::apps
