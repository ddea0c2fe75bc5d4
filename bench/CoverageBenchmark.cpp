#include "bench/CoverageBenchmark.h"

#include "scenario/ScenarioLoader.h"
#include "sim/Mission.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace auvplan::bench
{
std::vector<CoverageRow> runCoverageBenchmark(const std::string &scenarioFile, const std::vector<std::string> &patterns,
                                              const std::vector<int> &vehicleCounts)
{
    const mission::LoadResult loaded = mission::loadScenarioFile(scenarioFile);
    if (!loaded.ok())
        throw std::runtime_error(loaded.errorText());
    const mission::Scenario &base = *loaded.scenario;
    if (base.planner.inspection != mission::Inspection::Coverage || !base.world->cage())
        throw std::runtime_error(scenarioFile + ": not a coverage scenario (planner.inspection: coverage)");
    const environment::Cage &cage = *base.world->cage();
    const mission::VehicleSpec &first = base.vehicles.front();
    const double rho = std::hypot(first.start.x() - cage.center.x(), first.start.y() - cage.center.y());
    const double azimuth0 = std::atan2(first.start.y() - cage.center.y(), first.start.x() - cage.center.x());
    std::vector<CoverageRow> rows;
    for (const std::string &pattern : patterns)
        for (const int n : vehicleCounts)
        {
            mission::Scenario s = base;
            s.planner.coverage.pattern =
                pattern == "circles" ? coverage::Pattern::Circles : coverage::Pattern::Lawnmower;
            s.vehicles.clear();
            for (int k = 0; k < n; ++k)
            {
                mission::VehicleSpec v = first;
                v.name = fmt::format("auv{}", k + 1);
                const double a = azimuth0 + 2.0 * M_PI * k / n;
                v.start = environment::Vec3(cage.center.x() + rho * std::cos(a), cage.center.y() + rho * std::sin(a),
                                            first.start.z());
                v.goals = {v.start};
                v.waypoints.clear();
                v.hasWaypoints = false;
                s.vehicles.push_back(v);
            }
            mission::MissionOptions options;
            options.deterministic = true;
            const auto started = std::chrono::steady_clock::now();
            const mission::MissionResult r = mission::runMission(s, options);
            CoverageRow row;
            row.pattern = pattern;
            row.vehicles = n;
            row.wallS = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            row.success = r.success;
            row.failure = r.failure;
            row.minClearance = std::numeric_limits<double>::infinity();
            for (const mission::VehicleOutcome &v : r.vehicles)
            {
                row.collided = row.collided || v.collided;
                row.minClearance = std::min(row.minClearance, v.minClearance);
            }
            if (r.coverage && r.coverage->map)
            {
                const coverage::CoverageMap &map = *r.coverage->map;
                row.fraction = map.fraction();
                row.timeS = r.coverage->timeS;
                row.targetTimeS = map.targetTime().value_or(-1.0);
                row.standoffRms = r.coverage->standoffErrorRms;
                row.standoffMax = r.coverage->standoffErrorMax;
                for (int k = 0; k < map.grid().size(); ++k)
                    switch (map.gap(k))
                    {
                    case coverage::Gap::OutOfReach:
                        ++row.outOfReach;
                        break;
                    case coverage::Gap::NotViewed:
                        ++row.notViewed;
                        break;
                    case coverage::Gap::Obstacle:
                    case coverage::Gap::Fish:
                        ++row.occluded;
                        break;
                    case coverage::Gap::None:
                        break;
                    }
            }
            rows.push_back(row);
        }
    return rows;
}

std::string toMarkdown(const std::string &scenario, const std::vector<CoverageRow> &rows)
{
    std::string out =
        fmt::format("Coverage of {} (--deterministic; only the pattern and the vehicles change)\n\n", scenario);
    out += "| pattern | vehicles | covered | sweep time (s) | target reached (s) | standoff error rms / max (m) | "
           "out of reach | not viewed | occluded | collision | min clearance (m) | wall (s) |\n";
    out += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const CoverageRow &r : rows)
        out += fmt::format(
            "| {} | {} | {:.1f} % | {:.0f} | {} | {:.3f} / {:.3f} | {} | {} | {} | {} | {:.3f} | {:.0f} |\n", r.pattern,
            r.vehicles, 100.0 * r.fraction, r.timeS,
            r.targetTimeS >= 0.0 ? fmt::format("{:.0f}", r.targetTimeS) : std::string("never"), r.standoffRms,
            r.standoffMax, r.outOfReach, r.notViewed, r.occluded, r.collided ? "yes" : "no", r.minClearance, r.wallS);
    return out;
}

} // namespace auvplan::bench
