#include "bench/SuiteBenchmarks.h"

#include "campaign/ScenarioGenerator.h"
#include "local/NmpcPlanner.h"
#include "report/RunOutput.h"
#include "scenario/ScenarioLoader.h"
#include "sim/Mission.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

namespace auvplan::bench
{
namespace
{
using environment::Vec3;

const Vec3 kRouteStart(-20.0, 0.0, 10.0);
const Vec3 kRouteGoal(9.0, 0.0, 15.0);

/// The world of the scaling benchmark with @p total obstacles (see runScalingBenchmark).
environment::WorldDescription scalingWorld(int total, std::uint64_t seed)
{
    environment::WorldDescription d;
    d.bounds = {Vec3(-160, -160, 0), Vec3(160, 160, 50)};
    d.cage = environment::Cage{Eigen::Vector2d(0, 0), 150.0, 50.0, 1.0, {}};
    // The core: case study A.1's spheres moved onto the route, two movers crossing it.
    const Vec3 shift = kRouteStart - Vec3(0, 0, 1);
    const std::vector<environment::Sphere> core{
        {Vec3(18, -1, 4.5), 2.0}, {Vec3(10, 0, 1.8), 1.5}, {Vec3(6, 1, 3), 1.0},
        {Vec3(5, 4, 4), 2.0},     {Vec3(5, -4, 4), 2.0},   {Vec3(25, 4, 4), 2.0},
        {Vec3(25, -4, 4), 2.0},   {Vec3(15, 4, 2), 1.0},   {Vec3(15, -4, 2), 1.0}};
    int remaining = total;
    for (std::size_t i = 0; i < core.size() && remaining > 1; ++i, --remaining)
        d.obstacles.emplace_back(environment::Sphere{core[i].center + shift, core[i].radius});
    const std::vector<std::pair<Vec3, Vec3>> crossing{{Vec3(-10, -14, 11), Vec3(0, 0.7, 0)},
                                                      {Vec3(2, 16, 13), Vec3(0, -0.8, 0)}};
    for (std::size_t i = 0; i < crossing.size() && remaining > 0; ++i, --remaining)
    {
        environment::ConstantVelocityMotion motion;
        motion.start = crossing[i].first;
        motion.velocity = crossing[i].second;
        d.movingObstacles.push_back({1.0, environment::MotionModel(motion)});
    }
    // The rest, far from the route (>= 12 m), half static, half moving.
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto farPoint = [&]()
    {
        for (;;)
        {
            const double r = 140.0 * std::sqrt(unit(rng));
            const double a = angle(rng);
            const Vec3 p(r * std::cos(a), r * std::sin(a), 3.0 + 44.0 * unit(rng));
            if (environment::distancePointSegment(p, kRouteStart, kRouteGoal) >= 16.0)
                return p;
        }
    };
    for (int k = 0; k < remaining; ++k)
    {
        const Vec3 p = farPoint();
        if (k % 2 == 0)
        {
            if (k % 4 == 0)
                d.obstacles.emplace_back(environment::Sphere{p, 0.5 + 1.5 * unit(rng)});
            else
            {
                const Vec3 size(0.5 + 2.0 * unit(rng), 0.5 + 2.0 * unit(rng), 0.5 + 2.0 * unit(rng));
                d.obstacles.emplace_back(environment::Box{p - 0.5 * size, p + 0.5 * size});
            }
        }
        else
        {
            // Bounded motions that stay at least 12 m from the route.
            environment::SinusoidMotion motion;
            motion.center = p;
            motion.amplitude = Vec3(3.0 * unit(rng), 3.0 * unit(rng), 0.5 * unit(rng));
            motion.omega = 0.1 + 0.3 * unit(rng);
            motion.phase = angle(rng);
            const double radius = 0.5 + unit(rng);
            d.movingObstacles.push_back({radius, environment::MotionModel(motion)});
        }
    }
    return d;
}
} // namespace

std::vector<ScalingRow> runScalingBenchmark(const std::vector<int> &sizes, int maxCycles)
{
    std::vector<ScalingRow> rows;
    for (const int size : sizes)
    {
        const environment::WorldPtr world = environment::World::create(scalingWorld(size, 2026));
        local::LocalPlannerSettings settings;
        settings.deterministic = true;
        local::NmpcPlanner planner(world, settings);
        planner.setReference({kRouteStart, kRouteGoal});
        ScalingRow row;
        row.obstacles = size;
        row.minClearance = std::numeric_limits<double>::infinity();
        std::vector<double> ms;
        double inNlp = 0.0, constraints = 0.0;
        Vec3 x = kRouteStart;
        double t = 0.0;
        std::vector<int> near;
        for (int cycle = 0; (maxCycles == 0 || cycle < maxCycles) && cycle < 1000; ++cycle)
        {
            if ((x - kRouteGoal).norm() < 0.5)
            {
                row.reached = true;
                break;
            }
            // Perception: the moving obstacles within 40 m (the broad phase finds them).
            local::LocalPlanRequest request;
            request.time = t;
            request.position = x;
            world->movingObstaclesNear(environment::Aabb{x, x}.inflated(40.0), t, t, near);
            for (const int j : near)
            {
                const auto &o = world->movingObstacles()[static_cast<std::size_t>(j)];
                local::MovingObstacleEstimate e;
                e.id = j;
                e.radius = o.radius;
                e.position = o.motion.position(t);
                e.velocity = o.motion.velocity(t);
                e.observedAt = t;
                request.movingObstacles.push_back(e);
            }
            const local::LocalPlanResult r = planner.plan(request);
            ms.push_back(1000.0 * r.planningTimeS);
            inNlp += planner.lastCycle().obstaclesConsidered;
            constraints += planner.lastCycle().constraints;
            const local::Polyline line(r.path);
            for (int k = 1; k <= 4; ++k)
            {
                const Vec3 p = line.pointAt(settings.speed * settings.cyclePeriod() * k / 4.0);
                const double tau = t + settings.cyclePeriod() * k / 4.0;
                row.minClearance = std::min(
                    row.minClearance,
                    world->clearance(p, settings.vehicleRadius, tau, environment::kScopeNet | environment::kScopeStatic)
                        .clearance);
                world->movingObstaclesNear(environment::Aabb{p, p}.inflated(5.0), tau, tau, near);
                for (const int j : near)
                {
                    const auto &o = world->movingObstacles()[static_cast<std::size_t>(j)];
                    row.minClearance = std::min(row.minClearance, (p - o.motion.position(tau)).norm() - o.radius -
                                                                      settings.vehicleRadius);
                }
            }
            x = line.pointAt(settings.speed * settings.cyclePeriod());
            t += settings.cyclePeriod();
        }
        row.cycles = static_cast<int>(ms.size());
        const mission::Percentiles p = mission::percentiles(ms);
        row.p50Ms = p.p50;
        row.p95Ms = p.p95;
        row.meanObstaclesInNlp = ms.empty() ? 0.0 : inNlp / static_cast<double>(ms.size());
        row.meanConstraints = ms.empty() ? 0.0 : constraints / static_cast<double>(ms.size());
        rows.push_back(row);
    }
    return rows;
}

std::string toMarkdown(const std::vector<ScalingRow> &rows)
{
    std::string out =
        "| obstacles in the world | cycles | p50 ms | p95 ms | obstacles in the NLP (mean) | constraint rows (mean) | "
        "goal reached | min clearance m |\n|---|---|---|---|---|---|---|---|\n";
    for (const ScalingRow &r : rows)
        out += fmt::format("| {} | {} | {:.2f} | {:.2f} | {:.1f} | {:.0f} | {} | {:.3f} |\n", r.obstacles, r.cycles,
                           r.p50Ms, r.p95Ms, r.meanObstaclesInNlp, r.meanConstraints, r.reached ? "yes" : "no",
                           r.minClearance);
    return out;
}

namespace
{
/// The scenario files that load, then @p randomCount generated scenarios (seeds from @p randomSeed).
std::vector<mission::Scenario> loadScenarios(const std::vector<std::string> &files, int randomCount,
                                             std::uint64_t randomSeed, const mission::GeneratorOptions &generator)
{
    std::vector<mission::Scenario> scenarios;
    for (const std::string &file : files)
    {
        const mission::LoadResult loaded = mission::loadScenarioFile(file);
        if (loaded.ok())
            scenarios.push_back(*loaded.scenario);
    }
    for (int i = 0; i < randomCount; ++i)
        scenarios.push_back(
            mission::generateScenario(mission::campaignScenarioSeed(randomSeed, static_cast<std::size_t>(i)), generator)
                .scenario);
    return scenarios;
}
} // namespace

std::vector<LocalPlannerRow> runLocalPlannerBenchmark(const std::vector<std::string> &planners,
                                                      const std::vector<std::string> &scenarioFiles, int randomCount,
                                                      std::uint64_t randomSeed,
                                                      const std::function<void(const LocalPlannerRow &)> &progress)
{
    const std::vector<mission::Scenario> scenarios = loadScenarios(scenarioFiles, randomCount, randomSeed, {});
    std::vector<LocalPlannerRow> rows;
    for (const mission::Scenario &scenario : scenarios)
    {
        for (const std::string &planner : planners)
        {
            mission::MissionOptions options;
            options.localPlanner = planner;
            options.deterministic = true;
            const mission::MissionResult result = mission::runMission(scenario, options);
            LocalPlannerRow row;
            row.planner = planner;
            row.scenario = scenario.name;
            row.success = result.success;
            row.failure = result.failure;
            row.minClearance = std::numeric_limits<double>::infinity();
            row.poisTotal = static_cast<int>(scenario.world->pointsOfInterest().size());
            std::vector<double> ms;
            std::set<int> observed;
            for (const auto &v : result.vehicles)
            {
                row.goalsReached += static_cast<int>(v.goalsReached);
                row.goalsTotal += static_cast<int>(v.goals.size());
                row.collided = row.collided || v.collided;
                row.pathLength += v.pathLength;
                row.minClearance = std::min(row.minClearance, v.minClearance);
                ms.insert(ms.end(), v.planningMs.begin(), v.planningMs.end());
                observed.insert(v.poisObserved.begin(), v.poisObserved.end());
            }
            row.poisObserved = static_cast<int>(observed.size());
            const mission::Percentiles p = mission::percentiles(ms);
            row.p50Ms = p.p50;
            row.p95Ms = p.p95;
            if (progress)
                progress(row);
            rows.push_back(row);
        }
    }
    return rows;
}

std::vector<PlanningModelRow> runPlanningModelBenchmark(const std::vector<std::string> &models,
                                                        const std::vector<std::string> &scenarioFiles, int randomCount,
                                                        std::uint64_t randomSeed, double maxCurrent, int horizon,
                                                        const std::function<void(const PlanningModelRow &)> &progress)
{
    mission::GeneratorOptions sea;
    sea.sea.enabled = true;
    sea.sea.maxCurrent = maxCurrent;
    std::vector<PlanningModelRow> rows;
    for (mission::Scenario scenario : loadScenarios(scenarioFiles, randomCount, randomSeed, sea))
    {
        if (std::any_of(scenario.vehicles.begin(), scenario.vehicles.end(),
                        [](const mission::VehicleSpec &v) { return v.model.kinematic(); }))
            continue;
        if (horizon > 0)
            scenario.planner.horizon = horizon;
        for (const std::string &model : models)
        {
            mission::Scenario flown = scenario;
            flown.planner.local.model =
                model == "dynamic" ? local::PlanningModel::Dynamic : local::PlanningModel::Kinematic;
            if (model == "kinematic+margin")
            {
                // The dynamic model's tracking margin, without its dynamics (like-for-like).
                const double margin = local::NmpcOptions{}.trackingMargin;
                flown.planner.local.safetyMargin += margin;
                flown.planner.local.movingObstacleMargin = flown.planner.local.movingObstacleMargin.value_or(
                                                               local::LocalPlannerSettings{}.movingObstacleMargin) +
                                                           margin;
            }
            mission::MissionOptions options;
            options.deterministic = true;
            const auto started = std::chrono::steady_clock::now();
            const mission::MissionResult result = mission::runMission(flown, options);
            const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            PlanningModelRow row;
            row.scenario = scenario.name;
            row.model = model;
            row.horizon = flown.planner.horizon;
            row.success = result.success;
            row.failure = result.failure;
            row.minClearance = std::numeric_limits<double>::infinity();
            std::vector<double> ms;
            for (const auto &v : result.vehicles)
            {
                row.goalsReached += static_cast<int>(v.goalsReached);
                row.goalsTotal += static_cast<int>(v.goals.size());
                row.collided = row.collided || v.collided;
                row.minClearance = std::min(row.minClearance, v.minClearance);
                row.trackingRms = std::max(row.trackingRms, v.trackingErrorRms);
                row.trackingMax = std::max(row.trackingMax, v.trackingErrorMax);
                row.missionTimeS = std::max(row.missionTimeS, v.duration);
                row.energyJ += v.energyJ.value_or(0.0);
                ms.insert(ms.end(), v.planningMs.begin(), v.planningMs.end());
            }
            const mission::Percentiles p = mission::percentiles(ms);
            row.p50Ms = p.p50;
            row.p95Ms = p.p95;
            row.realTimeFactor = wall > 0.0 ? result.simulatedTime / wall : 0.0;
            if (progress)
                progress(row);
            rows.push_back(row);
        }
    }
    return rows;
}

std::vector<DisturbanceRow> runDisturbanceBenchmark(const std::vector<double> &weights,
                                                    const std::vector<double> &routeWeights,
                                                    const std::vector<std::string> &scenarioFiles, int randomCount,
                                                    std::uint64_t randomSeed,
                                                    const std::function<void(const DisturbanceRow &)> &progress)
{
    if (!routeWeights.empty() && routeWeights.size() != weights.size())
        throw std::invalid_argument(fmt::format("{} route weights for {} disturbance weights: give one each, or none",
                                                routeWeights.size(), weights.size()));
    mission::GeneratorOptions generator;
    generator.sea.enabled = true;
    generator.fish = true;
    std::vector<DisturbanceRow> rows;
    for (mission::Scenario scenario : loadScenarios(scenarioFiles, randomCount, randomSeed, generator))
    {
        if (!scenario.world->cage())
            continue;
        if (!scenario.fish)
            scenario.fish = fish::SchoolSpec{};
        for (std::size_t k = 0; k < weights.size(); ++k)
        {
            const double weight = weights[k], routeWeight = routeWeights.empty() ? 0.0 : routeWeights[k];
            mission::Scenario flown = scenario;
            flown.planner.local.disturbanceWeight = weight;
            flown.planner.global.disturbanceWeight = routeWeight;
            mission::MissionOptions options;
            options.deterministic = true;
            const mission::MissionResult result = mission::runMission(flown, options);
            DisturbanceRow row;
            row.scenario = scenario.name;
            row.weight = weight;
            row.routeWeight = routeWeight;
            row.success = result.success;
            row.failure = result.failure;
            if (result.fish)
            {
                row.contacts = result.fish->contacts;
                row.disturbance = result.fish->disturbance;
            }
            std::vector<double> ms;
            for (const auto &v : result.vehicles)
            {
                row.goalsReached += static_cast<int>(v.goalsReached);
                row.goalsTotal += static_cast<int>(v.goals.size());
                row.collided = row.collided || v.collided;
                row.missionTimeS = std::max(row.missionTimeS, v.duration);
                ms.insert(ms.end(), v.planningMs.begin(), v.planningMs.end());
            }
            row.p95Ms = mission::percentiles(ms).p95;
            if (progress)
                progress(row);
            rows.push_back(row);
        }
    }
    return rows;
}

std::string toMarkdown(const std::vector<DisturbanceRow> &rows)
{
    std::string out = "| scenario | weight (NMPC / route) | success | goals | collided | fish contacts | disturbance "
                      "fish-s | mission s | "
                      "cycle p95 ms | why it failed |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const DisturbanceRow &r : rows)
        out += fmt::format("| {} | {:g} / {:g} | {} | {}/{} | {} | {} | {:.1f} | {:.1f} | {:.2f} | {} |\n", r.scenario,
                           r.weight, r.routeWeight, r.success ? "yes" : "no", r.goalsReached, r.goalsTotal,
                           r.collided ? "YES" : "no", r.contacts, r.disturbance, r.missionTimeS, r.p95Ms, r.failure);
    std::vector<std::pair<double, double>> weights;
    for (const auto &r : rows)
        if (std::find(weights.begin(), weights.end(), std::pair{r.weight, r.routeWeight}) == weights.end())
            weights.emplace_back(r.weight, r.routeWeight);
    out += "\n| weight (NMPC / route) | missions succeeded | goals reached | collisions | fish contacts | disturbance "
           "fish-s (total) | vs the first weight | mission s (total) | vs the first weight |\n"
           "|---|---|---|---|---|---|---|---|---|\n";
    double baseDisturbance = 0.0, baseTime = 0.0;
    for (std::size_t k = 0; k < weights.size(); ++k)
    {
        int runs = 0, ok = 0, goals = 0, total = 0, collisions = 0, contacts = 0;
        double disturbance = 0.0, time = 0.0;
        for (const auto &r : rows)
            if (std::pair{r.weight, r.routeWeight} == weights[k])
            {
                ++runs;
                ok += r.success;
                goals += r.goalsReached;
                total += r.goalsTotal;
                collisions += r.collided;
                contacts += r.contacts;
                disturbance += r.disturbance;
                time += r.missionTimeS;
            }
        if (k == 0)
        {
            baseDisturbance = disturbance;
            baseTime = time;
        }
        const auto change = [](double value, double base)
        { return base > 0.0 ? fmt::format("{:+.1f} %", 100.0 * (value / base - 1.0)) : std::string("-"); };
        out += fmt::format("| {:g} / {:g} | {}/{} | {}/{} | {} | {} | {:.1f} | {} | {:.1f} | {} |\n", weights[k].first,
                           weights[k].second, ok, runs, goals, total, collisions, contacts, disturbance,
                           change(disturbance, baseDisturbance), time, change(time, baseTime));
    }
    return out;
}

std::string toMarkdown(const std::vector<PlanningModelRow> &rows)
{
    std::string out = "| scenario | N | model | success | goals | collided | min clearance m | tracking rms / max m | "
                      "mission s | energy kJ | cycle p50 / p95 ms | real time | why it failed |\n"
                      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const PlanningModelRow &r : rows)
        out += fmt::format("| {} | {} | {} | {} | {}/{} | {} | {:.3f} | {:.3f} / {:.3f} | {:.1f} | {:.1f} | {:.2f} / "
                           "{:.2f} | {:.0f}x | {} |\n",
                           r.scenario, r.horizon, r.model, r.success ? "yes" : "no", r.goalsReached, r.goalsTotal,
                           r.collided ? "YES" : "no", r.minClearance, r.trackingRms, r.trackingMax, r.missionTimeS,
                           r.energyJ / 1000.0, r.p50Ms, r.p95Ms, r.realTimeFactor, r.failure);
    std::vector<std::string> models;
    for (const auto &r : rows)
        if (std::find(models.begin(), models.end(), r.model) == models.end())
            models.push_back(r.model);
    out += "\n| model | missions succeeded | goals reached | collisions | smallest clearance m | tracking rms, largest "
           "m | mission s (total) | energy kJ (total) | cycle p95 ms, largest | real time, smallest |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto &m : models)
    {
        int runs = 0, ok = 0, goals = 0, total = 0, collisions = 0;
        double clearance = std::numeric_limits<double>::infinity(), rms = 0.0, time = 0.0, energy = 0.0, p95 = 0.0,
               realTime = std::numeric_limits<double>::infinity();
        for (const auto &r : rows)
            if (r.model == m)
            {
                ++runs;
                ok += r.success ? 1 : 0;
                goals += r.goalsReached;
                total += r.goalsTotal;
                collisions += r.collided ? 1 : 0;
                clearance = std::min(clearance, r.minClearance);
                rms = std::max(rms, r.trackingRms);
                time += r.missionTimeS;
                energy += r.energyJ;
                p95 = std::max(p95, r.p95Ms);
                realTime = std::min(realTime, r.realTimeFactor);
            }
        out += fmt::format("| {} | {}/{} | {}/{} | {} | {:.3f} | {:.3f} | {:.0f} | {:.0f} | {:.2f} | {:.0f}x |\n", m,
                           ok, runs, goals, total, collisions, clearance, rms, time, energy / 1000.0, p95, realTime);
    }
    return out;
}

