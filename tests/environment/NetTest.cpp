// The deforming net (Net.h): Loland's coefficients, the strip balance against its small-deflection
// closed form, the shape's direction of travel, the queries against the mesh, the envelope and
// the inscribed cylinder the NLP keeps to, and the world that measures against it.
#include "environment/Net.h"

#include "environment/World.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

namespace auvplan::environment
{
namespace
{
Cage netCage(double radius = 20.0, double depth = 15.0, double weight = 40000.0, double solidity = 0.25)
{
    Cage cage;
    cage.center = Eigen::Vector2d(3.0, -2.0);
    cage.radius = radius;
    cage.depth = depth;
    cage.netClearance = 1.0;
    cage.net = NetSpec{solidity, weight};
    return cage;
}

/// @p cage with the mechanical model: Loland's loads as they are (the default is full_scale).
Cage mechanical(Cage cage)
{
    cage.net->calibration = NetCalibration::Mechanical;
    return cage;
}

NetFlow flowAlongX(double speed)
{
    NetFlow f;
    f.direction = Eigen::Vector2d(1.0, 0.0);
    f.speed = speed;
    return f;
}

Vec3 atAzimuth(const Cage &cage, double azimuthDeg, double rho, double depth)
{
    const double a = azimuthDeg * M_PI / 180.0;
    return Vec3(cage.center.x() + rho * std::cos(a), cage.center.y() + rho * std::sin(a), depth);
}

/// Exact distance from p to the triangle abc (the closest point by its Voronoi regions).
double triangleDistance(const Vec3 &p, const Vec3 &a, const Vec3 &b, const Vec3 &c)
{
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0)
        return ap.norm();
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3)
        return bp.norm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0)
        return (p - (a + d1 / (d1 - d3) * ab)).norm();
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6)
        return cp.norm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0)
        return (p - (a + d2 / (d2 - d6) * ac)).norm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
    const double denom = 1.0 / (va + vb + vc);
    return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

/// Distance from p to the wall mesh (every quad as two triangles): the brute force.
double meshDistance(const NetShape &shape, const Vec3 &p)
{
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < shape.strips(); ++j)
    {
        const int jn = (j + 1) % shape.strips();
        for (int k = 0; k < shape.segments(); ++k)
        {
            const Vec3 &a = shape.wallNode(j, k), &b = shape.wallNode(jn, k);
            const Vec3 &c = shape.wallNode(j, k + 1), &d = shape.wallNode(jn, k + 1);
            best = std::min({best, triangleDistance(p, a, b, d), triangleDistance(p, a, d, c)});
        }
    }
    return best;
}
} // namespace

TEST(Net, LolandCoefficientsAreThePublishedPolynomials)
{
    // Sn = 0.25 by hand: -0.04 + 0.33/4 + 6.54/16 - 4.88/64 = 0.375; lift -0.0125 + 2.3/16 - 1.76/64.
    EXPECT_NEAR(lolandDrag(0.25, 0.0), 0.415, 1e-12);
    EXPECT_NEAR(lolandDrag(0.25, M_PI / 2), 0.04, 1e-12);
    EXPECT_NEAR(lolandDrag(0.25, M_PI / 3), 0.04 + 0.375 * 0.5, 1e-12);
    EXPECT_NEAR(lolandLift(0.25, M_PI / 4), 0.10375, 1e-12);
    EXPECT_NEAR(lolandLift(0.25, 0.0), 0.0, 1e-15);
    EXPECT_NEAR(netFlowReduction(0.25), 1.0 - 0.46 * 0.415, 1e-12); // 0.809: Gao et al. use 0.8
}

TEST(Net, StillWaterGivesBackTheRigidCylinderExactly)
{
    const Cage cage = netCage();
    const auto still = NetShape::solve(cage, flowAlongX(0.0));
    ASSERT_TRUE(still->isRigid());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-25.0, 25.0), z(0.0, 18.0);
    for (int i = 0; i < 200; ++i)
    {
        const Vec3 p(u(rng), u(rng), z(rng));
        EXPECT_EQ(still->wallMargin(p, 0.5), cageWallMargin(cage, p, 0.5));
        EXPECT_EQ(still->bottomMargin(p, 0.5), cageBottomMargin(cage, p, 0.5));
    }
    EXPECT_EQ(still->volumeLoss(), 0.0);
    const LocalCage whole = still->inscribed(Vec3(0, 0, 5), std::numeric_limits<double>::infinity());
    EXPECT_EQ(whole.radius, cage.radius);
    EXPECT_EQ(whole.bottom, cage.depth);
    // And a world with a net but no current is the rigid world.
    WorldDescription d;
    d.bounds = {Vec3(-30, -30, 0), Vec3(30, 30, 20)};
    d.cage = cage;
    const World world(d);
    EXPECT_FALSE(world.netDeforms());
    EXPECT_TRUE(world.netShape()->isRigid());
}

