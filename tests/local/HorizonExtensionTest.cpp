// Prediction Horizon Extension (Algorithm 4, thesis Figure 4).
#include "local/HorizonExtension.h"

#include <gtest/gtest.h>

namespace auvplan::local
{
TEST(HorizonExtension, EndInsideAnObstacleMovesToTheFirstFreeState)
{
    // Figure 4: states every metre; an obstacle of radius 1.5 at x = 10 (vehicle 0.5)
    // covers states 8..12; x_N = state 10 moves to state 13 (eq. 16).
    Path path;
    for (int i = 0; i <= 20; ++i)
        path.push_back(Vec3(i, 0, 0));
    const auto collides = [&](int i) { return (path[static_cast<std::size_t>(i)] - Vec3(10, 0, 0)).norm() <= 2.0; };
    EXPECT_EQ(extendHorizon(path, 10, collides, 30), 13);
    EXPECT_FALSE(collides(13));
    // A free x_N stays.
    EXPECT_EQ(extendHorizon(path, 5, collides, 30), 5);
    // Never past the end of the path or the limit.
    EXPECT_EQ(extendHorizon(
                  path, 10, [](int) { return true; }, 30),
              20);
    EXPECT_EQ(extendHorizon(path, 10, collides, 11), 11);
    // A horizon longer than the path is the path's end.
    EXPECT_EQ(extendHorizon(path, 40, collides, 60), 20);
}
} // namespace auvplan::local
