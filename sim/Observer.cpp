#include "sim/Observer.h"

namespace auvplan::mission
{
ExactObserver::ExactObserver(const environment::World &world, double simulationStep, bool knownMotion)
  : world_(world)
  , simulationStep_(simulationStep)
  , knownMotion_(knownMotion)
{
}

std::vector<local::MovingObstacleEstimate>
ExactObserver::observe(std::size_t self, double t, const std::vector<VehicleTruth> &vehicles, double window) const
{
    std::vector<local::MovingObstacleEstimate> seen;
    const double dt = simulationStep_;
    const auto &moving = world_.movingObstacles();
    for (std::size_t j = 0; j < moving.size(); ++j)
    {
        // The position now and, by finite differences, the velocity.
        local::MovingObstacleEstimate e;
        e.id = static_cast<int>(j);
        e.radius = moving[j].radius;
        e.position = moving[j].motion.position(t);
        e.velocity = (e.position - moving[j].motion.position(t - dt)) / dt;
        e.observedAt = t;
        if (knownMotion_)
            e.knownMotion = &moving[j].motion;
        seen.push_back(e);
    }
    for (const VehicleTruth &other : vehicles)
    {
        if (other.index == self)
            continue;
        local::MovingObstacleEstimate e;
        e.id = kVehicleIdBase + static_cast<int>(other.index);
        e.radius = other.radius;
        e.position = other.position;
        // Finite differences over the last planner period of what was observed.
        const auto &trajectory = *other.trajectory;
        std::size_t k = trajectory.size() - 1;
        while (k > 0 && trajectory[k].time > t - window + 1e-9)
            --k;
        const double span = trajectory.back().time - trajectory[k].time;
        e.velocity = span > 1e-9 ? environment::Vec3((trajectory.back().position - trajectory[k].position) / span)
                                 : environment::Vec3::Zero();
        e.observedAt = t;
        seen.push_back(e);
    }
    return seen;
}

} // namespace auvplan::mission
