#include "local/IpoptSolver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <unistd.h>

namespace auvplan::local
{
namespace
{
using Clock = std::chrono::steady_clock;

/// The TNLP glue: forwards Ipopt's callbacks to the NmpcProblem.
class NmpcTnlp final : public Ipopt::TNLP
{
public:
    NmpcTnlp(const NmpcProblem &problem, Clock::time_point deadline, EvaluationFault fault)
      : problem_(problem)
      , deadline_(deadline)
      , fault_(fault)
    {
    }

    bool get_nlp_info(Ipopt::Index &n, Ipopt::Index &m, Ipopt::Index &nnzJacobian, Ipopt::Index &nnzHessian,
                      IndexStyleEnum &style) override
    {
        n = problem_.numVariables();
        m = problem_.numConstraints();
        nnzJacobian = problem_.numJacobianNonzeros();
        nnzHessian = problem_.numHessianNonzeros();
        style = C_STYLE;
        return true;
    }

    bool get_bounds_info(Ipopt::Index, Ipopt::Number *xLower, Ipopt::Number *xUpper, Ipopt::Index,
                         Ipopt::Number *gLower, Ipopt::Number *gUpper) override
    {
        problem_.variableBounds(xLower, xUpper);
        problem_.constraintBounds(gLower, gUpper);
        return true;
    }

    bool get_starting_point(Ipopt::Index, bool initX, Ipopt::Number *x, bool initZ, Ipopt::Number *, Ipopt::Number *,
                            Ipopt::Index, bool initLambda, Ipopt::Number *) override
    {
        if (initZ || initLambda)
            return false; // no multipliers are kept between cycles
        if (initX)
            problem_.initialPoint(x);
        return true;
    }

    bool eval_f(Ipopt::Index, const Ipopt::Number *x, bool, Ipopt::Number &value) override
    {
        if (fault_ == EvaluationFault::EvaluationFails)
            return false;
        value = problem_.objective(x);
        if (fault_ == EvaluationFault::NanInObjective && evaluations_++ > 0)
            value = std::numeric_limits<double>::quiet_NaN();
        return true;
    }

    bool eval_grad_f(Ipopt::Index, const Ipopt::Number *x, bool, Ipopt::Number *gradient) override
    {
        if (fault_ == EvaluationFault::EvaluationFails)
            return false;
        problem_.objectiveGradient(x, gradient);
        return true;
    }

    bool eval_g(Ipopt::Index, const Ipopt::Number *x, bool, Ipopt::Index m, Ipopt::Number *g) override
    {
        if (fault_ == EvaluationFault::EvaluationFails)
            return false;
        problem_.constraints(x, g);
        if (fault_ == EvaluationFault::NanInConstraints && constraintEvaluations_++ > 0 && m > 0)
            g[0] = std::numeric_limits<double>::quiet_NaN();
        return true;
    }

    bool eval_jac_g(Ipopt::Index, const Ipopt::Number *x, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index *rows,
                    Ipopt::Index *cols, Ipopt::Number *values) override
    {
        // The structure query must always succeed: Ipopt 3.11 does not check its result.
        if (values == nullptr)
        {
            problem_.jacobianStructure(rows, cols);
            return true;
        }
        if (fault_ == EvaluationFault::EvaluationFails)
            return false;
        problem_.jacobianValues(x, values);
        return true;
    }

    bool eval_h(Ipopt::Index, const Ipopt::Number *x, bool, Ipopt::Number objectiveFactor, Ipopt::Index,
                const Ipopt::Number *lambda, bool, Ipopt::Index, Ipopt::Index *rows, Ipopt::Index *cols,
                Ipopt::Number *values) override
    {
        if (values == nullptr)
        {
            problem_.hessianStructure(rows, cols);
            return true;
        }
        if (fault_ == EvaluationFault::EvaluationFails)
            return false;
        problem_.hessianValues(x, objectiveFactor, lambda, values);
        return true;
    }

    bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                               Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                               const Ipopt::IpoptData *, Ipopt::IpoptCalculatedQuantities *) override
    {
        if (Clock::now() > deadline_)
        {
            deadlinePassed_ = true;
            return false;
        }
        return true;
    }

    void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number *x, const Ipopt::Number *,
                           const Ipopt::Number *, Ipopt::Index, const Ipopt::Number *, const Ipopt::Number *,
                           Ipopt::Number objective, const Ipopt::IpoptData *,
                           Ipopt::IpoptCalculatedQuantities *) override
    {
        solution_.assign(x, x + n);
        objective_ = objective;
    }

    const std::vector<double> &solution() const { return solution_; }
    double objective() const { return objective_; }
    bool deadlinePassed() const { return deadlinePassed_; }

private:
    const NmpcProblem &problem_;
    Clock::time_point deadline_;
    EvaluationFault fault_;
    int evaluations_{0};
    int constraintEvaluations_{0};
    bool deadlinePassed_{false};
    std::vector<double> solution_;
    double objective_{0.0};
};

