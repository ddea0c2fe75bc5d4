// The NLP on its own: derivatives against finite differences and Ipopt's derivative checker,
// sparsity, bounds.
#include "local/NmpcProblem.h"

#include "dynamics/VehicleParameters.h"
#include "local/IpoptSolver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

namespace auvplan::local
{
namespace
{
/// A problem that has every kind of row: spheres, a box (outside, on an edge region), the
/// cage, segment lengths, the turn limit with a heading, the climb limit, active perception.
NmpcProblemSpec everyRowKind()
{
    NmpcProblemSpec spec;
    spec.start = Vec3(0, 0, 2);
    spec.end = Vec3(8, 1, 3);
    spec.intervals = 8;
    std::mt19937 rng(4);
    std::normal_distribution<double> noise(0.0, 0.3);
    for (int i = 0; i <= spec.intervals; ++i)
    {
        const double t = static_cast<double>(i) / spec.intervals;
        spec.initialGuess.push_back(spec.start + t * (spec.end - spec.start) +
                                    Vec3(noise(rng), noise(rng), noise(rng)));
    }
    NlpObstacle sphere;
    sphere.center = Vec3(3, 0.2, 2.3);
    sphere.keepOut = 1.2;
    NlpObstacle box;
    box.shape = NlpObstacle::Shape::Box;
    box.min = Vec3(5, 1.5, 0);
    box.max = Vec3(6, 3, 2);
    box.keepOut = 0.6;
    spec.obstacles = {sphere, box};
    for (int i = 0; i < spec.intervals; ++i)
        for (const double a : {0.0, 0.25, 0.5, 0.75})
            if (i > 0 || a > 0)
            {
                spec.clearanceTerms.push_back({0, i, a});
                spec.clearanceTerms.push_back({1, i, a});
            }
    spec.hasStateBounds = true;
    spec.stateBounds = {Vec3(-10, -10, 0), Vec3(20, 20, 10)};
    spec.cageCenter = Eigen::Vector2d(1, 1);
    spec.cageMaxRadius = 15.0;
    spec.maxSegmentLength = 1.8;
    spec.maxSecondDifference = 0.5;
    spec.initialDirection = Vec3(1, 0, 0);
    spec.nominalSegmentLength = 1.0;
    spec.maxClimbTangent = std::tan(0.6);
    PerceptionTerm p;
    p.point = Vec3(4, 2.5, 3);
    p.state = 4;
    p.minDistance = 0.6;
    p.maxDistance = 2.1;
    spec.perception = p;
    return spec;
}

/// everyRowKind() with the dynamic formulation's rows for @p vehicle in a current across the path
/// and the vehicle moving (the first thrust row with a velocity of its own).
NmpcProblemSpec withDynamics(const dynamics::VehicleParameters &vehicle)
{
    NmpcProblemSpec spec = everyRowKind();
    spec.minSegmentLength = 0.3;
    DynamicTerms d;
    d.model = dynamics::translationalModel(vehicle);
    if (!d.model.fullyActuated)
        d.model.turnRadius = 4.25; // the fin rows too
    d.groundSpeed = 0.4;
    d.current = Vec3(0.1, -0.25, 0.02);
    d.initialWaterVelocity = Vec3(0.3, 0.2, -0.05);
    d.maxWaterSpeed = 0.8;
    d.maxThrustUse = 0.7;
    d.firstThrustUse = 0.9;
    spec.dynamic = d;
    return spec;
}

std::vector<double> randomPoint(const NmpcProblem &problem, std::mt19937 &rng)
{
    std::vector<double> x(static_cast<std::size_t>(problem.numVariables()));
    problem.initialPoint(x.data());
    std::normal_distribution<double> noise(0.0, 0.2);
    for (double &v : x)
        v += noise(rng);
    if (problem.hasSlack())
        x.back() = std::abs(x.back()) + 0.1;
    return x;
}
} // namespace

TEST(NmpcProblem, SpecValidation)
{
    NmpcProblemSpec spec = everyRowKind();
    EXPECT_EQ(spec.validate(), "");
    spec.initialGuess.pop_back();
    EXPECT_NE(spec.validate().find("initialGuess must hold"), std::string::npos);
    spec = everyRowKind();
    spec.clearanceTerms.push_back({7, 0, 0.5});
    EXPECT_NE(spec.validate().find("clearance term is out of range"), std::string::npos);
    spec = everyRowKind();
    spec.perception->state = 0;
    EXPECT_NE(spec.validate().find("perception.state"), std::string::npos);
}

TEST(NmpcProblem, SizesAndSparsity)
{
    const NmpcProblem problem(everyRowKind());
    EXPECT_EQ(problem.numVariables(), 3 * 7 + 1);
    // Hessian: lower triangle only, no duplicates, inside the matrix.
    std::vector<int> rows(static_cast<std::size_t>(problem.numHessianNonzeros()));
    std::vector<int> cols(rows.size());
    problem.hessianStructure(rows.data(), cols.data());
    std::map<std::pair<int, int>, int> seen;
    for (std::size_t k = 0; k < rows.size(); ++k)
    {
        EXPECT_GE(rows[k], cols[k]);
        EXPECT_LT(rows[k], problem.numVariables());
        EXPECT_EQ((seen[std::make_pair(rows[k], cols[k])]++), 0) << rows[k] << "," << cols[k];
    }
    // Jacobian: no duplicates within a row.
    std::vector<int> jr(static_cast<std::size_t>(problem.numJacobianNonzeros()));
    std::vector<int> jc(jr.size());
    problem.jacobianStructure(jr.data(), jc.data());
    std::map<std::pair<int, int>, int> jseen;
    for (std::size_t k = 0; k < jr.size(); ++k)
    {
        EXPECT_LT(jr[k], problem.numConstraints());
        EXPECT_LT(jc[k], problem.numVariables());
        EXPECT_EQ((jseen[std::make_pair(jr[k], jc[k])]++), 0);
    }
}

TEST(NmpcProblem, ObjectiveIsSumOfSquaredSegmentLengths)
{
    NmpcProblemSpec spec;
    spec.start = Vec3(0, 0, 0);
    spec.end = Vec3(4, 0, 0);
    spec.intervals = 4;
    spec.initialGuess = {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(2, 0, 0), Vec3(3, 0, 1), Vec3(4, 0, 0)};
    const NmpcProblem problem(spec);
    std::vector<double> x(static_cast<std::size_t>(problem.numVariables()));
    problem.initialPoint(x.data());
    // eq. (3): 2 + 2 + 2 + 2
    EXPECT_DOUBLE_EQ(problem.objective(x.data()), 8.0);
    EXPECT_EQ(problem.numConstraints(), 0);
}

void expectDerivativesMatchFiniteDifferences(const NmpcProblem &problem)
{
    const int n = problem.numVariables();
    const int m = problem.numConstraints();
    std::mt19937 rng(12);
    for (int trial = 0; trial < 5; ++trial)
    {
        const std::vector<double> x = randomPoint(problem, rng);
        const double h = 1e-6;
        // Gradient.
        std::vector<double> gradient(static_cast<std::size_t>(n));
        problem.objectiveGradient(x.data(), gradient.data());
        for (int v = 0; v < n; ++v)
        {
            std::vector<double> plus = x, minus = x;
            plus[static_cast<std::size_t>(v)] += h;
            minus[static_cast<std::size_t>(v)] -= h;
            const double fd = (problem.objective(plus.data()) - problem.objective(minus.data())) / (2 * h);
            EXPECT_NEAR(gradient[static_cast<std::size_t>(v)], fd, 1e-5 * (1 + std::abs(fd)));
        }
        // Jacobian, as a dense matrix.
        std::vector<int> jr(static_cast<std::size_t>(problem.numJacobianNonzeros()));
        std::vector<int> jc(jr.size());
        std::vector<double> jv(jr.size());
        problem.jacobianStructure(jr.data(), jc.data());
        problem.jacobianValues(x.data(), jv.data());
        Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n);
        for (std::size_t k = 0; k < jr.size(); ++k)
            J(jr[k], jc[k]) += jv[k];
        for (int v = 0; v < n; ++v)
        {
            std::vector<double> plus = x, minus = x;
            plus[static_cast<std::size_t>(v)] += h;
            minus[static_cast<std::size_t>(v)] -= h;
            std::vector<double> gp(static_cast<std::size_t>(m)), gm(static_cast<std::size_t>(m));
            problem.constraints(plus.data(), gp.data());
            problem.constraints(minus.data(), gm.data());
            for (int r = 0; r < m; ++r)
            {
                const double fd = (gp[static_cast<std::size_t>(r)] - gm[static_cast<std::size_t>(r)]) / (2 * h);
                EXPECT_NEAR(J(r, v), fd, 1e-5 * (1 + std::abs(fd))) << "row " << r << " var " << v;
            }
        }
        // Hessian of the Lagrangian with random multipliers, against differences of the
        // Lagrangian gradient.
        std::vector<double> lambda(static_cast<std::size_t>(m));
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (double &l : lambda)
            l = u(rng);
        const double sigma = 0.7;
        const auto lagrangianGradient = [&](const std::vector<double> &at)
        {
            std::vector<double> g(static_cast<std::size_t>(n));
            problem.objectiveGradient(at.data(), g.data());
            std::vector<double> values(jr.size());
            problem.jacobianValues(at.data(), values.data());
            Eigen::VectorXd out = sigma * Eigen::Map<Eigen::VectorXd>(g.data(), n);
            for (std::size_t k = 0; k < jr.size(); ++k)
                out[jc[k]] += lambda[static_cast<std::size_t>(jr[k])] * values[k];
            return out;
        };
        std::vector<int> hr(static_cast<std::size_t>(problem.numHessianNonzeros()));
        std::vector<int> hc(hr.size());
        std::vector<double> hv(hr.size());
        problem.hessianStructure(hr.data(), hc.data());
        problem.hessianValues(x.data(), sigma, lambda.data(), hv.data());
        Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
        for (std::size_t k = 0; k < hr.size(); ++k)
        {
            H(hr[k], hc[k]) += hv[k];
            if (hr[k] != hc[k])
                H(hc[k], hr[k]) += hv[k];
        }
        for (int v = 0; v < n; ++v)
        {
            std::vector<double> plus = x, minus = x;
            plus[static_cast<std::size_t>(v)] += h;
            minus[static_cast<std::size_t>(v)] -= h;
            const Eigen::VectorXd fd = (lagrangianGradient(plus) - lagrangianGradient(minus)) / (2 * h);
            for (int w = 0; w < n; ++w)
                EXPECT_NEAR(H(w, v), fd[w], 2e-4 * (1 + std::abs(fd[w]))) << "(" << w << "," << v << ")";
        }
    }
}

