#include "coverage/Coverage.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace auvplan;
using namespace auvplan::coverage;
using environment::Cage;
using environment::NetShape;
using environment::Vec3;

namespace
{
constexpr double kPi = 3.14159265358979323846;

Cage cage(double radius = 10.0, double depth = 8.0)
{
    Cage c;
    c.center = Eigen::Vector2d(2.0, -1.0);
    c.radius = radius;
    c.depth = depth;
    c.netClearance = 0.5;
    return c;
}

CoverageSpec spec()
{
    CoverageSpec s;
    s.depthMin = 1.0;
    s.depthMax = 7.0;
    return s;
}
} // namespace

TEST(Coverage, DefaultsAreValidAndBadValuesNameTheirKey)
{
    EXPECT_EQ(CoverageSpec{}.validate(), "");
    CoverageSpec s;
    s.standoff = -1.0;
    EXPECT_EQ(s.validate().rfind("standoff:", 0), 0u) << s.validate();
    s = CoverageSpec{};
    s.depthMax = s.depthMin;
    EXPECT_EQ(s.validate().rfind("depth:", 0), 0u);
    s = CoverageSpec{};
    s.cameraRange = s.standoff;
    EXPECT_EQ(s.validate().rfind("camera_range:", 0), 0u);
    s = CoverageSpec{};
    s.maxIncidenceDeg = 95.0;
    EXPECT_EQ(s.validate().rfind("max_incidence_deg:", 0), 0u);
}

TEST(Coverage, TheGridCoversTheBandWithPatchesOfAboutTheirSize)
{
    const PatchGrid grid(cage(), spec());
    EXPECT_EQ(grid.rows(), 12); // 6 m in 0.5 m rows
    EXPECT_EQ(grid.azimuths(), static_cast<int>(std::lround(2 * kPi * 10.0 / 0.5)));
    EXPECT_NEAR(grid.depth(0), 1.25, 1e-12);
    EXPECT_NEAR(grid.depth(grid.size() - 1), 6.75, 1e-12);
    EXPECT_NEAR(grid.azimuth(grid.azimuths() - 1), 2 * kPi - 0.5 * grid.azimuthStep(), 1e-12);
}

TEST(Coverage, TheRigidNetsMaterialPointIsTheCylinders)
{
    const auto net = NetShape::rigid(cage());
    const auto wp = net->wallPoint(0.7, 3.2);
    EXPECT_NEAR(wp.position.x(), 2.0 + 10.0 * std::cos(0.7), 1e-12);
    EXPECT_NEAR(wp.position.y(), -1.0 + 10.0 * std::sin(0.7), 1e-12);
    EXPECT_NEAR(wp.position.z(), 3.2, 1e-12);
    EXPECT_NEAR(wp.inward.dot(Vec3(-std::cos(0.7), -std::sin(0.7), 0.0)), 1.0, 1e-12);
}

TEST(Coverage, ADeformedNetsNormalPointsInwardsAndFollowsTheStrips)
{
    Cage c = cage(10.0, 8.0);
    c.net = environment::NetSpec{};
    environment::NetFlow flow;
    flow.speed = 0.3;
    const auto net = NetShape::solve(c, flow);
    ASSERT_FALSE(net->isRigid());
    for (double a = 0.0; a < 2 * kPi; a += 0.4)
        for (double s = 0.5; s < 8.0; s += 1.5)
        {
            const auto wp = net->wallPoint(a, s);
            EXPECT_NEAR(wp.inward.norm(), 1.0, 1e-9);
            const Vec3 radial(wp.position.x() - 2.0, wp.position.y() + 1.0, 0.0);
            EXPECT_LT(wp.inward.dot(radial), 0.0) << a << " " << s;
        }
    // At the strips' own azimuths and nodes it is the node itself.
    const int k = 20;
    const double s = k * c.depth / net->segments();
    EXPECT_NEAR((net->wallPoint(0.0, s).position - net->wallNode(0, k)).norm(), 0.0, 1e-9);
    // The upstream wall (azimuth pi, the flow along +x) is pushed in at depth.
    EXPECT_GT(net->wallPoint(kPi, 7.5).position.x(), 2.0 - 10.0 + 0.1);
}

TEST(Coverage, AnEnvelopesWallPointIsItsSurfaceAtThatAzimuthAndDepth)
{
    Cage c = cage(10.0, 8.0);
    c.net = environment::NetSpec{};
    environment::NetFlow flow;
    flow.speed = 0.2;
    const auto low = NetShape::solve(c, flow);
    flow.speed = 0.3;
    const auto high = NetShape::solve(c, flow);
    const auto envelope = NetShape::envelope({low, high});
    for (double a = 0.1; a < 2 * kPi; a += 0.5)
        for (double s = 0.5; s < 7.5; s += 1.0)
        {
            const auto wp = envelope->wallPoint(a, s);
            EXPECT_NEAR(wp.position.z(), s, 1e-12);
            EXPECT_NEAR(std::hypot(wp.position.x() - 2.0, wp.position.y() + 1.0), envelope->wallRadius(a, s), 1e-9);
            EXPECT_NEAR(wp.inward.norm(), 1.0, 1e-9);
            const Vec3 radial(std::cos(a), std::sin(a), 0.0);
            EXPECT_LT(wp.inward.dot(radial), -0.5); // inwards, nearly horizontal
            // On the surface: the first-order distance there is (about) zero.
            EXPECT_NEAR(envelope->wallMargin(wp.position, 0.0) + c.netClearance, 0.0, 1e-6);
        }
}

