// The OMPL-backed global planner: every leg of every shipped scenario, reproducibility per
// seed (in one process, after other plans, across processes and threads), time limits,
// invalid requests, cost thresholds, and every built-in OMPL planner on case study 1.
#include "global/OmplPlanner.h"

#include "global/OmplPlanners.h"
#include "global/PlannerRegistry.h"
#include "local/Path.h"
#include "planners/Planners.h"
#include "tests/global/GlobalTestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <thread>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace auvplan::global
{
namespace
{
using ::testing::AnyOf;
using ::testing::HasSubstr;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::unique_ptr<OmplPlanner> makeOmplPlanner(const std::string &name, const environment::WorldPtr &world,
                                             const OmplPlannerOptions &options = {})
{
    std::unique_ptr<GlobalPlanner> created = planners::globalPlanners().create(name, world);
    auto *ompl = dynamic_cast<OmplPlanner *>(created.get());
    if (!ompl)
        throw std::runtime_error(name + " is not an OMPL planner");
    created.release();
    std::unique_ptr<OmplPlanner> planner(ompl);
    planner->setOptions(options);
    return planner;
}

/// Options that make OMPL plan every leg, also those whose straight line is free.
OmplPlannerOptions alwaysSample()
{
    OmplPlannerOptions options;
    options.tryStraightLine = false;
    return options;
}

class ShippedScenarioTest : public ::testing::TestWithParam<std::string>
{
};

/// CPU time of the calling thread (s): planning work, whatever else the machine runs.
double threadCpuSeconds()
{
    timespec now{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
    return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

TEST_P(ShippedScenarioTest, EveryLegSucceedsForTwentySeedsWithinOneSecond)
{
    const mission::Scenario scenario = test::loadScenario(GetParam());
    // OMPL plans every leg here, also the open-water ones the straight-line shortcut would solve.
    const auto planner = makeOmplPlanner(scenario.planner.global.algorithm, scenario.world, alwaysSample());
    for (test::Leg leg : test::legsOf(scenario))
    {
        // Stop at the first solution (keeps CI fast): RRT* would otherwise refine until it
        // converges; the default settings are covered by DefaultSettingsSolveEveryLeg.
        leg.request.costThreshold = kInfinity;
        // "Within 1 s of planning" is measured as the planning thread's CPU time, so that a
        // loaded CI machine (ctest runs tests in parallel) does not fail it; the wall-clock
        // limit is only a guard. Unloaded, the slowest leg (case3, seed 6) takes about 0.45 s.
        leg.request.timeLimitS = 5.0;
        for (std::uint64_t seed = 1; seed <= 20; ++seed)
        {
            leg.request.seed = seed;
            const double cpuBefore = threadCpuSeconds();
            const PlanResult result = planner->plan(leg.request);
            const double cpu = threadCpuSeconds() - cpuBefore;
            const std::string label = leg.label + " seed " + std::to_string(seed);
            test::expectFlyable(*scenario.world, leg.request, result, label);
            EXPECT_LE(cpu, 1.0) << label << " (wall " << result.planningTimeS << " s)";
            EXPECT_EQ(result.seed, seed);
            EXPECT_EQ(result.planner, scenario.planner.global.algorithm);
        }
    }
}

TEST_P(ShippedScenarioTest, DefaultSettingsSolveEveryLeg)
{
    const mission::Scenario scenario = test::loadScenario(GetParam());
    const auto planner = planners::globalPlanners().create(scenario.planner.global.algorithm, scenario.world);
    ASSERT_NE(planner, nullptr);
    for (test::Leg leg : test::legsOf(scenario))
    {
        // The scenario's settings, with a generous time limit against a loaded machine:
        // convergence ends RRT* long before it.
        leg.request.timeLimitS = std::max(leg.request.timeLimitS, 5.0);
        const PlanResult result = planner->plan(leg.request);
        test::expectFlyable(*scenario.world, leg.request, result, leg.label);
        // Every shipped leg keeps the scenario's clearance along the whole path.
        EXPECT_TRUE(scenario.world->pathIsFree(result.waypoints, leg.request.vehicleRadius + leg.request.clearance))
            << leg.label;
    }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, ShippedScenarioTest, ::testing::ValuesIn(test::shippedScenarioNames()),
                         [](const auto &param) { return param.param; });

/// Case study 1's leg, planned with RRT* to convergence (an ending that does not depend on the clock).
PlanRequest convergingCase1Request(std::uint64_t seed)
{
    const mission::Scenario scenario = test::loadScenario("case1_cluttered");
    PlanRequest request = test::legsOf(scenario).front().request;
    request.seed = seed;
    request.timeLimitS = 60.0;
    return request;
}

TEST(OmplDeterminismTest, TheSameSeedGivesTheSamePathAfterOtherPlans)
{
    const auto world = test::loadScenario("case1_cluttered").world;
    const PlanRequest request = convergingCase1Request(11);
    const auto planner = makeOmplPlanner("RRTstar", world);
    const PlanResult first = planner->plan(request);
    ASSERT_TRUE(first.usable()) << first.message;
    EXPECT_EQ(planner->lastStatistics().stopReason, "converged");

    // Other plans in between: other seeds, other planners, other worlds.
    PlanRequest other = request;
    other.seed = 12;
    EXPECT_TRUE(planner->plan(other).usable());
    other.costThreshold = kInfinity;
    EXPECT_TRUE(makeOmplPlanner("BITstar", world)->plan(other).usable());
    PlanRequest aroundTheSphere;
    aroundTheSphere.start = {2, 10, 5};
    aroundTheSphere.goal = {18, 10, 5};
    EXPECT_TRUE(makeOmplPlanner("RRTConnect", test::sphereWorld())->plan(aroundTheSphere).usable());

    const PlanResult again = makeOmplPlanner("RRTstar", world)->plan(request);
    ASSERT_TRUE(again.usable()) << again.message;
    EXPECT_EQ(again.waypoints, first.waypoints);
    EXPECT_EQ(again.length, first.length);
}

TEST(OmplDeterminismTest, DifferentSeedsUsuallyGiveDifferentPaths)
{
    const auto world = test::loadScenario("case1_cluttered").world;
    const auto planner = makeOmplPlanner("RRTstar", world);
    std::set<std::vector<double>> distinct;
    for (std::uint64_t seed = 1; seed <= 5; ++seed)
    {
        PlanRequest request = convergingCase1Request(seed);
        request.costThreshold = kInfinity;
        const PlanResult result = planner->plan(request);
        ASSERT_TRUE(result.usable()) << result.message;
        std::vector<double> flat;
        for (const Vec3 &p : result.waypoints)
            flat.insert(flat.end(), {p.x(), p.y(), p.z()});
        distinct.insert(flat);
    }
    EXPECT_GE(distinct.size(), 3u);
}

TEST(OmplDeterminismTest, TheBenchmarkedSingleThreadedPlannersAreReproducible)
{
    const auto world = test::loadScenario("case1_cluttered").world;
    for (const std::string name : {"InformedRRTstar", "BITstar", "RRTConnect", "FMT"})
    {
        PlanRequest request = convergingCase1Request(5);
        const PlanResult first = makeOmplPlanner(name, world)->plan(request);
        const PlanResult second = makeOmplPlanner(name, world)->plan(request);
        ASSERT_TRUE(first.usable()) << name << ": " << first.message;
        EXPECT_EQ(first.waypoints, second.waypoints) << name;
    }
}

std::string serialise(const std::vector<Vec3> &waypoints)
{
    std::ostringstream out;
    out.precision(17);
    for (const Vec3 &p : waypoints)
        out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    return out.str();
}

/// Not a test of its own: the child process of TheSameSeedGivesTheSamePathInAnotherProcess.
TEST(OmplDeterminismChild, WritesItsPlan)
{
    const char *out = std::getenv("AUVPLAN_TEST_PLAN_OUT");
    if (!out)
        GTEST_SKIP() << "runs only as the child of TheSameSeedGivesTheSamePathInAnotherProcess";
    const auto world = test::loadScenario("case1_cluttered").world;
    const PlanResult result = makeOmplPlanner("RRTstar", world)->plan(convergingCase1Request(11));
    ASSERT_TRUE(result.usable()) << result.message;
    std::ofstream(out) << serialise(result.waypoints);
}

TEST(OmplDeterminismTest, TheSameSeedGivesTheSamePathInAnotherProcess)
{
    const auto world = test::loadScenario("case1_cluttered").world;
    // A plan first, so that this process's OMPL state differs from the fresh child's.
    EXPECT_TRUE(makeOmplPlanner("RRTstar", world)->plan(convergingCase1Request(3)).usable());
    const PlanResult here = makeOmplPlanner("RRTstar", world)->plan(convergingCase1Request(11));
    ASSERT_TRUE(here.usable()) << here.message;

    const std::string file = std::string(AUVPLAN_BINARY_DIR) + "/global_determinism_child_" +
                             std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + ".txt";
    std::remove(file.c_str());
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    const std::string command = "AUVPLAN_TEST_PLAN_OUT='" + file + "' '" + self +
                                "' --gtest_filter=OmplDeterminismChild.WritesItsPlan > /dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    std::ifstream in(file);
    ASSERT_TRUE(in) << "the child wrote no plan to " << file;
    std::stringstream child;
    child << in.rdbuf();
    std::remove(file.c_str());
    EXPECT_EQ(child.str(), serialise(here.waypoints));
}

TEST(OmplDeterminismTest, ConcurrentPlansAreSerialisedAndStillReproducible)
{
    const auto world = test::loadScenario("case1_cluttered").world;
    const auto planFor = [&](std::uint64_t seed)
    {
        PlanRequest request = convergingCase1Request(seed);
        request.costThreshold = kInfinity;
        return makeOmplPlanner("RRTstar", world)->plan(request).waypoints;
    };
    const std::vector<Vec3> expected1 = planFor(1);
    const std::vector<Vec3> expected2 = planFor(2);
    std::vector<Vec3> got1, got2;
    std::thread a([&] { got1 = planFor(1); });
    std::thread b([&] { got2 = planFor(2); });
    a.join();
    b.join();
    EXPECT_EQ(got1, expected1);
    EXPECT_EQ(got2, expected2);
}

PlanRequest narrowPassageRequest()
{
    const mission::Scenario scenario = test::loadScenario("case3_narrow_passage");
    return test::legsOf(scenario).front().request;
}

TEST(OmplTimeLimitTest, AMillisecondOnAHardProblemIsATimeoutWithoutAPath)
{
    const auto world = test::trapWorld();
    for (const std::string name : {"RRTstar", "InformedRRTstar", "BITstar", "PRMstar", "RRTConnect"})
    {
        const auto planner = makeOmplPlanner(name, world);
        for (std::uint64_t seed = 1; seed <= 5; ++seed)
        {
            PlanRequest request = test::trapRequest();
            request.timeLimitS = 0.001;
            request.seed = seed;
            const PlanResult result = planner->plan(request);
            EXPECT_EQ(result.status, PlanStatus::Timeout) << name << " seed " << seed << ": " << result.message;
            EXPECT_TRUE(result.waypoints.empty()) << name;
            EXPECT_FALSE(result.usable());
            EXPECT_THAT(result.message, HasSubstr("time limit of 0.001 s")) << name;
            EXPECT_LT(result.planningTimeS, 0.1) << name;
        }
    }
}

TEST(OmplTimeLimitTest, TheHardProblemIsSolvableGivenTime)
{
    const auto world = test::trapWorld();
    PlanRequest request = test::trapRequest();
    request.timeLimitS = 60.0; // about 1 s in a release build, 5 s with the sanitizers
    request.costThreshold = kInfinity;
    const PlanResult result = makeOmplPlanner("RRTConnect", world)->plan(request);
    test::expectFlyable(*world, request, result, "trap");
}

TEST(OmplTimeLimitTest, ApproximateSolutionsAreCheckedPartialPathsWhenAskedFor)
{
    const auto world = test::loadScenario("case3_narrow_passage").world;
    OmplPlannerOptions options;
    options.approximateSolutions = true;
    const auto planner = makeOmplPlanner("RRTstar", world, options);
    int approximate = 0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed)
    {
        PlanRequest request = narrowPassageRequest();
        request.timeLimitS = 0.02;
        request.seed = seed;
        const PlanResult result = planner->plan(request);
        ASSERT_THAT(result.status,
                    AnyOf(PlanStatus::ApproximateSolution, PlanStatus::Timeout, PlanStatus::ExactSolution))
            << result.message;
        if (result.status != PlanStatus::ApproximateSolution)
            continue;
        ++approximate;
        EXPECT_FALSE(result.usable());
        ASSERT_GE(result.waypoints.size(), 2u);
        EXPECT_EQ(result.waypoints.front(), request.start);
        EXPECT_NE(result.waypoints.back(), request.goal);
        EXPECT_TRUE(world->pathIsFree(result.waypoints, request.vehicleRadius, 0.0));
        EXPECT_THAT(result.message, HasSubstr("from the goal"));
    }
    EXPECT_GT(approximate, 0);
}

TEST(OmplTimeLimitTest, TheCallersStopConditionEndsPlanning)
{
    const auto world = test::loadScenario("case3_narrow_passage").world;
    const auto planner = makeOmplPlanner("RRTstar", world);
    const PlanResult result = planner->plan(narrowPassageRequest(), StopCondition([] { return true; }));
    EXPECT_EQ(result.status, PlanStatus::Timeout);
    EXPECT_THAT(result.message, HasSubstr("stop condition"));
    EXPECT_EQ(planner->lastStatistics().stopReason, "stop condition");
}

// An iteration limit ends planning where the time limit would have, but at the same point on
// any machine under any load: a solve slowed down (the caller's stop condition sleeps on every
// iteration) ends with the same partial path as one at full speed (deterministic runs, where
// a 10 s time limit had let the machine's load decide whether a leg was planned).
TEST(OmplTimeLimitTest, AnIterationLimitStopsPlanningAtTheSamePointUnderAnyLoad)
{
    const auto world = test::trapWorld();
    OmplPlannerOptions options;
    options.approximateSolutions = true;
    const auto planner = makeOmplPlanner("RRTstar", world, options);
    PlanRequest request = test::trapRequest();
    request.timeLimitS = 60.0;
    request.iterationLimit = 3000;
    const PlanResult fast = planner->plan(request);
    EXPECT_EQ(planner->lastStatistics().stopReason, "iteration limit") << fast.message;
    EXPECT_EQ(planner->lastStatistics().iterations, 3001u);
    EXPECT_THAT(fast.message, HasSubstr("3001 iterations"));
    const double fastS = planner->lastStatistics().solveTimeS;
    const PlanResult slow = planner->plan(request, StopCondition(
                                                       []
                                                       {
                                                           std::this_thread::sleep_for(std::chrono::microseconds(100));
                                                           return false;
                                                       }));
    EXPECT_EQ(planner->lastStatistics().stopReason, "iteration limit") << slow.message;
    EXPECT_GT(planner->lastStatistics().solveTimeS, fastS); // slowed down, and still
    EXPECT_EQ(slow.status, fast.status);
    EXPECT_EQ(slow.waypoints, fast.waypoints);
    // Without approximate solutions it is a timeout that names the limit.
    const PlanResult timeout = makeOmplPlanner("RRTstar", world)->plan(request);
    EXPECT_EQ(timeout.status, PlanStatus::Timeout);
    EXPECT_THAT(timeout.message, HasSubstr("within the iteration limit of 3000"));
    request.iterationLimit = 0;
    EXPECT_THAT(request.validate(), HasSubstr("iterationLimit"));
}

TEST(OmplRequestTest, InvalidStartsAndGoalsSayWhatTheyHit)
{
    const auto planner = makeOmplPlanner("RRTstar", test::sphereWorld());
    PlanRequest request;
    request.start = {10, 10, 5};
    request.goal = {18, 18, 5};
    PlanResult result = planner->plan(request);
    EXPECT_EQ(result.status, PlanStatus::InvalidStart);
    EXPECT_THAT(result.message, HasSubstr("static obstacle 0"));

    request.start = {2, 2, 5};
    request.goal = {18, 18, 11};
    result = planner->plan(request);
    EXPECT_EQ(result.status, PlanStatus::InvalidGoal);
    EXPECT_THAT(result.message, HasSubstr("outside the workspace bounds"));

    request.goal = {12.6, 10, 5}; // 0.1 m beyond the vehicle radius, clearance 0.2 asked
    result = planner->plan(request);
    EXPECT_EQ(result.status, PlanStatus::InvalidGoal);
    EXPECT_THAT(result.message, HasSubstr("required clearance"));
    EXPECT_TRUE(result.waypoints.empty());

    const auto inCage = makeOmplPlanner("RRTstar", test::cageWorld());
    request.start = {0, 0, 2};
    request.goal = {9.5, 0, 2};
    result = inCage->plan(request);
    EXPECT_EQ(result.status, PlanStatus::InvalidGoal);
    EXPECT_THAT(result.message, HasSubstr("net wall"));
}

TEST(OmplRequestTest, ABrokenRequestIsRefused)
{
    const auto planner = makeOmplPlanner("RRTstar", test::sphereWorld());
    PlanRequest request;
    request.start = {2, 2, 5};
    request.goal = {18, 18, 5};
    request.vehicleRadius = -1.0;
    const PlanResult result = planner->plan(request);
    EXPECT_EQ(result.status, PlanStatus::InvalidRequest);
    EXPECT_THAT(result.message, HasSubstr("vehicleRadius"));
}

TEST(OmplRequestTest, AFreeStraightLineIsReturnedWithoutSampling)
{
    const auto planner = makeOmplPlanner("RRTstar", test::sphereWorld());
    PlanRequest request;
    request.start = {2, 2, 0};
    request.goal = {18, 2, 0};
    const PlanResult result = planner->plan(request);
    test::expectFlyable(*planner->world(), request, result, "straight");
    EXPECT_EQ(result.waypoints.size(), 17u);
    EXPECT_DOUBLE_EQ(result.length, 16.0);
    EXPECT_EQ(planner->lastStatistics().stopReason, "straight line");

    request.goal = request.start;
    const PlanResult stay = planner->plan(request);
    EXPECT_EQ(stay.status, PlanStatus::ExactSolution);
    EXPECT_EQ(stay.length, 0.0);
}

TEST(OmplRequestTest, ACostPerMetreTakesTheRouteRoundWhereItIsDear)
{
    // The straight line from (2, 10, 5) to (18, 10, 5) is free, but crosses a slab (8 <= x <= 12,
    // |y - 10| < 3) where each metre costs 50 more. RRT* under the cost goes round it: what it
    // returns costs less than the straight line, and keeps (nearly) out of the slab.
    const auto planner = makeOmplPlanner("RRTstar", test::emptyWorld());
    PlanRequest request;
    request.start = {2, 10, 5};
    request.goal = {18, 10, 5};
    request.timeLimitS = 60.0;
    request.iterationLimit = 20000;
    const auto inSlab = [](const Vec3 &p) { return p.x() >= 8.0 && p.x() <= 12.0 && std::abs(p.y() - 10.0) < 3.0; };
    request.costPerMetre = [&inSlab](const Vec3 &p) { return inSlab(p) ? 50.0 : 0.0; };
    const auto cost = [&](const std::vector<Vec3> &points, double *inside)
    {
        double c = 0.0;
        *inside = 0.0;
        for (std::size_t i = 0; i + 1 < points.size(); ++i)
            for (int k = 0; k < 1000; ++k)
            {
                const Vec3 p = points[i] + (points[i + 1] - points[i]) * ((k + 0.5) / 1000.0);
                const double ds = (points[i + 1] - points[i]).norm() / 1000.0;
                c += ds * (1.0 + request.costPerMetre(p));
                *inside += inSlab(p) ? ds : 0.0;
            }
        return c;
    };
    const PlanResult round = planner->plan(request);
    test::expectFlyable(*planner->world(), request, round, "round the slab");
    EXPECT_NE(planner->lastStatistics().stopReason, "straight line");
    double inside = 0.0;
    const double roundCost = cost(round.waypoints, &inside);
    double straightInside = 0.0;
    const double straightCost = cost({request.start, request.goal}, &straightInside);
    EXPECT_NEAR(straightCost, 16.0 + 50.0 * 4.0, 1.0);
    EXPECT_LT(roundCost, 0.25 * straightCost);
    EXPECT_LT(inside, 0.2); // m of the route in the slab
    EXPECT_GT(round.length, 16.5);

    // Without the cost, or with one that costs nothing along the line: the straight line.
    request.costPerMetre = {};
    EXPECT_DOUBLE_EQ(planner->plan(request).length, 16.0);
    EXPECT_EQ(planner->lastStatistics().stopReason, "straight line");
    request.costPerMetre = [](const Vec3 &p) { return p.z() > 8.0 ? 50.0 : 0.0; };
    EXPECT_DOUBLE_EQ(planner->plan(request).length, 16.0);
    EXPECT_EQ(planner->lastStatistics().stopReason, "straight line");
}

TEST(OmplRequestTest, UnderACostPerMetreAFreeStraightLineBeatsADearerDetour)
{
    // The same cost everywhere: the free straight line is the cheapest route. A first-solution
    // planner's path, not simplified, is a detour; the straight line is returned instead. An
    // infinite cost ("keep out") is counted as a large finite one, so costs still compare.
    OmplPlannerOptions options;
    options.simplify = false;
    const auto planner = makeOmplPlanner("RRTConnect", test::emptyWorld(), options);
    PlanRequest request;
    request.start = {2, 10, 5};
    request.goal = {18, 10, 5};
    request.iterationLimit = 20000;
    request.costPerMetre = [](const Vec3 &) { return 3.0; };
    const PlanResult flat = planner->plan(request);
    test::expectFlyable(*planner->world(), request, flat, "flat cost");
    EXPECT_NE(planner->lastStatistics().stopReason, "straight line"); // it did plan
    EXPECT_NEAR(flat.length, 16.0, 1e-9);
    request.costPerMetre = [](const Vec3 &p) { return p.y() > 12.0 ? std::numeric_limits<double>::infinity() : 3.0; };
    const PlanResult walled = planner->plan(request);
    test::expectFlyable(*planner->world(), request, walled, "infinite beside");
    EXPECT_NEAR(walled.length, 16.0, 1e-9);
}

TEST(OmplRequestTest, ACostThresholdEndsPlanningOnceMet)
{
    const auto world = test::loadScenario("case1_cluttered").world;
    const auto planner = makeOmplPlanner("RRTstar", world);
    PlanRequest request = convergingCase1Request(4);
    request.costThreshold = 31.0;
    const PlanResult result = planner->plan(request);
    test::expectFlyable(*world, request, result, "threshold");
    ASSERT_TRUE(planner->lastStatistics().rawCost.has_value());
    EXPECT_LE(*planner->lastStatistics().rawCost, 31.0);
    EXPECT_LE(result.length, 31.0);
}

TEST(OmplRequestTest, ConvergenceEndsAnOptimisingPlannerBeforeItsTimeLimit)
{
    const auto world = test::loadScenario("case2_multi_robot").world;
    const auto planner = makeOmplPlanner("RRTstar", world, alwaysSample());
    PlanRequest request = test::legsOf(test::loadScenario("case2_multi_robot")).front().request;
    request.timeLimitS = 30.0;
    const PlanResult result = planner->plan(request);
    test::expectFlyable(*world, request, result, "converging");
    EXPECT_EQ(planner->lastStatistics().stopReason, "converged");
    EXPECT_LT(result.planningTimeS, 5.0);
    EXPECT_GE(planner->lastStatistics().progress.size(), 2u);
}

TEST(OmplRequestTest, TheOptionsAreValidated)
{
    OmplPlannerOptions options;
    EXPECT_EQ(options.validate(), "");
    options.convergenceTolerance = 1.5;
    EXPECT_THAT(options.validate(), HasSubstr("convergenceTolerance"));
    const auto planner = makeOmplPlanner("RRTstar", test::sphereWorld());
    EXPECT_THROW(planner->setOptions(options), std::invalid_argument);
    options = {};
    options.stallIterations = 0;
    EXPECT_THAT(options.validate(), HasSubstr("stallIterations"));
}

class BuiltinOmplPlannerTest : public ::testing::TestWithParam<std::string>
{
};

/// OMPL 1.5.2 itself leaks states in these planners (found by LeakSanitizer: SST about 28 kB
/// per plan, the others a few hundred bytes); their allocations are not leak-checked, so
/// that the sanitizer preset still checks everything else.
class OmplLeakExemption
{
public:
    explicit OmplLeakExemption(const std::string &planner)
      : active_(planner == "SST" || planner == "SORRTstar" || planner == "LazyPRM" || planner == "LazyPRMstar")
    {
#if defined(__SANITIZE_ADDRESS__)
        if (active_)
            __lsan_disable();
#endif
    }
    ~OmplLeakExemption()
    {
#if defined(__SANITIZE_ADDRESS__)
        if (active_)
            __lsan_enable();
#endif
    }
    OmplLeakExemption(const OmplLeakExemption &) = delete;
    OmplLeakExemption &operator=(const OmplLeakExemption &) = delete;

private:
    bool active_;
};

TEST_P(BuiltinOmplPlannerTest, SolvesCaseStudyOneInAShortBudget)
{
    const mission::Scenario scenario = test::loadScenario("case1_cluttered");
    const OmplLeakExemption exemption(GetParam());
    const auto planner = makeOmplPlanner(GetParam(), scenario.world);
    EXPECT_EQ(planner->name(), GetParam());
    test::Leg leg = test::legsOf(scenario).front();
    leg.request.timeLimitS = 0.5;
    leg.request.costThreshold = kInfinity;
    PlanResult result;
    for (std::uint64_t seed = 1; seed <= 3 && !result.usable(); ++seed)
    {
        leg.request.seed = seed;
        result = planner->plan(leg.request);
    }
    test::expectFlyable(*scenario.world, leg.request, result, GetParam());
}

std::vector<std::string> builtinOmplPlannerNames()
{
    std::vector<std::string> names;
    for (const auto &info : builtinOmplPlanners())
        names.push_back(info.name);
    return names;
}

INSTANTIATE_TEST_SUITE_P(Planners, BuiltinOmplPlannerTest, ::testing::ValuesIn(builtinOmplPlannerNames()),
                         [](const auto &param) { return param.param; });

TEST(OmplPlannerClimb, AGoalStraightAboveIsReachedWithinTheClimbLimit)
{
    // 8 m straight up in open water: the straight line climbs 90 degrees. With a 30 degree
    // limit every segment of the path (and so every motion the planner accepted) stays within it.
    const auto planner = makeOmplPlanner("RRTstar", test::emptyWorld());
    PlanRequest request;
    request.start = Vec3(10, 10, 1);
    request.goal = Vec3(10, 10, 9);
    request.timeLimitS = 2.0;
    request.costThreshold = kInfinity; // the first solution
    request.maxClimbAngle = 30.0 * M_PI / 180.0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed)
    {
        request.seed = seed;
        const PlanResult result = planner->plan(request);
        ASSERT_TRUE(result.usable()) << result.message;
        EXPECT_EQ(result.status, PlanStatus::ExactSolution) << result.message;
        EXPECT_LE(local::maxClimbAngle(result.waypoints), *request.maxClimbAngle + 1e-6) << "seed " << seed;
        EXPECT_GE(result.length, 8.0 / std::sin(*request.maxClimbAngle) - 1e-6); // no shorter way up
        EXPECT_LT((result.waypoints.back() - request.goal).norm(), 1e-9);
    }
    // Without the limit the straight line is the path.
    request.maxClimbAngle.reset();
    const PlanResult straight = makeOmplPlanner("RRTstar", test::emptyWorld())->plan(request);
    ASSERT_TRUE(straight.usable());
    EXPECT_NEAR(straight.length, 8.0, 1e-9);
    request.maxClimbAngle = 0.0;
    EXPECT_NE(request.validate().find("maxClimbAngle"), std::string::npos);
}

} // namespace
} // namespace auvplan::global
