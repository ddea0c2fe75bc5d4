#pragma once
/**
 * @file LegPlanning.h
 * @brief The record of one global planner call for a leg of a multi-goal mission: what was
 *        asked and what came back (the mission keeps one per call; `global_path.csv` and
 *        `global_replans.csv` are written from the routes flown, report/RunOutput.cpp).
 */

#include "global/GlobalPlanner.h"

#include <cstddef>
#include <string>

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

} // namespace auvplan::global
