/**
 * @file main.cpp
 * @brief The `auvplan` command line: run missions, check scenario files, and more.
 */
#include "apps/Commands.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>

int main(int argc, char **argv)
{
    CLI::App app{"auvplan: path planning for autonomous underwater vehicles in fish farms", "auvplan"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "auvplan " AUVPLAN_VERSION);
    int exitCode = auvplan::apps::kExitSuccess;
    auvplan::apps::addRunCommand(app, exitCode);
    auvplan::apps::addCheckCommand(app, exitCode);
    auvplan::apps::addBenchCommand(app, exitCode);
    auvplan::apps::addPlotCommand(app, exitCode);
    auvplan::apps::addCampaignCommand(app, exitCode);
    try
    {
        app.parse(argc, argv);
    }
    catch (const CLI::CallForHelp &e)
    {
        return app.exit(e);
    }
    catch (const CLI::CallForAllHelp &e)
    {
        return app.exit(e);
    }
    catch (const CLI::CallForVersion &e)
    {
        return app.exit(e);
    }
    catch (const CLI::ParseError &e)
    {
        app.exit(e);
        return auvplan::apps::kExitInvalidInput;
    }
    catch (const std::exception &e)
    {
        fmt::print(stderr, "auvplan: error: {}\n", e.what());
        return auvplan::apps::kExitInvalidInput;
    }
    return exitCode;
}
