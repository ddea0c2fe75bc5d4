#include "local/PlanCheck.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace auvplan::local
{
std::string planStartProblem(const Path &path, const Vec3 &position)
{
    if (path.empty())
        return "the plan is empty";
    for (std::size_t i = 0; i < path.size(); ++i)
        if (!path[i].allFinite())
            return "state " + std::to_string(i) + " of the plan is not finite";
    const double offset = (path.front() - position).norm();
    if (offset > 1e-6)
    {
        std::ostringstream why;
        why.precision(3);
        why << "the plan starts " << offset << " m from the vehicle at [" << position.x() << ", " << position.y()
            << ", " << position.z() << "]";
        return why.str();
    }
    return "";
}

Vec3 clearanceGradient(const environment::World &world, const Vec3 &p, double radius, unsigned scope, double h)
{
    Vec3 gradient;
    for (int k = 0; k < 3; ++k)
    {
        Vec3 a = p, b = p;
        a[k] += h;
        b[k] -= h;
        gradient[k] =
            (world.clearance(a, radius, 0.0, scope).clearance - world.clearance(b, radius, 0.0, scope).clearance) /
            (2.0 * h);
    }
    return gradient;
}

PlanCheckResult checkPlan(const environment::World &world, const Path &path, const LocalPlanRequest &request,
                          const LocalPlannerSettings &settings)
{
    PlanCheckResult result;
    if (std::string problem = planStartProblem(path, request.position); !problem.empty())
    {
        result.reason = std::move(problem);
        return result;
    }
    // Static: exact, every segment (a single state: the point itself). A plan keeps at least
    // half the safety margin from obstacles and the net, or, when the vehicle is already
    // closer than that, does not get closer than it is; the centre stays inside the bounds.
    // A deforming net's belief is measured exactly on its surface here, where the planners
    // before it measure first-order, which can say more near a strongly deformed wall
    // (docs/net.md, "Queries"); traced against the threshold, not the smallest clearance.
    const unsigned obstacles = environment::kScopeNet | environment::kScopeStatic | environment::kScopeExactNet;
    // Where it is, measured as the segments are (a deformed net's sphere tracing keeps a
    // tolerance below the point's clearance): a plan that leaves the net does not then fail by it.
    const double here =
        world.segmentClearance(request.position, request.position, settings.vehicleRadius, obstacles).clearance;
    const double required = std::min(kStaticAcceptanceFraction * settings.safetyMargin, here) - 1e-9;
    result.staticClearance = std::numeric_limits<double>::infinity();
    std::ostringstream why;
    bool insideBounds = true;
    const std::size_t segments = path.size() == 1 ? 1 : path.size() - 1;
    for (std::size_t i = 0; i < segments; ++i)
    {
        const Vec3 &a = path[i];
        const Vec3 &b = path.size() == 1 ? path[i] : path[i + 1];
        const environment::ClearanceResult c =
            world.segmentClearance(a, b, settings.vehicleRadius, obstacles, 0.0, required);
        result.staticClearance = std::min(result.staticClearance, c.clearance);
        if (c.clearance < required && why.tellp() == 0)
        {
            why << "segment " << i << (c.clearance < 0.0 ? " collides (" : " comes too close (") << c.describe();
            if (c.clearance >= 0.0)
                why << ", needs " << std::max(0.0, required);
            why << ")";
        }
        if (environment::boundsMargin(world.bounds(), b) < 0.0)
        {
            insideBounds = false;
            if (why.tellp() == 0)
                why << "segment " << i << " leaves the workspace bounds";
        }
    }
    result.staticFree = insideBounds && result.staticClearance >= required;
    // Moving: predicted along the path as flown, over the commit time.
    result.movingClearance = predictedClearance(path, request.time, settings.speed, request.movingObstacles,
                                                settings.vehicleRadius, kPredictionTimeStep, settings.commitTime);
    // A plan that only just clears a predicted obstacle is not trusted: predictions err.
    result.movingFree = result.movingClearance >= kMovingAcceptanceFraction * settings.movingObstacleMargin;
    if (!result.movingFree)
    {
        if (why.tellp() > 0)
            why << "; ";
        why << std::fixed;
        why.precision(2);
        why << "predicted clearance to a moving obstacle within " << settings.commitTime << " s is "
            << result.movingClearance << " m, less than " << kMovingAcceptanceFraction * settings.movingObstacleMargin
            << " m";
    }
    if (const std::string limits = limitViolation(path, request.heading, settings); !limits.empty())
    {
        result.withinLimits = false;
        if (why.tellp() > 0)
            why << "; ";
        why << limits;
    }
    result.reason = why.str();
    return result;
}

std::string limitViolation(const Path &path, const std::optional<Vec3> &heading, const LocalPlannerSettings &settings)
{
    if (!settings.turnLimit(settings.step) && !settings.maxClimbAngle)
        return "";
    constexpr double kMinSegment = 1e-3;
    constexpr double kDeg = 180.0 / M_PI;
    std::ostringstream why;
    why << std::fixed;
    why.precision(1);
    std::optional<Vec3> previous;
    // The length the turn into a segment is judged at (turnLimit): the shorter of the two
    // segments; from the heading, the segment's own.
    double previousLength = std::numeric_limits<double>::infinity();
    if (heading && heading->norm() > 0.5)
        previous = heading->normalized();
    for (std::size_t i = 1; i < path.size(); ++i)
    {
        const Vec3 d = path[i] - path[i - 1];
        if (d.norm() < kMinSegment)
            continue;
        if (settings.maxClimbAngle && !(settings.guidedClimb && d.norm() < kStationSegmentFraction * settings.step))
        {
            const double climb = climbAngle(d);
            if (climb > *settings.maxClimbAngle + kLimitTolerance)
            {
                why << "segment " << i - 1 << " climbs " << climb * kDeg << " deg, above the "
                    << *settings.maxClimbAngle * kDeg << " deg limit";
                return why.str();
            }
        }
        const bool fromHeading = previousLength == std::numeric_limits<double>::infinity();
        const std::optional<double> turnLimit =
            fromHeading ? settings.headingTurnLimit(d.norm()) : settings.turnLimit(std::min(previousLength, d.norm()));
        if (turnLimit && previous)
        {
            const double turn = angleBetween(*previous, d);
            if (turn > *turnLimit + kLimitTolerance)
            {
                why << "segment " << i - 1 << " turns " << turn * kDeg << " deg" << (i == 1 ? " from the heading" : "")
                    << ", above the " << *turnLimit * kDeg << " deg limit";
                if (settings.minTurnRadius)
                    why << " (a " << *settings.minTurnRadius << " m turn radius)";
                return why.str();
            }
        }
        previous = d;
        previousLength = d.norm();
    }
    return "";
}

std::optional<Path> evadePath(const environment::World &world, const LocalPlanRequest &request,
                              const LocalPlannerSettings &settings,
                              const std::function<double(const Vec3 &)> &speedAlong, double travelS, double judgedS)
{
    std::vector<Vec3> directions;
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
                if (x != 0 || y != 0 || z != 0)
                    directions.push_back(Vec3(x, y, z).normalized());
    // Straight away from the nearest predicted threat.
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto &o : request.movingObstacles)
    {
        const Vec3 away = request.position - o.predict(request.time);
        if (away.norm() < nearest && away.norm() > 1e-9)
        {
            nearest = away.norm();
            if (directions.size() == 26)
                directions.push_back(away.normalized());
            else
                directions.back() = away.normalized();
        }
    }
    // Sideways out of the nearest threat's way: a faster obstacle cannot be outrun, it can be
    // stepped aside from.
    const MovingObstacleEstimate *threat = nullptr;
    double threatDistance = std::numeric_limits<double>::infinity();
    for (const auto &o : request.movingObstacles)
    {
        const double d = (request.position - o.predict(request.time)).norm() - o.radius;
        if (d < threatDistance)
        {
            threatDistance = d;
            threat = &o;
        }
    }
    if (threat)
    {
        const Vec3 v = threat->predict(request.time + 0.5) - threat->predict(request.time);
        if (v.norm() > 1e-9)
        {
            const Vec3 side = v.cross(Vec3::UnitZ());
            if (side.norm() > 1e-9)
            {
                directions.push_back(side.normalized());
                directions.push_back(-side.normalized());
            }
            const Vec3 up = v.cross(side);
            if (up.norm() > 1e-9)
            {
                directions.push_back(up.normalized());
                directions.push_back(-up.normalized());
            }
        }
    }
    // Judge each direction over twice the commit time (unless told): first by the clearance
    // within the commit time, then by the clearance after it (where a myopic choice gets cornered).
    const double travel = travelS > 0.0 ? travelS : 2.0 * settings.commitTime;
    const double lookahead = judgedS > 0.0 ? judgedS : 2.0 * settings.commitTime;
    // How far a direction leaves the turn and climb limits (rad; 0 within them; the turn judged
    // over a step).
    const std::optional<double> turnLimit = settings.headingTurnLimit(settings.step);
    const auto excess = [&](const Vec3 &u)
    {
        double e = 0.0;
        if (turnLimit && request.heading && request.heading->norm() > 1e-9)
            e += std::max(0.0, angleBetween(*request.heading, u) - *turnLimit);
        if (settings.maxClimbAngle)
            e += std::max(0.0, climbAngle(u) - *settings.maxClimbAngle);
        return e;
    };
    std::optional<Path> best;
    constexpr double kWorst = -std::numeric_limits<double>::infinity();
    std::array<double, 4> bestScore{kWorst, kWorst, kWorst, kWorst};
    const auto choose = [&](const std::vector<Vec3> &among)
    {
        for (const Vec3 &u : among)
        {
            const double speed = speedAlong ? speedAlong(u) : settings.speed;
            const Path candidate{request.position, request.position + speed * travel * u};
            if (!world.segmentIsFree(candidate[0], candidate[1], settings.vehicleRadius, 0.0))
                continue;
            const double soon = predictedClearance(candidate, request.time, speed, request.movingObstacles,
                                                   settings.vehicleRadius, kPredictionTimeStep, settings.commitTime);
            const double later = predictedClearance(candidate, request.time, speed, request.movingObstacles,
                                                    settings.vehicleRadius, kPredictionTimeStep, lookahead);
            // Within the commit time only the sign and a margin matter; beyond that, more is
            // better. Of the directions that keep the margin throughout, an emergency takes the
            // one that leaves the limits least (a turn the vehicle can nearly make).
            const double margin = settings.movingObstacleMargin;
            const std::array<double, 4> score{std::min(soon, margin), std::min(later, margin), -excess(u), later};
            if (score > bestScore)
            {
                bestScore = score;
                best = candidate;
            }
        }
    };
    // Within the limits first; only when no such direction is predicted clear over both windows
    // (clear for the commit time and inside the threat after it is no escape), any.
    if (turnLimit || settings.maxClimbAngle)
    {
        std::vector<Vec3> withinLimits;
        for (const Vec3 &u : directions)
            if (limitViolation({request.position, request.position + u}, request.heading, settings).empty())
                withinLimits.push_back(u);
        choose(withinLimits);
        if (best && bestScore[0] >= 0.0 && bestScore[1] >= 0.0)
            return best;
    }
    choose(directions);
    return best;
}

} // namespace auvplan::local
