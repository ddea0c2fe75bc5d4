#pragma once
/**
 * @file ScenarioWriter.h
 * @brief Writes a Scenario as an auvplan-scenario/1 file (docs/scenario-format.md).
 *
 * Every value is written explicitly (planner settings included), so that a replay does not
 * depend on the defaults of a later version. Numbers are written in their shortest form that
 * reads back to the same double: loadScenarioText(writeScenarioText(s)) gives the same numbers.
 */

#include "scenario/Scenario.h"

#include <string>
#include <vector>

namespace auvplan::mission
{
/** @brief Comments the file may carry (all optional; they do not change what it means). */
struct ScenarioComments
{
    std::string header;                        ///< lines at the top of the file, each becomes "# line"
    std::vector<std::string> obstacles;        ///< one per world.obstacles entry (may be shorter)
    std::vector<std::string> movingObstacles;  ///< one per world.moving_obstacles entry
    std::vector<std::string> pointsOfInterest; ///< one per world.points_of_interest entry
};

/** @brief The scenario file text. @p scenario must have a world. */
std::string writeScenarioText(const Scenario &scenario, const ScenarioComments &comments = {});

/** @brief Shortest decimal text that reads back (strtod) to exactly @p value. */
std::string formatExactNumber(double value);

} // namespace auvplan::mission
