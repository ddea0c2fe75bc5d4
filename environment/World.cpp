#include "environment/World.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <sstream>

namespace auvplan::environment
{
namespace
{
/// Below this, a callback reports a tiny positive distance so that FCL keeps visiting
/// every obstacle whose box overlaps the query (several may contain the point).
constexpr double kPruneFloor = 1e-12;

/// Length of the time window over which moving obstacles are indexed by swept boxes.
constexpr double kMovingIndexWindow = 20.0;

/// The true net is solved for the current's speed rounded to this many steps per m/s.
constexpr double kNetSpeedKeysPerMps = 1000.0;
/// Shapes kept of the true net (the one asked for least recently goes when it is full).
constexpr std::size_t kNetShapeCache = 64;
/// The envelope's speeds are this far apart (m/s), and the tide is sampled this often (s).
constexpr double kEnvelopeSpeedStep = 0.01;
/// An envelope of given speeds (WorldDescription::netEnvelopeSpeeds, a vehicle's belief) takes
/// the shapes of a grid this fine (m/s), and keeps at most this many of them (the one asked for
/// least recently goes when it is full).
constexpr double kBeliefSpeedStep = 0.005;
constexpr std::size_t kGridShapeCache = 256;
constexpr double kEnvelopeSampleS = 60.0;
/// Sphere tracing along a segment against a deformed net: the smallest step and the
/// clearance it gives away (m).
constexpr double kNetTraceTolerance = 1e-3;
/// A shape with strips (the truth) is measured exactly (NetShape::surfaceDistance) where the
/// first-order distance to its surface is below this (m); beyond, the first-order one stands.
constexpr double kExactNetBand = 3.0;

/// The margin to the net of @p shape at @p p (NetShape::wallMargin's sense: beyond the
/// vehicle's radius and the net clearance) and whether the wall or the bottom is nearest. A
/// shape with strips (the truth) is measured exactly near its surface, its sign (inside or out)
/// from the tables; an envelope too when @p exact (kScopeExactNet), else first-order.
std::pair<double, ContactKind> netMargin(const NetShape &shape, const Vec3 &p, double radius, bool exact)
{
    const double wall = shape.wallMargin(p, radius);
    const double bottom = shape.bottomMargin(p, radius);
    const double keep = radius + shape.cage().netClearance;
    double margin = std::min(wall, bottom);
    ContactKind kind = wall <= bottom ? ContactKind::NetWall : ContactKind::NetBottom;
    if ((exact || shape.strips() > 0) && std::abs(margin + keep) < kExactNetBand)
    {
        if (const auto surface = shape.surfaceDistance(p))
        {
            const bool inside = wall + keep > 0.0 && bottom + keep > 0.0;
            margin = (inside ? surface->distance : -surface->distance) - keep;
            kind = surface->bottom ? ContactKind::NetBottom : ContactKind::NetWall;
        }
    }
    return {margin, kind};
}

/// The first and last kBeliefSpeedStep step of an envelope of @p speeds (outward, 1e-9 of a step forgiven).
std::pair<long, long> gridSteps(const NetSpeedRange &speeds)
{
    const long first = std::lround(std::floor(speeds.low / kBeliefSpeedStep + 1e-9));
    const long last = std::max(first, std::lround(std::ceil(speeds.high / kBeliefSpeedStep - 1e-9)));
    return {first, last};
}

void *toUserData(int index)
{
    return reinterpret_cast<void *>(static_cast<std::intptr_t>(index));
}

int fromUserData(const fcl::CollisionObjectd *object)
{
    return static_cast<int>(reinterpret_cast<std::intptr_t>(object->getUserData()));
}

std::unique_ptr<fcl::CollisionObjectd> makeFclObject(const StaticShape &shape)
{
    struct Visitor
    {
        std::unique_ptr<fcl::CollisionObjectd> operator()(const Sphere &s) const
        {
            fcl::Transform3d tf = fcl::Transform3d::Identity();
            tf.translation() = s.center;
            return std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Sphered>(s.radius), tf);
        }
        std::unique_ptr<fcl::CollisionObjectd> operator()(const Box &b) const
        {
            fcl::Transform3d tf = fcl::Transform3d::Identity();
            tf.translation() = 0.5 * (b.min + b.max);
            return std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(b.max - b.min), tf);
        }
    };
    return std::visit(Visitor{}, shape);
}

