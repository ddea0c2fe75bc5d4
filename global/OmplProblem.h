#pragma once
/**
 * @file OmplProblem.h
 * @brief The world as OMPL sees it: a bounded 3-D real vector state space, a state validity
 *        checker from the world's clearance and a motion validator from its exact segment check.
 *
 * This header includes OMPL; only the OMPL planner, the benchmark and tests include it.
 */

#include "environment/World.h"
#include "global/PlanningClearance.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <cstdint>
#include <functional>

namespace auvplan::global
{
/** @brief The position stored in a RealVectorStateSpace(3) state. */
Vec3 toVec3(const ompl::base::State *state);

/** @brief Writes @p p into a RealVectorStateSpace(3) state. */
void setState(ompl::base::State *state, const Vec3 &p);

/**
 * @brief Where a vehicle centre can be: the world bounds, intersected (when there is a cage)
 *        with the box around the part of the cage the centre may reach (radius and depth
 *        less the net clearance, the vehicle radius and @p rule's clearance).
 */
environment::Aabb samplingBounds(const PlanningClearance &rule);

/**
 * @brief Validity from the world's static clearance (PlanningClearance::stateIsFree); also
 *        gives OMPL the clearance (exact: distance-based).
 */
class WorldValidityChecker : public ompl::base::StateValidityChecker
{
public:
    WorldValidityChecker(const ompl::base::SpaceInformationPtr &si, PlanningClearance rule);

    bool isValid(const ompl::base::State *state) const override;
    double clearance(const ompl::base::State *state) const override;

private:
    PlanningClearance rule_;
};

/**
 * @brief Motion validity from the world's exact swept-sphere segment check (no sampling:
 *        OMPL's DiscreteMotionValidator checks states at a resolution and can step over a
 *        wall thinner than that).
 */
class ExactMotionValidator : public ompl::base::MotionValidator
{
public:
    ExactMotionValidator(const ompl::base::SpaceInformationPtr &si, PlanningClearance rule);

    bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2) const override;

    /** @brief As above; on failure the last valid point is found by bisection to kLastValidResolution. */
    bool checkMotion(const ompl::base::State *s1, const ompl::base::State *s2,
                     std::pair<ompl::base::State *, double> &lastValid) const override;

    /** @brief Length (m) to which checkMotion(s1, s2, lastValid) locates the last valid point. */
    static constexpr double kLastValidResolution = 1e-3;

private:
    PlanningClearance rule_;
};

/** @brief A uniform sampler over a real vector space with its own seed (not OMPL's global one). */
class SeededRealVectorStateSampler : public ompl::base::RealVectorStateSampler
{
public:
    SeededRealVectorStateSampler(const ompl::base::StateSpace *space, std::uint32_t seed);
};

/** @brief Gives each state sampler a seed: called once per sampler OMPL allocates. */
using SamplerSeedSource = std::function<std::uint32_t()>;

/**
 * @brief The space information for planning under @p rule: RealVectorStateSpace(3) bounded
 *        by samplingBounds(), WorldValidityChecker, ExactMotionValidator, set up. When
 *        @p samplerSeeds is given, every state sampler of the space is a
 *        SeededRealVectorStateSampler seeded from it.
 */
ompl::base::SpaceInformationPtr makeSpaceInformation(const PlanningClearance &rule,
                                                     SamplerSeedSource samplerSeeds = {});

} // namespace auvplan::global
