#include "sim/VehicleModel.h"

#include <algorithm>

namespace auvplan::mission
{
KinematicVehicle::KinematicVehicle(const Vec3 &start, double speed)
  : speed_(speed)
  , position_(start)
  , plan_(local::Path{start})
{
}

void KinematicVehicle::follow(const local::Path &plan)
{
    plan_ = local::Polyline(plan);
    progress_ = 0.0;
}

void KinematicVehicle::step(double dt)
{
    const Vec3 before = position_;
    if (plan_.points().size() >= 2)
    {
        progress_ = std::min(plan_.length(), progress_ + speed_ * dt);
        position_ = plan_.pointAt(progress_);
    }
    lastStep_ = position_ - before;
}

local::Path KinematicVehicle::remainingPlan() const
{
    if (plan_.points().size() < 2 || progress_ >= plan_.length())
        return {};
    local::Path rest = plan_.between(progress_, plan_.length());
    if (!rest.empty())
        rest.front() = position_;
    return rest;
}

} // namespace auvplan::mission