/// A box-shaped FCL query object covering @p region.
fcl::CollisionObjectd makeRegionQuery(const Aabb &region)
{
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = 0.5 * (region.min + region.max);
    const Vec3 side = (region.max - region.min).cwiseMax(0.0);
    return fcl::CollisionObjectd(std::make_shared<fcl::Boxd>(side), tf);
}

/// Collects the indices of every object whose box overlaps the query box (no narrow phase).
bool collectCandidates(fcl::CollisionObjectd *treeObject, fcl::CollisionObjectd * /*query*/, void *data)
{
    static_cast<std::vector<int> *>(data)->push_back(fromUserData(treeObject));
    return false;
}

struct PointDistanceData
{
    const std::vector<StaticShape> *shapes;
    ContactKind kind;
    Vec3 point;
    double radius;
    ClearanceResult *result;
};

bool pointDistanceCallback(fcl::CollisionObjectd *treeObject, fcl::CollisionObjectd * /*query*/, void *data,
                           double &distance)
{
    auto *d = static_cast<PointDistanceData *>(data);
    const int index = fromUserData(treeObject);
    const double surface = signedDistance((*d->shapes)[static_cast<std::size_t>(index)], d->point);
    d->result->consider(surface - d->radius, d->kind, index);
    // Prune with the surface distance of the best obstacle so far (a bound comparable to
    // the AABB distances FCL compares it with).
    distance = std::max(d->result->clearance + d->radius, kPruneFloor);
    return false;
}

struct SegmentDistanceData
{
    const std::vector<StaticShape> *shapes;
    ContactKind kind;
    Vec3 a;
    Vec3 b;
    double radius;
    ClearanceResult *result;
};

bool segmentDistanceCallback(fcl::CollisionObjectd *treeObject, fcl::CollisionObjectd * /*query*/, void *data,
                             double &distance)
{
    auto *d = static_cast<SegmentDistanceData *>(data);
    const int index = fromUserData(treeObject);
    const double surface = segmentDistance((*d->shapes)[static_cast<std::size_t>(index)], d->a, d->b);
    d->result->consider(surface - d->radius, d->kind, index);
    distance = std::max(d->result->clearance + d->radius, kPruneFloor);
    return false;
}
} // namespace

const char *toString(ContactKind kind)
{
    switch (kind)
    {
    case ContactKind::None:
        return "nothing";
    case ContactKind::Bounds:
        return "workspace bounds";
    case ContactKind::NetWall:
        return "net wall";
    case ContactKind::NetBottom:
        return "net bottom";
    case ContactKind::StaticObstacle:
        return "static obstacle";
    case ContactKind::MovingObstacle:
        return "moving obstacle";
    case ContactKind::Mesh:
        return "mesh";
    case ContactKind::MapCell:
        return "map cell box";
    }
    return "unknown";
}

std::string ClearanceResult::describe() const
{
    std::ostringstream out;
    out.precision(3);
    out << std::fixed << clearance << " m to " << toString(kind);
    if (index >= 0)
        out << ' ' << index;
    return out.str();
}

struct World::BroadPhase
{
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
    fcl::DynamicAABBTreeCollisionManagerd manager;
    /// The shapes by index (for the callbacks): the obstacles', or boxes as shapes.
    std::vector<StaticShape> shapes;

    void build(std::vector<StaticShape> all)
    {
        shapes = std::move(all);
        std::vector<fcl::CollisionObjectd *> raw;
        raw.reserve(shapes.size());
        for (std::size_t i = 0; i < shapes.size(); ++i)
        {
            auto object = makeFclObject(shapes[i]);
            object->setUserData(toUserData(static_cast<int>(i)));
            raw.push_back(object.get());
            objects.push_back(std::move(object));
        }
        manager.registerObjects(raw);
        manager.setup();
    }

