#pragma once
/**
 * @file ScenarioLoader.h
 * @brief Reads and checks scenario files (format auvplan-scenario/1).
 *
 * Every rule of docs/scenario-format.md is checked. Each problem becomes a
 * ScenarioError naming the file, the line and the key, e.g.
 * `scenarios/x.yaml:14: world.obstacles[2].sphere.radius must be > 0, got -1`.
 * Hostile input (files over 1 MiB, nesting deeper than 32, alias bombs) is refused.
 */

#include "scenario/Scenario.h"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace auvplan::mission
{
/** @brief One problem found in a scenario file. */
struct ScenarioError
{
    std::string file;
    int line{0};     ///< 1-based; 0 when the problem is about the whole file
    std::string key; ///< dotted key path, e.g. "world.obstacles[2].sphere.radius"; may be empty
    std::string message;

    /** @brief "file:line: key message" (the form the command line prints). */
    std::string str() const;
};

/** @brief The outcome of loading: a scenario, or the errors that stop it. */
struct LoadResult
{
    std::optional<Scenario> scenario;
    std::vector<ScenarioError> errors;

    bool ok() const { return scenario.has_value() && errors.empty(); }
    /** @brief Every error, one per line. */
    std::string errorText() const;
};

/** @brief Limits applied to input before and while parsing. */
struct LoaderLimits
{
    std::size_t maxFileBytes{1u << 20}; ///< 1 MiB
    int maxDepth{32};                   ///< nesting of maps and sequences
    std::size_t maxNodes{200000};       ///< nodes visited (guards against alias expansion)
    std::size_t maxErrors{25};          ///< stop collecting after this many
};

/** @brief Load and check a scenario file. */
LoadResult loadScenarioFile(const std::string &path, const LoaderLimits &limits = {});

/** @brief Load and check a scenario from text; @p displayName is used in messages. */
LoadResult loadScenarioText(const std::string &text, const std::string &displayName, const LoaderLimits &limits = {});

} // namespace auvplan::mission
