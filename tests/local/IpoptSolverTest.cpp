// The Ipopt adapter: solutions, and every way a solve can end mapping to its own status.
#include "local/IpoptSolver.h"

#include "tests/local/NlpTestProblems.h"

#include <gtest/gtest.h>

#include <set>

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

using test::obstacleOnTheLine;
using test::straightProblem;
} // namespace

TEST(IpoptSolver, TheDisturbanceCostBendsThePathAwayFromTheFish)
{
    // Fish 0.5 m off the middle of a straight leg: without the cost the line is optimal; with
    // it the path keeps farther from them, for a little more length.
    NmpcProblemSpec spec = straightProblem(10);
    const NmpcProblem plain(spec);
    DisturbanceTerm d;
    d.radius = 3.0;
    d.centres = {Vec3(5, -0.5, 2), Vec3(6, -0.6, 2)};
    d.weights = {20.0, 20.0};
    spec.disturbance = d;
    const NmpcProblem fish(spec);
    IpoptSolver solver;
    const SolveReport a = solver.solve(plain, untimed());
    const SolveReport b = solver.solve(fish, untimed());
    ASSERT_EQ(a.status, SolverStatus::Converged) << a.message;
    ASSERT_EQ(b.status, SolverStatus::Converged) << b.message;
    const auto nearest = [&](const NmpcProblem &p, const SolveReport &r)
    {
        double best = 1e9;
        for (const Vec3 &s : p.states(r.x.data()))
            best = std::min(best, (s - d.centres[0]).norm());
        return best;
    };
    EXPECT_NEAR(nearest(plain, a), 0.5, 1e-3);
    EXPECT_GT(nearest(fish, b), 1.5);
    EXPECT_LT(fish.objective(b.x.data()), fish.objective(a.x.data())); // and the solver found the better path
    const auto length = [](const std::vector<Vec3> &s)
    {
        double l = 0.0;
        for (std::size_t i = 0; i + 1 < s.size(); ++i)
            l += (s[i + 1] - s[i]).norm();
        return l;
    };
    EXPECT_LT(length(fish.states(b.x.data())), 1.25 * length(plain.states(a.x.data())));
}

TEST(IpoptSolver, TheFollowTermHoldsACurvedReference)
{
    // A reference bowed 1 m off the straight leg (an arc of the net at the standoff): the
    // thesis's objective cuts the corner to the line; holding the reference keeps the path on it.
    NmpcProblemSpec spec = straightProblem(10);
    const NmpcProblem plain(spec);
    FollowTerm f;
    f.weight = 10.0;
    const Vec3 a = spec.start;
    const Vec3 b = spec.end;
    for (int i = 0; i <= spec.intervals; ++i)
    {
        const double u = static_cast<double>(i) / spec.intervals;
        f.points.push_back(a + u * (b - a) + Vec3(0.0, 4.0 * u * (1.0 - u), 0.0));
    }
    spec.follow = f;
    const NmpcProblem held(spec);
    IpoptSolver solver;
    const SolveReport ra = solver.solve(plain, untimed());
    const SolveReport rb = solver.solve(held, untimed());
    ASSERT_EQ(ra.status, SolverStatus::Converged) << ra.message;
    ASSERT_EQ(rb.status, SolverStatus::Converged) << rb.message;
    const auto worst = [&](const NmpcProblem &p, const SolveReport &r)
    {
        double w = 0.0;
        const auto states = p.states(r.x.data());
        for (std::size_t i = 1; i + 1 < states.size(); ++i)
            w = std::max(w, (states[i] - f.points[i]).norm());
        return w;
    };
    EXPECT_GT(worst(plain, ra), 0.9); // the line is 1 m off the reference's middle
    EXPECT_LT(worst(held, rb), 0.1);
}

TEST(IpoptSolver, UnconstrainedOptimumIsTheEvenlySpacedLine)
{
    const NmpcProblem problem(straightProblem(5));
    IpoptSolver solver;
    const SolveReport report = solver.solve(problem, untimed());
    ASSERT_EQ(report.status, SolverStatus::Converged) << report.message;
    EXPECT_EQ(report.backendStatus, "Solve_Succeeded");
    EXPECT_EQ(report.backendCode, 0);
    const auto states = problem.states(report.x.data());
    for (int i = 0; i <= 5; ++i)
        EXPECT_NEAR((states[static_cast<std::size_t>(i)] - Vec3(2.0 * i, 0, 2)).norm(), 0.0, 1e-4);
    EXPECT_NEAR(report.objective, 5 * 4.0, 1e-3); // eq. (3): five segments of 2 m
}

TEST(IpoptSolver, AvoidsAnObstacleOnTheStraightPath)
{
    const NmpcProblemSpec spec = obstacleOnTheLine();
    const NmpcProblem problem(spec);
    IpoptSolver solver;
    const SolveReport report = solver.solve(problem, untimed());
    ASSERT_TRUE(isConverged(report.status)) << report.message;
    const auto states = problem.states(report.x.data());
    for (std::size_t i = 0; i + 1 < states.size(); ++i)
    {
        EXPECT_GE((states[i] - spec.obstacles[0].center).norm(), 1.5 - 1e-4) << i;
        EXPECT_GE((0.5 * (states[i] + states[i + 1]) - spec.obstacles[0].center).norm(), 1.5 - 1e-4) << i;
    }
    EXPECT_LE(report.maxViolation, 1e-4);
    // It went around on the side it started on.
    EXPECT_GT(states[5].y(), 1.0);
}