    void near(const Aabb &region, std::vector<int> &indices)
    {
        indices.clear();
        if (shapes.empty())
            return;
        fcl::CollisionObjectd query = makeRegionQuery(region);
        manager.collide(&query, &indices, collectCandidates);
        std::sort(indices.begin(), indices.end());
    }
};

namespace
{
/// Distance from @p p to the box (0 inside): a lower bound on any distance to what it holds.
double boxDistance(const Aabb &box, const Vec3 &p)
{
    return (box.min - p).cwiseMax(p - box.max).cwiseMax(0.0).norm();
}

/// Distance between two boxes (0 when they overlap).
double boxBoxDistance(const Aabb &a, const Aabb &b)
{
    return (a.min - b.max).cwiseMax(b.min - a.max).cwiseMax(0.0).norm();
}
} // namespace

struct World::MovingIndex
{
    std::mutex mutex;
    double windowStart{std::numeric_limits<double>::quiet_NaN()};
    double windowEnd{std::numeric_limits<double>::quiet_NaN()};
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
    fcl::DynamicAABBTreeCollisionManagerd manager;

    /// Index every obstacle by the box it sweeps over [t0, max(t1, t0 + window)].
    void rebuild(const std::vector<MovingObstacle> &obstacles, double t0, double t1)
    {
        windowStart = t0;
        windowEnd = std::max(t1, t0 + kMovingIndexWindow);
        manager.clear();
        objects.clear();
        objects.reserve(obstacles.size());
        std::vector<fcl::CollisionObjectd *> raw;
        raw.reserve(obstacles.size());
        for (std::size_t i = 0; i < obstacles.size(); ++i)
        {
            const Aabb swept = obstacles[i].motion.sweptBounds(windowStart, windowEnd).inflated(obstacles[i].radius);
            objects.push_back(std::make_unique<fcl::CollisionObjectd>(makeRegionQuery(swept)));
            objects.back()->setUserData(toUserData(static_cast<int>(i)));
            raw.push_back(objects.back().get());
        }
        manager.registerObjects(raw);
        manager.setup();
    }
};

/// Solved net shapes by speed, shared by a world and the worlds made from it (withNetEnvelope).
struct World::ShapeCache
{
    /// A shape and when it was last asked for (ShapeCache::clock).
    struct Entry
    {
        std::shared_ptr<const NetShape> shape;
        std::uint64_t used{0};
    };
    std::mutex mutex;
    std::map<long, Entry> shapes; ///< by speed in mm/s (sign: direction)
    std::map<long, Entry> grid;   ///< by speed in kBeliefSpeedStep steps
    std::uint64_t clock{0};
};

/// The deforming net: the truth's shapes by current speed (cached), or the planners' envelope.
struct World::NetState
{
    Cage cage;
    std::unique_ptr<CurrentField> current;
    std::shared_ptr<const NetShape> fixed; ///< the rigid shape, or the envelope
    std::shared_ptr<ShapeCache> cache;
    /// The last limited shape of each direction (along, reversed): solveFor()'s shortcut.
    mutable std::array<std::shared_ptr<const NetShape>, 2> limited;

    /// The net in a current of speed @p speed (m/s, negative: reversed) along its direction.
    /// A calibrated net held at its half-radius limit has one shape wherever the limit binds: the
    /// last such shape of each direction is handed to NetShape::solve, which gives it back without
    /// a solve where the limit binds again (gusts ask a shape for every mm/s).
    std::shared_ptr<const NetShape> solveFor(double speed) const
    {
        auto &hint = limited[speed < 0.0 ? 1 : 0];
        NetFlow flow;
        const Vec3 &v = current->spec().velocity;
        flow.direction = Eigen::Vector2d(v.x(), v.y()).normalized() * (speed < 0.0 ? -1.0 : 1.0);
        flow.speed = std::abs(speed);
        const CurrentField *field = current.get();
        flow.factor = [field](double depth) { return field->profileFactor(depth); };
        auto shape = NetShape::solve(cage, flow, {}, hint);
        if (shape->calibrationLimited())
            hint = shape;
        return shape;
    }