// The full-scale figures (aquaculture.md): about 20 % at 0.13 m/s and 40 % at 0.35 m/s (Lader et
// al. 2008), about 40 % above 0.5 m/s (Klebert et al. 2014), within 5 percentage points, on the
// cage the calibration is referred to (157 m circumference, 15 m deep, Sn 0.25, 40 kN). The
// mechanical model alone misses the first two by more than 15 points.
TEST(Net, TheFullScaleCalibrationGivesThePublishedVolumeLosses)
{
    Cage cage = netCage(25.0, 15.0, 40000.0, 0.25);
    cage.net->calibration = NetCalibration::FullScale;
    Cage mechanical = cage;
    mechanical.net->calibration = NetCalibration::Mechanical;
    for (const auto &[speed, published] :
         {std::pair{0.13, 0.20}, std::pair{0.35, 0.40}, std::pair{0.5, 0.40}, std::pair{0.75, 0.40}})
    {
        const auto shape = NetShape::solve(cage, flowAlongX(speed));
        EXPECT_NEAR(shape->volumeLoss(), published, 0.05) << speed << " m/s";
        // What the planners keep to (the tables) is no more than the mesh's volume.
        EXPECT_LE(shape->tableVolume(90, 0.5), shape->volume() * 1.02) << speed << " m/s";
        if (speed < 0.4)
        {
            EXPECT_LT(NetShape::solve(mechanical, flowAlongX(speed))->volumeLoss(), published - 0.15) << speed;
        }
    }
    // The mechanical model's loads are Loland's as they are.
    const auto plain = NetShape::solve(mechanical, flowAlongX(0.35));
    EXPECT_EQ(plain->loadFactor(), 1.0);
    EXPECT_FALSE(plain->calibrationLimited());
    // Still water is the rigid cylinder whatever the calibration.
    EXPECT_TRUE(NetShape::solve(cage, flowAlongX(0.0))->isRigid());
    EXPECT_EQ(NetShape::solve(cage, flowAlongX(0.0))->volumeLoss(), 0.0);
}

