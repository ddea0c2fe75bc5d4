#pragma once
/**
 * @file NmpcBenchmark.h
 * @brief NMPC solve time against horizon length and obstacle count (the axes of the
 *        thesis's Figure 19), auvplan's formulation against the thesis's as written.
 *
 * For every (N, obstacles) a receding-horizon run flies the straight reference of case
 * study A.1 (start [0, 0, 1], goal [29, 0, 6], |k| = 1 m) among the first `obstacles` of
 * A.1's nine spheres (those nearest the straight path first). Every cycle is planned by
 * auvplan's NMPC, and the same cycle's problem (same x_0, x_N, obstacles and predicted
 * spheres) is also built and solved the thesis's way: every obstacle at every state and
 * midpoint, no culling, a cold start from the straight line (Algorithm 2), Ipopt's default
 * options, with the same Ipopt. Both are timed on the wall clock around everything they do.
 */

#include <functional>
#include <string>
#include <vector>

namespace auvplan::bench
{
/** @brief One row of the benchmark (the JSON row format of `auvplan bench nmpc --json`). */
struct NmpcBenchmarkRow
{
    std::string formulation;  ///< "auvplan", "seed" (thesis formulation on Ipopt) or "slsqp" (on SLSQP)
    int horizon{0};           ///< N
    int obstacles{0};
    int cycles{0};
    double p50Ms{0.0};
    double p95Ms{0.0};
    double meanMs{0.0};
    double iterations{0.0};   ///< mean solver iterations per cycle
    double successRate{0.0};  ///< cycles whose path passed the exact check
    double solverShare{0.0};  ///< auvplan: cycles that needed the solver (the rest were closed form)
};

/** @brief What to measure. */
struct NmpcBenchmarkOptions
{
    std::vector<int> horizons{10, 20, 50, 100};
    std::vector<int> obstacleCounts{0, 1, 4, 9};
    int maxCycles{0};  ///< 0: the whole run to the goal
    bool withSlsqp{true};  ///< also solve the thesis's formulation with NLopt's SLSQP
};

/** @brief Runs the benchmark; @p progress (may be empty) gets a line per finished row. */
std::vector<NmpcBenchmarkRow> runNmpcBenchmark(const NmpcBenchmarkOptions &options,
                                               const std::function<void(const NmpcBenchmarkRow &)> &progress = {});

/** @brief The rows as a JSON array (formulation, N, obstacles, p50_ms, p95_ms, iterations, ...). */
std::string toJson(const std::vector<NmpcBenchmarkRow> &rows);

/** @brief A Markdown table with the auvplan / seed ratios. */
std::string toMarkdown(const std::vector<NmpcBenchmarkRow> &rows);

}  // namespace auvplan::bench