/// Ipopt's return status: the solver-neutral class and Ipopt's own name.
std::pair<SolverStatus, const char *> fromIpopt(Ipopt::ApplicationReturnStatus status)
{
    switch (status)
    {
    case Ipopt::Solve_Succeeded:
        return {SolverStatus::Converged, "Solve_Succeeded"};
    case Ipopt::Solved_To_Acceptable_Level:
        return {SolverStatus::Converged, "Solved_To_Acceptable_Level"};
    case Ipopt::Feasible_Point_Found:
        return {SolverStatus::Feasible, "Feasible_Point_Found"};
    case Ipopt::Infeasible_Problem_Detected:
        return {SolverStatus::Infeasible, "Infeasible_Problem_Detected"};
    case Ipopt::Search_Direction_Becomes_Too_Small:
        return {SolverStatus::NoConvergence, "Search_Direction_Becomes_Too_Small"};
    case Ipopt::Diverging_Iterates:
        return {SolverStatus::NoConvergence, "Diverging_Iterates"};
    case Ipopt::Maximum_Iterations_Exceeded:
        return {SolverStatus::NoConvergence, "Maximum_Iterations_Exceeded"};
    case Ipopt::Restoration_Failed:
        return {SolverStatus::NoConvergence, "Restoration_Failed"};
    case Ipopt::Error_In_Step_Computation:
        return {SolverStatus::NoConvergence, "Error_In_Step_Computation"};
    case Ipopt::Maximum_CpuTime_Exceeded:
        return {SolverStatus::Timeout, "Maximum_CpuTime_Exceeded"};
    case Ipopt::User_Requested_Stop:
        return {SolverStatus::Failure, "User_Requested_Stop"}; // Timeout when it was auvplan's deadline
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
        return {SolverStatus::InvalidInput, "Not_Enough_Degrees_Of_Freedom"};
    case Ipopt::Invalid_Problem_Definition:
        return {SolverStatus::InvalidInput, "Invalid_Problem_Definition"};
    case Ipopt::Invalid_Option:
        return {SolverStatus::InvalidInput, "Invalid_Option"};
    case Ipopt::Invalid_Number_Detected:
        return {SolverStatus::Failure, "Invalid_Number_Detected"};
    case Ipopt::Unrecoverable_Exception:
        return {SolverStatus::Failure, "Unrecoverable_Exception"};
    case Ipopt::NonIpopt_Exception_Thrown:
        return {SolverStatus::Failure, "NonIpopt_Exception_Thrown"};
    case Ipopt::Insufficient_Memory:
        return {SolverStatus::Failure, "Insufficient_Memory"};
    case Ipopt::Internal_Error:
        return {SolverStatus::Failure, "Internal_Error"};
    }
    return {SolverStatus::Failure, "unknown Ipopt status"};
}
} // namespace

struct IpoptSolver::Application
{
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
    /// The options as constructed: every solve starts from them, so that what one solve's
    /// SolveOptions::solverOptions set does not stay set for the next.
    Ipopt::OptionsList baseline;
};

IpoptOptions IpoptOptions::ipoptDefaults()
{
    IpoptOptions o;
    o.adaptiveBarrier = false;
    o.lightweightLinearAlgebra = false;
    return o;
}

IpoptSolver::IpoptSolver(IpoptOptions options)
  : options_(std::move(options))
  , app_(std::make_unique<Application>())
{
    app_->app = IpoptApplicationFactory();
    Ipopt::OptionsList &list = *app_->app->Options();
    list.SetStringValue("sb", "yes"); // no banner
    list.SetIntegerValue("print_level", 0);
    list.SetStringValue("print_user_options", "no");
    list.SetStringValue("hessian_approximation", "exact");
    list.SetStringValue("linear_solver", "mumps");
    app_->app->Initialize(""); // no ipopt.opt from the working directory
    app_->baseline = list;
}

IpoptSolver::~IpoptSolver() = default;

