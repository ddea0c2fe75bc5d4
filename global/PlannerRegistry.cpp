#include "global/PlannerRegistry.h"

#include "global/OmplPlanners.h"
#include "global/WaypointPlanner.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace auvplan::global
{
namespace
{
std::string lowerCase(std::string text)
{
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}
} // namespace

PlannerRegistry &PlannerRegistry::instance()
{
    // Registered here, explicitly: registration from static initialisers in a static library
    // is dropped by the linker when nothing else references the object file.
    static PlannerRegistry *registry = []
    {
        auto *created = new PlannerRegistry; // never destroyed: usable during static destruction
        registerBuiltinPlanners(*created);
        return created;
    }();
    return *registry;
}

void PlannerRegistry::add(const std::string &name, PlannerFactory factory, const std::string &description)
{
    if (name.empty())
        throw std::invalid_argument("PlannerRegistry::add: the planner name must not be empty");
    if (!factory)
        throw std::invalid_argument("PlannerRegistry::add: the factory for '" + name + "' is empty");
    std::lock_guard<std::mutex> lock(mutex_);
    if (entries_.count(name) != 0)
        throw std::invalid_argument("PlannerRegistry::add: a global planner named '" + name +
                                    "' is already registered");
    entries_.emplace(name, Entry{name, description, std::move(factory)});
}

bool PlannerRegistry::has(const std::string &name) const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_.count(name) != 0;
}

std::unique_ptr<GlobalPlanner> PlannerRegistry::create(const std::string &name, const environment::WorldPtr &world,
                                                       std::string *error) const
{
    if (!world)
        throw std::invalid_argument("PlannerRegistry::create: the world must not be null");
    PlannerFactory factory;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        const auto found = entries_.find(name);
        if (found != entries_.end())
            factory = found->second.factory;
    }
    if (!factory)
    {
        if (error)
            *error = unknownNameMessage(name);
        return nullptr;
    }
    return factory(world); // outside the lock: a factory may use the registry
}

std::vector<std::string> PlannerRegistry::names() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> result;
    result.reserve(entries_.size());
    for (const auto &[name, entry] : entries_)
        result.push_back(name);
    return result;
}

std::vector<PlannerRegistry::Entry> PlannerRegistry::entries() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Entry> result;
    result.reserve(entries_.size());
    for (const auto &[name, entry] : entries_)
        result.push_back(entry);
    return result;
}

std::string PlannerRegistry::description(const std::string &name) const
{
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = entries_.find(name);
    return found == entries_.end() ? std::string{} : found->second.description;
}

std::string PlannerRegistry::unknownNameMessage(const std::string &name) const
{
    const std::vector<std::string> known = names();
    std::string message = "unknown global planner '" + name + "'";
    const std::string lowered = lowerCase(name);
    for (const auto &candidate : known)
    {
        if (lowerCase(candidate) == lowered)
        {
            message += " (did you mean '" + candidate + "'?)";
            break;
        }
    }
    message += "; known planners: ";
    for (std::size_t i = 0; i < known.size(); ++i)
        message += (i == 0 ? "" : ", ") + known[i];
    if (known.empty())
        message += "(none)";
    return message;
}

void registerBuiltinPlanners(PlannerRegistry &registry)
{
    registerOmplPlanners(registry);
    registry.add(
        WaypointPlanner::kName,
        [](const environment::WorldPtr &world) { return std::make_unique<WaypointPlanner>(world); },
        "the given route start -> request.viaPoints -> goal, checked segment by segment, resampled at the step");
}

} // namespace auvplan::global
