// The vehicle models against their published figures and the physics they must keep.
#include "dynamics/Actuators.h"
#include "dynamics/RigidBodyDynamics.h"
#include "dynamics/TrackingController.h"
#include "dynamics/TranslationalModel.h"
#include "dynamics/VehicleParameters.h"

#include <gtest/gtest.h>

#include <cmath>

namespace auvplan::dynamics
{
namespace
{
/// Integrates @p model from @p s for @p seconds under a constant force at 0.01 s.
RigidBodyState fly(const RigidBodyDynamics &model, RigidBodyState s, const Vector6 &tau, double seconds,
                   const Eigen::Vector3d &current = Eigen::Vector3d::Zero())
{
    const int steps = static_cast<int>(std::lround(seconds / 0.01));
    for (int k = 0; k < steps; ++k)
        s = model.step(s, tau, current, 0.01);
    return s;
}

/// The restoring force of a vehicle at rest and level, to hold it there with.
Vector6 hover(const RigidBodyDynamics &model)
{
    return model.dampingAndRestoring(Vector6::Zero(), Vector6::Zero());
}

/// Closed form of m u' = F - b u - a u^2 from rest (a Riccati equation): the step response.
double surgeStepResponse(double m, double a, double b, double force, double t)
{
    const double d = std::sqrt(b * b + 4.0 * a * force);
    const double u1 = (-b + d) / (2.0 * a), u2 = (-b - d) / (2.0 * a);
    const double q = u1 / -u2 * std::exp(-a * (u1 - u2) * t / m);
    return (u1 + q * u2) / (1.0 + q);
}

/// Flies @p path with LOS guidance and the controller in @p current; returns the largest
/// distance to the path after @p settleS seconds and the final position.
struct Flight
{
    double worstAfterSettling{0.0};
    Eigen::Vector3d end{Eigen::Vector3d::Zero()};
    RigidBodyState state;
    double meanSurgeThrust{0.0}; ///< N, after settling
};
Flight flyPath(const VehicleParameters &p, const std::vector<Eigen::Vector3d> &path, double speed,
               const Eigen::Vector3d &current, double seconds, double settleS, const Eigen::Vector3d &estimate,
               double lookahead = 1.5)
{
    const RigidBodyDynamics model(p);
    const Actuators actuators(p);
    const TrackingController controller(model, ControlGains{});
    LineOfSightGuidance guidance;
    guidance.lookahead = lookahead;
    guidance.follow(path, speed);
    RigidBodyState s;
    s.eta.head<3>() = path.front();
    s.eta(5) = std::atan2(path[1].y() - path[0].y(), path[1].x() - path[0].x());
    if (!p.fullyActuated())
        s.nu(0) = speed;
    Flight f;
    int settled = 0;
    for (int k = 0; k < static_cast<int>(seconds / 0.01); ++k)
    {
        const GuidanceCommand c = guidance.command(s.eta.head<3>(), s.eta(5));
        Vector6 relative = s.nu;
        relative.head<3>() -= bodyToNed(s.eta(3), s.eta(4), s.eta(5)).transpose() * current;
        const Actuation a = actuators.deliver(controller.force(c, s, estimate), relative);
        s = model.step(s, a.force, current, 0.01);
        if (k * 0.01 > settleS)
        {
            f.worstAfterSettling = std::max(f.worstAfterSettling, guidance.distanceToPath(s.eta.head<3>()));
            f.meanSurgeThrust += a.force(0);
            ++settled;
        }
    }
    f.end = s.eta.head<3>();
    f.state = s;
    if (settled > 0)
        f.meanSurgeThrust /= settled;
    return f;
}

TEST(VehicleParameters, PublishedModelsValidate)
{
    for (const std::string &name : knownVehicleModels())
    {
        VehicleParameters p;
        ASSERT_TRUE(vehicleByName(name, p)) << name;
        EXPECT_EQ(p.validate(), "") << name;
        EXPECT_EQ(p.name, name);
    }
    VehicleParameters p;
    EXPECT_FALSE(vehicleByName("nautilus", p));
}

TEST(VehicleParameters, RefusesParametersThatMakeNoVehicle)
{
    VehicleParameters p = blueRov2Heavy();
    p.mass = -1.0;
    EXPECT_NE(p.validate().find("mass"), std::string::npos);
    p = blueRov2Heavy();
    p.addedMass(0, 0) = -30.0; // M_RB + M_A no longer positive definite
    EXPECT_NE(p.validate().find("positive definite"), std::string::npos);
    p = blueRov2Heavy();
    p.thrusters.allocation.row(5).setZero(); // no yaw
    EXPECT_NE(p.validate().find("yaw"), std::string::npos);
    p = remus100();
    p.propeller.nRudder = 0.0;
    EXPECT_NE(p.validate().find("rudder"), std::string::npos);
}

// von Benzon et al. 2022, Table A1: 13.5 kg, X_udot 6.36 kg, X_u 13.7 N s/m, X_u|u| 141 N s^2/m^2.
// Under a step of surge force the model must follow the closed-form response of exactly these
// numbers (mass with added mass, linear and quadratic damping) and settle at their steady speed.
TEST(BlueRov2Heavy, SurgeStepResponseFollowsThePublishedMassAndDamping)
{
    const RigidBodyDynamics model(blueRov2Heavy());
    Vector6 tau = hover(model);
    tau(0) += 40.0;
    RigidBodyState s;
    for (const double t : {1.0, 2.0, 5.0, 20.0})
    {
        const RigidBodyState after = fly(model, s, tau, t);
        EXPECT_NEAR(after.nu(0), surgeStepResponse(13.5 + 6.36, 141.0, 13.7, 40.0, t), 1e-3) << "t = " << t;
        EXPECT_NEAR(after.nu(1), 0.0, 1e-9);
        EXPECT_NEAR(after.eta(5), 0.0, 1e-9);
    }
    // Steady: 13.7 u + 141 u^2 = 40 N gives 0.487 m/s.
    EXPECT_NEAR(fly(model, s, tau, 30.0).nu(0), 0.4870, 1e-3);
}

// Heave against Z_w 33 N s/m and Z_w|w| 190 N s^2/m^2, with Z_wdot 18.68 kg.
TEST(BlueRov2Heavy, HeaveStepResponseFollowsThePublishedMassAndDamping)
{
    const RigidBodyDynamics model(blueRov2Heavy());
    Vector6 tau = hover(model);
    tau(2) += 30.0;
    for (const double t : {1.0, 3.0, 10.0})
        EXPECT_NEAR(fly(model, {}, tau, t).nu(2), surgeStepResponse(13.5 + 18.68, 190.0, 33.0, 30.0, t), 1e-3)
            << "t = " << t;
}

// The thrusters of the paper's model (thrust curve eq. 18: 30.4 N at full input, four horizontal
// thrusters at 45 degrees) give 86 N of surge and so 0.73 m/s through the water. (Blue Robotics
// gives 1 m/s for the standard BlueROV2: the paper's thrust curve is below the T200 data sheet's
// 50 N; docs/vehicle-models.md.)
TEST(BlueRov2Heavy, TopSpeedFollowsFromThePublishedThrustAndDamping)
{
    const VehicleParameters p = blueRov2Heavy();
    EXPECT_NEAR(Actuators(p).maxSurgeForce(), 4.0 * 30.4 * std::sqrt(0.5), 1e-6);
    EXPECT_NEAR(maxSurgeSpeed(p), 0.734, 0.002);
    // Asked for 2 m/s, the controlled vehicle (holding its attitude) saturates close to it.
    const Flight f =
        flyPath(p, {{0, 0, 5}, {200, 0, 5}}, 2.0, Eigen::Vector3d::Zero(), 60.0, 30.0, Eigen::Vector3d::Zero());
    EXPECT_NEAR(f.state.nu(0), 0.734, 0.03);
    EXPECT_LT(f.state.nu(0), 0.734 + 1e-3);
}

TEST(BlueRov2Heavy, SaturationKeepsTheDirectionAndTheLimits)
{
    const VehicleParameters p = blueRov2Heavy();
    const Actuators actuators(p);
    Vector6 demand;
    demand << 300.0, -200.0, 10.0, 1.0, -0.5, 20.0;
    const Actuation a = actuators.deliver(demand, Vector6::Zero());
    EXPECT_TRUE(a.saturated);
    // Heave, roll and pitch are kept; surge, sway and yaw are scaled down together, not bent.
    EXPECT_NEAR(a.force(2), 10.0, 1e-9);
    EXPECT_NEAR(a.force(3), 1.0, 1e-9);
    EXPECT_NEAR(a.force(4), -0.5, 1e-9);
    const Eigen::Vector3d asked(300.0, -200.0, 20.0), given(a.force(0), a.force(1), a.force(5));
    EXPECT_NEAR(given.normalized().dot(asked.normalized()), 1.0, 1e-9);
    EXPECT_LT(given.norm(), asked.norm());
    // Beyond what even heave alone can give, everything is scaled, keeping the direction.
    Vector6 heave = Vector6::Zero();
    heave << 10.0, 0.0, 500.0, 0.0, 0.0, 0.0;
    const Actuation h = actuators.deliver(heave, Vector6::Zero());
    EXPECT_NEAR(h.force.normalized().dot(heave.normalized()), 1.0, 1e-9);
    Vector6 pureHeave = Vector6::Zero();
    pureHeave(2) = -500.0;
    EXPECT_NEAR(actuators.deliver(pureHeave, Vector6::Zero()).force(2), -4.0 * 30.4, 1e-6); // four at their limit
    // A demand inside the limits is delivered exactly.
    Vector6 small;
    small << 10.0, 5.0, -3.0, 0.0, 0.0, 0.5;
    const Actuation b = actuators.deliver(small, Vector6::Zero());
    EXPECT_FALSE(b.saturated);
    EXPECT_TRUE(b.force.isApprox(small, 1e-9));
    EXPECT_GT(b.powerW, 0.0);
    EXPECT_GT(a.powerW, b.powerW);
    // Momentum theory: the same thrust costs more when the vehicle advances along it (the useful
    // power T V); with the water against it, the static figure (the theory does not hold there).
    Vector6 surge = Vector6::Zero();
    surge(0) = 28.0;
    Vector6 ahead = Vector6::Zero(), back = Vector6::Zero();
    ahead(0) = 0.4;
    back(0) = -0.4;
    const double still = actuators.deliver(surge, Vector6::Zero()).powerW;
    EXPECT_GT(actuators.deliver(surge, ahead).powerW, still);
    EXPECT_DOUBLE_EQ(actuators.deliver(surge, back).powerW, still);
}

// The centre of buoyancy 0.01 m above the centre of gravity rights the vehicle: small roll
// oscillations have the period 2 pi sqrt((I_x + K_pdot) / (z_b B)), here 3.67 s.
TEST(BlueRov2Heavy, RollRestoringHasThePeriodOfItsMetacentricHeight)
{
    VehicleParameters p = blueRov2Heavy();
    p.quadraticDamping.setZero();
    p.quadraticDamping(0, 0) = 1.0;
    p.linearDamping.setZero();
    p.linearDamping.head<3>().setOnes();
    p.displacedVolume = p.mass / p.waterDensity; // neutral: no heave to confuse the roll
    const RigidBodyDynamics model(p);
    RigidBodyState s;
    s.eta(3) = 2.0 * M_PI / 180.0;
    double previous = s.eta(3), firstCrossing = -1.0, t = 0.0;
    int crossings = 0;
    double lastCrossing = 0.0;
    while (t < 20.0)
    {
        s = model.step(s, Vector6::Zero(), Eigen::Vector3d::Zero(), 0.001);
        t += 0.001;
        if (previous > 0.0 && s.eta(3) <= 0.0) // downward zero crossings, one per period
        {
            if (firstCrossing < 0.0)
                firstCrossing = t;
            lastCrossing = t;
            ++crossings;
        }
        previous = s.eta(3);
    }
    ASSERT_GE(crossings, 3);
    const double period = (lastCrossing - firstCrossing) / (crossings - 1);
    const double expected = 2.0 * M_PI * std::sqrt((0.26 + 0.189) / (0.01 * p.buoyancy()));
    EXPECT_NEAR(period, expected, 0.01 * expected);
}

// Without damping, thrust and restoring, the Coriolis and centripetal forces do no work: the
// kinetic energy 1/2 nu^T M nu stays (Fossen 2021: C(nu) skew-symmetric), for both vehicles,
// added-mass cross terms (the REMUS) included.
TEST(RigidBodyDynamics, CoriolisForcesDoNoWork)
{
    for (VehicleParameters p : {blueRov2Heavy(), remus100()})
    {
        p.linearDamping.setZero();
        p.quadraticDamping.setZero();
        p.quadraticDamping(0, 0) = p.quadraticDamping(1, 1) = p.quadraticDamping(2, 2) = 1e-12;
        p.surgeLift.setZero();
        p.centreOfGravity.setZero();
        p.centreOfBuoyancy.setZero();
        p.displacedVolume = p.mass / p.waterDensity;
        const RigidBodyDynamics model(p);
        RigidBodyState s;
        s.nu << 0.5, -0.2, 0.1, 0.3, -0.1, 0.4;
        const double before = 0.5 * s.nu.dot(model.mass() * s.nu);
        s = fly(model, s, Vector6::Zero(), 10.0);
        const double after = 0.5 * s.nu.dot(model.mass() * s.nu);
        EXPECT_NEAR(after, before, 1e-6 * before) << p.name;
        EXPECT_GT((s.nu - Vector6(Vector6::Zero())).norm(), 0.1) << p.name; // it still moves (and turns)
    }
}

// A current acts through the relative velocity (Fossen 2021: nu_r = nu - nu_c): an unpowered,
// neutral vehicle is carried until it moves with the water, whatever its heading.
TEST(RigidBodyDynamics, AnUnpoweredVehicleIsCarriedByTheCurrent)
{
    VehicleParameters p = blueRov2Heavy();
    p.displacedVolume = p.mass / p.waterDensity;
    p.centreOfBuoyancy.setZero();
    const RigidBodyDynamics model(p);
    const Eigen::Vector3d current(0.3, -0.1, 0.0);
    RigidBodyState s;
    s.eta(5) = 0.7;
    s = fly(model, s, Vector6::Zero(), 300.0, current);
    const Eigen::Vector3d ground = bodyToNed(s.eta(3), s.eta(4), s.eta(5)) * s.nu.head<3>();
    EXPECT_NEAR((ground - current).norm(), 0.0, 5e-3);
}

// Prestero 2001: the REMUS 100's propeller thrust X_prop = 3.86 N balances its axial drag
// X_u|u| = -1.62 kg/m at the nominal speed of about 1.5 m/s. Flown straight and level at that
// speed, the model needs that thrust.
TEST(Remus100, ThePublishedPropellerThrustHoldsTheNominalSpeed)
{
    const double nominal = std::sqrt(3.86 / 1.62); // 1.54 m/s
    EXPECT_NEAR(nominal, 1.5, 0.05 * 1.5);
    // Neutrally trimmed, so that no thrust goes into holding depth against the buoyancy.
    VehicleParameters p = remus100();
    p.displacedVolume = p.mass / p.waterDensity;
    const Flight f = flyPath(p, {{0, 0, 5}, {300, 0, 5}}, nominal, Eigen::Vector3d::Zero(), 120.0, 80.0,
                             Eigen::Vector3d::Zero(), 6.0);
    EXPECT_NEAR(f.state.nu(0), nominal, 0.02);
    EXPECT_NEAR(f.meanSurgeThrust, 3.86, 0.05 * 3.86);
    EXPECT_NEAR(f.end.z(), 5.0, 0.3);
}

TEST(Remus100, FinsSteerAndTheirLimitsHold)
{
    const VehicleParameters p = remus100();
    const Actuators actuators(p);
    Vector6 relative = Vector6::Zero();
    relative(0) = 1.5;
    Vector6 demand = Vector6::Zero();
    demand(0) = 3.86;
    demand(5) = 100.0; // far beyond what the rudder gives
    const Actuation a = actuators.deliver(demand, relative);
    EXPECT_TRUE(a.saturated);
    // Full rudder: N = N_uudr u^2 delta_max, of the sign asked for.
    EXPECT_NEAR(std::abs(a.force(5)), 6.15 * 1.5 * 1.5 * p.propeller.maxFinAngle, 1e-9);
    EXPECT_GT(a.force(5), 0.0);
    // No speed through the water, no steering.
    const Actuation still = actuators.deliver(demand, Vector6::Zero());
    EXPECT_EQ(still.force(5), 0.0);
}

// The BlueROV2 Heavy holds a straight line across a 0.2 m/s current it knows, and keeps station
// at the end of it.
TEST(TrackingController, BlueRovHoldsAPathAcrossACurrent)
{
    const Eigen::Vector3d current(0.0, 0.2, 0.0);
    const Flight f = flyPath(blueRov2Heavy(), {{0, 0, 5}, {20, 0, 5}}, 0.4, current, 80.0, 10.0, current);
    EXPECT_LT(f.worstAfterSettling, 0.1);
    EXPECT_LT((f.end - Eigen::Vector3d(20, 0, 5)).norm(), 0.3);
}

// The REMUS 100 turns a corner and dives along a path (depth by pitch, heading by rudder).
TEST(TrackingController, RemusFollowsACornerAndADive)
{
    const Flight f = flyPath(remus100(), {{0, 0, 2}, {30, 0, 2}, {30, 80, 10}}, 1.5, Eigen::Vector3d::Zero(), 70.0,
                             40.0, Eigen::Vector3d::Zero(), 6.0);
    EXPECT_LT(f.worstAfterSettling, 1.0);
    EXPECT_GT(f.end.y(), 40.0);
    EXPECT_NEAR(f.end.z(), 2.0 + 8.0 * f.end.y() / 80.0, 1.0);
}

// The REMUS 100's turning circle at full rudder (20 degree fins): fin force and the hull's
// damping and lift all grow with u^2, so the radius hardly depends on the speed; a fully
// actuated vehicle has none. Flown with guidance and the controller (the path's turn rate fed
// forward), it follows a circle twice as wide within 0.45 m and cannot follow one tighter.
TEST(Remus100, ItsFullRudderTurningCircleBoundsTheTurnsItCanFollow)
{
    const std::optional<double> slow = fullRudderTurningRadius(remus100(), 0.8);
    const std::optional<double> fast = fullRudderTurningRadius(remus100(), 1.5);
    ASSERT_TRUE(slow && fast);
    EXPECT_GT(*fast, 3.5);
    EXPECT_LT(*fast, 5.0);
    EXPECT_NEAR(*slow, *fast, 0.03 * *fast);
    EXPECT_FALSE(fullRudderTurningRadius(blueRov2Heavy(), 0.8));
    const auto circle = [](double rho)
    {
        std::vector<Eigen::Vector3d> path;
        for (int k = 0; k <= 200; ++k)
            path.emplace_back(rho * std::sin(0.05 * k), rho * (1.0 - std::cos(0.05 * k)), 5.0);
        return path;
    };
    // (Measured at 1.2 m/s, worst distance after 15 s: 4.2 m at 0.6 R, 1.8 m at R, 0.71 m at
    // 1.3 R, 0.29 m at 2 R, 0.19 m at 3 R; without the turn rate fed forward to the heading loop
    // 1.2 m at 1.3 R, 0.80 m at 2 R, 0.54 m at 3 R.)
    const double wide = 2.0 * *fast, tight = 0.6 * *fast;
    const Flight followed =
        flyPath(remus100(), circle(wide), 1.2, Eigen::Vector3d::Zero(), 40.0, 15.0, Eigen::Vector3d::Zero(), 1.5);
    const Flight missed =
        flyPath(remus100(), circle(tight), 1.2, Eigen::Vector3d::Zero(), 40.0, 15.0, Eigen::Vector3d::Zero(), 1.5);
    EXPECT_LT(followed.worstAfterSettling, 0.45);
    EXPECT_GT(missed.worstAfterSettling, 2.5);
}

} // namespace
} // namespace auvplan::dynamics
