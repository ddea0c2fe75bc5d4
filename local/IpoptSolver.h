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

class IpoptSolver final : public NlpSolver
{
public:
    IpoptSolver();
    ~IpoptSolver() override;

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
    std::unique_ptr<Application> app_;
    EvaluationFault fault_{EvaluationFault::None};
};

} // namespace auvplan::local