TEST(Coverage, TheBottomsPatchesHaveAboutEqualAreasAndItsPointsLookUp)
{
    CoverageSpec s = spec();
    s.bottom = true;
    const Cage c = cage(10.0, 8.0);
    const PatchGrid grid(c, s);
    EXPECT_EQ(grid.wallSize(), PatchGrid(c, spec()).size());
    ASSERT_GT(grid.bottomSize(), 0);
    // Equal areas: the disk's area over the number of patches is about a patch's nominal area.
    EXPECT_NEAR(kPi * 100.0 / grid.bottomSize(), 0.25, 0.02);
    for (int k = grid.wallSize(); k < grid.size(); ++k)
    {
        EXPECT_TRUE(grid.isBottom(k));
        EXPECT_LT(grid.radius(k), 10.0);
        EXPECT_EQ(grid.depth(k), 8.0);
    }
    const auto rigid = NetShape::rigid(c);
    const auto bp = rigid->bottomPoint(1.0, 4.0);
    EXPECT_NEAR((bp.position - Vec3(2.0 + 4.0 * std::cos(1.0), -1.0 + 4.0 * std::sin(1.0), 8.0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(bp.inward.z(), -1.0, 1e-12);
    Cage d = c;
    d.net = environment::NetSpec{};
    environment::NetFlow flow;
    flow.speed = 0.3;
    const auto net = NetShape::solve(d, flow);
    for (double a = 0.2; a < 2 * kPi; a += 0.7)
        for (double r = 0.5; r < 10.0; r += 2.0)
        {
            const auto p = net->bottomPoint(a, r);
            EXPECT_LT(p.inward.z(), -0.5) << a << " " << r; // up, nearly
            EXPECT_NEAR(p.inward.norm(), 1.0, 1e-9);
            EXPECT_LT(p.position.z(), 8.0 + 1e-9); // the bottom lifts, never sinks
        }
    EXPECT_LT(net->bottomPoint(kPi, 9.5).position.z(), 8.0 - 0.02); // the upstream side lifts
}

TEST(Coverage, AViewCountsOnlyInTheFieldInTheBandAndAtLowIncidence)
{
    const CoverageSpec s = spec(); // standoff 1.5 +- 0.5, fov 60 x 45, incidence 30
    CameraPose camera;
    camera.position = Vec3(0.0, 0.0, 5.0);
    camera.axis = Vec3(1.0, 0.0, 0.0);
    const Vec3 inward(-1.0, 0.0, 0.0);
    // Straight ahead at the standoff.
    PatchView v = viewOf(camera, Vec3(1.5, 0.0, 5.0), inward, s);
    EXPECT_TRUE(v.counts);
    EXPECT_NEAR(v.standoff, 1.5, 1e-12);
    EXPECT_NEAR(v.incidence, 0.0, 1e-12);
    // 25 degrees to the side: in the field (30) and under the incidence limit.
    v = viewOf(camera, Vec3(1.5, 1.5 * std::tan(25 * kPi / 180), 5.0), inward, s);
    EXPECT_TRUE(v.counts);
    EXPECT_NEAR(v.incidence, 25 * kPi / 180, 1e-9);
    // 25 degrees up: outside the vertical field (22.5).
    v = viewOf(camera, Vec3(1.5, 0.0, 5.0 - 1.5 * std::tan(25 * kPi / 180)), inward, s);
    EXPECT_FALSE(v.inFrame);
    EXPECT_FALSE(v.counts);
    // Too far (outside the band, inside the range).
    v = viewOf(camera, Vec3(2.2, 0.0, 5.0), inward, s);
    EXPECT_TRUE(v.inFrame);
    EXPECT_FALSE(v.counts);
    // A net tilted 40 degrees from the line of sight: incidence too large.
    const Vec3 tilted(-std::cos(40 * kPi / 180), std::sin(40 * kPi / 180), 0.0);
    v = viewOf(camera, Vec3(1.5, 0.0, 5.0), tilted, s);
    EXPECT_TRUE(v.inFrame);
    EXPECT_NEAR(v.incidence, 40 * kPi / 180, 1e-9);
    EXPECT_FALSE(v.counts);
    // Behind the camera, or the net's back: nothing.
    EXPECT_FALSE(viewOf(camera, Vec3(-1.5, 0.0, 5.0), -inward, s).inFrame);
    EXPECT_FALSE(viewOf(camera, Vec3(1.5, 0.0, 5.0), -inward, s).inFrame);
}

TEST(Coverage, AFrameRecordsItsPatchesAndOcclusionKeepsThemUnseen)
{
    const Cage c = cage();
    const auto net = NetShape::rigid(c);
    const CoverageSpec s = spec();
    CoverageMap map(PatchGrid(c, s), s);
    const CameraPose camera = facingNet(*net, Vec3(2.0 + 8.5, -1.0, 4.0)); // azimuth 0, 1.5 m from the net
    EXPECT_NEAR(camera.axis.x(), 1.0, 1e-12);
    map.observe(3.0, camera, *net, [](const Vec3 &, const Vec3 &) { return Gap::Fish; });
    EXPECT_EQ(map.seen(), 0);
    int blocked = 0;
    for (const PatchRecord &p : map.patches())
        blocked += p.blockedByFish > 0;
    EXPECT_GT(blocked, 0);
    map.observe(4.0, camera, *net, {});
    // The footprint: 2 x 1.5 tan 30 = 1.73 m wide (about 3 patches), 2 x 1.5 tan 22.5 = 1.24 m high (2 rows).
    EXPECT_GE(map.seen(), 4);
    EXPECT_LE(map.seen(), 12);
    for (int k = 0; k < map.grid().size(); ++k)
    {
        const PatchRecord &p = map.patches()[static_cast<std::size_t>(k)];
        if (!p.seen())
            continue;
        EXPECT_EQ(p.firstSeen, 4.0);
        EXPECT_LE(std::abs(p.bestStandoff - 1.5), 0.5);
        EXPECT_LE(p.bestIncidence, 30 * kPi / 180);
        EXPECT_NEAR(map.grid().depth(k), 4.0, 0.7);
        EXPECT_EQ(map.gap(k), Gap::None);
    }
    // A patch that was blocked and never seen has the blocker as its gap.
    bool fishGap = false;
    for (int k = 0; k < map.grid().size(); ++k)
        fishGap = fishGap || map.gap(k) == Gap::Fish;
    EXPECT_TRUE(fishGap || map.seen() == blocked);
}

TEST(Coverage, TheLawnmowerCoversTheRigidNetAndTheNaiveCirclesToo)
{
    const Cage c = cage(8.0, 6.0);
    const auto net = NetShape::rigid(c);
    CoverageSpec s;
    s.depthMin = 1.0;
    s.depthMax = 5.0;
    for (const Pattern pattern : {Pattern::Lawnmower, Pattern::Circles})
    {
        s.pattern = pattern;
        const auto runs = planSweep(
            *net, s, Sector{}, Vec3(2.0, -1.0, 1.0), [](const Vec3 &) { return true; },
            [](const Vec3 &, const Vec3 &) { return true; });
        ASSERT_EQ(runs.size(), 1u) << toString(pattern);
        CoverageMap map(PatchGrid(c, s), s);
        double t = 0.0;
        for (std::size_t k = 0; k < runs[0].size(); ++k)
        {
            const SweepPoint &p = runs[0][k];
            if (k > 0)
            {
                EXPECT_LE((p.position - runs[0][k - 1].position).norm(), 0.5 + 1e-9);
            }
            // Every point at the standoff from the net.
            EXPECT_NEAR(c.radius - std::hypot(p.position.x() - 2.0, p.position.y() + 1.0), 1.5, 1e-9);
            map.observe(t += 1.0, facingNet(*net, p.position), *net, {});
        }
        EXPECT_GE(map.fraction(), 0.99) << toString(pattern);
    }
}

TEST(Coverage, TheSweepIsCutWhereTheVehicleMayNotBeAndSplitsBySector)
{
    const Cage c = cage(8.0, 6.0);
    const auto net = NetShape::rigid(c);
    CoverageSpec s;
    s.depthMin = 1.0;
    s.depthMax = 5.0;
    // Not below 3 m: every pass is cut in two.
    const auto runs = planSweep(
        *net, s, sectorOf(1, 2), Vec3(2.0, -1.0, 1.0), [](const Vec3 &p) { return p.z() < 3.0; },
        [](const Vec3 &, const Vec3 &) { return true; });
    ASSERT_GT(runs.size(), 2u);
    for (const auto &run : runs)
        for (const SweepPoint &p : run)
        {
            EXPECT_LT(p.position.z(), 3.0);
            EXPECT_GE(p.azimuth, kPi - 1e-9); // the second half
            EXPECT_LE(p.azimuth, 2 * kPi + 1e-9);
        }
    EXPECT_NEAR(sectorOf(2, 3).from, 4 * kPi / 3, 1e-12);
    EXPECT_NEAR(sectorOf(2, 3).to, 2 * kPi, 1e-12);
}
