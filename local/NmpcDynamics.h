#pragma once
/**
 * @file NmpcDynamics.h
 * @brief The dynamic formulation's terms (`planner.local.model: dynamic`): what the NLP adds to
 *        the thesis's when it knows the vehicle's dynamics and the current it estimates.
 *
 * The plan is flown at one ground speed v along it (chosen each cycle so the vehicle can hold
 * it in the current, NmpcPlanner), so segment i = s_{i+1} - s_i = d_i takes |d_i| / v and the
 * vehicle moves through the water at
 *
 *   w_i = v d_i / |d_i| - c                   (c: the current it estimates, NED)
 *
 * Two rows per segment (three for a finned vehicle), on the states the thesis's NLP already
 * has (the Hessian stays banded):
 *  - water speed: |w_i|^2 <= U^2, U what it can hold through the water (a share of it);
 *  - thrust: the force of the reduced model (dynamics/TranslationalModel.h) for the
 *    acceleration a_i = (w_i - w_{i-1}) / tau_i between segment midpoints,
 *    tau_i = (|d_{i-1}| + |d_i|) / (2 v), with w_{-1} the vehicle's water velocity now and
 *    tau_0 = |d_0| / (2 v), and the damping at the interval's middle (w_{i-1} + w_i) / 2 (the
 *    velocity goes from one to the other between the midpoints; the midpoint rule):
 *    thrustUse(F_i, (w_{i-1} + w_i) / 2) <= a share of the
 *    limit (the rest is the tracking controller's, for what the model leaves out). The first
 *    row is relaxed to what the initial guess needs when that is more (the vehicle may be
 *    moving in a way no plan can undo at once; never below the share).
 *  - fins (a finned vehicle, model.turnRadius R): its acceleration across its water velocity
 *    at that corner within what a turn of radius R through the water needs (finUse <= 1).
 * All are smooth where |d_i| > 0; the minimum segment length keeps them so.
 *
 * Exact first and second derivatives by forward-mode automatic differentiation (Eigen's
 * AutoDiffScalar, nested for the Hessian) of these templates: the formulas are the single
 * source, nothing is differentiated by hand.
 */

#include "dynamics/TranslationalModel.h"
#include "environment/Geometry.h"

#include <cmath>

namespace auvplan::local
{
using environment::Vec3;

/** @brief What the dynamic formulation knows in one cycle. */
struct DynamicTerms
{
    dynamics::TranslationalModel model;
    double groundSpeed{0.5};                 ///< v, m/s over ground along the plan
    Vec3 current{Vec3::Zero()};              ///< c, NED m/s, estimated, constant over the horizon
    Vec3 initialWaterVelocity{Vec3::Zero()}; ///< w_{-1}: over ground now, less c
    double maxWaterSpeed{0.0};               ///< U
    double maxThrustUse{0.7};                ///< share of the thrust limit the plan may use
    double firstThrustUse{0.7};              ///< the first row's bound (>= maxThrustUse)
    double maxFinUse{0.49};                  ///< the fin rows' bound (the square of the share of the tightest turn)
    double firstFinUse{0.49};                ///< the first fin row's bound (>= maxFinUse)

    /** @brief w for segment @p d (any scalar type). */
    template <class T> Eigen::Matrix<T, 3, 1> waterVelocity(const Eigen::Matrix<T, 3, 1> &d) const
    {
        using std::sqrt;
        const T length = sqrt(d.squaredNorm() + T(1e-12));
        return d * (T(groundSpeed) / length) - current.cast<T>();
    }

    /** @brief |w|^2 of segment @p d. */
    template <class T> T waterSpeedSquared(const Eigen::Matrix<T, 3, 1> &d) const
    {
        return waterVelocity(d).squaredNorm();
    }

    /** @brief The force (NED, N) the reduced model needs at the corner s_i of the states
     *         @p before (s_{i-1}), @p at (s_i), @p after (s_{i+1}), and in @p middle the water
     *         velocity its damping is taken at; @p first: i = 0, w_{-1} = initialWaterVelocity and
     *         @p before unused. */
    template <class T>
    Eigen::Matrix<T, 3, 1> cornerForce(bool first, const Eigen::Matrix<T, 3, 1> &before,
                                       const Eigen::Matrix<T, 3, 1> &at, const Eigen::Matrix<T, 3, 1> &after,
                                       Eigen::Matrix<T, 3, 1> &middle) const
    {
        Eigen::Matrix<T, 3, 1> acceleration;
        corner(first, before, at, after, acceleration, middle);
        return model.force(acceleration, middle);
    }

