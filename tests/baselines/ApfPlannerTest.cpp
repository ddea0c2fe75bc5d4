// The artificial potential field baseline ("apf"): the field itself (attraction to the carrot,
// repulsion from obstacles, the net and predicted moving obstacles), and the LocalPlanner
// contract over receding-horizon flights: free water, around an obstacle, a local minimum,
// a moving obstacle, stuck reporting.
#include "baselines/ApfPlanner.h"

#include "global/GlobalPlanner.h"
#include "planners/Planners.h"
#include "tests/baselines/BaselineTestSupport.h"
#include "tests/global/GlobalTestSupport.h"

#include <gtest/gtest.h>

namespace auvplan::baselines
{
namespace
{
using environment::Sphere;
using local::LocalPlanStatus;
using test::acceptedClearance;
using test::corridorWorld;
using test::Flight;
using test::fly;
using test::requestAt;
using test::testSettings;

constexpr double kEps = 1e-9;

} // namespace

TEST(ApfPlanner, ForcePullsTowardTheCarrotInFreeWater)
{
    const ApfOptions options;
    ApfPlanner planner(global::test::emptyWorld(), testSettings(), options);
    planner.setReference({Vec3(2, 10, 5), Vec3(18, 10, 5)});
    LocalPlanRequest request;
    // On the path: along it, with the attraction's magnitude.
    const Vec3 onPath = planner.force(Vec3(2, 10, 5), 0.0, 0.0, request);
    EXPECT_NEAR(onPath.norm(), options.attraction, 1e-9);
    EXPECT_GT(onPath.normalized().dot(Vec3::UnitX()), 1.0 - 1e-9);
    // Off the path: towards the carrot, `lookahead` ahead of the progress on the path.
    const Vec3 p(4, 12, 6);
    const Vec3 carrot(4 + options.lookahead, 10, 5);
    const Vec3 offPath = planner.force(p, 2.0, 0.0, request);
    EXPECT_NEAR(offPath.norm(), options.attraction, 1e-9);
    EXPECT_GT(offPath.normalized().dot((carrot - p).normalized()), 1.0 - 1e-9);
    // The carrot stops at the end of the path.
    const Vec3 nearEnd = planner.force(Vec3(17, 10, 5), 17.0, 0.0, request);
    EXPECT_GT(nearEnd.normalized().dot(Vec3::UnitX()), 1.0 - 1e-9);
    const Vec3 pastEnd = planner.force(Vec3(19, 10, 5), 18.0, 0.0, request);
    EXPECT_GT(pastEnd.normalized().dot(-Vec3::UnitX()), 1.0 - 1e-9);
}

TEST(ApfPlanner, ForcePushesAwayFromANearbyObstacle)
{
    // sphereWorld(): radius 2 at (10, 10, 5). Attraction along +x, the sphere to the vehicle's -y side.
    const ApfOptions options;
    const LocalPlannerSettings s = testSettings();
    ApfPlanner withSphere(global::test::sphereWorld(), s, options);
    ApfPlanner free(global::test::emptyWorld(), s, options);
    const Path reference{Vec3(0, 13, 5), Vec3(20, 13, 5)};
    withSphere.setReference(reference);
    free.setReference(reference);
    const LocalPlanRequest request;
    const Vec3 center(10, 10, 5);
    double previousMagnitude = 0.0;
    // From far to near: no push beyond the influence distance, then an ever stronger one, away.
    for (const double clearance : {options.influence + 0.2, 1.5, 0.8, 0.3})
    {
        const Vec3 p(10, 10 + 2.0 + s.vehicleRadius + clearance, 5);
        const Vec3 repulsion = withSphere.force(p, 10.0, 0.0, request) - free.force(p, 10.0, 0.0, request);
        if (clearance >= options.influence)
        {
            EXPECT_LT(repulsion.norm(), 1e-12) << clearance;
            continue;
        }
        EXPECT_GT(repulsion.norm(), previousMagnitude) << clearance;
        EXPECT_GT(repulsion.normalized().dot((p - center).normalized()), 1.0 - 1e-6) << clearance;
        previousMagnitude = repulsion.norm();
    }
    // Close enough, the push beats the pull: the net force points away from the sphere.
    const Vec3 close(10, 10 + 2.0 + s.vehicleRadius + 0.3, 5);
    EXPECT_GT(withSphere.force(close, 10.0, 0.0, request).y(), 0.0);
}

TEST(ApfPlanner, ForcePushesAwayFromTheNet)
{
    // cageWorld(): radius 10 m, depth 10 m, net clearance 1 m. A reference of one point at p
    // leaves no attraction: what remains is the net's push.
    const LocalPlannerSettings s = testSettings();
    ApfPlanner planner(global::test::cageWorld(), s);
    const LocalPlanRequest request;
    const Vec3 nearWall(7.5, 0, 4); // 1 m from the wall's allowed margin
    planner.setReference({nearWall});
    const Vec3 wall = planner.force(nearWall, 0.0, 0.0, request);
    EXPECT_GT(wall.norm(), 0.0);
    EXPECT_GT(wall.normalized().dot(-Vec3::UnitX()), 1.0 - 1e-9); // radially inwards
    const Vec3 nearBottom(0, 0, 7.5);                             // 1 m above the bottom's allowed margin (z is depth)
    planner.setReference({nearBottom});
    const Vec3 bottom = planner.force(nearBottom, 0.0, 0.0, request);
    EXPECT_GT(bottom.norm(), 0.0);
    EXPECT_GT(bottom.normalized().dot(-Vec3::UnitZ()), 1.0 - 1e-9); // upwards
    const Vec3 middle(1, 1, 4);
    planner.setReference({middle});
    EXPECT_LT(planner.force(middle, 0.0, 0.0, request).norm(), 1e-12);
}

TEST(ApfPlanner, ForcePushesAwayFromWhereAMovingObstacleWillBe)
{
    const LocalPlannerSettings s = testSettings();
    ApfPlanner planner(global::test::emptyWorld(), s);
    const Vec3 p(10, 12, 5);
    planner.setReference({p}); // no attraction
    LocalPlanRequest request;
    local::MovingObstacleEstimate o;
    o.radius = 0.5;
    o.position = Vec3(10, 4, 5); // far now, right below p at t = 6
    o.velocity = Vec3(0, 1, 0);
    request.movingObstacles = {o};
    EXPECT_LT(planner.force(p, 0.0, 0.0, request).norm(), 1e-12);
    const Vec3 later = planner.force(p, 0.0, 6.5, request); // the obstacle at (10, 10.5, 5)
    EXPECT_GT(later.norm(), 0.0);
    EXPECT_GT(later.normalized().dot(Vec3::UnitY()), 1.0 - 1e-9);
}

TEST(ApfPlanner, FreeWaterReachesTheGoalMakingProgressEveryCycle)
{
    const auto world = global::test::emptyWorld();
    const LocalPlannerSettings s = testSettings();
    ApfPlanner planner(world, s);
    const Vec3 start(2, 10, 5), goal(18, 10, 5);
    const Flight flight = fly(planner, *world, start, goal, 60.0);
    ASSERT_TRUE(flight.reached);
    EXPECT_EQ(flight.fallbacks, 0);
    // Every cycle gets closer by about what the vehicle flies in a cycle.
    for (std::size_t i = 1; i < flight.goalDistances.size(); ++i)
        EXPECT_LT(flight.goalDistances[i], flight.goalDistances[i - 1] - 0.9 * s.speed * s.cyclePeriod()) << i;
    EXPECT_LE(flight.time, (goal - start).norm() / s.speed + 1.0);

    // At the goal it stays, by closed form.
    const LocalPlanRequest atGoal = requestAt(*world, flight.time, goal);
    const LocalPlanResult r = planner.plan(atGoal);
    EXPECT_EQ(r.status, LocalPlanStatus::ClosedForm);
    EXPECT_EQ(r.path, Path{goal});
    EXPECT_FALSE(r.stuck);
}

TEST(ApfPlanner, PlansStayInsideTheBoundsAndWithinTheHorizon)
{
    // A reference that leaves the workspace: the states are clamped to it.
    const auto world = corridorWorld();
    const LocalPlannerSettings s = testSettings();
    ApfPlanner planner(world, s);
    planner.setReference({Vec3(35, 0, 3), Vec3(45, 0, 3)});
    const LocalPlanRequest request = requestAt(*world, 0.0, Vec3(35, 0, 3));
    const LocalPlanResult r = planner.plan(request);
    test::expectContract(*world, r, request, s, "towards the bounds");
    EXPECT_LE(static_cast<int>(r.path.size()), s.horizon + 1);
    for (const Vec3 &x : r.path)
        EXPECT_GE(environment::boundsMargin(world->bounds(), x), 0.0);
    for (std::size_t i = 1; i < r.path.size(); ++i)
        EXPECT_LE((r.path[i] - r.path[i - 1]).norm(), s.step + kEps) << i;
}

TEST(ApfPlanner, FollowsAGlobalPathAroundAnObstacleWithClearance)
{
    // The global path around the sphere of sphereWorld(), from the registry's RRT*.
    const auto world = global::test::sphereWorld();
    const LocalPlannerSettings s = testSettings();
    global::PlanRequest leg;
    leg.start = Vec3(2, 10, 5);
    leg.goal = Vec3(18, 10, 5);
    leg.vehicleRadius = s.vehicleRadius;
    leg.step = s.step;
    const auto globalPlanner = planners::globalPlanners().create("RRTstar", world);
    ASSERT_TRUE(globalPlanner);
    const global::PlanResult route = globalPlanner->plan(leg);
    ASSERT_TRUE(route.usable()) << route.message;
    // The straight line would hit the sphere.
    ASSERT_FALSE(world->segmentIsFree(leg.start, leg.goal, s.vehicleRadius));

    ApfPlanner planner(world, s);
    const Flight flight = fly(planner, *world, leg.start, leg.goal, 60.0, route.waypoints);
    EXPECT_TRUE(flight.reached);
    EXPECT_GE(flight.minStaticClearance, acceptedClearance(s));
}

TEST(ApfPlanner, ObstacleNearTheStraightReferenceIsPushedAround)
{
    // The reference runs 0.5 m beside a sphere's centre, straight through it: the field alone
    // takes the vehicle round, never closer than a checked plan allows.
    const auto world = corridorWorld({Sphere{Vec3(12, 0.5, 3), 1.5}});
    const LocalPlannerSettings s = testSettings();
    ApfPlanner planner(world, s);
    const Flight flight = fly(planner, *world, Vec3(0, 0, 3), Vec3(25, 0, 3), 60.0);
    EXPECT_TRUE(flight.reached);
    EXPECT_GE(flight.minStaticClearance, acceptedClearance(s));
}

TEST(ApfPlanner, LocalMinimumEndsInAHoldOrStuckNotACollision)
{
    // A sphere straight ahead on the reference, centred on it: attraction and repulsion are
    // collinear, so the field has a minimum in front of the sphere and no way round.
    const auto world = corridorWorld({Sphere{Vec3(10, 0, 3), 2.0}});
    LocalPlannerSettings s = testSettings();
    s.stuckTime = 3.0;
    ApfPlanner planner(world, s);
    const Vec3 goal(20, 0, 3);
    const Flight flight = fly(planner, *world, Vec3(0, 0, 3), goal, 20.0);
    EXPECT_FALSE(flight.reached);
    EXPECT_GE(flight.minStaticClearance, acceptedClearance(s));
    // It got as far as the sphere allows, then no further.
    EXPECT_LT(flight.goalDistances.back(), (goal - Vec3(0, 0, 3)).norm() - 4.0);
    // And says so: stuck, once stuckTime has passed since the last progress (5 cm) it made.
    double best = flight.goalDistances.front(), lastProgress = 0.0;
    for (std::size_t i = 0; i < flight.goalDistances.size(); ++i)
    {
        if (flight.goalDistances[i] < best - 0.05)
        {
            best = flight.goalDistances[i];
            lastProgress = static_cast<double>(i) * s.cyclePeriod();
        }
    }
    ASSERT_TRUE(flight.firstStuckTime.has_value());
    EXPECT_GE(*flight.firstStuckTime, lastProgress + s.stuckTime - s.cyclePeriod() - kEps);
    EXPECT_LE(*flight.firstStuckTime, lastProgress + s.stuckTime + 2 * s.cyclePeriod() + kEps);
}

TEST(ApfPlanner, MovingObstacleOnThePathIsAvoidedOrHeldFor)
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
    ApfPlanner planner(world, s);
    planner.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
    const Path straight{Vec3(0, 0, 3), Vec3(10, 0, 3)};
    ASSERT_FALSE(local::checkPlan(*world, straight, request, s).movingFree);
    const LocalPlanResult r = planner.plan(request);
    test::expectContract(*world, r, request, s, "head-on");
    EXPECT_NE(r.status, LocalPlanStatus::Failed) << r.reason;
    EXPECT_GE(local::predictedClearance(r.path, request.time, s.speed, request.movingObstacles, s.vehicleRadius,
                                        local::kPredictionTimeStep, s.commitTime),
              local::kMovingAcceptanceFraction * s.movingObstacleMargin - 1e-9);
}

