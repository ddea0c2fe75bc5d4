#include "apps/Commands.h"
#include "scenario/ScenarioLoader.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace auvplan::apps
{
void addCheckCommand(CLI::App &app, int &exitCode)
{
    auto files = std::make_shared<std::vector<std::string>>();
    CLI::App *check = app.add_subcommand("check", "Validate scenario files; prints one line per file");
    check->add_option("SCENARIO", *files, "Scenario files (auvplan-scenario/1)")->required();
    check->callback(
        [files, &exitCode]
        {
            exitCode = kExitSuccess;
            for (const auto &file : *files)
            {
                const mission::LoadResult result = mission::loadScenarioFile(file);
                if (result.ok())
                {
                    const auto &s = *result.scenario;
                    std::size_t goals = 0;
                    for (const auto &v : s.vehicles)
                        goals += v.goals.size();
                    std::string geometry;
                    if (!s.world->meshes().empty())
                    {
                        std::size_t triangles = 0;
                        for (const auto &m : s.world->meshes())
                            triangles += m.shape->triangleCount();
                        geometry += fmt::format(", {} mesh(es) of {} triangles", s.world->meshes().size(), triangles);
                    }
                    if (const auto &map = s.world->description().octomap)
                        geometry += fmt::format(", an OctoMap of {} occupied leaves ({} cells of {:g} m) in {} boxes",
                                                map->occupiedCells, map->cellsAtResolution, map->resolution,
                                                s.world->mapBoxes().size());
                    fmt::print("{}: ok ({}: {} vehicle(s), {} goal(s), {} obstacle(s){}, {} moving, {} point(s) of "
                               "interest)\n",
                               file, s.name, s.vehicles.size(), goals, s.world->obstacles().size(), geometry,
                               s.world->movingObstacles().size(), s.world->pointsOfInterest().size());
                }
                else
                {
                    // One line per file on stdout; every error in detail on stderr.
                    fmt::print("{}: invalid ({} error(s))\n", file, result.errors.size());
                    std::fflush(stdout);
                    fmt::print(stderr, "{}", result.errorText());
                    exitCode = kExitInvalidInput;
                }
            }
        });
}

} // namespace auvplan::apps
