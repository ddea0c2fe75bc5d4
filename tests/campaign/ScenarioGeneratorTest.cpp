// The random scenario generator (campaigns), the scenario writer (round trips through the
// loader) and the typed failure reasons.
#include "campaign/ScenarioGenerator.h"

#include "environment/Current.h"
#include "environment/Net.h"
#include "global/PlannerRegistry.h"
#include "planners/Planners.h"
#include "scenario/ScenarioLoader.h"
#include "scenario/ScenarioWriter.h"
#include "sim/FailureReason.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <variant>

namespace auvplan::mission
{
namespace
{
using environment::Box;
using environment::ConstantVelocityMotion;
using environment::SinusoidMotion;
using environment::Sphere;
using environment::WaypointMotion;
using ::testing::HasSubstr;

/// Every value of two scenarios is the same (exactly: the writer's numbers round-trip).
void expectSameScenario(const Scenario &a, const Scenario &b)
{
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.description, b.description);
    EXPECT_EQ(a.expectSuccess, b.expectSuccess);
    // planner
    EXPECT_EQ(a.planner.horizon, b.planner.horizon);
    EXPECT_EQ(a.planner.step, b.planner.step);
    EXPECT_EQ(a.planner.rateHz, b.planner.rateHz);
    EXPECT_EQ(a.planner.observationDistance, b.planner.observationDistance);
    EXPECT_EQ(a.planner.prediction, b.planner.prediction);
    EXPECT_EQ(a.planner.inspection, b.planner.inspection);
    EXPECT_EQ(a.planner.global.algorithm, b.planner.global.algorithm);
    EXPECT_EQ(a.planner.global.timeLimitS, b.planner.global.timeLimitS);
    EXPECT_EQ(a.planner.global.seed, b.planner.global.seed);
    EXPECT_EQ(a.planner.global.clearance, b.planner.global.clearance);
    EXPECT_EQ(a.planner.local.algorithm, b.planner.local.algorithm);
    EXPECT_EQ(a.planner.local.safetyMargin, b.planner.local.safetyMargin);
    EXPECT_EQ(a.planner.local.maxTurnAngle, b.planner.local.maxTurnAngle);
    EXPECT_EQ(a.planner.local.maxClimbAngle, b.planner.local.maxClimbAngle);
    EXPECT_EQ(a.planner.local.solverTimeFraction, b.planner.local.solverTimeFraction);
    EXPECT_EQ(a.limits.timeS, b.limits.timeS);
    EXPECT_EQ(a.limits.goalTolerance, b.limits.goalTolerance);
    EXPECT_EQ(a.limits.legTimeS, b.limits.legTimeS);
    // vehicles
    ASSERT_EQ(a.vehicles.size(), b.vehicles.size());
    for (std::size_t i = 0; i < a.vehicles.size(); ++i)
    {
        const VehicleSpec &u = a.vehicles[i];
        const VehicleSpec &v = b.vehicles[i];
        EXPECT_EQ(u.name, v.name);
        EXPECT_EQ(u.start, v.start);
        EXPECT_EQ(u.goals, v.goals);
        EXPECT_EQ(u.hasWaypoints, v.hasWaypoints);
        EXPECT_EQ(u.waypoints, v.waypoints);
        EXPECT_EQ(u.radius, v.radius);
        EXPECT_EQ(u.speed, v.speed);
    }
    // world
    ASSERT_TRUE(a.world && b.world);
    const auto &w = a.world->description();
    const auto &x = b.world->description();
    EXPECT_EQ(w.bounds.min, x.bounds.min);
    EXPECT_EQ(w.bounds.max, x.bounds.max);
    ASSERT_EQ(w.cage.has_value(), x.cage.has_value());
    if (w.cage)
    {
        EXPECT_EQ(w.cage->center, x.cage->center);
        EXPECT_EQ(w.cage->radius, x.cage->radius);
        EXPECT_EQ(w.cage->depth, x.cage->depth);
        EXPECT_EQ(w.cage->netClearance, x.cage->netClearance);
    }
    ASSERT_EQ(w.obstacles.size(), x.obstacles.size());
    for (std::size_t i = 0; i < w.obstacles.size(); ++i)
    {
        ASSERT_EQ(w.obstacles[i].index(), x.obstacles[i].index()) << "obstacle " << i;
        if (const auto *s = std::get_if<Sphere>(&w.obstacles[i]))
        {
            EXPECT_EQ(s->center, std::get<Sphere>(x.obstacles[i]).center);
            EXPECT_EQ(s->radius, std::get<Sphere>(x.obstacles[i]).radius);
        }
        else
        {
            EXPECT_EQ(std::get<Box>(w.obstacles[i]).min, std::get<Box>(x.obstacles[i]).min);
            EXPECT_EQ(std::get<Box>(w.obstacles[i]).max, std::get<Box>(x.obstacles[i]).max);
        }
    }
    ASSERT_EQ(w.movingObstacles.size(), x.movingObstacles.size());
    for (std::size_t i = 0; i < w.movingObstacles.size(); ++i)
    {
        const auto &m = w.movingObstacles[i].motion.model();
        const auto &n = x.movingObstacles[i].motion.model();
        EXPECT_EQ(w.movingObstacles[i].radius, x.movingObstacles[i].radius);
        ASSERT_EQ(m.index(), n.index()) << "moving obstacle " << i;
        if (const auto *c = std::get_if<ConstantVelocityMotion>(&m))
        {
            EXPECT_EQ(c->start, std::get<ConstantVelocityMotion>(n).start);
            EXPECT_EQ(c->velocity, std::get<ConstantVelocityMotion>(n).velocity);
        }
        else if (const auto *s = std::get_if<SinusoidMotion>(&m))
        {
            EXPECT_EQ(s->center, std::get<SinusoidMotion>(n).center);
            EXPECT_EQ(s->amplitude, std::get<SinusoidMotion>(n).amplitude);
            EXPECT_EQ(s->omega, std::get<SinusoidMotion>(n).omega);
            EXPECT_EQ(s->phase, std::get<SinusoidMotion>(n).phase);
        }
        else
        {
            EXPECT_EQ(std::get<WaypointMotion>(m).times, std::get<WaypointMotion>(n).times);
            EXPECT_EQ(std::get<WaypointMotion>(m).points, std::get<WaypointMotion>(n).points);
        }
    }
    EXPECT_EQ(w.pointsOfInterest, x.pointsOfInterest);
}

Scenario reload(const Scenario &scenario, const ScenarioComments &comments = {})
{
    const std::string text = writeScenarioText(scenario, comments);
    LoadResult r = loadScenarioText(text, "written.yaml");
    EXPECT_TRUE(r.ok()) << r.errorText() << "\n" << text;
    return r.ok() ? std::move(*r.scenario) : Scenario{};
}

double wallGap(const environment::Cage &cage, const Vec3 &p)
{
    return cage.radius - std::hypot(p.x() - cage.center.x(), p.y() - cage.center.y());
}
/// Every node of the wall lies inside the world's bounds, with the bounds' metre to spare, at eight
/// speeds up to the strongest of the site's current: a vehicle inside the deformed net is inside
/// the bounds, and at the strongest in the opposite direction (a tide that turns). Returns how far
/// the wall gets beyond the rigid cage's radius (m).
double expectTheBoundsHoldTheNet(const environment::World &world)
{
    const environment::Cage &cage = *world.cage();
    const auto &current = world.description().current;
    EXPECT_TRUE(current.has_value());
    if (!current)
        return 0.0;
    const auto field = std::make_shared<environment::CurrentField>(*current);
    environment::NetFlow flow;
    flow.factor = [field](double depth) { return field->profileFactor(depth); };
    const environment::Aabb &bounds = world.bounds();
    double beyond = 0.0;
    for (int i = 1; i <= 9; ++i)
    {
        flow.direction = (i <= 8 ? 1.0 : -1.0) * current->velocity.head<2>().normalized();
        flow.speed = (field->maxSpeed() + 0.01) * std::min(i, 8) / 8.0;
        const auto shape = environment::NetShape::solve(cage, flow);
        for (int j = 0; j < shape->strips(); ++j)
            for (int k = 0; k <= shape->segments(); ++k)
            {
                const Vec3 &p = shape->wallNode(j, k);
                for (int a = 0; a < 2; ++a)
                {
                    EXPECT_GE(p[a] - bounds.min[a], 0.99) << "strip " << j << " node " << k << " at " << flow.speed;
                    EXPECT_GE(bounds.max[a] - p[a], 0.99) << "strip " << j << " node " << k << " at " << flow.speed;
                }
                beyond = std::max(beyond, std::hypot(p.x() - cage.center.x(), p.y() - cage.center.y()) - cage.radius);
            }
    }
    return beyond;
}

} // namespace

