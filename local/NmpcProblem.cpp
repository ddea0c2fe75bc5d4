#include "local/NmpcProblem.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unsupported/Eigen/AutoDiff>

namespace auvplan::local
{
namespace
{
/// What the NLP calls infinity (Ipopt's default nlp_upper_bound_inf is 1e19).
constexpr double kInfinity = 2e19;
/// m: the cone row's sqrt(rho^2 + eps^2), smooth on the axis, conservative by eps^2 / (2 rho).
constexpr double kConeSmoothing = 1e-3;

/// Entries of a 3 x 3 diagonal block kept (lower triangle), row-major.
constexpr std::array<std::pair<int, int>, 6> kLowerTriangle{{{0, 0}, {1, 0}, {1, 1}, {2, 0}, {2, 1}, {2, 2}}};

/**
 * @brief f(x), and when asked its gradient and Hessian by forward-mode automatic
 *        differentiation (Eigen's AutoDiffScalar; nested, forward over forward, for the
 *        Hessian). @p f is generic in the scalar type: f(Eigen::Matrix<T, N, 1>) -> T.
 */
template <int N, class F>
double differentiate(const F &f, const Eigen::Matrix<double, N, 1> &x, Eigen::Matrix<double, N, 1> *gradient,
                     Eigen::Matrix<double, N, N> *hessian)
{
    using Vector = Eigen::Matrix<double, N, 1>;
    using Inner = Eigen::AutoDiffScalar<Vector>;
    if (hessian)
    {
        using Outer = Eigen::AutoDiffScalar<Eigen::Matrix<Inner, N, 1>>;
        Eigen::Matrix<Outer, N, 1> v;
        for (int j = 0; j < N; ++j)
        {
            v(j).value() = Inner(x(j), N, j);
            for (int k = 0; k < N; ++k)
                v(j).derivatives()(k) = Inner(j == k ? 1.0 : 0.0, Vector::Zero());
        }
        const Outer y = f(v);
        if (gradient)
            *gradient = y.value().derivatives();
        for (int j = 0; j < N; ++j)
            hessian->row(j) = y.derivatives()(j).derivatives().transpose();
        return y.value().value();
    }
    if (gradient)
    {
        Eigen::Matrix<Inner, N, 1> v;
        for (int j = 0; j < N; ++j)
            v(j) = Inner(x(j), N, j);
        const Inner y = f(v);
        *gradient = y.derivatives();
        return y.value();
    }
    return f(x);
}
} // namespace

std::string NmpcProblemSpec::validate() const
{
    std::ostringstream why;
    if (intervals < 1)
        why << "intervals must be >= 1, got " << intervals << "; ";
    if (static_cast<int>(initialGuess.size()) != intervals + 1)
        why << "initialGuess must hold intervals + 1 = " << intervals + 1 << " states, got " << initialGuess.size()
            << "; ";
    for (const auto &s : initialGuess)
        if (!s.allFinite())
        {
            why << "initialGuess has a non-finite state; ";
            break;
        }
    if (!start.allFinite() || !end.allFinite())
        why << "start and end must be finite; ";
    for (const auto &t : clearanceTerms)
    {
        if (t.obstacle < 0 || t.obstacle >= static_cast<int>(obstacles.size()) || t.segment < 0 ||
            t.segment >= intervals || t.alpha < 0.0 || t.alpha >= 1.0)
        {
            why << "a clearance term is out of range (obstacle " << t.obstacle << ", segment " << t.segment
                << ", alpha " << t.alpha << "); ";
            break;
        }
    }
    if (perception && (perception->state < 1 || perception->state >= intervals))
        why << "perception.state must be in [1, " << intervals - 1 << "], got " << perception->state << "; ";
    if (maxSegmentLength && !(*maxSegmentLength > 0.0))
        why << "maxSegmentLength must be > 0; ";
    if (disturbance)
    {
        if (!(disturbance->radius > 0.0))
            why << "disturbance.radius must be > 0; ";
        if (disturbance->weights.size() != disturbance->centres.size())
            why << "disturbance needs one weight per centre; ";
        for (const double w : disturbance->weights)
            if (!(std::isfinite(w) && w >= 0.0))
            {
                why << "disturbance weights must be finite and >= 0; ";
                break;
            }
    }
    if (follow && (follow->points.size() != static_cast<std::size_t>(intervals + 1) ||
                   !(std::isfinite(follow->weight) && follow->weight >= 0.0)))
        why << "follow needs intervals + 1 points and a finite weight >= 0; ";
    if (dynamic)
    {
        if (const std::string problem = dynamic->validate(); !problem.empty())
            why << "dynamic: " << problem << "; ";
        if (!(minSegmentLength && *minSegmentLength > 0.0))
            why << "the dynamic formulation needs minSegmentLength > 0; ";
    }
    std::string text = why.str();
    if (text.size() >= 2)
        text.resize(text.size() - 2);
    return text;
}

NmpcProblem::NmpcProblem(NmpcProblemSpec spec)
  : spec_(std::move(spec))
{
    numFree_ = std::max(0, spec_.intervals - 1);
    numVariables_ = 3 * numFree_ + (spec_.perception ? 1 : 0);
    bandwidth_ = spec_.maxSecondDifference || spec_.dynamic ? 2 : 1;
    buildRows();
    buildSparsity();
}

Vec3 NmpcProblem::state(const double *x, int i) const
{
    if (i <= 0)
        return spec_.start;
    if (i >= spec_.intervals)
        return spec_.end;
    const double *s = x + 3 * (i - 1);
    return {s[0], s[1], s[2]};
}

void NmpcProblem::addRow(Row row)
{
    // A row whose states are all fixed is a constant: nothing to optimise.
    bool anyFree = false;
    for (int m = 0; m < row.count; ++m)
        anyFree = anyFree || (row.state[static_cast<std::size_t>(m)] >= 1 &&
                              row.state[static_cast<std::size_t>(m)] < spec_.intervals);
    if (anyFree)
        rows_.push_back(row);
}

void NmpcProblem::buildRows()
{
    const int n = spec_.intervals;
    for (const ClearanceTerm &t : spec_.clearanceTerms)
    {
        const NlpObstacle &o = spec_.obstacles[static_cast<std::size_t>(t.obstacle)];
        Row row;
        row.kind = o.shape == NlpObstacle::Shape::Sphere ? RowKind::SphereClearance : RowKind::BoxClearance;
        row.parameter = t.obstacle;
        if (t.alpha == 0.0)
        {
            row.count = 1;
            row.state = {t.segment, 0, 0};
            row.weight = {1.0, 0.0, 0.0};
        }
        else
        {
            row.count = 2;
            row.state = {t.segment, t.segment + 1, 0};
            row.weight = {1.0 - t.alpha, t.alpha, 0.0};
        }
        row.lower = o.shape == NlpObstacle::Shape::Sphere ? o.keepOut * o.keepOut : o.keepOut;
        row.upper = kInfinity;
        addRow(row);
    }
    if (spec_.cageCenter)
    {
        for (int i = 1; i < n; ++i)
        {
            Row row;
            row.kind = RowKind::CageWall;
            row.count = 1;
            row.state = {i, 0, 0};
            row.weight = {1.0, 0.0, 0.0};
            row.lower = -kInfinity;
            row.upper = spec_.cageSlope != 0.0 ? spec_.cageMaxRadius : spec_.cageMaxRadius * spec_.cageMaxRadius;
            addRow(row);
        }
    }
    if (spec_.maxSegmentLength || spec_.minSegmentLength)
    {
        for (int i = 0; i < n; ++i)
        {
            Row row;
            row.kind = RowKind::SegmentLength;
            row.count = 2;
            row.state = {i + 1, i, 0};
            row.weight = {1.0, -1.0, 0.0};
            row.lower = spec_.minSegmentLength ? *spec_.minSegmentLength * *spec_.minSegmentLength : -kInfinity;
            row.upper = spec_.maxSegmentLength ? *spec_.maxSegmentLength * *spec_.maxSegmentLength : kInfinity;
            addRow(row);
        }
    }
    if (spec_.maxSecondDifference)
    {
        if (spec_.initialDirection)
        {
            Row row;
            row.kind = RowKind::Turn;
            row.count = 2;
            row.state = {1, 0, 0};
            row.weight = {1.0, -1.0, 0.0};
            row.offset = -spec_.nominalSegmentLength * *spec_.initialDirection;
            row.lower = -kInfinity;
            row.upper = spec_.maxInitialDifference.value_or(*spec_.maxSecondDifference);
            addRow(row);
        }
        for (int i = 1; i < n; ++i)
        {
            Row row;
            row.kind = RowKind::Turn;
            row.count = 3;
            row.state = {i + 1, i, i - 1};
            row.weight = {1.0, -2.0, 1.0};
            row.lower = -kInfinity;
            row.upper = *spec_.maxSecondDifference;
            addRow(row);
        }
    }
    if (spec_.maxClimbTangent)
    {
        for (int i = 0; i < n; ++i)
        {
            Row row;
            row.kind = RowKind::Climb;
            row.count = 2;
            row.state = {i + 1, i, 0};
            row.weight = {1.0, -1.0, 0.0};
            row.lower = 0.0;
            row.upper = kInfinity;
            addRow(row);
        }
    }
    if (spec_.dynamic)
    {
        const DynamicTerms &d = *spec_.dynamic;
        for (int i = 0; i < n; ++i)
        {
            Row water;
            water.kind = RowKind::WaterSpeed;
            water.count = 2;
            water.state = {i + 1, i, 0};
            water.weight = {1.0, -1.0, 0.0};
            water.lower = -kInfinity;
            water.upper = d.maxWaterSpeed * d.maxWaterSpeed;
            addRow(water);
            Row thrust;
            thrust.kind = RowKind::Thrust;
            thrust.count = 3;
            thrust.state = {i - 1, i, i + 1}; // s_{-1} is not a variable (first: unused)
            thrust.first = i == 0;
            thrust.lower = -kInfinity;
            thrust.upper = thrust.first ? std::max(d.maxThrustUse, d.firstThrustUse) : d.maxThrustUse;
            addRow(thrust);
            if (d.model.turnRadius)
            {
                Row fin = thrust;
                fin.kind = RowKind::Fin;
                fin.upper = fin.first ? std::max(d.maxFinUse, d.firstFinUse) : d.maxFinUse;
                addRow(fin);
            }
        }
    }
    if (spec_.perception)
    {
        const PerceptionTerm &p = *spec_.perception;
        Row near;
        near.kind = RowKind::PerceptionNear;
        near.count = 1;
        near.state = {p.state, 0, 0};
        near.weight = {1.0, 0.0, 0.0};
        near.slack = true;
        near.lower = -kInfinity;
        near.upper = p.maxDistance * p.maxDistance;
        addRow(near);
        Row far = near;
        far.kind = RowKind::PerceptionFar;
        far.slack = false;
        far.lower = p.minDistance * p.minDistance;
        far.upper = kInfinity;
        addRow(far);
    }
}

void NmpcProblem::addBlockLower(double *values, int a, int b, const Eigen::Matrix3d &h) const
{
    const int offset = hessianBlock(a, b);
    if (a == b)
    {
        for (std::size_t e = 0; e < kLowerTriangle.size(); ++e)
            values[offset + static_cast<int>(e)] += h(kLowerTriangle[e].first, kLowerTriangle[e].second);
        return;
    }
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            values[offset + 3 * r + c] += h(r, c);
}

int NmpcProblem::hessianBlock(int a, int b) const
{
    return blockOffsets_[static_cast<std::size_t>(a * (bandwidth_ + 1) + (a - b))];
}

void NmpcProblem::buildSparsity()
{
    // Jacobian: three entries per free state of a row, one for the slack.
    const int slackColumn = 3 * numFree_;
    for (std::size_t r = 0; r < rows_.size(); ++r)
    {
        const Row &row = rows_[r];
        for (int m = 0; m < row.count; ++m)
        {
            const int s = row.state[static_cast<std::size_t>(m)];
            if (s < 1 || s >= spec_.intervals)
                continue;
            for (int k = 0; k < 3; ++k)
            {
                jacobianRows_.push_back(static_cast<int>(r));
                jacobianCols_.push_back(3 * (s - 1) + k);
            }
        }
        if (row.slack)
        {
            jacobianRows_.push_back(static_cast<int>(r));
            jacobianCols_.push_back(slackColumn);
        }
    }
    // Hessian: block band of the free states; diagonal blocks keep their lower triangle.
    blockOffsets_.assign(static_cast<std::size_t>(std::max(1, numFree_ * (bandwidth_ + 1))), -1);
    for (int a = 0; a < numFree_; ++a)
    {
        for (int b = std::max(0, a - bandwidth_); b <= a; ++b)
        {
            blockOffsets_[static_cast<std::size_t>(a * (bandwidth_ + 1) + (a - b))] =
                static_cast<int>(hessianRows_.size());
            if (a == b)
            {
                for (const auto &[r, c] : kLowerTriangle)
                {
                    hessianRows_.push_back(3 * a + r);
                    hessianCols_.push_back(3 * b + c);
                }
            }
            else
            {
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c)
                    {
                        hessianRows_.push_back(3 * a + r);
                        hessianCols_.push_back(3 * b + c);
                    }
            }
        }
    }
}

