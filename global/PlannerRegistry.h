#pragma once
/**
 * @file PlannerRegistry.h
 * @brief Global planners chosen by name (a scenario's `planner.global.algorithm`, or
 *        `--global-planner NAME`).
 *
 * The built-in planners (every OMPL planner that fits, see OmplPlanners.h, and "waypoints")
 * are registered when the registry is first used. A user planner needs one line:
 * @code
 * PlannerRegistry::instance().add("straight", [](const WorldPtr &w) { return std::make_unique<Straight>(w); },
 *                                 "straight line or fail");
 * @endcode
 * An OMPL planner allocator is added with addOmpl() from OmplPlannerRegistry.h (the only
 * registry header that brings OMPL in).
 */

#include "global/GlobalPlanner.h"

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace auvplan::global
{
/** @brief Name -> factory of global planners. Thread-safe. */
class PlannerRegistry
{
public:
    /** @brief One registered planner. */
    struct Entry
    {
        std::string name;
        std::string description;
        PlannerFactory factory;
    };

    /** @brief The process-wide registry, with the built-in planners registered. */
    static PlannerRegistry &instance();

    /** @brief An empty registry (tests, or a program that wants its own set). */
    PlannerRegistry() = default;
    PlannerRegistry(const PlannerRegistry &) = delete;
    PlannerRegistry &operator=(const PlannerRegistry &) = delete;

    /**
     * @brief Registers @p factory under @p name.
     * @throws std::invalid_argument when the name is empty or taken, or the factory is empty.
     */
    void add(const std::string &name, PlannerFactory factory, const std::string &description = {});

    /** @brief True when @p name is registered (exact, case-sensitive). */
    bool has(const std::string &name) const;

    /**
     * @brief A new planner @p name for @p world, or nullptr when the name is unknown; then
     *        @p error (if given) receives unknownNameMessage(name).
     * @throws std::invalid_argument when @p world is null.
     */
    std::unique_ptr<GlobalPlanner> create(const std::string &name, const environment::WorldPtr &world,
                                          std::string *error = nullptr) const;

    /** @brief The registered names, sorted. */
    std::vector<std::string> names() const;

    /** @brief Every entry, sorted by name. */
    std::vector<Entry> entries() const;

    /** @brief The description given at registration ("" when unknown). */
    std::string description(const std::string &name) const;

    /**
     * @brief "unknown global planner 'rrtstar' (did you mean 'RRTstar'?); known planners: ABITstar, ...".
     */
    std::string unknownNameMessage(const std::string &name) const;

private:
    mutable std::mutex mutex_;
    std::map<std::string, Entry> entries_;
};

/** @brief Adds the built-in planners (OMPL ones and "waypoints") to @p registry. */
void registerBuiltinPlanners(PlannerRegistry &registry);

} // namespace auvplan::global
