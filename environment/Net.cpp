#include "environment/Net.h"

#include <Eigen/Geometry>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace auvplan::environment
{
namespace
{
constexpr double kWaterDensity = 1025.0;      ///< kg/m^3, sea water
constexpr double kParallelDrag = 0.04;        ///< Loland's C_D at parallel inflow (the bottom's)
constexpr int kFixedPointPasses = 6;          ///< strip geometry <-> loads iterations
constexpr double kFixedPointTolerance = 1e-4; ///< m, node movement that ends them
constexpr double kFloatFloor = 0.01;          ///< the strip's vertical tension is kept >= this share of its weight
constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kInscribedSlopeStep = 0.05; ///< steps of the cone's slope NetShape::inscribed tries
// The full-scale calibration's reference cage (docs/net.md): aquaculture.md's 157 m circumference
// and 15 m depth, a clean net and 26 kg/m of circumference in water.
constexpr double kFullScaleReferenceRadius = 25.0;
constexpr double kFullScaleReferenceDepth = 15.0;
constexpr double kFullScaleReferenceSolidity = 0.25;
constexpr double kFullScaleReferenceWeightN = 40000.0;
constexpr double kFullScaleReferenceSpeed = 0.13; ///< m/s: Lader et al. 2008 (Varaldsoy) ...
constexpr double kFullScaleReferenceLoss = 0.20;  ///< ... lost about 20 %
constexpr int kCalibrationBracketSteps = 12;      ///< doublings of the step in ln k before giving up
constexpr int kCalibrationIterations = 30;        ///< Illinois steps at most
constexpr double kCalibrationTolerance = 1e-4;    ///< relative error of the loss that ends them
constexpr double kCalibrationMinFactor = 1e-3;    ///< the load factor's bounds
constexpr double kCalibrationMaxFactor = 1e3;
constexpr int kCalibrationNarrowSteps = 24;          ///< bisection steps for the narrowest wall at most
constexpr double kCalibrationNarrowTolerance = 2e-3; ///< ... until S = k U^2 is known within 0.2 %

double wrapAngle(double a)
{
    a = std::fmod(a, kTwoPi);
    return a < 0.0 ? a + kTwoPi : a;
}

/// Radius (and a second value) around a centre as a function of angle: the closed polygon
/// through the given points, which are in order of angle around the centre (the mesh's section).
struct PolarRing
{
    std::vector<double> angle; // in [0, 2 pi), increasing once closed
    std::vector<double> radius;
    std::vector<double> value;

    void add(double a, double r, double v)
    {
        angle.push_back(wrapAngle(a));
        radius.push_back(r);
        value.push_back(v);
    }
    /// Order the points by angle (a strongly deformed section can fold back on itself in strip
    /// order; by angle it is the star-shaped polygon through the same points).
    void close()
    {
        std::vector<std::size_t> order(angle.size());
        for (std::size_t i = 0; i < order.size(); ++i)
            order[i] = i;
        std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return angle[i] < angle[j]; });
        const auto permute = [&](std::vector<double> &v)
        {
            std::vector<double> sorted(v.size());
            for (std::size_t i = 0; i < order.size(); ++i)
                sorted[i] = v[order[i]];
            v.swap(sorted);
        };
        permute(angle);
        permute(radius);
        permute(value);
    }
    /// Interpolate at angle a: {radius, value}.
    std::pair<double, double> at(double a) const
    {
        const std::size_t n = angle.size();
        const double a0 = angle.front();
        const double x = a0 + wrapAngle(a - a0);
        std::size_t hi = static_cast<std::size_t>(std::upper_bound(angle.begin(), angle.end(), x) - angle.begin());
        const std::size_t lo = hi == 0 ? n - 1 : hi - 1;
        double aLo = angle[lo];
        double aHi;
        if (hi >= n)
        {
            hi = 0;
            aHi = angle.front() + kTwoPi;
        }
        else
            aHi = angle[hi];
        if (hi == 0 && lo == n - 1 && x < aLo)
            aLo -= kTwoPi;
        // Where the ray at angle x meets the chord between the two points (the mesh's edge).
        const Eigen::Vector2d A = radius[lo] * Eigen::Vector2d(std::cos(aLo), std::sin(aLo));
        const Eigen::Vector2d B = radius[hi] * Eigen::Vector2d(std::cos(aHi), std::sin(aHi));
        const Eigen::Vector2d d(std::cos(x), std::sin(x));
        const auto cross = [](const Eigen::Vector2d &p, const Eigen::Vector2d &q)
        { return p.x() * q.y() - p.y() * q.x(); };
        const double den = cross(d, B - A);
        double s = std::abs(den) > 1e-12 ? -cross(d, A) / den : 0.0;
        s = std::clamp(s, 0.0, 1.0);
        return {d.dot(A + s * (B - A)), value[lo] + s * (value[hi] - value[lo])};
    }
};
} // namespace

double lolandDrag(double solidity, double theta)
{
    const double s = solidity;
    return kParallelDrag + (-0.04 + 0.33 * s + 6.54 * s * s - 4.88 * s * s * s) * std::cos(theta);
}

double lolandLift(double solidity, double theta)
{
    const double s = solidity;
    return (-0.05 * s + 2.3 * s * s - 1.76 * s * s * s) * std::sin(2.0 * theta);
}

double netFlowReduction(double solidity)
{
    return 1.0 - 0.46 * lolandDrag(solidity, 0.0);
}

std::shared_ptr<const NetShape> NetShape::rigid(const Cage &cage, const NetModelOptions &options)
{
    auto shape = std::shared_ptr<NetShape>(new NetShape());
    shape->cage_ = cage;
    shape->options_ = options;
    shape->rigid_ = true;
    shape->strips_ = options.strips;
    shape->segments_ = options.segments;
    const double ds = cage.depth / options.segments;
    shape->nodes_.reserve(static_cast<std::size_t>(options.strips * (options.segments + 1)));
    for (int j = 0; j < options.strips; ++j)
    {
        const double phi = kTwoPi * j / options.strips;
        for (int k = 0; k <= options.segments; ++k)
            shape->nodes_.emplace_back(cage.center.x() + cage.radius * std::cos(phi),
                                       cage.center.y() + cage.radius * std::sin(phi), k * ds);
    }
    shape->bottomCentre_ = Vec3(cage.center.x(), cage.center.y(), cage.depth);
    shape->buildTables();
    return shape;
}