void NmpcProblem::variableBounds(double *lower, double *upper) const
{
    for (int f = 0; f < numFree_; ++f)
    {
        for (int k = 0; k < 3; ++k)
        {
            lower[3 * f + k] = spec_.hasStateBounds ? spec_.stateBounds.min[k] : -kInfinity;
            upper[3 * f + k] = spec_.hasStateBounds ? spec_.stateBounds.max[k] : kInfinity;
        }
    }
    if (hasSlack())
    {
        lower[3 * numFree_] = 0.0;
        upper[3 * numFree_] = kInfinity;
    }
}

void NmpcProblem::constraintBounds(double *lower, double *upper) const
{
    for (std::size_t r = 0; r < rows_.size(); ++r)
    {
        lower[r] = rows_[r].lower;
        upper[r] = rows_[r].upper;
    }
}

std::vector<double> NmpcProblem::variablesFor(const std::vector<Vec3> &states) const
{
    std::vector<double> x(static_cast<std::size_t>(numVariables_), 0.0);
    for (int f = 0; f < numFree_; ++f)
        for (int k = 0; k < 3; ++k)
            x[static_cast<std::size_t>(3 * f + k)] = states[static_cast<std::size_t>(f + 1)][k];
    if (hasSlack())
    {
        const PerceptionTerm &p = *spec_.perception;
        const double d2 = (states[static_cast<std::size_t>(p.state)] - p.point).squaredNorm();
        x[static_cast<std::size_t>(3 * numFree_)] = std::max(0.0, d2 - p.maxDistance * p.maxDistance);
    }
    return x;
}