    /// The shape of @p shapes at @p key, the one for @p speed, solved once while it is kept:
    /// a map holding @p limit shapes lets the one asked for least recently go. (Emptied when
    /// full, as before, a map of 64 truth shapes was solved again and again by gusts that range
    /// over more mm/s than that: 1,509 solves for 143 speeds in one 300 s scenario.)
    std::shared_ptr<const NetShape> lookUp(std::map<long, ShapeCache::Entry> &shapes, long key, double speed,
                                           std::size_t limit)
    {
        std::lock_guard<std::mutex> lock(cache->mutex);
        const std::uint64_t now = ++cache->clock;
        if (const auto found = shapes.find(key); found != shapes.end())
        {
            found->second.used = now;
            return found->second.shape;
        }
        if (shapes.size() >= limit)
            shapes.erase(std::min_element(shapes.begin(), shapes.end(),
                                          [](const auto &a, const auto &b) { return a.second.used < b.second.used; }));
        auto shape = solveFor(speed);
        shapes.emplace(key, ShapeCache::Entry{shape, now});
        return shape;
    }

    /// The shape for @p speed rounded to 1 mm/s, from the cache (solved once).
    std::shared_ptr<const NetShape> cached(double speed)
    {
        const long key = std::lround(speed * kNetSpeedKeysPerMps);
        return lookUp(cache->shapes, key, static_cast<double>(key) / kNetSpeedKeysPerMps, kNetShapeCache);
    }

    /// The shape for the speed @p step kBeliefSpeedStep, from the cache (solved once).
    std::shared_ptr<const NetShape> gridShape(long step)
    {
        return lookUp(cache->grid, step, static_cast<double>(step) * kBeliefSpeedStep, kGridShapeCache);
    }

    /// Every shape of the grid speeds from the one at or below speeds.low to the one at or above speeds.high.
    std::shared_ptr<const NetShape> envelopeOver(const NetSpeedRange &speeds)
    {
        const auto [first, last] = gridSteps(speeds);
        std::vector<std::shared_ptr<const NetShape>> all;
        for (long k = first; k <= last; ++k)
            all.push_back(gridShape(k));
        return NetShape::envelope(all);
    }

    std::shared_ptr<const NetShape> at(double t)
    {
        if (fixed)
            return fixed;
        return cached(current->spec().velocity.norm() + current->speedVariation(std::max(0.0, t)));
    }

    /// The shape of the forecast current (its speed and tide, no gusts) at @p t, cached like the truth's.
    std::shared_ptr<const NetShape> forecastAt(double t)
    {
        if (!current || !cage.net)
            return fixed ? fixed : NetShape::rigid(cage);
        return cached(current->spec().velocity.norm() + current->tide(std::max(0.0, t)));
    }

    /// Every shape the current can give over [0, span]: the forecast +- the random clamp.
    std::shared_ptr<const NetShape> envelope(double span) const
    {
        const CurrentSpec &spec = current->spec();
        double lo = spec.velocity.norm();
        double hi = lo;
        if (spec.tidal)
        {
            for (double t = 0.0; t <= span; t += kEnvelopeSampleS)
            {
                lo = std::min(lo, spec.velocity.norm() + current->tide(t));
                hi = std::max(hi, spec.velocity.norm() + current->tide(t));
            }
        }
        if (spec.gaussMarkov)
        {
            lo -= CurrentField::kGaussMarkovClampSigmas * spec.gaussMarkov->sigma;
            hi += CurrentField::kGaussMarkovClampSigmas * spec.gaussMarkov->sigma;
        }
        std::vector<std::shared_ptr<const NetShape>> all;
        const int steps = std::max(1, static_cast<int>(std::ceil((hi - lo) / kEnvelopeSpeedStep)));
        for (int i = 0; i <= steps; ++i)
            all.push_back(solveFor(lo + (hi - lo) * i / steps));
        return NetShape::envelope(all);
    }
};