double netLoadRatio(const Cage &cage, const NetFlow &flow)
{
    if (!cage.net)
        throw std::invalid_argument("netLoadRatio: the cage has no net (world.cage.net)");
    // The undeformed wall's projected area, 2 R x depth, at normal inflow, by depth in 60 slices.
    constexpr int kSlices = 60;
    const double dz = cage.depth / kSlices;
    double sum = 0.0;
    for (int k = 0; k < kSlices; ++k)
    {
        const double f = flow.factor ? flow.factor((k + 0.5) * dz) : 1.0;
        sum += f * f * dz;
    }
    const double q = 0.5 * kWaterDensity * flow.speed * flow.speed;
    return q * lolandDrag(cage.net->solidity, 0.0) * 2.0 * cage.radius * sum / cage.net->sinkerWeightN;
}

double fullScaleLoadRatioScale()
{
    // The reference cage (aquaculture.md: 157 m circumference, 15 m deep; Sn 0.25; 40 kN) in a
    // uniform 0.13 m/s loses kFullScaleReferenceLoss: Q0 = Q_ref / ln(L_inf / (L_inf - L_ref)).
    Cage reference;
    reference.radius = kFullScaleReferenceRadius;
    reference.depth = kFullScaleReferenceDepth;
    reference.net = NetSpec{kFullScaleReferenceSolidity, kFullScaleReferenceWeightN};
    NetFlow flow;
    flow.speed = kFullScaleReferenceSpeed;
    const double q = netLoadRatio(reference, flow);
    return q / std::log(kFullScaleMaxLoss / (kFullScaleMaxLoss - kFullScaleReferenceLoss));
}

double fullScaleVolumeLoss(double loadRatio)
{
    static const double q0 = fullScaleLoadRatioScale();
    return loadRatio > 0.0 ? kFullScaleMaxLoss * (1.0 - std::exp(-loadRatio / q0)) : 0.0;
}

std::shared_ptr<const NetShape> NetShape::solve(const Cage &cage, const NetFlow &flow, const NetModelOptions &options,
                                                const std::shared_ptr<const NetShape> &limited)
{
    if (!cage.net)
        throw std::invalid_argument("NetShape::solve: the cage has no net (world.cage.net)");
    if (!(flow.speed > 0.0) || flow.direction.squaredNorm() == 0.0)
        return rigid(cage, options);
    if (limited && limited->calibrationLimited() && cage.net->calibration == NetCalibration::FullScale &&
        fullScaleVolumeLoss(netLoadRatio(cage, flow)) >= limited->volumeLoss())
        return limited;
    std::shared_ptr<NetShape> shape;
    if (cage.net->calibration == NetCalibration::Mechanical)
        shape = solveStrips(cage, flow, options, 1.0);
    else
    {
        // The load factor k with which the model loses what the full-scale cages do: the root
        // of g(x) = ln(loss(e^x)) - ln(target), x = ln k, by the Illinois method once bracketed
        // (the loss grows with k; about as k^1.3 at small losses, the first step's guess).
        const double target = fullScaleVolumeLoss(netLoadRatio(cage, flow));
        const auto g = [&](double x, std::shared_ptr<NetShape> &out)
        {
            out = solveStrips(cage, flow, options, std::exp(x));
            return std::log(std::max(out->volumeLoss(), 1e-15)) - std::log(target);
        };
        const double tolerance = std::log1p(kCalibrationTolerance);
        std::shared_ptr<NetShape> a, b;
        double xa = 0.0;
        double ga = g(xa, a);
        shape = a;
        if (std::abs(ga) > tolerance)
        {
            const double lo = std::log(kCalibrationMinFactor), hi = std::log(kCalibrationMaxFactor);
            double xb = std::clamp(xa - ga / 1.3, xa - 3.0, xa + 3.0);
            double gb = g(xb, b);
            double step = xb - xa;
            for (int i = 0; i < kCalibrationBracketSteps && ga * gb > 0.0 && xb > lo && xb < hi; ++i)
            {
                step *= 2.0;
                xa = xb;
                ga = gb;
                a = b;
                xb = std::clamp(xb + step, lo, hi);
                gb = g(xb, b);
            }
            shape = std::abs(ga) < std::abs(gb) ? a : b; // out of bounds: the nearer end
            if (ga * gb <= 0.0 && std::abs(gb) > tolerance)
            {
                bool keptA = false; // the Illinois method: an end kept twice has its value halved
                double best = std::min(std::abs(ga), std::abs(gb));
                for (int i = 0; i < kCalibrationIterations; ++i)
                {
                    const double x = (xa * gb - xb * ga) / (gb - ga);
                    std::shared_ptr<NetShape> c;
                    const double gc = g(x, c);
                    if (std::abs(gc) < best) // not converged in the steps allowed: the best one seen
                    {
                        best = std::abs(gc);
                        shape = c;
                    }
                    if (std::abs(gc) <= tolerance)
                        break;
                    if (gc * gb < 0.0)
                    {
                        xa = xb;
                        ga = gb;
                        keptA = false;
                    }
                    else if (keptA)
                        ga *= 0.5;
                    else
                        keptA = true;
                    xb = x;
                    gb = gc;
                }
            }
            else if (std::abs(gb) <= tolerance)
                shape = b;
        }
        // Never narrower than kFullScaleNarrowest of the radius: the model reaches a large loss
        // in a deep, light cage only by swinging the upstream wall past the axis (it has no hoop
        // stiffness), which no cage does. Then the largest k that keeps it. The loads scale with
        // S = k U^2 alone (the direction and the profile fixed), so the search runs in ln S on a
        // lattice of unit cells that does not depend on the speed: the cell whose lower end keeps
        // the limit, then bisection in it. Every speed the limit binds at gets the same S and the
        // same shape, so the shape never jitters with the speed (an envelope of sampled speeds
        // holds the shape at any speed between them).
        if (shape->narrowestShare() < kFullScaleNarrowest)
        {
            const double u2 = flow.speed * flow.speed;
            const double lnU2 = std::log(u2);
            const double lowest = std::log(kCalibrationMinFactor) + lnU2;
            const auto trial = [&](double lnS) { return solveStrips(cage, flow, options, std::exp(lnS) / u2); };
            double hi = std::ceil(std::log(shape->loadFactor()) + lnU2);
            double lo = hi - 1.0;
            std::shared_ptr<NetShape> kept = trial(lo);
            while (kept->narrowestShare() < kFullScaleNarrowest && lo > lowest)
            {
                hi = lo;
                lo = std::max(lowest, lo - 1.0);
                kept = trial(lo);
            }
            for (int i = 0; i < kCalibrationNarrowSteps && hi - lo > kCalibrationNarrowTolerance; ++i)
            {
                const double mid = 0.5 * (lo + hi);
                auto candidate = trial(mid);
                if (candidate->narrowestShare() >= kFullScaleNarrowest)
                {
                    lo = mid;
                    kept = candidate;
                }
                else
                    hi = mid;
            }
            shape = kept;
            shape->calibrationLimited_ = true;
        }
    }
    shape->buildTables();
    return shape;
}

