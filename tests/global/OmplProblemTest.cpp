// The world as OMPL sees it: sampling bounds, validity, the exact motion validator (and
// why OMPL's default one is not enough), seeded samplers.
#include "global/OmplProblem.h"

#include "tests/global/GlobalTestSupport.h"

#include <gtest/gtest.h>
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>

#include <deque>

namespace auvplan::global
{
namespace
{
namespace ob = ompl::base;

TEST(OmplProblemTest, SamplingBoundsAreTheWorldBoundsWithoutACage)
{
    const auto box = samplingBounds(PlanningClearance(test::sphereWorld(), 0.5, 0.2));
    EXPECT_EQ(box.min, Vec3(0, 0, 0));
    EXPECT_EQ(box.max, Vec3(20, 20, 10));
}

TEST(OmplProblemTest, SamplingBoundsShrinkToTheReachablePartOfTheCage)
{
    // Cage radius 10, depth 10, net clearance 1; vehicle 0.5 + clearance 0.5: reach 8 m.
    const auto box = samplingBounds(PlanningClearance(test::cageWorld(), 0.5, 0.5));
    EXPECT_EQ(box.min, Vec3(-8, -8, 0));
    EXPECT_EQ(box.max, Vec3(8, 8, 8));
}

class OmplSpaceTest : public ::testing::Test
{
protected:
    ob::State *state(const Vec3 &p)
    {
        states_.emplace_back(si->getStateSpace());
        setState(states_.back().get(), p);
        return states_.back().get();
    }

    PlanningClearance rule{test::sphereWorld(), 0.5, 0.2};
    ob::SpaceInformationPtr si = makeSpaceInformation(rule);

private:
    std::deque<ob::ScopedState<>> states_;
};

TEST_F(OmplSpaceTest, StatesRoundTrip)
{
    EXPECT_EQ(toVec3(state({1.5, -2, 3})), Vec3(1.5, -2, 3));
}

TEST_F(OmplSpaceTest, ValidityAndClearanceComeFromTheWorld)
{
    EXPECT_TRUE(si->isValid(state({2, 2, 0})));
    EXPECT_FALSE(si->isValid(state({10, 10, 7}))); // inside the sphere's clearance
    const auto &checker = *si->getStateValidityChecker();
    EXPECT_NEAR(checker.clearance(state({12.75, 10, 5})), 0.05, 1e-12);
    EXPECT_LT(checker.clearance(state({10, 10, 5})), 0.0);
    EXPECT_EQ(checker.getSpecs().clearanceComputationType, ob::StateValidityCheckerSpecs::EXACT);
}

TEST_F(OmplSpaceTest, MotionsAreCheckedExactly)
{
    EXPECT_TRUE(si->checkMotion(state({2, 2, 5}), state({18, 2, 5})));
    EXPECT_FALSE(si->checkMotion(state({2, 10, 5}), state({18, 10, 5})));
    // Grazing: 2.69 m from the centre fails (needs 2.7), 2.71 m passes.
    EXPECT_FALSE(si->checkMotion(state({2, 12.69, 5}), state({18, 12.69, 5})));
    EXPECT_TRUE(si->checkMotion(state({2, 12.71, 5}), state({18, 12.71, 5})));
}

TEST_F(OmplSpaceTest, TheLastValidStateIsJustBeforeTheObstacle)
{
    // Along y = z = 10/5 towards the sphere: blocked from x = 10 - 2.7 = 7.3.
    ob::ScopedState<> last(si->getStateSpace());
    std::pair<ob::State *, double> lastValid{last.get(), -1.0};
    EXPECT_FALSE(si->getMotionValidator()->checkMotion(state({2, 10, 5}), state({12, 10, 5}), lastValid));
    EXPECT_NEAR(toVec3(last.get()).x(), 7.3, ExactMotionValidator::kLastValidResolution);
    EXPECT_LE(toVec3(last.get()).x(), 7.3);
    EXPECT_NEAR(lastValid.second, 0.53, 1e-3);
    EXPECT_TRUE(rule.segmentIsFree({2, 10, 5}, toVec3(last.get())));
}

TEST(OmplMotionValidatorTest, OmplsDiscreteValidatorStepsOverAThinWallTheExactOneDoesNot)
{
    // A 0.13 m wall (the floor thickness of case3_narrow_passage.yaml) across the whole
    // workspace, placed between two of the states the discrete validator samples.
    const Vec3 from{-3, 10, 5};
    const Vec3 to{3, 10, 5};
    environment::WorldDescription description;
    description.bounds = {{-10, 0, 0}, {10, 20, 10}};
    auto probe = makeSpaceInformation(PlanningClearance(environment::World::create(description), 0.02, 0.0));
    ob::ScopedState<> a(probe->getStateSpace()), b(probe->getStateSpace());
    setState(a.get(), from);
    setState(b.get(), to);
    const unsigned samples = probe->getStateSpace()->validSegmentCount(a.get(), b.get());
    ASSERT_GE(samples, 4u);
    const double spacing = (to - from).norm() / samples;
    ASSERT_GT(spacing, 0.13 + 2 * 0.02 + 0.05); // the wall fits between two samples
    const double middle = from.x() + (samples / 2 + 0.5) * spacing;
    description.obstacles.push_back(environment::Box{{middle - 0.065, 0, 0}, {middle + 0.065, 20, 10}});
    const auto world = environment::World::create(description);

    const auto exact = makeSpaceInformation(PlanningClearance(world, 0.02, 0.0));
    EXPECT_FALSE(exact->checkMotion(a.get(), b.get())) << "the exact check sees the wall";

    auto discrete = makeSpaceInformation(PlanningClearance(world, 0.02, 0.0));
    discrete->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(discrete));
    discrete->setup();
    EXPECT_TRUE(discrete->checkMotion(a.get(), b.get())) << "OMPL's default validator steps over the wall";
}

TEST(OmplSamplerTest, ASeededSamplerRepeatsItsSamples)
{
    const auto si = makeSpaceInformation(PlanningClearance(test::sphereWorld(), 0.5, 0.2));
    const auto draw = [&](std::uint32_t seed)
    {
        SeededRealVectorStateSampler sampler(si->getStateSpace().get(), seed);
        ob::ScopedState<> s(si->getStateSpace());
        std::vector<Vec3> samples;
        for (int i = 0; i < 5; ++i)
        {
            sampler.sampleUniform(s.get());
            samples.push_back(toVec3(s.get()));
        }
        return samples;
    };
    EXPECT_EQ(draw(42), draw(42));
    EXPECT_NE(draw(42), draw(43));
}

TEST(OmplSamplerTest, TheSpaceUsesTheGivenSamplerSeeds)
{
    std::uint32_t next = 7;
    const auto si = makeSpaceInformation(PlanningClearance(test::sphereWorld(), 0.5, 0.2), [&next] { return next++; });
    const std::uint32_t before = next;
    const auto first = si->allocStateSampler();
    ASSERT_NE(std::dynamic_pointer_cast<SeededRealVectorStateSampler>(first), nullptr);
    EXPECT_EQ(next, before + 1);
}

} // namespace
} // namespace auvplan::global