// The calibrated loss is L_inf (1 - exp(-Q / Q0)) for any weight, solidity and current profile:
// the root the solver finds is the curve's value within its tolerance, a heavier weight or a
// lighter net loses less, and the shape is still the model's (upstream wall in, bottom up,
// every strip its length). In a deep, light cage the curve would take the upstream wall past
// the axis: the loads are then scaled only as far as keeps every strip half its radius out.
TEST(Net, TheFullScaleLossFollowsTheLoadRatioUnlessTheWallWouldPassHalfItsRadius)
{
    const auto profile = [](double depth) { return depth < 10.0 ? 1.0 - 0.03 * depth : 0.7; };
    double previous = 1.0;
    for (const double weight : {40000.0, 80000.0, 160000.0, 320000.0})
    {
        Cage cage = netCage(25.0, 15.0, weight, 0.2);
        cage.net->calibration = NetCalibration::FullScale;
        NetFlow flow = flowAlongX(0.25);
        flow.factor = profile;
        const auto shape = NetShape::solve(cage, flow);
        ASSERT_FALSE(shape->calibrationLimited()) << weight << " N";
        const double expected = fullScaleVolumeLoss(netLoadRatio(cage, flow));
        EXPECT_NEAR(shape->volumeLoss(), expected, 2e-4 * expected) << weight << " N";
        EXPECT_LT(shape->volumeLoss(), previous) << weight << " N";
        previous = shape->volumeLoss();
        EXPECT_GE(shape->narrowestShare(), kFullScaleNarrowest);
        // Upstream (azimuth 180 degrees about the cage's centre) in, downstream out, the bottom up.
        EXPECT_LT(shape->wallRadius(M_PI, 8.0), cage.radius);
        EXPECT_GT(shape->wallRadius(0.0, 8.0), cage.radius);
        EXPECT_LT(shape->bottomDepth(cage.center.x(), cage.center.y()), cage.depth);
        for (int j = 0; j < shape->strips(); j += 9)
        {
            double length = 0.0;
            for (int k = 0; k < shape->segments(); ++k)
                length += (shape->wallNode(j, k + 1) - shape->wallNode(j, k)).norm();
            EXPECT_NEAR(length, cage.depth, 1e-9);
        }
    }
    Cage light = netCage(25.0, 15.0, 80000.0, 0.15);
    Cage dense = netCage(25.0, 15.0, 80000.0, 0.3);
    light.net->calibration = dense.net->calibration = NetCalibration::FullScale;
    EXPECT_LT(NetShape::solve(light, flowAlongX(0.2))->volumeLoss(),
              NetShape::solve(dense, flowAlongX(0.2))->volumeLoss());

    // 18 m in radius, 22 m deep, 0.25 m/s: the curve asks about 37 %, which the model reaches only
    // with the upstream wall past the axis; held at half the radius, it loses less.
    Cage deep = netCage(18.0, 22.0, 40000.0, 0.25);
    deep.net->calibration = NetCalibration::FullScale;
    const auto held = NetShape::solve(deep, flowAlongX(0.25));
    EXPECT_TRUE(held->calibrationLimited());
    EXPECT_GE(held->narrowestShare(), kFullScaleNarrowest);
    EXPECT_LT(held->narrowestShare(), kFullScaleNarrowest + 0.01);
    EXPECT_LT(held->volumeLoss(), fullScaleVolumeLoss(netLoadRatio(deep, flowAlongX(0.25))) - 0.1);
    EXPECT_GT(held->wallRadius(M_PI, 8.0), 0.5 * deep.radius - 0.05);
    // Held at the limit, the loads k U^2 are the same at every speed, so is the shape: an envelope
    // of speeds sampled 5 mm/s apart then holds the shape at any speed between them. (A search in
    // ln k from each speed's own k moved its nodes by 2-4 mm from speed to speed.)
    for (const double speed : {0.2512, 0.3, 0.4377})
    {
        const auto again = NetShape::solve(deep, flowAlongX(speed));
        ASSERT_TRUE(again->calibrationLimited()) << speed;
        EXPECT_LT(again->maxNodeDistance(*held), 1e-9) << speed;
        EXPECT_NEAR(again->loadFactor() * speed * speed, held->loadFactor() * 0.25 * 0.25, 1e-12) << speed;
        // So a cache may hand the shape it has to solve() (gusts ask a shape for every mm/s):
        // where the limit binds it comes back as it is, the shape a solve gives.
        EXPECT_EQ(NetShape::solve(deep, flowAlongX(speed), {}, held).get(), held.get()) << speed;
    }
    // Where the curve asks less than the limited loss, the hint is no answer: a solve.
    const auto weak = NetShape::solve(deep, flowAlongX(0.03), {}, held);
    EXPECT_NE(weak.get(), held.get());
    EXPECT_FALSE(weak->calibrationLimited());
    EXPECT_LT(weak->volumeLoss(), held->volumeLoss());

    // The curve: 20 % of the reference cage at 0.13 m/s by construction, never past L_inf.
    EXPECT_NEAR(fullScaleVolumeLoss(fullScaleLoadRatioScale() * std::log(2.0)), 0.20, 1e-12);
    EXPECT_LT(fullScaleVolumeLoss(1e3), kFullScaleMaxLoss + 1e-12);
    EXPECT_EQ(fullScaleVolumeLoss(0.0), 0.0);
}

TEST(Net, AStripInWeakCurrentMatchesTheSmallDeflectionClosedForm)
{
    // At small deflection the upstream strip's tilt is tan a(s) = (f (H - s) + D_b) / w, with
    // f = rho U^2 / 2 C_D(0) b per metre and D_b the bottom's share of drag, so that the ring
    // moves delta = f H^2 / (2 w) + D_b H / w downstream.
    const Cage cage = mechanical(netCage(20.0, 15.0, 40000.0));
    const double U = 0.03;
    const auto shape = NetShape::solve(cage, flowAlongX(U));
    const int K = shape->strips();
    const double b = 2 * M_PI * cage.radius / K, w = 40000.0 / K, q = 0.5 * 1025.0 * U * U;
    const double f = q * lolandDrag(0.25, 0.0) * b;
    const double r = netFlowReduction(0.25);
    const double Db = q * r * r * 0.04 * M_PI * cage.radius * cage.radius / K;
    const double H = cage.depth;
    const double expected = f * H * H / (2 * w) + Db * H / w;
    const int upstream = K / 2; // azimuth 180 degrees: the flow is along +x
    const double moved = shape->wallNode(upstream, shape->segments()).x() - shape->wallNode(upstream, 0).x();
    EXPECT_NEAR(moved, expected, 0.03 * expected);
    // Every strip keeps its length (inextensible) and its top on the collar.
    for (int j = 0; j < K; ++j)
    {
        double length = 0.0;
        for (int k = 0; k < shape->segments(); ++k)
            length += (shape->wallNode(j, k + 1) - shape->wallNode(j, k)).norm();
        EXPECT_NEAR(length, H, 1e-9);
        EXPECT_NEAR(shape->wallNode(j, 0).z(), 0.0, 1e-12);
        EXPECT_NEAR((shape->wallNode(j, 0).head<2>() - cage.center).norm(), cage.radius, 1e-9);
    }
}

