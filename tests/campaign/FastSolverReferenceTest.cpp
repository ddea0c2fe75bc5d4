// Issue 18's reference test: the fast structured solver against Ipopt on thousands of NLPs the
// NMPC really solved in generated campaign scenarios (still water with kinematic vehicles, and
// the sea with the dynamic formulation), both solvers on the same tight tolerances.
#include "campaign/ScenarioGenerator.h"
#include "local/FastSolver.h"
#include "local/IpoptSolver.h"
#include "local/NmpcPlanner.h"
#include "sim/Mission.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace auvplan::mission
{
namespace
{
using local::NmpcProblem;
using local::NmpcProblemSpec;
using local::SolveOptions;
using local::SolveReport;

/// One NLP as the NMPC handed it to its solver.
struct Recorded
{
    NmpcProblemSpec spec;
    bool warm{false};
    std::uint64_t seed{0};
};

/// Solves with the default solver (the fast one, Ipopt as its fallback) and keeps every problem.
class RecordingSolver final : public local::NlpSolver
{
public:
    RecordingSolver(std::vector<Recorded> &out, std::uint64_t seed)
      : out_(out)
      , seed_(seed)
    {
    }
    std::string name() const override { return "recording"; }
    SolveReport solve(const NmpcProblem &problem, const SolveOptions &options) override
    {
        out_.push_back({problem.spec(), options.warmStart, seed_});
        return solver_->solve(problem, options);
    }

private:
    std::vector<Recorded> &out_;
    std::uint64_t seed_;
    std::unique_ptr<local::NlpSolver> solver_{local::NmpcPlanner::makeSolver(local::NlpBackend::Fast, {})};
};

std::vector<Recorded> record(std::uint64_t seed, bool sea)
{
    GeneratorOptions g;
    g.sea.enabled = sea;
    const GeneratedScenario generated = generateScenario(seed, g);
    std::vector<Recorded> problems;
    MissionOptions o;
    o.deterministic = true;
    o.localPlannerFactory =
        [&problems, seed](const environment::WorldPtr &world, const local::LocalPlannerSettings &settings)
    {
        return std::make_unique<local::NmpcPlanner>(world, settings, local::NmpcOptions::read(settings.options),
                                                    std::make_unique<RecordingSolver>(problems, seed));
    };
    runMission(generated.scenario, o);
    return problems;
}

SolveOptions tight()
{
    SolveOptions options;
    options.wallTimeLimitS = 60.0;
    options.tolerance = 1e-8;
    options.acceptableTolerance = 1e-8;
    options.maxIterations = 1000;
    return options;
}

double farthest(const std::vector<double> &a, const std::vector<double> &b)
{
    double far = 0.0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
        far = std::max(far, std::abs(a[i] - b[i]));
    return far;
}
} // namespace

TEST(FastSolverReference, AgreesWithIpoptOnThousandsOfCampaignProblems)
{
    // The NLPs of 4 generated scenarios in still water (kinematic) and 4 in the sea (dynamic
    // formulation), every solve of their missions.
    std::vector<Recorded> all;
    for (std::uint64_t seed = 100; seed < 104; ++seed)
        for (const bool sea : {false, true})
        {
            std::vector<Recorded> more = record(sea ? seed + 1000 : seed, sea);
            all.insert(all.end(), more.begin(), more.end());
        }
    ASSERT_GE(all.size(), 2000u);

    // Both to the optimum on the same tolerances; both start the rows' multipliers at 0.
    local::FastSolverOptions fo;
    fo.acceptableIterations = 0;
    fo.violationTolerance = 1e-8;
    fo.complementarityTolerance = 1e-8;
    local::FastSolver fast(fo);
    local::IpoptOptions io;
    io.lightweightLinearAlgebra = false;
    io.named = {{"acceptable_iter", "0"},
                {"constr_viol_tol", "1e-8"},
                {"compl_inf_tol", "1e-8"},
                {"constr_mult_init_max", "0"}};
    local::IpoptSolver ipopt(io);

    std::map<std::string, int> outcome;
    int dynamic = 0;
    for (const Recorded &r : all)
    {
        dynamic += r.spec.dynamic ? 1 : 0;
        const NmpcProblem problem(r.spec);
        SolveOptions options = tight();
        options.warmStart = r.warm;
        const SolveReport a = fast.solve(problem, options);
        const SolveReport b = ipopt.solve(problem, options);
        const bool fa = local::isConverged(a.status) && a.hasFeasiblePoint();
        const bool fb = local::isConverged(b.status) && b.hasFeasiblePoint();
        if (local::isConverged(a.status))
        {
            // What the fast solver calls converged is feasible, always.
            EXPECT_LE(a.maxViolation, 1e-6) << "seed " << r.seed;
        }
        if (fa && fb)
        {
            const double relative = std::abs(a.objective - b.objective) / std::max(1.0, std::abs(b.objective));
            if (relative <= 1e-3)
            {
                ++outcome["the same objective"];
                continue;
            }
            // Different objectives: different local optima of a non-convex NLP (around an
            // obstacle on the other side). Explained when the points are apart and the fast
            // solver's is one Ipopt accepts: started there, Ipopt stays (objective within 1e-6).
            NmpcProblemSpec at = r.spec;
            at.initialGuess = problem.states(a.x.data());
            SolveOptions warm = options;
            warm.warmStart = true;
            const SolveReport check = ipopt.solve(NmpcProblem(at), warm);
            const bool explained = farthest(a.x, b.x) > 1e-2 && local::isConverged(check.status) &&
                                   std::abs(check.objective - a.objective) <= 1e-6 * std::max(1.0, a.objective);
            EXPECT_TRUE(explained) << "seed " << r.seed << ": objectives " << a.objective << " and " << b.objective
                                   << " unexplained";
            ++outcome[a.objective < b.objective ? "another local optimum, the fast one lower"
                                                : "another local optimum, Ipopt's lower"];
        }
        else if (fb)
            ++outcome["only Ipopt converged (the fallback's case): fast " + a.backendStatus];
        else if (fa)
            ++outcome["only the fast solver converged: ipopt " + b.backendStatus];
        else
            ++outcome["neither converged"];
    }
    int same = 0;
    int onlyIpopt = 0;
    std::printf("%zu problems (%d of the dynamic formulation):\n", all.size(), dynamic);
    for (const auto &[what, count] : outcome)
    {
        std::printf("  %5d  %s\n", count, what.c_str());
        if (what == "the same objective")
            same = count;
        if (what.rfind("only Ipopt", 0) == 0)
            onlyIpopt += count;
    }
    const double n = static_cast<double>(all.size());
    EXPECT_GE(same / n, 0.98);      // measured at d3ce065: 99.8 % (2,761 of 2,767)
    EXPECT_LE(onlyIpopt / n, 0.01); // measured: 0.22 % (6), each a line search failure (no restoration phase)
}

} // namespace auvplan::mission
