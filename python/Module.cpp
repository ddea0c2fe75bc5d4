/**
 * @file Module.cpp
 * @brief The `auvplan` Python module (README, "Python"): run(), check(), World and its
 *        clearance query, register_global_planner().
 *
 * run() does what `auvplan run` does (apps/RunCommand.cpp) with the same library calls:
 * load the scenario, check the planner overrides against the registries, runMission(),
 * writeRunFiles(); then it reads the files back, so that what it returns is what the files
 * say. The GIL is released while the mission runs; a Python planner takes it for its call.
 */
#include "planners/Planners.h"
#include "python/Convert.h"
#include "python/PythonPlanner.h"
#include "python/ScenarioInput.h"
#include "report/RunOutput.h"
#include "sim/Mission.h"

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace py = pybind11;
namespace fs = std::filesystem;

namespace auvplan::python
{
namespace
{
/** @brief What run() returns (auvplan.RunResult). */
struct RunResult
{
    bool success{false};
    std::string failure;
    std::uint64_t seed{0};
    std::string globalPlanner;
    std::string localPlanner;
    std::vector<std::string> vehicles; ///< index -> name: the vehicle column of the arrays
    py::object summary;                ///< summary.json as a dict
    py::object trajectory;             ///< trajectory.csv: (N, 5) vehicle index, t, x, y, z
    py::object plans;                  ///< plans.csv: (N, 7) vehicle index, cycle, t, index, x, y, z
    py::object globalPath;             ///< global_path.csv: (N, 6) vehicle index, leg, index, x, y, z
    py::object events;                 ///< events.jsonl: a list of dicts
    py::object files;                  ///< every file the run wrote: name (relative to out) -> text
    py::object out;                    ///< the directory the files are in, or None (a temporary one, gone)
};

std::string readText(const fs::path &path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

/** @brief Every regular file under @p dir (none when it does not exist): relative name -> time of
 *         its last write. */
std::map<std::string, fs::file_time_type> listFiles(const fs::path &dir)
{
    std::map<std::string, fs::file_time_type> files;
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        return files;
    for (const fs::directory_entry &entry : fs::recursive_directory_iterator(dir, ec))
        if (entry.is_regular_file(ec))
            files[fs::relative(entry.path(), dir).generic_string()] = entry.last_write_time(ec);
    return files;
}

/** @brief The files under @p dir written since @p before was listed (new, or written again):
 *         relative name -> text. A file a run into the same directory left is not one. */
std::map<std::string, std::string> readWrittenFiles(const fs::path &dir,
                                                    const std::map<std::string, fs::file_time_type> &before)
{
    std::map<std::string, std::string> files;
    for (const auto &[name, written] : listFiles(dir))
    {
        const auto old = before.find(name);
        if (old == before.end() || old->second != written)
            files[name] = readText(dir / name);
    }
    return files;
}

/**
 * @brief A CSV whose first column is a vehicle name as a float64 array (rows, columns): the
 *        vehicle as its index in @p vehicles (a name not yet there is appended), every other
 *        cell as a number (an empty cell as nan). The header is skipped.
 */
py::array_t<double> csvArray(const std::string &text, std::vector<std::string> &vehicles)
{
    std::istringstream in(text);
    std::string line;
    std::getline(in, line); // the header
    std::size_t columns = 1;
    for (const char c : line)
        columns += c == ',' ? 1 : 0;
    std::vector<double> cells;
    std::size_t rows = 0;
    while (std::getline(in, line))
    {
        if (line.empty())
            continue;
        std::istringstream row(line);
        std::string cell;
        std::size_t column = 0;
        while (column < columns && std::getline(row, cell, ','))
        {
            if (column == 0)
            {
                std::size_t index = 0;
                while (index < vehicles.size() && vehicles[index] != cell)
                    ++index;
                if (index == vehicles.size())
                    vehicles.push_back(cell);
                cells.push_back(static_cast<double>(index));
            }
            else
                cells.push_back(cell.empty() ? std::nan("") : std::strtod(cell.c_str(), nullptr));
            ++column;
        }
        for (; column < columns; ++column)
            cells.push_back(std::nan(""));
        ++rows;
    }
    py::array_t<double> array({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(columns)});
    std::copy(cells.begin(), cells.end(), array.mutable_data());
    return array;
}

/** @brief A new empty directory under the system's temporary directory. */
fs::path makeTemporaryDirectory()
{
    std::string pattern = (fs::temp_directory_path() / "auvplan-run-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr)
        throw std::runtime_error("auvplan.run: cannot make a temporary directory in " +
                                 fs::temp_directory_path().string());
    return pattern;
}

/** @brief Removes a temporary directory when it goes out of scope. */
struct TemporaryDirectory
{
    fs::path path;
    ~TemporaryDirectory()
    {
        std::error_code ignored;
        if (!path.empty())
            fs::remove_all(path, ignored);
    }
};

void checkOverride(const char *argument, const std::optional<std::string> &name, bool global,
                   const PlannerOptions &options)
{
    if (!name)
        return;
    const bool known = global ? planners::globalPlanners().has(*name) : planners::localPlanners().has(*name);
    if (!known)
        throw py::value_error(std::string("auvplan.run: ") + argument + ": " +
                              (global ? planners::globalPlanners().unknownNameMessage(*name)
                                      : planners::localPlanners().unknownNameMessage(*name)));
    const std::vector<OptionProblem> problems = global ? planners::globalPlanners().optionProblems(*name, options)
                                                       : planners::localPlanners().optionProblems(*name, options);
    if (!problems.empty())
        throw py::value_error(std::string("auvplan.run: ") + argument + " " + *name + ": planner." +
                              (global ? "global" : "local") + ".options." + problems.front().key + ": " +
                              problems.front().message);
}

RunResult run(const py::object &scenarioArg, std::optional<std::uint64_t> seed, bool deterministic,
              const py::object &outArg, const std::optional<std::string> &globalPlanner,
              const std::optional<std::string> &localPlanner)
{
    const mission::Scenario scenario = loadScenarioOrRaise(scenarioArg);
    checkOverride("global_planner", globalPlanner, true, scenario.planner.global.options);
    checkOverride("local_planner", localPlanner, false, scenario.planner.local.options);

    TemporaryDirectory temporary;
    fs::path out;
    if (outArg.is_none())
        out = temporary.path = makeTemporaryDirectory();
    else
        out = py::str(py::module_::import("os").attr("fsdecode")(outArg)).cast<std::string>();

    mission::MissionOptions options;
    options.seed = seed;
    options.deterministic = deterministic;
    options.globalPlanner = globalPlanner.value_or("");
    options.localPlanner = localPlanner.value_or("");
    const std::map<std::string, fs::file_time_type> before = listFiles(out);
    mission::MissionResult result;
    std::string writeError;
    {
        py::gil_scoped_release release; // a Python planner takes it back for its call
        result = mission::runMission(scenario, options);
        writeError = mission::writeRunFiles(result, scenario, out.string());
    }
    if (!writeError.empty())
    {
        PyErr_SetString(PyExc_OSError, ("auvplan.run: " + writeError).c_str());
        throw py::error_already_set();
    }

    RunResult r;
    r.success = result.success;
    r.failure = result.failure;
    r.seed = result.seed;
    r.globalPlanner = result.globalPlanner;
    r.localPlanner = result.localPlanner;
    for (const mission::VehicleOutcome &v : result.vehicles)
        r.vehicles.push_back(v.name);
    const std::map<std::string, std::string> texts = readWrittenFiles(out, before);
    const auto text = [&texts](const std::string &name)
    {
        const auto found = texts.find(name);
        return found == texts.end() ? std::string() : found->second;
    };
    const py::object loads = py::module_::import("json").attr("loads");
    r.summary = loads(text("summary.json"));
    r.trajectory = csvArray(text("trajectory.csv"), r.vehicles);
    r.plans = csvArray(text("plans.csv"), r.vehicles);
    r.globalPath = csvArray(text("global_path.csv"), r.vehicles);
    py::list events;
    std::istringstream lines(text("events.jsonl"));
    for (std::string line; std::getline(lines, line);)
        if (!line.empty())
            events.append(loads(line));
    r.events = events;
    py::dict files;
    for (const auto &[name, content] : texts)
        files[py::str(name)] = py::str(content);
    r.files = files;
    r.out = temporary.path.empty() ? py::object(py::str(out.string())) : py::object(py::none());
    return r;
}

py::dict check(const py::object &scenarioArg)
{
    const mission::Scenario s = loadScenarioOrRaise(scenarioArg);
    std::size_t goals = 0;
    for (const auto &v : s.vehicles)
        goals += v.goals.size();
    py::dict d;
    d["name"] = s.name;
    d["vehicles"] = s.vehicles.size();
    d["goals"] = goals;
    d["obstacles"] = s.world->obstacles().size();
    d["meshes"] = s.world->meshes().size();
    d["map_boxes"] = s.world->mapBoxes().size();
    d["moving_obstacles"] = s.world->movingObstacles().size();
    d["points_of_interest"] = s.world->pointsOfInterest().size();
    return d;
}

const char *kindCode(environment::ContactKind kind)
{
    using environment::ContactKind;
    switch (kind)
    {
    case ContactKind::None:
        return "none";
    case ContactKind::Bounds:
        return "bounds";
    case ContactKind::NetWall:
        return "net_wall";
    case ContactKind::NetBottom:
        return "net_bottom";
    case ContactKind::StaticObstacle:
        return "static_obstacle";
    case ContactKind::MovingObstacle:
        return "moving_obstacle";
    case ContactKind::Mesh:
        return "mesh";
    case ContactKind::MapCell:
        return "map_cell";
    }
    return "unknown";
}

unsigned scopeOf(const std::string &scope)
{
    static const std::map<std::string, unsigned> scopes{{"bounds", environment::kScopeBounds},
                                                        {"net", environment::kScopeNet},
                                                        {"static", environment::kScopeStatic},
                                                        {"moving", environment::kScopeMoving},
                                                        {"static_world", environment::kScopeStaticWorld},
                                                        {"obstacles", environment::kScopeObstacles},
                                                        {"all", environment::kScopeAll}};
    const auto found = scopes.find(scope);
    if (found == scopes.end())
        throw py::value_error("scope must be one of bounds, net, static, moving, static_world, obstacles, all; got '" +
                              scope + "'");
    return found->second;
}

py::object *clearanceType = nullptr; // auvplan.Clearance, a namedtuple (value, kind, index); never freed

py::object clearanceTuple(const environment::ClearanceResult &c)
{
    return (*clearanceType)(c.clearance, kindCode(c.kind), c.index);
}

WorldView worldOf(const py::object &scenario)
{
    const mission::Scenario s = loadScenarioOrRaise(scenario);
    return WorldView{s.world, s.vehicles.empty() ? 0.5 : s.vehicles.front().radius};
}

double radiusOr(const WorldView &w, const std::optional<double> &radius)
{
    const double r = radius.value_or(w.defaultRadius);
    if (!(r >= 0.0))
        throw py::value_error("radius must be >= 0");
    return r;
}
} // namespace
} // namespace auvplan::python

PYBIND11_MODULE(auvplan, m)
{
    using namespace auvplan;
    using namespace auvplan::python;
    using environment::Vec3;
    m.doc() = "auvplan: AUV motion planning (OMPL global + NMPC local) and the mission simulator. "
              "run() flies a scenario, check() validates one, World answers clearance queries, "
              "register_global_planner() adds a global planner written in Python.";
    m.attr("__version__") = AUVPLAN_VERSION;
    defineScenarioError(m);
    clearanceType =
        new py::object(py::module_::import("collections").attr("namedtuple")("Clearance", "value kind index"));
    clearanceType->attr("__module__") = "auvplan";
    clearanceType->attr("__doc__") =
        "A clearance query's answer: value (m, negative in collision), kind (none, bounds, net_wall, net_bottom, "
        "static_obstacle, moving_obstacle) and index (the obstacle's index in world.obstacles or "
        "world.moving_obstacles, else -1).";
    m.attr("Clearance") = *clearanceType;

    py::class_<WorldView>(m, "World",
                          "A scenario's world (path, dict or None for the built-in mission) and its clearance "
                          "queries; radius defaults to the first vehicle's.")
        .def(py::init(&worldOf), py::arg("scenario"))
        .def(
            "clearance",
            [](const WorldView &w, const py::object &at, std::optional<double> radius, double t,
               const std::string &scope)
            {
                const Vec3 point = toPoint(at, "point");
                const unsigned s = scopeOf(scope);
                const double r = radiusOr(w, radius);
                environment::ClearanceResult c;
                {
                    py::gil_scoped_release release;
                    c = w.world->clearance(point, r, t, s);
                }
                return clearanceTuple(c);
            },
            py::arg("point"), py::arg("radius") = py::none(), py::arg("t") = 0.0, py::arg("scope") = "static_world",
            "Smallest clearance of a vehicle (sphere of radius) centred at point at time t (World::clearance): "
            "Clearance(value, kind, index). scope: bounds, net, static, moving, static_world (default), obstacles, "
            "all.")
        .def(
            "segment_clearance",
            [](const WorldView &w, const py::object &from, const py::object &to, std::optional<double> radius, double t,
               const std::string &scope)
            {
                const Vec3 a = toPoint(from, "a");
                const Vec3 b = toPoint(to, "b");
                const unsigned s = scopeOf(scope);
                const double r = radiusOr(w, radius);
                environment::ClearanceResult c;
                {
                    py::gil_scoped_release release;
                    c = w.world->segmentClearance(a, b, r, s, t);
                }
                return clearanceTuple(c);
            },
            py::arg("a"), py::arg("b"), py::arg("radius") = py::none(), py::arg("t") = 0.0,
            py::arg("scope") = "static_world",
            "Exact smallest static clearance along the segment [a, b] (World::segmentClearance).")
        .def(
            "segment_is_free",
            [](const WorldView &w, const py::object &a, const py::object &b, std::optional<double> radius,
               double margin)
            { return w.world->segmentIsFree(toPoint(a, "a"), toPoint(b, "b"), radiusOr(w, radius), margin); },
            py::arg("a"), py::arg("b"), py::arg("radius") = py::none(), py::arg("margin") = 0.0,
            "True when every point of [a, b] has static clearance >= margin (the planners' motion check).")
        .def_property_readonly(
            "bounds", [](const WorldView &w)
            { return py::make_tuple(toArray(w.world->bounds().min), toArray(w.world->bounds().max)); })
        .def_property_readonly("radius", [](const WorldView &w) { return w.defaultRadius; })
        .def_property_readonly("obstacle_count", [](const WorldView &w) { return w.world->obstacles().size(); })
        .def_property_readonly("moving_obstacle_count",
                               [](const WorldView &w) { return w.world->movingObstacles().size(); })
        .def_property_readonly("points_of_interest",
                               [](const WorldView &w) { return toArray(w.world->pointsOfInterest()); });

    py::class_<PlanRequestView>(m, "PlanRequest", "What a global planner is asked (global::PlanRequest).")
        .def_property_readonly("start", [](const PlanRequestView &r) { return toArray(r.request.start); })
        .def_property_readonly("goal", [](const PlanRequestView &r) { return toArray(r.request.goal); })
        .def_property_readonly("vehicle_radius", [](const PlanRequestView &r) { return r.request.vehicleRadius; })
        .def_property_readonly("clearance", [](const PlanRequestView &r) { return r.request.clearance; })
        .def_property_readonly("step", [](const PlanRequestView &r) { return r.request.step; })
        .def_property_readonly("time_limit_s", [](const PlanRequestView &r) { return r.request.timeLimitS; })
        .def_property_readonly(
            "iteration_limit", [](const PlanRequestView &r) { return r.request.iterationLimit; },
            "Iterations after which an anytime planner should stop, or None (deterministic runs set it: unlike "
            "time_limit_s, the machine's load cannot move it).")
        .def_property_readonly("cost_threshold", [](const PlanRequestView &r) { return r.request.costThreshold; })
        .def_property_readonly("seed", [](const PlanRequestView &r) { return r.request.seed; })
        .def_property_readonly("via_points", [](const PlanRequestView &r) { return toArray(r.request.viaPoints); })
        .def_property_readonly("max_climb_angle", [](const PlanRequestView &r) { return r.request.maxClimbAngle; })
        .def_property_readonly("world", [](const PlanRequestView &r) { return r.world; })
        .def(
            "should_stop", [](const PlanRequestView &r) { return !r.shouldStop || r.shouldStop(); },
            "True when planning must stop: the caller's stop condition fired or time_limit_s has passed since the "
            "call began (always, once the call has returned).");

    py::class_<RunResult>(m, "RunResult", "What run() returns: the run's files, read back.")
        .def_readonly("success", &RunResult::success)
        .def_readonly("failure", &RunResult::failure)
        .def_readonly("seed", &RunResult::seed)
        .def_readonly("global_planner", &RunResult::globalPlanner)
        .def_readonly("local_planner", &RunResult::localPlanner)
        .def_readonly("vehicles", &RunResult::vehicles)
        .def_readonly("summary", &RunResult::summary)
        .def_readonly("trajectory", &RunResult::trajectory)
        .def_readonly("plans", &RunResult::plans)
        .def_readonly("global_path", &RunResult::globalPath)
        .def_readonly("events", &RunResult::events)
        .def_readonly("files", &RunResult::files)
        .def_readonly("out", &RunResult::out)
        .def("__repr__",
             [](const RunResult &r)
             {
                 return "<auvplan.RunResult " + std::string(r.success ? "success" : "failed") + ", vehicles " +
                        py::str(py::cast(r.vehicles)).cast<std::string>() + ", " +
                        std::to_string(py::len(r.trajectory)) + " trajectory rows>";
             });

    m.def("run", &run, py::arg("scenario") = py::none(), py::arg("seed") = py::none(), py::arg("deterministic") = false,
          py::arg("out") = py::none(), py::arg("global_planner") = py::none(), py::arg("local_planner") = py::none(),
          "Flies a scenario (a file path, a dict, or None for the built-in mission) as `auvplan run` does and "
          "returns a RunResult. seed, deterministic, global_planner and local_planner mean --seed, "
          "--deterministic, --global-planner and --local-planner. out: the directory the files are written to "
          "(kept); None: a temporary directory, deleted before run() returns. Raises ScenarioError for a "
          "scenario that does not load, ValueError for an unknown planner; a mission that fails returns "
          "success False with the reason in failure.");
    m.def("check", &check, py::arg("scenario"),
          "Validates a scenario (path or dict) as `auvplan check` does: returns what it holds (name, vehicles, goals, "
          "obstacles, moving_obstacles, points_of_interest) or raises ScenarioError.");
    m.def(
        "register_global_planner",
        [](const std::string &name, const py::object &planner, const std::string &description)
        {
            try
            {
                registerPythonPlanner(name, planner, description);
            }
            catch (const std::invalid_argument &e)
            {
                throw py::value_error(e.what());
            }
        },
        py::arg("name"), py::arg("planner"), py::arg("description") = "",
        "Registers planner(start, goal, request) -> (N, 3) waypoints from start to goal, or None, as the global "
        "planner name (planner.global.algorithm, run(..., global_planner=name)). Registering a Python planner's "
        "name again replaces its callable; a C++ planner's name is refused (ValueError).");
    m.def(
        "global_planners", [] { return planners::globalPlanners().names(); },
        "The names of every registered global planner, sorted.");
    m.def(
        "local_planners", [] { return planners::localPlanners().names(); },
        "The names of every registered local planner, sorted.");
    m.def("python_global_planners", &pythonPlannerNames, "The names of the global planners registered from Python.");
}