    /** @brief The corner's acceleration a = (w_i - w_{i-1}) / tau_i and its middle water
     *         velocity (w_{i-1} + w_i) / 2 (the arguments as for cornerForce). */
    template <class T>
    void corner(bool first, const Eigen::Matrix<T, 3, 1> &before, const Eigen::Matrix<T, 3, 1> &at,
                const Eigen::Matrix<T, 3, 1> &after, Eigen::Matrix<T, 3, 1> &acceleration,
                Eigen::Matrix<T, 3, 1> &middle) const
    {
        using std::sqrt;
        const Eigen::Matrix<T, 3, 1> dNext = after - at;
        const T lNext = sqrt(dNext.squaredNorm() + T(1e-12));
        const Eigen::Matrix<T, 3, 1> wNext = waterVelocity(dNext);
        Eigen::Matrix<T, 3, 1> wPrevious;
        T tau;
        if (first)
        {
            wPrevious = initialWaterVelocity.cast<T>();
            tau = lNext / T(2.0 * groundSpeed);
        }
        else
        {
            const Eigen::Matrix<T, 3, 1> dPrevious = at - before;
            wPrevious = waterVelocity(dPrevious);
            tau = (sqrt(dPrevious.squaredNorm() + T(1e-12)) + lNext) / T(2.0 * groundSpeed);
        }
        middle = T(0.5) * (wPrevious + wNext);
        acceleration = (wNext - wPrevious) / tau;
    }

    /** @brief The share of its thrust limit the vehicle needs at that corner (the NLP's row). */
    template <class T>
    T thrustUse(bool first, const Eigen::Matrix<T, 3, 1> &before, const Eigen::Matrix<T, 3, 1> &at,
                const Eigen::Matrix<T, 3, 1> &after) const
    {
        Eigen::Matrix<T, 3, 1> middle;
        const Eigen::Matrix<T, 3, 1> f = cornerForce(first, before, at, after, middle);
        return model.thrustUse(f, middle);
    }

    /**
     * @brief How much of its fins' turn a finned vehicle needs at that corner (the NLP's row,
     *        <= 1 within the limit): its acceleration across its water velocity at the
     *        interval's middle, over what a turn of model.turnRadius R at that speed needs,
     *        squared: |a_perp|^2 R^2 / |w|^4 (a = (w_i - w_{i-1}) / tau_i as for the thrust).
     *        The turn is judged through the water, where the fins turn the vehicle: over ground
     *        a current bends the same turn into a trochoid. Slower through the water, a finned
     *        vehicle turns no tighter (fin force and damping both grow with |w|^2), and at no
     *        speed through the water it does not turn at all.
     */
    template <class T>
    T finUse(bool first, const Eigen::Matrix<T, 3, 1> &before, const Eigen::Matrix<T, 3, 1> &at,
             const Eigen::Matrix<T, 3, 1> &after) const
    {
        Eigen::Matrix<T, 3, 1> a, middle;
        corner(first, before, at, after, a, middle);
        const T speed2 = middle.squaredNorm() + T(kFinSpeedFloor * kFinSpeedFloor);
        const T along = a.dot(middle);
        const T across2 = a.squaredNorm() - along * along / speed2;
        const double r = model.turnRadius ? *model.turnRadius : 0.0;
        return across2 * T(r * r) / (speed2 * speed2);
    }

    /** m/s: the fin row's |w| never below this (a vehicle at rest in the water cannot turn,
        and the row stays finite). */
    static constexpr double kFinSpeedFloor = 0.05;

    /** @brief The force (NED, N) at that corner (diagnostics, tests). */
    Vec3 force(bool first, const Vec3 &before, const Vec3 &at, const Vec3 &after) const
    {
        Vec3 middle;
        return cornerForce(first, before, at, after, middle);
    }

    /** @brief Empty when usable, else why. */
    std::string validate() const;
};

} // namespace auvplan::local