std::shared_ptr<NetShape> NetShape::solveStrips(const Cage &cage, const NetFlow &flow, const NetModelOptions &options,
                                                double loadFactor)
{
    const NetSpec &net = *cage.net;
    auto shape = std::shared_ptr<NetShape>(new NetShape());
    shape->cage_ = cage;
    shape->options_ = options;
    shape->rigid_ = false;
    shape->loadFactor_ = loadFactor;
    const int K = options.strips;
    const int M = options.segments;
    shape->strips_ = K;
    shape->segments_ = M;
    const Eigen::Vector2d d = flow.direction.normalized();
    const Vec3 u(d.x(), d.y(), 0.0);
    const double R = cage.radius;
    const double H = cage.depth;
    const double ds = H / M;
    const double width = kTwoPi * R / K;
    const double weight = net.sinkerWeightN / K;
    const double r = netFlowReduction(net.solidity);
    const auto speedAt = [&](double depth, bool shielded)
    {
        const double f = flow.factor ? flow.factor(std::max(0.0, depth)) : 1.0;
        return flow.speed * f * (shielded ? r : 1.0);
    };
    // Force per metre of strip on a segment along t (lower to upper end) at depth z.
    const auto load = [&](const Vec3 &t, const Vec3 &tangent, double depth, bool shielded)
    {
        Vec3 n = t.cross(tangent);
        const double nn = n.norm();
        if (nn < 1e-12)
            return Vec3(Vec3::Zero());
        n /= nn;
        if (n.dot(u) < 0.0)
            n = -n; // the normal facing downstream
        const double cosTheta = std::clamp(n.dot(u), 0.0, 1.0);
        const double theta = std::acos(cosTheta);
        const double U = speedAt(depth, shielded);
        const double q = loadFactor * 0.5 * kWaterDensity * U * U * width;
        Vec3 f = q * lolandDrag(net.solidity, theta) * u;
        Vec3 across = n - cosTheta * u;
        const double an = across.norm();
        if (an > 1e-12)
            f += q * lolandLift(net.solidity, theta) * (across / an);
        return f;
    };

    shape->nodes_.assign(static_cast<std::size_t>(K * (M + 1)), Vec3::Zero());
    std::vector<Vec3> strip(static_cast<std::size_t>(M + 1));
    std::vector<Vec3> direction(static_cast<std::size_t>(M));
    for (int j = 0; j < K; ++j)
    {
        const double phi = kTwoPi * j / K;
        const Vec3 outward(std::cos(phi), std::sin(phi), 0.0);
        const Vec3 tangent(-std::sin(phi), std::cos(phi), 0.0);
        const bool shielded = outward.dot(u) > 0.0; // behind the upstream panels
        const Vec3 top(cage.center.x() + R * outward.x(), cage.center.y() + R * outward.y(), 0.0);
        for (int k = 0; k <= M; ++k)
            strip[static_cast<std::size_t>(k)] = top + Vec3(0.0, 0.0, k * ds);
        for (int pass = 0; pass < kFixedPointPasses; ++pass)
        {
            // Tension (the upper part on the lower part) from the ring upwards.
            const double ringDepth = strip[static_cast<std::size_t>(M)].z();
            const double bottomDrag = loadFactor * 0.5 * kWaterDensity * std::pow(speedAt(ringDepth, true), 2) *
                                      kParallelDrag * (M_PI * R * R / K);
            Vec3 tension = -(Vec3(0.0, 0.0, weight) + bottomDrag * u);
            for (int k = M - 1; k >= 0; --k)
            {
                const double depth =
                    0.5 * (strip[static_cast<std::size_t>(k)].z() + strip[static_cast<std::size_t>(k + 1)].z());
                const auto clampUp = [&](Vec3 t)
                {
                    t.z() = std::min(t.z(), -kFloatFloor * weight);
                    return t;
                };
                const Vec3 lower = clampUp(tension);
                const Vec3 predicted = clampUp(lower - load(lower.normalized(), tangent, depth, shielded) * ds);
                const Vec3 mid = (lower + predicted).normalized();
                tension = clampUp(lower - load(mid, tangent, depth, shielded) * ds);
                direction[static_cast<std::size_t>(k)] = (lower + tension).normalized();
            }
            double moved = 0.0;
            Vec3 p = top;
            for (int k = 0; k < M; ++k)
            {
                p -= ds * direction[static_cast<std::size_t>(k)];
                moved = std::max(moved, (p - strip[static_cast<std::size_t>(k + 1)]).norm());
                strip[static_cast<std::size_t>(k + 1)] = p;
            }
            if (moved < kFixedPointTolerance)
                break;
        }
        std::copy(strip.begin(), strip.end(),
                  shape->nodes_.begin() + static_cast<std::ptrdiff_t>(j) * static_cast<std::ptrdiff_t>(M + 1));
    }
    Vec3 centre = Vec3::Zero();
    for (int j = 0; j < K; ++j)
        centre += shape->wallNode(j, M);
    shape->bottomCentre_ = centre / K;
    shape->computeVolume();
    return shape;
}

