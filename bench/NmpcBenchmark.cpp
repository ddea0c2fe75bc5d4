#include "bench/NmpcBenchmark.h"

#include "dynamics/VehicleParameters.h"
#include "local/FastSolver.h"
#include "local/IpoptSolver.h"
#include "local/NloptSolver.h"
#include "local/NmpcPlanner.h"
#include "report/RunOutput.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <tuple>

namespace auvplan::bench
{
namespace
{
using Clock = std::chrono::steady_clock;
using environment::Sphere;
using environment::Vec3;

const Vec3 kStart(0.0, 0.0, 1.0);
const Vec3 kGoal(kNmpcBenchRouteLength, 0.0, 6.0);
/// A.1 is 29 m from start to goal; its spheres are stretched along the longer route.
constexpr double kStretch = kNmpcBenchRouteLength / 29.0;

/// Case study A.1's nine spheres along the route, nearest to the straight path first.
std::vector<Sphere> caseStudyOneObstacles()
{
    std::vector<Sphere> spheres{{Vec3(18, -1, 4.5), 2.0}, {Vec3(10, 0, 1.8), 1.5}, {Vec3(6, 1, 3), 1.0},
                                {Vec3(5, 4, 4), 2.0},     {Vec3(5, -4, 4), 2.0},   {Vec3(25, 4, 4), 2.0},
                                {Vec3(25, -4, 4), 2.0},   {Vec3(15, 4, 2), 1.0},   {Vec3(15, -4, 2), 1.0}};
    for (Sphere &s : spheres)
        s.center.x() *= kStretch;
    std::stable_sort(
        spheres.begin(), spheres.end(),
        [](const Sphere &a, const Sphere &b)
        { return environment::segmentDistance(a, kStart, kGoal) < environment::segmentDistance(b, kStart, kGoal); });
    return spheres;
}

/// The options of a row: those of each solve and those of the Ipopt backend.
struct OptionSet
{
    local::SolveOptions solve;
    local::IpoptOptions ipopt;
};

/// Ipopt's own defaults, also when a solve is a warm start (auvplan's warm start changes
/// mu_init, bound_push and bound_frac; the named options put them back).
OptionSet ipoptDefaults()
{
    OptionSet o;
    o.solve.tolerance = 1e-8;
    o.solve.acceptableTolerance = 1e-6;
    o.solve.maxIterations = 3000;
    o.ipopt = local::IpoptOptions::ipoptDefaults();
    o.ipopt.named = {{"mu_init", "0.1"}, {"bound_push", "0.01"}, {"bound_frac", "0.01"}};
    return o;
}

std::string describe(const OptionSet &set)
{
    const local::SolveOptions &o = set.solve;
    const local::IpoptOptions &ip = set.ipopt;
    std::string text =
        fmt::format("Ipopt tol {:g}, acceptable_tol {:g}, acceptable_iter {}, acceptable_constr_viol_tol "
                    "{:g}, max_soc {}, constr_mult_init_max {:g}, mumps_pivot_order {}, "
                    "min_refinement_steps {}, mu_strategy {}, max_iter {}",
                    o.tolerance, o.acceptableTolerance, ip.lightweightLinearAlgebra ? 1 : 15,
                    ip.lightweightLinearAlgebra ? 1e-6 : 1e-2, ip.lightweightLinearAlgebra ? 0 : 4,
                    ip.lightweightLinearAlgebra ? 0.0 : 1000.0, ip.lightweightLinearAlgebra ? "0 (AMD)" : "7 (auto)",
                    ip.lightweightLinearAlgebra ? 0 : 1, ip.adaptiveBarrier ? "adaptive" : "monotone", o.maxIterations);
    if (ip.named.empty())
        text += ", mu_init 0.1 (cold) / 1e-3 (warm start), bound_push and bound_frac 1e-2 (cold) / 1e-6 (warm)";
    for (const auto &[key, value] : ip.named)
        text += fmt::format(", {} {}", key, value);
    return text;
}

std::string describeFast(const local::NmpcOptions &n)
{
    const local::SolveOptions &o = n.solve;
    const local::FastSolverOptions &f = n.fast;
    return fmt::format(
        "fast solver tol {:g}, acceptable_tol {:g}, acceptable_iter {}, acceptable_constr_viol_tol {:g}, "
        "constr_viol_tol {:g}, compl_inf_tol {:g}, monotone barrier (kappa_mu {:g}, theta_mu {:g}), "
        "filter line search with up to 4 second-order corrections, max_iter {}, mu_init 0.1 (cold) / "
        "1e-3 (warm start), bound_push 1e-2 (cold) / 1e-6 (warm), slack_bound_push 1e-2, "
        "constr_mult_init_max 0; Ipopt (auvplan's options) as its fallback",
        o.tolerance, o.acceptableTolerance, f.acceptableIterations, f.acceptableViolation, f.violationTolerance,
        f.complementarityTolerance, f.barrierDecrease, f.barrierSuperlinear, o.maxIterations);
}

/// The vehicle of the dynamic rows: a BlueROV2 Heavy (von Benzon et al. 2022) at 0.5 m/s.
constexpr double kDynamicSpeed = 0.5;
/// ... in a constant cross current it knows (m/s, NED).
const Vec3 kDynamicCurrent(0.05, 0.15, 0.0);

std::string describeSlsqp(const local::SolveOptions &o)
{
    return fmt::format("NLopt SLSQP ftol_rel {:g}, xtol_rel {:g}, constraint tolerance 1e-8, maxeval {}",
                       o.tolerance * 1e-4, o.tolerance * 1e-2, o.maxIterations);
}

/// What one row collects over a run.
struct Tally
{
    std::vector<double> ms;
    double iterations{0.0};
    double states{0.0};
    int successes{0};
    int solverCycles{0};
    double solverMs{0.0};
    int fallbacks{0};

