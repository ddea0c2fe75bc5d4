#pragma once
/**
 * @file Observer.h
 * @brief What each vehicle perceives of the moving world: the simulation holds the truth, a
 *        vehicle plans on what its Observer makes of it.
 *
 * ExactObserver is today's perception (everything, exactly): every moving obstacle at its true
 * position with the velocity by finite differences over one simulation step (or its true
 * motion model with `planner.prediction: known_motion`), and every other vehicle at its true
 * position with the velocity by finite differences over the last planner period. Sensors with
 * a range, a rate and noise are other implementations of the same seam.
 */

#include "environment/World.h"
#include "local/CollisionPrediction.h"
#include "verify/SafetyCheck.h"

#include <cstddef>
#include <vector>

namespace auvplan::mission
{
/** @brief Identifiers of other vehicles among moving-obstacle estimates start here. */
inline constexpr int kVehicleIdBase = 100000;

/** @brief Another vehicle as it truly is. */
struct VehicleTruth
{
    std::size_t index{0};
    double radius{0.5};
    environment::Vec3 position{environment::Vec3::Zero()};
    const std::vector<TrajectorySample> *trajectory{nullptr}; ///< what it flew so far, time-ordered, not empty
};

/** @brief Makes a vehicle's perception from the truth. */
class Observer
{
public:
    Observer() = default;
    virtual ~Observer() = default;
    Observer(const Observer &) = delete;
    Observer &operator=(const Observer &) = delete;

    /**
     * @brief The moving obstacles and the other vehicles as vehicle @p self perceives them at
     *        time @p t; @p window is its planner period (the span of its velocity estimates).
     */
    virtual std::vector<local::MovingObstacleEstimate>
    observe(std::size_t self, double t, const std::vector<VehicleTruth> &vehicles, double window) const = 0;
};

/** @brief Everything, exactly (see the file comment). */
class ExactObserver final : public Observer
{
public:
    /** @brief @p world must outlive the observer. */
    ExactObserver(const environment::World &world, double simulationStep, bool knownMotion);

    std::vector<local::MovingObstacleEstimate>
    observe(std::size_t self, double t, const std::vector<VehicleTruth> &vehicles, double window) const override;

private:
    const environment::World &world_;
    double simulationStep_;
    bool knownMotion_;
};

} // namespace auvplan::mission
