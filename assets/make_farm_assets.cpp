// auvplan-make-assets: writes the project's own farm geometry (scripts/make-farm-assets.sh).
//
//   auvplan-make-assets DIR   writes DIR/collar_ring.stl, DIR/feed_barge.stl, DIR/site_map.bt
#include "assets/FarmMeshes.h"
#include "assets/MeshImport.h"
#include "assets/OctoMapImport.h"

#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char **argv)
{
    if (argc != 2)
    {
        std::fprintf(stderr, "usage: auvplan-make-assets DIR\n");
        return 2;
    }
    using namespace auvplan;
    const std::string dir = argv[1];
    std::string error;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    // Illustrative geometry, not one farm's (docs/meshes-and-maps.md): a 24 m diameter collar
    // (FAO Technical Paper 593's HDPE cages are 19 m; aquaculture.md's SOLAQUA cage 50 m), its
    // pipe 0.5 m thick, floating half out of the water.
    if (!assets::writeBinaryStl(assets::collarRing(12.0, 0.25, 0.0, 96, 16), dir + "/collar_ring.stl", error) ||
        !assets::writeBinaryStl(assets::feedBarge(), dir + "/feed_barge.stl", error))
    {
        std::fprintf(stderr, "auvplan-make-assets: %s\n", error.c_str());
        return 1;
    }
    // The site's seabed at 0.5 m cells over 70 x 70 m from 24 m depth to 34 m.
    const environment::Aabb region{environment::Vec3(-35, -35, 24), environment::Vec3(35, 35, 34)};
    if (!assets::writeOctoMap(
            dir + "/site_map.bt", region, 0.5, [](const environment::Vec3 &p) { return assets::siteOccupied(p); },
            error))
    {
        std::fprintf(stderr, "auvplan-make-assets: %s\n", error.c_str());
        return 1;
    }
    std::printf("auvplan-make-assets: wrote %s/collar_ring.stl, feed_barge.stl, site_map.bt\n", dir.c_str());
    return 0;
}