std::string toMarkdown(const std::vector<LocalPlannerRow> &rows)
{
    std::string out =
        "| scenario | local planner | success | goals | collided | path m | min clearance m | points of interest "
        "observed | planning p50 / p95 ms | why it failed |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const LocalPlannerRow &r : rows)
        out +=
            fmt::format("| {} | {} | {} | {}/{} | {} | {:.1f} | {:.3f} | {}/{} | {:.2f} / {:.2f} | {} |\n", r.scenario,
                        r.planner, r.success ? "yes" : "no", r.goalsReached, r.goalsTotal, r.collided ? "YES" : "no",
                        r.pathLength, r.minClearance, r.poisObserved, r.poisTotal, r.p50Ms, r.p95Ms, r.failure);
    // Per planner: success rate over the scenarios.
    std::vector<std::string> planners;
    for (const auto &r : rows)
        if (std::find(planners.begin(), planners.end(), r.planner) == planners.end())
            planners.push_back(r.planner);
    out += "\n| local planner | missions succeeded | goals reached | collisions | points of interest observed | "
           "path m (total) |\n|---|---|---|---|---|---|\n";
    for (const auto &p : planners)
    {
        int runs = 0, ok = 0, goals = 0, total = 0, collisions = 0, pois = 0, poisTotal = 0;
        double length = 0.0;
        for (const auto &r : rows)
            if (r.planner == p)
            {
                ++runs;
                ok += r.success ? 1 : 0;
                goals += r.goalsReached;
                total += r.goalsTotal;
                collisions += r.collided ? 1 : 0;
                pois += r.poisObserved;
                poisTotal += r.poisTotal;
                length += r.pathLength;
            }
        out += fmt::format("| {} | {}/{} | {}/{} | {} | {}/{} | {:.0f} |\n", p, ok, runs, goals, total, collisions,
                           pois, poisTotal, length);
    }
    return out;
}