void NmpcProblem::initialPoint(double *x) const
{
    const std::vector<double> v = variablesFor(spec_.initialGuess);
    std::copy(v.begin(), v.end(), x);
}

std::vector<Vec3> NmpcProblem::states(const double *x) const
{
    std::vector<Vec3> out;
    out.reserve(static_cast<std::size_t>(spec_.intervals + 1));
    for (int i = 0; i <= spec_.intervals; ++i)
        out.push_back(state(x, i));
    return out;
}

double NmpcProblem::disturbanceAt(const Vec3 &s, Vec3 *gradient, Eigen::Matrix3d *hessian) const
{
    const DisturbanceTerm &d = *spec_.disturbance;
    const double r2 = d.radius * d.radius;
    double f = 0.0;
    if (gradient)
        gradient->setZero();
    if (hessian)
        hessian->setZero();
    for (std::size_t c = 0; c < d.centres.size(); ++c)
    {
        const Vec3 v = s - d.centres[c];
        const double q = 1.0 - v.squaredNorm() / r2; // in (0, 1] inside R
        if (q <= 0.0)
            continue;
        const double w = d.weights[c];
        f += w * q * q * q;
        // d/ds q = -2 v / R^2
        if (gradient)
            *gradient += w * 3.0 * q * q * (-2.0 / r2) * v;
        if (hessian)
            *hessian += w * (6.0 * q * (4.0 / (r2 * r2)) * (v * v.transpose()) -
                             3.0 * q * q * (2.0 / r2) * Eigen::Matrix3d::Identity());
    }
    return f;
}