TEST(ScenarioWriter, EveryShippedScenarioRoundTrips)
{
    std::vector<std::filesystem::path> files;
    for (const char *folder : {"scenarios", "tests/data"})
        for (const auto &entry : std::filesystem::directory_iterator(std::string(AUVPLAN_SOURCE_DIR) + "/" + folder))
            if (entry.path().extension() == ".yaml")
                files.push_back(entry.path());
    ASSERT_GE(files.size(), 7u);
    for (const auto &file : files)
    {
        SCOPED_TRACE(file.string());
        const LoadResult original = loadScenarioFile(file.string());
        ASSERT_TRUE(original.ok()) << original.errorText();
        const Scenario again = reload(*original.scenario);
        expectSameScenario(*original.scenario, again);
        // Writing what was read back gives the same text: the writer is a fixed point.
        EXPECT_EQ(writeScenarioText(again), writeScenarioText(*original.scenario));
    }
}

TEST(ScenarioWriter, NumbersAreExactAndShort)
{
    EXPECT_EQ(formatExactNumber(0.1), "0.1");
    EXPECT_EQ(formatExactNumber(-12.25), "-12.25");
    EXPECT_EQ(formatExactNumber(3.0), "3");
    EXPECT_EQ(formatExactNumber(1e-7), "1e-07");
    for (const double v : {0.1 + 0.2, 1.0 / 3.0, -2.718281828459045, 1e300, 4.9e-324})
        EXPECT_EQ(std::strtod(formatExactNumber(v).c_str(), nullptr), v) << formatExactNumber(v);
    EXPECT_THROW(formatExactNumber(std::nan("")), std::invalid_argument);
}

