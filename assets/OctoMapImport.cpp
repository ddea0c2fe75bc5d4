#include "assets/OctoMapImport.h"

#include "assets/MeshImport.h"
#include "environment/MeshShape.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <octomap/OcTree.h>
#include <sstream>

namespace auvplan::assets
{
using environment::Box;
using environment::Vec3;

OctoMapImport importOctoMap(const std::string &path, double occupiedThreshold)
{
    OctoMapImport result;
    if (result.error = assetFileProblem(path); !result.error.empty())
        return result;
    std::ifstream in(path, std::ios::binary);
    if (!in)
    {
        result.error = "cannot read '" + path + "': " + std::strerror(errno);
        return result;
    }
    // The header, read here (liboctomap's own reader prints to stderr as it goes):
    // "# Octomap OcTree binary file", comment lines, then "id OcTree", "size N", "res R", "data".
    std::string line;
    std::getline(in, line);
    if (line.rfind("# Octomap OcTree binary file", 0) != 0)
    {
        result.error = "'" + path +
                       "' is not an OctoMap binary file (.bt: its first line must be "
                       "\"# Octomap OcTree binary file\")";
        return result;
    }
    std::string id;
    double res = 0.0;
    long long size = -1;
    bool data = false;
    while (!data && std::getline(in, line))
    {
        if (line.empty() || line[0] == '#')
            continue;
        std::istringstream fields(line);
        std::string token;
        fields >> token;
        if (token == "id")
            fields >> id;
        else if (token == "size")
            fields >> size;
        else if (token == "res")
            fields >> res;
        else if (token == "data")
            data = true;
        else
        {
            result.error = "'" + path + "' has an unknown header line \"" + line + "\"";
            return result;
        }
    }
    if (!data || id != "OcTree" || size < 0 || !(res > 0.0) || !std::isfinite(res))
    {
        result.error = "'" + path +
                       "' has no valid OctoMap header (needs id OcTree, size, res > 0 and data; got id \"" + id + "\")";
        return result;
    }
    octomap::OcTree tree(res);
    if (size > 0)
    {
        tree.readBinaryData(in);
        if (!in || static_cast<long long>(tree.size()) != size)
        {
            result.error = "'" + path + "' is truncated or corrupt: its header says " + std::to_string(size) +
                           " nodes, the data has " + std::to_string(tree.size());
            return result;
        }
    }
    result.resolution = res;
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
    std::ofstream out(path, std::ios::binary);
    if (!out || !tree.writeBinary(out) || !out.flush())
    {
        error = "cannot write '" + path + "'";
        return false;
    }
    return true;
}

} // namespace auvplan::assets
