#pragma once
/**
 * @file VehicleModel.h
 * @brief The simulated vehicle: how it moves when it flies its local plan. The mission asks
 *        it for one thing per simulation step, step(); the planners see only its position
 *        and the direction of its last step.
 *
 * KinematicVehicle is today's model (the thesis's case studies): it flies the plan exactly,
 * at its speed along the path. A dynamic model (mass, damping, thrust limits, current) is
 * another implementation of the same seam.
 */

#include "local/Path.h"

#include <memory>
#include <string>

namespace auvplan::mission
{
using environment::Vec3;

/** @brief A simulated vehicle. Not copyable. */
class VehicleModel
{
public:
    VehicleModel() = default;
    virtual ~VehicleModel() = default;
    VehicleModel(const VehicleModel &) = delete;
    VehicleModel &operator=(const VehicleModel &) = delete;

    /** @brief "kinematic", ... */
    virtual std::string name() const = 0;

    /** @brief From now on, fly @p plan from its start (a single state: hold there). */
    virtual void follow(const local::Path &plan) = 0;

    /** @brief Advance @p dt seconds. */
    virtual void step(double dt) = 0;

    /** @brief Where the vehicle is (the true position). */
    virtual Vec3 position() const = 0;

    /** @brief The movement of the last step (zero at rest): the vehicle's heading. */
    virtual Vec3 lastStep() const = 0;

    /** @brief What is left of the plan being flown, from where the vehicle is on it (fewer
     *         than two states when nothing is left). */
    virtual local::Path remainingPlan() const = 0;
};

/** @brief Flies the plan exactly, at @p speed along the path (the thesis's vehicle). */
class KinematicVehicle final : public VehicleModel
{
public:
    KinematicVehicle(const Vec3 &start, double speed);

    std::string name() const override { return "kinematic"; }
    void follow(const local::Path &plan) override;
    void step(double dt) override;
    Vec3 position() const override { return position_; }
    Vec3 lastStep() const override { return lastStep_; }
    local::Path remainingPlan() const override;

private:
    double speed_;
    Vec3 position_;
    Vec3 lastStep_{Vec3::Zero()};
    local::Polyline plan_; ///< flown from its start
    double progress_{0.0}; ///< arc length flown along it
};

} // namespace auvplan::mission