std::shared_ptr<const NetShape> NetShape::envelope(const std::vector<std::shared_ptr<const NetShape>> &shapes)
{
    if (shapes.empty())
        throw std::invalid_argument("NetShape::envelope: no shapes");
    auto shape = std::shared_ptr<NetShape>(new NetShape(*shapes.front()));
    shape->nodes_.clear();
    shape->strips_ = 0;
    shape->segments_ = 0;
    shape->volume_ = 0.0;
    shape->loadFactor_ = 0.0;
    shape->calibrationLimited_ = false;
    for (const auto &other : shapes)
    {
        if (other->wall_.size() != shape->wall_.size() || other->bottom_.size() != shape->bottom_.size())
            throw std::invalid_argument("NetShape::envelope: shapes of different tables");
        shape->rigid_ = shape->rigid_ && other->rigid_;
        shape->loadFactor_ = std::max(shape->loadFactor_, other->loadFactor_);
        shape->calibrationLimited_ = shape->calibrationLimited_ || other->calibrationLimited_;
        shape->maxRadius_ = std::max(shape->maxRadius_, other->maxRadius_);
        for (std::size_t i = 0; i < shape->wall_.size(); ++i)
            shape->wall_[i] = std::min(shape->wall_[i], other->wall_[i]);
        for (std::size_t i = 0; i < shape->bottom_.size(); ++i)
            shape->bottom_[i] = std::min(shape->bottom_[i], other->bottom_[i]);
    }
    return shape;
}

void NetShape::buildTables()
{
    const double R = cage_.radius;
    const double H = cage_.depth;
    const double dz = options_.tableDepthStep;
    angles_ = options_.tableAngles;
    rows_ = static_cast<int>(std::ceil(H / dz - 1e-9)) + 1;
    columns_ = static_cast<int>(std::ceil(2.0 * R / options_.tableRadialStep)) + 1;
    directions_.resize(static_cast<std::size_t>(angles_));
    for (int i = 0; i < angles_; ++i)
        directions_[static_cast<std::size_t>(i)] =
            Eigen::Vector2d(std::cos(kTwoPi * i / angles_), std::sin(kTwoPi * i / angles_));
    wall_.assign(static_cast<std::size_t>(rows_ * angles_), R);
    bottom_.assign(static_cast<std::size_t>(angles_ * columns_), H);
    const double volumeRigid = 0.5 * strips_ * R * R * std::sin(kTwoPi / strips_) * H;
    volume_ = volumeRigid;
    maxRadius_ = R;
    if (rigid_)
        return;
    const Eigen::Vector2d O = cage_.center;
    // Wall: each row's strip points in polar around the axis, then resampled.
    std::vector<Eigen::Vector2d> section(static_cast<std::size_t>(strips_));
    for (int k = 0; k < rows_; ++k)
    {
        const double z = std::min(k * dz, H);
        PolarRing ring;
        for (int j = 0; j < strips_; ++j)
        {
            // The strip's depth increases along it: find the segment through z.
            Vec3 p = wallNode(j, segments_);
            for (int s = 0; s < segments_; ++s)
            {
                const Vec3 &a = wallNode(j, s);
                const Vec3 &b = wallNode(j, s + 1);
                if (b.z() >= z)
                {
                    const double span = b.z() - a.z();
                    const double f = span > 1e-12 ? std::clamp((z - a.z()) / span, 0.0, 1.0) : 1.0;
                    p = a + f * (b - a);
                    break;
                }
            }
            const double dx = p.x() - O.x();
            const double dy = p.y() - O.y();
            ring.add(std::atan2(dy, dx), std::hypot(dx, dy), 0.0);
            section[static_cast<std::size_t>(j)] = Eigen::Vector2d(dx, dy);
            maxRadius_ = std::max(maxRadius_, std::hypot(dx, dy));
        }
        ring.close();
        // Each ray's first crossing of the section (the polygon through the strips in their
        // order): where a strongly deformed section folds back, the innermost fold, so that
        // the table never reaches past net. Rays that cross nothing (a degenerate section) take
        // the section sorted by angle.
        for (int i = 0; i < angles_; ++i)
        {
            const Eigen::Vector2d &d = directions_[static_cast<std::size_t>(i)];
            double first = std::numeric_limits<double>::infinity();
            for (int j = 0; j < strips_; ++j)
            {
                const Eigen::Vector2d &A = section[static_cast<std::size_t>(j)];
                const Eigen::Vector2d &B = section[static_cast<std::size_t>((j + 1) % strips_)];
                const Eigen::Vector2d e = B - A;
                const double den = d.x() * e.y() - d.y() * e.x();
                if (std::abs(den) < 1e-12)
                    continue;
                const double t = (A.x() * e.y() - A.y() * e.x()) / den; // along the ray
                const double u = (A.x() * d.y() - A.y() * d.x()) / den; // along the edge
                if (t > 0.0 && u >= -1e-12 && u <= 1.0 + 1e-12)
                    first = std::min(first, t);
            }
            wall_[static_cast<std::size_t>(k * angles_ + i)] =
                std::isfinite(first) ? first : ring.at(kTwoPi * i / angles_).first;
        }
    }
    // Bottom: the fan from the centre to the ring, in polar around the centre.
    PolarRing ring;
    const Eigen::Vector2d C(bottomCentre_.x(), bottomCentre_.y());
    for (int j = 0; j < strips_; ++j)
    {
        const Vec3 &p = wallNode(j, segments_);
        ring.add(std::atan2(p.y() - C.y(), p.x() - C.x()), std::hypot(p.x() - C.x(), p.y() - C.y()), p.z());
    }
    ring.close();
    for (int i = 0; i < angles_; ++i)
    {
        const double theta = kTwoPi * i / angles_;
        for (int m = 0; m < columns_; ++m)
        {
            const double rho = m * options_.tableRadialStep;
            const Eigen::Vector2d q = O + rho * Eigen::Vector2d(std::cos(theta), std::sin(theta));
            const Eigen::Vector2d v = q - C;
            const double rb = v.norm();
            const auto [ringRadius, ringDepth] = ring.at(std::atan2(v.y(), v.x()));
            const double s = ringRadius > 1e-9 ? rb / ringRadius : 1.0;
            bottom_[static_cast<std::size_t>(i * columns_ + m)] =
                s <= 1.0 ? bottomCentre_.z() + s * (ringDepth - bottomCentre_.z()) : ringDepth;
        }
    }
    computeVolume();
}

