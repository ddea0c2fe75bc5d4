// The NLopt SLSQP adapter behind the NlpSolver interface: the same contract as the Ipopt
// backend (IpoptSolverTest.cpp): known optima, constraints and bounds held, agreement with
// Ipopt, the statuses of an iteration limit, a deadline, invalid input and an infeasible
// problem, and the NMPC on it.
#include "local/NloptSolver.h"

#include "local/IpoptSolver.h"
#include "local/NmpcPlanner.h"
#include "local/PlanCheck.h"
#include "tests/local/NlpTestProblems.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

namespace auvplan::local
{
namespace
{
/// No deadline to speak of: these tests are about the solution, not the time.
SolveOptions untimed()
{
    SolveOptions options;
    options.wallTimeLimitS = 30.0;
    options.maxIterations = 1000;
    return options;
}

using test::obstacleOnTheLine;
using test::straightProblem;

/// Smallest distance of the states and segment midpoints of @p states from @p center.
double closestApproach(const std::vector<Vec3> &states, const Vec3 &center)
{
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < states.size(); ++i)
        d = std::min({d, (states[i] - center).norm(), (0.5 * (states[i] + states[i + 1]) - center).norm()});
    return d;
}
} // namespace

TEST(NloptSolver, UnconstrainedOptimumIsTheEvenlySpacedLine)
{
    const NmpcProblem problem(straightProblem(5));
    NloptSolver solver;
    EXPECT_EQ(solver.name(), "nlopt-slsqp");
    const SolveReport report = solver.solve(problem, untimed());
    ASSERT_EQ(report.status, SolverStatus::Converged) << report.message;
    ASSERT_EQ(report.x.size(), static_cast<std::size_t>(problem.numVariables()));
    const auto states = problem.states(report.x.data());
    for (int i = 0; i <= 5; ++i)
        EXPECT_NEAR((states[static_cast<std::size_t>(i)] - Vec3(2.0 * i, 0, 2)).norm(), 0.0, 1e-4) << i;
    EXPECT_NEAR(report.objective, 5 * 4.0, 1e-3); // eq. (3): five segments of 2 m
    EXPECT_NEAR(report.objective, problem.objective(report.x.data()), 1e-12);
    EXPECT_GE(report.iterations, 1);
    EXPECT_GE(report.wallTimeS, 0.0);
}

TEST(NloptSolver, AvoidsAnObstacleOnTheStraightPath)
{
    const NmpcProblemSpec spec = obstacleOnTheLine();
    const NmpcProblem problem(spec);
    NloptSolver solver;
    const SolveReport report = solver.solve(problem, untimed());
    ASSERT_TRUE(isConverged(report.status)) << report.message;
    EXPECT_TRUE(report.hasFeasiblePoint());
    EXPECT_LE(report.maxViolation, 1e-4);
    EXPECT_NEAR(report.maxViolation, problem.maxViolation(report.x.data()), 1e-12);
    const auto states = problem.states(report.x.data());
    EXPECT_GE(closestApproach(states, spec.obstacles[0].center), spec.obstacles[0].keepOut - 1e-4);
    // It went around on the side it started on.
    EXPECT_GT(states[5].y(), 1.0);
    // The ends are fixed.
    EXPECT_EQ(states.front(), spec.start);
    EXPECT_EQ(states.back(), spec.end);
}

TEST(NloptSolver, StateBoundsAreHeld)
{
    // The obstacle on the line and the states boxed into a 0.2 m thick slab around z = 2:
    // the way round is in the plane, never over or under.
    NmpcProblemSpec spec = obstacleOnTheLine();
    spec.hasStateBounds = true;
    spec.stateBounds = {Vec3(-1, -3, 1.9), Vec3(11, 3, 2.1)};
    for (std::size_t i = 1; i + 1 < spec.initialGuess.size(); ++i)
        spec.initialGuess[i].z() = 3.0; // outside the slab: the solver starts from the nearest point inside
    const NmpcProblem problem(spec);
    NloptSolver solver;
    const SolveReport report = solver.solve(problem, untimed());
    ASSERT_TRUE(isConverged(report.status)) << report.message;
    const auto states = problem.states(report.x.data());
    for (std::size_t i = 1; i + 1 < states.size(); ++i)
    {
        EXPECT_GE(states[i].z(), 1.9) << i;
        EXPECT_LE(states[i].z(), 2.1) << i;
        EXPECT_LE(std::abs(states[i].y()), 3.0) << i;
    }
    EXPECT_GE(closestApproach(states, spec.obstacles[0].center), spec.obstacles[0].keepOut - 1e-4);
}

