/**
 * @file CampaignDirectory.cpp
 * @brief Writing the files of a campaign directory.
 */
#include "campaign/CampaignDirectory.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <utility>

namespace auvplan::campaign
{
namespace fs = std::filesystem;

namespace
{
void sortByIndex(std::vector<Row> &rows)
{
    std::sort(rows.begin(), rows.end(), [](const Row &a, const Row &b) { return a.index < b.index; });
}
} // namespace

std::string writeFileAtomically(const fs::path &path, const std::string &text)
{
    const fs::path temporary = path.string() + ".tmp";
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        out << text;
        if (!out)
            return fmt::format("cannot write {}: {}", temporary.string(), std::strerror(errno));
    }
    std::error_code ec;
    fs::rename(temporary, path, ec); // readers never see half a file
    return ec ? fmt::format("cannot write {}: {}", path.string(), ec.message()) : "";
}

std::string writeCampaignFiles(const fs::path &dir, std::vector<Row> rows, const CampaignInfo &info)
{
    sortByIndex(rows);
    std::string jsonl;
    for (const Row &r : rows)
        jsonl += r.toJson().dump() + "\n";
    for (const auto &[name, text] : std::vector<std::pair<fs::path, std::string>>{
             {dir / "campaign.csv", csvOf(rows)},
             {dir / "results.jsonl", jsonl},
             {dir / "summary.json", summaryOf(rows, info, dir.string()).dump(2) + "\n"},
             {dir / "failures" / "replay.sh", replayScript(rows, dir.string(), info)}})
    {
        if (const std::string error = writeFileAtomically(name, text); !error.empty())
            return error;
    }
    return "";
}

CampaignResult writtenCampaign(const fs::path &dir, std::vector<Row> rows, const CampaignInfo &info)
{
    sortByIndex(rows);
    CampaignResult result;
    result.summary = summaryOf(rows, info, dir.string());
    result.status = targetsMet(result.summary) ? CampaignStatus::TargetsMet : CampaignStatus::TargetsMissed;
    result.rows = std::move(rows);
    result.dir = dir;
    return result;
}

CampaignResult failedCampaign(std::string error)
{
    CampaignResult result;
    result.error = std::move(error);
    return result;
}

} // namespace auvplan::campaign