TEST(NmpcProblem, DerivativesMatchFiniteDifferences)
{
    expectDerivativesMatchFiniteDifferences(NmpcProblem(everyRowKind()));
}

// The dynamic formulation's rows (water speed, thrust through the reduced model, the fins'
// turn of a finned vehicle; automatic differentiation) for a fully actuated vehicle and a
// finned one.
TEST(NmpcProblem, DynamicDerivativesMatchFiniteDifferences)
{
    for (const auto &vehicle : {dynamics::blueRov2Heavy(), dynamics::remus100()})
    {
        SCOPED_TRACE(vehicle.name);
        const NmpcProblem problem(withDynamics(vehicle));
        int water = 0, thrust = 0, fin = 0;
        for (int r = 0; r < problem.numConstraints(); ++r)
        {
            water += problem.rowKind(r) == NmpcProblem::RowKind::WaterSpeed;
            thrust += problem.rowKind(r) == NmpcProblem::RowKind::Thrust;
            fin += problem.rowKind(r) == NmpcProblem::RowKind::Fin;
        }
        EXPECT_EQ(water, problem.intervals()); // one per segment
        EXPECT_EQ(thrust, problem.intervals());
        EXPECT_EQ(fin, vehicle.fullyActuated() ? 0 : problem.intervals());
        expectDerivativesMatchFiniteDifferences(problem);
        IpoptSolver solver;
        EXPECT_EQ(solver.derivativeCheckErrors(problem), 0);
    }
}

