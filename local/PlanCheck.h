#pragma once
/**
 * @file PlanCheck.h
 * @brief The checks every local plan passes before it is handed out, and the fallback
 *        motions (hold, evade) that need no solver. Shared by all local planners.
 */

#include "local/LocalPlanner.h"

#include <functional>
#include <optional>
#include <string>

namespace auvplan::local
{
/** @brief Outcome of checking a plan. */
struct PlanCheckResult
{
    bool staticFree{false};      ///< every segment free by the world's exact check
    bool movingFree{false};      ///< predicted clear of moving obstacles over the commit time
    bool withinLimits{true};     ///< turns and climbs within settings.turnLimit / maxClimbAngle
    double staticClearance{0.0}; ///< smallest exact static clearance along the path (m); along a deforming
                                 ///< net, at least the required one when it keeps that (not the smallest)
    double movingClearance{0.0}; ///< smallest predicted clearance to moving obstacles (m)
    std::string reason;          ///< what fails, in words

    bool ok() const { return staticFree && movingFree && withinLimits; }
};

/**
 * @brief Why @p path cannot be flown from @p position at all, empty when it can: it is empty,
 *        has a non-finite state, or does not start at @p position (1e-6 m). The first check of
 *        checkPlan, and the mission's check of any planner's plan.
 */
std::string planStartProblem(const Path &path, const Vec3 &position);

/**
 * @brief Check @p path (starting at the vehicle) for @p request: exact static check of every
 *        segment with the vehicle radius (clearance to obstacles and the net >=
 *        min(kStaticAcceptanceFraction * safetyMargin, the clearance the vehicle has now), the
 *        centre inside the bounds), and the predicted clearance to every moving
 *        obstacle over settings.commitTime of flight (>= kMovingAcceptanceFraction *
 *        settings.movingObstacleMargin), sampled every 0.05 s; and the vehicle's limits when set
 *        (limitViolation).
 */
PlanCheckResult checkPlan(const environment::World &world, const Path &path, const LocalPlanRequest &request,
                          const LocalPlannerSettings &settings);

/**
 * @brief Why @p path breaks the vehicle's limits, empty when it does not: a segment climbing
 *        or diving more than settings.maxClimbAngle from the horizontal, or turning more than
 *        settings.turnLimit from the previous segment (the first one headingTurnLimit from @p heading, when
 *        the vehicle is moving). Segments shorter than 1 mm are left out; kLimitTolerance of slack.
 *        With settings.guidedClimb, the climb of a segment shorter than kStationSegmentFraction x
 *        settings.step is not judged: it is a station-keeping correction (a vehicle at a goal a few
 *        centimetres above or below it), which the guidance flies within the climb limit, and
 *        refusing it left the vehicle holding where it had drifted to.
 */
std::string limitViolation(const Path &path, const std::optional<Vec3> &heading, const LocalPlannerSettings &settings);

/** @brief With settings.guidedClimb, segments shorter than this share of settings.step are
 *         station-keeping corrections, their climb not judged (limitViolation). */
inline constexpr double kStationSegmentFraction = 0.1;

/** @brief Slack of limitViolation (rad): the NLP holds its limits to its own tolerance. */
inline constexpr double kLimitTolerance = 1e-3;

/** @brief A plan keeps at least this share of settings.safetyMargin from static obstacles and
 *         the net (or does not get closer than the vehicle already is). */
inline constexpr double kStaticAcceptanceFraction = 0.5;

/** @brief A plan's predicted clearance to moving obstacles must be at least this share of
 *         settings.movingObstacleMargin (the NLP keeps the whole margin). */
inline constexpr double kMovingAcceptanceFraction = 0.5;

/** @brief Time step of the moving-obstacle checks (s). */
inline constexpr double kPredictionTimeStep = 0.05;

/**
 * @brief The gradient of @p world's clearance (over @p scope) for a vehicle of radius @p radius
 *        at @p p, by central differences of step @p h (m); zero where the clearance is flat.
 */
Vec3 clearanceGradient(const environment::World &world, const Vec3 &p, double radius, unsigned scope, double h);

/**
 * @brief A short straight motion away from predicted danger: the statically free
 *        direction (26 grid directions and the one straight away from the nearest threat)
 *        with the largest predicted clearance over the commit time, among those within the
 *        vehicle's turn and climb limits when any is predicted clear over both the commit time
 *        and @p judgedS (else among all: an emergency). Nothing
 *        when no direction is statically free. Each direction u is flown at @p speedAlong(u)
 *        when given (the ground speed the vehicle makes that way in a current), else at
 *        settings.speed, for @p travelS seconds, and judged over @p judgedS seconds (holding at
 *        its end after it): first by the clearance within the commit time, then by the
 *        clearance over judgedS. Both default (0) to twice the commit time. In an emergency,
 *        of the directions that keep the moving-obstacle margin over both, the one that leaves
 *        the limits least.
 */
std::optional<Path> evadePath(const environment::World &world, const LocalPlanRequest &request,
                              const LocalPlannerSettings &settings,
                              const std::function<double(const Vec3 &)> &speedAlong = {}, double travelS = 0.0,
                              double judgedS = 0.0);

} // namespace auvplan::local
