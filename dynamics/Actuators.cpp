#include "dynamics/Actuators.h"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <limits>

namespace auvplan::dynamics
{
Actuators::Actuators(const VehicleParameters &parameters)
  : parameters_(parameters)
{
    if (parameters_.fullyActuated())
        pseudoInverse_ = parameters_.thrusters.allocation.completeOrthogonalDecomposition().pseudoInverse();
}

double Actuators::diskPower(double thrust, double inflow, double rho, double area)
{
    // Ideal actuator disk (momentum theory): induced velocity v_i from T = 2 rho A (V_a + v_i) v_i.
    const double t = std::abs(thrust);
    if (t <= 0.0 || area <= 0.0)
        return 0.0;
    const double va = std::max(0.0, inflow);
    const double vi = 0.5 * (std::sqrt(va * va + 2.0 * t / (rho * area)) - va);
    return t * (va + vi);
}

double Actuators::maxSurgeForce() const
{
    const VehicleParameters &p = parameters_;
    if (!p.fullyActuated())
        return p.propeller.maxThrust;
    return maxAlong(0, 1.0);
}

double Actuators::maxForce(int axis) const
{
    const VehicleParameters &p = parameters_;
    if (!p.fullyActuated())
        return axis == 0 ? p.propeller.maxThrust : 0.0;
    return std::min(maxAlong(axis, 1.0), maxAlong(axis, -1.0));
}

double Actuators::maxAlong(int axis, double sign) const
{
    const VehicleParameters &p = parameters_;
    // Push along the axis as far as the common scale allows.
    Vector6 unit = Vector6::Zero();
    unit(axis) = sign;
    const Eigen::VectorXd f = pseudoInverse_ * unit;
    double scale = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < f.size(); ++i)
    {
        if (f(i) > 1e-12)
            scale = std::min(scale, p.thrusters.maxForward / f(i));
        else if (f(i) < -1e-12)
            scale = std::min(scale, p.thrusters.maxReverse / -f(i));
    }
    return scale;
}

Actuation Actuators::deliver(const Vector6 &tau, const Vector6 &nuRelative) const
{
    const VehicleParameters &p = parameters_;
    Actuation a;
    double power = 0.0;
    if (p.fullyActuated())
    {
        // f = f_keep + s f_move: heave, roll and pitch kept, surge, sway and yaw scaled by s in [0, 1].
        Vector6 keep = tau, move = Vector6::Zero();
        for (const int k : {0, 1, 5})
        {
            move(k) = tau(k);
            keep(k) = 0.0;
        }
        const Eigen::VectorXd fKeep = pseudoInverse_ * keep, fMove = pseudoInverse_ * move;
        const auto within = [&](const Eigen::VectorXd &f)
        {
            for (Eigen::Index i = 0; i < f.size(); ++i)
                if (f(i) > p.thrusters.maxForward + 1e-9 || f(i) < -p.thrusters.maxReverse - 1e-9)
                    return false;
            return true;
        };
        Eigen::VectorXd f;
        if (within(fKeep))
        {
            double s = 1.0;
            for (Eigen::Index i = 0; i < fMove.size(); ++i)
            {
                const double total = fKeep(i) + fMove(i);
                if (total > p.thrusters.maxForward)
                    s = std::min(s, (p.thrusters.maxForward - fKeep(i)) / fMove(i));
                else if (total < -p.thrusters.maxReverse)
                    s = std::min(s, (-p.thrusters.maxReverse - fKeep(i)) / fMove(i));
            }
            s = std::clamp(s, 0.0, 1.0);
            a.saturated = s < 1.0;
            f = fKeep + s * fMove;
        }
        else
        {
            // One common scale keeps the direction of the demand.
            f = fKeep + fMove;
            double scale = 1.0;
            for (Eigen::Index i = 0; i < f.size(); ++i)
            {
                const double limit = f(i) >= 0.0 ? p.thrusters.maxForward : p.thrusters.maxReverse;
                if (std::abs(f(i)) > limit)
                    scale = std::min(scale, limit / std::abs(f(i)));
            }
            a.saturated = true;
            f *= scale;
        }
        a.force = p.thrusters.allocation * f;
        for (Eigen::Index i = 0; i < f.size(); ++i)
        {
            // Advance speed through the water along the thrust's direction (momentum theory's V_a).
            const Eigen::Vector3d axis = p.thrusters.allocation.col(i).head<3>();
            const double inflow = axis.dot(nuRelative.head<3>()) * (f(i) >= 0.0 ? 1.0 : -1.0);
            power += diskPower(f(i), inflow, p.waterDensity, p.thrusters.diskArea);
        }
    }
    else
    {
        const FinnedPropeller &fp = p.propeller;
        const double thrust = std::clamp(tau(0), 0.0, fp.maxThrust);
        const double ur = nuRelative(0);
        const double q = ur * std::abs(ur); // the fins' force grows with u_r^2 and turns with its sign
        const auto angle = [&](double demand, double perAngle)
        {
            if (std::abs(perAngle * q) < 1e-9)
                return 0.0;
            return std::clamp(demand / (perAngle * q), -fp.maxFinAngle, fp.maxFinAngle);
        };
        const double rudder = angle(tau(5), fp.nRudder);
        const double stern = angle(tau(4), fp.mStern);
        a.saturated = thrust != tau(0) || std::abs(rudder) >= fp.maxFinAngle || std::abs(stern) >= fp.maxFinAngle;
        a.force(0) = thrust;
        a.force(1) = fp.yRudder * q * rudder;
        a.force(2) = fp.zStern * q * stern;
        a.force(3) = fp.maxThrust > 0.0 ? fp.propellerTorque * thrust / fp.maxThrust : 0.0;
        a.force(4) = fp.mStern * q * stern;
        a.force(5) = fp.nRudder * q * rudder;
        power = diskPower(thrust, ur, p.waterDensity, fp.diskArea);
    }
    a.powerW = power / p.propulsiveEfficiency;
    return a;
}

double maxSurgeSpeed(const VehicleParameters &parameters)
{
    const double f = Actuators(parameters).maxSurgeForce();
    const double a = parameters.quadraticDamping(0, 0), b = parameters.linearDamping(0);
    if (a <= 0.0)
        return b > 0.0 ? f / b : 0.0;
    return (-b + std::sqrt(b * b + 4.0 * a * f)) / (2.0 * a);
}

} // namespace auvplan::dynamics
