#pragma once
/**
 * @file Actuators.h
 * @brief From the generalized force a controller asks for to what the actuators can give:
 *        thruster allocation (pseudo-inverse; when a thruster would exceed its limit, the demand
 *        in surge, sway and yaw is scaled down first, keeping heave, roll and pitch, which hold
 *        the vehicle up and level; only when those alone exceed the limits is everything scaled,
 *        keeping the direction of the demand) or propeller and fins (thrust,
 *        rudder and stern-plane angles, saturated; the fin forces grow with u_r^2), and the
 *        electrical power that costs (ideal actuator disk, Fossen 2021 / momentum theory:
 *        P = T (V_a + v_i), v_i = (sqrt(V_a^2 + 2 T / (rho A)) - V_a) / 2, divided by the
 *        vehicle's propulsive efficiency).
 */

#include "dynamics/VehicleParameters.h"

namespace auvplan::dynamics
{
/** @brief What the actuators deliver for one demand. */
struct Actuation
{
    Vector6 force{Vector6::Zero()}; ///< the generalized force delivered (X, Y, Z, K, M, N)
    double powerW{0.0};             ///< electrical power
    bool saturated{false};          ///< a limit cut the demand
};

/** @brief The actuators of one vehicle. */
class Actuators
{
public:
    explicit Actuators(const VehicleParameters &parameters);

    /** @brief The force delivered for the demand @p tau at the velocity relative to water @p nuRelative. */
    Actuation deliver(const Vector6 &tau, const Vector6 &nuRelative) const;

    /** @brief The largest surge force the actuators give (N). */
    double maxSurgeForce() const;

    /** @brief The largest force along body axis @p axis (0 surge, 1 sway, 2 heave) the actuators
     *         give in both directions, alone (the smaller of + and -, N; a finned vehicle: its
     *         propeller's thrust in surge, 0 in sway and heave). */
    double maxForce(int axis) const;

private:
    double maxAlong(int axis, double sign) const; // thrusters: the largest force along +-axis alone
    static double diskPower(double thrust, double inflow, double rho, double area);

    const VehicleParameters &parameters_;
    Eigen::MatrixXd pseudoInverse_;
};

/** @brief The steady surge speed through the water at the largest surge force (m/s): the root of
 *         D_l u + D_q u^2 = X_max. */
double maxSurgeSpeed(const VehicleParameters &parameters);

} // namespace auvplan::dynamics
