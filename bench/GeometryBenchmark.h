#pragma once
/**
 * @file GeometryBenchmark.h
 * @brief `auvplan bench geometry`: missions among real geometry (issue 19): a 10,000-triangle
 *        collar mesh and a sonar map of 100,000+ occupied cells. Per world: the load time, the
 *        global planner against the scenario's time limit, the NMPC's time per cycle (p50, p95,
 *        max at N = 20), the outcome measured against the exact geometry, and what the queries
 *        cost.
 */

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace auvplan::bench
{
/** @brief One mission among one world's geometry, one seed. */
struct GeometryRow
{
    std::string world; ///< "mesh" (collar ring) or "octomap" (seabed map)
    std::string size;  ///< e.g. "10000 triangles", "156800 cells in 2101 boxes"
    std::uint64_t seed{0};
    int horizon{0};
    double loadS{0.0}; ///< reading the files and building the world
    int legs{0};
    int legsPlanned{0};       ///< legs whose global plan was an exact solution
    double globalMaxS{0.0};   ///< the slowest leg's global planning time
    double globalLimitS{0.0}; ///< the scenario's time limit per leg
    bool success{false};
    bool collided{false};
    double minClearance{0.0};
    int cycles{0};
    double p50Ms{0.0};
    double p95Ms{0.0};
    double maxMs{0.0};
    std::size_t nlpBoxes{0}; ///< the boxes the NMPC may see (World::coverBoxes()), before culling
    double realTimeFactor{0.0};
};

/** @brief A query's cost: the median of repeated timings, per call. */
struct GeometryTimingRow
{
    std::string what;
    double microseconds{0.0};
};

std::vector<GeometryRow> runGeometryBenchmark(const std::vector<std::uint64_t> &seeds, int horizon, bool quick,
                                              std::vector<GeometryTimingRow> &timing);
std::string toMarkdown(const std::vector<GeometryRow> &rows, const std::vector<GeometryTimingRow> &timing);

} // namespace auvplan::bench