std::vector<MissionRow> runMissionBenchmark(const std::string &auvplanBinary,
                                            const std::vector<std::string> &scenarioFiles, int repetitions,
                                            const std::function<void(const MissionRow &)> &progress)
{
    std::vector<MissionRow> rows;
    const auto outRoot =
        std::filesystem::temp_directory_path() / ("auvplan-bench-missions-" + std::to_string(getpid()));
    for (const std::string &file : scenarioFiles)
    {
        MissionRow row;
        std::vector<double> walls, simulated;
        for (int rep = 0; rep < repetitions; ++rep)
        {
            const std::string out = (outRoot / std::filesystem::path(file).stem()).string();
            std::vector<std::string> args{auvplanBinary, "run", file, "--quiet", "--out", out};
            std::vector<char *> argv;
            for (auto &a : args)
                argv.push_back(a.data());
            argv.push_back(nullptr);
            const auto started = std::chrono::steady_clock::now();
            pid_t pid = 0;
            if (posix_spawn(&pid, auvplanBinary.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
                break;
            int status = 0;
            rusage usage{};
            wait4(pid, &status, 0, &usage);
            walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
            row.peakRssMb = std::max(row.peakRssMb, static_cast<double>(usage.ru_maxrss) / 1024.0); // KiB on Linux
            std::ifstream in(std::filesystem::path(out) / "summary.json");
            if (!in)
                continue;
            const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
            if (summary.is_discarded())
                continue;
            row.scenario = summary.value("scenario", file);
            row.successes += summary.value("success", false) ? 1 : 0;
            simulated.push_back(summary.value("simulated_time_s", 0.0));
            row.localP50Ms = summary["planning_ms"].value("p50", 0.0);
            row.localP95Ms = summary["planning_ms"].value("p95", 0.0);
            row.globalPlanningS = 0.0;
            for (const auto &v : summary["vehicles"])
                row.globalPlanningS += v.value("global_planning_s", 0.0);
        }
        row.repetitions = static_cast<int>(walls.size());
        row.success = row.repetitions > 0 && row.successes == row.repetitions;
        row.simulatedS = simulated.empty() ? 0.0 : mission::percentiles(simulated).p50;
        row.wallS = mission::percentiles(walls).p50;
        row.realTimeFactor = row.wallS > 0 ? row.simulatedS / row.wallS : 0.0;
        if (progress)
            progress(row);
        rows.push_back(row);
    }
    std::error_code ec;
    std::filesystem::remove_all(outRoot, ec);
    return rows;
}

std::string toMarkdown(const std::vector<MissionRow> &rows)
{
    std::string out = "| scenario | success | simulated s (median) | wall s (median) | real-time factor | peak RSS MB "
                      "| global planning s | "
                      "local planning p50 / p95 ms (last run) |\n|---|---|---|---|---|---|---|---|\n";
    for (const MissionRow &r : rows)
        out += fmt::format(
            "| {} | {} | {:.1f} | {:.2f} | {:.0f}x | {:.1f} | {:.2f} | {:.2f} / {:.2f} |\n", r.scenario,
            r.success ? "yes" : (r.successes == 0 ? "no" : fmt::format("{} of {}", r.successes, r.repetitions)),
            r.simulatedS, r.wallS, r.realTimeFactor, r.peakRssMb, r.globalPlanningS, r.localP50Ms, r.localP95Ms);
    return out;
}

} // namespace auvplan::bench
