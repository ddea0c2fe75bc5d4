#pragma once
/**
 * @file TranslationalModel.h
 * @brief The reduced model a planner optimises over: the translational part of a vehicle's
 *        6-DOF model (VehicleParameters), as a point mass in the water.
 *
 * Derived from Fossen's model, M nu_dot + C(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau, by
 * keeping the three linear velocities of a vehicle that heads along its horizontal path and
 * flies level: the force it must deliver, in NED, to follow water velocity w (m/s, the
 * velocity over ground less the current) with acceleration a is
 *
 *   F_xy = m_h a_xy + (d_h + q_h |w_xy|) w_xy
 *   F_z  = m_v a_z  + (d_v + q_v |w_z|)  w_z + (B - W)
 *
 * with m_h = m + X_udot-added (surge), d_h = -X_u, q_h = -X_u|u| and the heave terms for the
 * vertical (a finned vehicle moves along its axis in every direction: surge terms throughout,
 * and the fins and the pitch hold its weight, B - W left out). What is dropped: the Coriolis and
 * centripetal terms (a vehicle turning at r feels m u r across its path: 0.2 N for the
 * BlueROV2 Heavy at 0.4 m/s and 0.05 rad/s), the difference of surge and sway (the BlueROV2's
 * sway mass and damping are larger: the model is exact along the heading, the vehicle's usual
 * case), the roll and pitch (held level) and the lift of a slender hull. The limits:
 * a fully actuated vehicle delivers (F_xy / Fh)^2 + (F_z / Fv)^2 <= 1, with Fh the smaller of
 * its surge and sway limits and Fv its heave limit (a conservative ellipsoid inside its thrust
 * box); a finned vehicle's propeller delivers F . w / |w| <= Fh along its path (the fins give
 * the rest, bounded by the turn limit). |.| is smoothed (sqrt(. + eps^2), eps = 0.01 m/s) so the
 * model is twice differentiable for the NLP.
 *
 * Written by hand: no Debian package reduces a marine-craft model (Fossen's MSS is MATLAB).
 */

#include "dynamics/VehicleParameters.h"

#include <Eigen/Core>

#include <cmath>
#include <optional>
#include <string>

namespace auvplan::dynamics
{
/** @brief See the file comment. Plain numbers; aggregate. */
struct TranslationalModel
{
    std::string vehicle;           ///< the vehicle model's name
    bool fullyActuated{true};      ///< thrusters in every direction; else propeller and fins
    double horizontalMass{0};      ///< kg, m + added mass in surge
    double verticalMass{0};        ///< kg, m + added mass in heave (surge for a finned vehicle)
    double horizontalLinear{0};    ///< N s/m
    double verticalLinear{0};      ///< N s/m
    double horizontalQuadratic{0}; ///< N s^2/m^2
    double verticalQuadratic{0};   ///< N s^2/m^2
    double buoyancyMinusWeight{0}; ///< N: a buoyant vehicle pushes down (+z, NED) this much to stay; 0 finned
    double maxHorizontalForce{0};  ///< Fh, N
    double maxVerticalForce{0};    ///< Fv, N (fully actuated)
    double maxWaterSpeed{0};       ///< m/s through the water it can hold
    /** m, a finned vehicle: the tightest turn through the water a plan may ask of its fins
        (mission::localSettingsFor: its full-rudder turning circle, fullRudderTurningRadius); none: it
        turns on the spot, or no limit. */
    std::optional<double> turnRadius;

    static constexpr double kSmoothing = 0.01; ///< m/s, eps of the smoothed |.|

    /** @brief The force (NED, N) to follow water velocity @p w with acceleration @p a. */
    template <class T>
    Eigen::Matrix<T, 3, 1> force(const Eigen::Matrix<T, 3, 1> &a, const Eigen::Matrix<T, 3, 1> &w) const
    {
        using std::sqrt;
        const T eps2 = T(kSmoothing * kSmoothing);
        const T horizontal = sqrt(w(0) * w(0) + w(1) * w(1) + eps2);
        const T vertical = sqrt(w(2) * w(2) + eps2);
        const T dh = T(horizontalLinear) + T(horizontalQuadratic) * horizontal;
        const T dv = T(verticalLinear) + T(verticalQuadratic) * vertical;
        Eigen::Matrix<T, 3, 1> f;
        f(0) = T(horizontalMass) * a(0) + dh * w(0);
        f(1) = T(horizontalMass) * a(1) + dh * w(1);
        f(2) = T(verticalMass) * a(2) + dv * w(2) + T(buoyancyMinusWeight);
        return f;
    }

    /**
     * @brief How much of its thrust the force @p f needs at water velocity @p w: fully actuated,
     *        (F_xy / Fh)^2 + (F_z / Fv)^2 (<= 1 within the limits); finned, F . w / |w| / Fh
     *        (<= 1).
     */
    template <class T> T thrustUse(const Eigen::Matrix<T, 3, 1> &f, const Eigen::Matrix<T, 3, 1> &w) const
    {
        using std::sqrt;
        if (fullyActuated)
            return (f(0) * f(0) + f(1) * f(1)) / T(maxHorizontalForce * maxHorizontalForce) +
                   f(2) * f(2) / T(maxVerticalForce * maxVerticalForce);
        const T speed = sqrt(w.squaredNorm() + T(kSmoothing * kSmoothing));
        return f.dot(w) / (speed * T(maxHorizontalForce));
    }

    /** @brief Empty when usable (positive masses and limits, non-negative damping), else why. */
    std::string validate() const;
};

/**
 * @brief The reduced model of @p parameters; @p maxThrustSpeed (vehicle.max_thrust_speed)
 *        caps the water speed, else the steady surge speed its thrust holds (maxSurgeSpeed).
 */
TranslationalModel translationalModel(const VehicleParameters &parameters,
                                      std::optional<double> maxThrustSpeed = std::nullopt);

/**
 * @brief The radius (m) of the steady turn of a finned vehicle at full rudder, @p speed
 *        through the water: its 6-DOF model flown open loop from straight and level flight for
 *        90 s, the propeller holding the speed, the stern planes holding it level, the radius
 *        its horizontal speed over ground over its yaw rate over the last 10 s, the wider of the
 *        two ways round (the propeller's torque makes them differ; a plan may turn either way).
 *        Fin forces and the hull's damping and lift all grow with u^2, so the radius barely
 *        depends on the speed (the REMUS 100: 4.25 m at 0.8 m/s to starboard, 20 degree fins).
 *        None for a fully actuated vehicle (it turns on the spot) or when either turn does not
 *        settle (its radius still changing by more than 5 % over those 10 s).
 */
std::optional<double> fullRudderTurningRadius(const VehicleParameters &parameters, double speed);

} // namespace auvplan::dynamics
