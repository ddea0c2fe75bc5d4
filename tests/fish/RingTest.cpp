// The expected number of fish within a distance of a point, from fish spread round the cage's
// axis (fish::RingDensity): against counting, with a limited view, and its refusals.
#include "fish/Ring.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace auvplan::fish
{
namespace
{
const Vec3 kAxis{3.0, -2.0, 0.0};

/// @p count fish evenly round the circle of radius @p r round kAxis at depth @p z.
std::vector<Vec3> circle(int count, double r, double z, double phase = 0.0)
{
    std::vector<Vec3> fish;
    for (int i = 0; i < count; ++i)
    {
        const double a = phase + 2.0 * M_PI * i / count;
        fish.emplace_back(kAxis.x() + r * std::cos(a), kAxis.y() + r * std::sin(a), z);
    }
    return fish;
}

int countWithin(const std::vector<Vec3> &fish, const Vec3 &p, double distance)
{
    int n = 0;
    for (const Vec3 &f : fish)
        n += (f - p).norm() <= distance;
    return n;
}

TEST(RingDensity, FishEvenlyRoundTheAxisAreCountedAsTheyAre)
{
    // Two rings, one inside the other and deeper: anywhere in the cage, the estimate is the
    // count of the fish within the reach, 0 far from both. The error is the bilinear grid's,
    // largest where the sphere just touches a circle (the share rises as a square root there):
    // within 8 % on the planner's 0.25 m grid, 2 % on a 0.05 m one.
    std::vector<Vec3> fish = circle(3600, 6.0, 5.0);
    const std::vector<Vec3> inner = circle(1800, 3.5, 7.0, 0.3);
    fish.insert(fish.end(), inner.begin(), inner.end());
    const RingDensity ring(fish, kAxis, 10.0, 12.0, 2.0, std::nullopt, 0.25);
    const RingDensity fine(fish, kAxis, 10.0, 12.0, 2.0, std::nullopt, 0.05);
    EXPECT_DOUBLE_EQ(ring.fish(), 5400.0);
    for (const Vec3 &offset : {Vec3(6.0, 0.0, 5.0), Vec3(0.0, -5.2, 6.1), Vec3(-2.9, 2.9, 4.0), Vec3(3.5, 0.1, 7.4),
                               Vec3(0.0, 4.6, 6.0), Vec3(1.0, 1.0, 1.0), Vec3(0.0, 0.0, 6.0)})
    {
        const Vec3 p = kAxis + offset;
        const double counted = countWithin(fish, p, 2.0);
        EXPECT_NEAR(ring.within(p), counted, 0.08 * counted + 3.0) << offset.transpose();
        EXPECT_NEAR(fine.within(p), counted, 0.02 * counted + 3.0) << offset.transpose();
    }
    EXPECT_DOUBLE_EQ(ring.within(kAxis + Vec3(0.5, 0.0, 1.0)), 0.0); // near the axis, shallow
    // On the axis itself, a ring within reach counts (all of it or none).
    const std::vector<Vec3> small = circle(360, 1.5, 5.0);
    EXPECT_NEAR(RingDensity(small, kAxis, 10.0, 12.0, 2.0).within(kAxis + Vec3(0.0, 0.0, 5.0)), 360.0, 1e-9);
    EXPECT_DOUBLE_EQ(ring.within(kAxis + Vec3(11.0, 0.0, 5.0)), 0.0); // outside the cage
    EXPECT_DOUBLE_EQ(ring.within(kAxis + Vec3(6.0, 0.0, -1.0)), 0.0); // above the surface
}

TEST(RingDensity, WhatASensorCannotSeeOfTheRingIsMadeUpForByWhatItSees)
{
    // A vehicle that sees 5 m sees a few of the fish of the 6 m ring; weighted by the share of
    // each circle it can see, they stand for the whole ring.
    const std::vector<Vec3> fish = circle(7200, 6.0, 5.0);
    const Viewpoint from{kAxis + Vec3(5.0, 0.0, 4.0), 5.0};
    std::vector<Vec3> seen;
    for (const Vec3 &f : fish)
        if ((f - from.position).norm() <= from.range)
            seen.push_back(f);
    ASSERT_LT(seen.size(), fish.size() / 2);
    const RingDensity all(fish, kAxis, 10.0, 12.0, 2.0);
    const RingDensity partly(seen, kAxis, 10.0, 12.0, 2.0, from);
    EXPECT_NEAR(partly.fish(), 7200.0, 0.02 * 7200.0);
    const Vec3 across = kAxis + Vec3(-6.0, 0.5, 5.2); // the far side, which it cannot see
    EXPECT_GT(all.within(across), 100.0);
    EXPECT_NEAR(partly.within(across), all.within(across), 0.03 * all.within(across));
    // Without the weights, what it sees would be spread thin.
    const RingDensity unweighted(seen, kAxis, 10.0, 12.0, 2.0);
    EXPECT_LT(unweighted.within(across), 0.5 * all.within(across));
}

TEST(RingDensity, TheShareOfACircleWithinADistanceIsExact)
{
    EXPECT_DOUBLE_EQ(RingDensity::shareWithin(5.0, 3.0, 5.0, 3.0, 20.0), 1.0); // the sphere holds it all
    EXPECT_DOUBLE_EQ(RingDensity::shareWithin(5.0, 3.0, 5.0, 9.0, 2.0), 0.0);  // 6 m below: none of it
    // On the circle, a sphere of radius r reaches 2 asin(1/2) = 60 degrees each way: a third.
    EXPECT_NEAR(RingDensity::shareWithin(5.0, 3.0, 5.0, 3.0, 5.0), 1.0 / 3.0, 1e-12);
    EXPECT_DOUBLE_EQ(RingDensity::shareWithin(0.0, 3.0, 4.0, 3.0, 5.0), 1.0); // on the axis: all or nothing
    EXPECT_DOUBLE_EQ(RingDensity::shareWithin(0.0, 3.0, 4.0, 3.0, 3.0), 0.0);
}

TEST(RingDensity, RefusesSizesThatMakeNoGrid)
{
    const std::vector<Vec3> fish = circle(10, 5.0, 3.0);
    EXPECT_THROW(RingDensity(fish, kAxis, 0.0, 10.0, 2.0), std::invalid_argument);
    EXPECT_THROW(RingDensity(fish, kAxis, 10.0, 10.0, -1.0), std::invalid_argument);
    EXPECT_THROW(RingDensity(fish, kAxis, 10.0, 10.0, 2.0, Viewpoint{kAxis, 0.0}), std::invalid_argument);
    EXPECT_THROW(RingDensity(fish, Vec3(NAN, 0.0, 0.0), 10.0, 10.0, 2.0), std::invalid_argument);
    // A grid too fine to hold is refused, and cellFor keeps any cage within it.
    EXPECT_THROW(RingDensity(fish, kAxis, 1e5, 1e3, 2.0), std::invalid_argument);
    EXPECT_NO_THROW(RingDensity(fish, kAxis, 1e5, 1e3, 2.0, std::nullopt, RingDensity::cellFor(1e5, 1e3)));
    EXPECT_DOUBLE_EQ(RingDensity::cellFor(25.0, 40.0), 0.25);
}

} // namespace
} // namespace auvplan::fish