TEST(Net, TheCurrentPushesTheUpstreamWallInTheDownstreamWallOutAndLiftsTheBottom)
{
    const Cage cage = mechanical(netCage());
    const auto shape = NetShape::solve(cage, flowAlongX(0.3));
    EXPECT_FALSE(shape->isRigid());
    EXPECT_LT(shape->wallRadius(M_PI, 10.0), cage.radius - 1.0); // upstream, pushed in
    EXPECT_GT(shape->wallRadius(0.0, 10.0), cage.radius + 0.5);  // downstream, bulging out
    EXPECT_NEAR(shape->wallRadius(0.0, 0.0), cage.radius, 1e-9); // the collar holds
    EXPECT_LT(shape->bottomDepth(cage.center.x() - 15.0, cage.center.y()), cage.depth - 0.5);
    // Symmetric about the flow's axis.
    for (const double a : {0.3, 1.2, 2.5})
        EXPECT_NEAR(shape->wallRadius(a, 8.0), shape->wallRadius(-a, 8.0), 0.02);
    // More current, more loss; more weight or less solidity, less.
    double previous = 0.0;
    for (const double U : {0.05, 0.13, 0.2, 0.35, 0.5})
    {
        const double loss = NetShape::solve(cage, flowAlongX(U))->volumeLoss();
        EXPECT_GT(loss, previous) << U;
        previous = loss;
    }
    const double base = NetShape::solve(cage, flowAlongX(0.2))->volumeLoss();
    EXPECT_LT(NetShape::solve(mechanical(netCage(20, 15, 80000.0)), flowAlongX(0.2))->volumeLoss(), base);
    EXPECT_LT(NetShape::solve(mechanical(netCage(20, 15, 40000.0, 0.15)), flowAlongX(0.2))->volumeLoss(), base);
    // A current across the other way mirrors the shape.
    NetFlow reverse = flowAlongX(0.3);
    reverse.direction = Eigen::Vector2d(-1.0, 0.0);
    EXPECT_NEAR(NetShape::solve(cage, reverse)->wallRadius(0.0, 10.0), shape->wallRadius(M_PI, 10.0), 0.02);
}

TEST(Net, AStronglyDeformedWallIsTheFirstCrossingOfEachRay)
{
    // A light net in a 0.5 m/s current: the upstream sections fold back on themselves. Along
    // every azimuth the table stops at the first strip chord the ray meets, so that nothing of
    // the net lies between the axis and the table's radius.
    const Cage cage = mechanical(netCage(20.0, 20.0, 20000.0));
    const auto shape = NetShape::solve(cage, flowAlongX(0.5));
    int checked = 0;
    for (const double depth : {4.0, 8.0, 12.0})
    {
        std::vector<Eigen::Vector2d> section;
        for (int j = 0; j < shape->strips(); ++j)
        {
            // The strip's point at this depth (or its ring node, above it).
            Vec3 p = shape->wallNode(j, shape->segments());
            for (int k = 0; k < shape->segments(); ++k)
            {
                const Vec3 &a = shape->wallNode(j, k), &b = shape->wallNode(j, k + 1);
                if (b.z() >= depth)
                {
                    p = a + (b - a) * std::clamp((depth - a.z()) / std::max(b.z() - a.z(), 1e-12), 0.0, 1.0);
                    break;
                }
            }
            section.push_back(p.head<2>() - cage.center);
        }
        for (int i = 0; i < 180; i += 3)
        {
            const double theta = 2 * M_PI * i / 180.0;
            const Eigen::Vector2d d(std::cos(theta), std::sin(theta));
            const double r = shape->wallRadius(theta, depth);
            // Sample the ray inside the table's radius: no chord of the section crosses it.
            for (std::size_t j = 0; j < section.size(); ++j)
            {
                const Eigen::Vector2d A = section[j], B = section[(j + 1) % section.size()], e = B - A;
                const double den = d.x() * e.y() - d.y() * e.x();
                if (std::abs(den) < 1e-12)
                    continue;
                const double t = (A.x() * e.y() - A.y() * e.x()) / den;
                const double u = (A.x() * d.y() - A.y() * d.x()) / den;
                if (t > 0.0 && u >= 0.0 && u <= 1.0)
                {
                    EXPECT_GE(t, r - 1e-9) << "depth " << depth << " azimuth " << i * 2;
                }
            }
            ++checked;
        }
    }
    EXPECT_GT(checked, 150);
    EXPECT_GT(shape->volumeLoss(), 0.2); // strongly deformed indeed
}

