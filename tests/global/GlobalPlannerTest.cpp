// The GlobalPlanner contract: statuses, request validation, stop conditions and the exact
// path check every planner runs before returning a path.
#include "global/GlobalPlanner.h"

#include "tests/global/GlobalTestSupport.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <thread>

namespace auvplan::global
{
namespace
{
using ::testing::HasSubstr;

/// Exposes the protected checkPath() of the interface.
class CheckingPlanner : public GlobalPlanner
{
public:
    using GlobalPlanner::GlobalPlanner;
    std::string name() const override { return "checking"; }
    PlanResult solve(const PlanRequest &, const StopCondition &) override { return {}; }
    using GlobalPlanner::checkPath;
};

TEST(PlanStatusTest, EveryStatusHasItsOwnName)
{
    const std::vector<PlanStatus> all{
        PlanStatus::ExactSolution, PlanStatus::ApproximateSolution, PlanStatus::Timeout,       PlanStatus::NoSolution,
        PlanStatus::InvalidStart,  PlanStatus::InvalidGoal,         PlanStatus::InvalidRequest};
    std::set<std::string> names;
    for (const PlanStatus status : all)
        names.insert(toString(status));
    EXPECT_EQ(names.size(), all.size());
    EXPECT_STREQ(toString(PlanStatus::ExactSolution), "exact solution");
    EXPECT_STREQ(toString(PlanStatus::Timeout), "timeout");
    EXPECT_STREQ(toString(PlanStatus::InvalidGoal), "invalid goal");
}

TEST(PlanResultTest, OnlyAnExactSolutionWithWaypointsIsUsable)
{
    PlanResult result;
    result.status = PlanStatus::ExactSolution;
    EXPECT_FALSE(result.usable());
    result.waypoints = {Vec3::Zero(), Vec3::Ones()};
    EXPECT_TRUE(result.usable());
    result.status = PlanStatus::ApproximateSolution;
    EXPECT_FALSE(result.usable());
}

TEST(PlanRequestTest, DefaultsAreValid)
{
    EXPECT_EQ(PlanRequest{}.validate(), "");
}

TEST(PlanRequestTest, ValidateNamesEveryBrokenField)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const auto problem = [](auto change)
    {
        PlanRequest request;
        change(request);
        return request.validate();
    };
    EXPECT_THAT(problem([&](PlanRequest &r) { r.start.x() = nan; }), HasSubstr("start must be finite"));
    EXPECT_THAT(problem([&](PlanRequest &r) { r.goal.z() = inf; }), HasSubstr("goal must be finite"));
    EXPECT_THAT(problem([](PlanRequest &r) { r.vehicleRadius = 0.0; }), HasSubstr("vehicleRadius"));
    EXPECT_THAT(problem([](PlanRequest &r) { r.clearance = -0.1; }), HasSubstr("clearance"));
    EXPECT_THAT(problem([](PlanRequest &r) { r.step = 0.0; }), HasSubstr("step"));
    EXPECT_THAT(problem([&](PlanRequest &r) { r.step = nan; }), HasSubstr("step"));
    EXPECT_THAT(problem([](PlanRequest &r) { r.timeLimitS = 0.0; }), HasSubstr("timeLimitS"));
    EXPECT_THAT(problem([](PlanRequest &r) { r.costThreshold = -1.0; }), HasSubstr("costThreshold"));
    EXPECT_THAT(problem(
                    [&](PlanRequest &r) {
                        r.viaPoints = {Vec3::Zero(), Vec3(nan, 0, 0)};
                    }),
                HasSubstr("viaPoints[1]"));
    // Two problems: both are named.
    const std::string both = problem([](PlanRequest &r) { r.step = -1.0, r.vehicleRadius = -1.0; });
    EXPECT_THAT(both, HasSubstr("step"));
    EXPECT_THAT(both, HasSubstr("vehicleRadius"));
    // +infinity is a valid time limit (the caller's stop condition ends planning) and a
    // valid cost threshold (stop at the first solution).
    EXPECT_EQ(problem([&](PlanRequest &r) { r.timeLimitS = inf, r.costThreshold = inf; }), "");
}

TEST(StopConditionTest, DefaultNeverStops)
{
    EXPECT_FALSE(StopCondition{}());
}

TEST(StopConditionTest, CallsItsFunction)
{
    bool flag = false;
    const StopCondition stop([&flag] { return flag; });
    EXPECT_FALSE(stop());
    flag = true;
    EXPECT_TRUE(stop());
}

TEST(StopConditionTest, AfterFiresOnceTheTimeHasPassed)
{
    EXPECT_TRUE(StopCondition::after(0.0)());
    EXPECT_TRUE(StopCondition::after(-1.0)());
    const StopCondition soon = StopCondition::after(0.02);
    EXPECT_FALSE(StopCondition::after(60.0)());
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    EXPECT_TRUE(soon());
    EXPECT_FALSE(StopCondition::after(std::numeric_limits<double>::infinity())());
}

class CheckPathTest : public ::testing::Test
{
protected:
    CheckingPlanner planner{test::sphereWorld()};
    PlanRequest request = []
    {
        PlanRequest r;
        r.start = {2, 2, 5};
        r.goal = {18, 18, 5};
        r.vehicleRadius = 0.5;
        return r;
    }();
};

TEST_F(CheckPathTest, AFreePathPasses)
{
    EXPECT_EQ(planner.checkPath({request.start, {2, 18, 5}, request.goal}, request), "");
}

TEST_F(CheckPathTest, ASegmentThroughAnObstacleIsNamedWithWhatItHits)
{
    const std::string problem = planner.checkPath({request.start, {2, 18, 5}, {18, 2, 5}, request.goal}, request);
    EXPECT_THAT(problem, HasSubstr("segment 1 of 3"));
    EXPECT_THAT(problem, HasSubstr("static obstacle 0"));
}

TEST_F(CheckPathTest, TheVehicleRadiusCounts)
{
    // Passes 2.3 m from the sphere centre: 0.3 m from its surface.
    const std::vector<Vec3> path{{2, 12.3, 5}, {18, 12.3, 5}};
    PlanRequest along = request;
    along.start = path.front();
    along.goal = path.back();
    along.vehicleRadius = 0.2;
    EXPECT_EQ(planner.checkPath(path, along), "");
    along.vehicleRadius = 0.4;
    EXPECT_THAT(planner.checkPath(path, along), HasSubstr("static obstacle 0"));
}

TEST_F(CheckPathTest, BoundsAreChecked)
{
    PlanRequest outside = request;
    outside.goal = {25, 18, 5};
    EXPECT_THAT(planner.checkPath({request.start, outside.goal}, outside), HasSubstr("workspace bounds"));
}

TEST_F(CheckPathTest, ThePathMustRunFromStartToGoal)
{
    EXPECT_THAT(planner.checkPath({}, request), HasSubstr("empty"));
    EXPECT_THAT(planner.checkPath({{3, 2, 5}, request.goal}, request), HasSubstr("not at the start"));
    EXPECT_THAT(planner.checkPath({request.start, {18, 17, 5}}, request), HasSubstr("not at the goal"));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THAT(planner.checkPath({request.start, {nan, 0, 0}, request.goal}, request), HasSubstr("not finite"));
}

TEST_F(CheckPathTest, ASinglePointPathIsCheckedAsAPoint)
{
    PlanRequest here = request;
    here.goal = here.start;
    EXPECT_EQ(planner.checkPath({here.start}, here), "");
    here.start = here.goal = {10, 10, 5};
    EXPECT_THAT(planner.checkPath({here.start}, here), HasSubstr("collision"));
}

/// Returns whatever it is told, claiming an exact solution; counts its calls.
class CarelessPlanner : public GlobalPlanner
{
public:
    CarelessPlanner(environment::WorldPtr world, std::vector<Vec3> path)
      : GlobalPlanner(std::move(world))
      , path_(std::move(path))
    {
    }
    std::string name() const override { return "careless"; }
    int calls{0};

protected:
    PlanResult solve(const PlanRequest &, const StopCondition &) override
    {
        ++calls;
        PlanResult r;
        r.status = PlanStatus::ExactSolution;
        r.message = "trust me";
        r.waypoints = path_;
        return r;
    }

private:
    std::vector<Vec3> path_;
};

// plan() is not virtual: every planner's output passes the exact check, or is not returned.
TEST(GlobalPlannerTest, PlanChecksWhatSolveReturnsAndRefusesInvalidRequests)
{
    const auto world = test::sphereWorld();
    PlanRequest request;
    request.start = {2, 2, 5};
    request.goal = {18, 18, 5};

    CarelessPlanner through(world, {request.start, Vec3(10, 10, 5), request.goal}); // through the sphere
    const PlanResult refused = through.plan(request);
    EXPECT_EQ(refused.status, PlanStatus::NoSolution);
    EXPECT_TRUE(refused.waypoints.empty());
    EXPECT_THAT(refused.message, HasSubstr("careless: the path fails the exact check, not returned"));
    EXPECT_EQ(refused.planner, "careless");

    CarelessPlanner short_(world, {request.start, Vec3(2, 4, 5)}); // does not end at the goal
    EXPECT_EQ(short_.plan(request).status, PlanStatus::NoSolution);

    request.vehicleRadius = -1.0;
    CarelessPlanner never(world, {});
    const PlanResult invalid = never.plan(request);
    EXPECT_EQ(invalid.status, PlanStatus::InvalidRequest);
    EXPECT_THAT(invalid.message, HasSubstr("vehicleRadius"));
    EXPECT_EQ(never.calls, 0);
}

} // namespace
} // namespace auvplan::global
