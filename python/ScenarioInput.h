#pragma once
/**
 * @file ScenarioInput.h
 * @brief A scenario from Python: a file path (str or os.PathLike), a dict, or None (the
 *        built-in mission), loaded by the scenario library's loader; its problems raised as
 *        auvplan.ScenarioError.
 *
 * A dict is written as YAML text (every str value double-quoted, numbers and booleans plain,
 * None as null, numpy scalars and arrays as their Python values) and loaded with
 * mission::loadScenarioText(); so a dict gets exactly a file's checks, and the run's
 * scenario.yaml is that text. The line numbers of that text mean nothing to the caller: a
 * dict's errors name the key and "<dict>" instead of file:line ("<dict>: vehicles[0].radius
 * must be > 0, got -1").
 */

#include "scenario/ScenarioLoader.h"

#include <pybind11/pybind11.h>
#include <string>

namespace auvplan::python
{
/** @brief "<dict>", the source name of a scenario given as a dict. */
inline constexpr const char *kDictSource = "<dict>";

/** @brief Creates auvplan.ScenarioError (a ValueError) in @p module; once, at import. */
void defineScenarioError(pybind11::module_ &module);

/** @brief Loads @p scenario (path, dict or None); never raises (the errors are in the result). */
mission::LoadResult loadScenario(const pybind11::handle &scenario);

/** @brief Raises auvplan.ScenarioError for a result that is not ok: the message is every
 *         error's "file:line: key message", one per line; `errors` lists them as dicts
 *         (file, line, key, message). */
[[noreturn]] void raiseScenarioError(const mission::LoadResult &result);

/** @brief loadScenario(), raising auvplan.ScenarioError unless it is ok. */
mission::Scenario loadScenarioOrRaise(const pybind11::handle &scenario);

} // namespace auvplan::python