// The fin row of a finned vehicle is its turn through the water over the tightest one,
// squared: a plan on a circle of radius rho through still water at constant speed needs
// (R / rho)^2 of it at every corner; the same circle flown over ground in a current is a
// different turn through the water; a straight plan needs none, whatever the current.
TEST(NmpcDynamics, TheFinRowIsTheTurnThroughTheWater)
{
    DynamicTerms d;
    d.model = dynamics::translationalModel(dynamics::remus100());
    d.model.turnRadius = 4.25;
    d.groundSpeed = 1.2;
    const auto circle = [](double rho, int k) // chords of 0.1 rad
    { return Vec3(rho * std::sin(0.1 * k), rho * (1.0 - std::cos(0.1 * k)), 5.0); };
    for (const double rho : {4.25, 8.5, 20.0})
    {
        const double use = d.finUse(false, circle(rho, 3), circle(rho, 4), circle(rho, 5));
        // A chord polygon's corner is the circle's turn to within the chord's sagitta.
        EXPECT_NEAR(use, std::pow(4.25 / rho, 2), 0.02 * std::pow(4.25 / rho, 2)) << rho;
    }
    const Vec3 a(0, 0, 5), b(1, 0.2, 5), c(2, 0.4, 5);
    d.current = Vec3(0.3, -0.4, 0.0);
    EXPECT_NEAR(d.finUse(false, a, b, c), 0.0, 1e-9);
    // A circle of 8.5 m over ground with a 0.4 m/s current across: tighter through the water
    // at the corner where the current helps (the vehicle is slower through the water there)...
    d.current = Vec3(0.4, 0.0, 0.0);
    const double helped = d.finUse(false, circle(8.5, -1), circle(8.5, 0), circle(8.5, 1)); // heading +x
    d.current = Vec3(-0.4, 0.0, 0.0);
    const double opposed = d.finUse(false, circle(8.5, -1), circle(8.5, 0), circle(8.5, 1));
    EXPECT_GT(helped, std::pow(4.25 / 8.5, 2) * 1.5);
    EXPECT_LT(opposed, std::pow(4.25 / 8.5, 2));
    // ...and the first corner turns from the vehicle's own water velocity.
    d.current = Vec3::Zero();
    d.initialWaterVelocity = Vec3(0.0, 1.2, 0.0); // heading +y, the plan sets off along +x
    EXPECT_GT(d.finUse(true, a, a, Vec3(1.0, 0.0, 5.0)), 1.0);
}