double NmpcProblem::objective(const double *x) const
{
    double f = 0.0;
    Vec3 previous = spec_.start;
    for (int i = 1; i <= spec_.intervals; ++i)
    {
        const Vec3 current = state(x, i);
        f += (current - previous).squaredNorm(); // eq. (3)
        previous = current;
    }
    if (hasSlack())
        f += spec_.perception->weight * x[3 * numFree_];
    if (spec_.disturbance)
        for (int i = 1; i < spec_.intervals; ++i)
            f += disturbanceAt(state(x, i), nullptr, nullptr);
    if (spec_.follow)
        for (int i = 1; i < spec_.intervals; ++i)
            f += spec_.follow->weight * (state(x, i) - spec_.follow->points[static_cast<std::size_t>(i)]).squaredNorm();
    return f;
}

void NmpcProblem::objectiveGradient(const double *x, double *gradient) const
{
    for (int i = 1; i < spec_.intervals; ++i)
    {
        Vec3 g = 2.0 * (2.0 * state(x, i) - state(x, i - 1) - state(x, i + 1));
        if (spec_.disturbance)
        {
            Vec3 dg;
            disturbanceAt(state(x, i), &dg, nullptr);
            g += dg;
        }
        if (spec_.follow)
            g += 2.0 * spec_.follow->weight * (state(x, i) - spec_.follow->points[static_cast<std::size_t>(i)]);
        for (int k = 0; k < 3; ++k)
            gradient[3 * (i - 1) + k] = g[k];
    }
    if (hasSlack())
        gradient[3 * numFree_] = spec_.perception->weight;
}

