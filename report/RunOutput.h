#pragma once
/**
 * @file RunOutput.h
 * @brief The files a run writes (docs/scenario-format.md): summary.json, trajectory.csv,
 *        global_path.csv, plans.csv, plus events.jsonl, cycles.csv (planning time and status
 *        per cycle), global_replans.csv and scenario.yaml (the input, so the run can be
 *        replayed with the seed in summary.json).
 *
 * Everything but the timing fields of summary.json (planning_ms, wall_time_s,
 * real_time_factor, global_planning_s) and the planning_ms column of cycles.csv is a function
 * of the scenario and the seed only.
 */

#include "sim/Mission.h"

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace auvplan::mission
{
/** @brief p50 / p95 / max of a sample (0 when empty). */
struct Percentiles
{
    double p50{0.0};
    double p95{0.0};
    double max{0.0};
};

/** @brief Nearest-rank percentiles of @p values. */
Percentiles percentiles(std::vector<double> values);

/** @brief The summary.json document. */
nlohmann::json summaryJson(const MissionResult &result, const Scenario &scenario, const std::string &outDir);

/**
 * @brief Writes every file into @p outDir (created if needed). Returns an empty string on
 *        success, else what could not be written.
 */
std::string writeRunFiles(const MissionResult &result, const Scenario &scenario, const std::string &outDir);

} // namespace auvplan::mission
