// planner.inspection: coverage in a mission (issue 17): the sweep is flown before the goals, the
// cameras record the patches against the true net, gaps carry their reason, sectors split the
// net between vehicles, the run fails below the coverage target.
#include "scenario/ScenarioLoader.h"
#include "sim/Mission.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace auvplan::mission
{
namespace
{
/// A 6 m cage, 5 m deep, its wall covered from 1 to 4 m; @p extra goes into world, @p vehicles
/// replaces the one vehicle, @p coverage into planner.coverage.
std::string cage(const std::string &extra = "", const std::string &coverage = "", const std::string &vehicles = "")
{
    return std::string(R"(format: auvplan-scenario/1
name: coverage_mission
vehicle: {radius: 0.3, speed: 0.5}
planner:
  horizon: 10
  step: 0.5
  global: {algorithm: RRTstar, time_limit_s: 0.5, seed: 3}
  inspection: coverage
  coverage: {standoff: 1.5, speed: 0.25, camera_fov_deg: [60, 45], max_incidence_deg: 30, depth: [1, 4])") +
           coverage + R"(}
world:
  bounds: {min: [-8, -8, 0], max: [8, 8, 6]}
  cage: {center: [0, 0], radius: 6, depth: 5, net_clearance: 0.3}
)" + extra +
           "vehicles:\n" + (vehicles.empty() ? "  - {name: auv1, start: [0, 0, 2], goals: [[0, 0, 1]]}\n" : vehicles) +
           "limits: {time_s: 1500, goal_tolerance: 0.5}\n";
}

MissionResult fly(const std::string &text)
{
    const LoadResult loaded = loadScenarioText(text, "coverage.yaml");
    EXPECT_TRUE(loaded.ok()) << loaded.errorText();
    if (!loaded.ok())
        return {};
    MissionOptions options;
    options.deterministic = true;
    return runMission(*loaded.scenario, options);
}

int gaps(const coverage::CoverageMap &map, coverage::Gap gap)
{
    int n = 0;
    for (int k = 0; k < map.grid().size(); ++k)
        n += map.gap(k) == gap;
    return n;
}
} // namespace

TEST(CoverageMission, OneVehicleCoversTheWallThenFliesItsGoal)
{
    const MissionResult r = fly(cage());
    ASSERT_TRUE(r.coverage.has_value());
    ASSERT_TRUE(r.coverage->map);
    const coverage::CoverageMap &map = *r.coverage->map;
    EXPECT_TRUE(r.success) << r.failure;
    EXPECT_GE(map.fraction(), 0.95);
    EXPECT_FALSE(r.vehicles[0].collided);
    // The sweep's time: 83 m of passes at 0.25 m/s, and the goal after it.
    EXPECT_GT(r.coverage->timeS, 200.0);
    EXPECT_GT(r.vehicles[0].goals[0].time, r.coverage->timeS);
    // Following the net: the true distance to the net stays near the standoff.
    EXPECT_GT(r.coverage->standoffSamples, 100);
    EXPECT_LT(r.coverage->standoffErrorRms, 0.1);
    // Every counted view kept the band and the incidence.
    for (const coverage::PatchRecord &p : map.patches())
        if (p.seen())
        {
            EXPECT_LE(std::abs(p.bestStandoff - 1.5), 0.5 + 1e-9);
            EXPECT_LE(p.bestIncidence, 30.0 * M_PI / 180.0 + 1e-9);
        }
    const bool done = std::any_of(r.events.begin(), r.events.end(),
                                  [](const MissionEvent &e)
                                  { return e.type == EventType::Coverage && e.detail.rfind("sweep done", 0) == 0; });
    EXPECT_TRUE(done);
}

TEST(CoverageMission, TheBottomIsCoveredAfterTheWallWhenAsked)
{
    const MissionResult r = fly(cage("", ", bottom: true"));
    ASSERT_TRUE(r.coverage && r.coverage->map);
    const coverage::CoverageMap &map = *r.coverage->map;
    ASSERT_GT(map.grid().bottomSize(), 0);
    int bottomSeen = 0;
    for (int k = map.grid().wallSize(); k < map.grid().size(); ++k)
        bottomSeen += map.patches()[static_cast<std::size_t>(k)].seen();
    EXPECT_GE(static_cast<double>(bottomSeen) / map.grid().bottomSize(), 0.95);
    EXPECT_GE(map.fraction(), 0.95);
    EXPECT_TRUE(r.success) << r.failure;
    EXPECT_FALSE(r.vehicles[0].collided);
    EXPECT_LT(r.coverage->standoffErrorMax, 0.3); // over the bottom too, measured against the bottom
    // The bottom is seen looking down: most of it nearly straight on.
    std::vector<double> incidence;
    for (int k = map.grid().wallSize(); k < map.grid().size(); ++k)
        if (map.patches()[static_cast<std::size_t>(k)].seen())
            incidence.push_back(map.patches()[static_cast<std::size_t>(k)].bestIncidence);
    ASSERT_FALSE(incidence.empty());
    std::nth_element(incidence.begin(), incidence.begin() + incidence.size() / 2, incidence.end());
    EXPECT_LT(incidence[incidence.size() / 2], 15.0 * M_PI / 180.0);
}

TEST(CoverageMission, FishInTheLineOfSightHidePatches)
{
    // A school that does not flee (reaction distance 0) in the band being covered: some frames
    // that would have counted are blocked by fish, and the gaps they leave say so.
    const std::string school = "  fish: {count: 600, body_length: 0.5, speed_bl_s: 0.6, depth: [1, 4], "
                               "reaction_distance: 0, allow_contacts: true}\n";
    const MissionResult r = fly(cage(school));
    ASSERT_TRUE(r.coverage && r.coverage->map);
    int blocked = 0;
    for (const coverage::PatchRecord &p : r.coverage->map->patches())
        blocked += p.blockedByFish;
    EXPECT_GT(blocked, 0);
    EXPECT_FALSE(r.vehicles[0].collided);
    // Fish move on: most patches are still seen in another frame.
    EXPECT_GE(r.coverage->map->fraction(), 0.9);
}

TEST(CoverageMission, TwoVehiclesSplitTheNetBySectorAndFinishSooner)
{
    const MissionResult one = fly(cage());
    const MissionResult two = fly(cage("", "",
                                       "  - {name: auv1, start: [0, 1, 2], goals: [[0, 1, 1]]}\n"
                                       "  - {name: auv2, start: [0, -1, 2], goals: [[0, -1, 1]]}\n"));
    ASSERT_TRUE(one.coverage && two.coverage);
    EXPECT_TRUE(two.success) << two.failure;
    EXPECT_GE(two.coverage->map->fraction(), 0.95);
    EXPECT_LT(two.coverage->timeS, 0.65 * one.coverage->timeS);
    ASSERT_EQ(two.coverage->sweeps.size(), 2u);
    // auv1 sweeps azimuth 0-180 degrees (y >= 0), auv2 180-360 (y <= 0).
    for (std::size_t i = 0; i < 2; ++i)
        for (const Vec3 &p : two.coverage->sweeps[i])
            EXPECT_LE((i == 0 ? -1.0 : 1.0) * p.y(), 0.05) << i;
}

TEST(CoverageMission, APatchBehindAnObstacleIsAGapWithItsReasonAndTheTargetDecides)
{
    // A pillar 0.8 m off the wall at azimuth 90 degrees: the sweep cannot pass behind it, and the
    // net behind it is hidden. With the target at 95 % the run still succeeds if the rest is seen;
    // with the target at 100 % it fails with the typed reason.
    const std::string pillar = "  obstacles:\n    - box: {min: [-0.6, 4.6, 0], max: [0.6, 5.3, 5]}\n";
    const MissionResult r = fly(cage(pillar, ", target: 0.9"));
    ASSERT_TRUE(r.coverage && r.coverage->map);
    EXPECT_FALSE(r.vehicles[0].collided);
    const int hidden =
        gaps(*r.coverage->map, coverage::Gap::Obstacle) + gaps(*r.coverage->map, coverage::Gap::OutOfReach);
    EXPECT_GT(hidden, 0);
    EXPECT_GE(r.coverage->map->fraction(), 0.9);
    EXPECT_TRUE(r.success) << r.failure;
    const MissionResult all = fly(cage(pillar, ", target: 1.0"));
    EXPECT_FALSE(all.success);
    EXPECT_EQ(all.failureReason, FailureReason::CoverageTarget) << all.failure;
}

} // namespace auvplan::mission