Vec3 NmpcProblem::samplePoint(const Row &row, const double *x) const
{
    Vec3 p = row.offset;
    for (int m = 0; m < row.count; ++m)
        p += row.weight[static_cast<std::size_t>(m)] * state(x, row.state[static_cast<std::size_t>(m)]);
    return p;
}

double NmpcProblem::phi(const Row &row, const Vec3 &p, Vec3 *gradient, Eigen::Matrix3d *hessian) const
{
    switch (row.kind)
    {
    case RowKind::SphereClearance:
    {
        const Vec3 d = p - spec_.obstacles[static_cast<std::size_t>(row.parameter)].center;
        if (gradient)
            *gradient = 2.0 * d;
        if (hessian)
            *hessian = 2.0 * Eigen::Matrix3d::Identity();
        return d.squaredNorm();
    }
    case RowKind::BoxClearance:
    {
        const NlpObstacle &o = spec_.obstacles[static_cast<std::size_t>(row.parameter)];
        const environment::Box box{o.min, o.max};
        Vec3 g;
        const double sd = environment::signedDistance(box, p, &g);
        if (gradient)
            *gradient = g;
        if (hessian)
        {
            hessian->setZero();
            if (sd > 0.0)
            {
                // Outside: sd = |o| over the axes where p is outside the slab; its Hessian is
                // (P - u u^T) / sd with P the projection onto those axes and u the gradient.
                for (int k = 0; k < 3; ++k)
                    if (g[k] != 0.0)
                        (*hessian)(k, k) = 1.0;
                *hessian = (*hessian - g * g.transpose()) / sd;
            }
        }
        return sd;
    }
    case RowKind::CageWall:
    {
        const double dx = p.x() - spec_.cageCenter->x();
        const double dy = p.y() - spec_.cageCenter->y();
        if (spec_.cageSlope != 0.0)
        {
            // The cone: sqrt(dx^2 + dy^2 + eps^2) - b (z - z0), smooth on the axis too.
            const double b = spec_.cageSlope;
            const double r = std::sqrt(dx * dx + dy * dy + kConeSmoothing * kConeSmoothing);
            if (gradient)
                *gradient = Vec3(dx / r, dy / r, -b);
            if (hessian)
            {
                const double r3 = r * r * r;
                *hessian = Eigen::Matrix3d::Zero();
                (*hessian)(0, 0) = 1.0 / r - dx * dx / r3;
                (*hessian)(1, 1) = 1.0 / r - dy * dy / r3;
                (*hessian)(0, 1) = (*hessian)(1, 0) = -dx * dy / r3;
            }
            return r - b * (p.z() - spec_.cageDepth);
        }
        if (gradient)
            *gradient = Vec3(2.0 * dx, 2.0 * dy, 0.0);
        if (hessian)
            *hessian = Eigen::Vector3d(2.0, 2.0, 0.0).asDiagonal();
        return dx * dx + dy * dy;
    }
    case RowKind::SegmentLength:
    case RowKind::Turn:
    {
        if (gradient)
            *gradient = 2.0 * p;
        if (hessian)
            *hessian = 2.0 * Eigen::Matrix3d::Identity();
        return p.squaredNorm();
    }
    case RowKind::Climb:
    {
        const double t2 = *spec_.maxClimbTangent * *spec_.maxClimbTangent;
        if (gradient)
            *gradient = Vec3(2.0 * t2 * p.x(), 2.0 * t2 * p.y(), -2.0 * p.z());
        if (hessian)
            *hessian = Eigen::Vector3d(2.0 * t2, 2.0 * t2, -2.0).asDiagonal();
        return t2 * (p.x() * p.x() + p.y() * p.y()) - p.z() * p.z();
    }
    case RowKind::WaterSpeed:
    {
        const DynamicTerms &terms = *spec_.dynamic;
        return differentiate<3>([&terms](const auto &d) { return terms.waterSpeedSquared(d); }, p, gradient, hessian);
    }
    case RowKind::Thrust:
    case RowKind::Fin:
        return 0.0; // stacked: thrustPhi
    case RowKind::PerceptionNear:
    case RowKind::PerceptionFar:
    {
        const Vec3 d = p - spec_.perception->point;
        if (gradient)
            *gradient = 2.0 * d;
        if (hessian)
            *hessian = 2.0 * Eigen::Matrix3d::Identity();
        return d.squaredNorm();
    }
    }
    return 0.0;
}