TEST(ScenarioWriter, CommentsDoNotChangeTheScenario)
{
    const LoadResult r = loadScenarioFile(std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/case6_obstacle_rich.yaml");
    ASSERT_TRUE(r.ok());
    ScenarioComments comments;
    comments.header = "first line\nsecond line: with a colon # and a hash";
    comments.obstacles = {"buoy", "", "pipe"};
    comments.movingObstacles = {"fish"};
    comments.pointsOfInterest = {"on the net"};
    const std::string text = writeScenarioText(*r.scenario, comments);
    EXPECT_THAT(text, HasSubstr("# first line\n# second line: with a colon # and a hash\n"));
    EXPECT_THAT(text, HasSubstr("# buoy"));
    expectSameScenario(*r.scenario, reload(*r.scenario, comments));
}

TEST(ScenarioGenerator, SameSeedSameFileOtherSeedOtherFile)
{
    const GeneratedScenario a = generateScenario(42);
    const GeneratedScenario b = generateScenario(42);
    const GeneratedScenario c = generateScenario(43);
    EXPECT_EQ(a.text, b.text);
    EXPECT_NE(a.text, c.text);
    EXPECT_EQ(a.scenario.name, "random_42");
    EXPECT_THAT(a.scenario.description, HasSubstr("seed 42"));
    EXPECT_THAT(a.text, HasSubstr("# Replay: auvplan run random_42.yaml --deterministic"));
    EXPECT_EQ(a.scenario.sourceText, a.text);
    // Seeds of a campaign: index i of seed S is S + i, on any shard.
    EXPECT_EQ(campaignScenarioSeed(1000, 0), 1000u);
    EXPECT_EQ(campaignScenarioSeed(1000, 7), 1007u);
    EXPECT_EQ(campaignScenarioSeed(~std::uint64_t{0}, 1), 0u);
}

TEST(ScenarioGenerator, FishComeFromTheirOwnStreamInsideTheCage)
{
    GeneratorOptions withFish;
    withFish.sea.enabled = true;
    withFish.fish = true;
    GeneratorOptions without;
    without.sea.enabled = true;
    for (std::uint64_t seed = 1; seed <= 10; ++seed)
    {
        SCOPED_TRACE(seed);
        const GeneratedScenario f = generateScenario(seed, withFish);
        const GeneratedScenario n = generateScenario(seed, without);
        ASSERT_TRUE(f.scenario.fish.has_value());
        EXPECT_FALSE(n.scenario.fish.has_value());
        const fish::SchoolSpec &school = *f.scenario.fish;
        EXPECT_EQ(school.validate(), "");
        EXPECT_GE(school.depthMin, 1.0);
        EXPECT_LE(school.depthMax, f.scenario.world->cage()->depth - 1.0 + 1e-9);
        EXPECT_GE(school.speedBlS, 0.3);
        EXPECT_LE(school.speedBlS, 0.9);
        // The rest is the seed's: the same vehicles, goals and world.
        ASSERT_EQ(f.scenario.vehicles.size(), n.scenario.vehicles.size());
        for (std::size_t v = 0; v < f.scenario.vehicles.size(); ++v)
            EXPECT_EQ(f.scenario.vehicles[v].goals, n.scenario.vehicles[v].goals);
        // And it round-trips through the file.
        const Scenario again = reload(f.scenario);
        ASSERT_TRUE(again.fish.has_value());
        EXPECT_DOUBLE_EQ(again.fish->depthMax, school.depthMax);
        EXPECT_DOUBLE_EQ(again.fish->reactionDistance, school.reactionDistance);
    }
}

TEST(ScenarioGenerator, SeaScenariosPredictPeriodicallyUnlessAskedOtherwise)
{
    // The sea's planners track schools with a rate of turn and predict tracks that repeat
    // themselves by their history (docs/benchmarks.md section 7); the rest of the scenario is the
    // seed's, and without --sea the prediction is drawn as before.
    GeneratorOptions sea;
    sea.sea.enabled = true;
    GeneratorOptions drawn = sea;
    drawn.sea.prediction.reset();
    GeneratorOptions plain;
    int known = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed)
    {
        SCOPED_TRACE(seed);
        const GeneratedScenario s = generateScenario(seed, sea);
        const GeneratedScenario d = generateScenario(seed, drawn);
        const GeneratedScenario p = generateScenario(seed, plain);
        EXPECT_EQ(s.scenario.planner.prediction, Prediction::Periodic);
        EXPECT_EQ(d.scenario.planner.prediction, p.scenario.planner.prediction);
        EXPECT_NE(d.scenario.planner.prediction, Prediction::Periodic);
        known += p.scenario.planner.prediction == Prediction::KnownMotion;
        EXPECT_EQ(s.scenario.vehicles.front().goals, d.scenario.vehicles.front().goals);
        EXPECT_EQ(reload(s.scenario).planner.prediction, Prediction::Periodic);
    }
    EXPECT_GT(known, 0); // drawn: known_motion now and then
}

