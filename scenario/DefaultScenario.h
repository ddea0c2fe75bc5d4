#pragma once
/**
 * @file DefaultScenario.h
 * @brief The built-in default mission of `auvplan run` (scenarios/default_inspection.yaml,
 *        compiled in at build time).
 */

#include <string>

namespace auvplan::mission
{
/** @brief The text of scenarios/default_inspection.yaml. */
const std::string &defaultScenarioText();

/** @brief The name messages use for it. */
inline constexpr const char *kDefaultScenarioSource = "<built-in scenarios/default_inspection.yaml>";

} // namespace auvplan::mission
