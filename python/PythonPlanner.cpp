#include "python/PythonPlanner.h"

#include "global/PathTools.h"
#include "planners/Planners.h"
#include "python/Convert.h"

#include <memory>
#include <pybind11/numpy.h>
#include <stdexcept>
#include <utility>
#include <vector>

namespace py = pybind11;

namespace auvplan::python
{
namespace
{
/** @brief name -> callable: the module attribute auvplan._python_planners (a dict), so that the
 *         callables live and die with the module. Only touched with the GIL held; the C++
 *         factories capture only the name (the registry copies them without the GIL). */
py::dict callables()
{
    py::module_ module = py::module_::import("auvplan");
    if (!py::hasattr(module, "_python_planners"))
        module.attr("_python_planners") = py::dict();
    return module.attr("_python_planners").cast<py::dict>();
}

/** @brief "RuntimeError: what (at planner.py:12 in plan)": the exception and its innermost frame,
 *         on one line (the failure a leg's goal gets is one line). */
std::string oneLine(py::error_already_set &e)
{
    std::string text = py::str(e.type().attr("__name__")).cast<std::string>();
    if (const std::string what = py::str(e.value()).cast<std::string>(); !what.empty())
        text += ": " + what;
    try
    {
        if (e.trace())
        {
            const py::list frames = py::module_::import("traceback").attr("extract_tb")(e.trace());
            if (!frames.empty())
            {
                const py::handle frame = frames[frames.size() - 1];
                text += " (at " + py::str(frame.attr("filename")).cast<std::string>() + ":" +
                        py::str(frame.attr("lineno")).cast<std::string>() + " in " +
                        py::str(frame.attr("name")).cast<std::string>() + ")";
            }
        }
    }
    catch (py::error_already_set &)
    {
        // no frame then
    }
    for (char &c : text)
        if (c == '\n' || c == '\r')
            c = ' ';
    return text;
}

std::string describe(const py::handle &object)
{
    return py::str(py::type::of(object).attr("__name__")).cast<std::string>();
}
} // namespace

PythonPlanner::PythonPlanner(environment::WorldPtr world, std::string name)
  : GlobalPlanner(std::move(world))
  , name_(std::move(name))
{
}

global::PlanResult PythonPlanner::solve(const global::PlanRequest &request, const global::StopCondition &stop)
{
    global::PlanResult result;
    result.status = global::PlanStatus::NoSolution;
    const std::string who = "Python global planner '" + name_ + "'";
    std::vector<environment::Vec3> route;
    {
        py::gil_scoped_acquire gil;
        try
        {
            const py::dict table = callables();
            if (!table.contains(name_))
            {
                result.message = who + " has no callable registered";
                return result;
            }
            const py::object callable = table[py::str(name_)];
            // should_stop() may be called only during the call (it refers to the caller's stop);
            // a request kept after it says true.
            const auto during = std::make_shared<bool>(true);
            const global::StopCondition timeLimit = global::StopCondition::after(request.timeLimitS);
            const auto shouldStop = [during, &stop, timeLimit] { return !*during || stop() || timeLimit(); };
            struct EndOfCall
            {
                std::shared_ptr<bool> during;
                ~EndOfCall() { *during = false; }
            } endOfCall{during};
            const py::object answer =
                callable(toArray(request.start), toArray(request.goal),
                         PlanRequestView{request, WorldView{world(), request.vehicleRadius}, shouldStop});
            if (answer.is_none())
            {
                result.message = who + " returned None (no path)";
                return result;
            }
            const auto points = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(answer);
            if (!points || points.ndim() != 2 || points.shape(1) != 3 || points.shape(0) < 1)
            {
                std::string shape = "a " + describe(answer);
                if (points)
                {
                    shape += " of shape (";
                    for (py::ssize_t d = 0; d < points.ndim(); ++d)
                        shape += (d == 0 ? "" : ", ") + std::to_string(points.shape(d));
                    shape += points.ndim() == 1 ? ",)" : ")";
                }
                result.message =
                    who + " must return an (N, 3) array-like of waypoints from start to goal or None, got " + shape;
                return result;
            }
            const auto view = points.unchecked<2>();
            for (py::ssize_t i = 0; i < view.shape(0); ++i)
                route.emplace_back(view(i, 0), view(i, 1), view(i, 2));
        }
        catch (py::error_already_set &e)
        {
            result.message = who + " raised " + oneLine(e);
            return result;
        }
        catch (const std::exception &e)
        {
            result.message = who + " failed: " + e.what();
            return result;
        }
    }
    for (std::size_t i = 0; i < route.size(); ++i)
    {
        if (!route[i].allFinite())
        {
            result.message = who + " returned a waypoint that is not finite: " + std::to_string(i) + " " +
                             global::formatPoint(route[i]);
            return result;
        }
    }
    // Rounding in the caller's arithmetic: a first or last point within 1e-6 m is the start or goal.
    constexpr double kSnap = 1e-6;
    if ((route.front() - request.start).norm() <= kSnap)
        route.front() = request.start;
    if ((route.back() - request.goal).norm() <= kSnap)
        route.back() = request.goal;
    const std::size_t given = route.size();
    std::vector<environment::Vec3> waypoints = global::subdivide(global::removeDuplicatePoints(route), request.step);
    if (waypoints.size() == 1 && request.start == request.goal)
        waypoints.push_back(request.goal); // a zero-length leg
    // GlobalPlanner::plan() checks the path from start to goal, segment by segment.
    result.status = global::PlanStatus::ExactSolution;
    result.waypoints = std::move(waypoints);
    result.length = global::pathLength(result.waypoints);
    result.message = who + ": " + std::to_string(given) + " points, " + global::formatNumber(result.length) + " m, " +
                     std::to_string(result.waypoints.size()) + " waypoints";
    return result;
}

void registerPythonPlanner(const std::string &name, const py::object &callable, const std::string &description)
{
    if (name.empty())
        throw std::invalid_argument("register_global_planner: the name must not be empty");
    if (!PyCallable_Check(callable.ptr()))
        throw std::invalid_argument("register_global_planner: '" + name + "': the planner must be callable, got " +
                                    describe(callable));
    py::dict table = callables();
    if (table.contains(name))
    {
        table[py::str(name)] = callable; // a Python planner again: the new callable replaces it
        return;
    }
    global::PlannerRegistry &registry = planners::globalPlanners();
    if (registry.has(name))
        throw std::invalid_argument("register_global_planner: '" + name +
                                    "' is a C++ global planner; choose another name");
    registry.add(
        name, [name](const environment::WorldPtr &world) { return std::make_unique<PythonPlanner>(world, name); },
        description.empty() ? "Python global planner" : description);
    table[py::str(name)] = callable;
}

py::list pythonPlannerNames()
{
    py::list names(callables());
    names.attr("sort")();
    return names;
}

} // namespace auvplan::python