    void add(double milliseconds, int iters, int n, bool ok, bool solver, int fellBack = 0)
    {
        fallbacks += fellBack;
        solverMs += solver ? milliseconds : 0.0;
        ms.push_back(milliseconds);
        iterations += iters;
        states += n;
        successes += ok ? 1 : 0;
        solverCycles += solver ? 1 : 0;
    }
};

NmpcBenchmarkRow summarise(const std::string &formulation, const std::string &options, const std::string &detail,
                           int horizon, int obstacles, int every, const Tally &tally,
                           const std::string &solver = "ipopt", const std::string &model = "kinematic")
{
    NmpcBenchmarkRow row;
    row.solver = solver;
    row.model = model;
    row.fallbacks = tally.fallbacks;
    row.formulation = formulation;
    row.options = options;
    row.optionsDetail = detail;
    row.horizon = horizon;
    row.obstacles = obstacles;
    row.sampleEvery = every;
    const auto &ms = tally.ms;
    row.cycles = static_cast<int>(ms.size());
    const mission::Percentiles p = mission::percentiles(ms);
    row.p50Ms = p.p50;
    row.p95Ms = p.p95;
    double sum = 0.0;
    for (const double v : ms)
        sum += v;
    const double count = static_cast<double>(ms.size());
    row.meanMs = ms.empty() ? 0.0 : sum / count;
    row.iterations = ms.empty() ? 0.0 : tally.iterations / count;
    row.states = ms.empty() ? 0.0 : tally.states / count;
    row.successRate = ms.empty() ? 0.0 : tally.successes / count;
    row.solverShare = ms.empty() ? 0.0 : tally.solverCycles / count;
    row.solverCycleMeanMs = tally.solverCycles > 0 ? tally.solverMs / tally.solverCycles : 0.0;
    return row;
}

double millisecondsSince(Clock::time_point started)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - started).count();
}
} // namespace

