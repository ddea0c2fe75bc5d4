// The scenario loader: every error class (one bad file each, message and line), hostile
// input, and every shipped scenario.
#include "scenario/ScenarioLoader.h"

#include "scenario/ScenarioWriter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

namespace auvplan::mission
{
namespace
{
using ::testing::HasSubstr;

/// A valid scenario; tests replace one line to break one rule.
const std::string kValid = R"(format: auvplan-scenario/1
name: unit_test
description: a small valid scenario
vehicle:
  radius: 0.5
  speed: 1.0
planner:
  horizon: 10
  step: 1.0
  rate_hz: 5.0
  observation_distance: 2.0
  prediction: constant_velocity
  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 1}
world:
  bounds: {min: [-1, -8, 0], max: [30, 8, 8]}
  obstacles:
    - sphere: {center: [18, -1, 4.5], radius: 2.0}
    - box: {min: [0, -5, 0], max: [10, -0.7, 5]}
  moving_obstacles:
    - radius: 1.0
      motion:
        constant_velocity: {start: [0, 6, 2], velocity: [0.5, 0, 0]}
    - radius: 1.2
      motion:
        sinusoid: {center: [12, 40, 1], amplitude: [0, 60, 0], omega: 0.2, phase: 0}
    - radius: 0.8
      motion:
        waypoints: [[0, 5, 5, 2], [10, 5, -5, 2]]
  points_of_interest: [[22, 5, 0], [17, 6, 0.5]]
vehicles:
  - name: auv1
    start: [0, 1, 0]
    goals: [[19, 2, 0.5], [25, 5, 3]]
    waypoints:
      - [[5, 1, 0], [10, 2, 0.5]]
      - []
limits:
  time_s: 600
  goal_tolerance: 0.5
expect:
  success: true
)";

/// kValid with the first occurrence of @p from replaced by @p to.
std::string with(const std::string &from, const std::string &to, std::string text = kValid)
{
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << "test bug: '" << from << "' not in the scenario";
    if (pos != std::string::npos)
        text.replace(pos, from.size(), to);
    return text;
}

/// 1-based line of the first line containing @p needle.
int lineOf(const std::string &text, const std::string &needle)
{
    const auto pos = text.find(needle);
    EXPECT_NE(pos, std::string::npos) << needle;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

/// Loads @p text and expects exactly one error at @p line whose text contains @p message.
void expectSingleError(const std::string &text, int line, const std::string &key, const std::string &message)
{
    const LoadResult r = loadScenarioText(text, "scenarios/x.yaml");
    ASSERT_FALSE(r.ok());
    ASSERT_EQ(r.errors.size(), 1u) << r.errorText();
    EXPECT_EQ(r.errors[0].line, line) << r.errorText();
    EXPECT_EQ(r.errors[0].key, key) << r.errorText();
    EXPECT_THAT(r.errors[0].message, HasSubstr(message)) << r.errorText();
    EXPECT_THAT(r.errors[0].str(), HasSubstr("scenarios/x.yaml:" + std::to_string(line) + ": " + key));
}

std::string sourceDir()
{
    return AUVPLAN_SOURCE_DIR;
}
} // namespace

