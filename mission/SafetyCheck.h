#pragma once
/**
 * @file SafetyCheck.h
 * @brief The independent safety check of a run: every executed trajectory, at a fine
 *        sub-step, against the true world (static obstacles by the exact swept-sphere check,
 *        the net, the bounds, the true positions of the moving obstacles) and against the
 *        other vehicles. It uses nothing the planners predicted.
 */

#include "environment/World.h"

#include <string>
#include <vector>

namespace auvplan::mission
{
struct TrajectorySample;

/** @brief A vehicle's executed trajectory. */
struct VehicleTrack
{
    std::string name;
    double radius{0.5};
    const std::vector<TrajectorySample> *trajectory{nullptr};  ///< time-ordered
};

/** @brief The verdict for one vehicle. */
struct SafetyReport
{
    bool collided{false};
    double minClearance{0.0};      ///< to static and moving obstacles, the net and other vehicles (m)
    std::string minClearanceWhat;  ///< e.g. "static obstacle 3 at t = 12.35 s"
    std::string firstCollision;    ///< what and when, when collided
    bool leftBounds{false};
};

/**
 * @brief Check every track; the trajectory between samples is linear in time, sampled every
 *        @p subStep seconds for moving obstacles and vehicles, exact for static geometry.
 */
std::vector<SafetyReport> checkTrajectories(const environment::World &world, const std::vector<VehicleTrack> &tracks,
                                            double subStep);

}  // namespace auvplan::mission