std::vector<NmpcBenchmarkRow> runNmpcBenchmark(const NmpcBenchmarkOptions &options,
                                               const std::function<void(const NmpcBenchmarkRow &)> &progress)
{
    const std::vector<Sphere> all = caseStudyOneObstacles();
    const OptionSet auvplanOptions{local::NmpcOptions{}.solve, local::NmpcOptions{}.ipopt};
    const OptionSet defaultOptions = ipoptDefaults();
    std::vector<NmpcBenchmarkRow> rows;
    const auto emit = [&rows, &progress](NmpcBenchmarkRow row)
    {
        rows.push_back(std::move(row));
        if (progress)
            progress(rows.back());
    };
    for (const int count : options.obstacleCounts)
    {
        environment::WorldDescription d;
        d.bounds = {Vec3(-1, -8, 0), Vec3(kNmpcBenchRouteLength + 1.0, 8, 8)}; // A.1's box, stretched
        for (int j = 0; j < std::min<int>(count, static_cast<int>(all.size())); ++j)
            d.obstacles.emplace_back(all[static_cast<std::size_t>(j)]);
        const environment::WorldPtr world = environment::World::create(std::move(d));
        for (const int horizon : options.horizons)
        {
            local::LocalPlannerSettings settings;
            settings.horizon = horizon;
            settings.deterministic = true;               // every solver runs to its own end, no deadline
            local::NmpcPlanner planner(world, settings); // the fast solver (the default): it moves the vehicle
            planner.setReference({kStart, kGoal});
            local::LocalPlannerSettings onIpopt = settings;
            onIpopt.solver = local::NlpBackend::Ipopt;
            local::NmpcPlanner sameOnIpopt(world, onIpopt); // the same options on Ipopt
            sameOnIpopt.setReference({kStart, kGoal});
            local::NmpcOptions onDefaults;
            onDefaults.solve = defaultOptions.solve;
            onDefaults.ipopt = defaultOptions.ipopt;
            local::NmpcPlanner shadow(world, onIpopt, onDefaults);
            shadow.setReference({kStart, kGoal});

            const local::NmpcOptions thesis = local::NmpcOptions::thesis();
            OptionSet seedDefault = defaultOptions;
            seedDefault.ipopt.named.clear(); // the seed always starts cold: Ipopt's defaults as they are
            seedDefault.solve.wallTimeLimitS = 60.0;
            OptionSet seedTuned = auvplanOptions;
            seedTuned.solve.wallTimeLimitS = 60.0;
            local::IpoptSolver seedDefaultSolver(seedDefault.ipopt);
            local::IpoptSolver seedTunedSolver(seedTuned.ipopt);
            local::NloptSolver slsqp;
            // The thesis's formulation is slow at long horizons (SLSQP, being dense, very):
            // those rows time a sample of the cycles, the same cycles for both option sets.
            const int seedEvery = horizon <= 20 ? 1 : (horizon <= 50 ? 2 : 4);
            const int slsqpEvery = horizon <= 20 ? 1 : (horizon <= 50 ? 5 : 10);
            local::SolveOptions slsqpOptions = thesis.solve;
            slsqpOptions.wallTimeLimitS = 5.0;
            slsqpOptions.maxIterations = 1000;

            Tally ours, oursIpopt, oursDefault, seedOnDefault, seedOnOurs, seedAsWritten, sq;
            Vec3 x = kStart + std::clamp(options.startDistance / (kGoal - kStart).norm(), 0.0, 1.0) * (kGoal - kStart);
            double t = 0.0;
            const auto pathOk = [&world, &settings](const local::Path &path)
            { return world->pathIsFree(path, settings.vehicleRadius, 0.0); };
            for (int cycle = 0;
                 (options.maxCycles == 0 || cycle < options.maxCycles) && (x - kGoal).norm() > 0.3 && cycle < 5000;
                 ++cycle)
            {
                local::LocalPlanRequest request;
                request.time = t;
                request.position = x;
                // The fast and the Ipopt planner take turns to go first (the first pays the cold caches).
                auto started = Clock::now();
                const auto runIpopt = [&]()
                {
                    started = Clock::now();
                    const local::LocalPlanResult r = sameOnIpopt.plan(request);
                    oursIpopt.add(millisecondsSince(started), r.iterations, sameOnIpopt.lastCycle().intervals,
                                  !r.isFallback(), r.solves > 0);
                };
                if (cycle % 2 == 1)
                    runIpopt();
                started = Clock::now();
                const local::LocalPlanResult result = planner.plan(request);
                ours.add(millisecondsSince(started), result.iterations, planner.lastCycle().intervals,
                         !result.isFallback(), result.solves > 0, result.solverFallbacks);
                if (cycle % 2 == 0)
                    runIpopt();

                started = Clock::now();
                const local::LocalPlanResult other = shadow.plan(request);
                oursDefault.add(millisecondsSince(started), other.iterations, shadow.lastCycle().intervals,
                                !other.isFallback(), other.solves > 0);

                // The same cycle's problem, the thesis's way, on both option sets.
                const auto &context = planner.lastContext();
                if (context && context->time == t && context->intervals >= 2 && cycle % seedEvery == 0)
                {
                    started = Clock::now();
                    {
                        const local::NmpcProblem problem(planner.buildProblem(*context, thesis));
                        const local::SolveReport report = seedDefaultSolver.solve(problem, seedDefault.solve);
                        const bool ok = report.hasFeasiblePoint() && pathOk(problem.states(report.x.data()));
                        seedOnDefault.add(millisecondsSince(started), report.iterations, problem.intervals(), ok, true);
                    }
                    started = Clock::now();
                    {
                        // auvplan's options, and auvplan's closed-form skip: a feasible straight
                        // line is the optimum, no solve needed.
                        const local::NmpcProblem problem(planner.buildProblem(*context, thesis));
                        const local::Path straight =
                            local::resampleEqually({context->start, context->end}, problem.intervals());
                        const std::vector<double> line = problem.variablesFor(straight);
                        if (problem.maxViolation(line.data()) <= 1e-9)
                            seedOnOurs.add(millisecondsSince(started), 0, problem.intervals(), pathOk(straight), false);
                        else
                        {
                            const local::SolveReport report = seedTunedSolver.solve(problem, seedTuned.solve);
                            const bool ok = report.hasFeasiblePoint() && pathOk(problem.states(report.x.data()));
                            seedOnOurs.add(millisecondsSince(started), report.iterations, problem.intervals(), ok,
                                           true);
                        }
                    }
                    started = Clock::now();
                    {
                        // The thesis's formulation as written (no closed-form skip: every cycle
                        // solves) on auvplan's options.
                        const local::NmpcProblem problem(planner.buildProblem(*context, thesis));
                        const local::SolveReport report = seedTunedSolver.solve(problem, seedTuned.solve);
                        const bool ok = report.hasFeasiblePoint() && pathOk(problem.states(report.x.data()));
                        seedAsWritten.add(millisecondsSince(started), report.iterations, problem.intervals(), ok, true);
                    }
                }
                if (options.withSlsqp && context && context->time == t && context->intervals >= 2 &&
                    cycle % slsqpEvery == 0)
                {
                    started = Clock::now();
                    const local::NmpcProblem same(planner.buildProblem(*context, thesis));
                    const local::SolveReport report = slsqp.solve(same, slsqpOptions);
                    const bool ok =
                        local::isConverged(report.status) && !report.x.empty() && pathOk(same.states(report.x.data()));
                    sq.add(millisecondsSince(started), report.iterations, same.intervals(), ok, true);
                }
                const local::Polyline line(result.path);
                x = line.pointAt(settings.speed * settings.cyclePeriod());
                t += settings.cyclePeriod();
            }
            emit(summarise("auvplan", "auvplan", describeFast(local::NmpcOptions{}), horizon, count, 1, ours, "fast"));
            emit(summarise("auvplan", "auvplan", describe(auvplanOptions), horizon, count, 1, oursIpopt));
            emit(summarise("auvplan", "default", describe(defaultOptions), horizon, count, 1, oursDefault));
            emit(summarise("seed", "auvplan", describe(seedTuned) + "; closed-form skip", horizon, count, seedEvery,
                           seedOnOurs));
            emit(summarise("seed", "default", describe(seedDefault), horizon, count, seedEvery, seedOnDefault));
            emit(summarise("thesis", "auvplan", describe(seedTuned) + "; no closed-form skip (the thesis as written)",
                           horizon, count, seedEvery, seedAsWritten));
            if (options.withSlsqp)
                emit(summarise("slsqp", "default", describeSlsqp(slsqpOptions), horizon, count, slsqpEvery, sq,
                               "slsqp"));
            if (options.withDynamic)
            {
                // The dynamic formulation: the fast solver flies, Ipopt gets the same requests.
                local::LocalPlannerSettings dyn = settings;
                dyn.model = local::PlanningModel::Dynamic;
                dyn.dynamics = dynamics::translationalModel(dynamics::blueRov2Heavy());
                dyn.speed = kDynamicSpeed;
                local::NmpcPlanner flies(world, dyn);
                flies.setReference({kStart, kGoal});
                local::LocalPlannerSettings dynIpopt = dyn;
                dynIpopt.solver = local::NlpBackend::Ipopt;
                local::NmpcPlanner follows(world, dynIpopt);
                follows.setReference({kStart, kGoal});
                Tally fastTally, ipoptTally;
                Vec3 p =
                    kStart + std::clamp(options.startDistance / (kGoal - kStart).norm(), 0.0, 1.0) * (kGoal - kStart);
                Vec3 velocity = Vec3::Zero();
                double time = 0.0;
                for (int cycle = 0;
                     (options.maxCycles == 0 || cycle < options.maxCycles) && (p - kGoal).norm() > 0.3 && cycle < 5000;
                     ++cycle)
                {
                    local::LocalPlanRequest request;
                    request.time = time;
                    request.position = p;
                    request.velocity = velocity;
                    request.current = kDynamicCurrent;
                    if (velocity.norm() > 1e-6)
                        request.heading = velocity.normalized();
                    auto started = Clock::now();
                    const auto runIpopt = [&]()
                    {
                        started = Clock::now();
                        const local::LocalPlanResult r = follows.plan(request);
                        ipoptTally.add(millisecondsSince(started), r.iterations, follows.lastCycle().intervals,
                                       !r.isFallback(), r.solves > 0);
                    };
                    if (cycle % 2 == 1)
                        runIpopt();
                    started = Clock::now();
                    const local::LocalPlanResult result = flies.plan(request);
                    fastTally.add(millisecondsSince(started), result.iterations, flies.lastCycle().intervals,
                                  !result.isFallback(), result.solves > 0, result.solverFallbacks);
                    if (cycle % 2 == 0)
                        runIpopt();
                    const local::Polyline line(result.path);
                    const double speed = result.speed > 0.0 ? result.speed : dyn.speed;
                    const Vec3 next = line.pointAt(speed * dyn.cyclePeriod());
                    velocity = (next - p) / dyn.cyclePeriod();
                    p = next;
                    time += dyn.cyclePeriod();
                }
                emit(summarise("auvplan", "auvplan", describeFast(local::NmpcOptions{}), horizon, count, 1, fastTally,
                               "fast", "dynamic"));
                emit(summarise("auvplan", "auvplan", describe(auvplanOptions), horizon, count, 1, ipoptTally, "ipopt",
                               "dynamic"));
            }
        }
    }
    return rows;
}

