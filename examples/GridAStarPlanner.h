#pragma once
/**
 * @file GridAStarPlanner.h
 * @brief An example of a user global planner: A* on a 3-D grid, then string pulling.
 *
 * It is everything a custom planner needs: one class implementing GlobalPlanner (name() and
 * plan()), and one line to register it (see custom_global_planner.cpp):
 * @code
 * planners::globalPlanners().add("gridAstar", GridAStarPlanner::factory(), "A* on a grid");
 * @endcode
 *
 * The grid has the request's step as its cell size (coarsened so that it has at most
 * kMaxCells points) and covers the workspace bounds. Grid points are free by the planning
 * clearance rule (vehicle radius plus PlanRequest::clearance, global/PlanningClearance.h);
 * moves go to the 26 neighbours and are checked with the world's exact segment check. The
 * start and the goal connect to the corners of the grid cell they lie in. The grid path is
 * shortened by string pulling (keep a point only when the next ones cannot be seen from the
 * last kept one), resampled at the step and checked with checkPath(). Deterministic: it
 * uses no random numbers, so the seed does not matter.
 */

#include "global/GlobalPlanner.h"
#include "global/PathTools.h"
#include "global/PlanningClearance.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <unordered_map>
#include <vector>

namespace auvplan::examples
{
using environment::Vec3;
using global::PlanRequest;
using global::PlanResult;
using global::PlanStatus;
using global::StopCondition;

/** @brief A* on a 3-D grid with string pulling: a small, deterministic user planner. */
class GridAStarPlanner : public global::GlobalPlanner
{
public:
    /** @brief The grid never has more points than this (the cell size grows instead). */
    static constexpr double kMaxCells = 2.0e6;

    explicit GridAStarPlanner(environment::WorldPtr world)
      : GlobalPlanner(std::move(world))
    {
    }

    /** @brief What PlannerRegistry::add() takes. */
    static global::PlannerFactory factory()
    {
        return [](const environment::WorldPtr &world) { return std::make_unique<GridAStarPlanner>(world); };
    }