template <class F> void NetShape::forEachTriangle(F &&f) const
{
    // Strip by strip: its cells to the next strip, two triangles each, then its sector of the
    // bottom's fan. Node indices as in nodes_; nodes_.size() is the bottom's centre.
    const auto node = [&](int j, int k) { return static_cast<std::size_t>(j) * (segments_ + 1) + k; };
    const std::size_t centre = nodes_.size();
    for (int j = 0; j < strips_; ++j)
    {
        const int jn = (j + 1) % strips_;
        for (int k = 0; k < segments_; ++k)
        {
            f(node(j, k), node(jn, k), node(jn, k + 1));
            f(node(j, k), node(jn, k + 1), node(j, k + 1));
        }
        f(node(j, segments_), node(jn, segments_), centre);
    }
}

void NetShape::computeVolume()
{
    // Volume of the closed mesh (collar disk at z = 0, wall quads, bottom fan): the sum of
    // the tetrahedra from the collar centre, which lies in the collar's plane.
    const Vec3 o(cage_.center.x(), cage_.center.y(), 0.0);
    const auto vertex = [&](std::size_t i) -> const Vec3 & { return i < nodes_.size() ? nodes_[i] : bottomCentre_; };
    double signedVolume = 0.0;
    forEachTriangle([&](std::size_t a, std::size_t b, std::size_t c)
                    { signedVolume += (vertex(a) - o).cross(vertex(b) - o).dot(vertex(c) - o) / 6.0; });
    volume_ = std::abs(signedVolume);
}

double NetShape::narrowestShare() const
{
    double smallest = std::numeric_limits<double>::infinity();
    for (int j = 0; j < strips_; ++j)
    {
        const double phi = kTwoPi * j / strips_;
        const Eigen::Vector2d outward(std::cos(phi), std::sin(phi));
        for (int k = 0; k <= segments_; ++k)
        {
            const Vec3 &p = wallNode(j, k);
            smallest = std::min(smallest, (Eigen::Vector2d(p.x(), p.y()) - cage_.center).dot(outward));
        }
    }
    return strips_ > 0 ? smallest / cage_.radius : 1.0;
}

double NetShape::volumeLoss() const
{
    const double R = cage_.radius;
    const double rigidVolume = 0.5 * strips_ * R * R * std::sin(kTwoPi / std::max(strips_, 3)) * cage_.depth;
    return rigidVolume > 0.0 ? 1.0 - volume_ / rigidVolume : 0.0;
}

double NetShape::tableVolume(int angles, double step) const
{
    double volume = 0.0;
    for (int i = 0; i < angles; ++i)
    {
        const double theta = kTwoPi * (i + 0.5) / angles;
        for (double rho = 0.5 * step; rho < maxRadius(); rho += step)
        {
            const double x = cage_.center.x() + rho * std::cos(theta);
            const double y = cage_.center.y() + rho * std::sin(theta);
            const double bottom = bottomDepth(x, y);
            // The column's depth range inside the wall, in steps of step.
            double inside = 0.0;
            for (double z = 0.5 * step; z < bottom; z += step)
                inside += wallRadius(theta, z) > rho ? step : 0.0;
            volume += inside * rho * step * (kTwoPi / angles);
        }
    }
    return volume;
}

NetShape::TableSample NetShape::wallSample(double theta, double depth) const
{
    const double fi = wrapAngle(theta) / kTwoPi * angles_;
    const int i0 = std::min(static_cast<int>(fi), angles_ - 1);
    const int i1 = (i0 + 1) % angles_;
    const double a = fi - i0;
    const double dz = options_.tableDepthStep;
    const double fk = std::clamp(depth, 0.0, cage_.depth) / dz;
    const int k0 = std::min(static_cast<int>(fk), rows_ - 2);
    const double b = std::min(fk - k0, 1.0);
    const auto w = [&](int k, int i) { return wall_[static_cast<std::size_t>(k * angles_ + i)]; };
    const double w00 = w(k0, i0), w01 = w(k0, i1), w10 = w(k0 + 1, i0), w11 = w(k0 + 1, i1);
    return {(1 - b) * ((1 - a) * w00 + a * w01) + b * ((1 - a) * w10 + a * w11),
            ((1 - b) * (w01 - w00) + b * (w11 - w10)) / (kTwoPi / angles_),
            ((1 - a) * (w10 - w00) + a * (w11 - w01)) / dz};
}