TEST(ScenarioLoader, ValidScenarioLoadsWithEveryField)
{
    const LoadResult r = loadScenarioText(kValid, "valid.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    const Scenario &s = *r.scenario;
    EXPECT_EQ(s.name, "unit_test");
    EXPECT_EQ(s.planner.horizon, 10);
    EXPECT_DOUBLE_EQ(s.planner.rateHz, 5.0);
    EXPECT_EQ(s.planner.global.algorithm, "RRTstar");
    EXPECT_EQ(s.planner.prediction, Prediction::ConstantVelocity);
    EXPECT_EQ(s.world->obstacles().size(), 2u);
    ASSERT_EQ(s.world->movingObstacles().size(), 3u);
    EXPECT_STREQ(s.world->movingObstacles()[1].motion.name(), "sinusoid");
    EXPECT_STREQ(s.world->movingObstacles()[2].motion.name(), "waypoints");
    EXPECT_EQ(s.world->pointsOfInterest().size(), 2u);
    ASSERT_EQ(s.vehicles.size(), 1u);
    EXPECT_EQ(s.vehicles[0].goals.size(), 2u);
    ASSERT_EQ(s.vehicles[0].waypoints.size(), 2u);
    EXPECT_EQ(s.vehicles[0].waypoints[0].size(), 2u);
    EXPECT_TRUE(s.vehicles[0].waypoints[1].empty());
    EXPECT_DOUBLE_EQ(s.vehicles[0].radius, 0.5);
    EXPECT_EQ(s.expectSuccess, std::optional<bool>(true));
    EXPECT_EQ(s.sourceText, kValid);
}

TEST(ScenarioLoader, ContractExampleErrorMessage)
{
    const std::string text = with("radius: 2.0}", "radius: -1}");
    expectSingleError(text, lineOf(text, "radius: -1"), "world.obstacles[0].sphere.radius", "must be > 0, got -1");
    EXPECT_EQ(loadScenarioText(text, "scenarios/x.yaml").errors[0].str(),
              "scenarios/x.yaml:" + std::to_string(lineOf(text, "radius: -1")) +
                  ": world.obstacles[0].sphere.radius must be > 0, got -1");
}

TEST(ScenarioLoader, WrongFormatString)
{
    const std::string text = with("auvplan-scenario/1", "auvplan-scenario/2");
    expectSingleError(text, 1, "format", "must be \"auvplan-scenario/1\"");
}

TEST(ScenarioLoader, BadName)
{
    const std::string text = with("name: unit_test", "name: Unit Test");
    expectSingleError(text, 2, "name", "must match [a-z0-9_-]+");
}

TEST(ScenarioLoader, BadVehicleName)
{
    // Vehicle names may have capitals (AUV-2), not spaces or other characters.
    EXPECT_TRUE(loadScenarioText(with("  - name: auv1", "  - name: AUV-1_b"), "x.yaml").ok());
    for (const char *bad : {"auv 1", "auv.1", "\"\""})
    {
        const std::string text = with("  - name: auv1", std::string("  - name: ") + bad);
        expectSingleError(text, lineOf(text, std::string("  - name: ") + bad), "vehicles[0].name",
                          "must match [A-Za-z0-9_-]+");
    }
}

TEST(ScenarioLoader, UnknownKeyIsATypo)
{
    const std::string text = with("  step: 1.0", "  stepp: 1.0");
    expectSingleError(text, lineOf(text, "stepp"), "planner.stepp", "is not a known key");
}

TEST(ScenarioLoader, UnknownKeyDeepInside)
{
    const std::string text = with("omega: 0.2", "omgea: 0.2");
    const LoadResult r = loadScenarioText(text, "x.yaml");
    ASSERT_FALSE(r.ok());
    // The typo, and the omega it should have been, both reported on that line.
    ASSERT_EQ(r.errors.size(), 2u) << r.errorText();
    EXPECT_EQ(r.errors[0].key, "world.moving_obstacles[1].motion.sinusoid.omgea");
    EXPECT_EQ(r.errors[1].key, "world.moving_obstacles[1].motion.sinusoid.omega");
    EXPECT_THAT(r.errors[1].message, HasSubstr("is required"));
    EXPECT_EQ(r.errors[0].line, lineOf(text, "omgea"));
}

TEST(ScenarioLoader, DuplicateKey)
{
    const std::string text = with("  step: 1.0\n", "  step: 1.0\n  step: 2.0\n");
    expectSingleError(text, lineOf(text, "step: 2.0"), "planner.step", "is given twice");
}

TEST(ScenarioLoader, WrongTypes)
{
    std::string text = with("  horizon: 10", "  horizon: ten");
    expectSingleError(text, lineOf(text, "horizon: ten"), "planner.horizon", "must be an integer, got ten");
    text = with("  horizon: 10", "  horizon: 10.5");
    expectSingleError(text, lineOf(text, "horizon: 10.5"), "planner.horizon", "must be an integer");
    text = with("start: [0, 1, 0]", "start: [0, 1]");
    expectSingleError(text, lineOf(text, "start: [0, 1]"), "vehicles[0].start",
                      "must be a list of 3 numbers, got 2 items");
    text = with("  speed: 1.0", "  speed: \"1.0\"");
    expectSingleError(text, lineOf(text, "speed: \"1.0\""), "vehicle.speed", "must be a number, got a string");
    text = with("obstacles:\n    - sphere", "obstacles: 5\n    - sphere");
    EXPECT_FALSE(loadScenarioText(text, "x.yaml").ok());
    text = with("  success: true", "  success: maybe");
    expectSingleError(text, lineOf(text, "maybe"), "expect.success", "must be true or false");
    text = with("prediction: constant_velocity", "prediction: psychic");
    expectSingleError(text, lineOf(text, "psychic"), "planner.prediction", "must be constant_velocity or known_motion");
    expectSingleError(text, lineOf(text, "psychic"), "planner.prediction", "or coordinated_turn");
    expectSingleError(text, lineOf(text, "psychic"), "planner.prediction", "or periodic");
    // The extensions are read, and written back.
    for (const auto &[name, prediction] :
         {std::pair{"coordinated_turn", Prediction::CoordinatedTurn}, std::pair{"periodic", Prediction::Periodic}})
    {
        SCOPED_TRACE(name);
        const LoadResult read =
            loadScenarioText(with("prediction: constant_velocity", std::string("prediction: ") + name), "x.yaml");
        ASSERT_TRUE(read.ok()) << read.errorText();
        EXPECT_EQ(read.scenario->planner.prediction, prediction);
        const LoadResult again = loadScenarioText(writeScenarioText(*read.scenario), "again.yaml");
        ASSERT_TRUE(again.ok()) << again.errorText();
        EXPECT_EQ(again.scenario->planner.prediction, prediction);
    }
}

TEST(ScenarioLoader, NonFiniteNumbers)
{
    for (const char *bad : {".nan", ".inf", "-.inf", ".NaN"})
    {
        const std::string text = with("time_s: 600", std::string("time_s: ") + bad);
        expectSingleError(text, lineOf(text, "time_s"), "limits.time_s", "must be a finite number");
    }
    const std::string huge = with("time_s: 600", "time_s: 1e999");
    expectSingleError(huge, lineOf(huge, "time_s"), "limits.time_s", "must be a number");
}

TEST(ScenarioLoader, NonPositiveRadiiSpeedsAndRates)
{
    struct Case
    {
        const char *from;
        const char *to;
        const char *key;
    };
    for (const Case &c :
         {Case{"  radius: 0.5", "  radius: 0", "vehicle.radius"}, Case{"  speed: 1.0", "  speed: -1", "vehicle.speed"},
          Case{"rate_hz: 5.0", "rate_hz: 0", "planner.rate_hz"}, Case{"  step: 1.0", "  step: -0.5", "planner.step"},
          Case{"observation_distance: 2.0", "observation_distance: 0", "planner.observation_distance"},
          Case{"time_limit_s: 1.0", "time_limit_s: 0", "planner.global.time_limit_s"},
          Case{"radius: 1.2", "radius: -1.2", "world.moving_obstacles[1].radius"},
          Case{"omega: 0.2", "omega: 0", "world.moving_obstacles[1].motion.sinusoid.omega"},
          Case{"goal_tolerance: 0.5", "goal_tolerance: 0", "limits.goal_tolerance"}})
    {
        const std::string text = with(c.from, c.to);
        expectSingleError(text, lineOf(text, c.to), c.key, "must be > 0");
    }
}

TEST(ScenarioLoader, StartInCollision)
{
    const std::string text = with("start: [0, 1, 0]", "start: [18, -1, 3]");
    expectSingleError(text, lineOf(text, "start: [18"), "vehicles[0].start", "is in collision with world.obstacles[0]");
}

TEST(ScenarioLoader, StartInMovingObstacleAtTimeZero)
{
    const std::string text = with("start: [0, 1, 0]", "start: [0, 6, 2.5]");
    expectSingleError(text, lineOf(text, "start: [0, 6, 2.5]"), "vehicles[0].start",
                      "is in collision with world.moving_obstacles[0] at t = 0");
}

TEST(ScenarioLoader, GoalOutsideBounds)
{
    const std::string text = with("[25, 5, 3]]", "[25, 5, 9]]");
    expectSingleError(text, lineOf(text, "[25, 5, 9]"), "vehicles[0].goals[1]", "is outside world.bounds");
}

TEST(ScenarioLoader, WaypointInCollision)
{
    const std::string text = with("[10, 2, 0.5]]", "[5, -3, 2]]");
    expectSingleError(text, lineOf(text, "[5, -3, 2]"), "vehicles[0].waypoints[0][1]",
                      "is in collision with world.obstacles[1]");
}

TEST(ScenarioLoader, WaypointLegsMustMatchGoals)
{
    const std::string text = with("      - []\n", "");
    expectSingleError(text, lineOf(text, "    waypoints:\n      - [[5"), "vehicles[0].waypoints",
                      "must have one list per leg (2 goals), got 1");
}

TEST(ScenarioLoader, EmptyGoals)
{
    const std::string text = with("goals: [[19, 2, 0.5], [25, 5, 3]]", "goals: []");
    const LoadResult r = loadScenarioText(text, "x.yaml");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.errors[0].key, "vehicles[0].goals");
    EXPECT_THAT(r.errors[0].message, HasSubstr("at least one goal"));
    EXPECT_EQ(r.errors[0].line, lineOf(text, "goals: []"));
}

TEST(ScenarioLoader, NoVehicles)
{
    std::string text = kValid.substr(0, kValid.find("vehicles:")) + "vehicles: []\n";
    expectSingleError(text, lineOf(text, "vehicles: []"), "vehicles", "at least one vehicle");
}

TEST(ScenarioLoader, NonIncreasingWaypointTimes)
{
    const std::string text = with("[10, 5, -5, 2]]", "[0, 5, -5, 2]]");
    expectSingleError(text, lineOf(text, "[[0, 5, 5, 2], [0, 5"), "world.moving_obstacles[2].motion.waypoints[1]",
                      "time must increase, got 0 after 0");
}

TEST(ScenarioLoader, MissingRequiredKeys)
{
    std::string text = with("  bounds: {min: [-1, -8, 0], max: [30, 8, 8]}\n", "");
    expectSingleError(text, lineOf(text, "world:"), "world.bounds", "is required");
    text = with("format: auvplan-scenario/1\n", "");
    expectSingleError(text, 1, "format", "is required");
}

