// The simulation's two seams: the vehicle model (how a vehicle flies its plan) and the
// observer (what it perceives of the moving world), with today's kinematic vehicle and exact
// perception as their first implementations.
#include "sim/Observer.h"
#include "sim/Scoring.h"
#include "sim/VehicleModel.h"

#include <gtest/gtest.h>

namespace auvplan::mission
{
namespace
{
TEST(KinematicVehicle, FliesThePlanExactlyAtItsSpeedAndHoldsAtItsEnd)
{
    KinematicVehicle vehicle(Vec3(0, 0, 2), 1.0);
    EXPECT_EQ(vehicle.name(), "kinematic");
    vehicle.step(0.0, 0.5, Vec3::Zero()); // no plan yet: it stays
    EXPECT_EQ(vehicle.position(), Vec3(0, 0, 2));
    EXPECT_EQ(vehicle.lastStep(), Vec3::Zero());

    vehicle.follow({Vec3(0, 0, 2), Vec3(2, 0, 2), Vec3(2, 2, 2)}, 1.0);
    vehicle.step(0.0, 0.5, Vec3::Zero());
    EXPECT_TRUE(vehicle.position().isApprox(Vec3(0.5, 0, 2)));
    EXPECT_TRUE(vehicle.lastStep().isApprox(Vec3(0.5, 0, 0)));
    vehicle.step(0.0, 2.0, Vec3::Zero()); // round the corner: 2.5 m along the path
    EXPECT_TRUE(vehicle.position().isApprox(Vec3(2, 0.5, 2)));
    const local::Path rest = vehicle.remainingPlan();
    ASSERT_EQ(rest.size(), 2u);
    EXPECT_EQ(rest.front(), vehicle.position());
    EXPECT_EQ(rest.back(), Vec3(2, 2, 2));
    vehicle.step(0.0, 10.0, Vec3::Zero()); // to the end, and no further
    EXPECT_TRUE(vehicle.position().isApprox(Vec3(2, 2, 2)));
    EXPECT_LT(vehicle.remainingPlan().size(), 2u);

    vehicle.follow({vehicle.position()}, 1.0); // a single state: hold
    vehicle.step(0.0, 1.0, Vec3::Zero());
    EXPECT_TRUE(vehicle.position().isApprox(Vec3(2, 2, 2)));
    EXPECT_EQ(vehicle.lastStep(), Vec3::Zero());
}

TEST(ExactObserver, SeesEveryObstacleAndEveryOtherVehicleAsTheyAre)
{
    environment::WorldDescription d;
    d.bounds = {{-50, -50, 0}, {50, 50, 20}};
    environment::MovingObstacle o;
    o.radius = 1.5;
    o.motion = environment::MotionModel(environment::ConstantVelocityMotion{Vec3(0, 5, 2), Vec3(0.5, 0, 0)});
    d.movingObstacles.push_back(o);
    const auto world = environment::World::create(d);

    const std::vector<TrajectorySample> mine{{0.0, Vec3(0, 0, 2)}, {0.2, Vec3(0, 0, 2)}};
    const std::vector<TrajectorySample> theirs{{0.0, Vec3(10, 0, 2)}, {0.1, Vec3(10.1, 0, 2)}, {0.2, Vec3(10.2, 0, 2)}};
    const std::vector<VehicleTruth> vehicles{{0, 0.5, Vec3(0, 0, 2), &mine}, {1, 0.7, Vec3(10.2, 0, 2), &theirs}};

    ExactObserver exact(*world, 0.05, Prediction::ConstantVelocity);
    const auto seen = exact.observe(0, 0.2, vehicles, 0.2);
    ASSERT_EQ(seen.size(), 2u); // the obstacle and the other vehicle, not itself
    EXPECT_EQ(seen[0].id, 0);
    EXPECT_TRUE(seen[0].position.isApprox(Vec3(0.1, 5, 2)));
    EXPECT_TRUE(seen[0].velocity.isApprox(Vec3(0.5, 0, 0)));
    EXPECT_EQ(seen[0].knownMotion, nullptr);
    EXPECT_EQ(seen[1].id, kVehicleIdBase + 1);
    EXPECT_DOUBLE_EQ(seen[1].radius, 0.7);
    EXPECT_EQ(seen[1].position, Vec3(10.2, 0, 2));
    EXPECT_TRUE(seen[1].velocity.isApprox(Vec3(1.0, 0, 0))) << seen[1].velocity.transpose();
    EXPECT_DOUBLE_EQ(seen[1].observedAt, 0.2);

    ExactObserver knowing(*world, 0.05, Prediction::KnownMotion);
    EXPECT_EQ(knowing.observe(1, 0.2, vehicles, 0.2)[0].knownMotion, &world->movingObstacles()[0].motion);
    EXPECT_EQ(knowing.observe(1, 0.2, vehicles, 0.2)[1].id, kVehicleIdBase + 0);
}
TEST(Scoring, TheFirstFailureIsTypedCollisionsBeforeMotionBeforeGoals)
{
    const auto outcome = [](const std::string &name, bool reached)
    {
        VehicleOutcome o;
        o.name = name;
        GoalOutcome g;
        g.goal = Vec3(1, 2, 3);
        g.reached = reached;
        if (!reached)
        {
            g.reason = FailureReason::Stuck;
            g.detail = "stuck: no progress after 8 global replans";
        }
        o.goals.push_back(g);
        o.trajectory = {{0.0, Vec3(0, 0, 0)}, {1.0, Vec3(3, 4, 0)}};
        return o;
    };
    SafetyReport clean;
    clean.minClearance = 1.0;
    SafetyReport hit = clean;
    hit.collided = true;
    hit.firstCollision = "static obstacle 0 at t = 0.50 s";
    SafetyReport jumped = clean;
    jumped.jumps = 1;
    jumped.firstMotionViolation = "a jump at t = 0.50 s";

    MissionResult ok;
    scoreRun(ok, {outcome("a", true), outcome("b", true)}, {clean, clean});
    EXPECT_TRUE(ok.success);
    EXPECT_EQ(ok.failureReason, FailureReason::None);
    ASSERT_EQ(ok.vehicles.size(), 2u);
    EXPECT_DOUBLE_EQ(ok.vehicles[0].pathLength, 5.0);
    EXPECT_EQ(ok.vehicles[0].goalsReached, 1u);

    MissionResult stuck;
    scoreRun(stuck, {outcome("a", false), outcome("b", true)}, {clean, jumped});
    EXPECT_FALSE(stuck.success);
    EXPECT_EQ(stuck.failureReason, FailureReason::Stuck); // vehicle order: a's goal comes first
    EXPECT_EQ(stuck.failure, "a did not reach goal [1.00, 2.00, 3.00]: stuck: no progress after 8 global replans");

    MissionResult collided;
    scoreRun(collided, {outcome("a", true), outcome("b", false)}, {hit, clean});
    EXPECT_EQ(collided.failureReason, FailureReason::Collision);
    EXPECT_EQ(collided.failure, "a collided: static obstacle 0 at t = 0.50 s");

    MissionResult motion;
    scoreRun(motion, {outcome("a", false)}, {jumped}); // a jump outranks the goal it missed
    EXPECT_EQ(motion.failureReason, FailureReason::MotionCheck);
    EXPECT_EQ(motion.failure, "a failed the motion check: a jump at t = 0.50 s");
}
} // namespace
} // namespace auvplan::mission
