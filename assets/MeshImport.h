#pragma once
/**
 * @file MeshImport.h
 * @brief Reads a triangle mesh from a file (STL, OBJ, PLY and the rest assimp reads).
 */

#include "environment/MeshShape.h"

#include <optional>
#include <string>

namespace auvplan::assets
{
/** @brief Mesh and map files larger than this are refused (512 MiB). */
inline constexpr unsigned long long kMaxAssetBytes = 512ull << 20;

/**
 * @brief Why @p path cannot be an asset file (mesh or map), or empty: it must be a regular
 *        file (not a folder, a device or a FIFO) of at most kMaxAssetBytes. A missing file is
 *        left to the reader (its message names the system's reason).
 */
std::string assetFileProblem(const std::string &path);

/** @brief A mesh read from a file, or why not. */
struct MeshImport
{
    std::optional<environment::TriangleMesh> mesh;
    std::string error; ///< empty on success, e.g. "cannot read 'barge.stl': No such file"

    bool ok() const { return mesh.has_value(); }
};

/**
 * @brief Read every triangle of every mesh in @p path (node transforms applied), in the
 *        file's own frame and units, with vertices at the same position welded into one.
 *
 * Polygons are triangulated; points and lines are ignored. The result is not checked for
 * being a solid: environment::makeSolid() does that.
 */
MeshImport importMesh(const std::string &path);

/** @brief Write @p mesh as binary STL (the project's own meshes are made this way). */
bool writeBinaryStl(const environment::TriangleMesh &mesh, const std::string &path, std::string &error);

} // namespace auvplan::assets
