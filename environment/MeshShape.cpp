#include "environment/MeshShape.h"

#include <Eigen/Geometry>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace auvplan::environment
{
namespace
{
/// The query sphere of a point distance (FCL has no point shape); its radius is added back.
constexpr double kQueryRadius = 1e-9;

std::uint64_t edgeKey(int a, int b)
{
    const auto lo = static_cast<std::uint64_t>(std::min(a, b));
    const auto hi = static_cast<std::uint64_t>(std::max(a, b));
    return (hi << 32) | lo;
}

Vec3 faceNormal(const TriangleMesh &mesh, const std::array<int, 3> &t)
{
    const Vec3 &a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vec3 &b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Vec3 &c = mesh.vertices[static_cast<std::size_t>(t[2])];
    return (b - a).cross(c - a);
}

/// The faces of each undirected edge, with +1 when the face runs lo -> hi along it.
struct EdgeFaces
{
    int count{0};
    int face[2]{-1, -1};
    int direction[2]{0, 0};
};

std::unordered_map<std::uint64_t, EdgeFaces> edgeFaces(const TriangleMesh &mesh, std::string &problem)
{
    std::unordered_map<std::uint64_t, EdgeFaces> edges;
    edges.reserve(mesh.triangles.size() * 2);
    for (std::size_t f = 0; f < mesh.triangles.size() && problem.empty(); ++f)
    {
        const auto &t = mesh.triangles[f];
        for (int e = 0; e < 3; ++e)
        {
            const int a = t[static_cast<std::size_t>(e)];
            const int b = t[static_cast<std::size_t>((e + 1) % 3)];
            EdgeFaces &entry = edges[edgeKey(a, b)];
            if (entry.count == 2)
            {
                std::ostringstream out;
                out << "is not manifold: the edge between vertices " << a << " and " << b
                    << " belongs to more than two triangles";
                problem = out.str();
                break;
            }
            entry.face[entry.count] = static_cast<int>(f);
            entry.direction[entry.count] = a < b ? 1 : -1;
            ++entry.count;
        }
    }
    return edges;
}
/// The shell of each triangle: triangles connected through shared edges.
std::vector<int> shellsOf(const TriangleMesh &mesh, const std::unordered_map<std::uint64_t, EdgeFaces> &edges)
{
    std::vector<int> shellOf(mesh.triangles.size(), -1);
    std::vector<std::size_t> queue;
    int shells = 0;
    for (std::size_t seed = 0; seed < mesh.triangles.size(); ++seed)
    {
        if (shellOf[seed] >= 0)
            continue;
        shellOf[seed] = shells;
        queue.assign(1, seed);
        for (std::size_t q = 0; q < queue.size(); ++q)
        {
            const auto &t = mesh.triangles[queue[q]];
            for (int e = 0; e < 3; ++e)
            {
                const auto found =
                    edges.find(edgeKey(t[static_cast<std::size_t>(e)], t[static_cast<std::size_t>((e + 1) % 3)]));
                if (found == edges.end())
                    continue;
                for (int c = 0; c < found->second.count; ++c)
                {
                    const auto other = static_cast<std::size_t>(found->second.face[c]);
                    if (shellOf[other] < 0)
                    {
                        shellOf[other] = shells;
                        queue.push_back(other);
                    }
                }
            }
        }
        ++shells;
    }
    return shellOf;
}
} // namespace

std::string makeSolid(TriangleMesh &mesh)
{
    if (mesh.triangles.empty())
        return "has no triangles";
    const auto vertexCount = static_cast<int>(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    {
        if (!mesh.vertices[i].allFinite())
            return "has a vertex that is not finite (vertex " + std::to_string(i) + ")";
    }
    Aabb box{mesh.vertices.front(), mesh.vertices.front()};
    for (const Vec3 &v : mesh.vertices)
        box = box.extended(v);
    const double scale = std::max((box.max - box.min).norm(), 1e-9);
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    {
        const auto &t = mesh.triangles[f];
        for (const int i : t)
        {
            if (i < 0 || i >= vertexCount)
                return "has a triangle with a vertex index out of range (triangle " + std::to_string(f) + ")";
        }
        if (faceNormal(mesh, t).norm() <= 1e-12 * scale * scale)
            return "has a degenerate (zero-area) triangle (triangle " + std::to_string(f) + ")";
    }
    std::string problem;
    const auto edges = edgeFaces(mesh, problem);
    if (!problem.empty())
        return problem;
    for (const auto &[key, entry] : edges)
    {
        if (entry.count != 2)
        {
            std::ostringstream out;
            out << "is not closed: the edge between vertices " << (key & 0xffffffffu) << " and " << (key >> 32)
                << " belongs to one triangle only";
            return out.str();
        }
    }
    // Orient each shell consistently (breadth first over shared edges), then outwards.
    const std::size_t n = mesh.triangles.size();
    std::vector<int> flip(n, -1); // -1 unvisited, 0 keep, 1 flip
    std::vector<int> shellOf(n, -1);
    std::vector<std::size_t> queue;
    int shells = 0;
    for (std::size_t seed = 0; seed < n; ++seed)
    {
        if (flip[seed] >= 0)
            continue;
        flip[seed] = 0;
        shellOf[seed] = shells;
        queue.assign(1, seed);
        for (std::size_t q = 0; q < queue.size(); ++q)
        {
            const std::size_t f = queue[q];
            const auto &t = mesh.triangles[f];
            for (int e = 0; e < 3; ++e)
            {
                const int a = t[static_cast<std::size_t>(e)];
                const int b = t[static_cast<std::size_t>((e + 1) % 3)];
                const EdgeFaces &entry = edges.at(edgeKey(a, b));
                const int self = entry.face[0] == static_cast<int>(f) ? 0 : 1;
                const auto other = static_cast<std::size_t>(entry.face[1 - self]);
                // Consistent when the two faces run along the edge in opposite directions.
                const int mine = entry.direction[self] * (flip[f] ? -1 : 1);
                const int wanted = entry.direction[1 - self] == -mine ? 0 : 1;
                if (flip[other] < 0)
                {
                    flip[other] = wanted;
                    shellOf[other] = shells;
                    queue.push_back(other);
                }
                else if (flip[other] != wanted)
                    return "cannot be oriented (a shell is not orientable, like a Moebius strip)";
            }
        }
        ++shells;
    }
    for (std::size_t f = 0; f < n; ++f)
    {
        if (flip[f])
            std::swap(mesh.triangles[f][1], mesh.triangles[f][2]);
    }
    // Each shell's signed volume, about a point of the shell (about the world origin, rounding
    // would swamp the volume of a small part placed far away, e.g. in UTM coordinates).
    std::vector<double> shellVolume(static_cast<std::size_t>(shells), 0.0);
    std::vector<int> reference(static_cast<std::size_t>(shells), -1);
    for (std::size_t f = 0; f < n; ++f)
    {
        const auto &t = mesh.triangles[f];
        int &r = reference[static_cast<std::size_t>(shellOf[f])];
        if (r < 0)
            r = t[0];
        const Vec3 &o = mesh.vertices[static_cast<std::size_t>(r)];
        const Vec3 a = mesh.vertices[static_cast<std::size_t>(t[0])] - o;
        const Vec3 b = mesh.vertices[static_cast<std::size_t>(t[1])] - o;
        const Vec3 c = mesh.vertices[static_cast<std::size_t>(t[2])] - o;
        shellVolume[static_cast<std::size_t>(shellOf[f])] += a.dot(b.cross(c)) / 6.0;
    }
    for (std::size_t f = 0; f < n; ++f)
    {
        if (shellVolume[static_cast<std::size_t>(shellOf[f])] < 0.0)
            std::swap(mesh.triangles[f][1], mesh.triangles[f][2]);
    }
    return {};
}

struct MeshShape::Impl
{
    /// One closed shell with its own vertices, normals and BVH: the sign at a vertex or an
    /// edge comes from this shell's faces only (two shells touching at a point each keep
    /// their own normal there), and each BVH holds only its shell's vertices.
    struct Shell
    {
        std::vector<Vec3> vertices;
        std::vector<std::array<int, 3>> triangles;           ///< local vertex indices
        std::vector<Vec3> faceNormals;                       ///< unit, outwards
        std::vector<Vec3> vertexNormals;                     ///< angle-weighted sums
        std::unordered_map<std::uint64_t, Vec3> edgeNormals; ///< sums of the two faces' normals
        std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> model;
        std::unique_ptr<fcl::CollisionObjectd> object;
        Aabb bounds;
    };
    std::vector<Shell> shells;
};

MeshShape::MeshShape(TriangleMesh mesh)
  : mesh_(std::move(mesh))
  , impl_(std::make_unique<Impl>())
{
}

MeshShape::~MeshShape() = default;

std::shared_ptr<const MeshShape> MeshShape::create(TriangleMesh mesh)
{
    if (const std::string problem = makeSolid(mesh); !problem.empty())
        throw std::invalid_argument("mesh " + problem);
    std::shared_ptr<MeshShape> shape(new MeshShape(std::move(mesh)));
    const TriangleMesh &m = shape->mesh_;
    Impl &impl = *shape->impl_;

    shape->bounds_ = {m.vertices.front(), m.vertices.front()};
    for (const Vec3 &v : m.vertices)
        shape->bounds_ = shape->bounds_.extended(v);

    // The shells: triangles connected through shared edges.
    std::string unused;
    const auto edges = edgeFaces(m, unused);
    const std::vector<int> shellOf = shellsOf(m, edges);
    const int shellCount = shellOf.empty() ? 0 : 1 + *std::max_element(shellOf.begin(), shellOf.end());
    impl.shells.resize(static_cast<std::size_t>(shellCount));
    std::vector<int> local(m.vertices.size(), -1);
    for (int id = 0; id < shellCount; ++id)
    {
        Impl::Shell &shell = impl.shells[static_cast<std::size_t>(id)];
        std::fill(local.begin(), local.end(), -1);
        for (std::size_t f = 0; f < m.triangles.size(); ++f)
        {
            if (shellOf[f] != id)
                continue;
            std::array<int, 3> t{};
            for (int c = 0; c < 3; ++c)
            {
                const auto g = static_cast<std::size_t>(m.triangles[f][static_cast<std::size_t>(c)]);
                if (local[g] < 0)
                {
                    local[g] = static_cast<int>(shell.vertices.size());
                    shell.vertices.push_back(m.vertices[g]);
                }
                t[static_cast<std::size_t>(c)] = local[g];
            }
            shell.triangles.push_back(t);
        }
        shell.bounds = {shell.vertices.front(), shell.vertices.front()};
        for (const Vec3 &v : shell.vertices)
            shell.bounds = shell.bounds.extended(v);
        shell.vertexNormals.assign(shell.vertices.size(), Vec3::Zero());
        std::vector<fcl::Triangle> triangles;
        triangles.reserve(shell.triangles.size());
        // The volume about a point of the shell: exact to rounding wherever the shell is.
        const Vec3 origin = shell.vertices.front();
        for (const auto &t : shell.triangles)
        {
            triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                                   static_cast<std::size_t>(t[2]));
            const Vec3 &a = shell.vertices[static_cast<std::size_t>(t[0])];
            const Vec3 &b = shell.vertices[static_cast<std::size_t>(t[1])];
            const Vec3 &c = shell.vertices[static_cast<std::size_t>(t[2])];
            const Vec3 normal = (b - a).cross(c - a).normalized();
            shell.faceNormals.push_back(normal);
            for (int e = 0; e < 3; ++e)
            {
                const auto i = static_cast<std::size_t>(t[static_cast<std::size_t>(e)]);
                const auto j = static_cast<std::size_t>(t[static_cast<std::size_t>((e + 1) % 3)]);
                const auto k = static_cast<std::size_t>(t[static_cast<std::size_t>((e + 2) % 3)]);
                const Vec3 u = (shell.vertices[j] - shell.vertices[i]).normalized();
                const Vec3 w = (shell.vertices[k] - shell.vertices[i]).normalized();
                shell.vertexNormals[i] += std::acos(std::clamp(u.dot(w), -1.0, 1.0)) * normal;
                // (Eigen's vectors are not zeroed by default construction: insert a zero first.)
                shell.edgeNormals.try_emplace(edgeKey(static_cast<int>(i), static_cast<int>(j)), Vec3::Zero())
                    .first->second += normal;
            }
            shape->volume_ += (a - origin).dot((b - origin).cross(c - origin)) / 6.0;
        }
        shell.model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
        shell.model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(shell.vertices.size()));
        shell.model->addSubModel(shell.vertices, triangles);
        shell.model->endModel();
        shell.model->computeLocalAABB();
        shell.object = std::make_unique<fcl::CollisionObjectd>(shell.model, fcl::Transform3d::Identity());
    }

    // The cover: cells whose centre is within half a diagonal of the solid, found by
    // refining blocks of cells (a block far outside or deep inside is decided at once).
    // A very large mesh gets coarser cells, so that the grid stays within kMaxCoverCells.
    const Vec3 size = shape->bounds_.max - shape->bounds_.min;
    double h = kCoverResolution;
    const auto cellsAt = [&size](double cell) { return ((size.array() + 2.0 * cell) / cell).ceil().max(1.0).prod(); };
    while (cellsAt(h) > static_cast<double>(kMaxCoverCells))
        h *= 1.25;
    shape->coverResolution_ = h;
    const Vec3 origin = shape->bounds_.min.array() - h;
    const Eigen::Vector3i dims = ((size.array() + 2.0 * h) / h).ceil().cast<int>().max(1);
    std::vector<unsigned char> occupied(static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) *
                                            static_cast<std::size_t>(dims.z()),
                                        0);
    const double halfDiagonal = 0.5 * std::sqrt(3.0) * h;
    const std::function<void(const Eigen::Vector3i &, const Eigen::Vector3i &)> refine =
        [&](const Eigen::Vector3i &lo, const Eigen::Vector3i &hi)
    {
        const Vec3 a = origin + lo.cast<double>() * h;
        const Vec3 b = origin + hi.cast<double>() * h;
        const Vec3 centre = 0.5 * (a + b);
        // Every cell centre of the block lies within this distance of the block centre.
        const double reach = 0.5 * ((b - a).array() - h).matrix().norm();
        const double sd = shape->signedDistance(centre);
        if (sd - reach > halfDiagonal)
            return;
        const bool one = ((hi - lo).array() == 1).all();
        if (sd + reach <= halfDiagonal || one)
        {
            for (int k = lo.z(); k < hi.z(); ++k)
                for (int j = lo.y(); j < hi.y(); ++j)
                    for (int i = lo.x(); i < hi.x(); ++i)
                        occupied[static_cast<std::size_t>(i + dims.x() * (j + dims.y() * k))] = 1;
            return;
        }
        const Eigen::Vector3i mid = lo + ((hi - lo).array() / 2).matrix();
        for (int c = 0; c < 8; ++c)
        {
            Eigen::Vector3i l = lo, u = hi;
            for (int axis = 0; axis < 3; ++axis)
            {
                if (hi[axis] - lo[axis] == 1)
                {
                    if (c & (1 << axis))
                        l[axis] = u[axis]; // empty half
                    continue;
                }
                if (c & (1 << axis))
                    l[axis] = mid[axis];
                else
                    u[axis] = mid[axis];
            }
            if ((u.array() > l.array()).all())
                refine(l, u);
        }
    };
    refine(Eigen::Vector3i::Zero(), dims);
    shape->cover_ = mergeOccupiedCells(occupied, dims, origin, h);
    return shape;
}

