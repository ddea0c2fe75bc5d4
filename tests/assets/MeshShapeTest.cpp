// Mesh solids: signed distance and segment distance against closed forms, the solid check,
// and the NMPC's box cover.
#include "environment/MeshShape.h"

#include "assets/FarmMeshes.h"
#include "environment/World.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace auvplan::environment
{
namespace
{
Vec3 randomIn(std::mt19937 &rng, const Vec3 &lo, const Vec3 &hi)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    return lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
}

TEST(MeshShape, BoxMeshDistanceMatchesTheBoxClosedForm)
{
    const Box box{Vec3(1, -2, 0.5), Vec3(4, 1, 2.5)};
    const auto shape = MeshShape::create(assets::boxMesh(box.min, box.max, 3));
    EXPECT_NEAR(shape->volume(), 3.0 * 3.0 * 2.0, 1e-9);
    std::mt19937 rng(7);
    int inside = 0;
    for (int i = 0; i < 3000; ++i)
    {
        const Vec3 p = randomIn(rng, Vec3(-2, -5, -2), Vec3(7, 4, 5));
        const double expected = signedDistance(box, p);
        inside += expected < 0.0;
        ASSERT_NEAR(shape->signedDistance(p), expected, 1e-9) << p.transpose();
    }
    EXPECT_GT(inside, 50); // the sign inside is exercised, not only outside
}

TEST(MeshShape, SegmentDistanceIsExactOutsideAndNonPositiveThrough)
{
    const Box box{Vec3(0, 0, 0), Vec3(2, 1, 1)};
    const auto shape = MeshShape::create(assets::boxMesh(box.min, box.max));
    std::mt19937 rng(11);
    int crossing = 0;
    for (int i = 0; i < 1000; ++i)
    {
        const Vec3 a = randomIn(rng, Vec3(-3, -3, -3), Vec3(5, 4, 4));
        const Vec3 b = randomIn(rng, Vec3(-3, -3, -3), Vec3(5, 4, 4));
        const double expected = segmentDistance(box, a, b);
        const double got = shape->segmentDistance(a, b);
        if (expected > 0.0)
        {
            ASSERT_NEAR(got, expected, 1e-5) << a.transpose() << " -> " << b.transpose();
        }
        else
        {
            ++crossing;
            ASSERT_LE(got, 1e-9);
        }
    }
    EXPECT_GT(crossing, 20);
}

TEST(MeshShape, CollarDistanceIsWithinTheTessellationOfTheTorus)
{
    const double R = 12.0, r = 0.25;
    const int around = 192, pipe = 24;
    const auto shape = MeshShape::create(assets::collarRing(R, r, 0.0, around, pipe));
    // Flat facets sit inside the true torus by at most the sagitta of each direction.
    const double sagitta =
        (R + r) * (1.0 - std::cos(3.14159265358979 / around)) + r * (1.0 - std::cos(3.14159265358979 / pipe));
    std::mt19937 rng(3);
    for (int i = 0; i < 2000; ++i)
    {
        const Vec3 p = randomIn(rng, Vec3(-14, -14, -2), Vec3(14, 14, 2));
        const double radial = std::hypot(p.x(), p.y()) - R;
        const double exact = std::hypot(radial, p.z()) - r;
        ASSERT_NEAR(shape->signedDistance(p), exact, sagitta + 1e-9) << p.transpose();
    }
}

TEST(MakeSolid, OrientsShellsOutwardsAndRefusesOpenOrNonManifoldMeshes)
{
    TriangleMesh cube = assets::boxMesh(Vec3::Zero(), Vec3::Ones());
    // Flip one triangle and turn the whole of a second copy inside out: both are mended.
    TriangleMesh flipped = cube;
    std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
    EXPECT_EQ(makeSolid(flipped), "");
    EXPECT_NEAR(MeshShape::create(flipped)->volume(), 1.0, 1e-12);
    TriangleMesh inverted = cube;
    for (auto &t : inverted.triangles)
        std::swap(t[1], t[2]);
    EXPECT_EQ(makeSolid(inverted), "");
    EXPECT_NEAR(MeshShape::create(inverted)->volume(), 1.0, 1e-12);
    EXPECT_LT(MeshShape::create(inverted)->signedDistance(Vec3(0.5, 0.5, 0.5)), 0.0);

    TriangleMesh open = cube;
    open.triangles.pop_back();
    EXPECT_NE(makeSolid(open).find("is not closed"), std::string::npos) << makeSolid(open);
    EXPECT_THROW(MeshShape::create(open), std::invalid_argument);

    TriangleMesh fin = cube; // a third triangle on an edge of the cube
    fin.vertices.emplace_back(0.5, -1.0, 0.0);
    fin.triangles.push_back({fin.triangles[0][0], fin.triangles[0][1], static_cast<int>(fin.vertices.size()) - 1});
    EXPECT_NE(makeSolid(fin).find("not manifold"), std::string::npos) << makeSolid(fin);

    TriangleMesh flat = cube;
    flat.vertices.emplace_back(flat.vertices[0]);
    flat.triangles.push_back({0, 1, 1});
    EXPECT_NE(makeSolid(flat).find("degenerate"), std::string::npos) << makeSolid(flat);

    EXPECT_EQ(makeSolid(*std::make_unique<TriangleMesh>()), "has no triangles");
    TriangleMesh badIndex = cube;
    badIndex.triangles[0][0] = 99;
    EXPECT_NE(makeSolid(badIndex).find("out of range"), std::string::npos);
}

TEST(MeshShape, CoverContainsTheSolidAndStaysNearIt)
{
    const auto shape = MeshShape::create(assets::feedBarge());
    const auto &cover = shape->cover();
    ASSERT_FALSE(cover.empty());
    const auto inCover = [&](const Vec3 &p)
    {
        for (const Box &b : cover)
            if (b.min.x() <= p.x() && p.x() <= b.max.x() && b.min.y() <= p.y() && p.y() <= b.max.y() &&
                b.min.z() <= p.z() && p.z() <= b.max.z())
                return true;
        return false;
    };
    std::mt19937 rng(5);
    const Aabb around = shape->bounds().inflated(1.0);
    int solid = 0;
    const double h = shape->coverResolution();
    EXPECT_DOUBLE_EQ(h, MeshShape::kCoverResolution);
    for (int i = 0; i < 4000; ++i)
    {
        const Vec3 p = randomIn(rng, around.min, around.max);
        const double sd = shape->signedDistance(p);
        if (sd <= 0.0)
        {
            ++solid;
            ASSERT_TRUE(inCover(p)) << "a point of the solid outside the cover: " << p.transpose();
        }
        if (inCover(p))
        {
            ASSERT_LE(sd, std::sqrt(3.0) * h + 1e-9) << "the cover reaches too far: " << p.transpose();
        }
    }
    EXPECT_GT(solid, 200);
    // Merged: far fewer boxes than cells.
    const Vec3 size = shape->bounds().max - shape->bounds().min;
    EXPECT_LT(static_cast<double>(cover.size()), size.prod() / (h * h * h) / 20.0);
}

TEST(MeshShape, AVeryLargeMeshGetsACoarserCoverNotAHugeGrid)
{
    // 2 km x 2 km x 40 m at 0.2 m would be 2e10 cells: the cover's cells grow instead.
    const auto shape = MeshShape::create(assets::boxMesh(Vec3(-1000, -1000, 0), Vec3(1000, 1000, 40), 4));
    EXPECT_GT(shape->coverResolution(), MeshShape::kCoverResolution);
    const Vec3 size = shape->bounds().max - shape->bounds().min;
    EXPECT_LE(((size.array() + 2.0 * shape->coverResolution()) / shape->coverResolution()).ceil().prod(),
              MeshShape::kMaxCoverCells);
    // Still a cover: points of the solid are in it.
    std::mt19937 rng(2);
    for (int i = 0; i < 200; ++i)
    {
        const Vec3 p = randomIn(rng, Vec3(-1000, -1000, 0), Vec3(1000, 1000, 40));
        bool in = false;
        for (const Box &b : shape->cover())
            in = in || ((p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all());
        ASSERT_TRUE(in) << p.transpose();
    }
}

TEST(MergeOccupiedCells, BoxesAreExactlyTheOccupiedCells)
{
    const Eigen::Vector3i dims(7, 5, 4);
    std::vector<unsigned char> occupied(static_cast<std::size_t>(dims.prod()), 0);
    std::mt19937 rng(9);
    for (auto &c : occupied)
        c = static_cast<unsigned char>(rng() % 3 == 0);
    const auto boxes = mergeOccupiedCells(occupied, dims, Vec3(1, 2, 3), 0.5);
    std::vector<int> covered(occupied.size(), 0);
    for (const Box &b : boxes)
    {
        const Eigen::Vector3i lo = ((b.min - Vec3(1, 2, 3)) / 0.5).array().round().cast<int>();
        const Eigen::Vector3i hi = ((b.max - Vec3(1, 2, 3)) / 0.5).array().round().cast<int>();
        for (int k = lo.z(); k < hi.z(); ++k)
            for (int j = lo.y(); j < hi.y(); ++j)
                for (int i = lo.x(); i < hi.x(); ++i)
                    ++covered[static_cast<std::size_t>(i + dims.x() * (j + dims.y() * k))];
    }
    for (std::size_t i = 0; i < occupied.size(); ++i)
        ASSERT_EQ(covered[i], occupied[i]) << "cell " << i;
}

TEST(WorldWithMeshes, ClearanceAndMotionChecksSeeTheMeshAndTheMap)
{
    WorldDescription d;
    d.bounds = {Vec3(-20, -20, -5), Vec3(20, 20, 10)};
    MeshObstacle barge;
    barge.file = "barge";
    barge.shape = MeshShape::create(assets::feedBarge());
    d.meshes.push_back(barge);
    d.mapBoxes.push_back({Vec3(-15, -15, 8), Vec3(15, 15, 10)}); // a seabed slab
    const World world(std::move(d));
    // Beside the hull, 2 m from its side (y = 6) at 1 m depth.
    const ClearanceResult c = world.clearance(Vec3(0, 8, 1), 0.5);
    EXPECT_EQ(c.kind, ContactKind::Mesh);
    EXPECT_NEAR(c.clearance, 2.0 - 0.5, 1e-9);
    // Under the keel (draft 2.5) and above the seabed (z = 8): 1.5 m to the hull, 4 m to the map.
    const ClearanceResult under = world.clearance(Vec3(0, 0, 4), 0.5);
    EXPECT_EQ(under.kind, ContactKind::Mesh);
    EXPECT_NEAR(under.clearance, 1.5 - 0.5, 1e-9);
    const ClearanceResult deep = world.clearance(Vec3(18, 18, 7.5), 0.25);
    EXPECT_EQ(deep.kind, ContactKind::Bounds);
    EXPECT_EQ(world.clearance(Vec3(0, 0, 7.5), 0.25).kind, ContactKind::MapCell);
    EXPECT_NEAR(world.clearance(Vec3(0, 0, 7.5), 0.25).clearance, 0.25, 1e-9);
    // Inside the hull: negative.
    EXPECT_LT(world.clearance(Vec3(0, 0, 1), 0.5).clearance, -1.0);
    // A segment under the keel is free; one through the hull is not; its clearance is < 0.
    EXPECT_TRUE(world.segmentIsFree(Vec3(-15, 0, 4.5), Vec3(15, 0, 4.5), 0.5, 0.5));
    EXPECT_FALSE(world.segmentIsFree(Vec3(0, -10, 1), Vec3(0, 10, 1), 0.5));
    EXPECT_LT(world.segmentClearance(Vec3(0, -10, 1), Vec3(0, 10, 1), 0.5).clearance, 0.0);
    EXPECT_FALSE(world.segmentIsFree(Vec3(0, -10, 7.9), Vec3(0, 10, 7.9), 0.5));
    EXPECT_TRUE(world.hasStaticObstacles());
    // The NMPC's boxes: the barge's cover and the slab.
    std::vector<int> near;
    world.coverBoxesNear({Vec3(-1, 5.5, 0), Vec3(1, 7, 2)}, near);
    EXPECT_FALSE(near.empty());
    world.coverBoxesNear({Vec3(-1, 10, 0), Vec3(1, 11, 2)}, near);
    EXPECT_TRUE(near.empty());
}
} // namespace
} // namespace auvplan::environment
