// The independent safety check finds collisions the planners did not predict.
#include "mission/Mission.h"
#include "mission/SafetyCheck.h"

#include <gtest/gtest.h>

#include <cmath>

namespace auvplan::mission
{
namespace
{
std::vector<TrajectorySample> straight(const Vec3 &a, const Vec3 &b, double duration)
{
    std::vector<TrajectorySample> out;
    const int steps = static_cast<int>(duration / 0.05);
    for (int k = 0; k <= steps; ++k)
        out.push_back({k * 0.05, a + (b - a) * (static_cast<double>(k) / steps)});
    return out;
}
}  // namespace

TEST(SafetyCheck, ThinWallBetweenSamplesIsACollision)
{
    environment::WorldDescription d;
    d.bounds = {Vec3(-10, -10, 0), Vec3(10, 10, 10)};
    d.obstacles.emplace_back(environment::Box{Vec3(0.0, -5, 0), Vec3(0.001, 5, 10)});
    const environment::World world(std::move(d));
    // Two samples only, on either side of the 1 mm wall.
    const std::vector<TrajectorySample> jump{{0.0, Vec3(-1, 0, 5)}, {0.05, Vec3(1, 0, 5)}};
    const auto reports = checkTrajectories(world, {{"a", 0.3, &jump}}, 0.01);
    EXPECT_TRUE(reports[0].collided);
    EXPECT_LT(reports[0].minClearance, 0.0);
    EXPECT_NE(reports[0].firstCollision.find("static obstacle 0"), std::string::npos);
}

TEST(SafetyCheck, MovingObstacleTrueMotionAndVehiclePairs)
{
    environment::WorldDescription d;
    d.bounds = {Vec3(-20, -20, 0), Vec3(20, 20, 10)};
    d.movingObstacles.push_back(
        {0.5, environment::MotionModel(environment::ConstantVelocityMotion{Vec3(3, -3, 2), Vec3(0, 1, 0)})});
    const environment::World world(std::move(d));
    // Reaches (3, 0, 2) at t = 3, exactly when the obstacle does.
    const auto hit = straight(Vec3(0, 0, 2), Vec3(10, 0, 2), 10.0);
    // Far from the obstacle, but passes 0.3 m above the first vehicle at t = 5.
    const auto other = straight(Vec3(10, 0, 2.3), Vec3(0, 0, 2.3), 10.0);
    const auto reports = checkTrajectories(world, {{"a", 0.5, &hit}, {"b", 0.5, &other}}, 0.01);
    EXPECT_TRUE(reports[0].collided);
    EXPECT_TRUE(reports[1].collided);
    EXPECT_NE(reports[1].minClearanceWhat.find("vehicle a"), std::string::npos);
    EXPECT_NEAR(reports[1].minClearance, 0.3 - 1.0, 0.02);
    EXPECT_NE(reports[0].firstCollision.find("moving obstacle 0"), std::string::npos);
}

TEST(SafetyCheck, LeavingTheBoundsAndTheNet)
{
    environment::WorldDescription d;
    d.bounds = {Vec3(-20, -20, 0), Vec3(20, 20, 20)};
    d.cage = environment::Cage{Eigen::Vector2d(0, 0), 10.0, 10.0, 1.0};
    const environment::World world(std::move(d));
    const auto outward = straight(Vec3(0, 0, 2), Vec3(9, 0, 2), 9.0);  // 9 + 0.5 > 10 - 1
    const auto up = straight(Vec3(0, 5, 2), Vec3(0, 5, -1), 3.0);      // out of the water
    const auto safe = straight(Vec3(0, -5, 2), Vec3(3, -5, 2), 5.0);
    const auto reports = checkTrajectories(world, {{"a", 0.5, &outward}, {"b", 0.5, &up}, {"c", 0.5, &safe}}, 0.01);
    EXPECT_TRUE(reports[0].collided);
    EXPECT_NE(reports[0].minClearanceWhat.find("net wall"), std::string::npos);
    EXPECT_TRUE(reports[1].collided);
    EXPECT_TRUE(reports[1].leftBounds);
    EXPECT_FALSE(reports[2].collided);
    EXPECT_NEAR(reports[2].minClearance, 10.0 - std::sqrt(34.0) - 0.5 - 1.0, 1e-9);
}

}  // namespace auvplan::mission