NetShape::TableSample NetShape::bottomSample(double theta, double rho) const
{
    const double fi = wrapAngle(theta) / kTwoPi * angles_;
    const int i0 = std::min(static_cast<int>(fi), angles_ - 1);
    const int i1 = (i0 + 1) % angles_;
    const double a = fi - i0;
    const double step = options_.tableRadialStep;
    const double fm = rho / step;
    const int m0 = std::min(static_cast<int>(fm), columns_ - 2);
    const double b = std::min(fm - m0, 1.0);
    const auto d = [&](int i, int m) { return bottom_[static_cast<std::size_t>(i * columns_ + m)]; };
    const double d00 = d(i0, m0), d01 = d(i0, m0 + 1), d10 = d(i1, m0), d11 = d(i1, m0 + 1);
    return {(1 - a) * ((1 - b) * d00 + b * d01) + a * ((1 - b) * d10 + b * d11),
            ((1 - a) * (d01 - d00) + a * (d11 - d10)) / step,
            ((1 - b) * (d10 - d00) + b * (d11 - d01)) / (kTwoPi / angles_)};
}

double NetShape::wallRadius(double theta, double depth) const
{
    return wallSample(theta, depth).value;
}

double NetShape::wallMargin(const Vec3 &p, double vehicleRadius) const
{
    const double dx = p.x() - cage_.center.x();
    const double dy = p.y() - cage_.center.y();
    const double rho = std::hypot(dx, dy);
    if (rigid_)
        return cage_.radius - rho - vehicleRadius - cage_.netClearance;
    const TableSample w = wallSample(std::atan2(dy, dx), p.z()); // R, dR/dtheta, dR/dz
    const double slope = std::sqrt(1.0 + std::pow(w.first / std::max(w.value, 1e-6), 2) + w.second * w.second);
    return (w.value - rho) / slope - vehicleRadius - cage_.netClearance;
}

double NetShape::bottomDepth(double x, double y) const
{
    if (rigid_)
        return cage_.depth;
    const double dx = x - cage_.center.x();
    const double dy = y - cage_.center.y();
    return bottomSample(std::atan2(dy, dx), std::hypot(dx, dy)).value;
}

double NetShape::bottomMargin(const Vec3 &p, double vehicleRadius) const
{
    if (rigid_)
        return cage_.depth - p.z() - vehicleRadius - cage_.netClearance;
    const double dx = p.x() - cage_.center.x();
    const double dy = p.y() - cage_.center.y();
    const double rho = std::hypot(dx, dy);
    const TableSample d = bottomSample(std::atan2(dy, dx), rho); // D, dD/drho, dD/dtheta
    const double slope =
        std::sqrt(1.0 + d.first * d.first + std::pow(d.second / std::max(rho, options_.tableRadialStep), 2));
    return (d.value - p.z()) / slope - vehicleRadius - cage_.netClearance;
}

LocalCage NetShape::inscribed(const Vec3 &centre, double radius, double maxSlope, double keep) const
{
    const Eigen::Vector2d O = cage_.center;
    if (rigid_)
        return {O, cage_.radius, cage_.depth, 0.0, centre.z()};
    const double dz = options_.tableDepthStep;
    const double dTheta = kTwoPi / angles_;
    const double spacing = std::max(maxRadius_ * dTheta, dz);
    const bool everywhere = !std::isfinite(radius);
    const double reach = radius + spacing;
    const Eigen::Vector2d c2(centre.x(), centre.y());
    const double rhoC = (c2 - O).norm();
    const Eigen::Vector2d n = rhoC > 1e-9 ? Eigen::Vector2d((c2 - O) / rhoC) : Eigen::Vector2d(1.0, 0.0);
    const double R = cage_.radius;
    const double shifts[] = {0.0, 0.25 * rhoC, 0.5 * rhoC, -0.5 * R, -R};
    int kLo = 0, kHi = rows_ - 1;
    if (!everywhere)
    {
        kLo = std::clamp(static_cast<int>(std::floor((centre.z() - reach) / dz)), 0, rows_ - 1);
        kHi = std::clamp(static_cast<int>(std::ceil((centre.z() + reach) / dz)), 0, rows_ - 1);
    }
    LocalCage best{O, 0.0, cage_.depth, 0.0, centre.z()};
    double bestScore = -std::numeric_limits<double>::infinity();
    // Slopes tried: 0 first (so that without a lean the cylinder is chosen exactly as before).
    std::vector<double> slopes{0.0};
    const int leans = std::isfinite(maxSlope) && maxSlope > 0.0 && !everywhere
                          ? static_cast<int>(std::floor(maxSlope / kInscribedSlopeStep + 1e-9))
                          : 0;
    for (int s = 1; s <= leans; ++s)
    {
        slopes.push_back(s * kInscribedSlopeStep);
        slopes.push_back(-s * kInscribedSlopeStep);
    }
    std::vector<Eigen::Vector2d> points; // (distance to the axis, depth - centre depth) of the net points in the ball
    for (const double shift : shifts)
    {
        const Eigen::Vector2d axis = O + shift * n;
        points.clear();
        for (int k = kLo; k <= kHi; ++k)
        {
            const double z = std::min(k * dz, cage_.depth);
            for (int i = 0; i < angles_; ++i)
            {
                const double w = wall_[static_cast<std::size_t>(k * angles_ + i)];
                const Eigen::Vector2d x = O + w * directions_[static_cast<std::size_t>(i)];
                if (!everywhere && ((x - c2).squaredNorm() + (z - centre.z()) * (z - centre.z()) > reach * reach))
                    continue;
                points.emplace_back((x - axis).norm(), z - centre.z());
            }
        }
        for (const double b : slopes)
        {
            double nearest = std::numeric_limits<double>::infinity();
            for (const Eigen::Vector2d &q : points)
                nearest = std::min(nearest, q.x() - b * q.y());
            if (!std::isfinite(nearest))
                nearest = (c2 - axis).norm() + reach; // no net point in the ball
            // Between table points the surface is at most the chord's sagitta closer.
            const double r = nearest - spacing * spacing / (8.0 * std::max(nearest, 1.0)) - 0.01;
            // The room at the centre once the NLP keeps `keep` across the cone (at b = 0 the
            // cylinder's score, term for term).
            const double score = r - (c2 - axis).norm() - keep * (std::sqrt(1.0 + b * b) - 1.0);
            if (score > bestScore)
            {
                bestScore = score;
                best.center = axis;
                best.radius = r;
                best.slope = b;
            }
        }
    }
    double shallowest = std::numeric_limits<double>::infinity();
    const double step = options_.tableRadialStep;
    for (int i = 0; i < angles_; ++i)
    {
        const Eigen::Vector2d &dir = directions_[static_cast<std::size_t>(i)];
        int mLo = 0, mHi = columns_ - 1;
        if (!everywhere)
        {
            mLo = std::clamp(static_cast<int>(std::floor((rhoC - reach) / step)) - 1, 0, columns_ - 1);
            mHi = std::clamp(static_cast<int>(std::ceil((rhoC + reach) / step)) + 1, 0, columns_ - 1);
        }
        for (int m = mLo; m <= mHi; ++m)
        {
            const Eigen::Vector2d x = O + (m * step) * dir;
            if (!everywhere && (x - c2).norm() > reach + step)
                continue;
            shallowest = std::min(shallowest, bottom_[static_cast<std::size_t>(i * columns_ + m)]);
        }
    }
    best.bottom = std::isfinite(shallowest) ? shallowest - 0.01 : cage_.depth;
    return best;
}

