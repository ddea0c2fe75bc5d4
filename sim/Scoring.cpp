#include "sim/Scoring.h"

#include "environment/Current.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace auvplan::mission
{
MotionLimits motionLimitsFor(const Scenario &scenario, const VehicleSpec &vehicle, double simulationStep)
{
    MotionLimits limits;
    limits.speed = vehicle.speed;
    if (vehicle.model.kinematic() && scenario.sensors && scenario.sensors->navigationNoise > 0.0)
    {
        // A kinematic vehicle's belief flies the plan; its truth moves with the navigation error
        // too, by sigma sqrt(2 dt / tau) per axis and step: allowed up to 4 sigma of it.
        const SensorSpec &s = *scenario.sensors;
        limits.speed = vehicle.speed +
                       4.0 * std::sqrt(3.0) * s.navigationNoise * std::sqrt(2.0 / (s.navigationTauS * simulationStep));
    }
    if (!vehicle.model.kinematic())
    {
        // A dynamic vehicle's speed over ground is its speed through the water plus the current's:
        // a step is a jump only beyond what its thrust and the water together could give (with
        // half again for sway and heave added to surge).
        const double water = *vehicle.model.speedThroughWater();
        const auto &current = scenario.world->description().current;
        limits.speed =
            1.5 * std::max(water, vehicle.speed) + (current ? environment::CurrentField(*current).maxSpeed() : 0.0);
    }
    limits.maxTurnAngle = scenario.planner.local.maxTurnAngle;
    limits.maxClimbAngle = scenario.planner.local.maxClimbAngle;
    return limits;
}

void scoreRun(MissionResult &result, std::vector<VehicleOutcome> vehicles, const std::vector<SafetyReport> &safety)
{
    const auto fail = [&result](FailureReason reason, std::string detail)
    {
        result.failureReason = reason;
        result.failure = std::move(detail);
    };
    result.success = true;
    for (std::size_t i = 0; i < vehicles.size(); ++i)
    {
        VehicleOutcome &o = vehicles[i];
        const SafetyReport &check = safety[i];
        o.collided = check.collided;
        o.minClearance = check.minClearance;
        o.minClearanceWhat = check.minClearanceWhat;
        o.collisionDetail = check.firstCollision;
        o.motion = {check.maxStep,        check.maxTurnAngle,    check.maxClimbAngle,       check.jumps,
                    check.turnViolations, check.climbViolations, check.firstMotionViolation};
        o.goalsReached = static_cast<std::size_t>(
            std::count_if(o.goals.begin(), o.goals.end(), [](const GoalOutcome &g) { return g.reached; }));
        o.pathLength = 0.0;
        for (std::size_t k = 1; k < o.trajectory.size(); ++k)
            o.pathLength += (o.trajectory[k].position - o.trajectory[k - 1].position).norm();
        std::sort(o.poisObserved.begin(), o.poisObserved.end());
        const bool ok = !o.collided && o.motion.ok() && o.goalsReached == o.goals.size();
        if (!ok && result.failureReason == FailureReason::None)
        {
            if (o.collided)
                fail(FailureReason::Collision, fmt::format("{} collided: {}", o.name, o.collisionDetail));
            else if (!o.motion.ok())
                fail(FailureReason::MotionCheck,
                     fmt::format("{} failed the motion check: {}", o.name, o.motion.firstViolation));
            else
            {
                for (const GoalOutcome &g : o.goals)
                    if (!g.reached)
                    {
                        fail(g.reason == FailureReason::None ? FailureReason::Unexplained : g.reason,
                             fmt::format("{} did not reach goal {}: {}", o.name, environment::formatPoint(g.goal, 2),
                                         g.detail));
                        break;
                    }
            }
        }
        result.success = result.success && ok;
        result.vehicles.push_back(std::move(o));
    }
    // Fish are not obstacles a vehicle may hit: a contact fails the run unless the scenario allows it.
    if (result.fish && result.fish->contacts > 0 && !result.fish->contactsAllowed)
    {
        if (result.failureReason == FailureReason::None)
            fail(FailureReason::FishContact,
                 fmt::format("{} fish contact(s): a fish came inside a vehicle's radius", result.fish->contacts));
        result.success = false;
    }
    // Coverage: the run succeeds when the net's band was covered to the scenario's target.
    if (result.coverage && result.coverage->map)
    {
        const coverage::CoverageMap &map = *result.coverage->map;
        if (map.fraction() + 1e-12 < map.spec().target)
        {
            if (result.failureReason == FailureReason::None)
                fail(FailureReason::CoverageTarget,
                     fmt::format("coverage {:.1f} % of the net's band, below the target of {:.1f} %",
                                 100.0 * map.fraction(), 100.0 * map.spec().target));
            result.success = false;
        }
    }
}

} // namespace auvplan::mission