namespace
{
double boxLowerBound(const Aabb &box, const Vec3 &p)
{
    return (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0).norm();
}
} // namespace

double MeshShape::signedDistance(const Vec3 &p) const
{
    // The union of the shells: the smallest of their signed distances (exact outside the
    // solid; inside, the depth in the deepest shell).
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < impl_->shells.size(); ++s)
    {
        if (boxLowerBound(impl_->shells[s].bounds, p) > best)
            continue;
        best = std::min(best, shellSignedDistance(s, p));
    }
    return best;
}

double MeshShape::shellSignedDistance(std::size_t shell, const Vec3 &p) const
{
    const Impl::Shell &own = impl_->shells[shell];
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = p;
    fcl::CollisionObjectd query(std::make_shared<fcl::Sphered>(kQueryRadius), tf);
    fcl::DistanceRequestd request(true);
    fcl::DistanceResultd result;
    // The mesh goes first: FCL names its triangle in b1 (a shape-mesh pair is swapped inside).
    fcl::distance(own.object.get(), &query, request, result);
    const auto face = static_cast<std::size_t>(result.b1);
    if (face >= own.triangles.size())
        return 0.0; // no triangle named (not expected: FCL names one also on contact)
    // The nearest point of that triangle, exactly (Ericson's barycentric regions), and the
    // feature it lies on: the face, an edge or a vertex, whose pseudo-normal gives the sign.
    const auto &t = own.triangles[face];
    const Vec3 &a = own.vertices[static_cast<std::size_t>(t[0])];
    const Vec3 &b = own.vertices[static_cast<std::size_t>(t[1])];
    const Vec3 &c = own.vertices[static_cast<std::size_t>(t[2])];
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    Vec3 q;
    Vec3 normal;
    const auto edge = [&](int i, int j) { return own.edgeNormals.at(edgeKey(t[i], t[j])); };
    const auto vertex = [&](int i) { return own.vertexNormals[static_cast<std::size_t>(t[i])]; };
    if (d1 <= 0.0 && d2 <= 0.0)
    {
        q = a;
        normal = vertex(0);
    }
    else
    {
        const Vec3 bp = p - b;
        const double d3 = ab.dot(bp), d4 = ac.dot(bp);
        const Vec3 cp = p - c;
        const double d5 = ab.dot(cp), d6 = ac.dot(cp);
        const double vc = d1 * d4 - d3 * d2;
        const double vb = d5 * d2 - d1 * d6;
        const double va = d3 * d6 - d5 * d4;
        if (d3 >= 0.0 && d4 <= d3)
        {
            q = b;
            normal = vertex(1);
        }
        else if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
        {
            q = a + (d1 / (d1 - d3)) * ab;
            normal = edge(0, 1);
        }
        else if (d6 >= 0.0 && d5 <= d6)
        {
            q = c;
            normal = vertex(2);
        }
        else if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
        {
            q = a + (d2 / (d2 - d6)) * ac;
            normal = edge(0, 2);
        }
        else if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
        {
            q = b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
            normal = edge(1, 2);
        }
        else
        {
            const double denominator = 1.0 / (va + vb + vc);
            q = a + ab * (vb * denominator) + ac * (vc * denominator);
            normal = own.faceNormals[face];
        }
    }
    const Vec3 away = p - q;
    const double distance = away.norm();

    return away.dot(normal) < 0.0 ? -distance : distance;
}

