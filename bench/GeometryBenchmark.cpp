#include "bench/GeometryBenchmark.h"

#include "assets/FarmMeshes.h"
#include "assets/MeshImport.h"
#include "assets/OctoMapImport.h"
#include "report/RunOutput.h"
#include "scenario/ScenarioLoader.h"
#include "sim/Mission.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <unistd.h>

namespace auvplan::bench
{
namespace
{
using environment::Vec3;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since)
{
    return std::chrono::duration<double>(Clock::now() - since).count();
}

/// The two worlds' files, written once into a temporary folder.
struct Files
{
    std::filesystem::path dir;
    Files()
    {
        dir = std::filesystem::temp_directory_path() / fmt::format("auvplan-bench-geometry-{}", ::getpid());
        std::filesystem::create_directories(dir);
        std::string error;
        // 250 x 20 quads: 10,000 triangles.
        if (!assets::writeBinaryStl(assets::collarRing(12.0, 0.25, 0.0, 250, 20), (dir / "collar.stl").string(), error))
            throw std::runtime_error(error);
        // The site's seabed, rippled, at 0.25 m over 76 x 76 m from 26 m down: 100,000+ occupied leaves.
        if (!assets::writeOctoMap((dir / "site.bt").string(), {Vec3(-38, -38, 26), Vec3(38, 38, 33)}, 0.25,
                                  [](const Vec3 &p) { return assets::siteOccupied(p, 30.0, 0.5); }, error))
            throw std::runtime_error(error);
    }
    ~Files()
    {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
};

std::string scenarioText(const std::string &world, const Files &files, int horizon)
{
    const std::string planner = fmt::format("planner:\n  horizon: {}\n  step: 1.0\n  rate_hz: 5.0\n  global: "
                                            "{{algorithm: RRTstar, time_limit_s: 1.0, seed: 1, clearance: 0.2}}\n"
                                            "  local: {{safety_margin: 0.05}}\n",
                                            horizon);
    const std::string head =
        "format: auvplan-scenario/1\nname: bench_" + world + "\nvehicle: {radius: 0.5, speed: 1.0}\n" + planner;
    if (world == "mesh")
        // In and out of the ring at 0.6 m depth, too shallow to pass under its pipe (bottom at
        // 0.25 m) in a straight line: every leg needs the global planner, and dives.
        return head + "world:\n  bounds: {min: [-20, -20, 0], max: [20, 20, 10]}\n  meshes:\n    - file: \"" +
               (files.dir / "collar.stl").string() +
               "\"\nvehicles:\n  - name: auv1\n    start: [-18, -3, 0.6]\n    goals: [[0, 0, 0.6], [18, 3, "
               "0.6], [0, 17, 0.6]]\nlimits: {time_s: 600, goal_tolerance: 0.5}\n";
    // Low over the seabed: across the lost pipe, then through where a mooring block stands
    // (the straight lines are blocked: the global planner goes over).
    return head + "world:\n  bounds: {min: [-34, -34, 20], max: [34, 34, 34]}\n  octomap: {file: \"" +
           (files.dir / "site.bt").string() +
           "\"}\nvehicles:\n  - name: auv1\n    start: [-6, 20, 28.3]\n    goals: [[-6, 8, 28.3], [22, 22, 26], "
           "[22, -26, 27.8]]\nlimits: {time_s: 600, goal_tolerance: 0.5}\n";
}

/// The median over @p rounds of the mean time per call of @p f over @p points (us).
template <class F> double timeQueries(const std::vector<Vec3> &points, int rounds, F f)
{
    std::vector<double> perCall;
    double sink = 0.0;
    for (int r = 0; r < rounds; ++r)
    {
        const auto start = Clock::now();
        for (std::size_t i = 0; i + 1 < points.size(); ++i)
            sink += f(points[i], points[i + 1]);
        perCall.push_back(seconds(start) * 1e6 / static_cast<double>(points.size() - 1));
    }
    if (sink == 42.0)
        fmt::print(stderr, " ");
    return mission::percentiles(perCall).p50;
}
} // namespace

std::vector<GeometryRow> runGeometryBenchmark(const std::vector<std::uint64_t> &seeds, int horizon, bool quick,
                                              std::vector<GeometryTimingRow> &timing)
{
    const Files files;
    std::vector<GeometryRow> rows;
    for (const std::string world : {"mesh", "octomap"})
    {
        const std::string text = scenarioText(world, files, horizon);
        const auto loadStart = Clock::now();
        const mission::LoadResult loaded = mission::loadScenarioText(text, "bench_" + world + ".yaml");
        const double loadS = seconds(loadStart);
        if (!loaded.ok())
            throw std::runtime_error("bench geometry: " + loaded.errorText());
        const mission::Scenario &scenario = *loaded.scenario;
        const environment::World &w = *scenario.world;
        std::string size;
        if (world == "mesh")
            size = fmt::format("{} triangles", w.meshes().front().shape->triangleCount());
        else
            size = fmt::format("{} leaves ({} cells of {} m) in {} boxes", w.description().octomap->occupiedCells,
                               w.description().octomap->cellsAtResolution, w.description().octomap->resolution,
                               w.mapBoxes().size());
        for (const std::uint64_t seed : seeds)
        {
            mission::MissionOptions options;
            options.seed = seed;
            const auto start = Clock::now();
            const mission::MissionResult result = mission::runMission(scenario, options);
            const double wall = seconds(start);
            GeometryRow row;
            row.world = world;
            row.size = size;
            row.seed = seed;
            row.horizon = horizon;
            row.loadS = loadS;
            row.nlpBoxes = w.coverBoxes().size();
            row.success = result.success;
            row.globalLimitS = scenario.planner.global.timeLimitS;
            const mission::VehicleOutcome &v = result.vehicles.front();
            row.legs = static_cast<int>(v.goals.size());
            for (const auto &leg : v.globalPlans)
            {
                row.legsPlanned += leg.result.usable();
                row.globalMaxS = std::max(row.globalMaxS, leg.result.planningTimeS);
            }
            row.collided = v.collided;
            row.minClearance = v.minClearance;
            row.cycles = v.cycles;
            const mission::Percentiles cycle = mission::percentiles(v.planningMs);
            row.p50Ms = cycle.p50;
            row.p95Ms = cycle.p95;
            row.maxMs = cycle.max;
            row.realTimeFactor = wall > 0.0 ? result.simulatedTime / wall : 0.0;
            rows.push_back(row);
        }
        // Query costs near the geometry: points within 3 m of the pipe / 3 m above the seabed.
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::vector<Vec3> points;
        for (int i = 0; i < (quick ? 200 : 2000); ++i)
        {
            if (world == "mesh")
            {
                const double a = 6.283185307 * u(rng), r = 12.0 + 6.0 * (u(rng) - 0.5);
                points.emplace_back(r * std::cos(a), r * std::sin(a), 3.0 * u(rng));
            }
            else
                points.emplace_back(-30 + 60 * u(rng), -30 + 60 * u(rng), 25.0 + 3.0 * u(rng));
        }
        const int rounds = quick ? 3 : 15;
        timing.push_back(
            {world + ": clearance of a point (World::clearance, static)",
             timeQueries(points, rounds, [&](const Vec3 &p, const Vec3 &) { return w.clearance(p, 0.5).clearance; })});
        timing.push_back({world + ": motion check of a segment (World::segmentIsFree, up to 4 m)",
                          timeQueries(points, rounds,
                                      [&](const Vec3 &a, const Vec3 &b)
                                      {
                                          const Vec3 end = a + (b - a).normalized() * std::min(4.0, (b - a).norm());
                                          return w.segmentIsFree(a, end, 0.5) ? 1.0 : 0.0;
                                      })});
    }
    return rows;
}

std::string toMarkdown(const std::vector<GeometryRow> &rows, const std::vector<GeometryTimingRow> &timing)
{
    std::string out = "| world | size | seed | N | load (s) | legs planned | slowest leg (s) / limit | success | "
                      "collided | min clearance (m) | cycles | NMPC p50 (ms) | p95 (ms) | max (ms) | NMPC boxes | "
                      "real time |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const GeometryRow &r : rows)
        out += fmt::format("| {} | {} | {} | {} | {:.2f} | {}/{} | {:.2f} / {:.1f} | {} | {} | {:.3f} | {} | {:.2f} | "
                           "{:.2f} | {:.1f} | {} | {:.0f}x |\n",
                           r.world, r.size, r.seed, r.horizon, r.loadS, r.legsPlanned, r.legs, r.globalMaxS,
                           r.globalLimitS, r.success ? "yes" : "no", r.collided ? "yes" : "no", r.minClearance,
                           r.cycles, r.p50Ms, r.p95Ms, r.maxMs, r.nlpBoxes, r.realTimeFactor);
    out += "\n| query | us per call (median) |\n|---|---|\n";
    for (const GeometryTimingRow &t : timing)
        out += fmt::format("| {} | {:.2f} |\n", t.what, t.microseconds);
    return out;
}

} // namespace auvplan::bench