std::vector<NmpcScalingRow> runNmpcScaling(const std::vector<int> &intervals, int repeats)
{
    std::vector<NmpcScalingRow> rows;
    local::FastSolver fast;
    local::IpoptSolver ipopt;
    local::SolveOptions options = local::NmpcOptions{}.solve;
    options.wallTimeLimitS = 60.0;
    for (const int n : intervals)
    {
        local::NmpcProblemSpec spec;
        spec.start = Vec3(0, 0, 2);
        spec.end = Vec3(n, 0, 2);
        spec.intervals = n;
        for (int i = 0; i <= n; ++i)
            spec.initialGuess.push_back(spec.start + (spec.end - spec.start) * (static_cast<double>(i) / n));
        for (int k = 0; 4 * k + 2 < n; ++k)
        {
            local::NlpObstacle o;
            o.center = Vec3(4.0 * k + 2.0, k % 2 == 0 ? 0.3 : -0.3, 2.0);
            o.keepOut = 1.3;
            spec.obstacles.push_back(o);
            for (int i = std::max(0, 4 * k - 1); i < std::min(n, 4 * k + 5); ++i)
                for (const double a : {0.0, 0.5})
                    if (i > 0 || a > 0.0)
                        spec.clearanceTerms.push_back({static_cast<int>(spec.obstacles.size()) - 1, i, a});
        }
        spec.minSegmentLength = 0.5;
        spec.maxSegmentLength = 1.5;
        const local::NmpcProblem problem(spec);
        NmpcScalingRow row;
        row.intervals = n;
        row.variables = problem.numVariables();
        row.constraints = problem.numConstraints();
        std::vector<double> fastMs, ipoptMs;
        local::SolveReport a, b;
        for (int r = 0; r < repeats; ++r)
        {
            // They take turns to go first.
            const auto onFast = [&]()
            {
                const auto started = Clock::now();
                a = fast.solve(problem, options);
                fastMs.push_back(millisecondsSince(started));
            };
            if (r % 2 == 0)
                onFast();
            const auto started = Clock::now();
            b = ipopt.solve(problem, options);
            ipoptMs.push_back(millisecondsSince(started));
            if (r % 2 == 1)
                onFast();
        }
        row.fastMs = mission::percentiles(fastMs).p50;
        row.ipoptMs = mission::percentiles(ipoptMs).p50;
        row.fastIterations = a.iterations;
        row.ipoptIterations = b.iterations;
        row.sameObjective = local::isConverged(a.status) && local::isConverged(b.status) &&
                            std::abs(a.objective - b.objective) <= 1e-3 * std::max(1.0, std::abs(b.objective));
        rows.push_back(row);
    }
    return rows;
}

