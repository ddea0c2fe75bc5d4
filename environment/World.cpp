#include "environment/World.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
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
    d->result->consider(surface - d->radius, ContactKind::StaticObstacle, index);
    // Prune with the surface distance of the best obstacle so far (a bound comparable to
    // the AABB distances FCL compares it with).
    distance = std::max(d->result->clearance + d->radius, kPruneFloor);
    return false;
}

struct SegmentDistanceData
{
    const std::vector<StaticShape> *shapes;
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
    d->result->consider(surface - d->radius, ContactKind::StaticObstacle, index);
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
};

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

World::World(WorldDescription description)
  : description_(std::move(description))
  , broadPhase_(std::make_unique<BroadPhase>())
  , movingIndex_(std::make_unique<MovingIndex>())
{
    std::vector<fcl::CollisionObjectd *> raw;
    raw.reserve(description_.obstacles.size());
    for (std::size_t i = 0; i < description_.obstacles.size(); ++i)
    {
        auto object = makeFclObject(description_.obstacles[i]);
        object->setUserData(toUserData(static_cast<int>(i)));
        raw.push_back(object.get());
        broadPhase_->objects.push_back(std::move(object));
    }
    broadPhase_->manager.registerObjects(raw);
    broadPhase_->manager.setup();
    for (const auto &obstacle : description_.movingObstacles)
        maxMovingRadius_ = std::max(maxMovingRadius_, obstacle.radius);
}

World::~World() = default;

WorldPtr World::create(WorldDescription description)
{
    return std::make_shared<const World>(std::move(description));
}

ClearanceResult World::staticWorldClearance(const Vec3 &p, double radius, unsigned scope) const
{
    ClearanceResult result;
    if (scope & kScopeBounds)
        result.consider(boundsMargin(description_.bounds, p), ContactKind::Bounds);
    if ((scope & kScopeNet) && description_.cage)
    {
        result.consider(cageWallMargin(*description_.cage, p, radius), ContactKind::NetWall);
        result.consider(cageBottomMargin(*description_.cage, p, radius), ContactKind::NetBottom);
    }
    if ((scope & kScopeStatic) && !description_.obstacles.empty())
    {
        fcl::CollisionObjectd query = makeRegionQuery({p, p});
        PointDistanceData data{&description_.obstacles, p, radius, &result};
        broadPhase_->manager.distance(&query, &data, pointDistanceCallback);
    }
    return result;
}

ClearanceResult World::clearance(const Vec3 &p, double radius, double t, unsigned scope) const
{
    ClearanceResult result = staticWorldClearance(p, radius, scope);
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

ClearanceResult World::segmentClearance(const Vec3 &a, const Vec3 &b, double radius, unsigned scope) const
{
    // Bounds, net wall and net bottom are convex regions: the worst point of a segment
    // is one of its endpoints.
    ClearanceResult result = staticWorldClearance(a, radius, scope & ~kScopeStatic);
    const ClearanceResult atB = staticWorldClearance(b, radius, scope & ~kScopeStatic);
    result.consider(atB.clearance, atB.kind, atB.index);
    if ((scope & kScopeStatic) && !description_.obstacles.empty())
    {
        fcl::CollisionObjectd query = makeRegionQuery(Aabb::fromPoints(a, b));
        SegmentDistanceData data{&description_.obstacles, a, b, radius, &result};
        broadPhase_->manager.distance(&query, &data, segmentDistanceCallback);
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
    if (description_.obstacles.empty())
        return true;
    std::vector<int> candidates;
    staticObstaclesNear(Aabb::fromPoints(a, b).inflated(radius + margin), candidates);
    for (const int index : candidates)
    {
        if (segmentDistance(description_.obstacles[static_cast<std::size_t>(index)], a, b) - radius < margin)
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
    indices.clear();
    if (description_.obstacles.empty())
        return;
    fcl::CollisionObjectd query = makeRegionQuery(region);
    broadPhase_->manager.collide(&query, &indices, collectCandidates);
    std::sort(indices.begin(), indices.end());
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
