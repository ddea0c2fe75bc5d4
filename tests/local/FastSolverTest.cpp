// The fast structured solver (issue 18) on small NLPs, against Ipopt on the same problems.
#include "local/FastSolver.h"

#include "local/IpoptSolver.h"
#include "tests/local/NlpTestProblems.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

// Every allocation of this test binary is counted, so that a test can see what a solve allocates.
namespace
{
std::atomic<long> gAllocations{0};
}
void *operator new(std::size_t size)
{
    ++gAllocations;
    if (void *p = std::malloc(size == 0 ? 1 : size))
        return p;
    throw std::bad_alloc();
}
// GCC 12 cannot see that the replaced operator new above is what these free.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void *p) noexcept
{
    std::free(p);
}
void operator delete(void *p, std::size_t) noexcept
{
    std::free(p);
}
#pragma GCC diagnostic pop

namespace auvplan::local
{
namespace
{
/// Tight tolerances and no acceptable stop: both solvers to the optimum. Both start the rows'
/// multipliers at 0 (auvplan's Ipopt options do: constr_mult_init_max 0).
SolveOptions tight()
{
    SolveOptions options;
    options.wallTimeLimitS = 30.0;
    options.tolerance = 1e-8;
    options.acceptableTolerance = 1e-8;
    options.maxIterations = 500;
    return options;
}

FastSolverOptions fastTight()
{
    FastSolverOptions o;
    o.acceptableIterations = 0;
    o.violationTolerance = 1e-8;
    o.complementarityTolerance = 1e-8;
    return o;
}

IpoptOptions ipoptTight()
{
    IpoptOptions o;
    o.lightweightLinearAlgebra = false;
    o.named = {{"acceptable_iter", "0"},
               {"constr_viol_tol", "1e-8"},
               {"compl_inf_tol", "1e-8"},
               {"constr_mult_init_max", "0"}};
    return o;
}

using test::obstacleOnTheLine;
using test::straightProblem;

/// Both solvers on @p spec: both converge, to the same objective and nearly the same point.
void expectSameAsIpopt(const NmpcProblemSpec &spec, double pointTolerance = 1e-4)
{
    const NmpcProblem problem(spec);
    FastSolver fast(fastTight());
    IpoptSolver ipopt(ipoptTight());
    const SolveReport a = fast.solve(problem, tight());
    const SolveReport b = ipopt.solve(problem, tight());
    ASSERT_EQ(a.status, SolverStatus::Converged) << a.message << " after " << a.iterations;
    ASSERT_EQ(b.status, SolverStatus::Converged) << b.message;
    EXPECT_LE(a.maxViolation, 1e-7);
    EXPECT_NEAR(a.objective, b.objective, 1e-6 * std::max(1.0, std::abs(b.objective)));
    double far = 0.0;
    for (std::size_t i = 0; i < a.x.size(); ++i)
        far = std::max(far, std::abs(a.x[i] - b.x[i]));
    EXPECT_LE(far, pointTolerance);
}
} // namespace

TEST(FastSolver, FindsTheStraightLegFromAZigZag)
{
    const NmpcProblem problem(straightProblem(10));
    FastSolver solver(fastTight());
    const SolveReport r = solver.solve(problem, tight());
    ASSERT_EQ(r.status, SolverStatus::Converged) << r.message;
    EXPECT_NEAR(r.objective, 10.0, 1e-6); // ten segments of 1 m: sum of squares 10
    for (const Vec3 &s : problem.states(r.x.data()))
        EXPECT_NEAR(s.y(), 0.0, 1e-6);
}

TEST(FastSolver, GoesAroundASphereAsIpoptDoes)
{
    // The sphere sits a little to +y of the line and the guess passes it at -y: the optimum on
    // the guess's side is the one both solvers must find.
    NmpcProblemSpec spec = obstacleOnTheLine();
    for (Vec3 &g : spec.initialGuess)
        g.y() = -std::abs(g.y());
    expectSameAsIpopt(spec);
}

TEST(FastSolver, StaysOnTheSideOfItsStartAtALocalOptimum)
{
    // Guess at +y: the fast solver keeps that side, a local optimum (11.00; the -y side is
    // shorter, 10.87). It is a KKT point: Ipopt started at the fast solver's point stays there.
    const NmpcProblem problem(obstacleOnTheLine());
    FastSolver fast(fastTight());
    IpoptSolver ipopt(ipoptTight());
    const SolveReport a = fast.solve(problem, tight());
    ASSERT_EQ(a.status, SolverStatus::Converged) << a.message;
    for (const Vec3 &s : problem.states(a.x.data()))
        EXPECT_GE(s.y(), -1e-9);
    NmpcProblemSpec again = obstacleOnTheLine();
    again.initialGuess = problem.states(a.x.data());
    SolveOptions warm = tight();
    warm.warmStart = true;
    const SolveReport b = ipopt.solve(NmpcProblem(again), warm);
    ASSERT_EQ(b.status, SolverStatus::Converged) << b.message;
    EXPECT_NEAR(b.objective, a.objective, 1e-6 * a.objective);
}

TEST(FastSolver, MatchesIpoptWithTheTurnLimitAndBounds)
{
    // Bandwidth 2 (the turn rows couple s_{i-1} and s_{i+1}: 6 x 6 blocks) and a state bound
    // the path has to lean on.
    NmpcProblemSpec spec = obstacleOnTheLine();
    for (Vec3 &g : spec.initialGuess)
        g.y() = -std::abs(g.y());
    spec.maxSecondDifference = 2.0 * 1.0 * (1.0 - std::cos(0.3));
    spec.minSegmentLength = 0.8;
    spec.maxSegmentLength = 1.5;
    spec.hasStateBounds = true;
    spec.stateBounds = {Vec3(-1, -1.2, 0), Vec3(11, 5, 5)};
    expectSameAsIpopt(spec);
}

TEST(FastSolver, MatchesIpoptWithActivePerceptionsSlack)
{
    // The slack variable borders the band (its Schur complement).
    NmpcProblemSpec spec = straightProblem(10);
    PerceptionTerm p;
    p.point = Vec3(5, 3, 2);
    p.state = 5;
    p.minDistance = 0.6;
    p.maxDistance = 1.5;
    spec.perception = p;
    expectSameAsIpopt(spec);
    const NmpcProblem problem(spec);
    FastSolver fast(fastTight());
    const SolveReport r = fast.solve(problem, tight());
    EXPECT_NEAR((problem.states(r.x.data())[5] - p.point).norm(), 1.5, 1e-4); // pulled in to the observation distance
}

TEST(FastSolver, ReportsTheDeadlineAndTheIterationLimit)
{
    const NmpcProblem problem(obstacleOnTheLine());
    FastSolver fast;
    SolveOptions options = tight();
    options.maxIterations = 2;
    SolveReport r = fast.solve(problem, options);
    EXPECT_EQ(r.status, SolverStatus::NoConvergence);
    EXPECT_EQ(r.backendStatus, "max_iterations");
    EXPECT_EQ(r.iterations, 2);
    EXPECT_EQ(r.x.size(), static_cast<std::size_t>(problem.numVariables())); // the last iterate
    options.maxIterations = 500;
    options.wallTimeLimitS = 1e-9;
    r = fast.solve(problem, options);
    EXPECT_EQ(r.status, SolverStatus::Timeout);
}

TEST(FastSolver, AllocatesOnlyItsReportOnceItsWorkspaceIsSized)
{
    // The first solve sizes the workspace; after it, what a solve allocates (its report, the
    // problem's own checks) does not depend on how many iterations it takes.
    NmpcProblemSpec spec = obstacleOnTheLine();
    for (Vec3 &g : spec.initialGuess)
        g.y() = -std::abs(g.y());
    const NmpcProblem problem(spec);
    FastSolver fast(fastTight());
    ASSERT_EQ(fast.solve(problem, tight()).status, SolverStatus::Converged);
    // The same problem from its solution (warm): the same size, far fewer iterations.
    NmpcProblemSpec near = spec;
    near.initialGuess = problem.states(fast.solve(problem, tight()).x.data());
    const NmpcProblem again(near);
    SolveOptions warm = tight();
    warm.warmStart = true;
    const auto allocationsOf = [&](const NmpcProblem &p, const SolveOptions &o, SolveReport &r)
    {
        const long before = gAllocations.load();
        r = fast.solve(p, o);
        return gAllocations.load() - before;
    };
    SolveReport cold;
    SolveReport fromSolution;
    const long many = allocationsOf(problem, tight(), cold);
    const long few = allocationsOf(again, warm, fromSolution);
    ASSERT_EQ(cold.status, SolverStatus::Converged);
    ASSERT_EQ(fromSolution.status, SolverStatus::Converged);
    EXPECT_GE(cold.iterations, fromSolution.iterations + 3);
    EXPECT_EQ(many, few) << "allocations in " << cold.iterations << " and in " << fromSolution.iterations
                         << " iterations";
    EXPECT_LE(many, 3);
}

TEST(FastSolver, RefusesInvalidOptions)
{
    FastSolverOptions o;
    o.barrierDecrease = 1.5;
    FastSolver fast(o);
    const SolveReport r = fast.solve(NmpcProblem(straightProblem(4)), tight());
    EXPECT_EQ(r.status, SolverStatus::InvalidInput);
    EXPECT_NE(r.message.find("barrierDecrease"), std::string::npos) << r.message;
}

namespace
{
/// A solver that never finds a point: the fallback's trigger.
class NeverSolver final : public NlpSolver
{
public:
    std::string name() const override { return "never"; }
    SolveReport solve(const NmpcProblem &, const SolveOptions &) override
    {
        SolveReport r;
        r.status = SolverStatus::NoConvergence;
        r.backendStatus = "line_search_failed";
        r.iterations = 3;
        return r;
    }
};
} // namespace

TEST(FastSolver, MatchesIpoptWithTheBorderAndWideBlocksTogether)
{
    // Active perception's slack (the border) on a band of 6 x 6 blocks (the turn limit), with an
    // odd number of free states (the last block padded).
    NmpcProblemSpec spec = straightProblem(10);
    spec.maxSecondDifference = 2.0 * (1.0 - std::cos(0.4));
    spec.minSegmentLength = 0.7;
    spec.maxSegmentLength = 1.5;
    PerceptionTerm p;
    p.point = Vec3(5, 2.5, 2);
    p.state = 5;
    p.minDistance = 0.6;
    p.maxDistance = 1.5;
    spec.perception = p;
    expectSameAsIpopt(spec);
}

TEST(FastSolver, LeavesEqualBoundsToTheFallback)
{
    // No interior for the barrier: refused with its structure named, and Ipopt solves it.
    NmpcProblemSpec spec = straightProblem(4);
    spec.hasStateBounds = true;
    spec.stateBounds = {Vec3(-1, -1, 2), Vec3(11, 1, 2)}; // z fixed at 2
    const NmpcProblem problem(spec);
    FastSolver fast;
    const SolveReport r = fast.solve(problem, tight());
    EXPECT_EQ(r.status, SolverStatus::InvalidInput);
    EXPECT_EQ(r.backendStatus, "invalid_structure");
    FallbackSolver both(std::make_unique<FastSolver>(), std::make_unique<IpoptSolver>());
    const SolveReport b = both.solve(problem, tight());
    EXPECT_TRUE(b.fellBack);
    EXPECT_TRUE(isConverged(b.status)) << b.message;
}

TEST(FallbackSolver, HandsOverToIpoptAndCountsIt)
{
    FallbackSolver both(std::make_unique<NeverSolver>(), std::make_unique<IpoptSolver>());
    const NmpcProblem problem(straightProblem(6));
    const SolveReport r = both.solve(problem, tight());
    EXPECT_TRUE(r.fellBack);
    EXPECT_EQ(r.primaryStatus, "line_search_failed");
    EXPECT_EQ(r.status, SolverStatus::Converged);
    EXPECT_EQ(both.counts().solves, 1);
    EXPECT_EQ(both.counts().fallbacks, 1);
    EXPECT_EQ(both.counts().fallbackSuccesses, 1);

    FallbackSolver fastFirst(std::make_unique<FastSolver>(), std::make_unique<IpoptSolver>());
    const SolveReport f = fastFirst.solve(problem, tight());
    EXPECT_FALSE(f.fellBack);
    EXPECT_EQ(f.status, SolverStatus::Converged);
    EXPECT_EQ(fastFirst.counts().fallbacks, 0);
}

namespace
{
/// A solver that stops early at its start, with a status and the problem's own violation there.
class StopsAtStart final : public NlpSolver
{
public:
    explicit StopsAtStart(SolverStatus status)
      : status_(status)
    {
    }
    std::string name() const override { return "stops"; }
    SolveReport solve(const NmpcProblem &problem, const SolveOptions &) override
    {
        SolveReport r;
        r.status = status_;
        r.backendStatus = "stopped";
        r.x.resize(static_cast<std::size_t>(problem.numVariables()));
        problem.initialPoint(r.x.data());
        r.maxViolation = problem.maxViolation(r.x.data());
        return r;
    }

private:
    SolverStatus status_;
};
} // namespace

TEST(FallbackSolver, FallsBackFromAnUnconvergedFeasiblePointButNotAfterTheDeadline)
{
    // The straight problem's start is feasible: an unconverged stop there still goes to Ipopt
    // (whose optimum replaces it); a timeout does not (no time is left).
    const NmpcProblem problem(straightProblem(6));
    FallbackSolver early(std::make_unique<StopsAtStart>(SolverStatus::NoConvergence), std::make_unique<IpoptSolver>());
    const SolveReport a = early.solve(problem, tight());
    EXPECT_TRUE(a.fellBack);
    EXPECT_EQ(a.status, SolverStatus::Converged);
    EXPECT_NEAR(a.objective, 100.0 / 6.0, 1e-6);
    FallbackSolver late(std::make_unique<StopsAtStart>(SolverStatus::Timeout), std::make_unique<IpoptSolver>());
    const SolveReport b = late.solve(problem, tight());
    EXPECT_FALSE(b.fellBack);
    EXPECT_EQ(b.status, SolverStatus::Timeout);
    EXPECT_EQ(late.counts().fallbacks, 0);
    // Neither converges and the fallback has no point: the primary's feasible one is kept.
    FallbackSolver neither(std::make_unique<StopsAtStart>(SolverStatus::NoConvergence),
                           std::make_unique<NeverSolver>());
    const SolveReport c = neither.solve(problem, tight());
    EXPECT_EQ(c.status, SolverStatus::NoConvergence);
    EXPECT_FALSE(c.fellBack);
    EXPECT_TRUE(c.hasFeasiblePoint());
    EXPECT_EQ(neither.counts().fallbacks, 1);
    EXPECT_EQ(neither.counts().fallbackSuccesses, 0);
}

} // namespace auvplan::local