TEST(ApfPlanner, CrossingMovingObstacleIsNeverHit)
{
    // Crosses the straight path at x = 10 exactly when the vehicle would be there (t = 10 s).
    const environment::MotionModel crossing(environment::ConstantVelocityMotion{Vec3(10, -10, 3), Vec3(0, 1, 0)});
    const auto world = corridorWorld({}, {environment::MovingObstacle{1.0, crossing}});
    const LocalPlannerSettings s = testSettings();
    ASSERT_LT((Vec3(10, 0, 3) - crossing.position(10.0)).norm(), 1.0 + s.vehicleRadius);
    for (const bool known : {true, false})
    {
        ApfPlanner planner(world, s);
        const Flight flight = fly(planner, *world, Vec3(0, 0, 3), Vec3(25, 0, 3), 60.0, {}, known);
        EXPECT_TRUE(flight.reached) << "known motion " << known;
        EXPECT_GT(flight.minMovingDistance, 0.0) << "known motion " << known;
    }
}

TEST(ApfPlanner, FastCrossingObstacleIsNeverHit)
{
    // 3 m/s across the straight path at x = 10 when the vehicle would be there: fast enough to
    // pass between the states of a plan, where the field does not look but the plan check does.
    const environment::MotionModel crossing(environment::ConstantVelocityMotion{Vec3(10, -30, 3), Vec3(0, 3, 0)});
    const auto world = corridorWorld({}, {environment::MovingObstacle{1.0, crossing}});
    const LocalPlannerSettings s = testSettings();
    ApfPlanner planner(world, s);
    const Flight flight = fly(planner, *world, Vec3(0, 0, 3), Vec3(25, 0, 3), 60.0);
    EXPECT_TRUE(flight.reached);
    EXPECT_GT(flight.minMovingDistance, 0.0);
}