double MeshShape::segmentDistance(const Vec3 &a, const Vec3 &b) const
{
    const double atA = signedDistance(a);
    const Vec3 axis = b - a;
    const double length = axis.norm();
    if (length < 1e-9)
        return atA;
    const double atB = signedDistance(b);
    if (atA <= 0.0 || atB <= 0.0)
        return std::min({atA, atB, 0.0});
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = 0.5 * (a + b);
    tf.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), axis / length).toRotationMatrix();
    fcl::CollisionObjectd query(std::make_shared<fcl::Capsuled>(kQueryRadius, length), tf);
    double d = std::numeric_limits<double>::infinity();
    const Aabb span = Aabb::fromPoints(a, b);
    for (const Impl::Shell &shell : impl_->shells)
    {
        const double gap = (shell.bounds.min - span.max).cwiseMax(span.min - shell.bounds.max).cwiseMax(0.0).norm();
        if (gap > d)
            continue;
        fcl::DistanceRequestd request;
        fcl::DistanceResultd result;
        fcl::distance(shell.object.get(), &query, request, result);
        d = std::min(d, result.min_distance + kQueryRadius);
    }
    return std::min({std::max(d, 0.0), atA, atB});
}

std::vector<Box> mergeOccupiedCells(const std::vector<unsigned char> &occupied, const Eigen::Vector3i &dims,
                                    const Vec3 &origin, double cell)
{
    std::vector<Box> boxes;
    std::vector<unsigned char> taken(occupied.size(), 0);
    const auto at = [&](int i, int j, int k) { return static_cast<std::size_t>(i + dims.x() * (j + dims.y() * k)); };
    const auto free = [&](int i, int j, int k) { return occupied[at(i, j, k)] && !taken[at(i, j, k)]; };
    for (int k = 0; k < dims.z(); ++k)
        for (int j = 0; j < dims.y(); ++j)
            for (int i = 0; i < dims.x(); ++i)
            {
                if (!free(i, j, k))
                    continue;
                int i1 = i + 1;
                while (i1 < dims.x() && free(i1, j, k))
                    ++i1;
                int j1 = j + 1;
                const auto rowFree = [&](int jj, int kk)
                {
                    for (int ii = i; ii < i1; ++ii)
                        if (!free(ii, jj, kk))
                            return false;
                    return true;
                };
                while (j1 < dims.y() && rowFree(j1, k))
                    ++j1;
                int k1 = k + 1;
                const auto layerFree = [&](int kk)
                {
                    for (int jj = j; jj < j1; ++jj)
                        if (!rowFree(jj, kk))
                            return false;
                    return true;
                };
                while (k1 < dims.z() && layerFree(k1))
                    ++k1;
                for (int kk = k; kk < k1; ++kk)
                    for (int jj = j; jj < j1; ++jj)
                        for (int ii = i; ii < i1; ++ii)
                            taken[at(ii, jj, kk)] = 1;
                boxes.push_back({origin + Vec3(i, j, k) * cell, origin + Vec3(i1, j1, k1) * cell});
            }
    return boxes;
}

} // namespace auvplan::environment