std::string scalingMarkdown(const std::vector<NmpcScalingRow> &rows)
{
    std::string out =
        "| n | variables | constraints | fast: ms (iterations, us per iteration) | growth over the previous "
        "n, per unit of n | Ipopt: ms (iterations) | Ipopt / fast | same objective |\n"
        "|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < rows.size(); ++i)
    {
        const NmpcScalingRow &r = rows[i];
        std::string growth = "-";
        if (i > 0 && rows[i - 1].fastMs > 0.0)
        {
            const double time = r.fastMs / rows[i - 1].fastMs;
            const double size = static_cast<double>(r.intervals) / rows[i - 1].intervals;
            growth = fmt::format("{:.2f}x for {:.1f}x n ({:.2f})", time, size, time / size);
        }
        out +=
            fmt::format("| {} | {} | {} | {:.3f} ({:.0f}, {:.1f}) | {} | {:.3f} ({:.0f}) | {:.1f}x | {} |\n",
                        r.intervals, r.variables, r.constraints, r.fastMs, r.fastIterations,
                        r.fastIterations > 0 ? 1000.0 * r.fastMs / r.fastIterations : 0.0, growth, r.ipoptMs,
                        r.ipoptIterations, r.fastMs > 0.0 ? r.ipoptMs / r.fastMs : 0.0, r.sameObjective ? "yes" : "no");
    }
    return out;
}

