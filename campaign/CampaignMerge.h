#pragma once
/**
 * @file CampaignMerge.h
 * @brief Merging the directories of campaign shards into one (`auvplan campaign merge`).
 */

#include "campaign/CampaignDirectory.h"

#include <string>
#include <vector>

namespace auvplan::campaign
{
/**
 * @brief Merges the campaign directories @p dirs (one per shard) into the campaign directory
 *        @p out: their rows (results.jsonl), scenarios, failures and kept runs, and the union
 *        of their seeds and shards in a new summary.
 * @return TargetsMet or TargetsMissed with the merged rows and summary; Failed when @p out is
 *         empty or cannot be written, a directory is not a campaign directory (no readable
 *         summary.json, a bad results.jsonl line) or a seed is in more than one part.
 */
CampaignResult mergeCampaigns(const std::vector<std::string> &dirs, const std::string &out);

} // namespace auvplan::campaign
