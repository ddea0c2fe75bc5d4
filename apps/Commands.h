#pragma once
/**
 * @file Commands.h
 * @brief The subcommands of the `auvplan` command line. Each adds itself to the CLI11
 *        app and, when chosen, stores its exit status in @p exitCode.
 *
 * Exit status (docs/scenario-format.md): 0 success, 1 mission failed, 2 invalid input or usage.
 */

#include <string>

namespace CLI
{
class App;
}

namespace auvplan::apps
{
inline constexpr int kExitSuccess = 0;
inline constexpr int kExitMissionFailed = 1;
inline constexpr int kExitInvalidInput = 2;

void addCheckCommand(CLI::App &app, int &exitCode);
void addRunCommand(CLI::App &app, int &exitCode);
void addBenchCommand(CLI::App &app, int &exitCode);
void addPlotCommand(CLI::App &app, int &exitCode);
void addCampaignCommand(CLI::App &app, int &exitCode);

/**
 * @brief Writes the figures of a run directory into RUN_DIR/figures/ and, when @p replay,
 *        its 3-D replay RUN_DIR/replay.html (`auvplan plot`, `auvplan run --plot`).
 * @param scenarioFile the scenario to draw; empty: RUN_DIR/scenario.yaml.
 * @param quiet print nothing but errors (otherwise: where the figures and the replay are).
 * @return kExitSuccess, or kExitInvalidInput with a message on stderr (not a run directory,
 *         python3 or matplotlib missing, no replay bundle).
 */
int plotRunDirectory(const std::string &runDir, const std::string &scenarioFile, bool replay, bool quiet = false);

} // namespace auvplan::apps