/// everyRowKind() with a fish disturbance term whose cells sit by the initial guess.
NmpcProblemSpec withDisturbance()
{
    NmpcProblemSpec spec = everyRowKind();
    DisturbanceTerm d;
    d.radius = 2.5;
    for (std::size_t i = 1; i + 1 < spec.initialGuess.size(); i += 2)
    {
        d.centres.push_back(spec.initialGuess[i] + Vec3(0.4, -0.7, 0.3));
        d.weights.push_back(3.0 + static_cast<double>(i));
    }
    spec.disturbance = d;
    return spec;
}

TEST(NmpcProblem, DisturbanceDerivativesMatchFiniteDifferences)
{
    const NmpcProblemSpec spec = withDisturbance();
    ASSERT_EQ(spec.validate(), "");
    const NmpcProblem with(spec);
    const NmpcProblem without(everyRowKind());
    std::vector<double> x(static_cast<std::size_t>(with.numVariables()));
    with.initialPoint(x.data());
    EXPECT_GT(with.objective(x.data()), without.objective(x.data())); // fish nearby cost something
    expectDerivativesMatchFiniteDifferences(with);
    IpoptSolver solver;
    EXPECT_EQ(solver.derivativeCheckErrors(with), 0);
    NmpcProblemSpec bad = spec;
    bad.disturbance->weights.pop_back();
    EXPECT_NE(bad.validate().find("one weight per centre"), std::string::npos);
}