TEST(Net, TheWallClearanceIsTheDistanceToTheNetWithinFiveCentimetres)
{
    // The first-order distance on a mechanical net at 0.3 m/s (8.5 % of the volume lost), above
    // the bottom's corner; where a net deforms more it may say more (the next test).
    const Cage cage = mechanical(netCage());
    const auto shape = NetShape::solve(cage, flowAlongX(0.3));
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> azimuth(0.0, 360.0), depth(1.0, 9.0), offset(-2.0, 2.0);
    for (int i = 0; i < 40; ++i)
    {
        const double a = azimuth(rng), z = depth(rng);
        const double onWall = shape->wallRadius(a * M_PI / 180.0, z);
        const Vec3 p = atAzimuth(cage, a, onWall + offset(rng), z);
        const double margin = shape->wallMargin(p, 0.0) + cage.netClearance; // signed, + inside
        const double brute = meshDistance(*shape, p);
        EXPECT_NEAR(std::abs(margin), brute, 0.05) << "azimuth " << a << " depth " << z;
    }
}

// The first-order distance is not a bound where a wall deforms strongly: on the side walls,
// which the strips sweep downstream, the surface curves towards the point and the first-order
// distance says up to 0.4 m more than the mesh's (a calibrated net at 0.2 m/s, 20 % of the volume
// lost). The true world measures the exact distance to the strip mesh and the bottom's fan there,
// so that the safety check never credits a vehicle with room the net does not leave.
TEST(Net, TheTrueWorldMeasuresTheExactDistanceToTheMeshWhereTheFirstOrderOneSaysMore)
{
    Cage cage = netCage(20.0, 15.0, 40000.0);
    cage.net->calibration = NetCalibration::FullScale;
    WorldDescription d;
    d.bounds = {Vec3(-30, -30, 0), Vec3(30, 30, 20)};
    d.cage = cage;
    CurrentSpec current;
    current.velocity = Vec3(0.2, 0.0, 0.0);
    d.current = current;
    const World truth(d);
    const auto shape = truth.netShape(0.0);
    ASSERT_GT(shape->volumeLoss(), 0.15);
    const auto bruteDistance = [&](const Vec3 &p)
    {
        double best = meshDistance(*shape, p);
        for (int j = 0; j < shape->strips(); ++j)
            best = std::min(best, triangleDistance(p, shape->bottomNode(j, 0.0), shape->bottomNode(j, 1.0),
                                                   shape->bottomNode((j + 1) % shape->strips(), 1.0)));
        return best;
    };
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> azimuth(0.0, 360.0), depth(0.5, 14.5), inwards(0.0, 2.0);
    int generous = 0;
    for (int i = 0; i < 300; ++i)
    {
        const double a = azimuth(rng), z = depth(rng);
        const Vec3 p = atAzimuth(cage, a, shape->wallRadius(a * M_PI / 180.0, z) - inwards(rng), z);
        if (p.z() >= shape->bottomDepth(p.x(), p.y()))
            continue; // below the lifted bottom: outside the net
        const double brute = bruteDistance(p);
        const auto exact = shape->surfaceDistance(p);
        ASSERT_TRUE(exact.has_value());
        EXPECT_NEAR(exact->distance, brute, 1e-9) << "azimuth " << a << " depth " << z;
        const double firstOrder = std::min(shape->wallMargin(p, 0.0), shape->bottomMargin(p, 0.0)) + cage.netClearance;
        generous += firstOrder > brute + 0.1 ? 1 : 0;
        // The true world: the exact distance beyond the vehicle's radius and the net clearance.
        EXPECT_NEAR(truth.clearance(p, 0.5, 0.0, kScopeNet).clearance, brute - 0.5 - cage.netClearance, 1e-9);
    }
    EXPECT_GE(generous, 2); // where the first-order distance would have said more than 0.1 m too much
    // Segments: sphere tracing on the exact distance keeps to dense sampling within its tolerance.
    for (int i = 0; i < 40; ++i)
    {
        const double a = azimuth(rng), z = depth(rng);
        const Vec3 p = atAzimuth(cage, a, shape->wallRadius(a * M_PI / 180.0, z) - 1.5, z);
        const Vec3 q = p + Vec3(inwards(rng) - 1.0, inwards(rng) - 1.0, inwards(rng) - 1.0);
        double dense = std::numeric_limits<double>::infinity();
        for (int k = 0; k <= 400; ++k)
            dense = std::min(dense, truth.clearance(p + (q - p) * (k / 400.0), 0.5, 0.0, kScopeNet).clearance);
        const double traced = truth.segmentClearance(p, q, 0.5, kScopeNet, 0.0).clearance;
        EXPECT_LE(traced, dense + 1e-9);
        EXPECT_GE(traced, dense - 0.01);
    }
    // A rigid net has no mesh to measure (its margins are exact). An envelope (no strips) is
    // measured on its tables' surface: of one shape, within their sampling of its mesh.
    EXPECT_FALSE(NetShape::rigid(cage)->surfaceDistance(Vec3(0, 0, 5)).has_value());
    const auto one = NetShape::envelope({shape});
    for (int i = 0; i < 50; ++i)
    {
        const double a = azimuth(rng), z = depth(rng);
        const Vec3 p = atAzimuth(cage, a, shape->wallRadius(a * M_PI / 180.0, z) - inwards(rng), z);
        if (p.z() >= shape->bottomDepth(p.x(), p.y()))
            continue;
        EXPECT_NEAR(one->surfaceDistance(p)->distance, bruteDistance(p), 0.03) << "azimuth " << a << " depth " << z;
    }
}

