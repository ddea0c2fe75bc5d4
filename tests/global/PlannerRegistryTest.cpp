// The planner registry: built-in names, clear errors for unknown names, one-line
// registration of a user planner (the example's grid A*) and of an OMPL allocator.
#include "global/PlannerRegistry.h"

#include "examples/GridAStarPlanner.h"
#include "global/OmplPlannerRegistry.h"
#include "global/OmplPlanners.h"
#include "planners/Planners.h"
#include "tests/global/GlobalTestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/est/EST.h>

namespace auvplan::global
{
namespace
{
using ::testing::HasSubstr;

TEST(PlannerRegistryTest, TheBuiltInPlannersAreRegistered)
{
    const PlannerRegistry &registry = planners::globalPlanners();
    EXPECT_TRUE(registry.has(kDefaultGlobalPlanner));
    EXPECT_TRUE(registry.has("waypoints"));
    for (const std::string name : {"RRTstar", "InformedRRTstar", "BITstar", "ABITstar", "AITstar", "PRMstar",
                                   "LazyPRMstar", "RRTConnect", "FMT", "SPARStwo"})
        EXPECT_TRUE(registry.has(name)) << name;
    for (const auto &info : builtinOmplPlanners())
    {
        EXPECT_TRUE(registry.has(info.name)) << info.name;
        EXPECT_EQ(registry.description(info.name), info.description);
    }
    const std::vector<std::string> names = registry.names();
    EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
    EXPECT_GE(names.size(), builtinOmplPlanners().size() + 1);
}

TEST(PlannerRegistryTest, CreatedPlannersCarryTheirName)
{
    const auto world = test::sphereWorld();
    for (const std::string name : {"RRTstar", "BITstar", "waypoints"})
    {
        const auto planner = planners::globalPlanners().create(name, world);
        ASSERT_NE(planner, nullptr) << name;
        EXPECT_EQ(planner->name(), name);
        EXPECT_EQ(planner->world(), world);
    }
}

TEST(PlannerRegistryTest, AnUnknownNameGivesNullAndAClearErrorListingTheKnownNames)
{
    std::string error;
    EXPECT_EQ(planners::globalPlanners().create("rrtstar", test::sphereWorld(), &error), nullptr);
    EXPECT_THAT(error, HasSubstr("unknown global planner 'rrtstar'"));
    EXPECT_THAT(error, HasSubstr("did you mean 'RRTstar'?"));
    EXPECT_THAT(error, HasSubstr("known planners: "));
    EXPECT_THAT(error, HasSubstr("BITstar, "));
    EXPECT_THAT(error, HasSubstr("waypoints"));

    error.clear();
    EXPECT_EQ(planners::globalPlanners().create("Dijkstra", test::sphereWorld(), &error), nullptr);
    EXPECT_THAT(error, HasSubstr("unknown global planner 'Dijkstra'; known planners: "));
    EXPECT_EQ(planners::globalPlanners().create("Dijkstra", test::sphereWorld()), nullptr); // no error wanted
}

TEST(PlannerRegistryTest, MisuseThrows)
{
    PlannerRegistry registry;
    EXPECT_TRUE(registry.names().empty());
    EXPECT_THAT(registry.unknownNameMessage("x"), HasSubstr("(none)"));
    const PlannerFactory factory = examples::GridAStarPlanner::factory();
    registry.add("grid", factory);
    EXPECT_THROW(registry.add("grid", factory), std::invalid_argument);
    EXPECT_THROW(registry.add("", factory), std::invalid_argument);
    EXPECT_THROW(registry.add("empty", PlannerFactory{}), std::invalid_argument);
    EXPECT_THROW(registry.create("grid", nullptr), std::invalid_argument);
    EXPECT_THROW(addOmpl("nothing", ompl::base::PlannerAllocator{}, "", {}, registry), std::invalid_argument);
}

TEST(PlannerRegistryTest, AUserPlannerIsRegisteredWithOneLineAndPlansByName)
{
    // The planner of examples/custom_global_planner.cpp.
    PlannerRegistry registry;
    registry.add("gridAstar", examples::GridAStarPlanner::factory(), "A* on a grid");
    EXPECT_EQ(registry.description("gridAstar"), "A* on a grid");

    const mission::Scenario scenario = test::loadScenario("case1_cluttered");
    const auto planner = registry.create("gridAstar", scenario.world);
    ASSERT_NE(planner, nullptr);
    for (const test::Leg &leg : test::legsOf(scenario))
    {
        const PlanResult result = planner->plan(leg.request);
        test::expectFlyable(*scenario.world, leg.request, result, leg.label);
        // Deterministic: the same path again.
        EXPECT_EQ(planner->plan(leg.request).waypoints, result.waypoints);
    }

    // The process-wide registry takes it the same way.
    if (!planners::globalPlanners().has("gridAstar"))
        planners::globalPlanners().add("gridAstar", examples::GridAStarPlanner::factory(), "A* on a grid");
    EXPECT_NE(planners::globalPlanners().create("gridAstar", scenario.world), nullptr);
}

TEST(PlannerRegistryTest, TheUserPlannerReportsItsStatuses)
{
    examples::GridAStarPlanner planner(test::sphereWorld());
    PlanRequest request;
    request.start = {10, 10, 5};
    request.goal = {18, 18, 5};
    EXPECT_EQ(planner.plan(request).status, PlanStatus::InvalidStart);
    request.start = {2, 2, 5};
    request.goal = {10, 10, 6};
    EXPECT_EQ(planner.plan(request).status, PlanStatus::InvalidGoal);
    request.goal = {18, 18, 5};
    const PlanResult stopped = planner.plan(request, StopCondition([] { return true; }));
    EXPECT_EQ(stopped.status, PlanStatus::Timeout);
    EXPECT_THAT(stopped.message, HasSubstr("stopped"));
    EXPECT_EQ(planner.plan(request).status, PlanStatus::ExactSolution);
}

TEST(PlannerRegistryTest, AnOmplAllocatorIsPluggedInByName)
{
    PlannerRegistry registry;
    addOmpl(
        "EST", [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<ompl::geometric::EST>(si); },
        "OMPL EST", {}, registry);
    EXPECT_EQ(registry.description("EST"), "OMPL EST");
    const mission::Scenario scenario = test::loadScenario("case1_cluttered");
    const auto planner = registry.create("EST", scenario.world);
    ASSERT_NE(planner, nullptr);
    EXPECT_EQ(planner->name(), "EST");
    test::Leg leg = test::legsOf(scenario).front();
    const PlanResult result = planner->plan(leg.request);
    test::expectFlyable(*scenario.world, leg.request, result, "EST");
}

TEST(PlannerRegistryTest, CapabilitiesAreDeclaredNotInferredFromNames)
{
    const PlannerRegistry &registry = planners::globalPlanners();
    EXPECT_TRUE(registry.capabilities("waypoints").has(Capability::FollowsViaPoints));
    EXPECT_FALSE(registry.capabilities("waypoints").has(Capability::Sampling));
    EXPECT_FALSE(registry.capabilities("RRTstar").has(Capability::FollowsViaPoints));
    EXPECT_TRUE(registry.capabilities("RRTstar").has(Capability::Sampling));
    EXPECT_EQ(registry.capabilities("no such planner"), Capabilities{});

    // Optimising is what OMPL itself says of the planner (PlannerSpecs::optimizingPaths).
    auto space = std::make_shared<ompl::base::RealVectorStateSpace>(3);
    ompl::base::RealVectorBounds bounds(3);
    bounds.setLow(0.0);
    bounds.setHigh(1.0);
    space->setBounds(bounds);
    const auto si = std::make_shared<ompl::base::SpaceInformation>(space);
    for (const auto &info : builtinOmplPlanners())
    {
        const ompl::base::PlannerPtr planner = info.allocator(si);
        EXPECT_EQ(registry.capabilities(info.name).has(Capability::Optimising), planner->getSpecs().optimizingPaths)
            << info.name;
    }
}

TEST(PlannerRegistryTest, TheLocalPlannersComeFromTheSameCompositionPointWithTheSameRules)
{
    local::LocalPlannerRegistry &registry = planners::localPlanners();
    // Every built-in, before any scenario was loaded or mission run.
    EXPECT_EQ(registry.names(), (std::vector<std::string>{"apf", "nmpc", "rrt_replan"}));
    EXPECT_TRUE(registry.capabilities("nmpc").has(Capability::Optimising));
    EXPECT_FALSE(registry.capabilities("apf").has(Capability::Optimising));
    const local::LocalPlannerFactory factory = registry.entries().front().factory;
    EXPECT_THROW(registry.add("nmpc", factory), std::invalid_argument); // never silently replaced
    std::string error;
    EXPECT_EQ(registry.create("NMPC", test::sphereWorld(), local::LocalPlannerSettings{}, &error), nullptr);
    EXPECT_THAT(error, HasSubstr("unknown local planner 'NMPC' (did you mean 'nmpc'?); known planners: apf, nmpc, "
                                 "rrt_replan"));
    const auto planner = registry.create("rrt_replan", test::sphereWorld(), local::LocalPlannerSettings{});
    ASSERT_NE(planner, nullptr);
    EXPECT_EQ(planner->name(), "rrt_replan");
}

TEST(PlannerRegistryTest, OmplOptionsAreReadCheckedAndApplied)
{
    std::vector<OptionProblem> problems;
    const OmplPlannerOptions o =
        OmplPlannerOptions::read({{"simplify", "false"}, {"convergence_tolerance", "0.05"}}, &problems);
    EXPECT_TRUE(problems.empty());
    EXPECT_FALSE(o.simplify);
    EXPECT_DOUBLE_EQ(o.convergenceTolerance, 0.05);
    EXPECT_EQ(planners::globalPlanners().optionProblems("RRTstar", {{"simplfy", "false"}}).size(), 1u);
    EXPECT_TRUE(planners::globalPlanners().optionProblems("RRTstar", {{"smooth", "false"}}).empty());

    const auto planner = planners::globalPlanners().create("RRTstar", test::sphereWorld());
    planner->configure({{"try_straight_line", "false"}});
    const auto *ompl = dynamic_cast<const OmplPlanner *>(planner.get());
    ASSERT_NE(ompl, nullptr);
    EXPECT_FALSE(ompl->options().tryStraightLine);
    EXPECT_TRUE(ompl->options().simplify); // the rest are the defaults
}

} // namespace
} // namespace auvplan::global
