#pragma once
/**
 * @file MotionModel.h
 * @brief How a moving obstacle moves: the three motion models of the scenario contract.
 *
 * Each model gives position and velocity at any time t (seconds from mission start) and a
 * bounding box of everything it sweeps over a time interval, which the world's broad phase
 * uses to find the moving obstacles that can come near a region during a horizon.
 */

#include "environment/Geometry.h"

#include <variant>
#include <vector>

namespace auvplan::environment
{
/** @brief p(t) = start + velocity * t. */
struct ConstantVelocityMotion
{
    Vec3 start{Vec3::Zero()};
    Vec3 velocity{Vec3::Zero()};
};

/** @brief p(t) = center + amplitude * sin(omega t + phase), per axis. */
struct SinusoidMotion
{
    Vec3 center{Vec3::Zero()};
    Vec3 amplitude{Vec3::Zero()};
    double omega{0.0};
    double phase{0.0};
};

/** @brief Piecewise linear in time through [t, x, y, z] rows, held at the ends. */
struct WaypointMotion
{
    std::vector<double> times; ///< strictly increasing
    std::vector<Vec3> points;  ///< same length as times, at least one
};

/** @brief One of the three motion models. */
class MotionModel
{
public:
    using Variant = std::variant<ConstantVelocityMotion, SinusoidMotion, WaypointMotion>;

    MotionModel() = default;
    explicit MotionModel(Variant model);

    /** @brief Position at time @p t. */
    Vec3 position(double t) const;
    /** @brief Velocity at time @p t (right derivative at waypoint times). */
    Vec3 velocity(double t) const;
    /** @brief A box containing every position over [t0, t1] (t0 <= t1); exact extremes. */
    Aabb sweptBounds(double t0, double t1) const;
    /** @brief An upper bound on the speed at any time. */
    double maxSpeed() const;
    /** @brief Name of the model as in the scenario format. */
    const char *name() const;

    const Variant &model() const { return model_; }

private:
    Variant model_{ConstantVelocityMotion{}};
};

/** @brief A moving obstacle: a sphere whose centre follows a motion model. */
struct MovingObstacle
{
    double radius{0.0};
    MotionModel motion;

    /** @brief The sphere at time @p t. */
    Sphere at(double t) const { return {motion.position(t), radius}; }
};

} // namespace auvplan::environment
