#include "global/PlanningClearance.h"

#include "global/PathTools.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace auvplan::global
{
using environment::kScopeBounds;
using environment::kScopeNet;
using environment::kScopeStatic;

PlanningClearance::PlanningClearance(environment::WorldPtr world, double radius, double clearance)
  : world_(std::move(world))
  , radius_(radius)
  , clearance_(clearance)
{
    if (!world_)
        throw std::invalid_argument("PlanningClearance: world must not be null");
}

bool PlanningClearance::stateIsFree(const Vec3 &p) const
{
    return stateClearance(p) >= 0.0;
}

double PlanningClearance::stateClearance(const Vec3 &p) const
{
    if (!p.allFinite())
        return -std::numeric_limits<double>::infinity();
    return world_->clearance(p, radius_ + clearance_, 0.0, kScopeBounds | kScopeNet | kScopeStatic).clearance;
}

bool PlanningClearance::segmentIsFree(const Vec3 &a, const Vec3 &b) const
{
    if (!a.allFinite() || !b.allFinite())
        return false;
    return climbIsAllowed(a, b) && world_->segmentIsFree(a, b, radius_ + clearance_, 0.0);
}

bool PlanningClearance::climbIsAllowed(const Vec3 &a, const Vec3 &b) const
{
    if (!maxClimbTangent_)
        return true;
    const Vec3 d = b - a;
    // |dz| <= tan(limit) * horizontal length, with a little slack (1e-9 m) for a point-like segment.
    return std::abs(d.z()) <= *maxClimbTangent_ * std::hypot(d.x(), d.y()) + 1e-9;
}

std::string PlanningClearance::pointProblem(const Vec3 &p, const std::string &what) const
{
    const std::string where = what + " " + formatPoint(p);
    if (!p.allFinite())
        return where + " is not finite";
    const auto bounds = world_->clearance(p, radius_, 0.0, kScopeBounds);
    if (bounds.clearance < 0.0)
        return where + " is outside the workspace bounds (" + formatNumber(-bounds.clearance) + " m beyond a face)";
    const auto obstacles = world_->clearance(p, radius_, 0.0, kScopeNet | kScopeStatic);
    if (obstacles.clearance < 0.0)
        return where + " is in collision: " + obstacles.describe() + " for a vehicle of radius " +
               formatNumber(radius_) + " m";
    if (obstacles.clearance < clearance_)
        return where + " keeps only " + obstacles.describe() + ", less than the required clearance " +
               formatNumber(clearance_) + " m";
    return {};
}

} // namespace auvplan::global