// A torpedo cruises at 1-1.5 m/s (its fins steer only above about 0.5 m/s); a thruster vehicle
// at 0.3-0.6 m/s. The rest of the scenario is the seed's either way.
TEST(ScenarioGenerator, AFinnedVehicleCruisesFastEnoughToSteer)
{
    GeneratorOptions rov;
    rov.sea.enabled = true;
    GeneratorOptions torpedo = rov;
    torpedo.sea.vehicleModel = "remus100";
    for (std::uint64_t seed = 1; seed <= 20; ++seed)
    {
        SCOPED_TRACE(seed);
        const GeneratedScenario a = generateScenario(seed, rov);
        const GeneratedScenario b = generateScenario(seed, torpedo);
        ASSERT_EQ(a.scenario.vehicles.size(), b.scenario.vehicles.size());
        for (std::size_t k = 0; k < a.scenario.vehicles.size(); ++k)
        {
            EXPECT_GE(a.scenario.vehicles[k].speed, 0.3);
            EXPECT_LE(a.scenario.vehicles[k].speed, 0.6);
            EXPECT_GE(b.scenario.vehicles[k].speed, 1.0);
            EXPECT_LE(b.scenario.vehicles[k].speed, 1.5);
            EXPECT_EQ(a.scenario.vehicles[k].goals, b.scenario.vehicles[k].goals);
            EXPECT_EQ(a.scenario.vehicles[k].start, b.scenario.vehicles[k].start);
        }
    }
}

