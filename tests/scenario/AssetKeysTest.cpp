// world.meshes and world.octomap: what loads, what is refused (file:line: key), and the
// replay copy's paths.
#include "assets/FarmMeshes.h"
#include "assets/MeshImport.h"
#include "assets/OctoMapImport.h"
#include "scenario/ScenarioLoader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace auvplan::mission
{
namespace
{
using ::testing::HasSubstr;
namespace fs = std::filesystem;

const std::string kSite = std::string(AUVPLAN_SOURCE_DIR) + "/scenarios/case9_farm_site.yaml";

class AssetKeys : public ::testing::Test
{
protected:
    void SetUp() override
    {
        dir_ = fs::temp_directory_path() /
               ("auvplan-asset-keys-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::create_directories(dir_ / "assets");
        std::string error;
        ASSERT_TRUE(assets::writeBinaryStl(assets::boxMesh(environment::Vec3(4, -1, 1), environment::Vec3(6, 1, 3)),
                                           path("assets/block.stl"), error))
            << error;
        environment::TriangleMesh open = assets::boxMesh(environment::Vec3(4, -1, 1), environment::Vec3(6, 1, 3));
        open.triangles.pop_back();
        ASSERT_TRUE(assets::writeBinaryStl(open, path("assets/open.stl"), error)) << error;
        std::ofstream(path("assets/empty.stl")).flush();
        ASSERT_TRUE(assets::writeOctoMap(
            path("assets/floor.bt"), {environment::Vec3(-2, -4, 5), environment::Vec3(12, 4, 6)}, 0.5,
            [](const environment::Vec3 &) { return true; }, error))
            << error;
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string path(const std::string &name) const { return (dir_ / name).string(); }

    /// A scenario in the temporary folder with @p world lines (already indented) in world.
    std::string scenario(const std::string &world, const std::string &goal = "[10, 0, 2]")
    {
        const std::string text = "format: auvplan-scenario/1\nname: assets\nworld:\n  bounds: {min: [-2, -4, 0], max: "
                                 "[12, 4, 6]}\n" +
                                 world + "vehicles:\n  - name: auv1\n    start: [0, 0, 2]\n    goals: [" + goal + "]\n";
        std::ofstream(path("s.yaml")) << text;
        return path("s.yaml");
    }

    /// Loads @p file and expects one error with @p key, on the line holding @p needle.
    void expectError(const std::string &file, const std::string &key, const std::string &message,
                     const std::string &needle)
    {
        const LoadResult r = loadScenarioFile(file);
        ASSERT_FALSE(r.ok());
        ASSERT_EQ(r.errors.size(), 1u) << r.errorText();
        EXPECT_EQ(r.errors[0].key, key) << r.errorText();
        EXPECT_THAT(r.errors[0].message, HasSubstr(message)) << r.errorText();
        std::ifstream in(file);
        int line = 0, at = 0;
        for (std::string l; std::getline(in, l);)
            if (++line && l.find(needle) != std::string::npos && at == 0)
                at = line;
        EXPECT_EQ(r.errors[0].line, at) << r.errorText();
    }
    fs::path dir_;
};

TEST_F(AssetKeys, TheFarmSiteLoadsItsMeshesAndMapAndTheReplayCopyResolvesAnywhere)
{
    const LoadResult r = loadScenarioFile(kSite);
    ASSERT_TRUE(r.ok()) << r.errorText();
    const auto &world = *r.scenario->world;
    ASSERT_EQ(world.meshes().size(), 2u);
    EXPECT_GT(world.meshes()[1].shape->triangleCount(), 1000u);
    ASSERT_TRUE(world.description().octomap.has_value());
    EXPECT_GT(world.description().octomap->occupiedCells, 1000u);
    EXPECT_FALSE(world.mapBoxes().empty());
    // The barge is placed: its centre moved to (18, -14) and turned 30 degrees.
    const auto &barge = world.meshes()[0].shape->bounds();
    EXPECT_NEAR(0.5 * (barge.min.x() + barge.max.x()), 18.0, 1.0);
    EXPECT_LT(world.meshes()[0].shape->signedDistance(environment::Vec3(18, -14, 1)), 0.0);
    // The copy written next to a run names the assets by absolute paths: it loads from elsewhere.
    EXPECT_THAT(r.scenario->sourceText, HasSubstr("\"" + fs::path(AUVPLAN_SOURCE_DIR).string() + "/scenarios/assets/"));
    std::ofstream(path("copy.yaml")) << r.scenario->sourceText;
    const LoadResult again = loadScenarioFile(path("copy.yaml"));
    ASSERT_TRUE(again.ok()) << again.errorText();
    EXPECT_EQ(again.scenario->world->mapBoxes().size(), world.mapBoxes().size());
}

TEST_F(AssetKeys, RelativePathsAreRelativeToTheScenarioFile)
{
    const LoadResult r = loadScenarioFile(scenario("  meshes:\n    - file: assets/block.stl\n"));
    ASSERT_TRUE(r.ok()) << r.errorText();
    EXPECT_EQ(r.scenario->world->clearance(environment::Vec3(3, 0, 2), 0.5).kind, environment::ContactKind::Mesh);
    EXPECT_NEAR(r.scenario->world->clearance(environment::Vec3(3, 0, 2), 0.5).clearance, 0.5, 1e-9);
}

TEST_F(AssetKeys, TheReplayCopyRewritesEachPathWhereItStands)
{
    // Twice on one line (plain and quoted), and once through an alias.
    const std::string file = scenario("  meshes: [{file: assets/block.stl}, {file: \"assets/block.stl\", scale: 1}]\n"
                                      "  octomap: {file: &map assets/floor.bt, occupied_threshold: 0.5}\n");
    const LoadResult r = loadScenarioFile(file);
    ASSERT_TRUE(r.ok()) << r.errorText();
    const std::string absolute = (dir_ / "assets").string();
    EXPECT_THAT(r.scenario->sourceText, HasSubstr("[{file: \"" + absolute + "/block.stl\"}, {file: \"" + absolute +
                                                  "/block.stl\", scale: 1}]"));
    EXPECT_THAT(r.scenario->sourceText, HasSubstr("{file: &map \"" + absolute + "/floor.bt\","));
    fs::create_directories(dir_ / "elsewhere");
    std::ofstream(path("elsewhere/copy.yaml")) << r.scenario->sourceText;
    const LoadResult again = loadScenarioFile(path("elsewhere/copy.yaml"));
    ASSERT_TRUE(again.ok()) << again.errorText() << "\n" << r.scenario->sourceText;
    EXPECT_EQ(again.scenario->world->meshes().size(), 2u);
    EXPECT_TRUE(again.scenario->world->description().octomap.has_value());
}

TEST_F(AssetKeys, MeshFileProblemsAreNamedWithTheirLineAndKey)
{
    expectError(scenario("  meshes:\n    - file: assets/nowhere.stl\n"), "world.meshes[0].file", "cannot read",
                "nowhere.stl");
    expectError(scenario("  meshes:\n    - file: assets/empty.stl\n"), "world.meshes[0].file", "is empty", "empty.stl");
    expectError(scenario("  meshes:\n    - {file: assets/block.stl}\n    - file: assets/open.stl\n"),
                "world.meshes[1].file", "is not closed", "open.stl");
    expectError(scenario("  meshes:\n    - file: assets/open.stl\n"), "world.meshes[0].file", "closed manifold",
                "open.stl");
    expectError(scenario("  meshes:\n    - {file: assets/block.stl, scale: -2}\n"), "world.meshes[0].scale",
                "must be > 0", "scale");
    expectError(scenario("  meshes:\n    - {file: assets/block.stl, colour: red}\n"), "world.meshes[0].colour",
                "is not a known key", "colour");
    expectError(scenario("  meshes:\n    - {position: [1, 2, 3]}\n"), "world.meshes[0].file", "is required",
                "position");
    expectError(scenario("  meshes:\n    - {file: assets/block.stl, rotation_deg: [0, 0]}\n"),
                "world.meshes[0].rotation_deg", "", "rotation_deg");
}

TEST_F(AssetKeys, PlacementsInsideAMeshOrAMapCellAreRefused)
{
    expectError(scenario("  meshes:\n    - file: assets/block.stl\n", "[5, 0, 2]"), "vehicles[0].goals[0]",
                "world.meshes[0]", "goals");
    expectError(scenario("  octomap: {file: assets/floor.bt}\n", "[10, 0, 4.8]"), "vehicles[0].goals[0]",
                "occupied cell of world.octomap", "goals");
}

TEST_F(AssetKeys, OctoMapKeysAreChecked)
{
    const LoadResult ok = loadScenarioFile(scenario("  octomap: {file: assets/floor.bt, occupied_threshold: 0.7}\n"));
    ASSERT_TRUE(ok.ok()) << ok.errorText();
    EXPECT_EQ(ok.scenario->world->description().octomap->occupiedCells > 0, true);
    EXPECT_EQ(ok.scenario->world->clearance(environment::Vec3(10, 0, 4), 0.5).kind, environment::ContactKind::MapCell);
    expectError(scenario("  octomap: {file: assets/floor.bt, occupied_threshold: 1.5}\n"),
                "world.octomap.occupied_threshold", "below 1", "occupied_threshold");
    expectError(scenario("  octomap: {file: assets/none.bt}\n"), "world.octomap.file", "cannot read", "none.bt");
    expectError(scenario("  octomap: {file: assets/block.stl}\n"), "world.octomap.file", "not an OctoMap", "block.stl");
    expectError(scenario("  octomap: {occupied_threshold: 0.5}\n"), "world.octomap.file", "is required", "octomap");
}
} // namespace
} // namespace auvplan::mission
