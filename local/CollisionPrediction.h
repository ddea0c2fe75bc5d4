#pragma once
/**
 * @file CollisionPrediction.h
 * @brief Collision Prediction (thesis Section 9.3, Algorithm 3): time-stamp the path,
 *        predict where moving obstacles will be, and find where they meet the vehicle.
 *
 * The thesis's planner turns each predicted collision into a static obstacle at the
 * collision point. auvplan also re-runs the prediction along the optimised path (the gap
 * named in the thesis's Section 16) and along the path as flown, finely in time.
 */

#include "environment/MotionModel.h"
#include "local/Path.h"

#include <vector>

namespace auvplan::local
{
/** @brief What a vehicle knows of a moving obstacle (another vehicle, fish, an ROV ...). */
struct MovingObstacleEstimate
{
    int id{0}; ///< stable identifier (moving obstacle index, or vehicle number)
    double radius{0.0};
    Vec3 position{Vec3::Zero()}; ///< observed at observedAt
    Vec3 velocity{Vec3::Zero()}; ///< observed (e.g. finite differences)
    double observedAt{0.0};
    /** When set, the true motion model predicts (planner.prediction: known_motion). */
    const environment::MotionModel *knownMotion{nullptr};

    /** @brief eq. (15): x_j^{t} = x_j + xdot_j (t - t_obs), or the known motion. */
    Vec3 predict(double t) const
    {
        return knownMotion ? knownMotion->position(t) : Vec3(position + velocity * (t - observedAt));
    }
};

/** @brief A predicted meeting of the vehicle and a moving obstacle. */
struct PredictedCollision
{
    int obstacleId{0};
    int state{0};                        ///< the path state it happens at (nearest)
    double time{0.0};                    ///< when
    Vec3 obstaclePosition{Vec3::Zero()}; ///< where the obstacle will be then
    double obstacleRadius{0.0};
    double distance{0.0}; ///< centre distance vehicle - obstacle then
};

/**
 * @brief Algorithm 3: for every state x_i reached at times[i] and every obstacle j, a
 *        collision when ||x_i - x_j^{t_i}|| <= r_robot + r_j^obs (+ margin).
 */
std::vector<PredictedCollision> collisionPrediction(const Path &states, const std::vector<double> &times,
                                                    const std::vector<MovingObstacleEstimate> &obstacles,
                                                    double vehicleRadius, double margin);

/**
 * @brief The same along the path as flown at @p speed from @p startTime, sampled every
 *        @p timeStep up to @p timeHorizon seconds ahead (between states too). At most one
 *        collision per obstacle and state. A path of one state means holding position.
 */
std::vector<PredictedCollision> predictCollisionsAlongPath(const Path &path, double startTime, double speed,
                                                           const std::vector<MovingObstacleEstimate> &obstacles,
                                                           double vehicleRadius, double margin, double timeStep,
                                                           double timeHorizon);

/**
 * @brief Smallest predicted clearance (centre distance minus both radii) to any obstacle
 *        while flying @p path from @p startTime for @p timeHorizon seconds (holding at the end).
 */
double predictedClearance(const Path &path, double startTime, double speed,
                          const std::vector<MovingObstacleEstimate> &obstacles, double vehicleRadius, double timeStep,
                          double timeHorizon);

} // namespace auvplan::local
