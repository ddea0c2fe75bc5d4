#include "python/ScenarioInput.h"

#include "scenario/DefaultScenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>
#include <utility>

namespace py = pybind11;

namespace auvplan::python
{
namespace
{
PyObject *scenarioErrorType = nullptr; // auvplan.ScenarioError, owned by the module

/** @brief A value of the dict that cannot be written as YAML: becomes a ScenarioError at @p key. */
struct UnsupportedValue : std::runtime_error
{
    UnsupportedValue(std::string keyPath, const std::string &what)
      : std::runtime_error(what)
      , key(std::move(keyPath))
    {
    }
    std::string key;
};

constexpr int kMaxDepth = 32; // the loader's own limit (LoaderLimits::maxDepth)

std::string child(const std::string &key, const std::string &name)
{
    return key.empty() ? name : key + "." + name;
}

/** @brief Writes @p value at @p key into @p out (recursively). */
void emit(YAML::Emitter &out, py::handle value, const std::string &key, int depth)
{
    if (depth > kMaxDepth)
        throw UnsupportedValue(key, "nesting is deeper than 32 levels; refusing it");
    // numpy arrays and scalars (and anything else with tolist()/item()) as their Python values.
    if (!py::isinstance<py::str>(value) && !py::isinstance<py::bytes>(value) && !py::isinstance<py::dict>(value) &&
        !py::isinstance<py::list>(value) && !py::isinstance<py::tuple>(value) && !py::isinstance<py::bool_>(value) &&
        !py::isinstance<py::int_>(value) && !py::isinstance<py::float_>(value) && !value.is_none())
    {
        if (py::hasattr(value, "tolist"))
            return emit(out, value.attr("tolist")(), key, depth);
        if (py::hasattr(value, "item"))
            return emit(out, value.attr("item")(), key, depth);
    }
    if (value.is_none())
        out << YAML::Null;
    else if (py::isinstance<py::bool_>(value)) // before int: bool is an int in Python
        out << (value.cast<bool>() ? "true" : "false");
    else if (py::isinstance<py::int_>(value))
        out << py::str(value).cast<std::string>();
    else if (py::isinstance<py::float_>(value))
    {
        const double x = value.cast<double>();
        if (std::isnan(x))
            out << ".nan";
        else if (std::isinf(x))
            out << (x > 0 ? ".inf" : "-.inf");
        else
            out << py::repr(value).cast<std::string>(); // the shortest text that reads back the same
    }
    else if (py::isinstance<py::str>(value))
        out << YAML::DoubleQuoted << value.cast<std::string>();
    else if (py::isinstance<py::dict>(value))
    {
        out << YAML::BeginMap;
        for (const auto &[k, v] : value.cast<py::dict>())
        {
            if (!py::isinstance<py::str>(k))
                throw UnsupportedValue(key, "has a key that is not a str: " + py::repr(k).cast<std::string>());
            const std::string name = k.cast<std::string>();
            out << YAML::Key << name << YAML::Value;
            emit(out, v, child(key, name), depth + 1);
        }
        out << YAML::EndMap;
    }
    else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value))
    {
        // A list of scalars (a point, a bound) on one line, as a person writes it.
        bool scalars = true;
        for (const py::handle item : value)
            scalars = scalars && !py::isinstance<py::dict>(item) && !py::isinstance<py::list>(item) &&
                      !py::isinstance<py::tuple>(item) &&
                      !(py::hasattr(item, "shape") && py::len(item.attr("shape")) > 0);
        if (scalars)
            out << YAML::Flow;
        out << YAML::BeginSeq;
        std::size_t i = 0;
        for (const py::handle item : value)
            emit(out, item, key + "[" + std::to_string(i++) + "]", depth + 1);
        out << YAML::EndSeq;
    }
    else
        throw UnsupportedValue(key, "must be a dict, list, str, number, bool or None, got " +
                                        py::str(py::type::of(value).attr("__name__")).cast<std::string>());
}
} // namespace

void defineScenarioError(py::module_ &module)
{
    // Never freed: the module holds the type, and a static's destructor would run after Python's end.
    auto *type = new py::exception<std::runtime_error>(module, "ScenarioError", PyExc_ValueError);
    type->attr("__doc__") = "A scenario that does not load: str(e) is every problem as `file:line: key message` "
                            "(`<dict>: key message` for a dict), one per line; e.errors lists them as dicts "
                            "(file, line, key, message).";
    scenarioErrorType = type->ptr();
}

mission::LoadResult loadScenario(const py::handle &scenario)
{
    if (scenario.is_none())
        return mission::loadScenarioText(mission::defaultScenarioText(), mission::kDefaultScenarioSource);
    if (py::isinstance<py::dict>(scenario))
    {
        YAML::Emitter out;
        try
        {
            emit(out, scenario, "", 0);
        }
        catch (const UnsupportedValue &e)
        {
            mission::LoadResult result;
            result.errors.push_back({kDictSource, 0, e.key, e.what()});
            return result;
        }
        mission::LoadResult result;
        {
            const std::string text = std::string(out.c_str()) + "\n";
            py::gil_scoped_release release; // the loader builds the world: no Python in it
            result = mission::loadScenarioText(text, kDictSource);
        }
        for (mission::ScenarioError &e : result.errors)
            e.line = 0; // lines of the generated text: the key says where
        return result;
    }
    const std::string path = py::str(py::module_::import("os").attr("fsdecode")(scenario)).cast<std::string>();
    py::gil_scoped_release release;
    return mission::loadScenarioFile(path);
}

void raiseScenarioError(const mission::LoadResult &result)
{
    std::string message = result.errorText();
    if (!message.empty() && message.back() == '\n')
        message.pop_back();
    if (message.empty())
        message = "the scenario did not load";
    py::list errors;
    for (const mission::ScenarioError &e : result.errors)
    {
        py::dict d;
        d["file"] = e.file;
        d["line"] = e.line;
        d["key"] = e.key;
        d["message"] = e.message;
        errors.append(d);
    }
    py::object error = py::reinterpret_borrow<py::object>(scenarioErrorType)(message);
    error.attr("errors") = errors;
    PyErr_SetObject(scenarioErrorType, error.ptr());
    throw py::error_already_set();
}

mission::Scenario loadScenarioOrRaise(const py::handle &scenario)
{
    mission::LoadResult loaded = loadScenario(scenario);
    if (!loaded.ok())
        raiseScenarioError(loaded);
    return std::move(*loaded.scenario);
}

} // namespace auvplan::python
