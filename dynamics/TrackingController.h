#pragma once
/**
 * @file TrackingController.h
 * @brief How a dynamic vehicle flies a path: 3-D line-of-sight guidance gives the velocity to
 *        fly and the heading to hold, a model-based velocity controller gives the generalized
 *        force (the actuators then saturate it).
 *
 * Guidance (lookahead-based LOS, Fossen 2021 ch. 12, in 3-D): the believed position is
 * projected on the path (searching forward from the last projection); the aim point lies the
 * lookahead distance further along it; the vehicle flies towards it at the cruise speed
 * (slowing to stop at the path's end, sqrt(2 a d) with a the braking deceleration), and heads
 * along its horizontal direction. A path of one point is a station to keep.
 *
 * Control (computed-torque on the vehicle's own model, with the current it estimates):
 *   tau = M a_d + C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_dr) nu_dr - L(nu_dr) + g(eta)
 * with nu_r = nu - R^T c_hat, nu_dr the relative velocity asked for (damping fed forward at the
 * velocity wanted: fed forward at the measured one, it would cancel the water's damping of any
 * excess and an estimate of the current that is off would drive the vehicle away), and a_d the
 * desired acceleration: first-order velocity loops in
 * surge, sway and heave (fully actuated) or surge only (fins), second-order loops on yaw and,
 * for the finned vehicle, on a pitch that points the nose along the path (depth by pitch);
 * a fully actuated vehicle levels roll and pitch. Gains are the vehicle's ControlGains.
 */

#include "dynamics/Actuators.h"
#include "dynamics/RigidBodyDynamics.h"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace auvplan::dynamics
{
/** @brief What guidance asks the controller for. */
struct GuidanceCommand
{
    Eigen::Vector3d velocity{Eigen::Vector3d::Zero()}; ///< NED, over ground, m/s
    double yaw{0.0};                                   ///< rad
    /** NED m/s^2: how the velocity asked for turns where the path bends (speed^2 x the path's
        curvature over the lookahead, towards the bend); a finned vehicle's heading loop feeds
        the turn rate it makes forward, so that it turns with the path instead of after it. */
    Eigen::Vector3d turning{Eigen::Vector3d::Zero()};
};

/** @brief Lookahead LOS along a polyline. */
class LineOfSightGuidance
{
public:
    /** @brief Fly @p path (one point: keep station there) at @p cruiseSpeed. */
    void follow(std::vector<Eigen::Vector3d> path, double cruiseSpeed);

    /** @brief The command at the believed position @p position with current yaw @p yaw. */
    GuidanceCommand command(const Eigen::Vector3d &position, double yaw);

    /** @brief The distance from @p position to the path (m; to the station when it is one). */
    double distanceToPath(const Eigen::Vector3d &position) const;

    /** @brief Arc length flown (the last projection). */
    double progress() const { return progress_; }
    double length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
    const std::vector<Eigen::Vector3d> &path() const { return path_; }

    double lookahead{1.5};    ///< m
    double deceleration{0.2}; ///< m/s^2, for slowing to the end of the path
    double stationGain{0.5};  ///< 1/s, station keeping: v = gain * error (capped at the cruise speed)
    /** rad: the steepest climb or dive it commands (the scenario's max_climb_angle less a margin);
        none: any. */
    std::optional<double> maxClimbAngle;

private:
    Eigen::Vector3d pointAt(double s) const;

    std::vector<Eigen::Vector3d> path_;
    std::vector<double> cumulative_;
    double speed_{0.0};
    double progress_{0.0};
    std::optional<double> heldYaw_;
};

/** @brief Loop bandwidths of the controller. */
struct ControlGains
{
    double velocity{1.0};     ///< 1/s, the linear velocity loops
    double yaw{0.8};          ///< rad/s, natural frequency of the heading loop
    double attitude{2.0};     ///< rad/s, natural frequency of roll and pitch (level or along the path)
    double damping{1.0};      ///< relative damping of the second-order loops
    double maxPitch{0.5};     ///< rad, finned vehicle: the steepest pitch commanded
    double maxYawRate{0.6};   ///< rad/s
    double minimumSpeed{0.5}; ///< m/s through the water, finned vehicle: below it the fins do not steer
};

/** @brief The velocity and attitude controller of one vehicle. */
class TrackingController
{
public:
    /** @p maxSpeedThroughWater: the fastest it is asked to go through the water (m/s); none: the
        steady surge speed its thrust can hold (maxSurgeSpeed). Commands beyond it are cut to it. */
    TrackingController(const RigidBodyDynamics &model, ControlGains gains,
                       std::optional<double> maxSpeedThroughWater = std::nullopt);

    /**
     * @brief The generalized force for @p command, given the state the vehicle believes in
     *        (@p believed: its navigation position, its attitude and its velocity over ground) and
     *        its current estimate @p currentNed.
     */
    Vector6 force(const GuidanceCommand &command, const RigidBodyState &believed,
                  const Eigen::Vector3d &currentNed) const;

    const ControlGains &gains() const { return gains_; }
    double maxSpeedThroughWater() const { return speedLimit_; }

private:
    const RigidBodyDynamics &model_;
    ControlGains gains_;
    double speedLimit_;
};

/** @brief An angle in (-pi, pi]. */
double wrapAngle(double a);

} // namespace auvplan::dynamics