std::string toJson(const std::vector<NmpcBenchmarkRow> &rows)
{
    const auto r3 = [](double v) { return std::round(v * 1000.0) / 1000.0; };
    nlohmann::json out = nlohmann::json::array();
    for (const NmpcBenchmarkRow &r : rows)
        out.push_back({{"formulation", r.formulation},
                       {"options", r.options},
                       {"solver", r.solver},
                       {"model", r.model},
                       {"solver_cycle_mean_ms", r3(r.solverCycleMeanMs)},
                       {"fallbacks", r.fallbacks},
                       {"options_detail", r.optionsDetail},
                       {"N", r.horizon},
                       {"obstacles", r.obstacles},
                       {"states", std::round(r.states * 100.0) / 100.0},
                       {"cycles", r.cycles},
                       {"sample_every", r.sampleEvery},
                       {"p50_ms", r3(r.p50Ms)},
                       {"p95_ms", r3(r.p95Ms)},
                       {"mean_ms", r3(r.meanMs)},
                       {"iterations", std::round(r.iterations * 100.0) / 100.0},
                       {"success_rate", r3(r.successRate)},
                       {"solver_share", r3(r.solverShare)}});
    return out.dump(2) + "\n";
}

std::vector<NmpcRatios> ratios(const std::vector<NmpcBenchmarkRow> &rows)
{
    using Key = std::tuple<int, int, std::string, std::string, std::string, std::string>;
    std::map<Key, const NmpcBenchmarkRow *> at;
    for (const NmpcBenchmarkRow &r : rows)
        at[{r.horizon, r.obstacles, r.formulation, r.options, r.solver, r.model}] = &r;
    const auto ratio = [](const NmpcBenchmarkRow *num, const NmpcBenchmarkRow *den, double NmpcBenchmarkRow::*field)
    {
        if (!num || !den || num->cycles == 0 || den->cycles == 0)
            return 0.0;
        const double a = num->*field;
        const double b = den->*field;
        return b > 0.0 ? a / b : 0.0;
    };
    std::vector<NmpcRatios> out;
    for (const NmpcBenchmarkRow &r : rows)
    {
        if (r.formulation != "auvplan" || r.options != "auvplan" || r.solver != "fast" || r.model != "kinematic")
            continue;
        const auto find = [&](const char *formulation, const char *options, const char *solver,
                              const char *model = "kinematic") -> const NmpcBenchmarkRow *
        {
            const auto it = at.find({r.horizon, r.obstacles, formulation, options, solver, model});
            return it == at.end() ? nullptr : it->second;
        };
        const NmpcBenchmarkRow *seedOurs = find("seed", "auvplan", "ipopt");
        const NmpcBenchmarkRow *asWritten = find("thesis", "auvplan", "ipopt");
        const NmpcBenchmarkRow *seedDefault = find("seed", "default", "ipopt");
        const NmpcBenchmarkRow *oursDefault = find("auvplan", "default", "ipopt");
        const NmpcBenchmarkRow *oursIpopt = find("auvplan", "auvplan", "ipopt");
        const NmpcBenchmarkRow *slsqp = find("slsqp", "default", "slsqp");
        const NmpcBenchmarkRow *dynFast = find("auvplan", "auvplan", "fast", "dynamic");
        const NmpcBenchmarkRow *dynIpopt = find("auvplan", "auvplan", "ipopt", "dynamic");
        NmpcRatios q;
        q.horizon = r.horizon;
        q.obstacles = r.obstacles;
        // The formulation's gain alone: both formulations on Ipopt with auvplan's options.
        q.likeForLikeMedian = ratio(seedOurs, oursIpopt, &NmpcBenchmarkRow::p50Ms);
        q.likeForLikeMean = ratio(seedOurs, oursIpopt, &NmpcBenchmarkRow::meanMs);
        q.defaultsMedian = ratio(seedDefault, oursDefault, &NmpcBenchmarkRow::p50Ms);
        q.defaultsMean = ratio(seedDefault, oursDefault, &NmpcBenchmarkRow::meanMs);
        q.mixedMean = ratio(seedDefault, oursIpopt, &NmpcBenchmarkRow::meanMs);
        q.slsqpMedian = ratio(slsqp, &r, &NmpcBenchmarkRow::p50Ms);
        q.slsqpMean = ratio(slsqp, &r, &NmpcBenchmarkRow::meanMs);
        q.asWrittenMedian = ratio(asWritten, &r, &NmpcBenchmarkRow::p50Ms);
        q.asWrittenMean = ratio(asWritten, &r, &NmpcBenchmarkRow::meanMs);
        q.ipoptOverFastMedian = ratio(oursIpopt, &r, &NmpcBenchmarkRow::p50Ms);
        q.ipoptOverFastP95 = ratio(oursIpopt, &r, &NmpcBenchmarkRow::p95Ms);
        q.dynamicIpoptOverFastMedian = ratio(dynIpopt, dynFast, &NmpcBenchmarkRow::p50Ms);
        q.dynamicIpoptOverFastP95 = ratio(dynIpopt, dynFast, &NmpcBenchmarkRow::p95Ms);
        out.push_back(q);
    }
    return out;
}