World::World(WorldDescription description)
  : World(std::move(description), std::make_shared<ShapeCache>())
{
}

World::World(WorldDescription description, std::shared_ptr<ShapeCache> shapes)
  : description_(std::move(description))
  , broadPhase_(std::make_unique<BroadPhase>())
  , movingIndex_(std::make_unique<MovingIndex>())
{
    if (description_.cage)
    {
        net_ = std::make_unique<NetState>();
        net_->cage = *description_.cage;
        net_->cache = std::move(shapes);
        const bool flows = description_.current && description_.current->velocity.head<2>().norm() > 0.0;
        netDeforms_ = description_.cage->net.has_value() && flows;
        if (netDeforms_)
        {
            net_->current = std::make_unique<CurrentField>(*description_.current);
            if (description_.netView == NetView::Envelope)
                net_->fixed = description_.netEnvelopeSpeeds ? net_->envelopeOver(*description_.netEnvelopeSpeeds)
                                                             : net_->envelope(description_.netEnvelopeSpanS);
        }
        else
            net_->fixed = NetShape::rigid(*description_.cage);
    }
    broadPhase_->build(description_.obstacles);
    mapBroadPhase_ = std::make_unique<BroadPhase>();
    mapBroadPhase_->build({description_.mapBoxes.begin(), description_.mapBoxes.end()});
    for (const MeshObstacle &mesh : description_.meshes)
        coverBoxes_.insert(coverBoxes_.end(), mesh.shape->cover().begin(), mesh.shape->cover().end());
    coverBoxes_.insert(coverBoxes_.end(), description_.mapBoxes.begin(), description_.mapBoxes.end());
    coverBroadPhase_ = std::make_unique<BroadPhase>();
    coverBroadPhase_->build({coverBoxes_.begin(), coverBoxes_.end()});
    for (const auto &obstacle : description_.movingObstacles)
        maxMovingRadius_ = std::max(maxMovingRadius_, obstacle.radius);
}

World::~World() = default;

std::shared_ptr<const NetShape> World::netShape(double t) const
{
    return net_ ? net_->at(t) : nullptr;
}

std::shared_ptr<const NetShape> World::forecastNetShape(double t) const
{
    return net_ ? net_->forecastAt(t) : nullptr;
}

WorldPtr World::create(WorldDescription description)
{
    return std::make_shared<const World>(std::move(description));
}

NetSpeedRange World::envelopeGrid(const NetSpeedRange &speeds)
{
    const auto [first, last] = gridSteps(speeds);
    return {static_cast<double>(first) * kBeliefSpeedStep, static_cast<double>(last) * kBeliefSpeedStep};
}

WorldPtr World::withNetEnvelope(const WorldPtr &world, const NetSpeedRange &speeds)
{
    if (!world || !world->netDeforms_)
        return world;
    WorldDescription belief = world->description_;
    belief.netView = NetView::Envelope;
    belief.netEnvelopeSpeeds = speeds;
    // Not make_shared: the constructor that shares the cache is private.
    return WorldPtr(new World(std::move(belief), world->net_->cache));
}

