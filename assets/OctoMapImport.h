#pragma once
/**
 * @file OctoMapImport.h
 * @brief Reads an OctoMap (.bt, OctoMap's binary format, via liboctomap) into boxes.
 */

#include "environment/Geometry.h"

#include <cstddef>
#include <string>
#include <vector>

namespace auvplan::assets
{
/** @brief The occupied cells of a map as boxes, or why not. */
struct OctoMapImport
{
    bool ok{false};
    std::string error;
    std::vector<environment::Box> boxes; ///< the occupied cells merged (their union exactly)
    std::size_t occupiedCells{0};        ///< occupied leaves, before merging
    std::size_t cellsAtResolution{0};    ///< the same, counted in cells of the finest size
    double resolution{0.0};              ///< the map's finest cell size (m)
};

/**
 * @brief Read @p path and keep the leaves whose occupancy probability is at least
 *        @p occupiedThreshold (0 < threshold < 1). Coordinates are the scenario's (NED).
 *
 * Leaves are rasterised at the map's resolution and merged greedily into boxes
 * (environment::mergeOccupiedCells()); a map whose occupied bounding box holds more than
 * kMaxDenseCells cells at that resolution keeps one box per leaf instead.
 */
OctoMapImport importOctoMap(const std::string &path, double occupiedThreshold);

/** @brief Above this many cells in the occupied bounding box, leaves are not merged. */
inline constexpr std::size_t kMaxDenseCells = std::size_t{1} << 27;

/**
 * @brief Write the cells of side @p resolution whose centres @p occupied (a point) says are
 *        occupied, over @p region, as an OctoMap .bt file (for the test maps and the bench).
 */
template <typename Occupied>
bool writeOctoMap(const std::string &path, const environment::Aabb &region, double resolution, Occupied &&occupied,
                  std::string &error);

/** @brief The non-template part of writeOctoMap(): the centres of the occupied cells. */
bool writeOctoMapCells(const std::string &path, double resolution, const std::vector<environment::Vec3> &centres,
                       std::string &error);

template <typename Occupied>
bool writeOctoMap(const std::string &path, const environment::Aabb &region, double resolution, Occupied &&occupied,
                  std::string &error)
{
    std::vector<environment::Vec3> centres;
    const environment::Vec3 size = region.max - region.min;
    const int nx = static_cast<int>(size.x() / resolution + 0.5);
    const int ny = static_cast<int>(size.y() / resolution + 0.5);
    const int nz = static_cast<int>(size.z() / resolution + 0.5);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
            {
                const environment::Vec3 c = region.min + resolution * environment::Vec3(i + 0.5, j + 0.5, k + 0.5);
                if (occupied(c))
                    centres.push_back(c);
            }
    return writeOctoMapCells(path, resolution, centres, error);
}

} // namespace auvplan::assets
