#include "local/NmpcConstraints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace auvplan::local
{
namespace
{
/// The turn limit holds for consecutive segments at least this fraction of the nominal length.
constexpr double kTurnSpacing = 0.8;
/// A relaxed keep-out stays this far inside the current distance (m).
constexpr double kRelaxation = 1e-3;
/// The steepest lean (dR/dz) of the cone the NLP keeps inside a deformed net (NetShape::inscribed).
constexpr double kNetWallMaxSlope = 0.5;
/// Fish react this much farther per m/s of the vehicle's speed (s/m): the school's own rule
/// (fish/School.h, Kruusmaa et al. 2020: the vehicle's speed matters most).
constexpr double kFishSpeedReaction = 1.0;
} // namespace

double chordAllowance(const NmpcOptions &options, const LocalPlannerSettings &settings)
{
    if (!options.chordMargin || options.segmentLengthFactor <= 0.0)
        return 0.0;
    return options.segmentLengthFactor * settings.step / (2.0 * std::max(1, options.samplesPerSegment));
}

CullingRule cullingRuleFor(const NmpcOptions &options, const LocalPlannerSettings &s, int intervals)
{
    CullingRule rule;
    rule.bounded = options.segmentLengthFactor > 0.0;
    rule.segmentLength = options.segmentLengthFactor * s.step;
    rule.samples = std::max(1, options.samplesPerSegment);
    rule.keep = s.vehicleRadius + s.safetyMargin + chordAllowance(options, s);
    rule.total = rule.bounded ? intervals * rule.segmentLength : std::numeric_limits<double>::infinity();
    rule.cull = options.cullObstacles && rule.bounded;
    rule.perSample = options.perSampleCulling && rule.bounded;
    return rule;
}

void addObstacleTerms(NmpcProblemSpec &spec, const HorizonContext &ctx, const environment::World &world,
                      const CullingRule &rule)
{
    const int n = spec.intervals;
    // Adds obstacle o (surface distance function dist) with its clearance samples.
    const auto addObstacle = [&](NlpObstacle o, double surfaceKeep, const auto &dist)
    {
        const double d0 = dist(ctx.start);
        const double dN = dist(ctx.end);
        if (rule.cull && d0 + dN >= rule.total + 2.0 * surfaceKeep)
            return; // no path of n segments <= L can come within surfaceKeep
        // Already closer than the keep-out at a fixed end: keep what there is (never below it).
        const double effective = std::min({surfaceKeep, d0 - kRelaxation, dN - kRelaxation});
        const double extra = effective - surfaceKeep; // <= 0
        o.keepOut += extra;
        const int index = static_cast<int>(spec.obstacles.size());
        bool any = false;
        for (int i = 0; i < n; ++i)
        {
            for (int a = 0; a < rule.samples; ++a)
            {
                if (i == 0 && a == 0)
                    continue; // x_0 is fixed
                const double alpha = static_cast<double>(a) / rule.samples;
                const double position = i + alpha;
                if (rule.perSample && (d0 >= position * rule.segmentLength + effective ||
                                       dN >= (n - position) * rule.segmentLength + effective))
                    continue;
                spec.clearanceTerms.push_back({index, i, alpha});
                any = true;
            }
        }
        if (any)
            spec.obstacles.push_back(o);
    };

    // The candidates: from the broad phase over what any path of the horizon can reach when
    // culling, else all @p count of them.
    std::vector<int> candidates;
    const auto near = [&](std::size_t count, const auto &query)
    {
        if (rule.cull)
        {
            const Vec3 middle = 0.5 * (ctx.start + ctx.end);
            query(environment::Aabb{middle.array() - (0.5 * rule.total + rule.keep),
                                    middle.array() + (0.5 * rule.total + rule.keep)},
                  candidates);
            return;
        }
        candidates.resize(count);
        for (std::size_t j = 0; j < count; ++j)
            candidates[j] = static_cast<int>(j);
    };
    near(world.obstacles().size(),
         [&world](const environment::Aabb &region, std::vector<int> &out) { world.staticObstaclesNear(region, out); });
    for (const int j : candidates)
    {
        const environment::StaticShape &shape = world.obstacles()[static_cast<std::size_t>(j)];
        NlpObstacle o;
        o.source = j;
        if (const auto *sphere = std::get_if<environment::Sphere>(&shape))
        {
            o.shape = NlpObstacle::Shape::Sphere;
            o.center = sphere->center;
            o.keepOut = sphere->radius + rule.keep;
        }
        else
        {
            const auto &box = std::get<environment::Box>(shape);
            o.shape = NlpObstacle::Shape::Box;
            o.min = box.min;
            o.max = box.max;
            o.keepOut = rule.keep;
        }
        addObstacle(o, rule.keep, [&shape](const Vec3 &p) { return environment::signedDistance(shape, p); });
    }
    // Meshes and the map: their boxes (a mesh's cover contains it, MeshShape::cover()).
    if (!world.coverBoxes().empty())
    {
        near(world.coverBoxes().size(),
             [&world](const environment::Aabb &region, std::vector<int> &out) { world.coverBoxesNear(region, out); });
        const int offset = static_cast<int>(world.obstacles().size());
        for (const int j : candidates)
        {
            const environment::Box &box = world.coverBoxes()[static_cast<std::size_t>(j)];
            NlpObstacle o;
            o.source = offset + j;
            o.shape = NlpObstacle::Shape::Box;
            o.min = box.min;
            o.max = box.max;
            o.keepOut = rule.keep;
            addObstacle(o, rule.keep, [&box](const Vec3 &p) { return environment::signedDistance(box, p); });
        }
    }
    for (const NlpObstacle &predicted : ctx.predicted)
    {
        NlpObstacle o = predicted;
        const double obstacleRadius = predicted.keepOut; // its radius plus the moving margin
        o.keepOut = obstacleRadius + rule.keep;
        addObstacle(o, rule.keep, [&](const Vec3 &p) { return (p - predicted.center).norm() - obstacleRadius; });
    }
}

void addWorldLimits(NmpcProblemSpec &spec, const HorizonContext &ctx, const environment::World &world,
                    const LocalPlannerSettings &s, const CullingRule &rule)
{
    // Bounds (the centre stays inside) and the net bottom as variable bounds; the net wall.
    spec.hasStateBounds = true;
    spec.stateBounds = world.bounds();
    const Vec3 middle = 0.5 * (ctx.start + ctx.end);
    if (s.boundsMargin > 0.0)
    {
        // Inside by the margin, where the horizon can come within it of a bound (within half the
        // longest path of the middle), but never so far that the horizon's ends are outside.
        // Bounds out of its reach stay as they are: the NLP is the same as without the margin.
        // In a cage only the surface: the net keeps the vehicle from the other bounds.
        const double reach = 0.5 * rule.total + s.boundsMargin;
        const bool caged = world.cage().has_value();
        for (int k = 0; k < 3; ++k)
        {
            const double low = std::min(ctx.start[k], ctx.end[k]);
            const double high = std::max(ctx.start[k], ctx.end[k]);
            if ((!caged || k == 2) && middle[k] - spec.stateBounds.min[k] <= reach)
                spec.stateBounds.min[k] = std::min(spec.stateBounds.min[k] + s.boundsMargin, low);
            if (!caged && spec.stateBounds.max[k] - middle[k] <= reach)
                spec.stateBounds.max[k] = std::max(spec.stateBounds.max[k] - s.boundsMargin, high);
        }
    }
    if (const auto &cage = world.cage())
    {
        // A deformed net: the cylinder inside it over every point the horizon can reach
        // (within half the longest path of the middle, NetShape::inscribed()).
        environment::LocalCage local{cage->center, cage->radius, cage->depth, 0.0, middle.z()};
        const double keep = s.vehicleRadius + cage->netClearance + s.safetyMargin;
        if (world.netDeforms())
            local = world.netShape()->inscribed(middle, 0.5 * rule.total + keep, kNetWallMaxSlope, keep);
        const double bottom = local.bottom - s.vehicleRadius - cage->netClearance - s.safetyMargin;
        spec.stateBounds.max.z() =
            std::min(spec.stateBounds.max.z(), std::max(bottom, std::max(ctx.start.z(), ctx.end.z())));
        const auto radial = [&](const Vec3 &p)
        { return std::hypot(p.x() - local.center.x(), p.y() - local.center.y()); };
        if (local.slope != 0.0)
        {
            // A leaning wall: the cone rho <= Rc + b (z - z0), keep measured across the cone.
            const double b = local.slope;
            const auto lean = [&](const Vec3 &p) { return radial(p) - b * (p.z() - local.depth); };
            const double wall = local.radius - keep * std::sqrt(1.0 + b * b);
            const double rc = std::max({wall, lean(ctx.start) + kRelaxation, lean(ctx.end) + kRelaxation});
            spec.cageCenter = local.center;
            spec.cageMaxRadius = rc;
            spec.cageSlope = b;
            spec.cageDepth = local.depth;
        }
        else
        {
            const double wall = local.radius - s.vehicleRadius - cage->netClearance - s.safetyMargin;
            const double rc = std::max({wall, radial(ctx.start) + kRelaxation, radial(ctx.end) + kRelaxation});
            if (!rule.cull || radial(middle) + 0.5 * rule.total >= rc)
            {
                spec.cageCenter = local.center;
                spec.cageMaxRadius = rc;
            }
        }
    }
    for (int k = 0; k < 3; ++k)
        spec.stateBounds.max[k] = std::max(spec.stateBounds.max[k], spec.stateBounds.min[k]);
}

void addDisturbance(NmpcProblemSpec &spec, const HorizonContext &ctx, const LocalPlannerSettings &s,
                    const CullingRule &rule)
{
    if (!(s.disturbanceWeight > 0.0) || !(s.fishReactionDistance > 0.0) || ctx.fish.empty())
        return;
    const double speed = ctx.speed > 0.0 ? ctx.speed : s.speed;
    DisturbanceTerm d;
    d.radius = s.fishReactionDistance * (1.0 + kFishSpeedReaction * speed);
    // A state x within R of a cell c has |c - start| + |c - end| <= |x - start| + |x - end| + 2R
    // <= the longest path + 2R (infinite when unbounded): cells outside that ellipsoid cannot count.
    const double reach = rule.total + 2.0 * d.radius;
    for (const FishCell &cell : ctx.fish)
    {
        if (cell.count <= 0 || (cell.position - ctx.start).norm() + (cell.position - ctx.end).norm() > reach)
            continue;
        d.centres.push_back(cell.position);
        d.weights.push_back(s.disturbanceWeight * (1.0 + speed) * cell.count);
    }
    if (!d.centres.empty())
        spec.disturbance = std::move(d);
}

void addVehicleLimits(NmpcProblemSpec &spec, const HorizonContext &ctx, const LocalPlannerSettings &s)
{
    const double l = std::max(1e-6, pathLength(spec.initialGuess) / spec.intervals);
    // With every segment at least lmin long the second-difference bound limits the angle
    // exactly (NmpcProblem.h); lmin leaves the segments room around the nominal l. A turn
    // radius limits the angle at lmin (turnLimit), so no corner turns tighter than it.
    const double lmin = kTurnSpacing * l;
    if (const std::optional<double> turn = s.turnLimit(lmin))
    {
        spec.maxSecondDifference = 2.0 * (1.0 - std::cos(*turn)) * lmin * lmin;
        spec.minSegmentLength = lmin;
        spec.nominalSegmentLength = l;
        if (ctx.heading && ctx.heading->norm() > 0.5)
        {
            spec.initialDirection = ctx.heading->normalized();
            if (const std::optional<double> fromHeading = s.headingTurnLimit(lmin); fromHeading && *fromHeading < *turn)
                spec.maxInitialDifference = 2.0 * (1.0 - std::cos(*fromHeading)) * lmin * lmin;
        }
    }
    if (s.maxClimbAngle)
        spec.maxClimbTangent = std::tan(*s.maxClimbAngle);
}

void addDynamicTerms(NmpcProblemSpec &spec, const HorizonContext &ctx, const LocalPlannerSettings &s,
                     const NmpcOptions &options)
{
    DynamicTerms d;
    d.model = *s.dynamics;
    d.groundSpeed = ctx.speed > 0.0 ? ctx.speed : s.speed;
    d.current = ctx.current;
    const Vec3 velocity =
        ctx.velocity ? *ctx.velocity : (ctx.heading ? Vec3(d.groundSpeed * *ctx.heading) : Vec3(Vec3::Zero()));
    d.initialWaterVelocity = velocity - ctx.current;
    d.maxWaterSpeed = options.waterSpeedUse * d.model.maxWaterSpeed;
    // In water the vehicle cannot hold (the current itself beyond that speed) no plan meets the
    // rows: the cycle plans as the kinematic formulation does, at the ground speed chosen for it
    // (its floor), and the vehicle makes what it can (the mission takes a vehicle with nothing
    // left to fly to water it can hold).
    if (ctx.current.norm() >= d.maxWaterSpeed)
        return;
    d.maxThrustUse = options.thrustUse;
    if (!spec.minSegmentLength)
        spec.minSegmentLength = 0.5 * std::max(1e-6, pathLength(spec.initialGuess) / spec.intervals);
    // The first corner starts from the vehicle's own motion: never ask less of it than the
    // initial guess needs (a disturbance may leave it moving in a way no plan undoes at once).
    d.firstThrustUse = d.maxThrustUse;
    if (spec.initialGuess.size() >= 2)
        d.firstThrustUse = std::max(d.maxThrustUse, 1.001 * d.thrustUse(true, spec.initialGuess[0],
                                                                        spec.initialGuess[0], spec.initialGuess[1]));
    d.maxFinUse = options.finUse * options.finUse; // the row is the square of the share
    d.firstFinUse = d.maxFinUse;
    if (d.model.turnRadius && spec.initialGuess.size() >= 2)
        d.firstFinUse = std::max(
            d.maxFinUse, 1.001 * d.finUse(true, spec.initialGuess[0], spec.initialGuess[0], spec.initialGuess[1]));
    spec.dynamic = d;
}

} // namespace auvplan::local