ClearanceResult World::staticWorldClearance(const Vec3 &p, double radius, unsigned scope, double t) const
{
    ClearanceResult result;
    if (scope & kScopeBounds)
        result.consider(boundsMargin(description_.bounds, p), ContactKind::Bounds);
    if ((scope & kScopeNet) && description_.cage)
    {
        if (netDeforms_)
        {
            const auto [margin, kind] = netMargin(*net_->at(t), p, radius, (scope & kScopeExactNet) != 0);
            result.consider(margin, kind);
        }
        else
        {
            result.consider(cageWallMargin(*description_.cage, p, radius), ContactKind::NetWall);
            result.consider(cageBottomMargin(*description_.cage, p, radius), ContactKind::NetBottom);
        }
    }
    if ((scope & kScopeStatic) && !description_.obstacles.empty())
    {
        fcl::CollisionObjectd query = makeRegionQuery({p, p});
        PointDistanceData data{&broadPhase_->shapes, ContactKind::StaticObstacle, p, radius, &result};
        broadPhase_->manager.distance(&query, &data, pointDistanceCallback);
    }
    if ((scope & kScopeStatic) && !description_.mapBoxes.empty())
    {
        fcl::CollisionObjectd query = makeRegionQuery({p, p});
        PointDistanceData data{&mapBroadPhase_->shapes, ContactKind::MapCell, p, radius, &result};
        mapBroadPhase_->manager.distance(&query, &data, pointDistanceCallback);
    }
    if (scope & kScopeStatic)
    {
        for (std::size_t i = 0; i < description_.meshes.size(); ++i)
        {
            const MeshShape &mesh = *description_.meshes[i].shape;
            if (boxDistance(mesh.bounds(), p) - radius >= result.clearance)
                continue;
            result.consider(mesh.signedDistance(p) - radius, ContactKind::Mesh, static_cast<int>(i));
        }
    }
    return result;
}

ClearanceResult World::clearance(const Vec3 &p, double radius, double t, unsigned scope) const
{
    ClearanceResult result = staticWorldClearance(p, radius, scope, t);
    if (scope & kScopeMoving)
    {
        for (std::size_t j = 0; j < description_.movingObstacles.size(); ++j)
        {
            const Sphere sphere = description_.movingObstacles[j].at(t);
            result.consider(signedDistance(sphere, p) - radius, ContactKind::MovingObstacle, static_cast<int>(j));
        }
    }
    return result;
}

ClearanceResult World::segmentClearance(const Vec3 &a, const Vec3 &b, double radius, unsigned scope, double t,
                                        double enough) const
{
    // Bounds and the rigid net are convex regions: the worst point of a segment is one of its
    // endpoints. A deformed net is not convex: its clearance is sampled along the segment
    // (netSegment below).
    const unsigned convex = netDeforms_ ? scope & ~(kScopeStatic | kScopeNet) : scope & ~kScopeStatic;
    ClearanceResult result = staticWorldClearance(a, radius, convex);
    const ClearanceResult atB = staticWorldClearance(b, radius, convex);
    result.consider(atB.clearance, atB.kind, atB.index);
    if (netDeforms_ && (scope & kScopeNet))
    {
        // Sphere tracing on the net clearance (1-Lipschitz where exact): from a point of
        // clearance c, no point closer than c - level can be below level, the level being the
        // smallest clearance so far less the tolerance, or @p enough when that is less.
        const auto shape = net_->at(t);
        const bool exact = (scope & kScopeExactNet) != 0;
        const double length = (b - a).norm();
        double s = 0.0;
        double best = std::numeric_limits<double>::infinity();
        ContactKind kind = ContactKind::NetWall;
        for (;;)
        {
            const Vec3 p = length > 0.0 ? Vec3(a + (s / length) * (b - a)) : a;
            const auto [c, nearest] = netMargin(*shape, p, radius, exact);
            if (c < best)
            {
                best = c;
                kind = nearest;
            }
            if (s >= length)
                break;
            const double level = std::min(best - kNetTraceTolerance, enough);
            s = std::min(length, s + std::max(kNetTraceTolerance, c - level));
        }
        result.consider(std::min(best - kNetTraceTolerance, enough), kind);
    }
    if ((scope & kScopeStatic) && !description_.obstacles.empty())
    {
        fcl::CollisionObjectd query = makeRegionQuery(Aabb::fromPoints(a, b));
        SegmentDistanceData data{&broadPhase_->shapes, ContactKind::StaticObstacle, a, b, radius, &result};
        broadPhase_->manager.distance(&query, &data, segmentDistanceCallback);
    }
    if ((scope & kScopeStatic) && !description_.mapBoxes.empty())
    {
        fcl::CollisionObjectd query = makeRegionQuery(Aabb::fromPoints(a, b));
        SegmentDistanceData data{&mapBroadPhase_->shapes, ContactKind::MapCell, a, b, radius, &result};
        mapBroadPhase_->manager.distance(&query, &data, segmentDistanceCallback);
    }
    if (scope & kScopeStatic)
    {
        const Aabb span = Aabb::fromPoints(a, b);
        for (std::size_t i = 0; i < description_.meshes.size(); ++i)
        {
            const MeshShape &mesh = *description_.meshes[i].shape;
            if (boxBoxDistance(mesh.bounds(), span) - radius >= result.clearance)
                continue;
            result.consider(mesh.segmentDistance(a, b) - radius, ContactKind::Mesh, static_cast<int>(i));
        }
    }
    return result;
}

