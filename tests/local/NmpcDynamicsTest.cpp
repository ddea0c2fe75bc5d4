// The dynamic formulation's reduced model (NmpcDynamics.h, dynamics/TranslationalModel.h)
// against the simulator's full 6-DOF model integrated with RK4: the forces the NLP believes
// a plan needs, applied open loop to the full model, must fly that plan.
#include "local/NmpcDynamics.h"

#include "dynamics/RigidBodyDynamics.h"
#include "dynamics/TrackingController.h"
#include "dynamics/TranslationalModel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace auvplan::local
{
namespace
{
struct OpenLoopError
{
    double velocity{0.0}; ///< m/s, largest over the segment midpoints
    double position{0.0}; ///< m, largest over the states
};

/// Flies @p plan with the full model under the reduced model's corner forces (piecewise
/// constant between segment midpoints, in NED, rotated into the body; the heading held along
/// the water velocity by a yaw loop, as the model assumes) and compares.
OpenLoopError flyOpenLoop(const dynamics::VehicleParameters &vehicle, const std::vector<Vec3> &plan,
                          const DynamicTerms &terms)
{
    const dynamics::RigidBodyDynamics model(vehicle);
    const double v = terms.groundSpeed;
    const int n = static_cast<int>(plan.size()) - 1;
    std::vector<double> starts{0.0}; // T_i: when state i is reached
    for (int i = 0; i < n; ++i)
        starts.push_back(starts.back() +
                         (plan[static_cast<std::size_t>(i + 1)] - plan[static_cast<std::size_t>(i)]).norm() / v);
    const auto middle = [&](int i)
    { return 0.5 * (starts[static_cast<std::size_t>(i)] + starts[static_cast<std::size_t>(i + 1)]); };
    const auto segment = [&](int i)
    { return Vec3(plan[static_cast<std::size_t>(i + 1)] - plan[static_cast<std::size_t>(i)]); };

    dynamics::RigidBodyState s;
    s.eta.head<3>() = plan.front();
    const Vec3 w0 = terms.initialWaterVelocity;
    s.eta(5) = std::atan2(w0.y(), w0.x());
    s.nu.head<3>() = dynamics::bodyToNed(0, 0, s.eta(5)).transpose() * (w0 + terms.current);
    const double dt = 0.01;
    OpenLoopError error;
    int corner = 0;
    int nextState = 1;
    for (double t = 0.0; t < middle(n - 1) - 1e-9; t += dt)
    {
        while (corner < n - 1 && t >= middle(corner))
            ++corner;
        const Vec3 force =
            terms.force(corner == 0, corner == 0 ? plan[0] : plan[static_cast<std::size_t>(corner - 1)],
                        plan[static_cast<std::size_t>(corner)], plan[static_cast<std::size_t>(corner + 1)]);
        const Vec3 water = terms.waterVelocity(segment(corner));
        // Heading along the velocity through the water, as the model assumes.
        const Vec3 through = dynamics::bodyToNed(s.eta(3), s.eta(4), s.eta(5)) * s.nu.head<3>() - terms.current;
        const double yaw = std::atan2(through.y(), through.x());
        const double r = s.nu(5);
        dynamics::Vector6 tau = dynamics::Vector6::Zero();
        // The moments the tracking controller adds (computed torque): roll and pitch held level,
        // yaw along the water velocity (second-order loops), with everything the rigid body and
        // the water need for the translational acceleration the reduced model plans
        // (a = (w_i - w_{i-1}) / tau_i); the forces stay the reduced model's own.
        const Vec3 wPrevious = corner == 0 ? terms.initialWaterVelocity : terms.waterVelocity(segment(corner - 1));
        const double tauI = corner == 0 ? segment(0).norm() / (2.0 * v)
                                        : (segment(corner - 1).norm() + segment(corner).norm()) / (2.0 * v);
        const Eigen::Matrix3d rotation = dynamics::bodyToNed(s.eta(3), s.eta(4), s.eta(5));
        dynamics::Vector6 nuRelative = s.nu;
        nuRelative.head<3>() -= rotation.transpose() * terms.current;
        const double w = 2.0;
        dynamics::Vector6 acceleration;
        acceleration.head<3>() = rotation.transpose() * Vec3((water - wPrevious) / tauI);
        acceleration(3) = -w * w * s.eta(3) - 2.0 * w * s.nu(3);
        acceleration(4) = -w * w * s.eta(4) - 2.0 * w * s.nu(4);
        acceleration(5) = w * w * dynamics::wrapAngle(yaw - s.eta(5)) - 2.0 * w * r;
        const dynamics::Vector6 full = model.mass() * acceleration +
                                       dynamics::coriolisFromMass(model.rigidBodyMass(), s.nu) * s.nu +
                                       dynamics::coriolisFromMass(vehicle.addedMass, nuRelative) * nuRelative +
                                       model.dampingAndRestoring(s.eta, nuRelative);
        tau.head<3>() = rotation.transpose() * force;
        tau.tail<3>() = full.tail<3>();
        s = model.step(s, tau, terms.current, dt);
        const double now = t + dt;
        const Vec3 ground = dynamics::bodyToNed(s.eta(3), s.eta(4), s.eta(5)) * s.nu.head<3>();
        for (int i = 0; i < n; ++i)
            if (std::abs(now - middle(i)) < 0.5 * dt)
                error.velocity = std::max(error.velocity, (ground - v * segment(i).normalized()).norm());
        if (nextState <= n && now >= starts[static_cast<std::size_t>(nextState)] - 0.5 * dt)
        {
            error.position =
                std::max(error.position, (Vec3(s.eta.head<3>()) - plan[static_cast<std::size_t>(nextState)]).norm());
            ++nextState;
        }
    }
    return error;
}

/// 20 segments of 1 m: straight, then a turn of 90 degrees over 10 m, then a climb.
std::vector<Vec3> turningPlan()
{
    std::vector<Vec3> plan{Vec3(0, 0, 5)};
    double heading = 0.0;
    for (int i = 0; i < 20; ++i)
    {
        if (i >= 5 && i < 15)
            heading += M_PI / 20.0;
        const double climb = i >= 15 ? -0.15 : 0.0;
        plan.push_back(plan.back() + Vec3(std::cos(heading), std::sin(heading), climb).normalized());
    }
    return plan;
}
} // namespace

// Stated tolerance (docs/vehicle-models.md): over a 20-state horizon (50 s at 0.4 m/s, a 90
// degree turn and a climb) in still water and in currents of 0.25 m/s, open loop (no position
// feedback at all), the full model keeps to the plan's ground velocity within 0.08 m/s at every
// segment midpoint and to its states within 0.5 m (1 % of the distance). Measured at 1ad1bd2-
// era code: 0.048-0.073 m/s and 0.39-0.46 m.
TEST(NmpcDynamics, ReducedModelFliesThePlanUnderTheFullModel)
{
    for (const Vec3 &current : {Vec3(0, 0, 0), Vec3(0.25, 0, 0), Vec3(-0.15, 0.2, 0)})
    {
        SCOPED_TRACE(current.transpose());
        const dynamics::VehicleParameters vehicle = dynamics::blueRov2Heavy();
        const std::vector<Vec3> plan = turningPlan();
        DynamicTerms terms;
        terms.model = dynamics::translationalModel(vehicle);
        terms.groundSpeed = 0.4;
        terms.current = current;
        terms.initialWaterVelocity = terms.waterVelocity(Vec3(plan[1] - plan[0]));
        const OpenLoopError error = flyOpenLoop(vehicle, plan, terms);
        RecordProperty("velocity_error_m_s", std::to_string(error.velocity));
        RecordProperty("position_error_m", std::to_string(error.position));
        EXPECT_LT(error.velocity, 0.08);
        EXPECT_LT(error.position, 0.5);
    }
}

} // namespace auvplan::local