TEST(NmpcProblem, TheLeaningWallsConeRowHasExactDerivatives)
{
    NmpcProblemSpec spec = everyRowKind();
    spec.cageSlope = 0.3;
    spec.cageDepth = 2.0;
    spec.cageMaxRadius = 14.0;
    ASSERT_EQ(spec.validate(), "");
    const NmpcProblem problem(spec);
    expectDerivativesMatchFiniteDifferences(problem);
    IpoptSolver solver;
    EXPECT_EQ(solver.derivativeCheckErrors(problem), 0);
    // The row is the cone: at depth z the radius allowed is Rc + 0.3 (z - 2).
    std::vector<double> x(static_cast<std::size_t>(problem.numVariables()));
    problem.initialPoint(x.data());
    const auto states = problem.states(x.data());
    std::vector<double> g(static_cast<std::size_t>(problem.numConstraints()));
    problem.constraints(x.data(), g.data());
    int cone = 0; // the cage rows are those of states 1 .. n - 1, in order
    for (int r = 0; r < problem.numConstraints(); ++r)
        if (problem.rowKind(r) == NmpcProblem::RowKind::CageWall)
        {
            const Vec3 &s = states[static_cast<std::size_t>(cone + 1)];
            EXPECT_NEAR(g[static_cast<std::size_t>(r)], std::hypot(s.x() - 1.0, s.y() - 1.0) - 0.3 * (s.z() - 2.0),
                        1e-5);
            ++cone;
        }
    EXPECT_EQ(cone, problem.intervals() - 1);
}

TEST(NmpcProblem, FollowDerivativesMatchFiniteDifferences)
{
    NmpcProblemSpec spec = withDisturbance();
    FollowTerm f;
    f.weight = 7.0;
    for (std::size_t i = 0; i < spec.initialGuess.size(); ++i)
        f.points.push_back(spec.initialGuess[i] + Vec3(0.3, 0.2 * static_cast<double>(i % 3), -0.4));
    spec.follow = f;
    ASSERT_EQ(spec.validate(), "");
    const NmpcProblem with(spec);
    const NmpcProblem without(withDisturbance());
    std::vector<double> x(static_cast<std::size_t>(with.numVariables()));
    with.initialPoint(x.data());
    EXPECT_GT(with.objective(x.data()), without.objective(x.data())); // off the reference costs
    expectDerivativesMatchFiniteDifferences(with);
    IpoptSolver solver;
    EXPECT_EQ(solver.derivativeCheckErrors(with), 0);
    NmpcProblemSpec bad = spec;
    bad.follow->points.pop_back();
    EXPECT_NE(bad.validate().find("follow needs"), std::string::npos);
}

TEST(NmpcProblem, IpoptDerivativeCheckerFindsNoErrors)
{
    IpoptSolver solver;
    EXPECT_EQ(solver.derivativeCheckErrors(NmpcProblem(everyRowKind())), 0);
    EXPECT_EQ(solver.derivativeCheckErrors(NmpcProblem(withDynamics(dynamics::blueRov2Heavy()))), 0);
    EXPECT_EQ(solver.derivativeCheckErrors(NmpcProblem(withDynamics(dynamics::remus100()))), 0);
}

TEST(NmpcProblem, ViolationAndVariableRoundTrip)
{
    const NmpcProblemSpec spec = everyRowKind();
    const NmpcProblem problem(spec);
    const std::vector<double> x = problem.variablesFor(spec.initialGuess);
    const std::vector<Vec3> states = problem.states(x.data());
    ASSERT_EQ(states.size(), spec.initialGuess.size());
    EXPECT_EQ(states.front(), spec.start);
    EXPECT_EQ(states.back(), spec.end);
    for (std::size_t i = 1; i + 1 < states.size(); ++i)
        EXPECT_EQ(states[i], spec.initialGuess[i]);
    // The noisy guess passes through the sphere: it violates something.
    EXPECT_GT(problem.maxViolation(x.data()), 0.0);
}

} // namespace auvplan::local