bool World::segmentIsFree(const Vec3 &a, const Vec3 &b, double radius, double margin) const
{
    for (const Vec3 *p : {&a, &b})
    {
        if (staticWorldClearance(*p, radius, kScopeBounds | kScopeNet).clearance < margin)
            return false;
    }
    if (netDeforms_)
    {
        // Sphere tracing (the net clearance is 1-Lipschitz where exact): from a point with
        // clearance c >= margin every point closer than c - margin is free too.
        const auto shape = net_->at(0.0);
        const double length = (b - a).norm();
        for (double s = 0.0; s < length;)
        {
            const Vec3 p = a + (s / length) * (b - a);
            const double c = netMargin(*shape, p, radius, false).first - margin;
            if (c < kNetTraceTolerance)
                return false;
            s += c;
        }
    }
    if (!hasStaticObstacles())
        return true;
    const Aabb reach = Aabb::fromPoints(a, b).inflated(radius + margin);
    std::vector<int> candidates;
    for (BroadPhase *phase : {broadPhase_.get(), mapBroadPhase_.get()})
    {
        phase->near(reach, candidates);
        for (const int index : candidates)
        {
            if (segmentDistance(phase->shapes[static_cast<std::size_t>(index)], a, b) - radius < margin)
                return false;
        }
    }
    for (const MeshObstacle &mesh : description_.meshes)
    {
        if (mesh.shape->bounds().intersects(reach) && mesh.shape->segmentDistance(a, b) - radius < margin)
            return false;
    }
    return true;
}

bool World::pathIsFree(const std::vector<Vec3> &path, double radius, double margin) const
{
    if (path.size() == 1)
        return segmentIsFree(path.front(), path.front(), radius, margin);
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
    {
        if (!segmentIsFree(path[i], path[i + 1], radius, margin))
            return false;
    }
    return true;
}

void World::staticObstaclesNear(const Aabb &region, std::vector<int> &indices) const
{
    broadPhase_->near(region, indices);
}

void World::coverBoxesNear(const Aabb &region, std::vector<int> &indices) const
{
    coverBroadPhase_->near(region, indices);
}

void World::movingObstaclesNear(const Aabb &region, double t0, double t1, std::vector<int> &indices) const
{
    indices.clear();
    const auto &obstacles = description_.movingObstacles;
    if (obstacles.empty())
        return;
    if (t1 < t0)
        std::swap(t0, t1);
    std::vector<int> candidates;
    {
        std::lock_guard<std::mutex> lock(movingIndex_->mutex);
        if (!(t0 >= movingIndex_->windowStart && t1 <= movingIndex_->windowEnd))
            movingIndex_->rebuild(obstacles, t0, t1);
        fcl::CollisionObjectd query = makeRegionQuery(region);
        movingIndex_->manager.collide(&query, &candidates, collectCandidates);
    }
    for (const int j : candidates)
    {
        const auto &obstacle = obstacles[static_cast<std::size_t>(j)];
        if (obstacle.motion.sweptBounds(t0, t1).inflated(obstacle.radius).intersects(region))
            indices.push_back(j);
    }
    std::sort(indices.begin(), indices.end());
}

} // namespace auvplan::environment
