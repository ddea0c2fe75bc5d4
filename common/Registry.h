#pragma once
/**
 * @file Registry.h
 * @brief Name -> factory, for both kinds of planner (global::PlannerRegistry and
 *        local::LocalPlannerRegistry are this template): thread-safe, a name registered once,
 *        unknown names answered with the known ones ("did you mean"), and what a planner can
 *        do declared at registration (Capability), never inferred from its name.
 *
 * The process-wide registries, with every built-in planner, are made at one composition
 * point: planners/Planners.h.
 */

#include "common/PlannerOptions.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace auvplan
{
/** @brief What a registered planner does; a bit set (Capabilities). */
enum class Capability : unsigned
{
    None = 0,
    FollowsViaPoints = 1u << 0, ///< flies the route it is given (PlanRequest::viaPoints) instead of finding one
    Optimising = 1u << 1,       ///< improves a cost (path length, the NMPC objective), not only feasibility
    Sampling = 1u << 2,         ///< random choices, seeded (PlanRequest::seed)
};

/** @brief A set of Capability flags. */
class Capabilities
{
public:
    constexpr Capabilities() = default;
    constexpr Capabilities(Capability c) // NOLINT(google-explicit-constructor): a flag is a set of one
      : bits_(static_cast<unsigned>(c))
    {
    }
    constexpr Capabilities operator|(Capabilities other) const { return Capabilities(bits_ | other.bits_); }
    constexpr bool has(Capability c) const { return (bits_ & static_cast<unsigned>(c)) != 0; }
    constexpr bool operator==(Capabilities other) const { return bits_ == other.bits_; }

private:
    constexpr explicit Capabilities(unsigned bits)
      : bits_(bits)
    {
    }
    unsigned bits_{0};
};

constexpr Capabilities operator|(Capability a, Capability b)
{
    return Capabilities(a) | Capabilities(b);
}

/** @brief Name -> Factory (a std::function making a planner). Thread-safe. */
template <class Factory> class Registry
{
public:
    /** @brief One registered planner. */
    struct Entry
    {
        std::string name;
        std::string description;
        Factory factory;
        Capabilities capabilities;
        /** Checks the planner's own options (PlannerOptions.h); empty: it takes none. */
        std::function<std::vector<OptionProblem>(const PlannerOptions &)> checkOptions;
    };

    /** @brief An empty registry; @p kind names its planners in messages ("global planner"). */
    explicit Registry(std::string kind)
      : kind_(std::move(kind))
    {
    }
    Registry(const Registry &) = delete;
    Registry &operator=(const Registry &) = delete;

    /**
     * @brief Registers @p factory under @p name.
     * @throws std::invalid_argument when the name is empty or taken, or the factory is empty.
     */
    void add(const std::string &name, Factory factory, const std::string &description = {},
             Capabilities capabilities = {},
             std::function<std::vector<OptionProblem>(const PlannerOptions &)> checkOptions = {})
    {
        if (name.empty())
            throw std::invalid_argument("Registry::add: the " + kind_ + " name must not be empty");
        if (!factory)
            throw std::invalid_argument("Registry::add: the factory for " + kind_ + " '" + name + "' is empty");
        std::lock_guard<std::mutex> lock(mutex_);
        if (entries_.count(name) != 0)
            throw std::invalid_argument("Registry::add: a " + kind_ + " named '" + name + "' is already registered");
        entries_.emplace(name, Entry{name, description, std::move(factory), capabilities, std::move(checkOptions)});
    }

    /** @brief What is wrong with @p options for planner @p name (which must be registered): its
     *         own check, or, for a planner that takes no options, every key given. */
    std::vector<OptionProblem> optionProblems(const std::string &name, const PlannerOptions &options) const
    {
        std::function<std::vector<OptionProblem>(const PlannerOptions &)> check;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            const auto found = entries_.find(name);
            if (found != entries_.end())
                check = found->second.checkOptions;
        }
        if (check)
            return check(options);
        std::vector<OptionProblem> problems;
        for (const auto &[key, value] : options)
            problems.push_back({key, "unknown option: " + kind_ + " '" + name + "' takes none"});
        return problems;
    }

    /** @brief True when @p name is registered (exact, case-sensitive). */
    bool has(const std::string &name) const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return entries_.count(name) != 0;
    }

    /** @brief The registered names, sorted. */
    std::vector<std::string> names() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        std::vector<std::string> result;
        result.reserve(entries_.size());
        for (const auto &[name, entry] : entries_)
            result.push_back(name);
        return result;
    }

    /** @brief Every entry, sorted by name. */
    std::vector<Entry> entries() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        std::vector<Entry> result;
        result.reserve(entries_.size());
        for (const auto &[name, entry] : entries_)
            result.push_back(entry);
        return result;
    }

    /** @brief The description given at registration ("" when unknown). */
    std::string description(const std::string &name) const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        const auto found = entries_.find(name);
        return found == entries_.end() ? std::string{} : found->second.description;
    }

    /** @brief What @p name declared it can do (none when unknown). */
    Capabilities capabilities(const std::string &name) const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        const auto found = entries_.find(name);
        return found == entries_.end() ? Capabilities{} : found->second.capabilities;
    }

    /** @brief "unknown global planner 'rrtstar' (did you mean 'RRTstar'?); known planners: ABITstar, ...". */
    std::string unknownNameMessage(const std::string &name) const
    {
        const std::vector<std::string> known = names();
        std::string message = "unknown " + kind_ + " '" + name + "'";
        const std::string lowered = lowerCase(name);
        for (const auto &candidate : known)
        {
            if (lowerCase(candidate) == lowered)
            {
                message += " (did you mean '" + candidate + "'?)";
                break;
            }
        }
        message += "; known planners: " + knownNames();
        return message;
    }

    /** @brief "ABITstar, AITstar, ..." ("(none)" when empty). */
    std::string knownNames() const
    {
        const std::vector<std::string> known = names();
        std::string text;
        for (std::size_t i = 0; i < known.size(); ++i)
            text += (i == 0 ? "" : ", ") + known[i];
        return known.empty() ? "(none)" : text;
    }

protected:
    /** @brief The factory of @p name, copied out of the lock (a factory may use the registry);
     *         empty when unknown, then @p error (if given) receives unknownNameMessage(). */
    Factory factoryOf(const std::string &name, std::string *error) const
    {
        Factory factory;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            const auto found = entries_.find(name);
            if (found != entries_.end())
                factory = found->second.factory;
        }
        if (!factory && error)
            *error = unknownNameMessage(name);
        return factory;
    }

private:
    static std::string lowerCase(std::string text)
    {
        std::transform(text.begin(), text.end(), text.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        return text;
    }

    std::string kind_;
    mutable std::mutex mutex_;
    std::map<std::string, Entry> entries_;
};

} // namespace auvplan
