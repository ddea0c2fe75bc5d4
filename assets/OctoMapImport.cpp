#include "assets/OctoMapImport.h"

#include "environment/MeshShape.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <octomap/OcTree.h>

namespace auvplan::assets
{
using environment::Box;
using environment::Vec3;

OctoMapImport importOctoMap(const std::string &path, double occupiedThreshold)
{
    OctoMapImport result;
    std::ifstream in(path, std::ios::binary);
    if (!in)
    {
        result.error = "cannot read '" + path + "': " + std::strerror(errno);
        return result;
    }
    std::string first;
    std::getline(in, first);
    if (first.rfind("# Octomap OcTree binary file", 0) != 0)
    {
        result.error = "'" + path +
                       "' is not an OctoMap binary file (.bt: its first line must be "
                       "\"# Octomap OcTree binary file\")";
        return result;
    }
    in.seekg(0);
    octomap::OcTree tree(0.1);
    if (!tree.readBinary(in))
    {
        result.error = "cannot read '" + path + "' as an OctoMap binary file";
        return result;
    }
    result.resolution = tree.getResolution();
    const double res = result.resolution;
    if (!(res > 0.0) || !std::isfinite(res))
    {
        result.error = "'" + path + "' has no valid resolution";
        return result;
    }
    struct Leaf
    {
        Vec3 centre;
        double size;
    };
    std::vector<Leaf> leaves;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    {
        if (it->getOccupancy() < occupiedThreshold)
            continue;
        const octomap::point3d c = it.getCoordinate();
        const Leaf leaf{Vec3(c.x(), c.y(), c.z()), it.getSize()};
        lo = lo.cwiseMin((leaf.centre.array() - 0.5 * leaf.size).matrix());
        hi = hi.cwiseMax((leaf.centre.array() + 0.5 * leaf.size).matrix());
        leaves.push_back(leaf);
        const double perSide = std::round(leaf.size / res);
        result.cellsAtResolution += static_cast<std::size_t>(perSide * perSide * perSide);
    }
    result.occupiedCells = leaves.size();
    result.ok = true;
    if (leaves.empty())
        return result;
    // Leaves sit on the grid of the finest cells (boundaries at multiples of the resolution).
    const Vec3 origin = (lo / res).array().floor() * res;
    const Eigen::Vector3i dims = ((hi - origin) / res).array().ceil().cast<int>().max(1);
    const double total = static_cast<double>(dims.x()) * dims.y() * dims.z();
    if (total > static_cast<double>(kMaxDenseCells))
    {
        for (const Leaf &leaf : leaves)
            result.boxes.push_back({leaf.centre.array() - 0.5 * leaf.size, leaf.centre.array() + 0.5 * leaf.size});
        return result;
    }
    std::vector<unsigned char> occupied(static_cast<std::size_t>(total), 0);
    for (const Leaf &leaf : leaves)
    {
        const Eigen::Vector3i a = ((leaf.centre.array() - 0.5 * leaf.size - origin.array()) / res).round().cast<int>();
        const int n = static_cast<int>(std::lround(leaf.size / res));
        for (int k = a.z(); k < a.z() + n; ++k)
            for (int j = a.y(); j < a.y() + n; ++j)
                for (int i = a.x(); i < a.x() + n; ++i)
                    if (i >= 0 && j >= 0 && k >= 0 && i < dims.x() && j < dims.y() && k < dims.z())
                        occupied[static_cast<std::size_t>(i + dims.x() * (j + dims.y() * k))] = 1;
    }
    result.boxes = environment::mergeOccupiedCells(occupied, dims, origin, res);
    return result;
}

bool writeOctoMapCells(const std::string &path, double resolution, const std::vector<Vec3> &centres, std::string &error)
{
    octomap::OcTree tree(resolution);
    for (const Vec3 &c : centres)
        tree.updateNode(
            octomap::point3d(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())), true,
            true);
    tree.updateInnerOccupancy();
    tree.prune();
    if (!tree.writeBinary(path))
    {
        error = "cannot write '" + path + "'";
        return false;
    }
    return true;
}

} // namespace auvplan::assets