std::string toMarkdown(const std::vector<NmpcBenchmarkRow> &rows)
{
    const auto x = [](double v) { return v > 0.0 ? fmt::format("{:.1f}x", v) : std::string("-"); };
    std::string out =
        "The formulation's gain first, like-for-like: the thesis's formulation (\"seed\") over auvplan's, both on "
        "Ipopt "
        "with auvplan's options; then the thesis's formulation as written (no closed-form skip, every cycle solved) "
        "on Ipopt with auvplan's options over auvplan on the fast solver (the same tolerances: formulation and solver "
        "together); both formulations on Ipopt's default options; the mixed ratio (seed on Ipopt's defaults over "
        "auvplan on Ipopt with its own options, which mixes tuning into the formulation's gain); NLopt's SLSQP on the "
        "seed formulation over auvplan on the fast solver; and the solver's gain alone (issue 18): Ipopt over the "
        "fast solver on auvplan's formulation and options, the same requests, kinematic and dynamic. Ratios of p50 "
        "(median), mean or p95 per cycle.\n\n"
        "| N | obstacles | formulation (both on Ipopt), median / mean | the thesis as written on Ipopt / auvplan on "
        "the fast solver, median / mean | both on Ipopt defaults, median / mean | mixed, mean | SLSQP (seed) / "
        "auvplan, median / mean | Ipopt "
        "/ fast, median / p95 | dynamic: Ipopt / fast, median / p95 |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const NmpcRatios &q : ratios(rows))
        out += fmt::format("| {} | {} | {} / {} | {} / {} | {} / {} | {} | {} / {} | {} / {} | {} / {} |\n", q.horizon,
                           q.obstacles, x(q.likeForLikeMedian), x(q.likeForLikeMean), x(q.asWrittenMedian),
                           x(q.asWrittenMean), x(q.defaultsMedian), x(q.defaultsMean), x(q.mixedMean), x(q.slsqpMedian),
                           x(q.slsqpMean), x(q.ipoptOverFastMedian), x(q.ipoptOverFastP95),
                           x(q.dynamicIpoptOverFastMedian), x(q.dynamicIpoptOverFastP95));
    out += "\nEvery row: formulation, planning model, solver, solver option set (below), the mean number of states "
           "optimised (n, after path resolution; N is a real horizon when it is about N or more), cycles timed (every "
           "k-th where the row samples), time per cycle, the mean time of the cycles that called a solver, mean solver "
           "iterations, success (converged and the path passes the exact check), the share of cycles that called a "
           "solver, and the fast solver's fallbacks to Ipopt.\n\n"
           "| N | obstacles | formulation | model | solver | options | states | cycles | p50 / p95 / mean ms | solver "
           "cycles, mean ms | iterations | success | solver share | fallbacks |\n"
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::map<std::string, std::string> legend;
    for (const NmpcBenchmarkRow &r : rows)
    {
        out +=
            fmt::format("| {} | {} | {} | {} | {} | {} | {:.1f} | {}{} | {:.2f} / {:.2f} / {:.2f} | {:.2f} | {:.1f} | "
                        "{:.0f} % | {:.0f} % | {} |\n",
                        r.horizon, r.obstacles, r.formulation, r.model, r.solver, r.options, r.states, r.cycles,
                        r.sampleEvery > 1 ? fmt::format(" (1 in {})", r.sampleEvery) : "", r.p50Ms, r.p95Ms, r.meanMs,
                        r.solverCycleMeanMs, r.iterations, 100.0 * r.successRate, 100.0 * r.solverShare, r.fallbacks);
        legend[r.formulation + " / " + r.solver + " / " + r.options] = r.optionsDetail;
    }
    out += "\nOption sets:\n\n";
    for (const auto &[key, detail] : legend)
        out += fmt::format("- **{}**: {}\n", key, detail);
    return out;
}

} // namespace auvplan::bench
