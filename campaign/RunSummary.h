#pragma once
/**
 * @file RunSummary.h
 * @brief What a finished `auvplan run` says about its scenario, as a campaign Row: the goals,
 *        collisions, clearances and points of interest of its summary.json, and the class of
 *        every failure (sim/FailureReason.h).
 */

#include "campaign/CampaignStatistics.h"

#include <filesystem>

namespace auvplan::campaign
{
/**
 * @brief Reads RUN_DIR/summary.json of the run in @p runDir into @p row (which holds the
 *        index, seed, file and exit status): vehicles, goals, collisions, clearance, duration,
 *        fallbacks, replans, points of interest, and the failures by class with the first one
 *        as the row's reason (a collision always first). A missing or unreadable summary is a
 *        "crash" of all row.goalsTotal goals.
 *
 * The classes are the typed codes the run wrote (goals[].reason_code, failure_reason; see
 * sim/FailureReason.h), never its words; a failure without a known code counts as
 * "unexplained".
 */
void readRunSummary(const std::filesystem::path &runDir, Row &row);

} // namespace auvplan::campaign
