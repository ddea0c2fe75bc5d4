#include "assets/FarmMeshes.h"

#include <algorithm>
#include <cmath>

namespace auvplan::assets
{
using environment::TriangleMesh;
using environment::Vec3;

namespace
{
constexpr double kPi = 3.14159265358979323846;

/// Adds the quad a-b-c-d (counter-clockwise seen from outside) as two triangles.
void quad(TriangleMesh &mesh, int a, int b, int c, int d)
{
    mesh.triangles.push_back({a, b, c});
    mesh.triangles.push_back({a, c, d});
}

/// A closed prism: the polygon @p outline (x, y, counter-clockwise seen from -z, i.e. from
/// above the water in NED) extruded from z0 (top) to z1 (bottom), as a fan-capped solid.
void prism(TriangleMesh &mesh, const std::vector<Eigen::Vector2d> &outline, double z0, double z1)
{
    const int base = static_cast<int>(mesh.vertices.size());
    const int n = static_cast<int>(outline.size());
    for (const auto &p : outline)
        mesh.vertices.emplace_back(p.x(), p.y(), z0);
    for (const auto &p : outline)
        mesh.vertices.emplace_back(p.x(), p.y(), z1);
    for (int i = 0; i < n; ++i)
    {
        const int j = (i + 1) % n;
        quad(mesh, base + i, base + n + i, base + n + j, base + j);
    }
    for (int i = 1; i + 1 < n; ++i)
    {
        mesh.triangles.push_back({base, base + i + 1, base + i});
        mesh.triangles.push_back({base + n, base + n + i, base + n + i + 1});
    }
}
} // namespace

TriangleMesh collarRing(double ringRadius, double pipeRadius, double centreDepth, int around, int aroundPipe)
{
    TriangleMesh mesh;
    around = std::max(3, around);
    aroundPipe = std::max(3, aroundPipe);
    for (int i = 0; i < around; ++i)
    {
        const double u = 2.0 * kPi * i / around;
        for (int j = 0; j < aroundPipe; ++j)
        {
            const double v = 2.0 * kPi * j / aroundPipe;
            const double r = ringRadius + pipeRadius * std::cos(v);
            mesh.vertices.emplace_back(r * std::cos(u), r * std::sin(u), centreDepth + pipeRadius * std::sin(v));
        }
    }
    const auto at = [&](int i, int j) { return (i % around) * aroundPipe + (j % aroundPipe); };
    for (int i = 0; i < around; ++i)
        for (int j = 0; j < aroundPipe; ++j)
            quad(mesh, at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
    return mesh;
}

TriangleMesh feedBarge(double length, double beam, double draft, double freeboard, double chamfer)
{
    TriangleMesh mesh;
    // The hull: a section (y, z) with chamfered bottom corners, extruded along x; a pointed
    // bow is left out (a barge is moored, its shape matters as an obstacle only).
    const double hx = 0.5 * length, hy = 0.5 * beam;
    const double c = std::clamp(chamfer, 0.0, std::min(hy, draft) * 0.9);
    const std::vector<Eigen::Vector2d> section{{-hy, -freeboard}, {hy, -freeboard}, {hy, draft - c},
                                               {hy - c, draft},   {-hy + c, draft}, {-hy, draft - c}};
    const int n = static_cast<int>(section.size());
    for (const double x : {-hx, hx})
        for (const auto &p : section)
            mesh.vertices.emplace_back(x, p.x(), p.y());
    for (int i = 0; i < n; ++i)
    {
        const int j = (i + 1) % n;
        quad(mesh, i, j, n + j, n + i);
    }
    for (int i = 1; i + 1 < n; ++i)
    {
        mesh.triangles.push_back({0, i + 1, i});
        mesh.triangles.push_back({n, n + i, n + i + 1});
    }
    // The deckhouse: a separate closed shell standing on the deck (touching is fine: each
    // shell is a solid of its own).
    const double dz = -freeboard;
    prism(mesh, {{-0.45 * hx, -0.6 * hy}, {0.15 * hx, -0.6 * hy}, {0.15 * hx, 0.6 * hy}, {-0.45 * hx, 0.6 * hy}},
          dz - 3.0, dz);
    return mesh;
}

bool siteOccupied(const Vec3 &p, double seabedDepth, double ripple)
{
    const double floor = seabedDepth + 2.0 * std::sin(p.x() / 15.0) * std::cos(p.y() / 11.0) +
                         ripple * std::sin(1.9 * p.x() + 0.7 * p.y()) * std::cos(1.3 * p.y());
    if (p.z() >= floor)
        return true;
    for (const double sx : {-22.0, 22.0})
        for (const double sy : {-22.0, 22.0})
            if (std::abs(p.x() - sx) <= 1.5 && std::abs(p.y() - sy) <= 1.5 && p.z() >= floor - 2.0)
                return true;
    return std::abs(p.x() + 6.0) <= 6.0 && std::abs(p.y() - 14.0) <= 0.5 && p.z() >= floor - 1.0;
}

TriangleMesh boxMesh(const Vec3 &min, const Vec3 &max, int split)
{
    TriangleMesh mesh;
    split = std::max(1, split);
    // Each face a grid of (split + 1)^2 vertices; shared edges are welded by position below.
    std::vector<std::pair<Vec3, int>> index;
    const auto vertex = [&](const Vec3 &p)
    {
        for (const auto &[q, i] : index)
            if ((q - p).squaredNorm() < 1e-24)
                return i;
        const int i = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back(p);
        index.emplace_back(p, i);
        return i;
    };
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
        {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            const auto corner = [&](int a, int b)
            {
                Vec3 p;
                p[axis] = side ? max[axis] : min[axis];
                p[u] = min[u] + (max[u] - min[u]) * a / split;
                p[v] = min[v] + (max[v] - min[v]) * b / split;
                return vertex(p);
            };
            for (int a = 0; a < split; ++a)
                for (int b = 0; b < split; ++b)
                {
                    const int p00 = corner(a, b), p10 = corner(a + 1, b), p11 = corner(a + 1, b + 1),
                              p01 = corner(a, b + 1);
                    // Outward normal along +axis for side 1: u x v = axis.
                    if (side)
                        quad(mesh, p00, p10, p11, p01);
                    else
                        quad(mesh, p00, p01, p11, p10);
                }
        }
    return mesh;
}

} // namespace auvplan::assets
