#pragma once
/**
 * @file PlannerOptions.h
 * @brief A planner's own options as a scenario gives them (`planner.local.options`): names and
 *        scalar values as written. Each planner reads them into its own options struct with an
 *        OptionReader, which checks every value and reports what is wrong by key (unknown keys
 *        included), so that the loader can say `file:line: planner.local.options.KEY`.
 */

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace auvplan
{
/** @brief Name -> value as written ("4", "0.5", "true"). */
using PlannerOptions = std::map<std::string, std::string>;

/** @brief What is wrong with one option. */
struct OptionProblem
{
    std::string key;
    std::string message;
};

/** @brief Reads typed values out of PlannerOptions, collecting problems. */
class OptionReader
{
public:
    explicit OptionReader(const PlannerOptions &options)
      : options_(options)
    {
    }

    /** @brief @p target = the value of @p key when given; it must be a finite number in [least, most]. */
    void number(const std::string &key, double &target, double least, double most)
    {
        const std::string *text = find(key);
        if (!text)
            return;
        char *end = nullptr;
        const double value = std::strtod(text->c_str(), &end);
        if (end == text->c_str() || *end != '\0' || !std::isfinite(value))
            problem(key, "must be a number, got '" + *text + "'");
        else if (value < least || value > most)
            problem(key, "must be in [" + shortest(least) + ", " + shortest(most) + "], got " + *text);
        else
            target = value;
    }

    /** @brief @p target = the value of @p key when given; it must be an integer >= @p least. */
    void integer(const std::string &key, int &target, int least)
    {
        const std::string *text = find(key);
        if (!text)
            return;
        char *end = nullptr;
        const long value = std::strtol(text->c_str(), &end, 10);
        if (end == text->c_str() || *end != '\0' || value > 1000000)
            problem(key, "must be an integer, got '" + *text + "'");
        else if (value < least)
            problem(key, "must be >= " + std::to_string(least) + ", got " + *text);
        else
            target = static_cast<int>(value);
    }

    /** @brief @p target = the value of @p key when given; it must be true or false. */
    void boolean(const std::string &key, bool &target)
    {
        const std::string *text = find(key);
        if (!text)
            return;
        if (*text == "true")
            target = true;
        else if (*text == "false")
            target = false;
        else
            problem(key, "must be true or false, got '" + *text + "'");
    }

    /** @brief Every problem found, every key nobody read ("unknown option; known: ..."),
     *         and, when the keys alone were fine, @p wholeProblem (the options struct's own
     *         validate(), for what only the values together say), into @p out when given. */
    void finish(std::vector<OptionProblem> *out, const std::string &wholeProblem = {})
    {
        std::vector<OptionProblem> found = finish();
        if (found.empty() && !wholeProblem.empty())
            found.push_back({"", wholeProblem});
        if (out)
            *out = std::move(found);
    }

    /** @brief Every problem found, and every key nobody read ("unknown option; known: ..."). */
    std::vector<OptionProblem> finish()
    {
        std::string known;
        for (const std::string &k : asked_)
            known += (known.empty() ? "" : ", ") + k;
        for (const auto &[key, value] : options_)
            if (!asked_.count(key))
                problem(key, "unknown option; known: " + (known.empty() ? std::string("(none)") : known));
        return problems_;
    }

private:
    const std::string *find(const std::string &key)
    {
        asked_.insert(key);
        const auto found = options_.find(key);
        return found == options_.end() ? nullptr : &found->second;
    }

    void problem(const std::string &key, std::string message) { problems_.push_back({key, std::move(message)}); }

    static std::string shortest(double value)
    {
        if (std::isinf(value))
            return value > 0 ? "inf" : "-inf";
        std::string text = std::to_string(value);
        text.erase(text.find_last_not_of('0') + 1);
        if (!text.empty() && text.back() == '.')
            text.pop_back();
        return text;
    }

    const PlannerOptions &options_;
    std::set<std::string> asked_;
    std::vector<OptionProblem> problems_;
};

/** @brief The registry's check for a planner whose options struct @p Options has
 *         `static Options read(const PlannerOptions &, std::vector<OptionProblem> *)`. */
template <class Options> std::vector<OptionProblem> optionProblemsOf(const PlannerOptions &given)
{
    std::vector<OptionProblem> problems;
    Options::read(given, &problems);
    return problems;
}

} // namespace auvplan
