// The RRT* replanning baseline ("rrt_replan"): RRT* from scratch every cycle through the global
// planner registry, held to the LocalPlanner contract; determinism, unknown planner names,
// moving obstacles, stuck reporting.
#include "baselines/RrtReplanPlanner.h"

#include "planners/Planners.h"
#include "tests/baselines/BaselineTestSupport.h"
#include "tests/global/GlobalTestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace auvplan::baselines
{
namespace
{
using environment::Vec3;
using local::LocalPlannerSettings;
using local::LocalPlanRequest;
using local::LocalPlanResult;
using local::LocalPlanStatus;
using local::Path;
using test::acceptedClearance;
using test::corridorWorld;
using test::Flight;
using test::fly;
using test::requestAt;
using test::testSettings;
using ::testing::HasSubstr;

/// In sphereWorld() (radius 2 at (10, 10, 5)), the reference straight through the sphere.
const Path kThroughTheSphere{Vec3(2, 10, 5), Vec3(18, 10, 5)};

/// A cycle in front of the sphere: the goal N |k| ahead, at x = 14, is behind it, so the
/// straight line is blocked and RRT* has to sample.
LocalPlanResult planInFrontOfTheSphere(RrtReplanPlanner &planner, const environment::World &world)
{
    planner.setReference(kThroughTheSphere);
    return planner.plan(requestAt(world, 0.0, Vec3(4, 10, 5)));
}

/// Largest distance of a path's states from the straight reference line (y = 10, z = 5).
double maxOffset(const Path &path)
{
    double offset = 0.0;
    for (const Vec3 &x : path)
        offset = std::max(offset, std::hypot(x.y() - 10.0, x.z() - 5.0));
    return offset;
}
} // namespace

TEST(RrtReplanPlanner, FreeWaterReachesTheGoalMakingProgressEveryCycle)
{
    const auto world = global::test::emptyWorld();
    const LocalPlannerSettings s = testSettings();
    RrtReplanPlanner planner(world, s, planners::globalPlanners());
    EXPECT_EQ(planner.name(), "rrt_replan");
    const Vec3 start(2, 10, 5), goal(18, 10, 5);
    const Flight flight = fly(planner, *world, start, goal, 60.0);
    ASSERT_TRUE(flight.reached);
    EXPECT_EQ(flight.fallbacks, 0);
    for (std::size_t i = 1; i < flight.goalDistances.size(); ++i)
        EXPECT_LT(flight.goalDistances[i], flight.goalDistances[i - 1] - 0.9 * s.speed * s.cyclePeriod()) << i;
    EXPECT_LE(flight.time, (goal - start).norm() / s.speed + 1.0);

    // At the goal it stays, by closed form.
    const LocalPlanResult r = planner.plan(requestAt(*world, flight.time, goal));
    EXPECT_EQ(r.status, LocalPlanStatus::ClosedForm);
    EXPECT_EQ(r.path, Path{goal});
}

TEST(RrtReplanPlanner, PlansAroundAnObstacleWithClearance)
{
    const auto world = global::test::sphereWorld();
    const LocalPlannerSettings s = testSettings();
    RrtReplanPlanner planner(world, s, planners::globalPlanners());
    const LocalPlanResult r = planInFrontOfTheSphere(planner, *world);
    ASSERT_EQ(r.status, LocalPlanStatus::Planned) << r.reason;
    EXPECT_EQ(r.solves, 1);
    test::expectContract(*world, r, requestAt(*world, 0.0, Vec3(4, 10, 5)), s, "in front of the sphere");
    EXPECT_TRUE(world->pathIsFree(r.path, s.vehicleRadius, acceptedClearance(s)));
    EXPECT_GT(maxOffset(r.path), 2.0 + s.vehicleRadius); // round the sphere, not through it
    for (std::size_t i = 1; i < r.path.size(); ++i)
        EXPECT_LE((r.path[i] - r.path[i - 1]).norm(), s.step + 1e-9) << i;
}

TEST(RrtReplanPlanner, FliesPastAnObstacleOnTheReferenceWithClearance)
{
    // From 3 m before the sphere to 3 m behind it, along the reference straight through it.
    const auto world = global::test::sphereWorld();
    LocalPlannerSettings s = testSettings();
    s.rateHz = 1.0 / s.commitTime; // fewer, longer cycles (each flown within its check): fewer RRT* runs
    RrtReplanPlanner planner(world, s, planners::globalPlanners());
    const Vec3 start(5, 10, 5), goal(15, 10, 5);
    const Flight flight = fly(planner, *world, start, goal, 60.0, {start, goal});
    EXPECT_TRUE(flight.reached);
    EXPECT_GE(flight.minStaticClearance, acceptedClearance(s));
}

TEST(RrtReplanPlanner, SameInputsGiveTheSamePath)
{
    const auto world = global::test::sphereWorld();
    const LocalPlannerSettings s = testSettings();
    RrtReplanPlanner a(world, s, planners::globalPlanners());
    RrtReplanPlanner b(world, s, planners::globalPlanners());
    const LocalPlanResult ra = planInFrontOfTheSphere(a, *world);
    const LocalPlanResult rb = planInFrontOfTheSphere(b, *world);
    ASSERT_EQ(ra.status, LocalPlanStatus::Planned) << ra.reason;
    EXPECT_GT(maxOffset(ra.path), 1.0); // sampled, not the straight line
    EXPECT_EQ(ra.status, rb.status);
    EXPECT_EQ(ra.path, rb.path);
}

TEST(RrtReplanPlanner, DeterministicPlansDoNotDependOnTheCyclePeriod)
{
    // In deterministic mode no wall-clock deadline may decide a plan (LocalPlannerSettings::
    // deterministic): a replanning rate whose solver share is 0.5 ms gives the plan of 5 Hz.
    const auto world = global::test::sphereWorld();
    const LocalPlannerSettings s = testSettings();
    LocalPlannerSettings fast = s;
    fast.rateHz = 1000.0;
    RrtReplanPlanner slow(world, s, planners::globalPlanners());
    RrtReplanPlanner quick(world, fast, planners::globalPlanners());
    const LocalPlanResult rs = planInFrontOfTheSphere(slow, *world);
    const LocalPlanResult rq = planInFrontOfTheSphere(quick, *world);
    ASSERT_EQ(rs.status, LocalPlanStatus::Planned) << rs.reason;
    EXPECT_EQ(rq.status, LocalPlanStatus::Planned) << rq.reason;
    EXPECT_EQ(rs.path, rq.path);
}

TEST(RrtReplanPlanner, UnknownGlobalPlannerHoldsWithAReason)
{
    const auto world = global::test::emptyWorld();
    const LocalPlannerSettings s = testSettings();
    RrtReplanPlanner planner(world, s, planners::globalPlanners(), "NoSuchPlanner");
    planner.setReference({Vec3(2, 10, 5), Vec3(18, 10, 5)});
    LocalPlanRequest request = requestAt(*world, 0.0, Vec3(2, 10, 5));
    LocalPlanResult r = planner.plan(request);
    test::expectContract(*world, r, request, s, "unknown planner");
    EXPECT_EQ(r.status, LocalPlanStatus::Hold);
    EXPECT_EQ(r.path, Path{request.position});
    EXPECT_THAT(r.reason, HasSubstr("unknown global planner 'NoSuchPlanner'"));
    EXPECT_THAT(r.reason, HasSubstr("RRTstar")); // the known ones are listed

    // Holding is not safe (something is coming at the vehicle): it moves away, still with the reason.
    local::MovingObstacleEstimate threat;
    threat.radius = 1.0;
    threat.position = Vec3(-2, 10, 5);
    threat.velocity = Vec3(1.5, 0, 0);
    request.movingObstacles = {threat};
    r = planner.plan(request);
    test::expectContract(*world, r, request, s, "unknown planner, threatened");
    EXPECT_EQ(r.status, LocalPlanStatus::Evade);
    EXPECT_THAT(r.reason, HasSubstr("unknown global planner"));

    // An empty registry knows no planner at all.
    const global::PlannerRegistry none;
    RrtReplanPlanner lonely(world, s, none);
    lonely.setReference({Vec3(2, 10, 5), Vec3(18, 10, 5)});
    request.movingObstacles.clear();
    r = lonely.plan(request);
    EXPECT_EQ(r.status, LocalPlanStatus::Hold);
    EXPECT_THAT(r.reason, HasSubstr("unknown global planner 'RRTstar'"));
}

TEST(RrtReplanPlanner, MovingObstacleOnThePathIsAvoidedOrHeldFor)
{
    // Coming head-on along the reference: the straight plan is predicted to meet it.
    const auto world = corridorWorld();
    const LocalPlannerSettings s = testSettings();
    LocalPlanRequest request = requestAt(*world, 0.0, Vec3(0, 0, 3));
    local::MovingObstacleEstimate o;
    o.radius = 1.0;
    o.position = Vec3(4, 0, 3);
    o.velocity = Vec3(-1, 0, 0);
    request.movingObstacles = {o};
    ASSERT_FALSE(local::checkPlan(*world, Path{Vec3(0, 0, 3), Vec3(10, 0, 3)}, request, s).movingFree);
    RrtReplanPlanner planner(world, s, planners::globalPlanners());
    planner.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
    const LocalPlanResult r = planner.plan(request);
    test::expectContract(*world, r, request, s, "head-on");
    EXPECT_NE(r.status, LocalPlanStatus::Failed) << r.reason;
    EXPECT_GE(local::predictedClearance(r.path, request.time, s.speed, request.movingObstacles, s.vehicleRadius,
                                        local::kPredictionTimeStep, s.commitTime),
              local::kMovingAcceptanceFraction * s.movingObstacleMargin - 1e-9);
}

TEST(RrtReplanPlanner, CrossingMovingObstacleIsNeverHit)
{
    // Crosses the straight path at x = 10 exactly when the vehicle would be there (t = 10 s).
    const environment::MotionModel crossing(environment::ConstantVelocityMotion{Vec3(10, -10, 3), Vec3(0, 1, 0)});
    const auto world = corridorWorld({}, {environment::MovingObstacle{1.0, crossing}});
    LocalPlannerSettings s = testSettings();
    s.rateHz = 1.0; // fewer, longer cycles (still within the commit time): fewer RRT* runs
    ASSERT_LT((Vec3(10, 0, 3) - crossing.position(10.0)).norm(), 1.0 + s.vehicleRadius);
    RrtReplanPlanner planner(world, s, planners::globalPlanners());
    const Flight flight = fly(planner, *world, Vec3(0, 0, 3), Vec3(20, 0, 3), 60.0);
    EXPECT_TRUE(flight.reached);
    EXPECT_GT(flight.minMovingDistance, 0.0);
}

TEST(RrtReplanPlanner, ReportsStuckAfterStuckTimeWithoutProgress)
{
    // The vehicle does not move (say its thrusters failed) although every plan is fine.
    const auto world = corridorWorld();
    LocalPlannerSettings s = testSettings();
    s.stuckTime = 2.0;
    RrtReplanPlanner planner(world, s, planners::globalPlanners());
    const Path reference{Vec3(0, 0, 3), Vec3(20, 0, 3)};
    planner.setReference(reference);
    for (int i = 0; i <= 20; ++i)
    {
        const double t = 0.2 * i;
        const LocalPlanRequest request = requestAt(*world, t, Vec3(0, 0, 3));
        const LocalPlanResult r = planner.plan(request);
        test::expectContract(*world, r, request, s, "t = " + std::to_string(t));
        if (t < s.stuckTime - 0.1)
        {
            EXPECT_FALSE(r.stuck) << t;
        }
        if (t > s.stuckTime + 0.1)
        {
            EXPECT_TRUE(r.stuck) << t;
        }
    }
    // A new reference starts the clock again; so does progress.
    planner.setReference(reference);
    EXPECT_FALSE(planner.plan(requestAt(*world, 5.0, Vec3(0, 0, 3))).stuck);
    EXPECT_FALSE(planner.plan(requestAt(*world, 6.8, Vec3(1, 0, 3))).stuck);
    EXPECT_FALSE(planner.plan(requestAt(*world, 8.0, Vec3(1, 0, 3))).stuck);
    EXPECT_TRUE(planner.plan(requestAt(*world, 9.2, Vec3(1, 0, 3))).stuck);
}

} // namespace auvplan::baselines
