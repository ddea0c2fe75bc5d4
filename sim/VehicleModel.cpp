#include "sim/VehicleModel.h"

#include <algorithm>

namespace auvplan::mission
{
KinematicVehicle::KinematicVehicle(const Vec3 &start, double speed, const Vec3 &navigationError)
  : speed_(speed)
  , position_(start)
  , navigationError_(navigationError)
  , plan_(local::Path{start + navigationError})
{
}

void KinematicVehicle::follow(const local::Path &plan, double speed)
{
    if (speed > 0.0)
        speed_ = speed;
    plan_ = local::Polyline(plan);
    progress_ = 0.0;
}

void KinematicVehicle::step(double /*t*/, double dt, const Vec3 &navigationError)
{
    const Vec3 before = position_;
    if (plan_.points().size() >= 2)
        progress_ = std::min(plan_.length(), progress_ + speed_ * dt);
    // The belief follows the plan (or stays where it was told to hold); the truth is off by the error.
    const Vec3 believed = plan_.points().size() >= 2 ? plan_.pointAt(progress_) : position_ + navigationError_;
    navigationError_ = navigationError;
    position_ = believed - navigationError_;
    lastStep_ = position_ - before;
}

local::Path KinematicVehicle::remainingPlan() const
{
    if (plan_.points().size() < 2 || progress_ >= plan_.length())
        return {};
    local::Path rest = plan_.between(progress_, plan_.length());
    if (!rest.empty())
        rest.front() = believedPosition();
    return rest;
}

} // namespace auvplan::mission
