#pragma once
/**
 * @file CampaignDirectory.h
 * @brief The files of a campaign directory and what a campaign or a merge gives back.
 *
 * A campaign directory holds campaign.csv (a row per scenario), results.jsonl (the same rows
 * as JSON, what a merge reads), summary.json, scenarios/random_<seed>.yaml (every generated
 * scenario), failures/random_<seed>.yaml (every failing one) with failures/replay.sh, and
 * runs/random_<seed>/ (the run files of failing scenarios). Each file is written whole to a
 * temporary and renamed, so a reader never sees half a file; the campaign rewrites them after
 * every run, so an interrupted campaign leaves what it did.
 */

#include "campaign/CampaignStatistics.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace auvplan::campaign
{
/** @brief How a campaign or a merge ended. */
enum class CampaignStatus
{
    TargetsMet,    ///< the directory is written and the summary's targets are met
    TargetsMissed, ///< the directory is written and some target is not met
    Failed,        ///< invalid options or input, or the directory could not be written
};

/** @brief What a campaign or a merge gives back. */
struct CampaignResult
{
    CampaignStatus status{CampaignStatus::Failed};
    std::string error;         ///< what went wrong, when Failed (without a program prefix)
    std::vector<Row> rows;     ///< by index
    nlohmann::json summary;    ///< summaryOf(rows): summary.json but for its date (null when Failed)
    std::filesystem::path dir; ///< the campaign directory
};

/**
 * @brief Writes @p text to @p path through PATH.tmp and a rename, so @p path is either the old
 *        file or the new one, whole. Returns an empty string on success, else what could not
 *        be written (then @p path is unchanged).
 */
std::string writeFileAtomically(const std::filesystem::path &path, const std::string &text);

/**
 * @brief Writes campaign.csv, results.jsonl, summary.json and failures/replay.sh of @p dir
 *        (which must hold failures/) from @p rows, in the order of their index. Returns an
 *        empty string on success, else the first file that could not be written.
 */
std::string writeCampaignFiles(const std::filesystem::path &dir, std::vector<Row> rows, const CampaignInfo &info);

/**
 * @brief The result of a campaign directory @p dir just written from @p rows: TargetsMet or
 *        TargetsMissed as summaryOf() says, the rows by index and their summary.
 */
CampaignResult writtenCampaign(const std::filesystem::path &dir, std::vector<Row> rows, const CampaignInfo &info);

/** @brief A Failed result saying @p error. */
CampaignResult failedCampaign(std::string error);

} // namespace auvplan::campaign
