#include "local/FastSolver.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace auvplan::local
{
namespace
{
using Clock = std::chrono::steady_clock;

/// Bounds at or beyond this are none (NmpcProblem's infinity is 2e19; Ipopt's default 1e19).
constexpr double kInfinite = 1e19;
/// The largest block: two states of three coordinates (bandwidth 2).
constexpr int kMaxBlock = 6;
/// How far inside its bounds a row's slack starts, also in a warm start. Ipopt's
/// slack_bound_push follows bound_push (1e-6 in auvplan's warm starts); with 1e-6, a warm start
/// whose newly added (lazy) rows are violated leaves steps of about 1e-6 at first, which Ipopt's
/// restoration phase gets out of and this solver, which has none, does not: 0.01 it is.
constexpr double kSlackPush = 1e-2;
/// Ipopt's s_max: the scaling of the dual and complementarity errors starts above it.
constexpr double kScalingThreshold = 100.0;
/// Ipopt's kappa_Sigma: the bound multipliers stay within this factor of mu / slack.
constexpr double kMultiplierSafeguard = 1e10;
/// Inertia correction, Ipopt's defaults: first delta, its growth (first time, then), its
/// decrease from the last one, the smallest and the largest.
constexpr double kDeltaFirst = 1e-4;
constexpr double kDeltaGrowFirst = 100.0;
constexpr double kDeltaGrow = 8.0;
constexpr double kDeltaShrink = 1.0 / 3.0;
constexpr double kDeltaMin = 1e-20;
constexpr double kDeltaMax = 1e40;
/// The filter line search, Ipopt's defaults (Wachter and Biegler 2006, Table 1 and section 3):
/// theta_max and theta_min as factors of max(1, theta_0), gamma_theta, gamma_phi, delta, s_theta,
/// s_phi, alpha_min_frac, kappa_soc.
constexpr double kThetaMaxFactor = 1e4;
constexpr double kThetaMinFactor = 1e-4;
constexpr double kGammaTheta = 1e-5;
constexpr double kGammaPhi = 1e-8;
constexpr double kDelta = 1.0;
constexpr double kSTheta = 1.1;
constexpr double kSPhi = 2.3;
constexpr double kAlphaMinFrac = 0.05;
constexpr double kSocDecrease = 0.99;

using Block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxBlock, kMaxBlock>;
using BlockVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxBlock, 1>;

/**
 * @brief A symmetric block-tridiagonal matrix (blocks of size bs) over n variables, with an
 *        optional border (one more variable coupled to any of them), its Cholesky factor and
 *        solves. Sized by reset(); no allocation when the size does not grow.
 */
class BlockTridiagonal
{
public:
    void reset(int variables, int blockSize, bool border)
    {
        n_ = variables;
        bs_ = blockSize;
        blocks_ = std::max(1, (variables + blockSize - 1) / blockSize);
        border_ = border;
        const auto count = static_cast<std::size_t>(blocks_);
        if (diag_.size() < count)
        {
            diag_.resize(count);
            sub_.resize(count);
            coupling_.resize(count);
            factors_.resize(count);
            y_.resize(count);
        }
        for (int k = 0; k < blocks_; ++k)
        {
            diag_[static_cast<std::size_t>(k)].resize(bs_, bs_);
            sub_[static_cast<std::size_t>(k)].resize(bs_, bs_);
            coupling_[static_cast<std::size_t>(k)].resize(bs_, bs_);
            y_[static_cast<std::size_t>(k)].resize(bs_);
        }
        borderColumn_.resize(static_cast<std::size_t>(n_));
        borderSolve_.resize(static_cast<std::size_t>(n_));
        clear();
    }

    /** @brief All values zero; the padding beyond the last variable is the identity. */
    void clear()
    {
        for (int k = 0; k < blocks_; ++k)
        {
            diag_[static_cast<std::size_t>(k)].setZero();
            sub_[static_cast<std::size_t>(k)].setZero();
        }
        for (int i = n_; i < blocks_ * bs_; ++i)
            diag_[static_cast<std::size_t>(i / bs_)](i % bs_, i % bs_) = 1.0;
        std::fill(borderColumn_.begin(), borderColumn_.end(), 0.0);
        borderDiagonal_ = 0.0;
    }

    /** @brief Adds @p v at (i, j) and (j, i) (once when i == j); index n is the border. The
     *         two must lie in the same or neighbouring blocks (or one be the border). */
    void add(int i, int j, double v)
    {
        if (i < j)
            std::swap(i, j);
        if (i == n_)
        {
            if (j == n_)
                borderDiagonal_ += v;
            else
                borderColumn_[static_cast<std::size_t>(j)] += v;
            return;
        }
        const int bi = i / bs_;
        const int bj = j / bs_;
        const int li = i % bs_;
        const int lj = j % bs_;
        if (bi == bj)
        {
            Block &d = diag_[static_cast<std::size_t>(bi)];
            d(li, lj) += v;
            if (li != lj)
                d(lj, li) += v;
        }
        else
        {
            sub_[static_cast<std::size_t>(bi)](li, lj) += v; // bi == bj + 1
        }
    }

    /** @brief Cholesky of the matrix plus @p delta on every variable's diagonal; false when it
     *         is not positive definite. */
    bool factor(double delta)
    {
        for (int k = 0; k < blocks_; ++k)
        {
            const auto uk = static_cast<std::size_t>(k);
            Block a = diag_[uk];
            for (int i = 0; i < bs_ && k * bs_ + i < n_; ++i)
                a(i, i) += delta;
            if (k > 0)
            {
                // C_k = S_k L_{k-1}^-T, and D_k - C_k C_k^T is what is left to factor.
                Block &c = coupling_[uk];
                c = sub_[uk].transpose();
                factors_[uk - 1].matrixL().solveInPlace(c);
                c.transposeInPlace();
                a.noalias() -= c * c.transpose();
            }
            factors_[uk].compute(a);
            if (factors_[uk].info() != Eigen::Success)
                return false;
        }
        if (border_)
        {
            solveBand(borderColumn_.data(), borderSolve_.data());
            double dot = 0.0;
            for (int i = 0; i < n_; ++i)
                dot += borderColumn_[static_cast<std::size_t>(i)] * borderSolve_[static_cast<std::size_t>(i)];
            schur_ = borderDiagonal_ + delta - dot;
            if (!(schur_ > 0.0) || !std::isfinite(schur_))
                return false;
        }
        return true;
    }

    /** @brief out = M^-1 rhs (n + border values each), after factor(). */
    void solve(const double *rhs, double *out)
    {
        solveBand(rhs, out);
        if (!border_)
            return;
        double dot = 0.0;
        for (int i = 0; i < n_; ++i)
            dot += borderColumn_[static_cast<std::size_t>(i)] * out[i];
        const double last = (rhs[n_] - dot) / schur_;
        for (int i = 0; i < n_; ++i)
            out[i] -= borderSolve_[static_cast<std::size_t>(i)] * last;
        out[n_] = last;
    }

private:
    /// The band's own solve: forward through the blocks, then backward.
    void solveBand(const double *rhs, double *out)
    {
        for (int k = 0; k < blocks_; ++k)
        {
            const auto uk = static_cast<std::size_t>(k);
            BlockVector &y = y_[uk];
            for (int i = 0; i < bs_; ++i)
                y(i) = k * bs_ + i < n_ ? rhs[k * bs_ + i] : 0.0;
            if (k > 0)
                y.noalias() -= coupling_[uk] * y_[uk - 1];
            factors_[uk].matrixL().solveInPlace(y);
        }
        for (int k = blocks_ - 1; k >= 0; --k)
        {
            const auto uk = static_cast<std::size_t>(k);
            BlockVector &x = y_[uk];
            if (k + 1 < blocks_)
                x.noalias() -= coupling_[uk + 1].transpose() * y_[uk + 1];
            factors_[uk].matrixU().solveInPlace(x);
        }
        for (int i = 0; i < n_; ++i)
            out[i] = y_[static_cast<std::size_t>(i / bs_)](i % bs_);
    }

    int n_{0};
    int bs_{3};
    int blocks_{1};
    bool border_{false};
    std::vector<Block> diag_;
    std::vector<Block> sub_; ///< sub_[k] = M(block k, block k - 1)
    std::vector<Block> coupling_;
    std::vector<Eigen::LLT<Block>> factors_;
    std::vector<BlockVector> y_;
    std::vector<double> borderColumn_;
    std::vector<double> borderSolve_;
    double borderDiagonal_{0.0};
    double schur_{1.0};
};

bool finite(double v)
{
    return std::isfinite(v);
}

/// Pushes a value into [lower, upper] as Ipopt does (bound_push, bound_frac).
double pushInside(double v, double lower, double upper, bool hasLower, bool hasUpper, double push)
{
    if (hasLower && hasUpper)
    {
        const double pl = std::min(push * std::max(1.0, std::abs(lower)), push * (upper - lower));
        const double pu = std::min(push * std::max(1.0, std::abs(upper)), push * (upper - lower));
        return std::clamp(v, lower + pl, upper - pu);
    }
    if (hasLower)
        return std::max(v, lower + push * std::max(1.0, std::abs(lower)));
    if (hasUpper)
        return std::min(v, upper - push * std::max(1.0, std::abs(upper)));
    return v;
}
} // namespace

std::string FastSolverOptions::validate() const
{
    std::ostringstream why;
    if (acceptableIterations < 0)
        why << "acceptableIterations must be >= 0; ";
    if (!(acceptableViolation > 0.0) || !(violationTolerance > 0.0) || !(complementarityTolerance > 0.0))
        why << "tolerances must be > 0; ";
    if (!(barrierDecrease > 0.0 && barrierDecrease < 1.0))
        why << "barrierDecrease must be in (0, 1); ";
    if (!(barrierSuperlinear > 1.0 && barrierSuperlinear < 2.0))
        why << "barrierSuperlinear must be in (1, 2); ";
    if (!(barrierTolerance > 0.0))
        why << "barrierTolerance must be > 0; ";
    if (!(minFractionToBoundary > 0.0 && minFractionToBoundary < 1.0))
        why << "minFractionToBoundary must be in (0, 1); ";
    if (!(armijo > 0.0 && armijo < 0.5))
        why << "armijo must be in (0, 0.5); ";
    if (maxSecondOrderCorrections < 0)
        why << "maxSecondOrderCorrections must be >= 0; ";
    if (maxBacktracks < 1)
        why << "maxBacktracks must be >= 1; ";
    std::string text = why.str();
    if (text.size() >= 2)
        text.resize(text.size() - 2);
    return text;
}

/// Everything a solve works in, sized per problem and kept between solves.
struct FastSolver::Workspace
{
    // The problem's structure.
    std::vector<int> jacRows, jacCols, hessRows, hessCols;
    std::vector<int> rowStart; ///< Jacobian entries of row r: rowEntries[rowStart[r] .. rowStart[r + 1])
    std::vector<int> rowEntries;
    std::vector<int> cursor;
    std::vector<double> xl, xu, gl, gu;
    std::vector<char> hasXl, hasXu, hasGl, hasGu;
    // Iterates and steps.
    std::vector<double> x, s, y, zxl, zxu, zsl, zsu;
    std::vector<double> dx, ds, dy, dzxl, dzxu, dzsl, dzsu;
    std::vector<double> xTrial, sTrial, gTrial;
    std::vector<double> slackXl, slackXu, slackGl, slackGu; ///< x - xl, xu - x, s - gl, gu - s
    // Values and derivatives.
    std::vector<double> g, grad, jac, hess;
    // The reduced Newton system.
    std::vector<double> sigmaX, sigmaS, rx, rs, rc, rhs, jdx;
    // A second-order correction's residual, and the step kept while it is tried.
    std::vector<double> rcSoc, dxKeep, dsKeep, dyKeep;
    std::vector<std::pair<double, double>> filter; ///< (theta, phi) pairs no trial point may be worse than in both
    BlockTridiagonal system;
};

FastSolver::FastSolver(FastSolverOptions options)
  : options_(options)
  , work_(std::make_unique<Workspace>())
{
}

FastSolver::~FastSolver() = default;

SolveReport FastSolver::solve(const NmpcProblem &problem, const SolveOptions &options)
{
    if (auto rejected = rejectInvalidInput(problem, options))
        return *rejected;
    SolveReport report;
    if (const std::string why = options_.validate(); !why.empty())
    {
        report.status = SolverStatus::InvalidInput;
        report.backendStatus = "invalid_option";
        report.message = "fast solver options: " + why;
        return report;
    }
    const auto started = Clock::now();
    const auto deadline =
        started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.wallTimeLimitS));
    Workspace &w = *work_;
    const int n = problem.numVariables();
    const int m = problem.numConstraints();
    const int nnzJ = problem.numJacobianNonzeros();
    const int nnzH = problem.numHessianNonzeros();
    const auto un = static_cast<std::size_t>(n);
    const auto um = static_cast<std::size_t>(m);
    const bool border = problem.hasSlack();
    const int stateVariables = border ? n - 1 : n;

    // Structure: the Jacobian by rows, the band's width in states.
    w.jacRows.resize(static_cast<std::size_t>(nnzJ));
    w.jacCols.resize(static_cast<std::size_t>(nnzJ));
    w.hessRows.resize(static_cast<std::size_t>(nnzH));
    w.hessCols.resize(static_cast<std::size_t>(nnzH));
    problem.jacobianStructure(w.jacRows.data(), w.jacCols.data());
    problem.hessianStructure(w.hessRows.data(), w.hessCols.data());
    w.rowStart.assign(um + 1, 0);
    for (int k = 0; k < nnzJ; ++k)
        ++w.rowStart[static_cast<std::size_t>(w.jacRows[static_cast<std::size_t>(k)]) + 1];
    for (std::size_t r = 0; r < um; ++r)
        w.rowStart[r + 1] += w.rowStart[r];
    w.rowEntries.resize(static_cast<std::size_t>(nnzJ));
    {
        std::vector<int> &next = w.rowEntries; // filled through a cursor per row
        std::vector<int> &cursor = w.cursor;
        cursor.assign(w.rowStart.begin(), w.rowStart.end() - 1);
        for (int k = 0; k < nnzJ; ++k)
            next[static_cast<std::size_t>(cursor[static_cast<std::size_t>(w.jacRows[static_cast<std::size_t>(k)])]++)] =
                k;
    }
    int bandwidth = 1;
    const auto stateOf = [](int column) { return column / 3; };
    for (std::size_t r = 0; r < um; ++r)
    {
        int lo = std::numeric_limits<int>::max();
        int hi = -1;
        for (int e = w.rowStart[r]; e < w.rowStart[r + 1]; ++e)
        {
            const int col = w.jacCols[static_cast<std::size_t>(w.rowEntries[static_cast<std::size_t>(e)])];
            for (int f = w.rowStart[r]; f < e; ++f)
                if (w.jacCols[static_cast<std::size_t>(w.rowEntries[static_cast<std::size_t>(f)])] == col)
                {
                    report.status = SolverStatus::InvalidInput;
                    report.backendStatus = "invalid_structure";
                    report.message = "fast solver: a Jacobian row names a variable twice";
                    return report;
                }
            if (col >= stateVariables)
                continue;
            lo = std::min(lo, stateOf(col));
            hi = std::max(hi, stateOf(col));
        }
        if (hi >= 0)
            bandwidth = std::max(bandwidth, hi - lo);
    }
    for (int k = 0; k < nnzH; ++k)
        bandwidth = std::max(bandwidth, stateOf(w.hessRows[static_cast<std::size_t>(k)]) -
                                            stateOf(w.hessCols[static_cast<std::size_t>(k)]));
    if (3 * bandwidth > kMaxBlock)
    {
        report.status = SolverStatus::InvalidInput;
        report.backendStatus = "invalid_structure";
        report.message = "fast solver: rows couple states more than two apart";
        return report;
    }
    w.system.reset(stateVariables, 3 * bandwidth, border);

    // Bounds.
    w.xl.resize(un);
    w.xu.resize(un);
    w.gl.resize(um);
    w.gu.resize(um);
    problem.variableBounds(w.xl.data(), w.xu.data());
    problem.constraintBounds(w.gl.data(), w.gu.data());
    const auto flags = [](std::vector<char> &out, const std::vector<double> &bound, bool lower)
    {
        out.resize(bound.size());
        for (std::size_t i = 0; i < bound.size(); ++i)
            out[i] = lower ? bound[i] > -kInfinite : bound[i] < kInfinite;
    };
    flags(w.hasXl, w.xl, true);
    flags(w.hasXu, w.xu, false);
    flags(w.hasGl, w.gl, true);
    flags(w.hasGu, w.gu, false);
    // Equal bounds (a fixed variable, an equality row) leave no interior for the barrier; the
    // NMPC's NLP has none, and such a problem goes to the fallback.
    const auto fixedBounds = [](const std::vector<double> &l, const std::vector<double> &u)
    {
        for (std::size_t i = 0; i < l.size(); ++i)
            if (!(u[i] - l[i] > 1e-12))
                return true;
        return false;
    };
    if (fixedBounds(w.xl, w.xu) || fixedBounds(w.gl, w.gu))
    {
        report.status = SolverStatus::InvalidInput;
        report.backendStatus = "invalid_structure";
        report.message = "fast solver: equal (or crossed) bounds: no interior for the barrier";
        return report;
    }

    for (auto *v : {&w.x, &w.zxl, &w.zxu, &w.dx, &w.dzxl, &w.dzxu, &w.xTrial, &w.slackXl, &w.slackXu, &w.grad,
                    &w.sigmaX, &w.rx, &w.dxKeep})
        v->assign(un, 0.0);
    w.rhs.assign(un, 0.0);
    for (auto *v : {&w.s,       &w.y,       &w.zsl, &w.zsu,    &w.ds, &w.dy, &w.dzsl, &w.dzsu,  &w.sTrial, &w.gTrial,
                    &w.slackGl, &w.slackGu, &w.g,   &w.sigmaS, &w.rs, &w.rc, &w.jdx,  &w.rcSoc, &w.dsKeep, &w.dyKeep})
        v->assign(um, 0.0);
    w.jac.assign(static_cast<std::size_t>(nnzJ), 0.0);
    w.hess.assign(static_cast<std::size_t>(nnzH), 0.0);

    // The starting point: the initial guess pushed inside the bounds, the slacks at g pushed
    // inside theirs, multipliers of the rows zero (Ipopt's constr_mult_init_max 0), bound multipliers 1.
    double mu = options.warmStart ? 1e-3 : 0.1;
    const double push = options.warmStart ? 1e-6 : 1e-2;
    problem.initialPoint(w.x.data());
    for (std::size_t i = 0; i < un; ++i)
        w.x[i] = pushInside(w.x[i], w.xl[i], w.xu[i], w.hasXl[i], w.hasXu[i], push);
    problem.constraints(w.x.data(), w.g.data());
    for (std::size_t r = 0; r < um; ++r)
        w.s[r] = pushInside(w.g[r], w.gl[r], w.gu[r], w.hasGl[r], w.hasGu[r], kSlackPush);
    const auto slacks = [&w, un, um](const std::vector<double> &x, const std::vector<double> &s)
    {
        for (std::size_t i = 0; i < un; ++i)
        {
            w.slackXl[i] = w.hasXl[i] ? x[i] - w.xl[i] : 1.0;
            w.slackXu[i] = w.hasXu[i] ? w.xu[i] - x[i] : 1.0;
        }
        for (std::size_t r = 0; r < um; ++r)
        {
            w.slackGl[r] = w.hasGl[r] ? s[r] - w.gl[r] : 1.0;
            w.slackGu[r] = w.hasGu[r] ? w.gu[r] - s[r] : 1.0;
        }
    };
    slacks(w.x, w.s);
    const auto initialMultiplier = [](bool has) { return has ? 1.0 : 0.0; }; // Ipopt's bound_mult_init_val
    for (std::size_t i = 0; i < un; ++i)
    {
        w.zxl[i] = initialMultiplier(w.hasXl[i]);
        w.zxu[i] = initialMultiplier(w.hasXu[i]);
    }
    for (std::size_t r = 0; r < um; ++r)
    {
        w.zsl[r] = initialMultiplier(w.hasGl[r]);
        w.zsu[r] = initialMultiplier(w.hasGu[r]);
    }
    const double muMin = options.tolerance / 10.0;
    double tau = std::max(options_.minFractionToBoundary, 1.0 - mu);
    double thetaMax = 0.0;
    double thetaMin = 0.0;
    w.filter.clear();
    w.filter.reserve(static_cast<std::size_t>(options.maxIterations) + 1); // at most one entry per iteration
    double lastDelta = 0.0;
    int acceptableCount = 0;

    double f = problem.objective(w.x.data());
    const auto finish = [&](SolverStatus status, const char *backend, int code, std::string message)
    {
        report.status = status;
        report.backendStatus = backend;
        report.backendCode = code;
        report.x.assign(w.x.begin(), w.x.end());
        bool allFinite = true;
        for (const double v : report.x)
            allFinite = allFinite && finite(v);
        if (!allFinite)
        {
            report.x.clear();
            report.maxViolation = std::numeric_limits<double>::infinity();
        }
        else
        {
            // NmpcProblem::maxViolation's measure, from g(x) at hand (no allocation).
            double worst = 0.0;
            for (std::size_t r = 0; r < um; ++r)
                worst = std::max({worst, w.hasGl[r] ? w.gl[r] - w.g[r] : 0.0, w.hasGu[r] ? w.g[r] - w.gu[r] : 0.0});
            for (std::size_t i = 0; i < un; ++i)
                worst = std::max({worst, w.hasXl[i] ? w.xl[i] - w.x[i] : 0.0, w.hasXu[i] ? w.x[i] - w.xu[i] : 0.0});
            report.objective = f;
            report.maxViolation = finite(worst) ? worst : std::numeric_limits<double>::infinity();
        }
        report.wallTimeS = std::chrono::duration<double>(Clock::now() - started).count();
        report.message = "fast: " + std::move(message);
        return report;
    };

    // The barrier objective and the l1 merit at (x, s) with g = g(x).
    const auto barrierObjective = [&](double fx, const std::vector<double> &x, const std::vector<double> &s)
    {
        double b = fx;
        for (std::size_t i = 0; i < un; ++i)
        {
            if (w.hasXl[i])
                b -= mu * std::log(x[i] - w.xl[i]);
            if (w.hasXu[i])
                b -= mu * std::log(w.xu[i] - x[i]);
        }
        for (std::size_t r = 0; r < um; ++r)
        {
            if (w.hasGl[r])
                b -= mu * std::log(s[r] - w.gl[r]);
            if (w.hasGu[r])
                b -= mu * std::log(w.gu[r] - s[r]);
        }
        return b;
    };
    const auto infeasibility = [um](const std::vector<double> &g, const std::vector<double> &s)
    {
        double sum = 0.0;
        for (std::size_t r = 0; r < um; ++r)
            sum += std::abs(g[r] - s[r]);
        return sum;
    };
    const auto violation = [&w, um](const std::vector<double> &g)
    {
        double worst = 0.0;
        for (std::size_t r = 0; r < um; ++r)
            worst = std::max({worst, w.hasGl[r] ? w.gl[r] - g[r] : 0.0, w.hasGu[r] ? g[r] - w.gu[r] : 0.0});
        return worst;
    };
    for (int iteration = 0;; ++iteration)
    {
        if (!finite(f))
            return finish(SolverStatus::Failure, "invalid_number", 4, "the objective is not finite");
        problem.objectiveGradient(w.x.data(), w.grad.data());
        problem.jacobianValues(w.x.data(), w.jac.data());
        slacks(w.x, w.s);

        // Optimality: the dual residuals, the primal one, complementarity.
        for (std::size_t i = 0; i < un; ++i)
            w.rx[i] = w.grad[i] - w.zxl[i] + w.zxu[i];
        for (int k = 0; k < nnzJ; ++k)
            w.rx[static_cast<std::size_t>(w.jacCols[static_cast<std::size_t>(k)])] +=
                w.jac[static_cast<std::size_t>(k)] *
                w.y[static_cast<std::size_t>(w.jacRows[static_cast<std::size_t>(k)])];
        double dualInf = 0.0;
        double primalInf = 0.0;
        double multiplierSum = 0.0;
        double boundMultiplierSum = 0.0;
        int boundCount = 0;
        for (std::size_t i = 0; i < un; ++i)
        {
            dualInf = std::max(dualInf, std::abs(w.rx[i]));
            boundMultiplierSum += w.zxl[i] + w.zxu[i];
            boundCount += w.hasXl[i] + w.hasXu[i];
        }
        for (std::size_t r = 0; r < um; ++r)
        {
            dualInf = std::max(dualInf, std::abs(-w.y[r] - w.zsl[r] + w.zsu[r]));
            primalInf = std::max(primalInf, std::abs(w.g[r] - w.s[r]));
            multiplierSum += std::abs(w.y[r]);
            boundMultiplierSum += w.zsl[r] + w.zsu[r];
            boundCount += w.hasGl[r] + w.hasGu[r];
        }
        const auto complementarity = [&](double target)
        {
            double worst = 0.0;
            for (std::size_t i = 0; i < un; ++i)
            {
                if (w.hasXl[i])
                    worst = std::max(worst, std::abs(w.slackXl[i] * w.zxl[i] - target));
                if (w.hasXu[i])
                    worst = std::max(worst, std::abs(w.slackXu[i] * w.zxu[i] - target));
            }
            for (std::size_t r = 0; r < um; ++r)
            {
                if (w.hasGl[r])
                    worst = std::max(worst, std::abs(w.slackGl[r] * w.zsl[r] - target));
                if (w.hasGu[r])
                    worst = std::max(worst, std::abs(w.slackGu[r] * w.zsu[r] - target));
            }
            return worst;
        };
        const double sd = std::max(kScalingThreshold, (multiplierSum + boundMultiplierSum) /
                                                          std::max(1.0, static_cast<double>(m + boundCount))) /
                          kScalingThreshold;
        const double sc =
            std::max(kScalingThreshold, boundMultiplierSum / std::max(1.0, static_cast<double>(boundCount))) /
            kScalingThreshold;
        const double compl0 = complementarity(0.0);
        const double error = std::max({dualInf / sd, primalInf, compl0 / sc});
        const double gViolation = violation(w.g);
        if (!finite(error))
            return finish(SolverStatus::Failure, "invalid_number", 4, "a derivative is not finite");
        report.iterations = iteration;
        if (error <= options.tolerance && gViolation <= options_.violationTolerance &&
            compl0 <= options_.complementarityTolerance)
            return finish(SolverStatus::Converged, "converged", 0, "converged");
        if (options_.acceptableIterations > 0 && error <= options.acceptableTolerance &&
            gViolation <= options_.acceptableViolation)
        {
            if (++acceptableCount >= options_.acceptableIterations)
                return finish(SolverStatus::Converged, "acceptable", 1, "solved to the acceptable level");
        }
        else
        {
            acceptableCount = 0;
        }
        if (iteration >= options.maxIterations)
            return finish(SolverStatus::NoConvergence, "max_iterations", 2, "iteration limit");
        if (Clock::now() > deadline)
            return finish(SolverStatus::Timeout, "timeout", 3, "deadline passed");

        // The barrier problem solved well enough: decrease mu (possibly more than once).
        while (mu > muMin &&
               std::max({dualInf / sd, primalInf, complementarity(mu) / sc}) <= options_.barrierTolerance * mu)
        {
            mu = std::max(muMin, std::min(options_.barrierDecrease * mu, std::pow(mu, options_.barrierSuperlinear)));
            tau = std::max(options_.minFractionToBoundary, 1.0 - mu);
            w.filter.clear(); // a new barrier problem
        }

        // The reduced Newton system.
        problem.hessianValues(w.x.data(), 1.0, w.y.data(), w.hess.data());
        for (std::size_t i = 0; i < un; ++i)
        {
            w.sigmaX[i] = (w.hasXl[i] ? w.zxl[i] / w.slackXl[i] : 0.0) + (w.hasXu[i] ? w.zxu[i] / w.slackXu[i] : 0.0);
            w.rx[i] = w.grad[i] - (w.hasXl[i] ? mu / w.slackXl[i] : 0.0) + (w.hasXu[i] ? mu / w.slackXu[i] : 0.0);
        }
        for (int k = 0; k < nnzJ; ++k)
            w.rx[static_cast<std::size_t>(w.jacCols[static_cast<std::size_t>(k)])] +=
                w.jac[static_cast<std::size_t>(k)] *
                w.y[static_cast<std::size_t>(w.jacRows[static_cast<std::size_t>(k)])];
        for (std::size_t r = 0; r < um; ++r)
        {
            w.sigmaS[r] = (w.hasGl[r] ? w.zsl[r] / w.slackGl[r] : 0.0) + (w.hasGu[r] ? w.zsu[r] / w.slackGu[r] : 0.0);
            w.rs[r] = -w.y[r] - (w.hasGl[r] ? mu / w.slackGl[r] : 0.0) + (w.hasGu[r] ? mu / w.slackGu[r] : 0.0);
            w.rc[r] = w.g[r] - w.s[r];
        }
        const auto assemble = [&]()
        {
            w.system.clear();
            for (int k = 0; k < nnzH; ++k)
                w.system.add(w.hessRows[static_cast<std::size_t>(k)], w.hessCols[static_cast<std::size_t>(k)],
                             w.hess[static_cast<std::size_t>(k)]);
            for (std::size_t i = 0; i < un; ++i)
                w.system.add(static_cast<int>(i), static_cast<int>(i), w.sigmaX[i]);
            for (std::size_t r = 0; r < um; ++r)
            {
                const double sigma = w.sigmaS[r];
                for (int a = w.rowStart[r]; a < w.rowStart[r + 1]; ++a)
                {
                    const auto ka = static_cast<std::size_t>(w.rowEntries[static_cast<std::size_t>(a)]);
                    for (int b = w.rowStart[r]; b <= a; ++b)
                    {
                        const auto kb = static_cast<std::size_t>(w.rowEntries[static_cast<std::size_t>(b)]);
                        w.system.add(w.jacCols[ka], w.jacCols[kb], sigma * w.jac[ka] * w.jac[kb]);
                    }
                }
            }
        };
        assemble();
        // Inertia correction: the reduced matrix must be positive definite.
        double delta = 0.0;
        bool factored = w.system.factor(0.0);
        if (!factored)
        {
            delta = lastDelta == 0.0 ? kDeltaFirst : std::max(kDeltaMin, kDeltaShrink * lastDelta);
            while (!(factored = w.system.factor(delta)))
            {
                delta *= lastDelta == 0.0 ? kDeltaGrowFirst : kDeltaGrow;
                if (delta > kDeltaMax)
                    return finish(SolverStatus::NoConvergence, "step_computation_failed", 5,
                                  "no positive definite regularisation of the Newton system");
            }
            lastDelta = delta;
        }

        // The step, for a constraint residual rc (rc: the step's; a second-order correction's).
        const auto computeStep = [&](const std::vector<double> &rcUsed)
        {
            for (std::size_t i = 0; i < un; ++i)
                w.rhs[i] = -w.rx[i];
            for (std::size_t r = 0; r < um; ++r)
            {
                const double t = w.sigmaS[r] * rcUsed[r] + w.rs[r];
                for (int e = w.rowStart[r]; e < w.rowStart[r + 1]; ++e)
                {
                    const auto k = static_cast<std::size_t>(w.rowEntries[static_cast<std::size_t>(e)]);
                    w.rhs[static_cast<std::size_t>(w.jacCols[k])] -= w.jac[k] * t;
                }
            }
            w.system.solve(w.rhs.data(), w.dx.data());
            for (std::size_t r = 0; r < um; ++r)
            {
                double jd = 0.0;
                for (int e = w.rowStart[r]; e < w.rowStart[r + 1]; ++e)
                {
                    const auto k = static_cast<std::size_t>(w.rowEntries[static_cast<std::size_t>(e)]);
                    jd += w.jac[k] * w.dx[static_cast<std::size_t>(w.jacCols[k])];
                }
                w.jdx[r] = jd;
                w.ds[r] = jd + rcUsed[r];
                w.dy[r] = w.sigmaS[r] * w.ds[r] + w.rs[r];
            }
        };
        // The largest step in (0, 1] that keeps every slack at least (1 - tau) of what it is.
        const auto maxStep = [&]()
        {
            double alpha = 1.0;
            for (std::size_t i = 0; i < un; ++i)
            {
                if (w.hasXl[i] && w.dx[i] < 0.0)
                    alpha = std::min(alpha, -tau * w.slackXl[i] / w.dx[i]);
                if (w.hasXu[i] && w.dx[i] > 0.0)
                    alpha = std::min(alpha, tau * w.slackXu[i] / w.dx[i]);
            }
            for (std::size_t r = 0; r < um; ++r)
            {
                if (w.hasGl[r] && w.ds[r] < 0.0)
                    alpha = std::min(alpha, -tau * w.slackGl[r] / w.ds[r]);
                if (w.hasGu[r] && w.ds[r] > 0.0)
                    alpha = std::min(alpha, tau * w.slackGu[r] / w.ds[r]);
            }
            return alpha;
        };
        computeStep(w.rc);
        for (const double v : w.dx)
            if (!finite(v))
                return finish(SolverStatus::Failure, "invalid_number", 4, "the Newton step is not finite");

        // The filter line search (Wachter and Biegler 2006, section 2.3), with second-order
        // corrections; theta is the 1-norm of g - s, phi the barrier objective.
        double slope = 0.0; // of phi along (dx, ds)
        for (std::size_t i = 0; i < un; ++i)
            slope +=
                (w.grad[i] - (w.hasXl[i] ? mu / w.slackXl[i] : 0.0) + (w.hasXu[i] ? mu / w.slackXu[i] : 0.0)) * w.dx[i];
        for (std::size_t r = 0; r < um; ++r)
            slope += ((w.hasGl[r] ? -mu / w.slackGl[r] : 0.0) + (w.hasGu[r] ? mu / w.slackGu[r] : 0.0)) * w.ds[r];
        const double theta = infeasibility(w.g, w.s);
        const double phi = barrierObjective(f, w.x, w.s);
        if (iteration == 0)
        {
            thetaMax = kThetaMaxFactor * std::max(1.0, theta);
            thetaMin = kThetaMinFactor * std::max(1.0, theta);
        }
        const double alphaMax = maxStep();
        // The smallest step worth trying (Wachter and Biegler 2006, eq. 23, with Ipopt's safety factor).
        double alphaMin = kGammaTheta;
        if (slope < 0.0)
        {
            alphaMin = std::min(kGammaTheta, kGammaPhi * theta / -slope);
            if (theta <= thetaMin)
                alphaMin = std::min(alphaMin, kDelta * std::pow(theta, kSTheta) / std::pow(-slope, kSPhi));
        }
        alphaMin *= kAlphaMinFrac;
        double alpha = alphaMax;
        bool accepted = false;
        bool fType = false;
        double fTrial = f;
        const auto inFilter = [&](double th, double ph)
        {
            for (const auto &[ft, fp] : w.filter)
                if (th >= ft && ph >= fp)
                    return true;
            return false;
        };
        // Whether the trial point at step a along (dxUsed, dsUsed) is acceptable; alphaLine: the
        // step along the line search's own direction (for the switching condition).
        const auto tryPoint = [&](double a, double alphaLine)
        {
            for (std::size_t i = 0; i < un; ++i)
                w.xTrial[i] = w.x[i] + a * w.dx[i];
            for (std::size_t r = 0; r < um; ++r)
                w.sTrial[r] = w.s[r] + a * w.ds[r];
            fTrial = problem.objective(w.xTrial.data());
            problem.constraints(w.xTrial.data(), w.gTrial.data());
            const double th = infeasibility(w.gTrial, w.sTrial);
            const double ph = barrierObjective(fTrial, w.xTrial, w.sTrial);
            if (!finite(th) || !finite(ph) || th > thetaMax || inFilter(th, ph))
                return false;
            const bool switching =
                slope < 0.0 && alphaLine * std::pow(-slope, kSPhi) > kDelta * std::pow(theta, kSTheta);
            if (theta <= thetaMin && switching)
            {
                fType = ph <= phi + options_.armijo * alphaLine * slope;
                return fType;
            }
            fType = false;
            return th <= (1.0 - kGammaTheta) * theta || ph <= phi - kGammaPhi * theta;
        };
        for (int backtrack = 0; backtrack < options_.maxBacktracks && alpha >= alphaMin; ++backtrack)
        {
            if (tryPoint(alpha, alpha))
            {
                accepted = true;
                break;
            }
            if (backtrack == 0 && infeasibility(w.gTrial, w.sTrial) >= theta)
            {
                // Second-order corrections: the step again with the constraints' residual at
                // the trial point added (Ipopt's c_soc = alpha c(x) + c(x + alpha d)).
                std::swap(w.dx, w.dxKeep); // the step is kept for backtracking (no allocation)
                std::swap(w.ds, w.dsKeep);
                std::swap(w.dy, w.dyKeep);
                std::copy(w.rc.begin(), w.rc.end(), w.rcSoc.begin());
                double thetaOld = theta;
                double alphaSoc = alpha;
                for (int p = 0; p < options_.maxSecondOrderCorrections; ++p)
                {
                    for (std::size_t r = 0; r < um; ++r)
                        w.rcSoc[r] = alphaSoc * w.rcSoc[r] + (w.gTrial[r] - w.sTrial[r]);
                    computeStep(w.rcSoc);
                    alphaSoc = maxStep();
                    if (tryPoint(alphaSoc, alpha))
                    {
                        accepted = true;
                        break;
                    }
                    const double thetaSoc = infeasibility(w.gTrial, w.sTrial);
                    if (thetaSoc > kSocDecrease * thetaOld)
                        break;
                    thetaOld = thetaSoc;
                }
                if (accepted)
                {
                    alpha = alphaSoc;
                    break;
                }
                std::swap(w.dx, w.dxKeep);
                std::swap(w.ds, w.dsKeep);
                std::swap(w.dy, w.dyKeep);
            }
            alpha *= 0.5;
        }
        if (!accepted)
            return finish(SolverStatus::NoConvergence, "line_search_failed", 6,
                          "the step is too small for the filter (no restoration phase)");
        if (!fType)
            w.filter.emplace_back((1.0 - kGammaTheta) * theta, phi - kGammaPhi * theta);

        // Bound multipliers' steps along the step taken (a second-order correction's when one
        // was accepted), and their own fraction to the boundary.
        double alphaDual = 1.0;
        const auto dualStep = [&](bool has, double slack, double z, double sigma, double d, double sign, double &dz)
        {
            dz = has ? mu / slack - z - sign * sigma * d : 0.0;
            if (has && dz < 0.0)
                alphaDual = std::min(alphaDual, -tau * z / dz);
        };
        for (std::size_t i = 0; i < un; ++i)
        {
            dualStep(w.hasXl[i], w.slackXl[i], w.zxl[i], w.hasXl[i] ? w.zxl[i] / w.slackXl[i] : 0.0, w.dx[i], 1.0,
                     w.dzxl[i]);
            dualStep(w.hasXu[i], w.slackXu[i], w.zxu[i], w.hasXu[i] ? w.zxu[i] / w.slackXu[i] : 0.0, w.dx[i], -1.0,
                     w.dzxu[i]);
        }
        for (std::size_t r = 0; r < um; ++r)
        {
            dualStep(w.hasGl[r], w.slackGl[r], w.zsl[r], w.hasGl[r] ? w.zsl[r] / w.slackGl[r] : 0.0, w.ds[r], 1.0,
                     w.dzsl[r]);
            dualStep(w.hasGu[r], w.slackGu[r], w.zsu[r], w.hasGu[r] ? w.zsu[r] / w.slackGu[r] : 0.0, w.ds[r], -1.0,
                     w.dzsu[r]);
        }

        // Take the step: primal and row multipliers by alpha, bound multipliers by their own.
        std::swap(w.x, w.xTrial);
        std::swap(w.s, w.sTrial);
        std::swap(w.g, w.gTrial);
        f = fTrial;
        for (std::size_t r = 0; r < um; ++r)
            w.y[r] += alpha * w.dy[r];
        for (std::size_t i = 0; i < un; ++i)
        {
            w.zxl[i] += alphaDual * w.dzxl[i];
            w.zxu[i] += alphaDual * w.dzxu[i];
        }
        for (std::size_t r = 0; r < um; ++r)
        {
            w.zsl[r] += alphaDual * w.dzsl[r];
            w.zsu[r] += alphaDual * w.dzsu[r];
        }
        slacks(w.x, w.s);
        const auto safeguard = [mu](bool has, double slack, double &z)
        {
            if (has)
                z = std::clamp(z, mu / (kMultiplierSafeguard * slack), kMultiplierSafeguard * mu / slack);
        };
        for (std::size_t i = 0; i < un; ++i)
        {
            safeguard(w.hasXl[i], w.slackXl[i], w.zxl[i]);
            safeguard(w.hasXu[i], w.slackXu[i], w.zxu[i]);
        }
        for (std::size_t r = 0; r < um; ++r)
        {
            safeguard(w.hasGl[r], w.slackGl[r], w.zsl[r]);
            safeguard(w.hasGu[r], w.slackGu[r], w.zsu[r]);
        }
    }
}