TEST(ScenarioLoader, GeometryRules)
{
    std::string text = with("max: [10, -0.7, 5]", "max: [10, -6, 5]");
    expectSingleError(text, lineOf(text, "max: [10, -6"), "world.obstacles[1].box", "min must be below max");
    text = with("bounds: {min: [-1, -8, 0], max: [30, 8, 8]}", "bounds: {min: [-1, -8, 0], max: [30, -8, 8]}");
    EXPECT_FALSE(loadScenarioText(text, "x.yaml").ok());
    text = with("    - box: {min: [0, -5, 0], max: [10, -0.7, 5]}",
                "    - {box: {min: [0, -5, 0], max: [10, -0.7, 5]}, sphere: {center: [1,1,1], radius: 1}}");
    expectSingleError(text, lineOf(text, "- {box"), "world.obstacles[1]", "exactly one shape");
    text = with("        constant_velocity: {start: [0, 6, 2], velocity: [0.5, 0, 0]}",
                "        constant_velocity: {start: [0, 6, 2], velocity: [0.5, 0, 0]}\n"
                "        waypoints: [[0, 1, 1, 1]]");
    expectSingleError(text, lineOf(text, "      motion:"), "world.moving_obstacles[0].motion",
                      "exactly one motion model");
}

TEST(ScenarioLoader, VehicleOverrideAndDuplicateNames)
{
    const std::string two = with("limits:", "  - name: auv1\n    start: [1, 4, 1]\n    goals: [[2, 4, 1]]\nlimits:");
    expectSingleError(two, lineOf(two, "  - name: auv1\n    start: [1, 4"), "vehicles[1].name",
                      "is used by another vehicle");
    const std::string big = with("    start: [0, 1, 0]", "    radius: 2.0\n    start: [0, 1, 0]");
    // radius 2.0 at z = 0 is fine for bounds (the centre stays inside), but hits the box at y = -0.7.
    const LoadResult r = loadScenarioText(big, "x.yaml");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.errors[0].key, "vehicles[0].start");
    EXPECT_EQ(r.errors[0].line, lineOf(big, "start: [0, 1, 0]"));
    EXPECT_THAT(r.errors[0].message, HasSubstr("world.obstacles[1] (clearance -0.30 m for vehicle radius 2)"));
}

TEST(ScenarioLoader, SyntaxErrorNamesTheLine)
{
    const std::string text = with("  step: 1.0", "  step: [1.0");
    const LoadResult r = loadScenarioText(text, "x.yaml");
    ASSERT_EQ(r.errors.size(), 1u);
    EXPECT_THAT(r.errors[0].message, HasSubstr("is not valid YAML"));
    EXPECT_GT(r.errors[0].line, 0);
}

TEST(ScenarioLoader, HostileInputIsRefused)
{
    // Over 1 MiB.
    std::string big = kValid + "# " + std::string(1u << 20, 'x') + "\n";
    LoadResult r = loadScenarioText(big, "big.yaml");
    ASSERT_EQ(r.errors.size(), 1u);
    EXPECT_THAT(r.errors[0].message, HasSubstr("larger than the 1048576 byte limit"));
    // Nesting deeper than 32, in flow and block style.
    r = loadScenarioText("a: " + std::string(40, '[') + std::string(40, ']') + "\n", "deep.yaml");
    ASSERT_EQ(r.errors.size(), 1u);
    EXPECT_THAT(r.errors[0].message, HasSubstr("deeper than 32"));
    std::string block;
    for (int i = 0; i < 40; ++i)
        block += std::string(static_cast<std::size_t>(2 * i), ' ') + "k" + std::to_string(i) + ":\n";
    r = loadScenarioText(block, "deep2.yaml");
    ASSERT_EQ(r.errors.size(), 1u);
    EXPECT_THAT(r.errors[0].message, HasSubstr("deeper than 32"));
    // Deep enough to exhaust a recursive parser: refused, not a crash.
    r = loadScenarioText(std::string(500000, '[') + "\n", "stack.yaml");
    EXPECT_FALSE(r.ok());
    std::string dashes;
    for (int i = 0; i < 100000; ++i)
        dashes += "- ";
    r = loadScenarioText(dashes + "x\n", "dashes.yaml");
    EXPECT_FALSE(r.ok());
    // An alias bomb: 9 levels of 10 references each.
    std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
    for (int i = 1; i < 9; ++i)
    {
        bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
        for (int k = 0; k < 10; ++k)
            bomb += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
        bomb += "]\n";
    }
    r = loadScenarioText(bomb, "bomb.yaml");
    ASSERT_FALSE(r.ok());
    EXPECT_THAT(r.errors[0].message, HasSubstr("nodes"));
    // Garbage bytes.
    r = loadScenarioText(std::string("\0\xff\xfe{[}]:::", 10), "garbage.yaml");
    EXPECT_FALSE(r.ok());
    r = loadScenarioText("", "empty.yaml");
    EXPECT_FALSE(r.ok());
}

TEST(ScenarioLoader, MissingFile)
{
    const LoadResult r = loadScenarioFile("/nonexistent/dir/x.yaml");
    ASSERT_EQ(r.errors.size(), 1u);
    EXPECT_THAT(r.errors[0].str(), HasSubstr("/nonexistent/dir/x.yaml: cannot be opened"));
}

TEST(ScenarioLoader, ADirectoryIsNamedAsOne)
{
    // Not "the file is 9223372036854775807 bytes" (tellg on a directory stream).
    const std::string dir = std::string(AUVPLAN_SOURCE_DIR) + "/scenarios";
    const LoadResult r = loadScenarioFile(dir);
    ASSERT_EQ(r.errors.size(), 1u);
    EXPECT_EQ(r.errors[0].str(), dir + ": is a directory, not a scenario file");
}

TEST(ScenarioLoader, EveryShippedScenarioLoads)
{
    int count = 0;
    for (const auto &entry : std::filesystem::directory_iterator(sourceDir() + "/scenarios"))
    {
        if (entry.path().extension() != ".yaml")
            continue;
        const LoadResult r = loadScenarioFile(entry.path().string());
        EXPECT_TRUE(r.ok()) << r.errorText();
        if (r.ok())
        {
            EXPECT_EQ(r.scenario->name + ".yaml", entry.path().filename().string());
        }
        ++count;
    }
    EXPECT_GE(count, 7);
}

TEST(ScenarioLoader, CaseStudiesKeepTheAppendixNumbers)
{
    const LoadResult c1 = loadScenarioFile(sourceDir() + "/scenarios/case1_cluttered.yaml");
    ASSERT_TRUE(c1.ok()) << c1.errorText();
    EXPECT_EQ(c1.scenario->world->obstacles().size(), 9u);
    EXPECT_EQ(c1.scenario->vehicles[0].start, Vec3(0, 0, 1));
    EXPECT_EQ(c1.scenario->vehicles[0].goals[0], Vec3(29, 0, 6));
    EXPECT_EQ(c1.scenario->planner.horizon, 10);

    const LoadResult c6 = loadScenarioFile(sourceDir() + "/scenarios/case6_obstacle_rich.yaml");
    ASSERT_TRUE(c6.ok()) << c6.errorText();
    ASSERT_EQ(c6.scenario->world->movingObstacles().size(), 2u);
    // o_3 = [8, 40 sin(0.2 t) + 40, 1]
    const auto &o3 = c6.scenario->world->movingObstacles()[0];
    for (const double t : {0.0, 3.0, 17.0})
        EXPECT_TRUE(o3.motion.position(t).isApprox(Vec3(8, 40 * std::sin(0.2 * t) + 40, 1)));
    EXPECT_EQ(c6.scenario->vehicles[0].goals.size(), 3u);

    const LoadResult c4 = loadScenarioFile(sourceDir() + "/scenarios/case4_inspect_cage.yaml");
    ASSERT_TRUE(c4.ok()) << c4.errorText();
    EXPECT_EQ(c4.scenario->planner.horizon, 20);
    EXPECT_EQ(c4.scenario->world->pointsOfInterest().size(), 5u);
    ASSERT_TRUE(c4.scenario->world->cage().has_value());
    EXPECT_DOUBLE_EQ(c4.scenario->world->cage()->radius, 25.0);
    EXPECT_DOUBLE_EQ(c4.scenario->world->cage()->depth, 25.0);
}

