#pragma once
/**
 * @file NlpSolver.h
 * @brief The solver-side contract of the NMPC: solve an NmpcProblem, report a typed status.
 *
 * SolverStatus is solver-neutral (seven outcomes); the backend's own status (Ipopt's
 * ApplicationReturnStatus, NLopt's nlopt_result) is kept beside it, by name and code.
 * IpoptSolver and NloptSolver implement NlpSolver; tests substitute their own solvers to
 * inject failures.
 */

#include "local/NmpcProblem.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace auvplan::local
{
/** @brief How a solve ended, whatever the backend (its own code is in SolveReport::backendStatus). */
enum class SolverStatus
{
    Converged,     ///< a (locally) optimal point to the tolerance (or the acceptable tolerance)
    Feasible,      ///< a feasible point certified, no optimality claimed (Ipopt: Feasible_Point_Found)
    NoConvergence, ///< stopped without a certified point: iteration limit, too small steps, diverging, restoration
    Infeasible,    ///< the backend detected (local) infeasibility
    Timeout,       ///< the wall-clock deadline (SolveOptions::wallTimeLimitS) or the backend's CPU time limit passed
    Failure,       ///< an error inside the backend: exceptions, memory, invalid numbers in the functions
    InvalidInput,  ///< the problem or the options were refused (NmpcProblemSpec::validate, an unknown option)
};

/** @brief "converged", "feasible", "no convergence", "infeasible", "timeout", "failure", "invalid input". */
const char *toString(SolverStatus status);

/** @brief True when the status certifies a (locally) optimal or feasible point. */
bool isConverged(SolverStatus status);

/** @brief Options of one solve. Aggregate with defaults; validate() explains problems. */
struct SolveOptions
{
    double wallTimeLimitS{0.1}; ///< deadline; Ipopt is stopped when it passes
    int maxIterations{100};
    double tolerance{1e-4}; ///< Ipopt tol (a path accurate to 0.1 mm is plenty)
    double acceptableTolerance{1e-2};
    bool warmStart{false}; ///< the initial point is a previous solution (the backend starts close to it)
    /** @brief Empty when valid. */
    std::string validate() const;
};

/** @brief What a solve returns. */
struct SolveReport
{
    SolverStatus status{SolverStatus::InvalidInput};
    std::string backendStatus; ///< the backend's own status, e.g. "Restoration_Failed", "NLOPT_MAXEVAL_REACHED"
    int backendCode{0};        ///< and its numeric value (0 when the backend was not called)
    std::vector<double> x;     ///< the final point (the last iterate when not converged)
    int iterations{0};
    double wallTimeS{0.0};
    double objective{0.0};
    double maxViolation{0.0}; ///< constraint violation of x (problem units)
    std::string message;
    /** The point is a fallback solver's (FallbackSolver): the primary found none; its status is
        in primaryStatus. */
    bool fellBack{false};
    std::string primaryStatus;

    /** @brief Converged, or stopped early at a feasible point (still to be checked by the caller). */
    bool hasFeasiblePoint(double violationTolerance = 1e-6) const
    {
        return !x.empty() && (isConverged(status) || maxViolation <= violationTolerance);
    }
};

/**
 * @brief The report for invalid input (options or problem), or nothing when both are valid;
 *        every NlpSolver starts with it.
 */
std::optional<SolveReport> rejectInvalidInput(const NmpcProblem &problem, const SolveOptions &options);

/** @brief Solves NmpcProblems. Not copyable. */
class NlpSolver
{
public:
    NlpSolver() = default;
    virtual ~NlpSolver() = default;
    NlpSolver(const NlpSolver &) = delete;
    NlpSolver &operator=(const NlpSolver &) = delete;

    virtual std::string name() const = 0;
    virtual SolveReport solve(const NmpcProblem &problem, const SolveOptions &options) = 0;
};

} // namespace auvplan::local
