#include "local/NloptSolver.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.h>
#include <vector>

namespace auvplan::local
{
namespace
{
/// What NLopt's callbacks need.
struct Context
{
    const NmpcProblem *problem{nullptr};
    std::vector<int> row;      ///< constraint row behind each inequality
    std::vector<double> sign;  ///< +1: g - upper <= 0; -1: lower - g <= 0
    std::vector<double> bound; ///< upper or lower
    std::vector<int> jacobianRows, jacobianCols;
    std::vector<double> g, jacobian;
    int evaluations{0};
};

double objective(unsigned n, const double *x, double *gradient, void *data)
{
    auto *c = static_cast<Context *>(data);
    ++c->evaluations;
    if (gradient)
        c->problem->objectiveGradient(x, gradient);
    (void)n;
    return c->problem->objective(x);
}

void constraints(unsigned m, double *result, unsigned n, const double *x, double *gradient, void *data)
{
    auto *c = static_cast<Context *>(data);
    c->problem->constraints(x, c->g.data());
    for (unsigned i = 0; i < m; ++i)
    {
        const double g = c->g[static_cast<std::size_t>(c->row[i])];
        result[i] = c->sign[i] > 0 ? g - c->bound[i] : c->bound[i] - g;
    }
    if (!gradient)
        return;
    c->problem->jacobianValues(x, c->jacobian.data());
    // Dense m x n, row-major: scatter the sparse rows into every inequality built on them.
    std::vector<double> rowGradient(static_cast<std::size_t>(c->problem->numConstraints()) * n, 0.0);
    for (std::size_t k = 0; k < c->jacobian.size(); ++k)
        rowGradient[static_cast<std::size_t>(c->jacobianRows[k]) * n + static_cast<std::size_t>(c->jacobianCols[k])] +=
            c->jacobian[k];
    for (unsigned i = 0; i < m; ++i)
        for (unsigned j = 0; j < n; ++j)
            gradient[i * n + j] = c->sign[i] * rowGradient[static_cast<std::size_t>(c->row[i]) * n + j];
}

/// NLopt's result: the solver-neutral class and NLopt's own name.
std::pair<SolverStatus, const char *> fromNlopt(nlopt_result result)
{
    switch (result)
    {
    case NLOPT_SUCCESS:
        return {SolverStatus::Converged, "NLOPT_SUCCESS"};
    case NLOPT_STOPVAL_REACHED:
        return {SolverStatus::Converged, "NLOPT_STOPVAL_REACHED"};
    case NLOPT_FTOL_REACHED:
        return {SolverStatus::Converged, "NLOPT_FTOL_REACHED"};
    case NLOPT_XTOL_REACHED:
        return {SolverStatus::Converged, "NLOPT_XTOL_REACHED"};
    case NLOPT_MAXEVAL_REACHED:
        return {SolverStatus::NoConvergence, "NLOPT_MAXEVAL_REACHED"};
    case NLOPT_ROUNDOFF_LIMITED:
        return {SolverStatus::NoConvergence, "NLOPT_ROUNDOFF_LIMITED"};
    case NLOPT_MAXTIME_REACHED:
        return {SolverStatus::Timeout, "NLOPT_MAXTIME_REACHED"};
    case NLOPT_INVALID_ARGS:
        return {SolverStatus::InvalidInput, "NLOPT_INVALID_ARGS"};
    case NLOPT_OUT_OF_MEMORY:
        return {SolverStatus::Failure, "NLOPT_OUT_OF_MEMORY"};
    case NLOPT_FORCED_STOP:
        return {SolverStatus::Failure, "NLOPT_FORCED_STOP"};
    case NLOPT_FAILURE:
        return {SolverStatus::Failure, "NLOPT_FAILURE"};
    default:
        return {SolverStatus::Failure, "unknown NLopt result"};
    }
}
} // namespace

SolveReport NloptSolver::solve(const NmpcProblem &problem, const SolveOptions &options)
{
    if (auto rejected = rejectInvalidInput(problem, options))
        return *rejected;
    SolveReport report;

    const auto started = std::chrono::steady_clock::now();
    const unsigned n = static_cast<unsigned>(problem.numVariables());
    if (n == 0)
    {
        // One interval, both ends fixed: nothing to optimise (NLopt rejects the empty point as
        // invalid arguments). The problem's only point is its solution, when it is feasible.
        report.objective = problem.objective(nullptr);
        report.maxViolation = problem.maxViolation(nullptr);
        report.status = report.maxViolation > 1e-4 ? SolverStatus::Infeasible : SolverStatus::Converged;
        report.backendStatus = "not called (no free variables)";
        report.wallTimeS = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        report.message = std::string("nlopt slsqp: ") + toString(report.status);
        return report;
    }
    Context context;
    context.problem = &problem;
    std::vector<double> lower(static_cast<std::size_t>(problem.numConstraints()));
    std::vector<double> upper(lower.size());
    problem.constraintBounds(lower.data(), upper.data());
    constexpr double kInfinite = 1e19;
    for (std::size_t r = 0; r < lower.size(); ++r)
    {
        if (upper[r] < kInfinite)
        {
            context.row.push_back(static_cast<int>(r));
            context.sign.push_back(1.0);
            context.bound.push_back(upper[r]);
        }
        if (lower[r] > -kInfinite)
        {
            context.row.push_back(static_cast<int>(r));
            context.sign.push_back(-1.0);
            context.bound.push_back(lower[r]);
        }
    }
    context.g.resize(lower.size());
    context.jacobianRows.resize(static_cast<std::size_t>(problem.numJacobianNonzeros()));
    context.jacobianCols.resize(context.jacobianRows.size());
    context.jacobian.resize(context.jacobianRows.size());
    problem.jacobianStructure(context.jacobianRows.data(), context.jacobianCols.data());

    nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
    std::vector<double> xl(n), xu(n);
    problem.variableBounds(xl.data(), xu.data());
    for (unsigned j = 0; j < n; ++j)
    {
        xl[j] = xl[j] <= -kInfinite ? -HUGE_VAL : xl[j];
        xu[j] = xu[j] >= kInfinite ? HUGE_VAL : xu[j];
    }
    nlopt_set_lower_bounds(opt, xl.data());
    nlopt_set_upper_bounds(opt, xu.data());
    nlopt_set_min_objective(opt, objective, &context);
    const std::vector<double> tolerances(context.row.size(), 1e-8);
    if (!context.row.empty())
        nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(context.row.size()), constraints, &context,
                                         tolerances.data());
    nlopt_set_ftol_rel(opt, options.tolerance * 1e-4);
    nlopt_set_xtol_rel(opt, options.tolerance * 1e-2);
    nlopt_set_maxeval(opt, std::max(1, options.maxIterations));
    nlopt_set_maxtime(opt, options.wallTimeLimitS);

    std::vector<double> x(n);
    problem.initialPoint(x.data());
    for (unsigned j = 0; j < n; ++j) // SLSQP wants a start inside the bounds
        x[j] = std::min(std::max(x[j], xl[j]), xu[j]);
    double value = 0.0;
    const nlopt_result result = nlopt_optimize(opt, x.data(), &value);
    nlopt_destroy(opt);

    const auto [neutral, name] = fromNlopt(result);
    report.status = neutral;
    report.backendStatus = name;
    report.backendCode = static_cast<int>(result);
    report.iterations = context.evaluations;
    report.objective = value;
    report.wallTimeS = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    bool finite = true;
    for (const double v : x)
        finite = finite && std::isfinite(v);
    if (finite)
    {
        report.x = x;
        report.maxViolation = problem.maxViolation(x.data());
        // SLSQP may claim success at an infeasible point: do not certify it.
        if (isConverged(report.status) && report.maxViolation > 1e-4)
            report.status = SolverStatus::Infeasible;
    }
    else
    {
        report.status = SolverStatus::Failure;
    }
    report.message = std::string("nlopt slsqp: ") + toString(report.status) + " (" + report.backendStatus + ")";
    return report;
}

} // namespace auvplan::local
