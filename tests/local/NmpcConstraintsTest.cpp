// The NMPC's constraints from the world: culling is sound (no obstacle or sample a path of
// bounded segments could reach is left out), and what is left out is really out of reach.
#include "local/NmpcConstraints.h"

#include "dynamics/TranslationalModel.h"
#include "dynamics/VehicleParameters.h"
#include "local/NmpcPlanner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <variant>

namespace auvplan::local
{
namespace
{
using environment::Sphere;

TEST(NmpcConstraints, CullingNeverLeavesOutAnObstacleABoundedPathCanReach)
{
    std::mt19937 rng(20261215); // seeded: a failure replays
    std::uniform_real_distribution<double> u(0.0, 1.0);
    environment::WorldDescription d;
    d.bounds = {{-40, -40, 0}, {40, 40, 30}};
    for (int j = 0; j < 400; ++j) // far and near
        d.obstacles.emplace_back(Sphere{Vec3(-35 + 70 * u(rng), -35 + 70 * u(rng), 2 + 26 * u(rng)), 0.3 + u(rng)});
    for (int j = 0; j < 40; ++j) // around the horizon, some within reach of its paths
        d.obstacles.emplace_back(Sphere{Vec3(-2 + 12 * u(rng), -4 + 8 * u(rng), 12 + 6 * u(rng)), 0.2 + 0.3 * u(rng)});
    const auto world = environment::World::create(d);

    LocalPlannerSettings settings;
    NmpcOptions options; // segment bound, culling and per-sample culling on
    HorizonContext ctx;
    ctx.start = Vec3(0, 0, 15);
    ctx.end = Vec3(8, 2, 15);
    ctx.intervals = 10;
    NmpcProblemSpec spec;
    spec.start = ctx.start;
    spec.end = ctx.end;
    spec.intervals = ctx.intervals;
    const CullingRule rule = cullingRuleFor(options, settings, spec.intervals);
    ASSERT_TRUE(rule.cull && rule.perSample);
    addObstacleTerms(spec, ctx, *world, rule);
    ASSERT_GT(spec.obstacles.size(), 0u);
    ASSERT_LT(spec.obstacles.size(), world->obstacles().size()); // it does cull

    // Random paths x_0 .. x_n with every segment <= L: a state within the keep-out of an
    // obstacle means that obstacle (and a term at that state) is in the NLP.
    const double L = rule.segmentLength;
    int reached = 0;
    for (int trial = 0; trial < 2000; ++trial)
    {
        Path path{ctx.start};
        for (int i = 1; i < spec.intervals; ++i)
        {
            // Any step <= L that can still get to x_N in the remaining steps.
            const int left = spec.intervals - i;
            for (int attempt = 0; attempt < 50; ++attempt)
            {
                const Vec3 step = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized() * L * u(rng);
                const Vec3 next = path.back() + step;
                if ((ctx.end - next).norm() <= left * L)
                {
                    path.push_back(next);
                    break;
                }
            }
            if (static_cast<int>(path.size()) != i + 1)
                path.push_back(path.back() + (ctx.end - path.back()) / (left + 1));
        }
        path.push_back(ctx.end);
        for (std::size_t i = 1; i + 1 < path.size(); ++i)
        {
            for (std::size_t j = 0; j < world->obstacles().size(); ++j)
            {
                const double gap = environment::signedDistance(world->obstacles()[j], path[i]);
                const auto in = std::find_if(spec.obstacles.begin(), spec.obstacles.end(),
                                             [j](const NlpObstacle &o) { return o.source == static_cast<int>(j); });
                if (in == spec.obstacles.end())
                {
                    // Culled: no bounded path may come within the full keep-out.
                    ASSERT_GE(gap, rule.keep) << "culled obstacle " << j << " reached at state " << i;
                    continue;
                }
                // In the NLP, with its keep-out (relaxed when an end already was closer).
                const double keep = in->keepOut - std::get<Sphere>(world->obstacles()[j]).radius;
                if (gap >= keep)
                    continue;
                ++reached;
                const int index = static_cast<int>(in - spec.obstacles.begin());
                const bool term =
                    std::any_of(spec.clearanceTerms.begin(), spec.clearanceTerms.end(),
                                [&](const ClearanceTerm &t)
                                { return t.obstacle == index && t.segment == static_cast<int>(i) && t.alpha == 0.0; });
                ASSERT_TRUE(term) << "no term for obstacle " << j << " at state " << i << " (gap " << gap
                                  << " < keep-out " << keep << ")";
            }
        }
    }
    EXPECT_GT(reached, 0) << "the random paths never came near an obstacle: the test proves nothing";
}

TEST(NmpcConstraints, TheBoundsMarginKeepsStatesOffTheSurfaceUnlessAnEndIsCloser)
{
    environment::WorldDescription d;
    d.bounds = {{-10, -10, 0}, {10, 10, 20}};
    const auto world = environment::World::create(d);
    LocalPlannerSettings settings;
    const NmpcOptions options;
    HorizonContext ctx;
    ctx.start = Vec3(0, 0, 1);
    ctx.end = Vec3(5, 0, 2);
    ctx.intervals = 10;
    const auto limitsIn = [&](const environment::World &in, double margin)
    {
        LocalPlannerSettings s = settings;
        s.boundsMargin = margin;
        NmpcProblemSpec spec;
        spec.start = ctx.start;
        spec.end = ctx.end;
        spec.intervals = ctx.intervals;
        addWorldLimits(spec, ctx, in, s, cullingRuleFor(options, s, spec.intervals));
        return spec.stateBounds;
    };
    const auto limits = [&](double margin) { return limitsIn(*world, margin); };
    // Without a margin the states may reach the surface (z = 0), with one they keep it.
    EXPECT_DOUBLE_EQ(limits(0.0).min.z(), 0.0);
    EXPECT_DOUBLE_EQ(limits(0.15).min.z(), 0.15);
    EXPECT_DOUBLE_EQ(limits(0.15).max.x(), 10.0); // out of the horizon's reach
    EXPECT_DOUBLE_EQ(limits(0.15).min.y(), -10.0);
    // A horizon that starts closer than the margin is not made infeasible: the bound relaxes to it.
    ctx.start = Vec3(0, 0, 0.05);
    EXPECT_DOUBLE_EQ(limits(0.15).min.z(), 0.05);
    // A horizon that cannot reach a bound leaves it as it is (the same NLP as without a margin).
    ctx.start = Vec3(0, 0, 14);
    ctx.end = Vec3(1, 0, 14);
    const double reach = 0.5 * cullingRuleFor(options, settings, ctx.intervals).total;
    ASSERT_LT(reach + 0.15, 14.0);
    EXPECT_DOUBLE_EQ(limits(0.15).min.z(), 0.0);
    EXPECT_DOUBLE_EQ(limits(0.15).max.z(), 20.0 - 0.15); // 6 m below it is in reach
    EXPECT_DOUBLE_EQ(limits(0.15).min.x(), -10.0);
    ctx.start = Vec3(-7, 0, 14);
    ctx.end = Vec3(-6, 0, 14);
    EXPECT_DOUBLE_EQ(limits(0.15).min.x(), -10.0 + 0.15); // now in reach
    // In a cage the net keeps the vehicle from the other bounds: only the surface gets the margin.
    environment::WorldDescription caged = d;
    caged.cage = environment::Cage{Eigen::Vector2d::Zero(), 9.0, 19.0, 0.5, std::nullopt};
    const auto cageWorld = environment::World::create(caged);
    ctx.start = Vec3(-7, 0, 1);
    ctx.end = Vec3(-6, 0, 1);
    EXPECT_DOUBLE_EQ(limitsIn(*cageWorld, 0.15).min.z(), 0.15);
    EXPECT_DOUBLE_EQ(limitsIn(*cageWorld, 0.15).min.x(), -10.0);
    // The dynamic formulation keeps its tracking margin from the bounds; the kinematic one none.
    LocalPlannerSettings dynamic = settings;
    dynamic.model = PlanningModel::Dynamic;
    dynamic.dynamics = dynamics::translationalModel(dynamics::blueRov2Heavy(), std::nullopt);
    EXPECT_DOUBLE_EQ(NmpcPlanner(world, dynamic).settings().boundsMargin, options.trackingMargin);
    EXPECT_DOUBLE_EQ(NmpcPlanner(world, settings).settings().boundsMargin, 0.0);
}

TEST(NmpcConstraints, WithoutASegmentBoundNothingIsCulled)
{
    environment::WorldDescription d;
    d.bounds = {{-40, -40, 0}, {40, 40, 30}};
    d.obstacles.emplace_back(Sphere{Vec3(35, 35, 25), 1.0});
    const auto world = environment::World::create(d);
    NmpcOptions thesis = NmpcOptions::thesis();
    HorizonContext ctx;
    ctx.start = Vec3(0, 0, 15);
    ctx.end = Vec3(8, 2, 15);
    NmpcProblemSpec spec;
    spec.start = ctx.start;
    spec.end = ctx.end;
    spec.intervals = 10;
    const CullingRule rule = cullingRuleFor(thesis, LocalPlannerSettings{}, spec.intervals);
    EXPECT_FALSE(rule.cull);
    addObstacleTerms(spec, ctx, *world, rule);
    ASSERT_EQ(spec.obstacles.size(), 1u);                 // 50 m away, still in the NLP (the thesis as written)
    EXPECT_EQ(spec.clearanceTerms.size(), 10u * 2u - 1u); // states and midpoints, x_0 fixed
}
} // namespace
} // namespace auvplan::local

