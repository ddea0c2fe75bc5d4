#include "local/NlpSolver.h"

#include <sstream>

namespace auvplan::local
{
const char *toString(SolverStatus status)
{
    switch (status)
    {
    case SolverStatus::Converged:
        return "converged";
    case SolverStatus::Feasible:
        return "feasible";
    case SolverStatus::NoConvergence:
        return "no convergence";
    case SolverStatus::Infeasible:
        return "infeasible";
    case SolverStatus::Timeout:
        return "timeout";
    case SolverStatus::Failure:
        return "failure";
    case SolverStatus::InvalidInput:
        return "invalid input";
    }
    return "unknown";
}

bool isConverged(SolverStatus status)
{
    return status == SolverStatus::Converged || status == SolverStatus::Feasible;
}

std::string SolveOptions::validate() const
{
    std::ostringstream why;
    if (!(wallTimeLimitS > 0.0))
        why << "wallTimeLimitS must be > 0; ";
    if (maxIterations < 0)
        why << "maxIterations must be >= 0; ";
    if (!(tolerance > 0.0) || !(acceptableTolerance > 0.0))
        why << "tolerances must be > 0; ";
    std::string text = why.str();
    if (text.size() >= 2)
        text.resize(text.size() - 2);
    return text;
}

std::optional<SolveReport> rejectInvalidInput(const NmpcProblem &problem, const SolveOptions &options)
{
    std::string why = options.validate();
    const char *what = "invalid solve options: ";
    if (why.empty())
    {
        why = problem.spec().validate();
        what = "invalid problem: ";
    }
    if (why.empty())
        return std::nullopt;
    SolveReport report;
    report.status = SolverStatus::InvalidInput;
    report.message = what + why;
    return report;
}

} // namespace auvplan::local