TEST(Net, TheEnvelopeIsInsideEveryShapeItCovers)
{
    const Cage cage = netCage();
    std::vector<std::shared_ptr<const NetShape>> shapes;
    for (const double U : {0.1, 0.2, 0.3})
        shapes.push_back(NetShape::solve(cage, flowAlongX(U)));
    const auto envelope = NetShape::envelope(shapes);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-22.0, 26.0), z(0.0, 15.0);
    for (int i = 0; i < 500; ++i)
    {
        const Vec3 p(u(rng), u(rng) - 2.0, z(rng));
        const double theta = std::atan2(p.y() - cage.center.y(), p.x() - cage.center.x());
        for (const auto &s : shapes)
        {
            EXPECT_LE(envelope->wallRadius(theta, p.z()), s->wallRadius(theta, p.z()) + 1e-12);
            EXPECT_LE(envelope->bottomDepth(p.x(), p.y()), s->bottomDepth(p.x(), p.y()) + 1e-12);
        }
    }
}

TEST(Net, TheInscribedCylinderHoldsNoNetInItsBall)
{
    const Cage cage = netCage();
    const auto shape = NetShape::solve(cage, flowAlongX(0.35));
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> azimuth(0.0, 360.0), rho(0.0, 18.0), depth(1.0, 13.0), unit(-1.0, 1.0);
    int tested = 0;
    for (int i = 0; i < 60; ++i)
    {
        const Vec3 centre = atAzimuth(cage, azimuth(rng), rho(rng), depth(rng));
        if (shape->wallMargin(centre, 0.0) + cage.netClearance <= 0.0 ||
            shape->bottomDepth(centre.x(), centre.y()) <= centre.z())
            continue; // outside the net
        const double ball = 4.0;
        const LocalCage local = shape->inscribed(centre, ball);
        for (int k = 0; k < 400; ++k)
        {
            const Vec3 q = centre + ball * Vec3(unit(rng), unit(rng), unit(rng)) / std::sqrt(3.0);
            if ((q.head<2>() - local.center).norm() > local.radius || q.z() > local.bottom || q.z() < 0.0)
                continue;
            ++tested;
            const double theta = std::atan2(q.y() - cage.center.y(), q.x() - cage.center.x());
            EXPECT_GE(shape->wallRadius(theta, q.z()), (q.head<2>() - cage.center).norm() - 1e-9);
            EXPECT_GE(shape->bottomDepth(q.x(), q.y()), q.z() - 1e-9);
        }
    }
    EXPECT_GT(tested, 1000);
}

TEST(Net, TheInscribedConeHoldsNoNetInItsBallAndGivesALeaningWallItsRoom)
{
    const Cage cage = netCage();
    const auto shape = NetShape::solve(cage, flowAlongX(0.35));
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> azimuth(0.0, 360.0), rho(0.0, 18.0), depth(1.0, 13.0), unit(-1.0, 1.0);
    const double keep = 0.8;
    int tested = 0;
    int leaning = 0;
    int roomier = 0;
    for (int i = 0; i < 80; ++i)
    {
        const Vec3 centre = atAzimuth(cage, azimuth(rng), rho(rng), depth(rng));
        if (shape->wallMargin(centre, 0.0) + cage.netClearance <= 0.0 ||
            shape->bottomDepth(centre.x(), centre.y()) <= centre.z())
            continue; // outside the net
        const double ball = 4.0;
        const LocalCage cone = shape->inscribed(centre, ball, 0.5, keep);
        const LocalCage cylinder = shape->inscribed(centre, ball, 0.0, keep);
        EXPECT_EQ(cylinder.slope, 0.0);
        EXPECT_LE(std::abs(cone.slope), 0.5 + 1e-12);
        const auto room = [&](const LocalCage &c)
        { return c.radius - keep * std::sqrt(1.0 + c.slope * c.slope) - (centre.head<2>() - c.center).norm(); };
        EXPECT_GE(room(cone), room(cylinder) - 1e-12); // the cylinder is one of the candidates
        leaning += cone.slope != 0.0;
        roomier += room(cone) > room(cylinder) + 0.05;
        for (int k = 0; k < 400; ++k)
        {
            const Vec3 q = centre + ball * Vec3(unit(rng), unit(rng), unit(rng)) / std::sqrt(3.0);
            if ((q.head<2>() - cone.center).norm() > cone.radius + cone.slope * (q.z() - cone.depth) ||
                q.z() > cone.bottom || q.z() < 0.0)
                continue;
            ++tested;
            const double theta = std::atan2(q.y() - cage.center.y(), q.x() - cage.center.x());
            EXPECT_GE(shape->wallRadius(theta, q.z()), (q.head<2>() - cage.center).norm() - 1e-9);
        }
    }
    EXPECT_GT(tested, 1000);
    EXPECT_GT(leaning, 5);
    EXPECT_GT(roomier, 3);
}

