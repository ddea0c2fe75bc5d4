#pragma once
/**
 * @file FlightCheck.h
 * @brief The check of a plan by the flight the vehicle expects to make of it, for a vehicle
 *        that cannot fly every plan it is given (a torpedo: it turns no tighter than its fins
 *        allow, cannot stop and loses its steering when it slows), and the escape turns the
 *        mission falls back on when a plan's flight is not safe. Written by hand.
 *
 * The plan check (local/PlanCheck.h) judges a plan's path. A fully actuated vehicle flies
 * close to its path (its tracking error is within the margins), so that is enough. A finned
 * vehicle does not: a plan that turns at once sends it on along its heading for seconds while
 * its rudder comes round. Its own prediction (VehicleModel::predictFlight: its model, its
 * guidance and controller, the current it estimates) is what it will do; the flight is judged
 * as a plan is: the static clearance (obstacles and the net, exact between the samples) at
 * least half the safety margin, or no less than the vehicle has now; the centre inside the
 * bounds; and the predicted clearance to the moving obstacles over the commit time (or the
 * longer horizon a caller sets, FlightRequirements::movingHorizon) at least half their margin,
 * or no less than now.
 *
 * The escapes are turns the vehicle can fly: arcs from its heading to either side at radii
 * wider than its full-rudder circle, and straight on, level, climbing or diving; the mission
 * picks the one whose expected flight is safe with the most room (escapeArcs, FlightJudgement).
 */

#include "environment/World.h"
#include "local/LocalPlanner.h"

#include <optional>
#include <string>
#include <vector>

namespace auvplan::mission
{
using environment::Vec3;

/** @brief How an expected flight fares. */
struct FlightJudgement
{
    bool safe{false};
    double staticClearance{0.0}; ///< smallest clearance to obstacles and the net along it (m)
    double movingClearance{0.0}; ///< smallest predicted clearance to moving obstacles over the horizon (m)
    /** How far the flight keeps beyond what it must (m): the least of the static and moving
        clearances less what each needs, and the bounds margin; < 0 when it is not safe. */
    double room{0.0};
    std::string reason; ///< what fails, in words (empty when safe)
};

/** @brief What an expected flight must keep (m): from static obstacles and the net, and from
 *         the moving obstacles over the horizon. */
struct FlightRequirements
{
    double staticClearance{0.0};
    double movingClearance{0.0};
    /** s after the request's time over which the moving obstacles are judged; none: the
        planner's commit time (settings.commitTime), as the plan check. */
    std::optional<double> movingHorizon;
};

/** @brief As the plan check: half of each margin of @p settings, or no less than the vehicle
 *         at @p request.position has now (see the file comment); from static obstacles and the
 *         net @p navigationError more (m: what its navigation may be off by; the flight is
 *         predicted where the vehicle believes it is). */
FlightRequirements flightRequirements(const environment::World &world, const local::LocalPlanRequest &request,
                                      const local::LocalPlannerSettings &settings, double navigationError = 0.0);

/** @brief Whether a flight's step from @p a to @p b (a vehicle of radius @p vehicleRadius)
 *         comes closer to obstacles or the net than @p required (exact) or ends outside the
 *         bounds: what judgeFlight refuses whatever follows, so a prediction may stop there. */
bool breaksStatic(const environment::World &world, const Vec3 &a, const Vec3 &b, double vehicleRadius,
                  const FlightRequirements &required);

/**
 * @brief Judge the expected flight @p samples (positions every @p sampleS seconds from
 *        @p request.time + @p startS) in @p world against @p required: the static clearance
 *        exact between the samples, the bounds, and the moving obstacles @p request perceives
 *        up to @p required.movingHorizon (or settings.commitTime) after request.time.
 */
FlightJudgement judgeFlight(const environment::World &world, const std::vector<Vec3> &samples, double sampleS,
                            double startS, const FlightRequirements &required, const local::LocalPlanRequest &request,
                            const local::LocalPlannerSettings &settings);

/**
 * @brief Escape paths from @p position along the horizontal @p heading, @p length metres
 *        long, a point every @p spacing metres: for each climb in @p climbs (rad, positive down:
 *        NED), straight on and arcs of each radius in @p radii to starboard and to port, in
 *        that order. The depth is held within [@p minDepth, @p maxDepth].
 */
std::vector<local::Path> escapeArcs(const Vec3 &position, const Vec3 &heading, const std::vector<double> &radii,
                                    const std::vector<double> &climbs, double length, double spacing, double minDepth,
                                    double maxDepth);

} // namespace auvplan::mission
