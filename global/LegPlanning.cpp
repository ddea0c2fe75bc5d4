#include "global/LegPlanning.h"

#include <cstdio>

namespace auvplan::global
{
std::vector<LegPlan> planLegs(GlobalPlanner &planner, const std::string &vehicle, const Vec3 &start,
                              const std::vector<Vec3> &goals, const std::vector<std::vector<Vec3>> &viaPointsPerLeg,
                              const PlanRequest &settings, const StopCondition &stop)
{
    std::vector<LegPlan> plans;
    plans.reserve(goals.size());
    Vec3 from = start;
    for (std::size_t leg = 0; leg < goals.size(); ++leg)
    {
        LegPlan plan;
        plan.vehicle = vehicle;
        plan.leg = leg;
        plan.request = settings;
        plan.request.start = from;
        plan.request.goal = goals[leg];
        plan.request.viaPoints = leg < viaPointsPerLeg.size() ? viaPointsPerLeg[leg] : std::vector<Vec3>{};
        plan.result = planner.plan(plan.request, stop);
        plans.push_back(std::move(plan));
        from = goals[leg];
    }
    return plans;
}

void writeGlobalPathRows(std::ostream &out, const std::vector<LegPlan> &plans)
{
    char line[256];
    for (const LegPlan &plan : plans)
    {
        if (!plan.result.usable())
            continue;
        for (std::size_t i = 0; i < plan.result.waypoints.size(); ++i)
        {
            const Vec3 &p = plan.result.waypoints[i];
            std::snprintf(line, sizeof line, ",%zu,%zu,%.6f,%.6f,%.6f\n", plan.leg, i, p.x(), p.y(), p.z());
            out << plan.vehicle << line;
        }
    }
}

} // namespace auvplan::global
