#pragma once
/**
 * @file NloptSolver.h
 * @brief NlpSolver on NLopt's SLSQP (a dense sequential quadratic programming method), a
 *        stand-in for the SQP solver of the thesis (CasADi's SQP with QRQP) in the benchmarks.
 *
 * Every two-sided constraint row becomes one or two inequalities c(x) <= 0 with a dense
 * Jacobian; the variable bounds are NLopt bounds. NLopt's results map onto SolverStatus as
 * closely as they can (NLopt has fewer outcomes than Ipopt): success, xtol/ftol reached ->
 * Solved; maxeval -> MaximumIterationsExceeded; maxtime -> WallTimeExceeded; roundoff limited
 * -> SearchDirectionTooSmall; invalid args -> InvalidProblemDefinition; out of memory ->
 * InsufficientMemory; forced stop / failure -> InternalError. Feasibility is always measured
 * (SolveReport::maxViolation): SLSQP reports success at infeasible points too.
 */

#include "local/NlpSolver.h"

namespace auvplan::local
{
class NloptSolver final : public NlpSolver
{
public:
    std::string name() const override { return "nlopt-slsqp"; }
    SolveReport solve(const NmpcProblem &problem, const SolveOptions &options) override;
};

} // namespace auvplan::local