/// The surface surfaceDistance() measures in FCL's BVH: the strip mesh's triangles
/// (NetShape::forEachTriangle), or an envelope's tables' cells.
struct NetMeshIndex
{
    std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> model;
    std::unique_ptr<fcl::CollisionObjectd> object;
    /// An envelope's: the triangles from this one on are the bottom's (-1: the strip mesh's
    /// order tells, each strip's last triangle being the bottom's).
    int firstBottomTriangle{-1};
};

namespace
{
/// The radius of the sphere FCL measures from (a point has no FCL shape of its own).
constexpr double kSurfaceQueryRadius = 1e-9;
} // namespace

std::shared_ptr<const NetMeshIndex> NetShape::buildMeshIndex() const
{
    auto index = std::make_shared<NetMeshIndex>();
    std::vector<Vec3> vertices;
    std::vector<fcl::Triangle> triangles;
    if (strips_ > 0)
    {
        vertices.assign(nodes_.begin(), nodes_.end());
        vertices.push_back(bottomCentre_);
        triangles.reserve(static_cast<std::size_t>(strips_) * (2 * segments_ + 1));
        forEachTriangle([&](std::size_t a, std::size_t b, std::size_t c) { triangles.emplace_back(a, b, c); });
    }
    else
    {
        // An envelope keeps its tables only: the wall's radius at every azimuth and row, the
        // bottom's depth at every azimuth and radius out to past the widest wall. Two triangles
        // per table cell (their bilinear surface's chords).
        const auto quad = [&](std::size_t a, std::size_t b, std::size_t c, std::size_t d)
        {
            triangles.emplace_back(a, b, d);
            triangles.emplace_back(a, d, c);
        };
        const auto at = [&](int i, double rho, double z)
        {
            const Eigen::Vector2d q = cage_.center + rho * directions_[static_cast<std::size_t>(i)];
            return Vec3(q.x(), q.y(), z);
        };
        const double dz = options_.tableDepthStep;
        for (int k = 0; k < rows_; ++k)
            for (int i = 0; i < angles_; ++i)
                vertices.push_back(
                    at(i, wall_[static_cast<std::size_t>(k * angles_ + i)], std::min(k * dz, cage_.depth)));
        const auto wall = [&](int k, int i) { return static_cast<std::size_t>(k * angles_ + i % angles_); };
        for (int k = 0; k + 1 < rows_; ++k)
            for (int i = 0; i < angles_; ++i)
                quad(wall(k, i), wall(k, i + 1), wall(k + 1, i), wall(k + 1, i + 1));
        index->firstBottomTriangle = static_cast<int>(triangles.size());
        const double step = options_.tableRadialStep;
        const int last = std::min(columns_ - 1, static_cast<int>(std::ceil((maxRadius_ + 1.0) / step)));
        const std::size_t centre = vertices.size();
        vertices.push_back(at(0, 0.0, bottom_[0])); // every azimuth's column 0
        for (int i = 0; i < angles_; ++i)
            for (int m = 1; m <= last; ++m)
                vertices.push_back(at(i, m * step, bottom_[static_cast<std::size_t>(i * columns_ + m)]));
        const auto bottom = [&](int i, int m)
        { return m == 0 ? centre : centre + 1 + static_cast<std::size_t>((i % angles_) * last + (m - 1)); };
        for (int i = 0; i < angles_; ++i)
        {
            triangles.emplace_back(bottom(i, 0), bottom(i, 1), bottom(i + 1, 1));
            for (int m = 1; m < last; ++m)
                quad(bottom(i, m), bottom(i + 1, m), bottom(i, m + 1), bottom(i + 1, m + 1));
        }
    }
    index->model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    index->model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
    index->model->addSubModel(vertices, triangles);
    index->model->endModel();
    index->model->computeLocalAABB();
    index->object = std::make_unique<fcl::CollisionObjectd>(index->model, fcl::Transform3d::Identity());
    return index;
}

std::optional<NetShape::SurfaceDistance> NetShape::surfaceDistance(const Vec3 &p) const
{
    if (rigid_ || wall_.empty())
        return std::nullopt;
    std::call_once(meshIndex_.once, [this] { meshIndex_.index = buildMeshIndex(); });
    const NetMeshIndex &index = *meshIndex_.index;
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = p;
    fcl::CollisionObjectd query(std::make_shared<fcl::Sphered>(kSurfaceQueryRadius), tf);
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    // The mesh goes first: FCL names its triangle in b1.
    fcl::distance(index.object.get(), &query, request, result);
    const bool bottom = index.firstBottomTriangle >= 0
                            ? result.b1 >= index.firstBottomTriangle
                            : result.b1 >= 0 && result.b1 % (2 * segments_ + 1) == 2 * segments_;
    return SurfaceDistance{std::max(0.0, result.min_distance) + kSurfaceQueryRadius, bottom};
}

