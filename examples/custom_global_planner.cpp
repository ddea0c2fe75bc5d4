/**
 * @file custom_global_planner.cpp
 * @brief Plugging global planners in: a user planner class and an OMPL planner allocator,
 *        each registered by name with one line, then chosen by name and used from code.
 *
 *   custom_global_planner [SCENARIO.yaml]     (default: scenarios/case1_cluttered.yaml)
 */
#include "examples/GridAStarPlanner.h"
#include "global/OmplPlannerRegistry.h"
#include "global/PlannerRegistry.h"
#include "planners/Planners.h"
#include "scenario/ScenarioLoader.h"

#include <ompl/geometric/planners/est/EST.h>

#include <cstdio>
#include <string>

using namespace auvplan;

int main(int argc, char **argv)
{
    const std::string file = argc > 1 ? argv[1] : std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/case1_cluttered.yaml";
    const mission::LoadResult loaded = mission::loadScenarioFile(file);
    if (!loaded.ok())
    {
        std::fprintf(stderr, "%s", loaded.errorText().c_str());
        return 2;
    }
    const mission::Scenario &scenario = *loaded.scenario;

    // (1) A user planner: one class (GridAStarPlanner.h), one line to register it.
    planners::globalPlanners().add("gridAstar", examples::GridAStarPlanner::factory(), "A* on a grid");

    // (2) Any OMPL planner, through its allocator: one line too.
    global::addOmpl(
        "EST", [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<ompl::geometric::EST>(si); },
        "OMPL EST", {}, planners::globalPlanners());

    int failures = 0;
    for (const std::string name : {"gridAstar", "EST", "RRTstar"})
    {
        std::string error;
        const auto planner = planners::globalPlanners().create(name, scenario.world, &error);
        if (!planner)
        {
            std::fprintf(stderr, "%s\n", error.c_str());
            return 2;
        }
        for (const mission::VehicleSpec &vehicle : scenario.vehicles)
        {
            global::Vec3 from = vehicle.start;
            for (std::size_t leg = 0; leg < vehicle.goals.size(); ++leg)
            {
                global::PlanRequest request;
                request.start = from;
                request.goal = vehicle.goals[leg];
                request.vehicleRadius = vehicle.radius;
                request.clearance = scenario.planner.global.clearance;
                request.step = scenario.planner.step;
                request.timeLimitS = scenario.planner.global.timeLimitS;
                request.seed = scenario.planner.global.seed;
                const global::PlanResult result = planner->plan(request);
                std::printf("%-10s %s leg %zu: %s, %.2f m, %zu waypoints, %.3f s\n    %s\n", name.c_str(),
                            vehicle.name.c_str(), leg, global::toString(result.status), result.length,
                            result.waypoints.size(), result.planningTimeS, result.message.c_str());
                failures += result.usable() ? 0 : 1;
                from = vehicle.goals[leg];
            }
        }
    }
    return failures == 0 ? 0 : 1;
}