TEST(ApfPlanner, APathBeyondTheVehicleLimitsIsNotHandedOut)
{
    // The field knows no turn limit: heading away from the goal, its path turns about; the
    // plan check rejects it and the vehicle holds, saying why.
    const auto world = corridorWorld();
    LocalPlannerSettings s = testSettings();
    s.maxTurnAngle = 0.35; // 20 degrees
    ApfPlanner planner(world, s);
    planner.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
    const LocalPlanRequest request = requestAt(*world, 0.0, Vec3(0, 0, 3), Vec3(-1, 0, 0));
    const LocalPlanResult r = planner.plan(request);
    test::expectContract(*world, r, request, s, "turning about");
    EXPECT_TRUE(r.status == LocalPlanStatus::Hold || r.status == LocalPlanStatus::Evade) << local::toString(r.status);
    EXPECT_NE(r.reason.find("potential-field path rejected"), std::string::npos) << r.reason;
    // Without the limit the same field path is fine.
    ApfPlanner unlimited(world, testSettings());
    unlimited.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
    EXPECT_EQ(unlimited.plan(request).status, LocalPlanStatus::Planned);
}

TEST(ApfPlanner, ReportsStuckAfterStuckTimeWithoutProgress)
{
    // The vehicle does not move (say its thrusters failed) although every plan is fine.
    const auto world = corridorWorld();
    LocalPlannerSettings s = testSettings();
    s.stuckTime = 2.0;
    ApfPlanner planner(world, s);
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
    // A new reference starts the clock again.
    planner.setReference(reference);
    EXPECT_FALSE(planner.plan(requestAt(*world, 5.0, Vec3(0, 0, 3))).stuck);
    EXPECT_FALSE(planner.plan(requestAt(*world, 6.0, Vec3(0, 0, 3))).stuck);
    // Progress does too: 1 m along the reference at t = 6.8, then still until stuckTime has passed again.
    EXPECT_FALSE(planner.plan(requestAt(*world, 6.8, Vec3(1, 0, 3))).stuck);
    EXPECT_FALSE(planner.plan(requestAt(*world, 8.0, Vec3(1, 0, 3))).stuck);
    EXPECT_TRUE(planner.plan(requestAt(*world, 9.2, Vec3(1, 0, 3))).stuck);
}