TEST(NloptSolver, FindsTheOptimumIpoptFinds)
{
    // The obstacle on the line with the states kept on its +y side and near z = 2, so that the
    // NLP has one local optimum: both methods find it.
    NmpcProblemSpec spec = obstacleOnTheLine();
    spec.hasStateBounds = true;
    spec.stateBounds = {Vec3(-1, 0, 1.9), Vec3(11, 3, 2.1)};
    const NmpcProblem problem(spec);
    NloptSolver slsqp;
    IpoptOptions full;
    full.lightweightLinearAlgebra = false; // Ipopt would stop at its first acceptable iterate
    IpoptSolver ipopt(full);
    SolveOptions tight = untimed();
    tight.tolerance = 1e-6;
    tight.acceptableTolerance = 1e-6;
    const SolveReport a = slsqp.solve(problem, tight);
    const SolveReport b = ipopt.solve(problem, tight);
    ASSERT_TRUE(isConverged(a.status)) << a.message;
    ASSERT_TRUE(isConverged(b.status)) << b.message;
    EXPECT_NEAR(a.objective, b.objective, 1e-5 * b.objective) << toString(a.status) << ", " << toString(b.status);
    const auto sa = problem.states(a.x.data());
    const auto sb = problem.states(b.x.data());
    for (std::size_t i = 0; i < sa.size(); ++i)
        EXPECT_LT((sa[i] - sb[i]).norm(), 1e-3) << i;
}

TEST(NloptSolver, TheIterationLimitIsHeldAndReported)
{
    const NmpcProblem hard(obstacleOnTheLine());
    NloptSolver solver;
    for (const int limit : {1, 3})
    {
        SolveOptions options = untimed();
        options.maxIterations = limit;
        const SolveReport report = solver.solve(hard, options);
        EXPECT_EQ(report.status, SolverStatus::NoConvergence) << limit << ": " << report.message;
        EXPECT_EQ(report.backendStatus, "NLOPT_MAXEVAL_REACHED");
        EXPECT_LE(report.iterations, limit);
        EXPECT_FALSE(isConverged(report.status));
        // The last iterate is returned, with its violation measured.
        ASSERT_EQ(report.x.size(), static_cast<std::size_t>(hard.numVariables()));
        EXPECT_NEAR(report.maxViolation, hard.maxViolation(report.x.data()), 1e-12);
    }
    // The initial guess goes through the sphere: stopped at it, there is no feasible point.
    SolveOptions one = untimed();
    one.maxIterations = 1;
    EXPECT_FALSE(solver.solve(hard, one).hasFeasiblePoint());
}

TEST(NloptSolver, TheDeadlineIsReported)
{
    const NmpcProblem hard(obstacleOnTheLine());
    NloptSolver solver;
    SolveOptions noTime = untimed();
    noTime.wallTimeLimitS = 1e-9;
    const SolveReport report = solver.solve(hard, noTime);
    EXPECT_EQ(report.status, SolverStatus::Timeout) << report.message;
    EXPECT_FALSE(isConverged(report.status));
}