TEST(IpoptSolver, BackendOptionsBelongToTheBackendAndSolveOptionsToTheirSolve)
{
    const NmpcProblem problem(straightProblem(5));
    // An option only Ipopt has: a negative objective scaling makes it maximise the path
    // length, which does not converge, in every solve of that backend.
    IpoptOptions maximising;
    maximising.named = {{"obj_scaling_factor", "-1"}};
    IpoptSolver odd(maximising);
    EXPECT_FALSE(isConverged(odd.solve(problem, untimed()).status));
    EXPECT_FALSE(isConverged(odd.solve(problem, untimed()).status));
    // Another backend is not affected.
    IpoptSolver plain;
    const SolveReport report = plain.solve(problem, untimed());
    EXPECT_EQ(report.status, SolverStatus::Converged) << report.message;
    EXPECT_NEAR(report.objective, 5 * 4.0, 1e-3);
    // A solve's own options apply to that solve only: one iteration, then as many as it needs.
    const NmpcProblem hard(obstacleOnTheLine());
    SolveOptions once = untimed();
    once.maxIterations = 1;
    EXPECT_EQ(plain.solve(hard, once).status, SolverStatus::NoConvergence);
    EXPECT_EQ(plain.solve(hard, untimed()).status, SolverStatus::Converged);
    // The derivative checker's options do not stay either.
    EXPECT_GE(plain.derivativeCheckErrors(hard), 0);
    const SolveReport after = plain.solve(hard, untimed());
    EXPECT_EQ(after.status, SolverStatus::Converged) << after.message;
}

TEST(IpoptSolver, EveryFailureHasItsOwnStatus)
{
    IpoptSolver solver;
    const NmpcProblem hard(obstacleOnTheLine());

    SolveOptions oneIteration = untimed();
    oneIteration.maxIterations = 1;
    const SolveReport stopped = solver.solve(hard, oneIteration);
    EXPECT_EQ(stopped.status, SolverStatus::NoConvergence);
    EXPECT_EQ(stopped.backendStatus, "Maximum_Iterations_Exceeded");
    EXPECT_EQ(stopped.backendCode, -1);

    SolveOptions noTime;
    noTime.wallTimeLimitS = 1e-9;
    const SolveReport timeout = solver.solve(hard, noTime);
    EXPECT_EQ(timeout.status, SolverStatus::Timeout) << timeout.message;
    EXPECT_EQ(timeout.backendStatus, "User_Requested_Stop"); // auvplan's deadline stopped Ipopt

    IpoptOptions badOption;
    badOption.named = {{"no_such_option", "1"}};
    const SolveReport refused = IpoptSolver(badOption).solve(hard, untimed());
    EXPECT_EQ(refused.status, SolverStatus::InvalidInput);
    EXPECT_EQ(refused.backendStatus, "Invalid_Option");

    SolveOptions invalid;
    invalid.wallTimeLimitS = -1;
    EXPECT_EQ(solver.solve(hard, invalid).status, SolverStatus::InvalidInput);

    NmpcProblemSpec broken = obstacleOnTheLine();
    broken.initialGuess.resize(3);
    EXPECT_EQ(solver.solve(NmpcProblem(broken), untimed()).status, SolverStatus::InvalidInput);

    solver.injectFault(EvaluationFault::NanInObjective);
    const SolveReport nan = solver.solve(hard, untimed());
    EXPECT_FALSE(isConverged(nan.status)) << toString(nan.status);
    solver.injectFault(EvaluationFault::NanInConstraints);
    const SolveReport nanG = solver.solve(hard, untimed());
    EXPECT_FALSE(isConverged(nanG.status)) << toString(nanG.status);
    solver.injectFault(EvaluationFault::EvaluationFails);
    const SolveReport fails = solver.solve(hard, untimed());
    EXPECT_FALSE(isConverged(fails.status)) << toString(fails.status);
    EXPECT_FALSE(fails.hasFeasiblePoint());
    solver.injectFault(EvaluationFault::None);
    EXPECT_TRUE(isConverged(solver.solve(hard, untimed()).status));
}

TEST(IpoptSolver, InfeasibleProblemIsReportedNotSolved)
{
    // Both ends inside a huge sphere and the states boxed in: no way out.
    NmpcProblemSpec spec = straightProblem(6);
    NlpObstacle o;
    o.center = Vec3(5, 0, 2);
    o.keepOut = 50.0;
    spec.obstacles = {o};
    for (int i = 1; i < spec.intervals; ++i)
        spec.clearanceTerms.push_back({0, i, 0.0});
    spec.hasStateBounds = true;
    spec.stateBounds = {Vec3(-1, -3, 0), Vec3(11, 3, 4)};
    IpoptSolver solver;
    SolveOptions options;
    options.wallTimeLimitS = 10.0; // let Ipopt reach its own verdict
    options.maxIterations = 500;
    const SolveReport report = solver.solve(NmpcProblem(spec), options);
    EXPECT_FALSE(isConverged(report.status)) << toString(report.status);
    EXPECT_TRUE(report.status == SolverStatus::Infeasible || report.status == SolverStatus::NoConvergence)
        << toString(report.status) << " violation " << report.maxViolation;
    EXPECT_FALSE(report.hasFeasiblePoint());
}

TEST(IpoptSolver, StatusNamesAreDistinct)
{
    std::set<std::string> names;
    for (int s = 0; s <= static_cast<int>(SolverStatus::InvalidInput); ++s)
        names.insert(toString(static_cast<SolverStatus>(s)));
    EXPECT_EQ(names.size(), static_cast<std::size_t>(SolverStatus::InvalidInput) + 1);
    EXPECT_TRUE(isConverged(SolverStatus::Converged));
    EXPECT_TRUE(isConverged(SolverStatus::Feasible));
    EXPECT_FALSE(isConverged(SolverStatus::Timeout));
    EXPECT_FALSE(isConverged(SolverStatus::NoConvergence));
}

} // namespace auvplan::local