TEST(ScenarioGenerator, ANetIsWeightedForItsSiteAndStartsAndGoalsKeepToItsEnvelope)
{
    GeneratorOptions options;
    options.sea.enabled = true;
    options.net = true;
    // The mechanical model, whose wall the weight alone keeps at 60 % of the radius (the default,
    // full_scale, is the next test's).
    options.netCalibration = environment::NetCalibration::Mechanical;
    GeneratorOptions rigidOptions = options;
    rigidOptions.net = false;
    int heavier = 0;
    int deformed = 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed)
    {
        SCOPED_TRACE(seed);
        const GeneratedScenario g = generateScenario(seed, options);
        const environment::World &world = *g.scenario.world;
        ASSERT_TRUE(world.cage() && world.cage()->net);
        const environment::NetSpec &net = *world.cage()->net;
        EXPECT_EQ(net.validate(), "");
        EXPECT_GE(net.solidity, 0.15);
        EXPECT_LE(net.solidity, 0.3);
        const double circumference = 2.0 * M_PI * world.cage()->radius;
        const double lightest = 25.0 * 9.81 * circumference;
        EXPECT_GE(net.sinkerWeightN, lightest - 1e-6);
        heavier += net.sinkerWeightN > 1.05 * lightest ? 1 : 0;
        // At the site's strongest current a planner keeping to the net gives up at most 40 % of
        // the cage (the tables' volume, as the generator measures it), and no more than with the
        // lightest weight.
        const auto &current = world.description().current;
        ASSERT_TRUE(current.has_value()); // the generator's currents are never still here
        const auto field = std::make_shared<environment::CurrentField>(*current);
        environment::NetFlow flow;
        flow.direction = current->velocity.head<2>().normalized();
        flow.speed = field->maxSpeed() + 0.01;
        flow.factor = [field](double depth) { return field->profileFactor(depth); };
        const double rigid = M_PI * world.cage()->radius * world.cage()->radius * world.cage()->depth;
        const auto plannedLoss = [&](const environment::Cage &cage)
        { return 1.0 - environment::NetShape::solve(cage, flow)->tableVolume(90, 0.5) / rigid; };
        const double loss = plannedLoss(*world.cage());
        EXPECT_LE(loss, 0.40 + 1e-9);
        // And its wall keeps at least 60 % of the radius from the axis (not collapsed).
        const auto shape = environment::NetShape::solve(*world.cage(), flow);
        for (int i = 0; i < 90; ++i)
            for (double z = 0.25; z < world.cage()->depth; z += 0.5)
                ASSERT_GE(shape->wallRadius(2.0 * M_PI * (i + 0.5) / 90, z), 0.6 * world.cage()->radius - 1e-9);
        environment::Cage light = *world.cage();
        light.net->sinkerWeightN = lightest;
        EXPECT_LE(loss, plannedLoss(light) + 1e-3); // the tables' grid is not exactly monotone
        deformed += loss > 0.05 ? 1 : 0;
        // Starts and goals keep the free margin to the envelope the planners keep to.
        environment::WorldDescription belief = world.description();
        belief.netView = environment::NetView::Envelope;
        belief.netEnvelopeSpanS = g.scenario.limits.timeS;
        const auto envelope = environment::World::create(std::move(belief));
        for (const VehicleSpec &v : g.scenario.vehicles)
        {
            EXPECT_GE(envelope->clearance(v.start, v.radius).clearance, options.freeMargin - 1e-9);
            for (const Vec3 &goal : v.goals)
                EXPECT_GE(envelope->clearance(goal, v.radius).clearance, options.freeMargin - 1e-9);
        }
        // It round-trips through the file, and without the option the cage is rigid.
        const Scenario again = reload(g.scenario);
        ASSERT_TRUE(again.world->cage()->net.has_value());
        EXPECT_DOUBLE_EQ(again.world->cage()->net->sinkerWeightN, net.sinkerWeightN);
        EXPECT_FALSE(generateScenario(seed, rigidOptions).scenario.world->cage()->net.has_value());
        expectTheBoundsHoldTheNet(world);
    }
    EXPECT_GT(heavier, 0);  // some sites need more than the lightest weight
    EXPECT_GE(deformed, 2); // and the nets do deform
    GeneratorOptions still;
    still.net = true;
    EXPECT_THROW(generateScenario(1, still), std::invalid_argument); // a net needs the sea
}

