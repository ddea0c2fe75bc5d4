#pragma once
/**
 * @file CoverageBenchmark.h
 * @brief `auvplan bench coverage`: net inspection coverage of one scenario (case study 8 by
 *        default) under each sweep pattern and number of vehicles, side by side: the same
 *        scenario, seed and planners, --deterministic, only the pattern and the vehicles change.
 */

#include <string>
#include <vector>

namespace auvplan::bench
{
/** @brief One run: a pattern, a number of vehicles, what it covered and at what cost. */
struct CoverageRow
{
    std::string pattern;
    int vehicles{1};
    double fraction{0.0};     ///< of the band's patches
    double timeS{0.0};        ///< until the last sweep ended
    double targetTimeS{-1.0}; ///< when the target was reached (-1: never)
    double standoffRms{0.0};
    double standoffMax{0.0};
    int outOfReach{0};
    int notViewed{0};
    int occluded{0};          ///< obstacle + fish gaps
    bool collided{false};     ///< any vehicle, against the true world
    double minClearance{0.0}; ///< smallest over the vehicles (m)
    double wallS{0.0};
    bool success{false};
    std::string failure;
};

/**
 * @brief Runs @p scenarioFile once per pattern in @p patterns and vehicle count in
 *        @p vehicleCounts: n copies of its first vehicle, started at azimuths 360 k / n around
 *        the cage at the first vehicle's distance from the axis and depth, each returning to
 *        its start. Throws std::runtime_error when the file does not load.
 */
std::vector<CoverageRow> runCoverageBenchmark(const std::string &scenarioFile, const std::vector<std::string> &patterns,
                                              const std::vector<int> &vehicleCounts);

std::string toMarkdown(const std::string &scenario, const std::vector<CoverageRow> &rows);

} // namespace auvplan::bench