TEST(ScenarioLoader, CaseStudyFourOriginalPositionsOnTheNetAreRefused)
{
    // Appendix A.4 puts start and goal on the 25 m net; the shipped file moves them inside.
    std::ifstream in(sourceDir() + "/scenarios/case4_inspect_cage.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text = with("start: [23.0, 0.0, 0.0]", "start: [25.0, 0.0, 0.0]", text);
    text = with("goals: [[-23.0, 0.0, 15.0]]", "goals: [[-25.0, 0.0, 15.0]]", text);
    const LoadResult r = loadScenarioText(text, "scenarios/case4_inspect_cage.yaml");
    ASSERT_EQ(r.errors.size(), 2u) << r.errorText();
    EXPECT_EQ(r.errors[0].key, "vehicles[0].start");
    EXPECT_EQ(r.errors[0].line, lineOf(text, "start: [25.0"));
    EXPECT_THAT(r.errors[0].message, HasSubstr("[25, 0, 0] violates the net clearance"));
    EXPECT_THAT(r.errors[0].message, HasSubstr("net wall"));
    EXPECT_EQ(r.errors[1].key, "vehicles[0].goals[0]");
    EXPECT_THAT(r.errors[1].message, HasSubstr("[-25, 0, 15] violates the net clearance"));
}

} // namespace auvplan::mission