// By default (full_scale) the nets are drawn for the calibrated shapes: the weight is chosen with
// them (at these seeds' currents the calibrated net deforms more than the mechanical one, so some
// sites need more), and the key round-trips through the file.
TEST(ScenarioGenerator, AFullScaleNetIsWeightedForItsCalibratedShape)
{
    GeneratorOptions calibrated;
    calibrated.sea.enabled = true;
    calibrated.net = true;
    EXPECT_EQ(calibrated.netCalibration, environment::NetCalibration::FullScale);
    GeneratorOptions mechanical = calibrated;
    mechanical.netCalibration = environment::NetCalibration::Mechanical;
    int heavier = 0;
    int limited = 0;
    int bulging = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed)
    {
        SCOPED_TRACE(seed);
        const GeneratedScenario g = generateScenario(seed, calibrated);
        const environment::Cage &cage = *g.scenario.world->cage();
        ASSERT_TRUE(cage.net.has_value());
        EXPECT_EQ(cage.net->calibration, environment::NetCalibration::FullScale);
        const GeneratedScenario m = generateScenario(seed, mechanical);
        EXPECT_EQ(m.scenario.world->cage()->net->calibration, environment::NetCalibration::Mechanical);
        heavier += cage.net->sinkerWeightN > m.scenario.world->cage()->net->sinkerWeightN ? 1 : 0;
        const auto &current = g.scenario.world->description().current;
        ASSERT_TRUE(current.has_value());
        const auto field = std::make_shared<environment::CurrentField>(*current);
        environment::NetFlow flow;
        flow.direction = current->velocity.head<2>().normalized();
        flow.speed = field->maxSpeed() + 0.01;
        flow.factor = [field](double depth) { return field->profileFactor(depth); };
        const auto shape = environment::NetShape::solve(cage, flow);
        const double rigid = M_PI * cage.radius * cage.radius * cage.depth;
        EXPECT_LE(1.0 - shape->tableVolume(90, 0.5) / rigid, 0.40 + 1e-9);
        // The wall keeps 60 % of the radius, or, where the calibration holds it at its limit (a deep,
        // narrow cage, up to the heaviest weight tried), half the radius along every strip's azimuth.
        if (shape->calibrationLimited())
        {
            EXPECT_GE(shape->narrowestShare(), environment::kFullScaleNarrowest);
            ++limited;
        }
        else
            for (int i = 0; i < 90; ++i)
                for (double z = 0.25; z < cage.depth; z += 0.5)
                    ASSERT_GE(shape->wallRadius(2.0 * M_PI * (i + 0.5) / 90, z), 0.6 * cage.radius - 1e-9);
        const Scenario again = reload(g.scenario);
        EXPECT_EQ(again.world->cage()->net->calibration, environment::NetCalibration::FullScale);
        // The bounds hold the deformed wall, which bulges beyond the rigid cage's box.
        bulging += expectTheBoundsHoldTheNet(*g.scenario.world) > 1.0 ? 1 : 0;
    }
    EXPECT_GT(bulging, 0); // a wall bulging more than the rigid box's metre (checked above)
    EXPECT_GT(heavier, 0); // the calibrated net deforms more at the same weight
    EXPECT_LT(limited, 4); // and most cages are not held at the limit
}

