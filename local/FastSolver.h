#pragma once
/**
 * @file FastSolver.h
 * @brief NlpSolver that knows the shape of the NMPC's NLP (issue 18): a primal-dual
 *        interior-point method whose Newton system is solved by a block-tridiagonal Cholesky
 *        factorisation, never a general sparse one.
 *
 * The method is Ipopt's in its essentials (Wachter and Biegler 2006), on the same problem
 * statement (NmpcProblem's bounds, rows and exact derivatives):
 *
 *   minimise f(x)  s.t.  g(x) - s = 0,  g_l <= s <= g_u,  x_l <= x <= x_u
 *
 * with a log barrier on the bounds, a monotone (Fiacco-McCormick) barrier parameter, primal-dual
 * bound multipliers, the fraction-to-the-boundary rule, inertia correction by a multiple of the
 * identity added to the Hessian of the Lagrangian, and Ipopt's filter line search with
 * second-order corrections. It has no restoration phase: when the filter rejects every step
 * down to the smallest worth trying, the solve ends (NoConvergence, "line_search_failed") and
 * the caller's fallback (FallbackSolver: Ipopt) takes over. docs/fast-solver.md lists where it
 * differs from Ipopt.
 *
 * Every row of the NLP touches at most three consecutive states, so the Newton system reduced
 * to the primal step,
 *
 *   (W + delta I + Sigma_x + J^T Sigma_s J) dx = -(r_x + J^T (Sigma_s r_c + r_s)),
 *
 * is block-banded with 3 x 3 blocks and bandwidth b (1, or 2 with the turn limit or the dynamic
 * formulation's thrust rows). Grouping b consecutive states into one block makes it
 * block-tridiagonal with blocks of size 3 b; its Cholesky factor is computed block by block
 * (L_k L_k^T = D_k - C_k C_k^T, C_k = S_k L_{k-1}^-T: the Riccati recursion of the equivalent
 * optimal control problem), with Eigen's dense LLT on each block. Active perception's slack
 * variable borders the band; it is eliminated by its Schur complement (one extra solve). The
 * work per Newton step is O(n b^3); a failed block factor (not positive definite) means wrong
 * inertia, and delta grows as in Ipopt.
 *
 * All memory is in a workspace kept by the solver and sized per problem: solving problems of
 * the same or a smaller size allocates nothing but the report. The only clock read inside the
 * iteration loop is the deadline check.
 */

#include "local/NlpSolver.h"

#include <memory>

namespace auvplan::local
{
/** @brief The fast solver's own options (as IpoptOptions are Ipopt's). The defaults match
 *         IpoptOptions' lightweight defaults where the two methods share a meaning. */
struct FastSolverOptions
{
    /** Stop at the first iterate whose scaled optimality error is within the solve's
        acceptableTolerance this many iterations in a row (Ipopt acceptable_iter; 0: never). */
    int acceptableIterations{1};
    double acceptableViolation{
        1e-6};                       ///< ... and whose constraint violation is within this (acceptable_constr_viol_tol)
    double violationTolerance{1e-4}; ///< converged: constraint violation within this (constr_viol_tol)
    double complementarityTolerance{1e-4}; ///< converged: complementarity within this (compl_inf_tol)
    double barrierDecrease{0.2};           ///< kappa_mu (mu_linear_decrease_factor)
    double barrierSuperlinear{1.5};        ///< theta_mu (mu_superlinear_decrease_power)
    double barrierTolerance{10.0};         ///< kappa_epsilon (barrier_tol_factor)
    double minFractionToBoundary{0.99};    ///< tau_min (tau_min)
    double armijo{1e-8};                   ///< eta_phi (Ipopt's Armijo constant)
    int maxSecondOrderCorrections{4};      ///< p_max (Ipopt's max_soc; auvplan's Ipopt options use 0)
    int maxBacktracks{30};                 ///< halvings of the step before the line search fails

    /** @brief Empty when valid, else what is wrong. */
    std::string validate() const;

    /** @brief As IpoptOptions::ipoptDefaults(): Ipopt's acceptable_iter 15 and
     *         acceptable_constr_viol_tol 1e-2 (the thesis's options). */
    static FastSolverOptions ipoptDefaults()
    {
        FastSolverOptions o;
        o.acceptableIterations = 15;
        o.acceptableViolation = 1e-2;
        return o;
    }
};

/** @brief The interior-point method on the NLP's block-tridiagonal structure (see the file). */
class FastSolver final : public NlpSolver
{
public:
    explicit FastSolver(FastSolverOptions options = {});
    ~FastSolver() override;

    const FastSolverOptions &options() const { return options_; }

    std::string name() const override { return "fast"; }
    SolveReport solve(const NmpcProblem &problem, const SolveOptions &options) override;

private:
    struct Workspace;
    FastSolverOptions options_;
    std::unique_ptr<Workspace> work_;
};

/** @brief How often the primary solver of a FallbackSolver needed its fallback. */
struct FallbackCounts
{
    long solves{0};            ///< calls
    long fallbacks{0};         ///< ... where the primary had no feasible point and the fallback ran
    long fallbackSuccesses{0}; ///< ... and the fallback found one
};

/**
 * @brief A primary solver (the fast one) with a fallback (Ipopt) for when it does not converge
 *        (and has time left): the fallback gets what is left of the deadline and the same
 *        options. The report is the one whose point is used (the fallback's when it has a
 *        feasible point, else the primary's when that one has); SolveReport::fellBack says which.
 */
class FallbackSolver final : public NlpSolver
{
public:
    FallbackSolver(std::unique_ptr<NlpSolver> primary, std::unique_ptr<NlpSolver> fallback);
    ~FallbackSolver() override;

    std::string name() const override;
    SolveReport solve(const NmpcProblem &problem, const SolveOptions &options) override;

    const FallbackCounts &counts() const { return counts_; }
    NlpSolver &primary() { return *primary_; }
    NlpSolver &fallback() { return *fallback_; }

private:
    std::unique_ptr<NlpSolver> primary_;
    std::unique_ptr<NlpSolver> fallback_;
    FallbackCounts counts_;
};

} // namespace auvplan::local
