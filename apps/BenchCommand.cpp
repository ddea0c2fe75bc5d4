#include "apps/Commands.h"
#include "bench/NmpcBenchmark.h"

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
};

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
    }
    fmt::print(stderr, "auvplan bench nmpc: {} (N x obstacles), receding horizon on case study A.1's straight path\n",
               machineLine());
    const auto rows = bench::runNmpcBenchmark(options, [](const bench::NmpcBenchmarkRow &r) {
        fmt::print(stderr, "  {:7} N={:3} obstacles={} cycles={:3} p50 {:8.3f} ms p95 {:8.3f} ms iterations {:6.1f}\n",
                   r.formulation, r.horizon, r.obstacles, r.cycles, r.p50Ms, r.p95Ms, r.iterations);
    });
    const std::string table = bench::toMarkdown(rows);
    fmt::print("{}", table);
    const auto write = [](const std::string &path, const std::string &text) {
        std::ofstream out(path);
        out << text;
        if (!out)
        {
            fmt::print(stderr, "auvplan bench nmpc: cannot write {}: {}\n", path, std::strerror(errno));
            return false;
        }
        return true;
    };
    if (!args.json.empty() && !write(args.json, bench::toJson(rows)))
        return kExitInvalidInput;
    if (!args.markdown.empty() && !write(args.markdown, table))
        return kExitInvalidInput;
    return kExitSuccess;
}
}  // namespace

void addBenchCommand(CLI::App &app, int &exitCode)
{
    CLI::App *bench = app.add_subcommand("bench", "Benchmarks (timing on this machine; not tests)");
    bench->require_subcommand(1);
    auto nmpc = std::make_shared<NmpcArguments>();
    CLI::App *n = bench->add_subcommand("nmpc", "NMPC solve time against horizon length and obstacles, auvplan vs the thesis's formulation");
    n->add_option("--json", nmpc->json, "Write the rows as JSON");
    n->add_option("--markdown", nmpc->markdown, "Write the table as Markdown");
    n->add_flag("--quick", nmpc->quick, "A few cycles of N = 10, 20 and 0, 9 obstacles (a smoke test)");
    n->callback([nmpc, &exitCode] { exitCode = runNmpcBench(*nmpc); });
}

}  // namespace auvplan::apps