TEST(ScenarioGenerator, GeneratedFilesRoundTrip)
{
    for (std::uint64_t seed = 1; seed <= 20; ++seed)
    {
        SCOPED_TRACE(seed);
        const GeneratedScenario g = generateScenario(seed);
        // The text read back and written again is the same text (comments aside).
        const Scenario again = reload(g.scenario);
        expectSameScenario(g.scenario, again);
        EXPECT_EQ(writeScenarioText(again, g.comments), g.text);
    }
}

TEST(ScenarioGenerator, ScenariosAreValidFairAndVaried)
{
    const GeneratorOptions options;
    std::set<std::size_t> motionModels;
    std::set<std::size_t> shapes;
    std::set<std::size_t> vehicleCounts;
    std::set<std::size_t> goalCounts;
    int obstaclesThroughTheNet = 0;
    int blockedLegs = 0;
    int poisNearTheNet = 0;
    for (std::uint64_t seed = 100; seed < 200; ++seed)
    {
        SCOPED_TRACE(seed);
        const GeneratedScenario g = generateScenario(seed);
        const Scenario &s = g.scenario;
        const environment::World &world = *s.world;
        ASSERT_TRUE(world.cage());
        const environment::Cage &cage = *world.cage();
        EXPECT_GE(2.0 * cage.radius, options.minCageDiameter);
        EXPECT_LE(2.0 * cage.radius, options.maxCageDiameter);
        EXPECT_GE(cage.depth, options.minCageDepth);
        EXPECT_LE(cage.depth, options.maxCageDepth);
        ASSERT_GE(s.vehicles.size(), 1u);
        ASSERT_LE(s.vehicles.size(), 3u);
        vehicleCounts.insert(s.vehicles.size());
        // Up to maxStaticObstacles, plus up to one per vehicle in the way of one of its legs.
        EXPECT_LE(world.obstacles().size(), static_cast<std::size_t>(options.maxStaticObstacles) + s.vehicles.size());
        EXPECT_LE(world.movingObstacles().size(), static_cast<std::size_t>(options.maxMovingObstacles));
        for (const auto &o : world.obstacles())
        {
            shapes.insert(o.index());
            const auto box = environment::boundingBox(o);
            const Vec3 c = 0.5 * (box.min + box.max);
            const double halfWidth = 0.5 * (box.max - box.min).head<2>().maxCoeff();
            if (std::abs(wallGap(cage, c)) < halfWidth)
                ++obstaclesThroughTheNet;
        }
        for (const auto &m : world.movingObstacles())
        {
            motionModels.insert(m.motion.model().index());
            EXPECT_LE(m.motion.maxSpeed(), options.maxObstacleSpeed + 1e-9) << m.motion.name();
        }
        for (const Vec3 &poi : world.pointsOfInterest())
            if (wallGap(cage, poi) <= 1.0 + 1e-9 || std::abs(poi.z() - cage.depth) < 1e-9)
                ++poisNearTheNet;
        for (std::size_t i = 0; i < s.vehicles.size(); ++i)
        {
            const VehicleSpec &v = s.vehicles[i];
            ASSERT_GE(v.goals.size(), 1u);
            ASSERT_LE(v.goals.size(), 4u);
            goalCounts.insert(v.goals.size());
            Vec3 from = v.start;
            for (const Vec3 &goal : v.goals)
            {
                blockedLegs += world.segmentIsFree(from, goal, v.radius) ? 0 : 1;
                from = goal;
            }
            // Start and goals free with the margin; the start clear of moving obstacles.
            EXPECT_GE(world.clearance(v.start, v.radius).clearance, options.freeMargin - 1e-9);
            EXPECT_GE(world.clearance(v.start, v.radius, 0.0, environment::kScopeMoving).clearance,
                      options.movingStartMargin - 1e-9);
            for (const Vec3 &goal : v.goals)
                EXPECT_GE(world.clearance(goal, v.radius).clearance, options.freeMargin - 1e-9);
            for (std::size_t j = 0; j < i; ++j)
            {
                const VehicleSpec &u = s.vehicles[j];
                EXPECT_GE((v.start - u.start).norm() - v.radius - u.radius, options.vehicleSeparation - 1e-9);
                for (const Vec3 &a : v.goals)
                    for (const Vec3 &b : u.goals)
                        EXPECT_GE((a - b).norm() - v.radius - u.radius, options.goalSeparation - 1e-9);
            }
        }
        // No moving obstacle parks for good before the time limit: waypoint motions run past it.
        for (const auto &m : world.movingObstacles())
        {
            if (const auto *w = std::get_if<WaypointMotion>(&m.motion.model()))
            {
                EXPECT_GT(w->times.back(), s.limits.timeS);
            }
        }
    }
    EXPECT_EQ(motionModels.size(), 3u);
    EXPECT_EQ(shapes.size(), 2u);
    EXPECT_EQ(vehicleCounts, (std::set<std::size_t>{1, 2, 3}));
    EXPECT_EQ(goalCounts, (std::set<std::size_t>{1, 2, 3, 4}));
    EXPECT_GT(obstaclesThroughTheNet, 10);
    EXPECT_GT(blockedLegs, 25); // the straight line is often not free: the planners have to work
    EXPECT_GT(poisNearTheNet, 50);
}

