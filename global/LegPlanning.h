#pragma once
/**
 * @file LegPlanning.h
 * @brief Multi-goal missions: one global plan per leg, and the `global_path.csv` rows of
 *        docs/scenario-format.md (`vehicle,leg,index,x,y,z`).
 *
 * A vehicle visits its goals in order; leg i runs from goal i-1 (the start for leg 0) to
 * goal i, with that leg's via points (for the "waypoints" planner). Each leg is planned on
 * its own with the same settings and seed.
 */

#include "global/GlobalPlanner.h"

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace auvplan::global
{
/** @brief The global plan of one leg. */
struct LegPlan
{
    std::string vehicle;
    std::size_t leg{0};
    PlanRequest request;
    PlanResult result;
};

/**
 * @brief Plans every leg of one vehicle: start -> goals[0] -> goals[1] -> ...
 *
 * @p settings gives everything but start, goal and via points (radius, clearance, step,
 * time limit, seed, cost threshold). @p viaPointsPerLeg may be empty or shorter than the
 * goals (no via points for the remaining legs). Planning goes on after a failed leg (from
 * that leg's goal), so that every leg has a result.
 */
std::vector<LegPlan> planLegs(GlobalPlanner &planner, const std::string &vehicle, const Vec3 &start,
                              const std::vector<Vec3> &goals, const std::vector<std::vector<Vec3>> &viaPointsPerLeg,
                              const PlanRequest &settings, const StopCondition &stop = StopCondition{});

/** @brief The header line of global_path.csv: "vehicle,leg,index,x,y,z". */
inline constexpr const char *kGlobalPathCsvHeader = "vehicle,leg,index,x,y,z";

/** @brief Writes the rows of @p plans (no header): one per waypoint of every usable leg. */
void writeGlobalPathRows(std::ostream &out, const std::vector<LegPlan> &plans);

} // namespace auvplan::global
