#include "scenario/Scenario.h"

#include "dynamics/Actuators.h"
#include "dynamics/TranslationalModel.h"

#include <algorithm>
#include <cmath>

namespace auvplan::mission
{
std::optional<double> VehicleModelSpec::speedThroughWater() const
{
    if (kinematic())
        return std::nullopt;
    return maxThrustSpeed.value_or(dynamics::maxSurgeSpeed(*dynamics));
}

std::string publishedVehicleModels()
{
    std::string names;
    for (const std::string &k : dynamics::knownVehicleModels())
        names += (names.empty() ? "" : ", ") + k;
    return names;
}

std::optional<double> planningClimbAngle(const Scenario &scenario, const VehicleSpec &vehicle)
{
    const std::optional<double> limit = scenario.planner.local.maxClimbAngle;
    if (!limit || vehicle.model.kinematic())
        return limit;
    constexpr double kMargin = 2.0 * M_PI / 180.0;
    return std::max(0.5 * *limit, *limit - kMargin);
}

local::LocalPlannerSettings localSettingsFor(const Scenario &scenario, const VehicleSpec &vehicle)
{
    const PlannerSpec &p = scenario.planner;
    local::LocalPlannerSettings s;
    s.horizon = p.horizon;
    s.step = p.step;
    s.rateHz = p.rateHz;
    s.observationDistance = p.observationDistance;
    s.vehicleRadius = vehicle.radius;
    s.speed = vehicle.speed;
    s.safetyMargin = p.local.safetyMargin;
    s.maxTurnAngle = p.local.maxTurnAngle;
    s.maxClimbAngle = planningClimbAngle(scenario, vehicle);
    s.guidedClimb = !vehicle.model.kinematic();
    s.solverTimeFraction = p.local.solverTimeFraction.value_or(s.solverTimeFraction);
    s.commitTime = p.local.commitTime.value_or(s.commitTime);
    s.stuckTime = p.local.stuckTime.value_or(s.stuckTime);
    s.movingObstacleMargin = p.local.movingObstacleMargin.value_or(s.movingObstacleMargin);
    s.options = p.local.options;
    s.solver = p.local.solver.value_or(local::NlpBackend::Fast);
    if (scenario.fish)
    {
        s.fishReactionDistance = scenario.fish->reactionDistance;
        s.disturbanceWeight = p.local.disturbanceWeight.value_or(kDefaultDisturbanceWeight);
    }
    s.model = p.local.model.value_or(vehicle.model.kinematic() ? local::PlanningModel::Kinematic
                                                               : local::PlanningModel::Dynamic);
    if (s.model == local::PlanningModel::Dynamic && vehicle.model.dynamics)
        s.dynamics = dynamics::translationalModel(*vehicle.model.dynamics, vehicle.model.maxThrustSpeed);
    // A finned vehicle's turn: through the water, by its fins, in the dynamic formulation (the
    // NLP's fin rows); the kinematic one knows no water and limits the turn of its path.
    if (!vehicle.model.dynamics)
        return s;
    const std::optional<double> fullRudder = dynamics::fullRudderTurningRadius(*vehicle.model.dynamics, vehicle.speed);
    if (s.dynamics)
        s.dynamics->turnRadius = fullRudder; // the NLP keeps a share of it (fin_use)
    else if (fullRudder)
        s.minTurnRadius = kTurnRadiusMargin * *fullRudder;
    return s;
}

} // namespace auvplan::mission