    std::string name() const override { return "gridAstar"; }

protected:
    /// The base's plan() has validated the request, and checks, times and names the result.
    PlanResult solve(const PlanRequest &request, const StopCondition &stop) override
    {
        const auto started = std::chrono::steady_clock::now();
        const auto elapsed = [&]
        { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(); };
        PlanResult result;
        const auto finish = [&](PlanStatus status, std::string message)
        {
            result.status = status;
            result.message = name() + ": " + std::move(message);
            return result;
        };

        const global::PlanningClearance rule(world(), request.vehicleRadius, request.clearance);
        if (const std::string problem = rule.pointProblem(request.start, "start"); !problem.empty())
            return finish(PlanStatus::InvalidStart, problem);
        if (const std::string problem = rule.pointProblem(request.goal, "goal"); !problem.empty())
            return finish(PlanStatus::InvalidGoal, problem);

        // The grid: points origin + h * (i, j, k).
        const environment::Aabb &bounds = world()->bounds();
        const Vec3 extent = bounds.max - bounds.min;
        double h = request.step;
        while ((std::floor(extent.x() / h) + 1) * (std::floor(extent.y() / h) + 1) * (std::floor(extent.z() / h) + 1) >
               kMaxCells)
            h *= 1.5;
        const std::array<long, 3> size{static_cast<long>(std::floor(extent.x() / h)) + 1,
                                       static_cast<long>(std::floor(extent.y() / h)) + 1,
                                       static_cast<long>(std::floor(extent.z() / h)) + 1};
        const auto pointOf = [&](long node) -> Vec3
        {
            if (node == kStart)
                return request.start;
            if (node == kGoal)
                return request.goal;
            const long i = node % size[0];
            const long j = (node / size[0]) % size[1];
            const long k = node / (size[0] * size[1]);
            return bounds.min + h * Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
        };
        // The grid points at the corners of the cell containing p.
        const auto cellCorners = [&](const Vec3 &p)
        {
            std::vector<long> corners;
            const Vec3 cell = ((p - bounds.min) / h).array().floor();
            for (int corner = 0; corner < 8; ++corner)
            {
                const long i = static_cast<long>(cell.x()) + (corner & 1);
                const long j = static_cast<long>(cell.y()) + ((corner >> 1) & 1);
                const long k = static_cast<long>(cell.z()) + ((corner >> 2) & 1);
                if (i >= 0 && j >= 0 && k >= 0 && i < size[0] && j < size[1] && k < size[2])
                    corners.push_back(i + size[0] * (j + size[1] * k));
            }
            return corners;
        };
        const std::vector<long> goalCorners = cellCorners(request.goal);

        std::unordered_map<long, bool> freeCache;
        const auto isFree = [&](long node)
        {
            const auto found = freeCache.find(node);
            if (found != freeCache.end())
                return found->second;
            return freeCache[node] = rule.stateIsFree(pointOf(node));
        };
        const auto heuristic = [&](long node) { return (request.goal - pointOf(node)).norm(); };

        // A*: open set ordered by f = g + h; ties broken by node index, so the result is deterministic.
        using Item = std::pair<double, long>;
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
        std::unordered_map<long, double> costTo{{kStart, 0.0}};
        std::unordered_map<long, long> parent;
        open.push({heuristic(kStart), kStart});
        std::size_t expansions = 0;
        bool found = false;
        while (!open.empty())
        {
            const auto [f, node] = open.top();
            open.pop();
            const double g = costTo[node];
            if (f > g + heuristic(node) + 1e-9)
                continue; // a stale entry
            if (node == kGoal)
            {
                found = true;
                break;
            }
            if (++expansions % 256 == 0 && (elapsed() >= request.timeLimitS || stop()))
                return finish(PlanStatus::Timeout, "stopped by the time limit or the stop condition after " +
                                                       std::to_string(expansions) + " expansions");
            std::vector<long> successors;
            if (node == kStart)
                successors = cellCorners(request.start);
            else
            {
                const long i = node % size[0];
                const long j = (node / size[0]) % size[1];
                const long k = node / (size[0] * size[1]);
                for (long dk = -1; dk <= 1; ++dk)
                    for (long dj = -1; dj <= 1; ++dj)
                        for (long di = -1; di <= 1; ++di)
                        {
                            const long ni = i + di, nj = j + dj, nk = k + dk;
                            if ((di || dj || dk) && ni >= 0 && nj >= 0 && nk >= 0 && ni < size[0] && nj < size[1] &&
                                nk < size[2])
                                successors.push_back(ni + size[0] * (nj + size[1] * nk));
                        }
                if (std::find(goalCorners.begin(), goalCorners.end(), node) != goalCorners.end())
                    successors.push_back(kGoal);
            }
            if (node == kStart)
                successors.push_back(kGoal);
            for (const long next : successors)
            {
                if (next != kGoal && !isFree(next))
                    continue;
                const double step = (pointOf(next) - pointOf(node)).norm();
                const auto known = costTo.find(next);
                if (known != costTo.end() && known->second <= g + step)
                    continue;
                if (!rule.segmentIsFree(pointOf(node), pointOf(next)))
                    continue;
                costTo[next] = g + step;
                parent[next] = node;
                open.push({g + step + heuristic(next), next});
            }
        }
        if (!found)
            return finish(PlanStatus::NoSolution, "the grid (cell " + global::formatNumber(h) +
                                                      " m) has no free path from the start to the goal");

        std::vector<Vec3> gridPath{request.goal};
        for (long node = kGoal; node != kStart;)
        {
            node = parent.at(node);
            gridPath.push_back(pointOf(node));
        }
        std::reverse(gridPath.begin(), gridPath.end());

        // String pulling: from the last kept point, jump to the farthest point in sight.
        std::vector<Vec3> pulled{gridPath.front()};
        for (std::size_t from = 0; from + 1 < gridPath.size();)
        {
            std::size_t to = gridPath.size() - 1;
            while (to > from + 1 && !rule.segmentIsFree(gridPath[from], gridPath[to]))
                --to;
            pulled.push_back(gridPath[to]);
            from = to;
        }

        result.waypoints = global::subdivide(pulled, request.step);
        result.length = global::pathLength(result.waypoints);
        return finish(PlanStatus::ExactSolution, "exact solution, " + global::formatNumber(result.length) + " m, " +
                                                     std::to_string(expansions) + " expansions on a " +
                                                     global::formatNumber(h) + " m grid");
    }

private:
    static constexpr long kStart = -1;
    static constexpr long kGoal = -2;
};

} // namespace auvplan::examples