SolveReport IpoptSolver::solve(const NmpcProblem &problem, const SolveOptions &options)
{
    if (auto rejected = rejectInvalidInput(problem, options))
        return *rejected;
    SolveReport report;
    Ipopt::OptionsList &o = *app_->app->Options();
    o = app_->baseline;
    o.SetIntegerValue("max_iter", options.maxIterations);
    o.SetNumericValue("tol", options.tolerance);
    o.SetNumericValue("acceptable_tol", options.acceptableTolerance);
    // Lightweight: stop at the first iterate that is feasible to 1e-6 and optimal to the
    // acceptable tolerance, and no second-order corrections (each costs a MUMPS solve).
    o.SetIntegerValue("acceptable_iter", options_.lightweightLinearAlgebra ? 1 : 15);
    o.SetNumericValue("acceptable_constr_viol_tol", options_.lightweightLinearAlgebra ? 1e-6 : 1e-2);
    o.SetIntegerValue("max_soc", options_.lightweightLinearAlgebra ? 0 : 4);
    o.SetNumericValue("max_cpu_time", std::max(1e-3, 2.0 * options.wallTimeLimitS));
    o.SetStringValue("mu_strategy", options_.adaptiveBarrier ? "adaptive" : "monotone");
    o.SetNumericValue("constr_mult_init_max", options_.lightweightLinearAlgebra ? 0.0 : 1000.0);
    o.SetIntegerValue("mumps_pivot_order", options_.lightweightLinearAlgebra ? 0 : 7);
    o.SetIntegerValue("min_refinement_steps", options_.lightweightLinearAlgebra ? 0 : 1);
    if (options.warmStart)
    {
        // A previous solution: start close to the central path with a small barrier and
        // little push from the bounds, so Ipopt does not walk away from it.
        o.SetNumericValue("mu_init", 1e-3);
        o.SetNumericValue("bound_push", 1e-6);
        o.SetNumericValue("bound_frac", 1e-6);
    }
    else
    {
        o.SetNumericValue("mu_init", 0.1);
        o.SetNumericValue("bound_push", 1e-2);
        o.SetNumericValue("bound_frac", 1e-2);
    }

    for (const auto &[key, value] : options_.named)
    {
        char *end = nullptr;
        const long integer = std::strtol(value.c_str(), &end, 10);
        if (end != value.c_str() && *end == '\0' &&
            o.SetIntegerValue(key, static_cast<Ipopt::Index>(integer), true, true))
            continue;
        const double number = std::strtod(value.c_str(), &end);
        if (end != value.c_str() && *end == '\0' && o.SetNumericValue(key, number, true, true))
            continue;
        if (!o.SetStringValue(key, value, true, true))
        {
            report.status = SolverStatus::InvalidInput;
            report.backendStatus = "Invalid_Option";
            report.backendCode = static_cast<int>(Ipopt::Invalid_Option);
            report.message = "ipopt does not accept option " + key + " = " + value;
            return report;
        }
    }

    const auto started = Clock::now();
    const auto deadline =
        started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.wallTimeLimitS));
    Ipopt::SmartPtr<NmpcTnlp> tnlp = new NmpcTnlp(problem, deadline, fault_);
    Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
    try
    {
        status = app_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
    }
    catch (const std::exception &e)
    {
        status = Ipopt::NonIpopt_Exception_Thrown;
        report.message = e.what();
    }
    report.wallTimeS = std::chrono::duration<double>(Clock::now() - started).count();
    const auto [neutral, name] = fromIpopt(status);
    report.status = neutral;
    report.backendStatus = name;
    report.backendCode = static_cast<int>(status);
    if (status == Ipopt::User_Requested_Stop && tnlp->deadlinePassed())
        report.status = SolverStatus::Timeout;
    if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app_->app->Statistics(); Ipopt::IsValid(stats))
        report.iterations = stats->IterationCount();
    report.x = tnlp->solution();
    report.objective = tnlp->objective();
    if (!report.x.empty() && static_cast<int>(report.x.size()) == problem.numVariables())
    {
        bool finite = true;
        for (const double v : report.x)
            finite = finite && std::isfinite(v);
        report.maxViolation = finite ? problem.maxViolation(report.x.data()) : std::numeric_limits<double>::infinity();
        if (!finite)
            report.x.clear();
    }
    else
    {
        report.x.clear();
    }
    if (report.message.empty())
        report.message = std::string("ipopt: ") + toString(report.status);
    return report;
}

int IpoptSolver::derivativeCheckErrors(const NmpcProblem &problem)
{
    char path[] = "/tmp/auvplan-derivative-check-XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0)
        return -1;
    close(fd);
    IpoptSolver checker;
    Ipopt::OptionsList &o = *checker.app_->app->Options();
    o.SetStringValue("derivative_test", "second-order");
    o.SetNumericValue("derivative_test_tol", 1e-4);
    o.SetNumericValue("point_perturbation_radius", 0.0);
    o.SetStringValue("output_file", path);
    o.SetIntegerValue("file_print_level", 5);
    checker.app_->app->Initialize(""); // opens output_file
    checker.app_->baseline = o;        // every solve of the checker starts from these
    SolveOptions options;
    options.maxIterations = 0;
    options.wallTimeLimitS = 10.0;
    checker.solve(problem, options);

    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::remove(path);
    static const std::string detected = "Derivative checker detected ";
    if (const auto at = text.find(detected); at != std::string::npos)
        return std::atoi(text.c_str() + at + detected.size());
    if (text.find("No errors detected by derivative checker") != std::string::npos)
        return 0;
    return -1;
}

} // namespace auvplan::local