Vec3 NetShape::bottomNode(int j, double u) const
{
    return bottomCentre_ + u * (wallNode(j, segments_) - bottomCentre_);
}

std::tuple<int, int, double> NetShape::stripsAround(double theta) const
{
    double a = theta / kTwoPi;
    a -= std::floor(a);
    const double fj = a * strips_;
    const int j0 = std::min(static_cast<int>(std::floor(fj)), strips_ - 1);
    return {j0, (j0 + 1) % strips_, fj - j0};
}

NetShape::WallPoint NetShape::wallPoint(double theta, double s) const
{
    const double depth = cage_.depth;
    s = std::clamp(s, 0.0, depth);
    if (rigid_)
    {
        const Eigen::Vector2d radial(std::cos(theta), std::sin(theta));
        WallPoint out;
        out.position =
            Vec3(cage_.center.x() + cage_.radius * radial.x(), cage_.center.y() + cage_.radius * radial.y(), s);
        out.inward = Vec3(-radial.x(), -radial.y(), 0.0);
        return out;
    }
    if (nodes_.empty())
    {
        // An envelope keeps no strips, only its tables: the wall at azimuth theta and depth s, the
        // normal from the table's gradient (the surface rho = R(theta, z)).
        const TableSample w = wallSample(theta, s);
        const Eigen::Vector2d radial(std::cos(theta), std::sin(theta));
        const Eigen::Vector2d tangent(-radial.y(), radial.x());
        WallPoint out;
        out.position = Vec3(cage_.center.x() + w.value * radial.x(), cage_.center.y() + w.value * radial.y(), s);
        const Eigen::Vector2d horizontal = radial - (w.first / std::max(w.value, 1e-6)) * tangent;
        const Vec3 outward(horizontal.x(), horizontal.y(), -w.second);
        out.inward = -outward.normalized();
        return out;
    }
    const auto [j0, j1, u] = stripsAround(theta);
    const double ds = depth / segments_;
    const double fk = s / ds;
    const int k0 = std::clamp(static_cast<int>(std::floor(fk)), 0, segments_ - 1);
    const double w = fk - k0;
    const Vec3 &p00 = wallNode(j0, k0);
    const Vec3 &p01 = wallNode(j0, k0 + 1);
    const Vec3 &p10 = wallNode(j1, k0);
    const Vec3 &p11 = wallNode(j1, k0 + 1);
    WallPoint out;
    out.position = (1 - u) * ((1 - w) * p00 + w * p01) + u * ((1 - w) * p10 + w * p11);
    const Vec3 alongAzimuth = (1 - w) * (p10 - p00) + w * (p11 - p01); // increasing theta
    const Vec3 alongStrip = (1 - u) * (p01 - p00) + u * (p11 - p10);   // increasing depth
    Vec3 normal = alongStrip.cross(alongAzimuth);                      // z down, theta anticlockwise: points inwards
    const double length = normal.norm();
    if (length < 1e-12)
    {
        const Eigen::Vector2d radial(std::cos(theta), std::sin(theta));
        out.inward = Vec3(-radial.x(), -radial.y(), 0.0);
        return out;
    }
    out.inward = normal / length;
    return out;
}

NetShape::WallPoint NetShape::bottomPoint(double theta, double rho) const
{
    rho = std::clamp(rho, 0.0, cage_.radius);
    const Eigen::Vector2d radial(std::cos(theta), std::sin(theta));
    WallPoint out;
    if (rigid_)
    {
        out.position = Vec3(cage_.center.x() + rho * radial.x(), cage_.center.y() + rho * radial.y(), cage_.depth);
        out.inward = Vec3(0.0, 0.0, -1.0);
        return out;
    }
    if (nodes_.empty())
    {
        const TableSample d = bottomSample(theta, rho); // D, dD/drho, dD/dtheta
        out.position = Vec3(cage_.center.x() + rho * radial.x(), cage_.center.y() + rho * radial.y(), d.value);
        const Eigen::Vector2d tangent(-radial.y(), radial.x());
        const Eigen::Vector2d gradient = d.first * radial + (d.second / std::max(rho, 1e-6)) * tangent;
        out.inward = Vec3(gradient.x(), gradient.y(), -1.0).normalized(); // up, against grad (z - D)
        return out;
    }
    const auto [j0, j1, w] = stripsAround(theta);
    const double u = rho / cage_.radius;
    out.position = (1 - w) * bottomNode(j0, u) + w * bottomNode(j1, u);
    const double du = 1e-3;
    const Vec3 alongRadius = (1 - w) * (bottomNode(j0, std::min(1.0, u + du)) - bottomNode(j0, std::max(0.0, u - du))) +
                             w * (bottomNode(j1, std::min(1.0, u + du)) - bottomNode(j1, std::max(0.0, u - du)));
    const Vec3 alongAzimuth = bottomNode(j1, std::max(u, 0.05)) - bottomNode(j0, std::max(u, 0.05));
    Vec3 normal = alongAzimuth.cross(alongRadius); // radius out, azimuth anticlockwise, z down: points up
    if (normal.z() > 0.0)
        normal = -normal;
    out.inward = normal.norm() > 1e-12 ? Vec3(normal.normalized()) : Vec3(0.0, 0.0, -1.0);
    return out;
}

double NetShape::maxNodeDistance(const NetShape &other) const
{
    double worst = 0.0;
    const std::size_t n = std::min(nodes_.size(), other.nodes_.size());
    for (std::size_t i = 0; i < n; ++i)
        worst = std::max(worst, (nodes_[i] - other.nodes_[i]).norm());
    return worst;
}

} // namespace auvplan::environment
