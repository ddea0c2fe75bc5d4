#include "dynamics/TrackingController.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace auvplan::dynamics
{
double wrapAngle(double a)
{
    return std::remainder(a, 2.0 * M_PI);
}

void LineOfSightGuidance::follow(std::vector<Eigen::Vector3d> path, double cruiseSpeed)
{
    path_ = std::move(path);
    speed_ = cruiseSpeed;
    progress_ = 0.0;
    cumulative_.assign(path_.size(), 0.0);
    for (std::size_t k = 1; k < path_.size(); ++k)
        cumulative_[k] = cumulative_[k - 1] + (path_[k] - path_[k - 1]).norm();
}

Eigen::Vector3d LineOfSightGuidance::pointAt(double s) const
{
    if (path_.size() < 2 || s <= 0.0)
        return path_.front();
    if (s >= cumulative_.back())
        return path_.back();
    const auto k =
        static_cast<std::size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), s) - cumulative_.begin());
    const double span = cumulative_[k] - cumulative_[k - 1];
    const double f = span > 1e-12 ? (s - cumulative_[k - 1]) / span : 0.0;
    return path_[k - 1] + f * (path_[k] - path_[k - 1]);
}

double LineOfSightGuidance::distanceToPath(const Eigen::Vector3d &position) const
{
    if (path_.empty())
        return 0.0;
    if (path_.size() < 2)
        return (position - path_.front()).norm();
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < path_.size(); ++k)
    {
        const Eigen::Vector3d a = path_[k - 1], ab = path_[k] - a;
        const double len2 = ab.squaredNorm();
        const double f = len2 > 1e-12 ? std::clamp((position - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        best = std::min(best, (position - (a + f * ab)).norm());
    }
    return best;
}

GuidanceCommand LineOfSightGuidance::command(const Eigen::Vector3d &position, double yaw)
{
    GuidanceCommand c;
    if (!heldYaw_)
        heldYaw_ = yaw;
    if (path_.empty())
    {
        c.yaw = *heldYaw_;
        return c;
    }
    Eigen::Vector3d aim = path_.front();
    double toEnd = 0.0;
    if (path_.size() < 2)
    {
        const Eigen::Vector3d error = aim - position;
        const double speed = std::min(speed_, stationGain * error.norm());
        c.velocity = error.norm() > 1e-9 ? Eigen::Vector3d(speed * error.normalized()) : Eigen::Vector3d::Zero();
        c.yaw = *heldYaw_;
        return c;
    }
    // Project forward from the last projection, over a window of a few lookaheads.
    const double window = progress_ + 3.0 * lookahead + 1.0;
    double bestS = progress_, best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k < path_.size() && cumulative_[k - 1] <= window; ++k)
    {
        if (cumulative_[k] < progress_)
            continue;
        const Eigen::Vector3d a = path_[k - 1], ab = path_[k] - a;
        const double len2 = ab.squaredNorm();
        double f = len2 > 1e-12 ? std::clamp((position - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        double s = cumulative_[k - 1] + f * std::sqrt(len2);
        if (s < progress_)
        {
            s = progress_;
            f = len2 > 1e-12 ? (s - cumulative_[k - 1]) / std::sqrt(len2) : 0.0;
        }
        const double d = (position - (a + f * ab)).norm();
        if (d < best)
        {
            best = d;
            bestS = s;
        }
    }
    progress_ = bestS;
    aim = pointAt(progress_ + lookahead);
    toEnd = (length() - progress_) + best;
    const Eigen::Vector3d toAim = aim - position;
    const double speed = std::min(speed_, std::sqrt(2.0 * deceleration * toEnd));
    Eigen::Vector3d direction = toAim.norm() > 1e-9 ? Eigen::Vector3d(toAim.normalized()) : Eigen::Vector3d::Zero();
    if (maxClimbAngle && direction.norm() > 0.0)
    {
        // Steeper than allowed (or than the path is there): flatten to the steeper of the two,
        // keeping the horizontal heading; straight up or down, follow the path's own direction.
        const Eigen::Vector3d tangent =
            pointAt(progress_ + lookahead) - pointAt(std::max(0.0, progress_ + lookahead - 0.1));
        const double pathClimb =
            tangent.norm() > 1e-9 ? std::atan2(std::abs(tangent.z()), tangent.head<2>().norm()) : 0.0;
        const double limit = std::tan(std::min(M_PI / 2.0 - 1e-6, std::max(*maxClimbAngle, pathClimb)));
        const double horizontal = direction.head<2>().norm();
        if (std::abs(direction.z()) > limit * horizontal)
        {
            if (horizontal < 1e-6)
                direction = tangent.norm() > 1e-9 ? Eigen::Vector3d(tangent.normalized()) : Eigen::Vector3d::Zero();
            else
            {
                direction.z() = std::copysign(limit * horizontal, direction.z());
                direction.normalize();
            }
        }
    }
    c.velocity = speed * direction;
    // The path's bend over the lookahead ahead of the projection: the tangent turns by the
    // angle between the two ends' tangents over that length.
    const auto tangent = [this](double s)
    {
        const Eigen::Vector3d d = pointAt(s + 0.05) - pointAt(s - 0.05);
        return d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::Zero();
    };
    const Eigen::Vector3d t0 = tangent(progress_), t1 = tangent(progress_ + lookahead);
    if (t0.norm() > 0.0 && t1.norm() > 0.0 && (t1 - t0).norm() > 1e-9)
    {
        const double bend = std::acos(std::clamp(t0.dot(t1), -1.0, 1.0));
        c.turning = speed * speed * bend / lookahead * (t1 - t0).normalized();
    }
    const Eigen::Vector2d horizontal = toAim.head<2>();
    if (horizontal.norm() > 0.25 * lookahead)
        heldYaw_ = std::atan2(horizontal.y(), horizontal.x());
    c.yaw = *heldYaw_;
    return c;
}

TrackingController::TrackingController(const RigidBodyDynamics &model, ControlGains gains,
                                       std::optional<double> maxSpeedThroughWater)
  : model_(model)
  , gains_(gains)
  , speedLimit_(maxSpeedThroughWater.value_or(maxSurgeSpeed(model.parameters())))
{
}

Vector6 TrackingController::force(const GuidanceCommand &asked, const RigidBodyState &believed,
                                  const Eigen::Vector3d &currentNed) const
{
    const ControlGains &g = gains_;
    // Never ask for more speed through the water than the vehicle can hold.
    GuidanceCommand command = asked;
    if (const Eigen::Vector3d through = command.velocity - currentNed; through.norm() > speedLimit_)
        command.velocity = currentNed + speedLimit_ * through.normalized();
    const Vector6 &eta = believed.eta;
    const Vector6 &nu = believed.nu;
    const Eigen::Matrix3d r = bodyToNed(eta(3), eta(4), eta(5));
    Vector6 nuCurrent = Vector6::Zero();
    nuCurrent.head<3>() = r.transpose() * currentNed;
    const Vector6 nuRelative = nu - nuCurrent;

    // A second-order loop on an angle: a rate set-point (limited; with a rate fed forward),
    // then the rate loop.
    const auto angleLoop = [&](double error, double rate, double omega, double maxRate, double feedForward = 0.0)
    {
        const double rateSetPoint = std::clamp(feedForward + omega / (2.0 * g.damping) * error, -maxRate, maxRate);
        return 2.0 * g.damping * omega * (rateSetPoint - rate);
    };
    Vector6 a = Vector6::Zero();
    // The damping is fed forward at the velocity asked for, not the one measured: fed forward at
    // the measured one it would cancel the water's own damping of any excess, and a current
    // estimate that is off would then drive the vehicle away.
    Vector6 wantedRelative = nuRelative;
    if (model_.parameters().fullyActuated())
    {
        const Eigen::Vector3d wanted = r.transpose() * command.velocity;
        a.head<3>() = g.velocity * (wanted - nu.head<3>());
        wantedRelative.head<3>() = wanted - nuCurrent.head<3>();
        a(3) = angleLoop(-eta(3), nu(3), g.attitude, 1.0);
        a(4) = angleLoop(-eta(4), nu(4), g.attitude, 1.0);
        a(5) = angleLoop(wrapAngle(command.yaw - eta(5)), nu(5), g.yaw, g.maxYawRate);
    }
    else
    {
        // Steer the velocity through the water that, with the current, makes the ground velocity asked for.
        const Eigen::Vector3d throughWater = command.velocity - currentNed;
        const double horizontal = throughWater.head<2>().norm();
        const double speed = std::max(throughWater.norm(), g.minimumSpeed);
        const double yaw = horizontal > 1e-6 ? std::atan2(throughWater.y(), throughWater.x()) : eta(5);
        const double pitch =
            std::clamp(-std::atan2(throughWater.z(), std::max(horizontal, 1e-6)), -g.maxPitch, g.maxPitch);
        a(0) = g.velocity * (speed - nuRelative(0));
        wantedRelative(0) = speed;
        a(4) = angleLoop(pitch - eta(4), nu(4), g.attitude, 1.0);
        // The turn rate of the water velocity asked for, w x dw/dt / |w|^2 (the current held
        // constant, dw/dt is the turning of the ground velocity), fed forward to the rate loop.
        const double turnRate =
            horizontal > 1e-6 ? (throughWater.x() * command.turning.y() - throughWater.y() * command.turning.x()) /
                                    (horizontal * horizontal)
                              : 0.0;
        a(5) = angleLoop(wrapAngle(yaw - eta(5)), nu(5), g.yaw, g.maxYawRate, turnRate);
    }
    const VehicleParameters &p = model_.parameters();
    return model_.mass() * a + coriolisFromMass(model_.rigidBodyMass(), nu) * nu +
           coriolisFromMass(p.addedMass, nuRelative) * nuRelative + model_.dampingAndRestoring(eta, wantedRelative);
}

} // namespace auvplan::dynamics
