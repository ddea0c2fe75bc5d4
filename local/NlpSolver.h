#pragma once
/**
 * @file NlpSolver.h
 * @brief The solver-side contract of the NMPC: solve an NmpcProblem, report a typed status.
 *
 * SolverStatus maps every Ipopt ApplicationReturnStatus one to one, plus the outcomes that
 * are auvplan's own (a wall-clock deadline, a closed-form solution that needed no solver).
 * IpoptSolver implements NlpSolver; tests substitute their own solvers to inject failures.
 */

#include "local/NmpcProblem.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace auvplan::local
{
/** @brief How a solve ended. */
enum class SolverStatus
{
    // Ipopt's ApplicationReturnStatus, one to one:
    Solved,                    ///< Solve_Succeeded
    SolvedToAcceptableLevel,   ///< Solved_To_Acceptable_Level
    InfeasibleProblemDetected, ///< Infeasible_Problem_Detected
    SearchDirectionTooSmall,   ///< Search_Direction_Becomes_Too_Small
    DivergingIterates,         ///< Diverging_Iterates
    UserRequestedStop,         ///< User_Requested_Stop (not from auvplan's deadline)
    FeasiblePointFound,        ///< Feasible_Point_Found
    MaximumIterationsExceeded, ///< Maximum_Iterations_Exceeded
    RestorationFailed,         ///< Restoration_Failed
    ErrorInStepComputation,    ///< Error_In_Step_Computation
    MaximumCpuTimeExceeded,    ///< Maximum_CpuTime_Exceeded
    NotEnoughDegreesOfFreedom, ///< Not_Enough_Degrees_Of_Freedom
    InvalidProblemDefinition,  ///< Invalid_Problem_Definition
    InvalidOption,             ///< Invalid_Option
    InvalidNumberDetected,     ///< Invalid_Number_Detected
    UnrecoverableException,    ///< Unrecoverable_Exception
    NonIpoptExceptionThrown,   ///< NonIpopt_Exception_Thrown
    InsufficientMemory,        ///< Insufficient_Memory
    InternalError,             ///< Internal_Error
                               // auvplan's own:
    WallTimeExceeded,          ///< the wall-clock deadline (below the cycle period) passed
    ClosedForm,                ///< the unconstrained optimum is feasible: it is the solution, no solver needed
    InvalidInput,              ///< the problem failed NmpcProblemSpec::validate()
};

/** @brief "solved", "infeasible problem detected", ... */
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
    bool adaptiveBarrier{false}; ///< mu_strategy adaptive (else monotone, Ipopt's default)
    /** Skip the least-squares multiplier estimate, AMD ordering, no forced iterative
        refinement, no second-order corrections, and stop at the first acceptable iterate
        (feasible to 1e-6): for these small banded systems MUMPS's fixed cost per call
        dominates (about 180k instructions each in MUMPS 5.5), so fewer calls is faster
        (measured with callgrind: docs/profile.md, scripts/profile-nmpc.sh). */
    bool lightweightLinearAlgebra{true};
    bool warmStart{false}; ///< the initial point is a previous solution: start with a small barrier
    /** Further solver options by name, applied last (Ipopt: integer, numeric or string options). */
    std::vector<std::pair<std::string, std::string>> solverOptions;
    /** @brief Empty when valid. */
    std::string validate() const;
};

/** @brief What a solve returns. */
struct SolveReport
{
    SolverStatus status{SolverStatus::InvalidInput};
    std::vector<double> x; ///< the final point (the last iterate when not converged)
    int iterations{0};
    double wallTimeS{0.0};
    double objective{0.0};
    double maxViolation{0.0}; ///< constraint violation of x (problem units)
    std::string message;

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
