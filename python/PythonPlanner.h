#pragma once
/**
 * @file PythonPlanner.h
 * @brief A global planner written in Python: a callable registered by name
 *        (auvplan.register_global_planner) in the process-wide registry
 *        (planners::globalPlanners()), so that a scenario's `planner.global.algorithm` or
 *        run(..., global_planner=NAME) flies it like any C++ planner.
 *
 * The callable is called as `callable(start, goal, request)`: start and goal are numpy
 * arrays of 3, request an auvplan.PlanRequest (start, goal, vehicle_radius, clearance,
 * step, time_limit_s, cost_threshold, seed, via_points, max_climb_angle, world, the
 * auvplan.World the planner plans in, and should_stop(), true once the caller's stop
 * condition fires or time_limit_s has passed: an anytime planner asks it). It returns the waypoints from start to goal
 * (an (N, 3) array-like), or None for no path. The waypoints are subdivided at request.step (every given point kept; a
 * first or last point within 1e-6 m of the start or goal is taken as it) and then go through GlobalPlanner::plan()'s
 * exact check like every planner's: a path that does not run from the start to the goal through free segments is
 * refused (NoSolution, saying which segment and why) and never flown. A Python exception, a None or a result that is
 * not (N, 3) numbers is a NoSolution with the reason; the leg's goal then fails with it. The callable runs with the GIL
 * held (taken for the call: the mission runs with it released); nothing interrupts it (the time limit is
 * should_stop()).
 */

#include "global/GlobalPlanner.h"

#include <pybind11/pybind11.h>
#include <string>

namespace auvplan::python
{
/** @brief What auvplan.World wraps: a world and the vehicle radius its queries default to. */
struct WorldView
{
    environment::WorldPtr world;
    double defaultRadius{0.5};
};

/** @brief The request a Python planner gets (auvplan.PlanRequest). */
struct PlanRequestView
{
    global::PlanRequest request;
    WorldView world;
    /** True when planning must stop: the caller's stop condition or request.timeLimitS since the
        call began; always true once the call has returned (the request may be kept). */
    std::function<bool()> shouldStop;
};

/** @brief Calls the Python callable registered under its name. */
class PythonPlanner : public global::GlobalPlanner
{
public:
    PythonPlanner(environment::WorldPtr world, std::string name);

    std::string name() const override { return name_; }

protected:
    global::PlanResult solve(const global::PlanRequest &request, const global::StopCondition &stop) override;

private:
    std::string name_;
};

/**
 * @brief Registers @p callable as the global planner @p name, or replaces the callable of a
 *        Python planner registered under that name before. Needs the GIL.
 * @throws std::invalid_argument when @p name is empty or a C++ planner's, or @p callable is
 *         not callable.
 */
void registerPythonPlanner(const std::string &name, const pybind11::object &callable, const std::string &description);

/** @brief The names of the Python planners registered, sorted. Needs the GIL. */
pybind11::list pythonPlannerNames();

} // namespace auvplan::python
