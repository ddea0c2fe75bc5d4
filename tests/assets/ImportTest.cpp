// Reading meshes (assimp) and OctoMaps (liboctomap): what comes in, and the errors.
#include "assets/FarmMeshes.h"
#include "assets/MeshImport.h"
#include "assets/OctoMapImport.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace auvplan::assets
{
namespace
{
using environment::Box;
using environment::MeshShape;
using environment::Vec3;

class ImportTest : public ::testing::Test
{
protected:
    void SetUp() override
    {
        dir_ = std::filesystem::temp_directory_path() /
               ("auvplan-import-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string path(const std::string &name) const { return (dir_ / name).string(); }
    std::string write(const std::string &name, const std::string &text) const
    {
        std::ofstream(path(name)) << text;
        return path(name);
    }
    std::filesystem::path dir_;
};

TEST_F(ImportTest, BinaryStlRoundTripsAndWeldsIntoASolid)
{
    const auto made = collarRing(12.0, 0.25, 0.0, 48, 8);
    std::string error;
    ASSERT_TRUE(writeBinaryStl(made, path("collar.stl"), error)) << error;
    MeshImport read = importMesh(path("collar.stl"));
    ASSERT_TRUE(read.ok()) << read.error;
    EXPECT_EQ(read.mesh->triangles.size(), made.triangles.size());
    EXPECT_EQ(read.mesh->vertices.size(), made.vertices.size()); // welded back to shared vertices
    const auto shape = MeshShape::create(*read.mesh);
    EXPECT_NEAR(shape->volume(), MeshShape::create(made)->volume(), 1e-3);
}

TEST_F(ImportTest, ObjAndPlyTextFilesAreRead)
{
    const std::string obj = write("cube.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                                              "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
    MeshImport cube = importMesh(obj);
    ASSERT_TRUE(cube.ok()) << cube.error;
    EXPECT_EQ(cube.mesh->triangles.size(), 12u);
    EXPECT_NEAR(MeshShape::create(*cube.mesh)->volume(), 1.0, 1e-9);

    const std::string ply = write("tetra.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty "
                                               "float y\nproperty float z\nelement face 4\nproperty list uchar int "
                                               "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                               "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
    MeshImport tetra = importMesh(ply);
    ASSERT_TRUE(tetra.ok()) << tetra.error;
    EXPECT_EQ(tetra.mesh->triangles.size(), 4u);
    EXPECT_NEAR(MeshShape::create(*tetra.mesh)->volume(), 1.0 / 6.0, 1e-9);
}

TEST_F(ImportTest, MissingEmptyAndUnreadableFilesNameTheProblem)
{
    const MeshImport missing = importMesh(path("nowhere.stl"));
    EXPECT_FALSE(missing.ok());
    EXPECT_NE(missing.error.find("cannot read"), std::string::npos) << missing.error;
    EXPECT_NE(missing.error.find("nowhere.stl"), std::string::npos) << missing.error;
    const MeshImport empty = importMesh(write("empty.stl", ""));
    EXPECT_FALSE(empty.ok());
    EXPECT_NE(empty.error.find("is empty"), std::string::npos) << empty.error;
    const MeshImport garbage = importMesh(write("garbage.obj", "this is not\x01\x02 a mesh at all {]"));
    EXPECT_FALSE(garbage.ok());
    EXPECT_FALSE(garbage.error.empty());
    const MeshImport folder = importMesh(dir_.string());
    EXPECT_FALSE(folder.ok());
}

TEST_F(ImportTest, OctoMapCellsComeBackAsTheirExactUnion)
{
    // Two blocks of 0.5 m cells: a slab and a post; the merged boxes hold exactly their volume.
    const double res = 0.5;
    const auto occupied = [](const Vec3 &c)
    { return (c.z() > 9.0) || (std::abs(c.x() - 2.0) < 0.5 && std::abs(c.y()) < 0.5 && c.z() > 6.0); };
    std::string error;
    ASSERT_TRUE(writeOctoMap(path("site.bt"), {Vec3(-5, -5, 5), Vec3(5, 5, 10)}, res, occupied, error)) << error;
    const OctoMapImport map = importOctoMap(path("site.bt"), 0.5);
    ASSERT_TRUE(map.ok) << map.error;
    EXPECT_DOUBLE_EQ(map.resolution, res);
    const std::size_t cells = 20 * 20 * 2 + 2 * 2 * 6; // slab z in (9, 10], post 2 x 2 x 6 above it
    EXPECT_EQ(map.cellsAtResolution, cells);
    double volume = 0.0;
    for (const Box &b : map.boxes)
        volume += (b.max - b.min).prod();
    EXPECT_NEAR(volume, static_cast<double>(cells) * res * res * res, 1e-9);
    EXPECT_LT(map.boxes.size(), 10u); // merged, not one per cell
    // Every box is inside the region and over occupied cell centres.
    for (const Box &b : map.boxes)
        EXPECT_TRUE(occupied(0.5 * (b.min + b.max)) || b.max.z() > 9.0);
}

TEST_F(ImportTest, OctoMapErrors)
{
    EXPECT_NE(importOctoMap(path("none.bt"), 0.5).error.find("cannot read"), std::string::npos);
    const OctoMapImport text = importOctoMap(write("map.bt", "hello\n"), 0.5);
    EXPECT_FALSE(text.ok);
    EXPECT_NE(text.error.find("not an OctoMap binary file"), std::string::npos) << text.error;
    const OctoMapImport truncated =
        importOctoMap(write("cut.bt", "# Octomap OcTree binary file\nid OcTree\nsize 10\nres 0.1\ndata\n"), 0.5);
    EXPECT_FALSE(truncated.ok && !truncated.boxes.empty());
}
} // namespace
} // namespace auvplan::assets
