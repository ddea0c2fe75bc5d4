#include "dynamics/TranslationalModel.h"

#include "dynamics/Actuators.h"
#include "dynamics/RigidBodyDynamics.h"

#include <algorithm>
#include <limits>
#include <sstream>

namespace auvplan::dynamics
{
std::string TranslationalModel::validate() const
{
    std::ostringstream why;
    const auto positive = [&why](const char *name, double value)
    {
        if (!(std::isfinite(value) && value > 0.0))
            why << name << " must be > 0, got " << value << "; ";
    };
    const auto nonNegative = [&why](const char *name, double value)
    {
        if (!(std::isfinite(value) && value >= 0.0))
            why << name << " must be >= 0, got " << value << "; ";
    };
    positive("horizontalMass", horizontalMass);
    positive("verticalMass", verticalMass);
    nonNegative("horizontalLinear", horizontalLinear);
    nonNegative("verticalLinear", verticalLinear);
    nonNegative("horizontalQuadratic", horizontalQuadratic);
    nonNegative("verticalQuadratic", verticalQuadratic);
    positive("maxHorizontalForce", maxHorizontalForce);
    if (fullyActuated)
        positive("maxVerticalForce", maxVerticalForce);
    positive("maxWaterSpeed", maxWaterSpeed);
    if (turnRadius && !(std::isfinite(*turnRadius) && *turnRadius > 0.0))
        why << "turnRadius must be finite and > 0; ";
    if (!std::isfinite(buoyancyMinusWeight))
        why << "buoyancyMinusWeight must be finite; ";
    std::string text = why.str();
    if (text.size() >= 2)
        text.resize(text.size() - 2);
    return text;
}

TranslationalModel translationalModel(const VehicleParameters &p, std::optional<double> maxThrustSpeed)
{
    TranslationalModel m;
    m.vehicle = p.name;
    m.fullyActuated = p.fullyActuated();
    const Matrix6 mass = p.totalMass();
    const int vertical = m.fullyActuated ? 2 : 0; // a finned vehicle moves along its axis
    m.horizontalMass = mass(0, 0);
    m.verticalMass = mass(vertical, vertical);
    m.horizontalLinear = p.linearDamping(0);
    m.verticalLinear = p.linearDamping(vertical);
    m.horizontalQuadratic = p.quadraticDamping(0, 0);
    m.verticalQuadratic = p.quadraticDamping(vertical, vertical);
    m.buoyancyMinusWeight = m.fullyActuated ? p.buoyancy() - p.weight() : 0.0;
    const Actuators actuators(p);
    m.maxHorizontalForce =
        m.fullyActuated ? std::min(actuators.maxForce(0), actuators.maxForce(1)) : actuators.maxForce(0);
    m.maxVerticalForce = m.fullyActuated ? actuators.maxForce(2) : actuators.maxForce(0);
    m.maxWaterSpeed = maxThrustSpeed ? *maxThrustSpeed : maxSurgeSpeed(p);
    return m;
}

namespace
{
/// One steady full-rudder turn, to starboard (+1) or port (-1); none if it does not settle.
std::optional<double> turningCircle(const VehicleParameters &p, double speed, double side)
{
    const RigidBodyDynamics model(p);
    const Actuators actuators(p);
    constexpr double kStep = 0.01, kSeconds = 90.0, kAveraged = 10.0;
    const double surgeMass = p.totalMass()(0, 0);
    RigidBodyState s;
    s.eta(2) = 10.0;
    s.nu(0) = speed;
    double radius = 0.0, lowest = std::numeric_limits<double>::infinity(), highest = 0.0;
    int samples = 0;
    const int steps = static_cast<int>(kSeconds / kStep);
    for (int k = 0; k < steps; ++k)
    {
        const double u = s.nu(0);
        Vector6 demand = Vector6::Zero();
        // Thrust: the drag at the speed asked for and a first-order loop (1/s) on the surge speed.
        demand(0) = (p.linearDamping(0) + p.quadraticDamping(0, 0) * speed) * speed + surgeMass * (speed - u);
        demand(4) = -p.totalMass()(4, 4) * (4.0 * s.eta(4) + 4.0 * s.nu(4)); // level (stern planes)
        demand(5) = side * 1e6;                                              // full rudder
        const Actuation a = actuators.deliver(demand, s.nu);
        s = model.step(s, a.force, Eigen::Vector3d::Zero(), kStep);
        if (!s.eta.allFinite())
            return std::nullopt;
        if ((steps - k) * kStep <= kAveraged)
        {
            if (std::abs(s.nu(5)) < 1e-6)
                return std::nullopt;
            // The horizontal speed over ground (NED) over the yaw rate.
            const Eigen::Vector3d velocity = bodyToNed(s.eta(3), s.eta(4), s.eta(5)) * s.nu.head<3>();
            const double r = velocity.head<2>().norm() / std::abs(s.nu(5));
            radius += r;
            lowest = std::min(lowest, r);
            highest = std::max(highest, r);
            ++samples;
        }
    }
    // Not a steady turn: the radius still changing by more than 5 % over the last 10 s.
    if (samples == 0 || highest > 1.05 * lowest)
        return std::nullopt;
    return radius / samples;
}
} // namespace

std::optional<double> fullRudderTurningRadius(const VehicleParameters &p, double speed)
{
    if (p.fullyActuated() || !(speed > 0.0) || !(p.propeller.maxFinAngle > 0.0))
        return std::nullopt;
    // The wider of the two ways round (the propeller's torque makes them differ): a plan may
    // turn either way.
    const std::optional<double> starboard = turningCircle(p, speed, 1.0);
    const std::optional<double> port = turningCircle(p, speed, -1.0);
    if (!starboard || !port)
        return std::nullopt;
    return std::max(*starboard, *port);
}

} // namespace auvplan::dynamics
