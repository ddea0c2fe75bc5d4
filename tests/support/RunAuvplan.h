#pragma once
/**
 * @file RunAuvplan.h
 * @brief For tests that call the `auvplan` binary the way users and batch schedulers do:
 *        run it through the shell, collect stdout and stderr, return the exit status.
 */

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace auvplan::test
{
/** @brief What a run of the binary gave. */
struct Outcome
{
    int status{-1};     ///< exit status; -1 when it did not run or ended on a signal
    std::string output; ///< stdout and stderr
};

/**
 * @brief Runs `BUILD/auvplan ARGUMENTS 2>&1` through the shell; @p environment (for example
 *        `AUVPLAN_PYTHON=/nowhere`) goes before the command.
 */
inline Outcome runAuvplan(const std::string &arguments, const std::string &environment = "")
{
    const std::string command = environment + " " + std::string(AUVPLAN_BINARY_DIR) + "/auvplan " + arguments + " 2>&1";
    Outcome out;
    FILE *pipe = popen(command.c_str(), "r");
    if (!pipe)
        return out;
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe))
        out.output += buffer.data();
    const int raw = pclose(pipe);
    out.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return out;
}
} // namespace auvplan::test
