// The three motion models of the contract: position, velocity and swept bounds.
#include "environment/MotionModel.h"

#include <gtest/gtest.h>

#include <cmath>

namespace auvplan::environment
{
namespace
{
/// Central finite difference of the position.
Vec3 finiteDifference(const MotionModel &m, double t, double h = 1e-6)
{
    return (m.position(t + h) - m.position(t - h)) / (2 * h);
}

void expectSweptBoundsTight(const MotionModel &m, double t0, double t1)
{
    const Aabb box = m.sweptBounds(t0, t1);
    Aabb sampled{m.position(t0), m.position(t0)};
    for (int i = 0; i <= 4000; ++i)
    {
        const Vec3 p = m.position(t0 + (t1 - t0) * i / 4000.0);
        EXPECT_TRUE(box.inflated(1e-9).contains(p)) << "t = " << t0 + (t1 - t0) * i / 4000.0;
        sampled = sampled.extended(p);
    }
    // Tight: the sampled extremes reach the box (up to the sampling resolution).
    EXPECT_LT((box.min - sampled.min).cwiseAbs().maxCoeff(), 1e-3);
    EXPECT_LT((box.max - sampled.max).cwiseAbs().maxCoeff(), 1e-3);
}
} // namespace

TEST(MotionModel, ConstantVelocity)
{
    const MotionModel m(ConstantVelocityMotion{Vec3(0, 0, 2), Vec3(0.5, 0, 0)});
    EXPECT_TRUE(m.position(4.0).isApprox(Vec3(2, 0, 2)));
    EXPECT_TRUE(m.velocity(123.0).isApprox(Vec3(0.5, 0, 0)));
    EXPECT_DOUBLE_EQ(m.maxSpeed(), 0.5);
    EXPECT_STREQ(m.name(), "constant_velocity");
    expectSweptBoundsTight(m, 1.0, 9.0);
}

TEST(MotionModel, SinusoidOfCaseStudySix)
{
    // o_3 = [8, 40 sin(0.2 t) + 40, 1] (thesis Appendix A.6).
    const MotionModel m(SinusoidMotion{Vec3(8, 40, 1), Vec3(0, 40, 0), 0.2, 0.0});
    for (const double t : {0.0, 1.3, 7.85, 20.0, 31.4})
    {
        EXPECT_NEAR(m.position(t).y(), 40 * std::sin(0.2 * t) + 40, 1e-12);
        EXPECT_DOUBLE_EQ(m.position(t).x(), 8.0);
        EXPECT_TRUE(m.velocity(t).isApprox(finiteDifference(m, t), 1e-6) || m.velocity(t).norm() < 1e-6);
    }
    EXPECT_NEAR(m.velocity(0.0).y(), 8.0, 1e-12); // 40 * 0.2
    EXPECT_NEAR(m.maxSpeed(), 8.0, 1e-12);
    expectSweptBoundsTight(m, 0.0, 3.0);  // monotone part
    expectSweptBoundsTight(m, 5.0, 12.0); // through the maximum at t = 7.85
    expectSweptBoundsTight(m, 2.0, 30.0); // both extremes
    const Aabb full = m.sweptBounds(0.0, 100.0);
    EXPECT_NEAR(full.min.y(), 0.0, 1e-12);
    EXPECT_NEAR(full.max.y(), 80.0, 1e-12);
}

TEST(MotionModel, SinusoidWithPhaseAndSeveralAxes)
{
    const MotionModel m(SinusoidMotion{Vec3(1, 2, 3), Vec3(2, -1, 0.5), 0.7, 1.1});
    for (const double t : {0.3, 2.0, 5.5})
        EXPECT_TRUE(m.velocity(t).isApprox(finiteDifference(m, t), 1e-6));
    expectSweptBoundsTight(m, 0.5, 4.0);
}

TEST(MotionModel, WaypointsInterpolateAndHoldAtTheEnds)
{
    WaypointMotion w;
    w.times = {0.0, 10.0, 15.0};
    w.points = {Vec3(5, 5, 2), Vec3(5, -5, 2), Vec3(10, -5, 4)};
    const MotionModel m(w);
    EXPECT_TRUE(m.position(-3.0).isApprox(Vec3(5, 5, 2)));
    EXPECT_TRUE(m.position(5.0).isApprox(Vec3(5, 0, 2)));
    EXPECT_TRUE(m.position(12.5).isApprox(Vec3(7.5, -5, 3)));
    EXPECT_TRUE(m.position(99.0).isApprox(Vec3(10, -5, 4)));
    EXPECT_TRUE(m.velocity(5.0).isApprox(Vec3(0, -1, 0)));
    EXPECT_TRUE(m.velocity(10.0).isApprox(Vec3(1, 0, 0.4))); // right derivative
    EXPECT_TRUE(m.velocity(20.0).isZero());
    EXPECT_TRUE(m.velocity(-1.0).isZero());
    EXPECT_NEAR(m.maxSpeed(), Vec3(1, 0, 0.4).norm(), 1e-12);
    expectSweptBoundsTight(m, 3.0, 13.0);
    expectSweptBoundsTight(m, -5.0, 30.0);
}

TEST(MotionModel, SingleWaypointStandsStill)
{
    WaypointMotion w;
    w.times = {2.0};
    w.points = {Vec3(1, 1, 1)};
    const MotionModel m(w);
    EXPECT_TRUE(m.position(0.0).isApprox(Vec3(1, 1, 1)));
    EXPECT_TRUE(m.position(5.0).isApprox(Vec3(1, 1, 1)));
    EXPECT_TRUE(m.velocity(2.0).isZero());
    EXPECT_DOUBLE_EQ(m.maxSpeed(), 0.0);
}

TEST(MotionModel, MovingObstacleSphereAtTime)
{
    const MovingObstacle o{1.2, MotionModel(ConstantVelocityMotion{Vec3::Zero(), Vec3(1, 0, 0)})};
    const Sphere s = o.at(3.0);
    EXPECT_TRUE(s.center.isApprox(Vec3(3, 0, 0)));
    EXPECT_DOUBLE_EQ(s.radius, 1.2);
}

} // namespace auvplan::environment