double NmpcProblem::thrustPhi(const Row &row, const double *x, Eigen::Matrix<double, 9, 1> *gradient,
                              Eigen::Matrix<double, 9, 9> *hessian) const
{
    // The row depends on the states only through the two segments d_prev = at - before and
    // d_next = after - at (the first row on d_next alone), so it is differentiated in those
    // (6 or 3 variables instead of 9: nested forward mode costs the square of the count) and
    // mapped back: d/d(before) = -d/d(d_prev), d/d(at) = d/d(d_prev) - d/d(d_next),
    // d/d(after) = d/d(d_next).
    const Vec3 before = state(x, row.state[0]);
    const Vec3 at = state(x, row.state[1]);
    const Vec3 after = state(x, row.state[2]);
    const DynamicTerms &terms = *spec_.dynamic;
    const bool fin = row.kind == RowKind::Fin;
    if (row.first)
    {
        const auto use = [&terms, fin](const auto &dNext)
        {
            using V3 = std::decay_t<decltype(dNext)>;
            return fin ? terms.finUse(true, V3(V3::Zero()), V3(V3::Zero()), V3(dNext))
                       : terms.thrustUse(true, V3(V3::Zero()), V3(V3::Zero()), V3(dNext));
        };
        Eigen::Matrix<double, 3, 1> g3;
        Eigen::Matrix3d h3;
        const double value = differentiate<3>(use, Vec3(after - at), gradient ? &g3 : nullptr, hessian ? &h3 : nullptr);
        if (gradient)
        {
            gradient->setZero();
            gradient->segment<3>(3) = -g3;
            gradient->segment<3>(6) = g3;
        }
        if (hessian)
        {
            hessian->setZero();
            hessian->block<3, 3>(3, 3) = h3;
            hessian->block<3, 3>(3, 6) = -h3;
            hessian->block<3, 3>(6, 3) = -h3;
            hessian->block<3, 3>(6, 6) = h3;
        }
        return value;
    }
    const auto use = [&terms, fin](const auto &d)
    {
        using Scalar = typename std::decay_t<decltype(d)>::Scalar;
        using V3 = Eigen::Matrix<Scalar, 3, 1>;
        const V3 dPrevious(d.template segment<3>(0));
        const V3 dNext(d.template segment<3>(3));
        return fin ? terms.finUse(false, V3(V3::Zero()), dPrevious, V3(dPrevious + dNext))
                   : terms.thrustUse(false, V3(V3::Zero()), dPrevious, V3(dPrevious + dNext));
    };
    Eigen::Matrix<double, 6, 1> d;
    d << at - before, after - at;
    Eigen::Matrix<double, 6, 1> g6;
    Eigen::Matrix<double, 6, 6> h6;
    const double value = differentiate<6>(use, d, gradient ? &g6 : nullptr, hessian ? &h6 : nullptr);
    // T maps the segments' derivatives to the states' (9 x 6).
    Eigen::Matrix<double, 9, 6> t = Eigen::Matrix<double, 9, 6>::Zero();
    t.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
    t.block<3, 3>(3, 0) = Eigen::Matrix3d::Identity();
    t.block<3, 3>(3, 3) = -Eigen::Matrix3d::Identity();
    t.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity();
    if (gradient)
        *gradient = t * g6;
    if (hessian)
        *hessian = t * h6 * t.transpose();
    return value;
}

