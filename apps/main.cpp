/**
 * @file main.cpp
 * @brief The `auvplan` command line: run missions, check scenario files, and more.
 */
#include "apps/Commands.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace
{
/// MUMPS (under Ipopt) allocates its factorisation's work space and frees it again at every
/// Ipopt iteration. With glibc's default thresholds each free gives the top of the heap back to
/// the system (brk) and the next factorisation takes it again, page by fresh page: on the
/// built-in mission flown by a REMUS 100 a fifth of the run's time (docs/benchmarks.md, "Memory
/// given back"). Keep up to 256 MB of freed memory for reuse, and serve allocations below 32 MB
/// (the ceiling of glibc's own adaptive threshold) from the heap. The process's peak stays about
/// the same; results do not depend on it. It overrides GLIBC_TUNABLES' malloc thresholds.
void keepFreedMemoryForReuse()
{
#ifdef __GLIBC__
    mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024); // a failure leaves glibc's default: only slower
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
#endif
}
} // namespace

int main(int argc, char **argv)
{
    keepFreedMemoryForReuse();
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
