// Path Resolution (Algorithm 2, thesis Figure 2).
#include "local/PathResolution.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace auvplan::local
{
TEST(PathResolution, MoreStatesWhenTheOptimalPathBends)
{
    // Figure 2: the optimal path went around an obstacle and is longer than the straight
    // 3 m horizon; at |k| = 1 the next horizon gets a state more.
    const Path previous{Vec3(0, 0, 0), Vec3(1, 0.9, 0), Vec3(2, 0.9, 0), Vec3(3, 0, 0)};
    const double lf = pathLength(previous); // eq. (11)
    ASSERT_GT(lf, 3.5);
    EXPECT_EQ(resolutionIntervals(previous, 1.0), 4); // eq. (12), rounded up
    const Path p = pathResolution(Vec3(0, 0, 0), Vec3(3, 0, 0), previous, 1.0);
    ASSERT_EQ(p.size(), 5u);
    for (std::size_t i = 0; i + 1 < p.size(); ++i)
        EXPECT_NEAR((p[i + 1] - p[i]).norm(), 0.75, 1e-12); // eq. (13): k = (x_N - x_0) / n
}

TEST(PathResolution, StraightPreviousPathKeepsTheCount)
{
    const Path previous{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
    EXPECT_EQ(resolutionIntervals(previous, 1.0), 2);
    EXPECT_EQ(resolutionIntervals(Path{Vec3(0, 0, 0)}, 1.0), 1);
}

TEST(PathResolution, WarmStartStatesFollowThePreviousSolution)
{
    const Path route{Vec3(0, 0, 0), Vec3(2, 2, 0), Vec3(4, 0, 0)};
    const Path p = resolveAlong(route, 4);
    ASSERT_EQ(p.size(), 5u);
    EXPECT_TRUE(p[2].isApprox(Vec3(2, 2, 0)));
    EXPECT_NEAR((p[1] - p[0]).norm(), (p[2] - p[1]).norm(), 1e-12);
}

/// The chords of @p path climb or dive no steeper than atan(@p tangent).
double steepestChordTangent(const Path &path)
{
    double worst = 0.0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
    {
        const Vec3 d = path[i + 1] - path[i];
        worst = std::max(worst, std::abs(d.z()) / std::hypot(d.x(), d.y()));
    }
    return worst;
}

TEST(ClimbingArc, AGoalSteeplyBelowIsReachedRoundAnArcThatKeepsToTheSlope)
{
    // 1 m down over 1 m: 45 degrees, against a slope of 0.6 (31 degrees).
    const Vec3 from(0, 0, 5), to(1, 0, 6);
    const auto arc = climbingArc(from, to, 0.6, 0.5, Vec3(0, 1, 0));
    ASSERT_TRUE(arc);
    EXPECT_GE(arc->radius, 0.5 - 1e-12);
    EXPECT_GE(arc->horizontalLength(), 1.0 / 0.6 - 1e-9);
    // At the turn limit of 60 degrees a knot, the chords are steeper than the arc by at most 5 %.
    const int n = static_cast<int>(std::ceil(arc->sweep / (M_PI / 3.0)));
    const Path path = arc->points(n);
    EXPECT_EQ(path.front(), from);
    EXPECT_EQ(path.back(), to);
    EXPECT_LE(steepestChordTangent(path), 0.6 * 1.05);
    EXPECT_LE(maxTurnAngle(path), M_PI / 3.0 + 1e-9);
    // It bulges to the side it is given.
    EXPECT_GT(arc->point(0.5).y(), 0.1);
    EXPECT_LT(climbingArc(from, to, 0.6, 0.5, Vec3(0, -1, 0))->point(0.5).y(), -0.1);
}

TEST(ClimbingArc, AGoalStraightBelowIsAHelixAndAShallowOneNeedsNone)
{
    // 3 m straight down at a slope of 0.5 with a radius of at least 1 m: 6 m of horizontal way,
    // one full turn (6.28 m) round a centre 1 m to the side.
    const Vec3 from(2, 3, 1), to(2, 3, 4);
    const auto helix = climbingArc(from, to, 0.5, 1.0, Vec3(1, 0, 0));
    ASSERT_TRUE(helix);
    EXPECT_NEAR(helix->radius, 1.0, 1e-12);
    EXPECT_NEAR(helix->sweep, 2.0 * M_PI, 1e-9);
    const Path path = helix->points(12);
    for (const Vec3 &p : path)
        EXPECT_NEAR(std::hypot(p.x() - helix->center.x(), p.y() - helix->center.y()), 1.0, 1e-9);
    EXPECT_TRUE(path.back().isApprox(to));
    EXPECT_LE(steepestChordTangent(path), 0.5 * 1.05);
    // 9 m down needs 18 m: one turn of the natural radius, 18 / (2 pi).
    const auto deep = climbingArc(from, Vec3(2, 3, 10), 0.5, 1.0, Vec3(1, 0, 0));
    EXPECT_NEAR(deep->sweep, 2.0 * M_PI, 1e-9);
    EXPECT_NEAR(deep->radius, 18.0 / (2.0 * M_PI), 1e-9);
    // Within the slope already: no arc.
    EXPECT_FALSE(climbingArc(Vec3(0, 0, 5), Vec3(5, 0, 6), 0.6, 0.5, Vec3(0, 1, 0)));
    // Room for the natural arc: exactly the length the slope needs.
    const auto natural = climbingArc(Vec3(0, 0, 5), Vec3(3, 0, 6), 0.3, 0.5, Vec3(0, 1, 0));
    ASSERT_TRUE(natural);
    EXPECT_GT(natural->radius, 0.5);
    EXPECT_NEAR(natural->horizontalLength(), 1.0 / 0.3, 1e-6);
}

TEST(TurningPath, TurnsFromTheHeadingAtItsRadiusThenGoesStraightToThePoint)
{
    // Heading +x from the origin, a point to the left and behind: the left turn's circle
    // (centre (0, 4)) does not hold it, so the way turns left, leaves the circle on its
    // tangent and ends at the point.
    const Vec3 from(0, 0, 10), to(-6, 6, 14);
    const auto way = turningPath(from, Vec3(1, 0, 0), to, 4.0, Vec3(0, 1, 0));
    ASSERT_TRUE(way.has_value());
    EXPECT_NEAR((way->center - Vec3(0, 4, 10)).norm(), 0.0, 1e-12);
    const Path points = way->points(200);
    EXPECT_NEAR((points.back() - to).norm(), 0.0, 1e-12);
    // It sets off along the heading (its first chord is half its arc's angle off) and never turns
    // tighter than the radius.
    EXPECT_NEAR((points[1] - points[0]).head<2>().normalized().dot(Eigen::Vector2d(1, 0)), 1.0, 1e-4);
    for (std::size_t i = 1; i + 1 < points.size(); ++i)
    {
        const Vec3 a = points[i] - points[i - 1], b = points[i + 1] - points[i];
        const double turn = std::acos(std::clamp(a.head<2>().normalized().dot(b.head<2>().normalized()), -1.0, 1.0));
        EXPECT_LE(turn, a.head<2>().norm() / 4.0 + 1e-6) << "at " << i;
    }
    // The straight part is the tangent: the last direction is at right angles to the radius
    // where it leaves the circle, and the length is the arc and the tangent's.
    const double tangent = std::sqrt((to - way->center).head<2>().squaredNorm() - 16.0);
    EXPECT_NEAR(way->straight, tangent, 1e-9);
    EXPECT_NEAR(way->horizontalLength(), 4.0 * way->sweep + tangent, 1e-9);
    // z linear along the length: half way along, half way down.
    EXPECT_NEAR(way->pointAt(0.5 * way->horizontalLength()).z(), 12.0, 1e-9);
}

TEST(TurningPath, APointInsideTheTurningCircleIsReachedTheOtherWayRound)
{
    const Vec3 from(0, 0, 0), to(1, 2, 0); // inside the left circle (centre (0, 4), radius 4)
    EXPECT_FALSE(turningPath(from, Vec3(1, 0, 0), to, 4.0, Vec3(0, 1, 0)).has_value());
    const auto right = turningPath(from, Vec3(1, 0, 0), to, 4.0, Vec3(0, -1, 0));
    ASSERT_TRUE(right.has_value());
    EXPECT_GT(right->sweep, M_PI); // round to the right, most of a circle
    EXPECT_NEAR((right->points(100).back() - to).norm(), 0.0, 1e-12);
    // A point dead ahead: no turn at all.
    const auto ahead = turningPath(from, Vec3(1, 0, 0), Vec3(10, 0, 0), 4.0, Vec3(0, 1, 0));
    ASSERT_TRUE(ahead.has_value());
    EXPECT_NEAR(ahead->sweep, 0.0, 1e-9);
    EXPECT_NEAR(ahead->horizontalLength(), 10.0, 1e-9);
}

TEST(TurningPath, APointCloseBesideIsReachedByGoingOnFirstAndComingInStraight)
{
    // Heading +x, the point 2 m on and 5 m to the left: inside the left circle (centre (0, 6.7)).
    const Vec3 from(0, 0, 5), to(2, 5, 5);
    const double r = 6.7, f = 6.0;
    const auto way = turningPath(from, Vec3(1, 0, 0), to, r, Vec3(0, 1, 0), f);
    ASSERT_TRUE(way.has_value());
    EXPECT_GT(way->lead, 0.0);
    // The lead puts the point sqrt(r^2 + f^2) from the circle's centre: the straight part is f.
    EXPECT_NEAR((to - way->center).head<2>().norm(), std::hypot(r, f), 1e-9);
    EXPECT_NEAR(way->straight, f, 1e-9);
    const Path points = way->points(400);
    EXPECT_NEAR((points.back() - to).norm(), 0.0, 1e-12);
    EXPECT_NEAR(points[1].y(), 0.0, 1e-12); // straight on along the heading first
    for (std::size_t i = 1; i + 1 < points.size(); ++i)
    {
        const Vec3 a = points[i] - points[i - 1], b = points[i + 1] - points[i];
        const double turn = std::acos(std::clamp(a.head<2>().normalized().dot(b.head<2>().normalized()), -1.0, 1.0));
        EXPECT_LE(turn, a.head<2>().norm() / r + 1e-6) << "at " << i;
    }
    // Without a final straight part it has no way there on that side; a point far ahead needs no lead.
    EXPECT_FALSE(turningPath(from, Vec3(1, 0, 0), to, r, Vec3(0, 1, 0)).has_value());
    EXPECT_NEAR(turningPath(from, Vec3(1, 0, 0), Vec3(30, 1, 5), r, Vec3(0, 1, 0), f)->lead, 0.0, 1e-12);
}

} // namespace auvplan::local
