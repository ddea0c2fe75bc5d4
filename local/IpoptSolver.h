#pragma once
/**
 * @file IpoptSolver.h
 * @brief NlpSolver on Ipopt (interior point, exact sparse Hessian, MUMPS), through a TNLP.
 *
 * One IpoptApplication is kept for the solver's lifetime (initialised once, no options
 * file read); every solve gets its own TNLP over the NmpcProblem. The wall-clock deadline
 * is enforced from Ipopt's intermediate callback (Ipopt 3.11 has no max_wall_time), with
 * max_cpu_time as a backstop.
 */

#include "local/NlpSolver.h"

#include <memory>

namespace auvplan::local
{
/** @brief Fault injection for tests: make the evaluations misbehave. */
enum class EvaluationFault
{
    None,
    NanInObjective,   ///< eval_f returns NaN (from the second evaluation on)
    NanInConstraints, ///< eval_g returns NaN (from the second evaluation on)
    EvaluationFails,  ///< every evaluation of values returns false (structure queries still answer)
};

/** @brief Ipopt's own options: they belong to the backend, not to a solve. Every solve starts
 *         from them (what one solve's SolveOptions set does not stay set for the next). */
struct IpoptOptions
{
    bool adaptiveBarrier{false}; ///< mu_strategy adaptive (else monotone, Ipopt's default)
    /** Skip the least-squares multiplier estimate, AMD ordering, no forced iterative
        refinement, no second-order corrections, and stop at the first acceptable iterate
        (feasible to 1e-6): for these small banded systems MUMPS's fixed cost per call
        dominates (about 180k instructions each in MUMPS 5.5), so fewer calls is faster
        (measured with callgrind: docs/profile.md, scripts/profile-nmpc.sh). */
    bool lightweightLinearAlgebra{true};
    /** Further Ipopt options by name (integer, numeric or string), applied last in every solve;
        a name or value Ipopt refuses makes the solve InvalidInput (backendStatus Invalid_Option). */
    std::vector<std::pair<std::string, std::string>> named;

    /** @brief Ipopt's defaults where auvplan deviates: monotone barrier, full linear algebra. */
    static IpoptOptions ipoptDefaults();
};

class IpoptSolver final : public NlpSolver
{
public:
    explicit IpoptSolver(IpoptOptions options = {});
    ~IpoptSolver() override;

    const IpoptOptions &options() const { return options_; }

    std::string name() const override { return "ipopt"; }
    SolveReport solve(const NmpcProblem &problem, const SolveOptions &options) override;

    /** @brief Testing hook: misbehaving evaluations (see EvaluationFault). */
    void injectFault(EvaluationFault fault) { fault_ = fault; }

    /**
     * @brief Run Ipopt's own derivative checker (derivative_test second-order) at the
     *        problem's initial point; returns the number of errors it reports, or -1 when
     *        its report could not be read.
     */
    int derivativeCheckErrors(const NmpcProblem &problem);

private:
    struct Application;
    IpoptOptions options_;
    std::unique_ptr<Application> app_;
    EvaluationFault fault_{EvaluationFault::None};
};

} // namespace auvplan::local