void NmpcProblem::constraints(const double *x, double *g) const
{
    for (std::size_t r = 0; r < rows_.size(); ++r)
    {
        const Row &row = rows_[r];
        if (row.kind == RowKind::Thrust || row.kind == RowKind::Fin)
        {
            g[r] = thrustPhi(row, x, nullptr, nullptr);
            continue;
        }
        g[r] = phi(row, samplePoint(row, x), nullptr, nullptr);
        if (row.slack)
            g[r] -= x[3 * numFree_];
    }
}

void NmpcProblem::jacobianStructure(int *rows, int *cols) const
{
    std::copy(jacobianRows_.begin(), jacobianRows_.end(), rows);
    std::copy(jacobianCols_.begin(), jacobianCols_.end(), cols);
}

void NmpcProblem::jacobianValues(const double *x, double *values) const
{
    std::size_t k = 0;
    for (const Row &row : rows_)
    {
        if (row.kind == RowKind::Thrust || row.kind == RowKind::Fin)
        {
            Eigen::Matrix<double, 9, 1> stacked;
            thrustPhi(row, x, &stacked, nullptr);
            for (int m = 0; m < row.count; ++m)
            {
                const int s = row.state[static_cast<std::size_t>(m)];
                if (s < 1 || s >= spec_.intervals)
                    continue;
                for (int c = 0; c < 3; ++c)
                    values[k++] = stacked[3 * m + c];
            }
            continue;
        }
        Vec3 gradient;
        phi(row, samplePoint(row, x), &gradient, nullptr);
        for (int m = 0; m < row.count; ++m)
        {
            const int s = row.state[static_cast<std::size_t>(m)];
            if (s < 1 || s >= spec_.intervals)
                continue;
            const double w = row.weight[static_cast<std::size_t>(m)];
            for (int c = 0; c < 3; ++c)
                values[k++] = w * gradient[c];
        }
        if (row.slack)
            values[k++] = -1.0;
    }
}

void NmpcProblem::hessianStructure(int *rows, int *cols) const
{
    std::copy(hessianRows_.begin(), hessianRows_.end(), rows);
    std::copy(hessianCols_.begin(), hessianCols_.end(), cols);
}