// The truth solves a shape per mm/s of current and keeps 64: the one asked for least recently
// goes. Emptied when full, as it was, the cache solved the same speeds again and again where the
// gusts range over more than 64 mm/s (1,509 solves for 143 speeds in one generated scenario).
TEST(Net, TheTruthKeepsTheShapesItWasAskedForRecently)
{
    WorldDescription d;
    d.bounds = {Vec3(-30, -30, 0), Vec3(30, 30, 20)};
    d.cage = mechanical(netCage());
    CurrentSpec current;
    current.velocity = Vec3(0.3, 0.0, 0.0);
    current.tidal = TidalVariation{0.1, 600.0, 0.0}; // 0.3 to 0.4 m/s over the first 150 s
    d.current = current;
    const World truth(d);
    const auto first = truth.netShape(0.0);
    std::set<std::shared_ptr<const NetShape>> seen; // kept alive: no address is used twice
    for (double t = 0.5; t <= 150.0; t += 0.5)
    {
        seen.insert(truth.netShape(t));
        ASSERT_EQ(truth.netShape(0.0).get(), first.get()) << "solved again at t = " << t;
    }
    EXPECT_GT(seen.size(), 90u); // more speeds than the cache holds
}

TEST(Net, TheForecastShapeIsTheTruthWithoutTheGustsInEitherView)
{
    WorldDescription d;
    d.bounds = {Vec3(-30, -30, 0), Vec3(30, 30, 20)};
    d.cage = netCage();
    CurrentSpec current;
    current.velocity = Vec3(0.3, 0.0, 0.0);
    current.tidal = TidalVariation{0.1, 600.0, 0.0};
    d.current = current;
    const World truth(d);
    WorldDescription planning = d;
    planning.netView = NetView::Envelope;
    planning.netEnvelopeSpanS = 600.0;
    const World envelope(planning);
    for (const double t : {0.0, 150.0, 300.0})
    {
        const auto forecast = envelope.forecastNetShape(t);
        ASSERT_TRUE(forecast);
        EXPECT_GT(forecast->strips(), 0); // material points, unlike the envelope
        // No gusts: the truth (within rounding: a calibrated shape held at its half-radius limit
        // may come from another speed's solve, the same loads k U^2 with k rounded apart).
        EXPECT_LT(forecast->maxNodeDistance(*truth.netShape(t)), 1e-9) << t;
    }
    EXPECT_EQ(envelope.netShape()->strips(), 0);
    // A rigid net's forecast is the cylinder.
    WorldDescription still = d;
    still.current.reset();
    EXPECT_TRUE(World(still).forecastNetShape(0.0)->isRigid());
}