namespace auvplan::local
{
// A turn radius reaches the NLP: its second-difference row holds each corner to the chord angle
// of the radius at the minimum segment length, and its first turn row, from the heading, to half
// of it; without a radius (or with max_turn_angle tighter) the rows are what they were.
TEST(NmpcConstraints, ATurnRadiusBoundsTheNlpsTurnRows)
{
    NmpcProblemSpec spec;
    spec.intervals = 10;
    for (int k = 0; k <= 10; ++k)
        spec.initialGuess.emplace_back(static_cast<double>(k), 0.0, 5.0);
    HorizonContext ctx;
    ctx.heading = Vec3(1.0, 0.0, 0.0);
    LocalPlannerSettings s;
    s.minTurnRadius = 5.0;
    addVehicleLimits(spec, ctx, s);
    const double lmin = 0.8; // kTurnSpacing x the guess's 1 m segments
    ASSERT_TRUE(spec.maxSecondDifference && spec.maxInitialDifference && spec.minSegmentLength);
    EXPECT_NEAR(*spec.minSegmentLength, lmin, 1e-12);
    EXPECT_NEAR(*spec.maxSecondDifference, 2.0 * (1.0 - std::cos(2.0 * std::asin(lmin / 10.0))) * lmin * lmin, 1e-12);
    EXPECT_NEAR(*spec.maxInitialDifference, 2.0 * (1.0 - std::cos(std::asin(lmin / 10.0))) * lmin * lmin, 1e-12);
    NmpcProblemSpec angle = spec;
    angle.maxSecondDifference.reset();
    angle.maxInitialDifference.reset();
    s.maxTurnAngle = 0.05; // tighter than either
    addVehicleLimits(angle, ctx, s);
    EXPECT_NEAR(*angle.maxSecondDifference, 2.0 * (1.0 - std::cos(0.05)) * lmin * lmin, 1e-12);
    EXPECT_FALSE(angle.maxInitialDifference);
    NmpcProblemSpec none = spec;
    none.maxSecondDifference.reset();
    none.maxInitialDifference.reset();
    addVehicleLimits(none, ctx, LocalPlannerSettings{});
    EXPECT_FALSE(none.maxSecondDifference);
}
} // namespace auvplan::local