TEST(ScenarioGenerator, GoalsAreReachableEvenInACrowdedCage)
{
    // A small cage crowded with structures, where pockets between frames, pipes and the net
    // form: an independent planner (RRTConnect, no extra clearance) finds a path from every
    // start to every goal, so the generator's flood fill kept goals out of the pockets.
    GeneratorOptions options;
    options.maxCageDiameter = 22.0;
    options.maxCageDepth = 16.0;
    options.maxStaticObstacles = 40;
    for (std::uint64_t seed = 1; seed <= 6; ++seed)
    {
        SCOPED_TRACE(seed);
        const GeneratedScenario g = generateScenario(seed, options);
        const auto planner = planners::globalPlanners().create("RRTConnect", g.scenario.world);
        ASSERT_TRUE(planner);
        for (const VehicleSpec &v : g.scenario.vehicles)
            for (const Vec3 &goal : v.goals)
            {
                global::PlanRequest request;
                request.start = v.start;
                request.goal = goal;
                request.vehicleRadius = v.radius;
                request.clearance = 0.0;
                request.timeLimitS = 10.0;
                request.seed = seed;
                const global::PlanResult r = planner->plan(request);
                EXPECT_TRUE(r.usable()) << v.name << " to " << goal.transpose() << ": " << r.message;
            }
    }
    GeneratorOptions bad;
    bad.maxVehicles = 0;
    EXPECT_THROW(generateScenario(1, bad), std::invalid_argument);
}

TEST(FailureReason, EveryReasonHasANameThatReadsBack)
{
    for (const FailureReason r :
         {FailureReason::None, FailureReason::TimeLimit, FailureReason::LegTimeLimit, FailureReason::Stuck,
          FailureReason::GlobalPlanningFailed, FailureReason::Collision, FailureReason::MotionCheck,
          FailureReason::InvalidInput, FailureReason::Crash, FailureReason::RunTimeout, FailureReason::Unexplained})
        EXPECT_EQ(failureReasonFromString(toString(r)), r) << toString(r);
    EXPECT_FALSE(failureReasonFromString("nonsense"));
}

} // namespace auvplan::mission