TEST(NloptSolver, InvalidInputIsRejectedBeforeSolving)
{
    NloptSolver solver;
    const NmpcProblem hard(obstacleOnTheLine());
    SolveOptions invalid = untimed();
    invalid.wallTimeLimitS = -1;
    const SolveReport badOptions = solver.solve(hard, invalid);
    EXPECT_EQ(badOptions.status, SolverStatus::InvalidInput);
    EXPECT_EQ(badOptions.iterations, 0);
    EXPECT_FALSE(badOptions.message.empty());

    NmpcProblemSpec broken = obstacleOnTheLine();
    broken.initialGuess.resize(3);
    const SolveReport badProblem = solver.solve(NmpcProblem(broken), untimed());
    EXPECT_EQ(badProblem.status, SolverStatus::InvalidInput);
    EXPECT_FALSE(badProblem.hasFeasiblePoint());
}

TEST(NloptSolver, OneIntervalHasNothingToOptimiseAndIsSolved)
{
    // n = 1 is a valid problem (NmpcProblemSpec: n >= 1) without free states: its only point,
    // the fixed segment, is the solution, as Ipopt says too.
    const NmpcProblem problem(straightProblem(1));
    ASSERT_EQ(problem.numVariables(), 0);
    NloptSolver slsqp;
    IpoptSolver ipopt;
    const SolveReport a = slsqp.solve(problem, untimed());
    const SolveReport b = ipopt.solve(problem, untimed());
    EXPECT_EQ(a.status, SolverStatus::Converged) << a.message;
    EXPECT_EQ(a.status, b.status) << b.message;
    EXPECT_NEAR(a.objective, (problem.spec().end - problem.spec().start).squaredNorm(), 1e-12); // eq. (3)
    EXPECT_NEAR(a.objective, b.objective, 1e-9);
    EXPECT_EQ(a.maxViolation, 0.0);
}

TEST(NloptSolver, InfeasibleProblemIsReportedNotSolved)
{
    // Both ends inside a huge sphere and the states boxed in: no way out. SLSQP may claim
    // success at an infeasible point; the adapter must not certify it.
    NmpcProblemSpec spec = straightProblem(6);
    NlpObstacle o;
    o.center = Vec3(5, 0, 2);
    o.keepOut = 50.0;
    spec.obstacles = {o};
    for (int i = 1; i < spec.intervals; ++i)
        spec.clearanceTerms.push_back({0, i, 0.0});
    spec.hasStateBounds = true;
    spec.stateBounds = {Vec3(-1, -3, 0), Vec3(11, 3, 4)};
    NloptSolver solver;
    const SolveReport report = solver.solve(NmpcProblem(spec), untimed());
    EXPECT_FALSE(isConverged(report.status)) << toString(report.status);
    EXPECT_GT(report.maxViolation, 1e-4);
    EXPECT_FALSE(report.hasFeasiblePoint());
}

TEST(NloptSolver, TheNmpcPlansWithIt)
{
    // Behind the NlpSolver interface, the NMPC's cycle with an obstacle across the straight path.
    environment::WorldDescription d;
    d.bounds = {Vec3(-5, -10, 0), Vec3(40, 10, 10)};
    d.obstacles = {environment::Sphere{Vec3(6, 0.1, 3), 1.5}};
    const auto world = environment::World::create(std::move(d));
    LocalPlannerSettings s;
    s.deterministic = true;
    NmpcPlanner planner(world, s, NmpcOptions{}, std::make_unique<NloptSolver>());
    planner.setReference({Vec3(0, 0, 3), Vec3(20, 0, 3)});
    LocalPlanRequest request;
    request.position = Vec3(0, 0, 3);
    const LocalPlanResult r = planner.plan(request);
    EXPECT_EQ(r.status, LocalPlanStatus::Optimal) << r.reason;
    ASSERT_TRUE(planner.lastCycle().solverStatus.has_value());
    EXPECT_TRUE(isConverged(*planner.lastCycle().solverStatus)) << planner.lastCycle().backendStatus;
    EXPECT_GE(r.solves, 1);
    const PlanCheckResult check = checkPlan(*world, r.path, request, s);
    EXPECT_TRUE(check.ok()) << check.reason;
    EXPECT_EQ(r.path.front(), request.position);
}

} // namespace auvplan::local
