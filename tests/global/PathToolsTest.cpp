// Polyline helpers: length, subdivision, and resampling at the step keeping corners.
#include "global/PathTools.h"

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace auvplan::global
{
namespace
{
const SegmentCheck kAlwaysFree = [](const Vec3 &, const Vec3 &) { return true; };

double longestSegment(const std::vector<Vec3> &path)
{
    double longest = 0.0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
        longest = std::max(longest, (path[i + 1] - path[i]).norm());
    return longest;
}

bool contains(const std::vector<Vec3> &path, const Vec3 &p)
{
    return std::find(path.begin(), path.end(), p) != path.end();
}

TEST(PathToolsTest, Formatting)
{
    EXPECT_EQ(formatPoint({1, -2.5, 0.0004}), "[1.000, -2.500, 0.000]");
    EXPECT_EQ(formatNumber(std::numeric_limits<double>::infinity()), "inf");
    EXPECT_EQ(formatNumber(std::nan("")), "nan");
}

TEST(PathToolsTest, PathLength)
{
    EXPECT_DOUBLE_EQ(pathLength({}), 0.0);
    EXPECT_DOUBLE_EQ(pathLength({{0, 0, 0}}), 0.0);
    EXPECT_DOUBLE_EQ(pathLength({{0, 0, 0}, {3, 4, 0}, {3, 4, 2}}), 7.0);
}

TEST(PathToolsTest, SubdivideKeepsEveryPointAndBoundsTheSegments)
{
    const std::vector<Vec3> path{{0, 0, 0}, {3.5, 0, 0}, {3.5, 1, 0}};
    const std::vector<Vec3> out = subdivide(path, 1.0);
    ASSERT_EQ(out.size(), 6u); // 4 pieces + 1 piece
    EXPECT_EQ(out.front(), path.front());
    EXPECT_EQ(out[4], path[1]);
    EXPECT_EQ(out.back(), path.back());
    EXPECT_LE(longestSegment(out), 1.0 + 1e-12);
    EXPECT_DOUBLE_EQ(pathLength(out), pathLength(path));
    // A length of exactly n steps gives n pieces, not n + 1.
    EXPECT_EQ(subdivide({{0, 0, 0}, {3, 0, 0}}, 1.0).size(), 4u);
}

TEST(PathToolsTest, RemoveDuplicatePointsKeepsTheExactEnds)
{
    const Vec3 end{5, 0, 0};
    const std::vector<Vec3> out = removeDuplicatePoints({{0, 0, 0}, {0, 0, 0}, {2, 0, 0}, {5, 0, 1e-12}, end});
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out.back(), end);
    EXPECT_EQ(removeDuplicatePoints({{1, 1, 1}, {1, 1, 1}}).size(), 1u);
}

TEST(PathToolsTest, TurnAngle)
{
    const std::vector<Vec3> path{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}};
    EXPECT_NEAR(turnAngle(path, 1), 0.0, 1e-12);
    EXPECT_NEAR(turnAngle(path, 2), M_PI / 2, 1e-12);
    EXPECT_EQ(turnAngle(path, 0), 0.0);
}

TEST(PathToolsTest, ResampleSpreadsAStraightStretchEvenly)
{
    // Collinear input points are not corners: the stretch gets equal pieces.
    const std::vector<Vec3> out = resample({{0, 0, 0}, {0.3, 0, 0}, {4.5, 0, 0}}, 1.0, kAlwaysFree);
    ASSERT_EQ(out.size(), 6u);
    for (std::size_t i = 0; i + 1 < out.size(); ++i)
        EXPECT_NEAR((out[i + 1] - out[i]).norm(), 0.9, 1e-12);
}

TEST(PathToolsTest, ResampleKeepsCorners)
{
    const std::vector<Vec3> path{{0, 0, 0}, {5.5, 0, 0}, {5.5, 3.2, 0}, {0, 3.2, 2}};
    const std::vector<Vec3> out = resample(path, 1.0, kAlwaysFree);
    for (const Vec3 &corner : path)
        EXPECT_TRUE(contains(out, corner)) << formatPoint(corner);
    EXPECT_LE(longestSegment(out), 1.0 + 1e-9);
    EXPECT_NEAR(pathLength(out), pathLength(path), 1e-9);
}

TEST(PathToolsTest, ResampleSpacesACurveAtTheStep)
{
    // A smoothed arc: a quarter circle of radius 10 in 64 short pieces (no corners).
    std::vector<Vec3> arc;
    for (int i = 0; i <= 64; ++i)
    {
        const double angle = M_PI / 2 * i / 64.0;
        arc.push_back({10 * std::cos(angle), 10 * std::sin(angle), 1.0});
    }
    const std::vector<Vec3> out = resample(arc, 1.0, kAlwaysFree);
    EXPECT_EQ(out.size(), 17u); // ceil(15.7 m / 1 m) = 16 pieces
    EXPECT_EQ(out.front(), arc.front());
    EXPECT_EQ(out.back(), arc.back());
    EXPECT_LE(longestSegment(out), 1.0);
    for (std::size_t i = 0; i + 1 < out.size(); ++i)
        EXPECT_GT((out[i + 1] - out[i]).norm(), 0.95);
}

TEST(PathToolsTest, ResampleKeepsTheInputWhereAChordIsNotFree)
{
    std::vector<Vec3> arc;
    for (int i = 0; i <= 16; ++i)
    {
        const double angle = M_PI / 2 * i / 16.0;
        arc.push_back({10 * std::cos(angle), 10 * std::sin(angle), 1.0});
    }
    // Only pieces of the input segments are free.
    const SegmentCheck onlyInput = [&arc](const Vec3 &a, const Vec3 &b)
    {
        for (std::size_t i = 0; i + 1 < arc.size(); ++i)
        {
            const Vec3 d = arc[i + 1] - arc[i];
            const auto onSegment = [&](const Vec3 &p) {
                return (p - arc[i]).cross(d).norm() < 1e-9 && (p - arc[i]).dot(d) >= -1e-12 &&
                       (p - arc[i + 1]).dot(d) <= 1e-12;
            };
            if (onSegment(a) && onSegment(b))
                return true;
        }
        return false;
    };
    // 13 pieces of 1.21 m: their chords cut across the input's vertices.
    const std::vector<Vec3> out = resample(arc, 1.3, onlyInput);
    for (const Vec3 &p : arc)
        EXPECT_TRUE(contains(out, p));
    EXPECT_LE(longestSegment(out), 1.3);
}

} // namespace
} // namespace auvplan::global