TEST(ApfPlanner, ClutteredCaseStudyIsFlownWithinThePlanChecks)
{
    // Case study 1 (nine spheres), along its global path: every plan checked, no contact.
    const mission::Scenario scenario = global::test::loadScenario("case1_cluttered");
    const std::vector<global::test::Leg> legs = global::test::legsOf(scenario);
    ASSERT_FALSE(legs.empty());
    const auto globalPlanner = planners::globalPlanners().create(scenario.planner.global.algorithm, scenario.world);
    ASSERT_TRUE(globalPlanner);
    const global::PlanResult route = globalPlanner->plan(legs.front().request);
    ASSERT_TRUE(route.usable()) << route.message;
    LocalPlannerSettings s = testSettings();
    s.horizon = scenario.planner.horizon;
    s.step = scenario.planner.step;
    s.rateHz = scenario.planner.rateHz;
    s.vehicleRadius = scenario.vehicles.front().radius;
    s.speed = scenario.vehicles.front().speed;
    s.safetyMargin = scenario.planner.local.safetyMargin;
    ApfPlanner planner(scenario.world, s);
    const Flight flight = fly(planner, *scenario.world, legs.front().request.start, legs.front().request.goal,
                              scenario.limits.timeS, route.waypoints);
    EXPECT_TRUE(flight.reached);
    EXPECT_GE(flight.minStaticClearance, acceptedClearance(s));
}

TEST(ApfPlanner, OptionsAreReadFromTheScenarioAndChecked)
{
    std::vector<OptionProblem> problems;
    const ApfOptions o = ApfOptions::read({{"lookahead", "4.5"}, {"repulsion", "3"}}, &problems);
    EXPECT_TRUE(problems.empty());
    EXPECT_DOUBLE_EQ(o.lookahead, 4.5);
    EXPECT_DOUBLE_EQ(o.repulsion, 3.0);
    EXPECT_DOUBLE_EQ(o.attraction, ApfOptions{}.attraction);
    ApfOptions::read({{"lookahead", "0"}, {"pull", "1"}}, &problems);
    ASSERT_EQ(problems.size(), 2u);
    EXPECT_EQ(problems[0].key, "lookahead");
    EXPECT_EQ(problems[1].key, "pull");
    EXPECT_TRUE(planners::localPlanners().optionProblems("apf", {{"influence", "3"}}).empty());

    ApfOptions bad;
    bad.lookahead = -1.0;
    EXPECT_NE(bad.validate().find("lookahead"), std::string::npos);
    EXPECT_THROW(ApfPlanner(global::test::sphereWorld(), testSettings(), bad), std::invalid_argument);
}

} // namespace auvplan::baselines