namespace auvplan::mission
{
// Every local planner setting can be set from a scenario; unset ones are the planner's own
// defaults (written once, in local::LocalPlannerSettings).
TEST(ScenarioLoader, EveryLocalPlannerSettingIsAKeyAndUnsetOnesAreThePlannersDefaults)
{
    const LoadResult plain = loadScenarioText(kValid, "x.yaml");
    ASSERT_TRUE(plain.ok()) << plain.errorText();
    const local::LocalPlannerSettings defaults;
    const local::LocalPlannerSettings unset = localSettingsFor(*plain.scenario, plain.scenario->vehicles[0]);
    EXPECT_EQ(unset.commitTime, defaults.commitTime);
    EXPECT_EQ(unset.stuckTime, defaults.stuckTime);
    EXPECT_EQ(unset.movingObstacleMargin, defaults.movingObstacleMargin);
    EXPECT_EQ(unset.solverTimeFraction, defaults.solverTimeFraction);
    EXPECT_EQ(PlannerSpec{}.horizon, defaults.horizon);
    EXPECT_EQ(GlobalPlannerSpec{}.timeLimitS, global::PlanRequest{}.timeLimitS);

    const std::string text =
        with("  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 1}",
             "  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 1}\n"
             "  local: {commit_time: 3.5, stuck_time: 12, moving_obstacle_margin: 0.4, solver_time_fraction: 0.25}");
    const LoadResult r = loadScenarioText(text, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    const local::LocalPlannerSettings s = localSettingsFor(*r.scenario, r.scenario->vehicles[0]);
    EXPECT_DOUBLE_EQ(s.commitTime, 3.5);
    EXPECT_DOUBLE_EQ(s.stuckTime, 12.0);
    EXPECT_DOUBLE_EQ(s.movingObstacleMargin, 0.4);
    EXPECT_DOUBLE_EQ(s.solverTimeFraction, 0.25);
    // ... and the writer keeps them.
    const LoadResult again = loadScenarioText(writeScenarioText(*r.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    EXPECT_DOUBLE_EQ(localSettingsFor(*again.scenario, again.scenario->vehicles[0]).stuckTime, 12.0);

    const std::string bad = with("  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 1}",
                                 "  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 1}\n"
                                 "  local: {stuck_time: -1}");
    expectSingleError(bad, lineOf(bad, "  local:"), "planner.local.stuck_time", "must be > 0");
}
} // namespace auvplan::mission

namespace auvplan::mission
{
// A planner's own options come from planner.local.options, checked by that planner, each
// problem at its key's line.
TEST(ScenarioLoader, LocalPlannerOptionsAreThePlannersOwnAndCheckedByIt)
{
    const std::string given = "  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 1}";
    const std::string text = with(given, given + "\n  local:\n    algorithm: nmpc\n    options:\n"
                                                 "      samples_per_segment: 3\n      warm_start: false\n");
    const LoadResult r = loadScenarioText(text, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    const local::LocalPlannerSettings s = localSettingsFor(*r.scenario, r.scenario->vehicles[0]);
    EXPECT_EQ(s.options, (PlannerOptions{{"samples_per_segment", "3"}, {"warm_start", "false"}}));
    const LoadResult again = loadScenarioText(writeScenarioText(*r.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    EXPECT_EQ(again.scenario->planner.local.options, r.scenario->planner.local.options);

    const std::string bad = with(given, given + "\n  local:\n    algorithm: nmpc\n    options:\n"
                                                "      samples_per_segment: 1\n      warm_strat: false\n");
    const LoadResult refused = loadScenarioText(bad, "scenarios/x.yaml");
    ASSERT_EQ(refused.errors.size(), 2u) << refused.errorText();
    EXPECT_EQ(refused.errors[0].key, "planner.local.options.samples_per_segment");
    EXPECT_EQ(refused.errors[0].line, lineOf(bad, "samples_per_segment"));
    EXPECT_THAT(refused.errors[0].message, HasSubstr("must be >= 2, got 1"));
    EXPECT_EQ(refused.errors[1].key, "planner.local.options.warm_strat");
    EXPECT_EQ(refused.errors[1].line, lineOf(bad, "warm_strat"));
    EXPECT_THAT(refused.errors[1].message, HasSubstr("unknown option; known: "));
    EXPECT_THAT(refused.errors[1].message, HasSubstr("warm_start"));

    // A planner that takes no options says so.
    const std::string none = with(given, given + "\n  local: {algorithm: rrt_replan, options: {speed_up: true}}");
    const LoadResult noOptions = loadScenarioText(none, "x.yaml");
    ASSERT_EQ(noOptions.errors.size(), 1u) << noOptions.errorText();
    EXPECT_THAT(noOptions.errors[0].message, HasSubstr("'rrt_replan' takes none"));
}
} // namespace auvplan::mission

namespace auvplan::mission
{
TEST(ScenarioLoader, GlobalPlannerOptionsAreThePlannersOwnAndCheckedByIt)
{
    const std::string given = "  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 1}";
    const std::string text =
        with(given, "  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 1, options: {simplify: false}}");
    const LoadResult r = loadScenarioText(text, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    EXPECT_EQ(r.scenario->planner.global.options, (PlannerOptions{{"simplify", "false"}}));
    const LoadResult again = loadScenarioText(writeScenarioText(*r.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    EXPECT_EQ(again.scenario->planner.global.options, r.scenario->planner.global.options);

    const std::string bad =
        with(given, "  global: {algorithm: RRTstar, time_limit_s: 1.0, seed: 1, options: {stall_iterations: 0}}");
    expectSingleError(bad, lineOf(bad, "stall_iterations"), "planner.global.options.stall_iterations", "must be >= 1");
    const std::string waypoints =
        with(given, "  global: {algorithm: waypoints, time_limit_s: 1.0, seed: 1, options: {simplify: false}}");
    expectSingleError(waypoints, lineOf(waypoints, "simplify"), "planner.global.options.simplify",
                      "'waypoints' takes none");
}
} // namespace auvplan::mission

namespace auvplan::mission
{
// world.current as the contract writes it (issue 14); every key checked with file:line: key.
TEST(ScenarioLoader, TheCurrentOfTheContractLoadsAndRoundTrips)
{
    const std::string world = "world:\n  bounds: {min: [-1, -8, 0], max: [30, 8, 8]}\n";
    const std::string current = "world:\n  current:\n    velocity: [0.25, 0.05, 0.0]\n"
                                "    profile: [[0, 1.0], [10, 0.8], [30, 0.5]]\n"
                                "    tidal: {amplitude: 0.1, period_s: 44712, phase: 0.0}\n"
                                "    gauss_markov: {sigma: 0.05, tau_s: 60}\n"
                                "  bounds: {min: [-1, -8, 0], max: [30, 8, 8]}\n";
    const std::string text = with(world, current);
    const LoadResult r = loadScenarioText(text, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    const auto &spec = r.scenario->world->description().current;
    ASSERT_TRUE(spec.has_value());
    EXPECT_EQ(spec->velocity, Vec3(0.25, 0.05, 0.0));
    ASSERT_EQ(spec->profile.size(), 3u);
    EXPECT_DOUBLE_EQ(spec->profile[1].second, 0.8);
    ASSERT_TRUE(spec->tidal && spec->gaussMarkov);
    EXPECT_DOUBLE_EQ(spec->tidal->periodS, 44712.0);
    EXPECT_DOUBLE_EQ(spec->gaussMarkov->tauS, 60.0);
    EXPECT_EQ(spec->gaussMarkov->seed, 1u); // the documented default
    const LoadResult again = loadScenarioText(writeScenarioText(*r.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    const auto &back = again.scenario->world->description().current;
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->profile, spec->profile);
    EXPECT_DOUBLE_EQ(back->gaussMarkov->sigma, 0.05);
    EXPECT_FALSE(loadScenarioText(kValid, "x.yaml").scenario->world->description().current.has_value());

    const std::string unordered = with("[10, 0.8], [30, 0.5]", "[30, 0.8], [10, 0.5]", text);
    expectSingleError(unordered, lineOf(unordered, "profile"), "world.current.profile[2]", "depths must increase");
    const std::string negative = with("sigma: 0.05", "sigma: -0.05", text);
    expectSingleError(negative, lineOf(negative, "gauss_markov"), "world.current.gauss_markov.sigma", "must be >= 0");
    const std::string typo = with("tau_s: 60", "tau: 60", text);
    expectSingleError(typo, lineOf(typo, "gauss_markov"), "world.current.gauss_markov.tau", "");
    const std::string still = with("velocity: [0.25, 0.05, 0.0]", "velocity: [0, 0, 0]", text);
    expectSingleError(still, lineOf(still, "current:"), "world.current", "needs a non-zero velocity");
}
} // namespace auvplan::mission

namespace auvplan::mission
{
// vehicle.model, max_thrust_speed and sensors of the contract (issue 14).
TEST(ScenarioLoader, VehicleModelsAndSensorsLoadValidateAndRoundTrip)
{
    const std::string vehicle = "vehicle:\n  radius: 0.5\n  speed: 1.0\n";
    const std::string sea = "vehicle:\n  radius: 0.5\n  speed: 1.0\n  model: bluerov2_heavy\n  max_thrust_speed: 0.6\n"
                            "sensors: {range: 20, position_noise: 0.2, rate_hz: 4, navigation_noise: 0.05}\n";
    const std::string text = with(vehicle, sea);
    const LoadResult r = loadScenarioText(text, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    const VehicleSpec &v = r.scenario->vehicles.front();
    EXPECT_EQ(v.model.name, "bluerov2_heavy");
    ASSERT_TRUE(v.model.dynamics.has_value());
    EXPECT_DOUBLE_EQ(v.model.dynamics->mass, 13.5);
    EXPECT_EQ(v.model.maxThrustSpeed, 0.6);
    ASSERT_TRUE(r.scenario->sensors.has_value());
    EXPECT_DOUBLE_EQ(r.scenario->sensors->range, 20.0);
    EXPECT_DOUBLE_EQ(r.scenario->sensors->rateHz, 4.0);
    EXPECT_DOUBLE_EQ(r.scenario->sensors->navigationTauS, 10.0); // the documented default
    const LoadResult again = loadScenarioText(writeScenarioText(*r.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    EXPECT_EQ(again.scenario->vehicles.front().model.name, "bluerov2_heavy");
    EXPECT_EQ(again.scenario->vehicles.front().model.maxThrustSpeed, 0.6);
    EXPECT_DOUBLE_EQ(again.scenario->sensors->positionNoise, 0.2);
    // Without the keys: the kinematic vehicle and perfect perception, as before.
    const LoadResult plain = loadScenarioText(kValid, "x.yaml");
    EXPECT_TRUE(plain.scenario->vehicles.front().model.kinematic());
    EXPECT_FALSE(plain.scenario->sensors.has_value());

    // An unknown model lists the known ones.
    const std::string unknown = with("model: bluerov2_heavy", "model: bluerov3", text);
    expectSingleError(unknown, lineOf(unknown, "model:"), "vehicle.model",
                      "\"bluerov3\" is not a known vehicle model (known: kinematic, bluerov2_heavy, remus100");
    const std::string noisy = with("position_noise: 0.2", "position_noise: -0.2", text);
    expectSingleError(noisy, lineOf(noisy, "sensors:"), "sensors.position_noise", "must be >= 0");
    const std::string typo = with("rate_hz: 4", "rate: 4", text);
    expectSingleError(typo, lineOf(typo, "sensors:"), "sensors.rate", "is not a known key");
    const std::string slow = with("max_thrust_speed: 0.6", "max_thrust_speed: 0", text);
    expectSingleError(slow, lineOf(slow, "max_thrust_speed"), "vehicle.max_thrust_speed", "must be > 0");
}

// A vehicle of one's own: a mapping of parameters on a published base, or with its thrusters.
TEST(ScenarioLoader, AVehicleOfOnesOwnIsAMappingOfParameters)
{
    const std::string vehicle = "vehicle:\n  radius: 0.5\n  speed: 1.0\n";
    const std::string own = "vehicle:\n  radius: 0.5\n  speed: 1.0\n"
                            "  model: {base: bluerov2_heavy, name: heavier_rov, mass: 15.0, "
                            "quadratic_damping: [160, 230, 200, 1.2, 0.5, 1.6]}\n";
    const std::string text = with(vehicle, own);
    const LoadResult r = loadScenarioText(text, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    const VehicleModelSpec &m = r.scenario->vehicles.front().model;
    EXPECT_EQ(m.name, "heavier_rov");
    EXPECT_DOUBLE_EQ(m.dynamics->mass, 15.0);
    EXPECT_DOUBLE_EQ(m.dynamics->quadraticDamping(0, 0), 160.0);
    EXPECT_DOUBLE_EQ(m.dynamics->linearDamping(0), 13.7); // the base's, kept
    const LoadResult again = loadScenarioText(writeScenarioText(*r.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    EXPECT_DOUBLE_EQ(again.scenario->vehicles.front().model.dynamics->mass, 15.0);

    const std::string thrusters =
        with(vehicle, "vehicle:\n  radius: 0.5\n  speed: 1.0\n"
                      "  model: {mass: 10, displaced_volume: 0.01, inertia: [0.2, 0.2, 0.3],\n"
                      "          added_mass: [5, 6, 15, 0.1, 0.1, 0.2], linear_damping: [10, 10, 30, 0, 0.5, 0],\n"
                      "          quadratic_damping: [100, 150, 150, 1, 0.5, 1], thrust_forward_n: 30,\n"
                      "          thrust_reverse_n: 25, thruster_diameter_m: 0.076,\n"
                      "          thrusters: [{position: [0.2, 0.1, 0], direction: [1, -1, 0]},\n"
                      "                      {position: [0.2, -0.1, 0], direction: [1, 1, 0]},\n"
                      "                      {position: [-0.2, 0.1, 0], direction: [-1, -1, 0]},\n"
                      "                      {position: [-0.2, -0.1, 0], direction: [-1, 1, 0]},\n"
                      "                      {position: [0, 0.15, 0], direction: [0, 0, -1]},\n"
                      "                      {position: [0, -0.15, 0], direction: [0, 0, -1]}]}\n");
    const LoadResult t = loadScenarioText(thrusters, "t.yaml");
    ASSERT_TRUE(t.ok()) << t.errorText();
    EXPECT_EQ(t.scenario->vehicles.front().model.dynamics->thrusters.allocation.cols(), 6);

    const std::string heavy = with("mass: 15.0", "mass: -15.0", text);
    expectSingleError(heavy, lineOf(heavy, "model:"), "vehicle.model.mass", "must be > 0");
    const std::string base = with("base: bluerov2_heavy", "base: kinematic", text);
    expectSingleError(base, lineOf(base, "model:"), "vehicle.model.base", "is not a published vehicle model");
    const std::string unstable = with("mass: 15.0", "added_mass: [-30, 0, 0, 0, 0, 0]", text);
    expectSingleError(unstable, lineOf(unstable, "model:"), "vehicle.model", "positive definite");
    const std::string impostor = with("name: heavier_rov", "name: remus100", text);
    expectSingleError(impostor, lineOf(impostor, "model:"), "vehicle.model.name", "is the name of a built-in model");
    const std::string nothing = with(vehicle, "vehicle:\n  radius: 0.5\n  speed: 1.0\n  model: {mass: 10}\n");
    expectSingleError(nothing, lineOf(nothing, "model:"), "vehicle.model", "needs `base`");
}
} // namespace auvplan::mission

namespace auvplan::mission
{
// world.fish: the contract's keys, the documented defaults, file:line: key errors, the writer.
TEST(ScenarioLoader, AFishSchoolLoadsValidatesAndRoundTrips)
{
    const std::string cage = "  cage: {center: [15, 0], radius: 30, depth: 10}\n";
    const std::string fish = "  fish:\n    count: 2000\n    body_length: 0.6\n    speed_bl_s: 0.8\n"
                             "    depth: [1, 7]\n    reaction_distance: 2.5\n";
    const std::string text = with("  points_of_interest:", cage + fish + "  points_of_interest:");
    const LoadResult r = loadScenarioText(text, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    ASSERT_TRUE(r.scenario->fish.has_value());
    const fish::SchoolSpec &s = *r.scenario->fish;
    EXPECT_EQ(s.count, 2000);
    EXPECT_DOUBLE_EQ(s.bodyLength, 0.6);
    EXPECT_DOUBLE_EQ(s.speedBlS, 0.8);
    EXPECT_DOUBLE_EQ(s.depthMin, 1.0);
    EXPECT_DOUBLE_EQ(s.depthMax, 7.0);
    EXPECT_DOUBLE_EQ(s.reactionDistance, 2.5);
    EXPECT_FALSE(s.allowContacts);
    const LoadResult again = loadScenarioText(writeScenarioText(*r.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    ASSERT_TRUE(again.scenario->fish.has_value());
    EXPECT_EQ(again.scenario->fish->count, 2000);
    EXPECT_DOUBLE_EQ(again.scenario->fish->depthMax, 7.0);
    EXPECT_DOUBLE_EQ(again.scenario->fish->reactionDistance, 2.5);
    // Every key optional: the contract's example values.
    const LoadResult plain =
        loadScenarioText(with("  points_of_interest:", cage + "  fish: {}\n  points_of_interest:"), "x.yaml");
    ASSERT_TRUE(plain.ok()) << plain.errorText();
    EXPECT_EQ(plain.scenario->fish->count, 1000);
    EXPECT_DOUBLE_EQ(plain.scenario->fish->depthMin, 2.0);
    EXPECT_FALSE(loadScenarioText(kValid, "x.yaml").scenario->fish.has_value());

    const std::string zero = with("count: 2000", "count: 0", text);
    expectSingleError(zero, lineOf(zero, "count:"), "world.fish.count", "must be >= 1");
    const std::string band = with("depth: [1, 7]", "depth: [7, 1]", text);
    expectSingleError(band, lineOf(band, "depth: [7"), "world.fish.depth", "0 <= min < max");
    const std::string typo = with("reaction_distance", "reaction_distanse", text);
    expectSingleError(typo, lineOf(typo, "reaction_distanse"), "world.fish.reaction_distanse", "");
    const std::string noCage = with("  points_of_interest:", fish + "  points_of_interest:");
    expectSingleError(noCage, lineOf(noCage, "  fish:"), "world.fish", "needs world.cage");
}
} // namespace auvplan::mission

namespace auvplan::mission
{
TEST(ScenarioLoader, ADeformingNetLoadsValidatesAndRoundTrips)
{
    const std::string cage = "  cage:\n    center: [15, 0]\n    radius: 30\n    depth: 10\n    net:\n"
                             "      solidity: 0.2\n      sinker_weight_n: 60000\n";
    const std::string text = with("  points_of_interest:", cage + "  points_of_interest:");
    const LoadResult r = loadScenarioText(text, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    const auto &net = r.scenario->world->cage()->net;
    ASSERT_TRUE(net.has_value());
    EXPECT_DOUBLE_EQ(net->solidity, 0.2);
    EXPECT_DOUBLE_EQ(net->sinkerWeightN, 60000.0);
    const LoadResult again = loadScenarioText(writeScenarioText(*r.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    ASSERT_TRUE(again.scenario->world->cage()->net.has_value());
    EXPECT_DOUBLE_EQ(again.scenario->world->cage()->net->sinkerWeightN, 60000.0);
    // Both keys optional: the contract's example values.
    const LoadResult plain =
        loadScenarioText(with("  points_of_interest:",
                              "  cage: {center: [15, 0], radius: 30, depth: 10, net: {}}\n  points_of_interest:"),
                         "x.yaml");
    ASSERT_TRUE(plain.ok()) << plain.errorText();
    EXPECT_DOUBLE_EQ(plain.scenario->world->cage()->net->solidity, 0.25);
    EXPECT_DOUBLE_EQ(plain.scenario->world->cage()->net->sinkerWeightN, 40000.0);
    const LoadResult rigid = loadScenarioText(
        with("  points_of_interest:", "  cage: {center: [15, 0], radius: 30, depth: 10}\n  points_of_interest:"),
        "x.yaml");
    ASSERT_TRUE(rigid.ok()) << rigid.errorText();
    EXPECT_FALSE(rigid.scenario->world->cage()->net.has_value());

    const std::string solid = with("solidity: 0.2", "solidity: 1.2", text);
    expectSingleError(solid, lineOf(solid, "    net:"), "world.cage.net", "solidity must be in (0, 1)");
    const std::string light = with("sinker_weight_n: 60000", "sinker_weight_n: -5", text);
    expectSingleError(light, lineOf(light, "sinker_weight_n"), "world.cage.net.sinker_weight_n", "");
    const std::string typo = with("solidity", "solidty", text);
    expectSingleError(typo, lineOf(typo, "solidty"), "world.cage.net.solidty", "");
}

TEST(ScenarioLoader, TheNetBeliefDefaultsToTheCurrentEstimateLoadsEnvelopeRoundTripsAndRefusesOthers)
{
    const std::string cage = "  cage:\n    center: [15, 0]\n    radius: 30\n    depth: 10\n    net:\n"
                             "      solidity: 0.2\n";
    const std::string plain = with("  points_of_interest:", cage + "  points_of_interest:");
    const LoadResult byDefault = loadScenarioText(plain, "x.yaml");
    ASSERT_TRUE(byDefault.ok()) << byDefault.errorText();
    EXPECT_EQ(byDefault.scenario->world->cage()->net->belief, environment::NetBeliefMode::CurrentEstimate);
    for (const auto &[word, mode] : {std::pair{"envelope", environment::NetBeliefMode::Envelope},
                                     std::pair{"current_estimate", environment::NetBeliefMode::CurrentEstimate}})
    {
        const std::string given =
            with("      solidity: 0.2\n", std::string("      solidity: 0.2\n      belief: ") + word + "\n", plain);
        const LoadResult r = loadScenarioText(given, "x.yaml");
        ASSERT_TRUE(r.ok()) << r.errorText();
        EXPECT_EQ(r.scenario->world->cage()->net->belief, mode) << word;
        const std::string written = writeScenarioText(*r.scenario);
        EXPECT_NE(written.find(std::string("belief: ") + word), std::string::npos) << written;
        const LoadResult again = loadScenarioText(written, "again.yaml");
        ASSERT_TRUE(again.ok()) << again.errorText();
        EXPECT_EQ(again.scenario->world->cage()->net->belief, mode) << word;
    }
    const std::string wrong = with("      solidity: 0.2\n", "      solidity: 0.2\n      belief: truth\n", plain);
    expectSingleError(wrong, lineOf(wrong, "belief: truth"), "world.cage.net.belief",
                      "must be current_estimate or envelope, got \"truth\"");
    const std::string number = with("      solidity: 0.2\n", "      solidity: 0.2\n      belief: [1]\n", plain);
    expectSingleError(number, lineOf(number, "belief: [1]"), "world.cage.net.belief", "");
}

TEST(ScenarioLoader, TheNetCalibrationDefaultsToFullScaleMechanicalRoundTripsAndRefusesOthers)
{
    const std::string cage = "  cage:\n    center: [15, 0]\n    radius: 30\n    depth: 10\n    net:\n"
                             "      solidity: 0.2\n";
    const std::string plain = with("  points_of_interest:", cage + "  points_of_interest:");
    const LoadResult byDefault = loadScenarioText(plain, "x.yaml");
    ASSERT_TRUE(byDefault.ok()) << byDefault.errorText();
    EXPECT_EQ(byDefault.scenario->world->cage()->net->calibration, environment::NetCalibration::FullScale);
    for (const auto &[word, mode] : {std::pair{"full_scale", environment::NetCalibration::FullScale},
                                     std::pair{"mechanical", environment::NetCalibration::Mechanical}})
    {
        const std::string given =
            with("      solidity: 0.2\n", std::string("      solidity: 0.2\n      calibration: ") + word + "\n", plain);
        const LoadResult r = loadScenarioText(given, "x.yaml");
        ASSERT_TRUE(r.ok()) << r.errorText();
        EXPECT_EQ(r.scenario->world->cage()->net->calibration, mode) << word;
        const std::string written = writeScenarioText(*r.scenario);
        EXPECT_NE(written.find(std::string("calibration: ") + word), std::string::npos) << written;
        const LoadResult again = loadScenarioText(written, "again.yaml");
        ASSERT_TRUE(again.ok()) << again.errorText();
        EXPECT_EQ(again.scenario->world->cage()->net->calibration, mode) << word;
    }
    const std::string wrong = with("      solidity: 0.2\n", "      solidity: 0.2\n      calibration: lader\n", plain);
    expectSingleError(wrong, lineOf(wrong, "calibration: lader"), "world.cage.net.calibration",
                      "must be full_scale or mechanical, got \"lader\"");
    const std::string number = with("      solidity: 0.2\n", "      solidity: 0.2\n      calibration: [1]\n", plain);
    expectSingleError(number, lineOf(number, "calibration: [1]"), "world.cage.net.calibration", "");
}
} // namespace auvplan::mission

namespace auvplan::mission
{
TEST(ScenarioLoader, TheDisturbanceWeightLoadsDefaultsWithFishAndRoundTrips)
{
    const std::string cage = "  cage: {center: [15, 0], radius: 30, depth: 10}\n  fish: {reaction_distance: 2.5}\n";
    const std::string fishText = with("  points_of_interest:", cage + "  points_of_interest:");
    const LoadResult plain = loadScenarioText(fishText, "x.yaml");
    ASSERT_TRUE(plain.ok()) << plain.errorText();
    EXPECT_FALSE(plain.scenario->planner.local.disturbanceWeight.has_value());
    const local::LocalPlannerSettings s = localSettingsFor(*plain.scenario, plain.scenario->vehicles.front());
    EXPECT_DOUBLE_EQ(s.disturbanceWeight, kDefaultDisturbanceWeight);
    EXPECT_DOUBLE_EQ(s.fishReactionDistance, 2.5);
    // Without fish: no cost.
    const LoadResult noFish = loadScenarioText(kValid, "x.yaml");
    EXPECT_DOUBLE_EQ(localSettingsFor(*noFish.scenario, noFish.scenario->vehicles.front()).disturbanceWeight, 0.0);
    // Given: kept, written back.
    const std::string given = with("planner:", "planner:\n  local: {disturbance_weight: 2}", fishText);
    const LoadResult r = loadScenarioText(given, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    EXPECT_DOUBLE_EQ(*r.scenario->planner.local.disturbanceWeight, 2.0);
    const LoadResult again = loadScenarioText(writeScenarioText(*r.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    EXPECT_DOUBLE_EQ(*again.scenario->planner.local.disturbanceWeight, 2.0);
    const std::string negative = with("disturbance_weight: 2", "disturbance_weight: -1", given);
    expectSingleError(negative, lineOf(negative, "disturbance_weight"), "planner.local.disturbance_weight", "");
}

TEST(ScenarioLoader, TheRouteDisturbanceWeightLoadsRoundTripsAndRefusesANegativeOne)
{
    const std::string cage = "  cage: {center: [15, 0], radius: 30, depth: 10}\n  fish: {reaction_distance: 2.5}\n";
    const std::string fishText = with("  points_of_interest:", cage + "  points_of_interest:");
    const LoadResult plain = loadScenarioText(fishText, "x.yaml");
    ASSERT_TRUE(plain.ok()) << plain.errorText();
    EXPECT_FALSE(plain.scenario->planner.global.disturbanceWeight.has_value());
    const std::string given = with("seed: 1}", "seed: 1, disturbance_weight: 0.25}", fishText);
    const LoadResult r = loadScenarioText(given, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    EXPECT_DOUBLE_EQ(*r.scenario->planner.global.disturbanceWeight, 0.25);
    const LoadResult again = loadScenarioText(writeScenarioText(*r.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    EXPECT_DOUBLE_EQ(*again.scenario->planner.global.disturbanceWeight, 0.25);
    const std::string negative = with("disturbance_weight: 0.25", "disturbance_weight: -1", given);
    expectSingleError(negative, lineOf(negative, "disturbance_weight"), "planner.global.disturbance_weight", "");
}

TEST(ScenarioLoader, TheNlpSolverDefaultsToFastLoadsIpoptRoundTripsAndRefusesOthers)
{
    const LoadResult plain = loadScenarioText(kValid, "x.yaml");
    ASSERT_TRUE(plain.ok()) << plain.errorText();
    EXPECT_FALSE(plain.scenario->planner.local.solver.has_value());
    EXPECT_EQ(localSettingsFor(*plain.scenario, plain.scenario->vehicles.front()).solver, local::NlpBackend::Fast);
    const std::string given = with("planner:", "planner:\n  local: {solver: ipopt}");
    const LoadResult r = loadScenarioText(given, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    EXPECT_EQ(localSettingsFor(*r.scenario, r.scenario->vehicles.front()).solver, local::NlpBackend::Ipopt);
    const LoadResult again = loadScenarioText(writeScenarioText(*r.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    ASSERT_TRUE(again.scenario->planner.local.solver.has_value());
    EXPECT_EQ(*again.scenario->planner.local.solver, local::NlpBackend::Ipopt);
    const std::string unknown = with("solver: ipopt", "solver: mumps", given);
    expectSingleError(unknown, lineOf(unknown, "solver: mumps"), "planner.local.solver", "known: fast, ipopt");
    const std::string notText = with("solver: ipopt", "solver: [fast]", given);
    expectSingleError(notText, lineOf(notText, "solver: [fast]"), "planner.local.solver", "");
}

/// A small net-inspection scenario (planner.inspection: coverage, issue 17).
const std::string kCoverage = R"(format: auvplan-scenario/1
name: coverage_unit
vehicle: {radius: 0.3, speed: 0.5}
planner:
  inspection: coverage
  coverage:
    standoff: 1.5
    speed: 0.25
    camera_fov_deg: [60, 45]
    max_incidence_deg: 30
    depth: [1, 4]
world:
  bounds: {min: [-8, -8, 0], max: [8, 8, 6]}
  cage: {center: [0, 0], radius: 6, depth: 5, net_clearance: 0.3}
vehicles:
  - name: auv1
    start: [0, 0, 2]
    goals: [[0, 0, 1]]
)";

TEST(ScenarioLoader, CoverageLoadsValidatesAndRoundTrips)
{
    const LoadResult r = loadScenarioText(kCoverage, "x.yaml");
    ASSERT_TRUE(r.ok()) << r.errorText();
    const PlannerSpec &p = r.scenario->planner;
    EXPECT_EQ(p.inspection, Inspection::Coverage);
    EXPECT_DOUBLE_EQ(p.coverage.standoff, 1.5);
    EXPECT_DOUBLE_EQ(p.coverage.speed, 0.25);
    EXPECT_DOUBLE_EQ(p.coverage.fovHorizontalDeg, 60.0);
    EXPECT_DOUBLE_EQ(p.coverage.fovVerticalDeg, 45.0);
    EXPECT_DOUBLE_EQ(p.coverage.depthMin, 1.0);
    EXPECT_DOUBLE_EQ(p.coverage.depthMax, 4.0);
    EXPECT_EQ(p.coverage.pattern, coverage::Pattern::Lawnmower);
    // The extensions, written back and read again.
    const std::string extended = with("    depth: [1, 4]\n",
                                      "    depth: [1, 4]\n    overlap: 0.3\n    target: 0.9\n    pattern: circles\n"
                                      "    standoff_tolerance: 0.4\n    follow_weight: 20\n    bottom: true\n",
                                      kCoverage);
    const LoadResult e = loadScenarioText(extended, "x.yaml");
    ASSERT_TRUE(e.ok()) << e.errorText();
    const LoadResult again = loadScenarioText(writeScenarioText(*e.scenario), "again.yaml");
    ASSERT_TRUE(again.ok()) << again.errorText();
    const PlannerSpec &q = again.scenario->planner;
    EXPECT_EQ(q.inspection, Inspection::Coverage);
    EXPECT_DOUBLE_EQ(q.coverage.overlap, 0.3);
    EXPECT_DOUBLE_EQ(q.coverage.target, 0.9);
    EXPECT_DOUBLE_EQ(q.coverage.standoffTolerance, 0.4);
    EXPECT_DOUBLE_EQ(q.coverageFollowWeight, 20.0);
    EXPECT_EQ(q.coverage.pattern, coverage::Pattern::Circles);
    EXPECT_TRUE(q.coverage.bottom);
    EXPECT_FALSE(p.coverage.bottom);
    EXPECT_DOUBLE_EQ(q.coverage.depthMax, 4.0);

    // Errors name the key and its line.
    const std::string deep = with("depth: [1, 4]", "depth: [1, 5.5]", kCoverage);
    expectSingleError(deep, lineOf(deep, "  coverage:"), "planner.coverage.depth", "net bottom");
    const std::string close = with("standoff: 1.5", "standoff: 0.55", kCoverage);
    expectSingleError(close, lineOf(close, "  coverage:"), "planner.coverage.standoff", "net_clearance");
    const std::string pattern = with("depth: [1, 4]", "depth: [1, 4]\n    pattern: spiral", kCoverage);
    expectSingleError(pattern, lineOf(pattern, "spiral"), "planner.coverage.pattern", "lawnmower or circles");
    const std::string fov = with("[60, 45]", "[60, 190]", kCoverage);
    expectSingleError(fov, lineOf(fov, "camera_fov_deg"), "planner.coverage.camera_fov_deg", "[1, 180)");
    const std::string tiny = with("depth: [1, 4]", "depth: [1, 4]\n    patch_size: 0.05\n    bottom: true", kCoverage);
    const LoadResult small = loadScenarioText(tiny, "x.yaml");
    EXPECT_TRUE(small.ok()) << small.errorText(); // 6 m cage: about 67,000 patches
    const std::string huge = with("radius: 6, depth: 5", "radius: 60, depth: 5", tiny);
    expectSingleError(with("[-8, -8, 0], max: [8, 8, 6]", "[-80, -80, 0], max: [80, 80, 6]", huge),
                      lineOf(huge, "  coverage:"), "planner.coverage.patch_size", "patches");
    const std::string unknown = with("speed: 0.25", "speed: 0.25\n    sped: 1", kCoverage);
    const LoadResult u = loadScenarioText(unknown, "x.yaml");
    ASSERT_FALSE(u.ok());
    EXPECT_THAT(u.errorText(), HasSubstr("sped"));
    const std::string noCage =
        with("  cage: {center: [0, 0], radius: 6, depth: 5, net_clearance: 0.3}\n", "", kCoverage);
    expectSingleError(noCage, lineOf(noCage, "inspection: coverage"), "planner.inspection", "needs world.cage");
    const std::string inspection = with("inspection: coverage", "inspection: everything", kCoverage);
    expectSingleError(inspection, lineOf(inspection, "inspection:"), "planner.inspection",
                      "route, opportunistic or coverage");
}
} // namespace auvplan::mission