namespace
{
/// A world in a 0.3 m/s current with gusts: the truth measures the deformed net, its planners'
/// envelope is never more generous than @p generous (m), and the segment queries agree with
/// dense sampling.
void expectTheWorldMeasuresTheNetAndItsPlannersTheEnvelope(const Cage &netCageGiven, double generous)
{
    WorldDescription d;
    d.bounds = {Vec3(-30, -30, 0), Vec3(30, 30, 20)};
    d.cage = netCageGiven;
    CurrentSpec current;
    current.velocity = Vec3(0.3, 0.0, 0.0);
    current.gaussMarkov = GaussMarkovVariation{0.03, 20.0, 9};
    d.current = current;
    const World truth(d);
    ASSERT_TRUE(truth.netDeforms());
    WorldDescription planning = d;
    planning.netView = NetView::Envelope;
    planning.netEnvelopeSpanS = 120.0;
    const World envelope(planning);
    const Cage &cage = *d.cage;
    // Inside the rigid cylinder, outside the pushed-in upstream wall.
    const Vec3 upstream = atAzimuth(cage, 180.0, cage.radius - 1.2, 10.0);
    EXPECT_GT(cageWallMargin(cage, upstream, 0.0), -1.0);
    const ClearanceResult c = truth.clearance(upstream, 0.0, 5.0, kScopeNet);
    EXPECT_LT(c.clearance, -0.5);
    EXPECT_EQ(c.kind, ContactKind::NetWall);
    // The envelope is never more generous than the truth at any time of its span (by more than
    // the first-order distance's error where the truth's mesh curves towards the point).
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(-22.0, 26.0), z(0.0, 15.0), time(0.0, 120.0);
    int near = 0;
    double worstExact = -1.0, worstFirstOrder = -1.0;
    for (int i = 0; i < 3000; ++i)
    {
        const Vec3 p(u(rng), u(rng) - 2.0, z(rng));
        const double t = time(rng);
        const double trueClearance = truth.clearance(p, 0.5, t, kScopeNet).clearance;
        if (std::abs(trueClearance) > 0.5)
            continue; // the first-order distance is the distance near the net only
        ++near;
        EXPECT_LE(envelope.clearance(p, 0.5, 0.0, kScopeNet).clearance, trueClearance + generous) << t;
        // Measured exactly on its tables' surface (the plan check), within their sampling of the mesh.
        const double exact = envelope.clearance(p, 0.5, 0.0, kScopeNet | kScopeExactNet).clearance;
        EXPECT_LE(exact, trueClearance + 0.02) << t;
        worstExact = std::max(worstExact, exact - trueClearance);
        worstFirstOrder =
            std::max(worstFirstOrder, envelope.clearance(p, 0.5, 0.0, kScopeNet).clearance - trueClearance);
        const double theta = std::atan2(p.y() - cage.center.y(), p.x() - cage.center.x());
        EXPECT_LE(envelope.netShape()->wallRadius(theta, p.z()), truth.netShape(t)->wallRadius(theta, p.z()) + 1e-9);
    }
    EXPECT_GT(near, 50);
    std::printf("[ generosity ] %s: first-order %.4f m, exact on the tables %.4f m\n",
                toString(netCageGiven.net->calibration), worstFirstOrder, worstExact);
    // Segments: the sphere-traced check agrees with dense sampling.
    for (int i = 0; i < 100; ++i)
    {
        const Vec3 a(u(rng), u(rng) - 2.0, z(rng)), b(u(rng), u(rng) - 2.0, z(rng));
        const Vec3 mid = 0.5 * (a + b);
        const Vec3 b2 = mid + 0.3 * (b - a); // short ones too
        for (const Vec3 &end : {b, b2})
        {
            double dense = std::numeric_limits<double>::infinity();
            for (int s = 0; s <= 2000; ++s)
                dense =
                    std::min(dense, envelope.clearance(a + (end - a) * (s / 2000.0), 0.5, 0.0, kScopeNet).clearance);
            const double traced = envelope.segmentClearance(a, end, 0.5, kScopeNet).clearance;
            if (dense > -0.5) // near the net and inside it
            {
                EXPECT_LE(traced, dense + 0.005);
                EXPECT_GE(traced, dense - 0.01);
            }
            else
                EXPECT_LT(traced, 0.0);
            if (envelope.segmentIsFree(a, end, 0.5, 0.0))
            {
                EXPECT_GE(dense, -0.005);
            }
            if (dense > 0.01)
            {
                EXPECT_TRUE(envelope.segmentIsFree(a, end, 0.5, 0.0));
            }
            // The plan check's tracing (exact, against its threshold): the threshold where the
            // segment keeps it, else the smallest exact clearance.
            const unsigned exact = kScopeNet | kScopeExactNet;
            const double enough = 0.05;
            double denseExact = std::numeric_limits<double>::infinity();
            for (int s = 0; s <= 400; ++s)
                denseExact =
                    std::min(denseExact, envelope.clearance(a + (end - a) * (s / 400.0), 0.5, 0.0, exact).clearance);
            const double against = envelope.segmentClearance(a, end, 0.5, exact, 0.0, enough).clearance;
            if (denseExact >= enough + 1e-3)
            {
                EXPECT_DOUBLE_EQ(against, enough);
            }
            else if (denseExact > -0.5)
            {
                EXPECT_LE(against, std::min(denseExact, enough) + 1e-3);
                EXPECT_GE(against, denseExact - 0.01);
            }
        }
    }
}
} // namespace

TEST(Net, AWorldInACurrentMeasuresTheDeformedNetAndItsPlannersTheEnvelope)
{
    // The planners' envelope measures first-order, the truth exactly: on the mechanical net (8.5 %
    // of the volume lost) they agree within 1 cm near the net; on the calibrated one (20 %, its
    // side walls swept far downstream) the first-order distance says up to 0.11 m more here, less
    // than the default safety margin of 0.2 m (docs/net.md, "Queries").
    for (const auto &[calibration, generous] :
         {std::pair{NetCalibration::FullScale, 0.15}, std::pair{NetCalibration::Mechanical, 0.01}})
    {
        SCOPED_TRACE(toString(calibration));
        Cage cage = netCage();
        cage.net->calibration = calibration;
        expectTheWorldMeasuresTheNetAndItsPlannersTheEnvelope(cage, generous);
    }
}

} // namespace auvplan::environment
