#include "local/LocalPlanner.h"

#include "local/NmpcPlanner.h"
#include "local/PlanCheck.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace auvplan::local
{
std::string LocalPlannerSettings::validate() const
{
    std::ostringstream why;
    if (horizon < 2)
        why << "horizon must be >= 2, got " << horizon << "; ";
    const auto positive = [&why](const char *name, double value)
    {
        if (!(value > 0.0) || !std::isfinite(value))
            why << name << " must be > 0, got " << value << "; ";
    };
    positive("step", step);
    positive("rateHz", rateHz);
    positive("observationDistance", observationDistance);
    positive("vehicleRadius", vehicleRadius);
    positive("speed", speed);
    positive("commitTime", commitTime);
    positive("stuckTime", stuckTime);
    if (!(safetyMargin >= 0.0) || !(movingObstacleMargin >= 0.0) || !(boundsMargin >= 0.0))
        why << "margins must be >= 0; ";
    if (!(std::isfinite(disturbanceWeight) && disturbanceWeight >= 0.0) ||
        !(std::isfinite(fishReactionDistance) && fishReactionDistance >= 0.0))
        why << "disturbanceWeight and fishReactionDistance must be finite and >= 0; ";
    if (!(solverTimeFraction > 0.0 && solverTimeFraction <= 1.0))
        why << "solverTimeFraction must be in (0, 1], got " << solverTimeFraction << "; ";
    if (maxTurnAngle && !(*maxTurnAngle > 0.0 && *maxTurnAngle <= M_PI))
        why << "maxTurnAngle must be in (0, pi]; ";
    if (minTurnRadius && !(std::isfinite(*minTurnRadius) && *minTurnRadius > 0.0))
        why << "minTurnRadius must be finite and > 0; ";
    if (maxClimbAngle && !(*maxClimbAngle > 0.0 && *maxClimbAngle <= M_PI / 2))
        why << "maxClimbAngle must be in (0, pi/2]; ";
    if (model == PlanningModel::Dynamic)
    {
        if (!dynamics)
            why << "the dynamic model needs the vehicle's reduced model (dynamics); ";
        else if (const std::string problem = dynamics->validate(); !problem.empty())
            why << "dynamics: " << problem << "; ";
    }
    std::string text = why.str();
    if (text.size() >= 2)
        text.resize(text.size() - 2);
    return text;
}

namespace
{
/// maxTurnAngle and the angle a turn radius allows, whichever is less.
std::optional<double> tighter(const std::optional<double> &maxTurnAngle, double fromRadius)
{
    return maxTurnAngle ? std::min(*maxTurnAngle, fromRadius) : fromRadius;
}
} // namespace

std::optional<double> LocalPlannerSettings::turnLimit(double segmentLength) const
{
    if (!minTurnRadius)
        return maxTurnAngle;
    return tighter(maxTurnAngle, 2.0 * std::asin(std::clamp(segmentLength / (2.0 * *minTurnRadius), 0.0, 1.0)));
}

std::optional<double> LocalPlannerSettings::headingTurnLimit(double segmentLength) const
{
    if (!minTurnRadius)
        return maxTurnAngle;
    return tighter(maxTurnAngle, std::asin(std::clamp(segmentLength / (2.0 * *minTurnRadius), 0.0, 1.0)));
}

const char *toString(NlpBackend backend)
{
    return backend == NlpBackend::Ipopt ? "ipopt" : "fast";
}

const char *toString(PlanningModel model)
{
    return model == PlanningModel::Dynamic ? "dynamic" : "kinematic";
}

const char *toString(LocalPlanStatus status)
{
    switch (status)
    {
    case LocalPlanStatus::Optimal:
        return "optimal";
    case LocalPlanStatus::Planned:
        return "planned";
    case LocalPlanStatus::ClosedForm:
        return "closed form";
    case LocalPlanStatus::Feasible:
        return "feasible";
    case LocalPlanStatus::PreviousPlan:
        return "previous plan";
    case LocalPlanStatus::ColdResolve:
        return "cold re-solve";
    case LocalPlanStatus::GlobalSegment:
        return "global segment";
    case LocalPlanStatus::Hold:
        return "hold";
    case LocalPlanStatus::Evade:
        return "evade";
    case LocalPlanStatus::Failed:
        return "failed";
    }
    return "unknown";
}

void LocalPlanner::setWorld(environment::WorldPtr world)
{
    if (!world)
        throw std::invalid_argument("LocalPlanner::setWorld: the world must not be null");
    world_ = std::move(world);
}

LocalPlanResult LocalPlanner::plan(const LocalPlanRequest &request)
{
    if (!request.position.allFinite() || !std::isfinite(request.time) ||
        (request.heading && !request.heading->allFinite()))
    {
        LocalPlanResult refused;
        refused.status = LocalPlanStatus::Failed;
        refused.reason = "invalid request: the position, time and heading must be finite";
        return refused; // no path: there is no vehicle position to hold at
    }
    LocalPlanResult result = solve(request);
    if (!(result.speed > 0.0))
        result.speed = settings_.speed;
    std::string problem = planStartProblem(result.path, request.position);
    if (problem.empty() && result.status != LocalPlanStatus::Failed)
    {
        // Checked at the speed it is to be flown at.
        LocalPlannerSettings flown = settings_;
        flown.speed = result.speed;
        if (const PlanCheckResult check = checkPlan(*world_, result.path, request, flown); !check.ok())
            problem = check.reason;
    }
    if (problem.empty())
        return result;
    result.reason += (result.reason.empty() ? "" : "; ") + std::string("refused the ") + toString(result.status) +
                     " plan of " + name() + ": " + problem;
    auto [status, path] = holdOrEvade(request, result.reason);
    result.status = status;
    result.path = std::move(path);
    return result;
}

std::pair<LocalPlanStatus, Path> LocalPlanner::holdOrEvade(const LocalPlanRequest &request, std::string &reason) const
{
    const Path hold{request.position};
    if (checkPlan(*world_, hold, request, settings_).ok())
        return {LocalPlanStatus::Hold, hold};
    if (const auto evade = evadePath(*world_, request, settings_))
    {
        const PlanCheckResult check = checkPlan(*world_, *evade, request, settings_);
        if (!check.ok())
            reason += "; no motion predicted safe: " + check.reason;
        return {check.ok() ? LocalPlanStatus::Evade : LocalPlanStatus::Failed, *evade};
    }
    reason += "; no statically free motion";
    return {LocalPlanStatus::Failed, hold};
}

void registerBuiltinPlanners(LocalPlannerRegistry &registry)
{
    registry.add(
        "nmpc",
        [](const environment::WorldPtr &world, const LocalPlannerSettings &settings)
        { return std::make_unique<NmpcPlanner>(world, settings, NmpcOptions::read(settings.options)); },
        "NMPC of the thesis on Ipopt (default)", Capability::Optimising, optionProblemsOf<NmpcOptions>);
}

} // namespace auvplan::local
