#include "bench/NmpcBenchmark.h"

#include "local/IpoptSolver.h"
#include "local/NloptSolver.h"
#include "local/NmpcPlanner.h"
#include "mission/RunOutput.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

namespace auvplan::bench
{
namespace
{
using Clock = std::chrono::steady_clock;
using environment::Sphere;
using environment::Vec3;

const Vec3 kStart(0.0, 0.0, 1.0);
const Vec3 kGoal(29.0, 0.0, 6.0);

/// Case study A.1's nine spheres, nearest to the straight start-goal path first.
std::vector<Sphere> caseStudyOneObstacles()
{
    std::vector<Sphere> spheres{{Vec3(18, -1, 4.5), 2.0}, {Vec3(10, 0, 1.8), 1.5}, {Vec3(6, 1, 3), 1.0},
                                {Vec3(5, 4, 4), 2.0},     {Vec3(5, -4, 4), 2.0},   {Vec3(25, 4, 4), 2.0},
                                {Vec3(25, -4, 4), 2.0},   {Vec3(15, 4, 2), 1.0},   {Vec3(15, -4, 2), 1.0}};
    std::stable_sort(spheres.begin(), spheres.end(), [](const Sphere &a, const Sphere &b) {
        return environment::segmentDistance(a, kStart, kGoal) < environment::segmentDistance(b, kStart, kGoal);
    });
    return spheres;
}

NmpcBenchmarkRow summarise(const std::string &formulation, int horizon, int obstacles, const std::vector<double> &ms,
                           double iterations, int successes, int solverCycles)
{
    NmpcBenchmarkRow row;
    row.formulation = formulation;
    row.horizon = horizon;
    row.obstacles = obstacles;
    row.cycles = static_cast<int>(ms.size());
    const mission::Percentiles p = mission::percentiles(ms);
    row.p50Ms = p.p50;
    row.p95Ms = p.p95;
    double sum = 0.0;
    for (const double v : ms)
        sum += v;
    row.meanMs = ms.empty() ? 0.0 : sum / static_cast<double>(ms.size());
    row.iterations = ms.empty() ? 0.0 : iterations / static_cast<double>(ms.size());
    row.successRate = ms.empty() ? 0.0 : static_cast<double>(successes) / static_cast<double>(ms.size());
    row.solverShare = ms.empty() ? 0.0 : static_cast<double>(solverCycles) / static_cast<double>(ms.size());
    return row;
}
}  // namespace

std::vector<NmpcBenchmarkRow> runNmpcBenchmark(const NmpcBenchmarkOptions &options,
                                               const std::function<void(const NmpcBenchmarkRow &)> &progress)
{
    const std::vector<Sphere> all = caseStudyOneObstacles();
    std::vector<NmpcBenchmarkRow> rows;
    for (const int count : options.obstacleCounts)
    {
        environment::WorldDescription d;
        d.bounds = {Vec3(-1, -8, 0), Vec3(30, 8, 8)};  // the box of case study A.1
        for (int j = 0; j < std::min<int>(count, static_cast<int>(all.size())); ++j)
            d.obstacles.emplace_back(all[static_cast<std::size_t>(j)]);
        const environment::WorldPtr world = environment::World::create(std::move(d));
        for (const int horizon : options.horizons)
        {
            local::LocalPlannerSettings settings;
            settings.horizon = horizon;
            settings.deterministic = true;  // both formulations run to their own end
            local::NmpcPlanner planner(world, settings);
            planner.setReference({kStart, kGoal});
            local::IpoptSolver seedSolver;

            const local::NmpcOptions thesis = local::NmpcOptions::thesis();
            local::SolveOptions seedOptions = thesis.solve;
            seedOptions.wallTimeLimitS = 60.0;
            local::NloptSolver slsqp;
            // SLSQP is dense: at N = 100 a cycle takes seconds, so long horizons sample cycles.
            const int slsqpEvery = horizon <= 20 ? 1 : (horizon <= 50 ? 5 : 10);
            local::SolveOptions slsqpOptions = seedOptions;
            slsqpOptions.wallTimeLimitS = 5.0;
            slsqpOptions.maxIterations = 1000;
            std::vector<double> slsqpMs;
            double slsqpIterations = 0.0;
            int slsqpOk = 0;

            std::vector<double> oursMs, seedMs;
            double oursIterations = 0.0, seedIterations = 0.0;
            int oursOk = 0, seedOk = 0, oursSolver = 0, seedSolverCycles = 0;
            Vec3 x = kStart;
            double t = 0.0;
            for (int cycle = 0; (options.maxCycles == 0 || cycle < options.maxCycles) && (x - kGoal).norm() > 0.3 &&
                                cycle < 2000;
                 ++cycle)
            {
                local::LocalPlanRequest request;
                request.time = t;
                request.position = x;
                const auto started = Clock::now();
                const local::LocalPlanResult result = planner.plan(request);
                oursMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - started).count());
                oursIterations += result.iterations;
                oursSolver += result.solves > 0 ? 1 : 0;
                oursOk += result.isFallback() ? 0 : 1;

                // The same cycle's problem, the thesis's way.
                const auto &context = planner.lastContext();
                if (context && context->time == t && context->intervals >= 2)
                {
                    const auto seedStarted = Clock::now();
                    const local::NmpcProblem problem(planner.buildProblem(*context, thesis));
                    const local::SolveReport report = seedSolver.solve(problem, seedOptions);
                    seedMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - seedStarted).count());
                    seedIterations += report.iterations;
                    ++seedSolverCycles;
                    if (local::isConverged(report.status) && !report.x.empty() &&
                        world->pathIsFree(problem.states(report.x.data()), settings.vehicleRadius, 0.0))
                        ++seedOk;
                    if (options.withSlsqp && cycle % slsqpEvery == 0)
                    {
                        const auto slsqpStarted = Clock::now();
                        const local::NmpcProblem same(planner.buildProblem(*context, thesis));
                        const local::SolveReport sq = slsqp.solve(same, slsqpOptions);
                        slsqpMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - slsqpStarted).count());
                        slsqpIterations += sq.iterations;
                        if (local::isConverged(sq.status) && !sq.x.empty() &&
                            world->pathIsFree(same.states(sq.x.data()), settings.vehicleRadius, 0.0))
                            ++slsqpOk;
                    }
                }
                const local::Polyline line(result.path);
                x = line.pointAt(settings.speed * settings.cyclePeriod());
                t += settings.cyclePeriod();
            }
            rows.push_back(summarise("auvplan", horizon, count, oursMs, oursIterations, oursOk, oursSolver));
            rows.push_back(summarise("seed", horizon, count, seedMs, seedIterations, seedOk, seedSolverCycles));
            if (progress)
            {
                progress(rows[rows.size() - 2]);
                progress(rows.back());
            }
            if (options.withSlsqp)
            {
                rows.push_back(summarise("slsqp", horizon, count, slsqpMs, slsqpIterations, slsqpOk,
                                         static_cast<int>(slsqpMs.size())));
                if (progress)
                    progress(rows.back());
            }
        }
    }
    return rows;
}

