// Active Perception (eq. 7, thesis Figure 5): the state nearest the point of interest is
// pulled to within observation distance without touching it.
#include "local/ActivePerception.h"

#include "local/IpoptSolver.h"

#include <gtest/gtest.h>

namespace auvplan::local
{
namespace
{
/// No deadline to speak of: these tests are about the solution, not the time (the machines
/// are shared, and under the sanitizers a solve takes several times longer).
SolveOptions untimed()
{
    SolveOptions options;
    options.wallTimeLimitS = 30.0;
    return options;
}

Path straight(int n)
{
    Path p;
    for (int i = 0; i <= n; ++i)
        p.push_back(Vec3(i, 0, 2));
    return p;
}
} // namespace

TEST(ActivePerception, ChoosesTheNearestStateOfThePointInReach)
{
    PerceptionSettings s;
    s.reach = 6.0;
    const std::vector<PointOfInterestTarget> pois{{0, Vec3(4.2, 4, 2)}, {1, Vec3(30, 0, 0)}};
    const auto choice = activePerception(straight(10), pois, s);
    ASSERT_TRUE(choice.has_value());
    EXPECT_EQ(choice->poi, 0);
    EXPECT_EQ(choice->term.state, 4);
    EXPECT_DOUBLE_EQ(choice->term.minDistance, s.vehicleRadius + s.touchMargin);
    EXPECT_LE(choice->term.maxDistance, s.vehicleRadius + s.observationDistance);
    // Out of reach: nothing.
    EXPECT_FALSE(activePerception(straight(10), {{1, Vec3(30, 0, 0)}}, s).has_value());
    EXPECT_FALSE(activePerception(straight(1), pois, s).has_value());
}

TEST(ActivePerception, APointTheGlobalPathDetoursToAttractsAStraightInitialPath)
{
    // The global path within the horizon makes a detour to a viewpoint 2 m from the point;
    // the straight initial path between its ends passes 8 m away, beyond reach.
    PerceptionSettings s;
    s.reach = 6.0;
    const Vec3 poi(5, 8, 2);
    const Path reference{Vec3(0, 0, 2), Vec3(5, 6, 2), Vec3(10, 0, 2)};
    EXPECT_FALSE(activePerception(straight(10), {{3, poi}}, s).has_value());
    const auto choice = activePerception(straight(10), {{3, poi}}, s, reference);
    ASSERT_TRUE(choice.has_value());
    EXPECT_EQ(choice->poi, 3);
    EXPECT_EQ(choice->term.state, 5); // the initial path's state nearest the point
    // A point far from both is still out of reach.
    EXPECT_FALSE(activePerception(straight(10), {{4, Vec3(5, 20, 2)}}, s, reference).has_value());
}

TEST(ActivePerception, TheSolvedPathComesWithinObservationDistance)
{
    PerceptionSettings s;
    const Vec3 poi(5, 4, 2);
    const auto choice = activePerception(straight(10), {{0, poi}}, s);
    ASSERT_TRUE(choice);
    NmpcProblemSpec spec;
    spec.start = Vec3(0, 0, 2);
    spec.end = Vec3(10, 0, 2);
    spec.intervals = 10;
    spec.initialGuess = straight(10);
    spec.perception = choice->term;
    const NmpcProblem problem(spec);
    IpoptSolver solver;
    const SolveReport report = solver.solve(problem, untimed());
    ASSERT_TRUE(isConverged(report.status)) << report.message;
    const Path solved = problem.states(report.x.data());
    const double d = (solved[static_cast<std::size_t>(choice->term.state)] - poi).norm();
    EXPECT_LE(d, choice->term.maxDistance + 1e-3);
    EXPECT_GT(d, s.vehicleRadius); // does not touch it
    EXPECT_TRUE(
        isObserved(solved[static_cast<std::size_t>(choice->term.state)], poi, s.vehicleRadius, s.observationDistance));
    EXPECT_NEAR(report.x.back(), 0.0, 1e-4); // the soft bound holds: no slack used
}

TEST(ActivePerception, AnUnreachablePointDoesNotMakeTheProblemInfeasible)
{
    PerceptionSettings s;
    s.reach = 10.0;
    const Vec3 poi(5, 8, 2); // beyond the wall at y = 3
    const auto choice = activePerception(straight(10), {{0, poi}}, s);
    ASSERT_TRUE(choice);
    NmpcProblemSpec spec;
    spec.start = Vec3(0, 0, 2);
    spec.end = Vec3(10, 0, 2);
    spec.intervals = 10;
    spec.initialGuess = straight(10);
    spec.hasStateBounds = true;
    spec.stateBounds = {Vec3(-1, -3, 0), Vec3(11, 3, 4)};
    spec.perception = choice->term;
    const NmpcProblem problem(spec);
    IpoptSolver solver;
    const SolveReport report = solver.solve(problem, untimed());
    ASSERT_TRUE(isConverged(report.status)) << report.message;
    EXPECT_GT(report.x.back(), 0.0); // the slack takes what cannot be reached
    const Path solved = problem.states(report.x.data());
    EXPECT_NEAR(solved[static_cast<std::size_t>(choice->term.state)].y(), 3.0, 1e-3);
}
} // namespace auvplan::local