void NmpcProblem::hessianValues(const double *x, double objectiveFactor, const double *lambda, double *values) const
{
    std::fill(values, values + hessianRows_.size(), 0.0);

    // Objective: 4 I on the diagonal blocks, -2 I on the first sub-diagonal (eq. 3).
    for (int a = 0; a < numFree_; ++a)
    {
        const int d = hessianBlock(a, a);
        values[d + 0] += 4.0 * objectiveFactor;
        values[d + 2] += 4.0 * objectiveFactor;
        values[d + 5] += 4.0 * objectiveFactor;
        if (spec_.follow)
        {
            const double h = 2.0 * spec_.follow->weight * objectiveFactor;
            values[d + 0] += h;
            values[d + 2] += h;
            values[d + 5] += h;
        }
        if (a > 0)
        {
            const int o = hessianBlock(a, a - 1);
            values[o + 0] -= 2.0 * objectiveFactor;
            values[o + 4] -= 2.0 * objectiveFactor;
            values[o + 8] -= 2.0 * objectiveFactor;
        }
        if (spec_.disturbance && objectiveFactor != 0.0)
        {
            Eigen::Matrix3d h;
            disturbanceAt(state(x, a + 1), nullptr, &h);
            addBlockLower(values, a, a, objectiveFactor * h);
        }
    }
    for (std::size_t r = 0; r < rows_.size(); ++r)
    {
        if (lambda[r] == 0.0)
            continue;
        const Row &row = rows_[r];
        if (row.kind == RowKind::Thrust || row.kind == RowKind::Fin)
        {
            Eigen::Matrix<double, 9, 9> h;
            thrustPhi(row, x, nullptr, &h);
            for (int m = 0; m < row.count; ++m)
            {
                const int sm = row.state[static_cast<std::size_t>(m)];
                if (sm < 1 || sm >= spec_.intervals)
                    continue;
                for (int l = 0; l <= m; ++l) // states ascend in the row: l <= m is sl <= sm
                {
                    const int sl = row.state[static_cast<std::size_t>(l)];
                    if (sl < 1 || sl >= spec_.intervals)
                        continue;
                    addBlockLower(values, sm - 1, sl - 1, lambda[r] * h.block<3, 3>(3 * m, 3 * l));
                }
            }
            continue;
        }
        Eigen::Matrix3d h;
        phi(row, samplePoint(row, x), nullptr, &h);
        for (int m = 0; m < row.count; ++m)
        {
            const int sm = row.state[static_cast<std::size_t>(m)];
            if (sm < 1 || sm >= spec_.intervals)
                continue;
            for (int l = 0; l < row.count; ++l)
            {
                const int sl = row.state[static_cast<std::size_t>(l)];
                if (sl < 1 || sl > sm || sl >= spec_.intervals)
                    continue; // each unordered pair once, from the row (larger) side
                const double scale =
                    lambda[r] * row.weight[static_cast<std::size_t>(m)] * row.weight[static_cast<std::size_t>(l)];
                addBlockLower(values, sm - 1, sl - 1, scale * h);
            }
        }
    }
}

} // namespace auvplan::local

namespace auvplan::local
{
double NmpcProblem::maxViolation(const double *x) const
{
    std::vector<double> g(rows_.size());
    constraints(x, g.data());
    double worst = 0.0;
    for (std::size_t r = 0; r < rows_.size(); ++r)
        worst = std::max({worst, rows_[r].lower - g[r], g[r] - rows_[r].upper});
    std::vector<double> lower(static_cast<std::size_t>(numVariables_));
    std::vector<double> upper(static_cast<std::size_t>(numVariables_));
    variableBounds(lower.data(), upper.data());
    for (std::size_t v = 0; v < lower.size(); ++v)
        worst = std::max({worst, lower[v] - x[v], x[v] - upper[v]});
    return worst;
}
} // namespace auvplan::local

namespace auvplan::local
{
std::string DynamicTerms::validate() const
{
    std::string why = model.validate();
    const auto complain = [&why](const std::string &what) { why += (why.empty() ? "" : "; ") + what; };
    if (!(std::isfinite(groundSpeed) && groundSpeed > 0.0))
        complain("groundSpeed must be > 0");
    if (!current.allFinite() || !initialWaterVelocity.allFinite())
        complain("current and initialWaterVelocity must be finite");
    if (!(std::isfinite(maxWaterSpeed) && maxWaterSpeed > 0.0))
        complain("maxWaterSpeed must be > 0");
    if (!(maxThrustUse > 0.0 && maxThrustUse <= 1.0))
        complain("maxThrustUse must be in (0, 1]");
    if (!std::isfinite(firstThrustUse))
        complain("firstThrustUse must be finite");
    if (!(maxFinUse > 0.0 && maxFinUse <= 1.0) || !std::isfinite(firstFinUse))
        complain("maxFinUse must be in (0, 1] and firstFinUse finite");
    return why;
}
} // namespace auvplan::local