std::string toJson(const std::vector<NmpcBenchmarkRow> &rows)
{
    nlohmann::json out = nlohmann::json::array();
    for (const NmpcBenchmarkRow &r : rows)
        out.push_back({{"formulation", r.formulation},
                       {"N", r.horizon},
                       {"obstacles", r.obstacles},
                       {"cycles", r.cycles},
                       {"p50_ms", std::round(r.p50Ms * 1000.0) / 1000.0},
                       {"p95_ms", std::round(r.p95Ms * 1000.0) / 1000.0},
                       {"mean_ms", std::round(r.meanMs * 1000.0) / 1000.0},
                       {"iterations", std::round(r.iterations * 100.0) / 100.0},
                       {"success_rate", std::round(r.successRate * 1000.0) / 1000.0},
                       {"solver_share", std::round(r.solverShare * 1000.0) / 1000.0}});
    return out.dump(2) + "\n";
}

std::string toMarkdown(const std::vector<NmpcBenchmarkRow> &rows)
{
    std::map<std::pair<int, int>, const NmpcBenchmarkRow *> seed, slsqp;
    for (const NmpcBenchmarkRow &r : rows)
    {
        if (r.formulation == "seed")
            seed[{r.horizon, r.obstacles}] = &r;
        if (r.formulation == "slsqp")
            slsqp[{r.horizon, r.obstacles}] = &r;
    }
    std::string out = "| N | obstacles | cycles | auvplan p50 / p95 ms | auvplan iterations | auvplan solver share | "
                      "seed p50 / p95 ms | seed iterations | seed success | speed-up (mean) | "
                      "SLSQP (seed) p50 / p95 ms | SLSQP success |\n"
                      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const NmpcBenchmarkRow &r : rows)
    {
        if (r.formulation != "auvplan")
            continue;
        const auto it = seed.find({r.horizon, r.obstacles});
        const NmpcBenchmarkRow *s = it == seed.end() ? nullptr : it->second;
        const auto q = slsqp.find({r.horizon, r.obstacles});
        const NmpcBenchmarkRow *sq = q == slsqp.end() ? nullptr : q->second;
        out += fmt::format("| {} | {} | {} | {:.2f} / {:.2f} | {:.1f} | {:.0f} % | {} | {} | {} | {} | {} | {} |\n", r.horizon,
                           r.obstacles, r.cycles, r.p50Ms, r.p95Ms, r.iterations, 100.0 * r.solverShare,
                           s ? fmt::format("{:.2f} / {:.2f}", s->p50Ms, s->p95Ms) : "-",
                           s ? fmt::format("{:.1f}", s->iterations) : "-",
                           s ? fmt::format("{:.0f} %", 100.0 * s->successRate) : "-",
                           s && r.meanMs > 0 ? fmt::format("{:.1f}x", s->meanMs / r.meanMs) : "-",
                           sq && sq->cycles > 0 ? fmt::format("{:.2f} / {:.2f} ({} cycles)", sq->p50Ms, sq->p95Ms, sq->cycles) : "-",
                           sq && sq->cycles > 0 ? fmt::format("{:.0f} %", 100.0 * sq->successRate) : "-");
    }
    return out;
}

}  // namespace auvplan::bench
