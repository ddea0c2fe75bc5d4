#pragma once
/**
 * @file Commands.h
 * @brief The subcommands of the `auvplan` command line. Each adds itself to the CLI11
 *        app and, when chosen, stores its exit status in @p exitCode.
 *
 * Exit status (docs/scenario-format.md): 0 success, 1 mission failed, 2 invalid input or usage.
 */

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

}  // namespace auvplan::apps
