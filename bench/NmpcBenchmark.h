#pragma once
/**
 * @file NmpcBenchmark.h
 * @brief NMPC solve time against horizon length and obstacle count (the axes of the
 *        thesis's Figure 19), auvplan's formulation against the thesis's as written, each on
 *        two solver option sets, so that formulation and tuning can be told apart.
 *
 * For every (N, obstacles) a receding-horizon run flies a straight route of 130 m at
 * |k| = 1 m (start [0, 0, 1], goal [130, 0, 6]: longer than the largest horizon, so that every
 * N is a real horizon for most of the run) among the first `obstacles` of case study A.1's
 * nine spheres, stretched along the route (x scaled by 130 / 29; y, z and radii as in A.1, so
 * each sphere sits where it sits relative to A.1's path), those nearest the path first.
 * Every cycle is planned by auvplan's NMPC (it moves the vehicle), and:
 *   - the same requests go to a second auvplan NMPC on Ipopt's default options;
 *   - the same cycle's problem (same x_0, x_N, obstacles and predicted spheres) is built and
 *     solved the thesis's way: every obstacle at every state and midpoint, no culling, a cold
 *     start from the straight line (Algorithm 2), on Ipopt's default options ("seed",
 *     "default") and on auvplan's options with auvplan's closed-form skip ("seed", "auvplan");
 *   - and by NLopt's SLSQP on the thesis's formulation.
 * Each is timed on the wall clock around everything it does for the cycle. auvplan's NMPC runs
 * twice on the same requests and options, once on the fast solver (which moves the vehicle) and
 * once on Ipopt, so the two solvers are side by side like-for-like; and (withDynamic) the
 * dynamic formulation the same way.
 */

#include <functional>
#include <string>
#include <vector>

namespace auvplan::bench
{
/** @brief One row of the benchmark (the JSON row format of `auvplan bench nmpc --json`). */
struct NmpcBenchmarkRow
{
    std::string formulation;        ///< "auvplan", "seed" (thesis formulation on Ipopt) or "slsqp" (on SLSQP)
    std::string options;            ///< the solver option set: "auvplan" or "default" (Ipopt's own)
    std::string solver{"ipopt"};    ///< the NLP's solver: "fast" (issue 18, Ipopt its fallback), "ipopt", "slsqp"
    std::string model{"kinematic"}; ///< the planning model: "kinematic" (the thesis) or "dynamic" (issue 15)
    std::string optionsDetail;      ///< the options, spelled out
    int horizon{0};                 ///< N
    int obstacles{0};
    int cycles{0};      ///< cycles measured (every cycle, or a sample; see sampleEvery)
    int sampleEvery{1}; ///< 1: every cycle; k: every k-th cycle (the slow rows at long horizons)
    double states{0.0}; ///< mean number of states optimised (n, after path resolution)
    double p50Ms{0.0};
    double p95Ms{0.0};
    double meanMs{0.0};
    double iterations{0.0};        ///< mean solver iterations per cycle
    double successRate{0.0};       ///< cycles whose path passed the exact check
    double solverShare{0.0};       ///< cycles that needed the solver (the rest were closed form)
    double solverCycleMeanMs{0.0}; ///< mean time of the cycles that called the solver
    int fallbacks{0};              ///< solves where the fast solver found no point and Ipopt ran
};

/** @brief What to measure. */
struct NmpcBenchmarkOptions
{
    std::vector<int> horizons{10, 20, 50, 100};
    std::vector<int> obstacleCounts{0, 1, 4, 9};
    int maxCycles{0};          ///< 0: the whole run to the goal
    double startDistance{0.0}; ///< m along the route where the run starts (a smoke run starts among the spheres)
    bool withSlsqp{true};      ///< also solve the thesis's formulation with NLopt's SLSQP
    /** Also the dynamic formulation (a BlueROV2 Heavy in a current of (0.05, 0.15, 0) m/s, the vehicle
        flying each plan exactly at its ground speed), on the fast solver and on Ipopt. */
    bool withDynamic{true};
};

/** @brief Length of the benchmark route (m). */
inline constexpr double kNmpcBenchRouteLength = 130.0;

/** @brief Runs the benchmark; @p progress (may be empty) gets a line per finished row. */
std::vector<NmpcBenchmarkRow> runNmpcBenchmark(const NmpcBenchmarkOptions &options,
                                               const std::function<void(const NmpcBenchmarkRow &)> &progress = {});

/** @brief The rows as a JSON array (formulation, options, N, obstacles, states, p50_ms, p95_ms, mean_ms, ...). */
std::string toJson(const std::vector<NmpcBenchmarkRow> &rows);

/** @brief Markdown: the like-for-like ratios first, then every row with its option set, and the option sets. */
std::string toMarkdown(const std::vector<NmpcBenchmarkRow> &rows);

/** @brief The headline ratios of one (N, obstacles): seed over auvplan, by median and by mean. */
struct NmpcRatios
{
    int horizon{0};
    int obstacles{0};
    double likeForLikeMedian{0.0}; ///< seed / auvplan, both on Ipopt with auvplan's options (the formulation alone)
    double likeForLikeMean{0.0};
    double defaultsMedian{0.0}; ///< seed / auvplan, both on Ipopt's default options
    double defaultsMean{0.0};
    double mixedMean{0.0};   ///< seed on Ipopt's defaults / auvplan on its own (the old headline)
    double slsqpMedian{0.0}; ///< SLSQP (seed formulation) / auvplan on its options; 0 when not run
    double slsqpMean{0.0};
    /// Issue 18: Ipopt / the fast solver, auvplan's formulation and options, by median and p95;
    /// the kinematic and (when run) the dynamic formulation.
    double asWrittenMedian{
        0.0}; ///< the thesis as written (no skip) on Ipopt, auvplan's options / auvplan on the fast solver
    double asWrittenMean{0.0};
    double ipoptOverFastMedian{0.0};
    double ipoptOverFastP95{0.0};
    double dynamicIpoptOverFastMedian{0.0};
    double dynamicIpoptOverFastP95{0.0};
};

/** @brief How a solve's cost grows with the horizon (issue 18): one NLP size, both solvers. */
struct NmpcScalingRow
{
    int intervals{0}; ///< n
    int variables{0};
    int constraints{0};
    double fastMs{0.0}; ///< median over the repeats
    double fastIterations{0.0};
    double ipoptMs{0.0};
    double ipoptIterations{0.0};
    bool sameObjective{false}; ///< both converged to objectives within 1e-3 relative
};

/**
 * @brief A straight leg of @p intervals 1 m segments past a sphere every 4 m (0.3 m off the
 *        line, alternately left and right, keep-out 1.3 m, clearance at every state and
 *        midpoint within reach, segments 0.5-1.5 m), solved cold from the straight line by the
 *        fast solver and by Ipopt on auvplan's options, @p repeats times each.
 */
std::vector<NmpcScalingRow> runNmpcScaling(const std::vector<int> &intervals = {10, 20, 40, 80, 160}, int repeats = 30);

/** @brief The scaling rows as Markdown, with the cost growth per doubling. */
std::string scalingMarkdown(const std::vector<NmpcScalingRow> &rows);

/** @brief The ratios of every (N, obstacles) that has both formulations. */
std::vector<NmpcRatios> ratios(const std::vector<NmpcBenchmarkRow> &rows);

} // namespace auvplan::bench
