#pragma once
// Shared helpers of the baseline local planner tests: a corridor world, requests with the
// world's moving obstacles as the vehicle perceives them, the LocalPlanner contract checked on
// every returned plan, and a receding-horizon flight (plan, fly one cycle along the plan, repeat).
#include "environment/World.h"
#include "local/LocalPlanner.h"
#include "local/PlanCheck.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace auvplan::baselines::test
{
using environment::Vec3;
using local::LocalPlannerSettings;
using local::LocalPlanRequest;
using local::LocalPlanResult;
using local::LocalPlanStatus;
using local::Path;

/// Settings for tests: no wall-clock deadline, so results do not depend on machine load.
inline LocalPlannerSettings testSettings()
{
    LocalPlannerSettings s;
    s.deterministic = true;
    return s;
}

/// The smallest static clearance a checked plan keeps (PlanCheck.h), less rounding.
inline double acceptedClearance(const LocalPlannerSettings &s)
{
    return local::kStaticAcceptanceFraction * s.safetyMargin - 1e-6;
}

/// A 45 x 20 x 10 m corridor (x in [-5, 40], y in [-10, 10], z in [0, 10]).
inline environment::WorldPtr corridorWorld(std::vector<environment::StaticShape> obstacles = {},
                                           std::vector<environment::MovingObstacle> moving = {})
{
    environment::WorldDescription d;
    d.bounds = {Vec3(-5, -10, 0), Vec3(40, 10, 10)};
    d.obstacles = std::move(obstacles);
    d.movingObstacles = std::move(moving);
    return environment::World::create(std::move(d));
}

/// The request at time @p t at @p x, with every moving obstacle of @p world as observed now
/// (its true motion model attached when @p knownMotion).
inline LocalPlanRequest requestAt(const environment::World &world, double t, const Vec3 &x,
                                  std::optional<Vec3> heading = std::nullopt, bool knownMotion = true)
{
    LocalPlanRequest request;
    request.time = t;
    request.position = x;
    request.heading = heading;
    for (std::size_t j = 0; j < world.movingObstacles().size(); ++j)
    {
        const environment::MovingObstacle &m = world.movingObstacles()[j];
        local::MovingObstacleEstimate e;
        e.id = static_cast<int>(j);
        e.radius = m.radius;
        e.position = m.motion.position(t);
        e.velocity = m.motion.velocity(t);
        e.observedAt = t;
        e.knownMotion = knownMotion ? &m.motion : nullptr;
        request.movingObstacles.push_back(e);
    }
    return request;
}

/// The contract of local/LocalPlanner.h: a path that starts at the vehicle, is statically free,
/// and passes the whole plan check (moving obstacles, limits) unless the status is Failed.
inline void expectContract(const environment::World &world, const LocalPlanResult &result,
                           const LocalPlanRequest &request, const LocalPlannerSettings &settings,
                           const std::string &label)
{
    ASSERT_FALSE(result.path.empty()) << label;
    EXPECT_EQ(local::planStartProblem(result.path, request.position), "") << label;
    const local::PlanCheckResult check = local::checkPlan(world, result.path, request, settings);
    EXPECT_TRUE(check.staticFree) << label << " (" << local::toString(result.status) << "): " << check.reason;
    if (result.status != LocalPlanStatus::Failed)
    {
        EXPECT_TRUE(check.ok()) << label << " (" << local::toString(result.status) << "): " << check.reason;
    }
    if (result.isFallback())
    {
        EXPECT_FALSE(result.reason.empty()) << label << " (" << local::toString(result.status) << ")";
    }
}

/// What a flight saw, measured against the true world.
struct Flight
{
    bool reached{false};
    int cycles{0};
    int fallbacks{0};
    double time{0.0};                                                   ///< simulated time at the end
    double minStaticClearance{std::numeric_limits<double>::infinity()}; ///< exact, along every flown piece
    double minMovingDistance{std::numeric_limits<double>::infinity()};  ///< centre distance minus radii, true motion
    std::optional<double> firstStuckTime;                               ///< when stuck was first reported
    std::vector<double> goalDistances;                                  ///< distance to the goal before each cycle
    std::vector<LocalPlanStatus> statuses;
};

/**
 * @brief Receding horizon: plan, fly one cycle period along the plan at the settings' speed,
 *        repeat, until within 0.3 m of @p goal or @p timeLimit of simulated time. Every plan is
 *        held to the contract (expectContract).
 */
inline Flight fly(local::LocalPlanner &planner, const environment::World &world, Vec3 x, const Vec3 &goal,
                  double timeLimit, const Path &reference = {}, bool knownMotion = true)
{
    const LocalPlannerSettings &s = planner.settings();
    planner.setReference(reference.empty() ? Path{x, goal} : reference);
    Flight out;
    const double dt = s.cyclePeriod();
    std::optional<Vec3> heading;
    double t = 0.0;
    const unsigned staticScope = environment::kScopeNet | environment::kScopeStatic;
    for (; t < timeLimit; t += dt)
    {
        out.goalDistances.push_back((x - goal).norm());
        if ((x - goal).norm() < 0.3)
        {
            out.reached = true;
            break;
        }
        const LocalPlanRequest request = requestAt(world, t, x, heading, knownMotion);
        const LocalPlanResult r = planner.plan(request);
        ++out.cycles;
        out.fallbacks += r.isFallback() ? 1 : 0;
        out.statuses.push_back(r.status);
        if (r.stuck && !out.firstStuckTime)
            out.firstStuckTime = t;
        expectContract(world, r, request, s, planner.name() + " cycle " + std::to_string(out.cycles));
        if (r.path.empty())
            break;
        const local::Polyline line(r.path);
        constexpr int kSubsteps = 10;
        Vec3 previous = x;
        for (int k = 1; k <= kSubsteps; ++k)
        {
            const double tau = t + dt * k / kSubsteps;
            const Vec3 p = line.pointAt(s.speed * dt * k / kSubsteps);
            out.minStaticClearance = std::min(
                out.minStaticClearance, world.segmentClearance(previous, p, s.vehicleRadius, staticScope).clearance);
            for (const environment::MovingObstacle &m : world.movingObstacles())
                out.minMovingDistance =
                    std::min(out.minMovingDistance, (p - m.motion.position(tau)).norm() - m.radius - s.vehicleRadius);
            previous = p;
        }
        if ((previous - x).norm() > 1e-6)
            heading = (previous - x).normalized();
        x = previous;
    }
    out.time = t;
    return out;
}

} // namespace auvplan::baselines::test