FallbackSolver::FallbackSolver(std::unique_ptr<NlpSolver> primary, std::unique_ptr<NlpSolver> fallback)
  : primary_(std::move(primary))
  , fallback_(std::move(fallback))
{
}

FallbackSolver::~FallbackSolver() = default;

std::string FallbackSolver::name() const
{
    return primary_->name() + " (" + fallback_->name() + " fallback)";
}

SolveReport FallbackSolver::solve(const NmpcProblem &problem, const SolveOptions &options)
{
    ++counts_.solves;
    const auto started = Clock::now();
    SolveReport first = primary_->solve(problem, options);
    if (first.status == SolverStatus::InvalidInput && first.backendStatus.empty())
        return first; // the problem or the options themselves: the fallback would refuse them too
    // Converged: done. Out of time: no time is left for the fallback either (the primary's last
    // point, still to be checked by the caller, is all there is).
    if (isConverged(first.status) || first.status == SolverStatus::Timeout)
        return first;
    ++counts_.fallbacks;
    SolveOptions rest = options;
    const double spent = std::chrono::duration<double>(Clock::now() - started).count();
    rest.wallTimeLimitS = std::max(1e-3, options.wallTimeLimitS - spent);
    SolveReport second = fallback_->solve(problem, rest);
    second.fellBack = true;
    second.primaryStatus = first.backendStatus.empty() ? toString(first.status) : first.backendStatus;
    second.iterations += first.iterations;
    second.wallTimeS += first.wallTimeS;
    if (second.hasFeasiblePoint())
    {
        ++counts_.fallbackSuccesses;
        return second;
    }
    // Neither converged: the primary's point when it is the feasible one.
    if (first.hasFeasiblePoint())
    {
        first.iterations = second.iterations;
        first.wallTimeS = second.wallTimeS;
        first.fellBack = false;
        return first;
    }
    return second;
}

} // namespace auvplan::local
