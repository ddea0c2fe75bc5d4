#pragma once
/**
 * @file MeshShape.h
 * @brief Triangle-mesh obstacles (`world.meshes`): a closed surface in the world frame, its
 *        exact signed distance, and a conservative box cover for the NMPC.
 *
 * A mesh obstacle is a solid: the region a closed, 2-manifold, orientable triangle surface
 * encloses. Each shell (triangles connected through edges) is a solid of its own, and the
 * obstacle is their union: shells may touch or overlap (a deckhouse standing on a deck), but
 * a shell inside another is not a cavity. Its distance queries go through FCL
 * (a BVH of oriented boxes, fcl::BVHModel<OBBRSS>); the sign comes from the angle-weighted
 * pseudo-normal at the nearest point of the surface (Baerentzen and Aanaes 2005, "Signed
 * distance computation using the angle weighted pseudonormal", IEEE TVCG 11(3)), which is
 * exact for a closed, consistently oriented surface.
 *
 * File formats are not this class's business: mission/import reads STL, OBJ and PLY
 * through assimp into a TriangleMesh.
 */

#include "environment/Geometry.h"

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace auvplan::environment
{
/** @brief A triangle soup with shared vertices (indices into vertices). */
struct TriangleMesh
{
    std::vector<Vec3> vertices;
    std::vector<std::array<int, 3>> triangles;
};

/**
 * @brief Make @p mesh a valid solid: checks it and orients every shell outwards.
 *
 * Returns an empty string when the mesh is usable (and then its triangles are oriented
 * consistently, outward normals by the right-hand rule), else what is wrong: no triangles,
 * a vertex that is not finite, an index out of range, a degenerate (zero-area) triangle,
 * an edge of only one triangle (not closed) or of more than two (not manifold), or a shell
 * that cannot be oriented.
 */
std::string makeSolid(TriangleMesh &mesh);

/** @brief A mesh obstacle placed in the world: immutable, shared between threads. */
class MeshShape
{
public:
    /** @brief Cell size of the NMPC's box cover (m); see cover(). */
    static constexpr double kCoverResolution = 0.2;
    /** @brief The cover's grid holds at most this many cells: a larger mesh gets cells
        coarser than kCoverResolution, by steps of 25 % (coverResolution()). */
    static constexpr double kMaxCoverCells = 1 << 24;

    /**
     * @brief Build the shape and its BVH. @p mesh must have passed makeSolid() (it throws
     *        std::invalid_argument otherwise, naming the problem).
     */
    static std::shared_ptr<const MeshShape> create(TriangleMesh mesh);

    ~MeshShape();
    MeshShape(const MeshShape &) = delete;
    MeshShape &operator=(const MeshShape &) = delete;

    const TriangleMesh &mesh() const { return mesh_; }
    std::size_t triangleCount() const { return mesh_.triangles.size(); }
    /** @brief The axis-aligned bounds of the surface. */
    const Aabb &bounds() const { return bounds_; }
    /** @brief The enclosed volume (m^3). */
    double volume() const { return volume_; }

    /** @brief Exact signed distance from @p p to the surface: negative inside the solid. */
    double signedDistance(const Vec3 &p) const;

    /**
     * @brief Smallest signed distance of the segment [a, b] to the solid.
     *
     * Exact when the segment stays outside (the segment-to-surface distance, FCL's capsule
     * query); when it touches or crosses the surface, the smaller of 0 and the endpoints'
     * signed distances (a value <= 0, not the deepest penetration).
     */
    double segmentDistance(const Vec3 &a, const Vec3 &b) const;

    /**
     * @brief A conservative cover of the solid by axis-aligned boxes, for the NMPC.
     *
     * The grid of cells of side kCoverResolution over the bounds; a cell is occupied when its
     * centre's signed distance is at most half the cell's diagonal, so every point of the
     * solid lies in an occupied cell (the distance is 1-Lipschitz). Occupied cells are
     * merged greedily into boxes whose union is exactly the occupied cells. The cover
     * reaches at most one cell diagonal (0.35 m at 0.2 m cells) beyond the surface.
     */
    const std::vector<Box> &cover() const { return cover_; }
    /** @brief The cover's cell size: kCoverResolution, or coarser for a very large mesh. */
    double coverResolution() const { return coverResolution_; }

private:
    struct Impl;
    explicit MeshShape(TriangleMesh mesh);
    double shellSignedDistance(std::size_t shell, const Vec3 &p) const;

    TriangleMesh mesh_;
    Aabb bounds_;
    double volume_{0.0};
    std::unique_ptr<Impl> impl_;
    std::vector<Box> cover_;
    double coverResolution_{kCoverResolution};
};

/**
 * @brief Merge the occupied cells of a dense grid into axis-aligned boxes, greedily.
 *
 * @p occupied has dims.x() * dims.y() * dims.z() entries, x fastest; cell (i, j, k) spans
 * origin + [i, i+1] * cell, ... The boxes' union is exactly the occupied cells and they do
 * not overlap. Used by the mesh cover and the OctoMap import.
 */
std::vector<Box> mergeOccupiedCells(const std::vector<unsigned char> &occupied, const Eigen::Vector3i &dims,
                                    const Vec3 &origin, double cell);

} // namespace auvplan::environment
