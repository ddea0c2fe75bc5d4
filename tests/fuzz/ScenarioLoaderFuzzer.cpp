// libFuzzer target for the scenario loader (built with -DAUVPLAN_FUZZ=ON and clang, see
// scripts/fuzz.sh). Any input must give either a scenario or errors naming the file, never a
// crash, a sanitizer report or a hang; a scenario that loads must write back (ScenarioWriter)
// to a file that loads again to the same file text.
#include "scenario/ScenarioLoader.h"
#include "scenario/ScenarioWriter.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace
{
/// A broken invariant: print what and abort, so that libFuzzer saves the input.
[[noreturn]] void broken(const char *what, const std::string &detail)
{
    std::fprintf(stderr, "ScenarioLoaderFuzzer: %s\n%s\n", what, detail.c_str());
    std::fflush(stderr);
    __builtin_trap();
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
    using namespace auvplan::mission;
    const std::string text(reinterpret_cast<const char *>(data), size);
    const LoadResult loaded = loadScenarioText(text, "fuzz.yaml");
    if (loaded.scenario.has_value() == !loaded.errors.empty())
        broken("a load result must have a scenario or errors, not both or neither", loaded.errorText());
    for (const ScenarioError &e : loaded.errors)
        if (e.file != "fuzz.yaml" || e.line < 0 || e.message.empty())
            broken("an error must name the file, a line >= 0 and say something", e.str());
    if (!loaded.ok())
        return 0;
    std::string written;
    try
    {
        written = writeScenarioText(*loaded.scenario);
    }
    catch (const std::exception &e)
    {
        broken("a loaded scenario could not be written", e.what());
    }
    const LoadResult again = loadScenarioText(written, "fuzz-written.yaml");
    if (!again.ok())
        broken("a written scenario does not load", again.errorText() + "\n--- written:\n" + written);
    if (writeScenarioText(*again.scenario) != written)
        broken("writing a scenario read back gives another text", written);
    return 0;
}
