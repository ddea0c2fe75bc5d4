#pragma once
/**
 * @file World.h
 * @brief The world model: workspace bounds, the fish-cage net, static and moving
 *        obstacles, points of interest, and the clearance queries planners need.
 *
 * Clearance conventions (all for a vehicle, a sphere of radius r):
 *  - obstacle: distance between the vehicle centre and the obstacle surface minus r;
 *  - net wall / net bottom: gap between vehicle surface and net minus netClearance;
 *  - bounds: distance of the vehicle centre to the nearest bounds face (the centre
 *    stays inside the bounds).
 * Each is negative in violation. A query returns the smallest over its scope.
 *
 * Static geometry sits in an FCL dynamic AABB tree (broad phase); exact distances come
 * from the closed forms of Geometry.h. Mesh obstacles (MeshShape.h) answer through their own
 * BVH; an OctoMap's occupied cells come as boxes (mapBoxes) in a tree of their own. Moving obstacles are indexed by the
 * boxes they sweep over a time window, so that culling stays cheap with thousands of them. A World is immutable once
 * built and safe to query from several threads.
 */

#include "environment/Current.h"
#include "environment/Geometry.h"
#include "environment/MeshShape.h"
#include "environment/MotionModel.h"
#include "environment/Net.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace auvplan::environment
{
/** @brief What a clearance value was measured against. */
enum class ContactKind : std::uint8_t
{
    None,           ///< nothing in scope (clearance is +infinity)
    Bounds,         ///< a face of the workspace bounds
    NetWall,        ///< the cage net wall
    NetBottom,      ///< the cage net bottom
    StaticObstacle, ///< world.obstacles[index]
    MovingObstacle, ///< world.moving_obstacles[index]
    Mesh,           ///< world.meshes[index]
    MapCell,        ///< box index of world.octomap's occupied cells (WorldDescription::mapBoxes)
};

/** @brief Human-readable name of a contact kind ("static obstacle", "net wall", ...). */
const char *toString(ContactKind kind);

/** @brief Bit flags choosing what a query measures against. */
enum QueryScope : unsigned
{
    kScopeBounds = 1u << 0,
    kScopeNet = 1u << 1,
    kScopeStatic = 1u << 2,
    kScopeMoving = 1u << 3,
    /// With kScopeNet: a belief of a deforming net (an envelope) measured exactly on its tables'
    /// surface (NetShape::surfaceDistance), not first-order: the plan check. The true net is
    /// always measured exactly near its surface.
    kScopeExactNet = 1u << 4,
    kScopeStaticWorld = kScopeBounds | kScopeNet | kScopeStatic, ///< everything that does not move
    kScopeObstacles = kScopeNet | kScopeStatic | kScopeMoving,   ///< what a vehicle can hit
    kScopeAll = kScopeStaticWorld | kScopeMoving,
};

/** @brief Result of a clearance query: the smallest clearance and what it came from. */
struct ClearanceResult
{
    double clearance{std::numeric_limits<double>::infinity()};
    ContactKind kind{ContactKind::None};
    int index{-1}; ///< obstacle index for StaticObstacle / MovingObstacle, else -1

    /** @brief Keep the smaller of this and (value, kind, index). */
    void consider(double value, ContactKind contactKind, int contactIndex = -1)
    {
        if (value < clearance)
        {
            clearance = value;
            kind = contactKind;
            index = contactIndex;
        }
    }
    /** @brief A human-readable description, e.g. "0.42 m to static obstacle 3". */
    std::string describe() const;
};

/**
 * @brief Which net a world's queries see when the net deforms.
 *  - Truth: the shape the model gives for the current at the query's time (its speed
 *    rounded to 1 mm/s); the queries without a time take t = 0. The independent check's.
 *  - Envelope: the region inside every shape of a range of current speeds, sampled
 *    (NetShape::envelope()), time-independent: what a planner keeps to. The range is
 *    WorldDescription::netEnvelopeSpeeds when given (a vehicle's belief, from its current
 *    estimate), else every speed the current can take over WorldDescription::netEnvelopeSpanS:
 *    the site's forecast (the tide) plus and minus the random part's clamp (3 sigma), which
 *    contains the truth at every time of the span.
 */
enum class NetView : std::uint8_t
{
    Truth,
    Envelope,
};

/** @brief A range of the current's speed at the surface (m/s along its direction, before the
 *         depth profile; negative: reversed), which a net envelope covers. */
struct NetSpeedRange
{
    double low{0.0};
    double high{0.0};

    bool contains(const NetSpeedRange &other) const { return other.low >= low && other.high <= high; }
    bool operator==(const NetSpeedRange &other) const { return low == other.low && high == other.high; }
};

/** @brief `world.meshes[i]`: a triangle-mesh solid placed in the world frame. */
struct MeshObstacle
{
    std::string file; ///< where it was read from (for messages and the scenario writer)
    Vec3 position{Vec3::Zero()};
    Vec3 rotationDeg{Vec3::Zero()}; ///< roll, pitch, yaw (deg), applied as Rz(yaw) Ry(pitch) Rx(roll)
    double scale{1.0};
    std::shared_ptr<const MeshShape> shape; ///< in the world frame (placed and scaled)
};

/** @brief `world.octomap`: the map file, its threshold, and what it gave. */
struct OctoMapSource
{
    std::string file;
    double occupiedThreshold{0.5};
    std::size_t occupiedCells{0};     ///< the map's occupied leaves (before merging)
    std::size_t cellsAtResolution{0}; ///< the same volume in cells of the finest size
    double resolution{0.0};           ///< the map's finest cell size (m)
};

/** @brief Everything that makes up a world, as plain data. */
struct WorldDescription
{
    Aabb bounds;
    std::optional<Cage> cage;
    std::vector<StaticShape> obstacles;
    /** `world.meshes`: solids (static obstacles for every query of kScopeStatic). */
    std::vector<MeshObstacle> meshes;
    /** `world.octomap`'s occupied cells, merged into boxes (their union is exactly the
        occupied cells; static obstacles for every query of kScopeStatic). */
    std::vector<Box> mapBoxes;
    std::optional<OctoMapSource> octomap;
    std::vector<MovingObstacle> movingObstacles;
    std::vector<Vec3> pointsOfInterest;
    /** `world.current` (Current.h); absent: still water. It acts on dynamic vehicle models
        through the velocity relative to the water; a kinematic vehicle flies its plan exactly. */
    std::optional<CurrentSpec> current;
    /** What the net queries measure against when the cage's net deforms (`world.cage.net` and a
        current): the truth at each time, or the envelope planners keep to. */
    NetView netView{NetView::Truth};
    /** For NetView::Envelope without netEnvelopeSpeeds: the span of time (s from 0) whose
        currents the envelope covers. */
    double netEnvelopeSpanS{3600.0};
    /** For NetView::Envelope: the speeds whose shapes the envelope covers, on a 0.005 m/s grid
        from the grid point at or below low to the one at or above high (envelopeGrid()); absent:
        the forecast over netEnvelopeSpanS and the gusts' clamp, every 0.01 m/s. */
    std::optional<NetSpeedRange> netEnvelopeSpeeds;
};

class World;
/** @brief Worlds are shared between planners, vehicles and the simulation. */
using WorldPtr = std::shared_ptr<const World>;

/** @brief The world model with its collision queries. Not copyable; share a WorldPtr. */
class World
{
public:
    /** @brief Build the world and its broad phase. Geometry must already be valid. */
    explicit World(WorldDescription description);
    ~World();
    World(const World &) = delete;
    World &operator=(const World &) = delete;

    /** @brief Convenience: build and share. */
    static WorldPtr create(WorldDescription description);

    const Aabb &bounds() const { return description_.bounds; }
    const std::optional<Cage> &cage() const { return description_.cage; }
    const std::vector<StaticShape> &obstacles() const { return description_.obstacles; }
    const std::vector<MeshObstacle> &meshes() const { return description_.meshes; }
    const std::vector<Box> &mapBoxes() const { return description_.mapBoxes; }
    /** @brief True when there is any static obstacle: a shape, a mesh or an occupied map cell. */
    bool hasStaticObstacles() const
    {
        return !description_.obstacles.empty() || !description_.meshes.empty() || !description_.mapBoxes.empty();
    }
    const std::vector<MovingObstacle> &movingObstacles() const { return description_.movingObstacles; }
    const std::vector<Vec3> &pointsOfInterest() const { return description_.pointsOfInterest; }
    const WorldDescription &description() const { return description_; }

    /**
     * @brief Smallest clearance of a vehicle of radius @p radius centred at @p p at time @p t.
     *
     * The static part goes through the broad phase (nearest-obstacle search). Moving
     * obstacles (kScopeMoving) are taken at time @p t.
     */
    ClearanceResult clearance(const Vec3 &p, double radius, double t = 0.0, unsigned scope = kScopeStaticWorld) const;

    /**
     * @brief Exact smallest clearance along the segment [a, b] for static geometry
     *        (swept sphere against spheres, boxes, the net and the bounds).
     *
     * Moving obstacles are not in scope here (they need time); see clearance(). A deforming
     * net is taken at time @p t (NetView::Truth). Along a deforming net the clearance is
     * sphere-traced; once it is known to stay at least @p enough, the tracing stops refining
     * it: the net's part of the result is then @p enough (a bound, not the smallest), else the
     * smallest within the tracing tolerance. A check against a threshold passes it (a few
     * queries a segment instead of one a millimetre where the clearance is constant).
     */
    ClearanceResult segmentClearance(const Vec3 &a, const Vec3 &b, double radius, unsigned scope = kScopeStaticWorld,
                                     double t = 0.0, double enough = std::numeric_limits<double>::infinity()) const;

    /**
     * @brief True when every point of [a, b] has static clearance >= @p margin.
     *
     * Exact, with early exit; the motion check of the planners.
     */
    bool segmentIsFree(const Vec3 &a, const Vec3 &b, double radius, double margin = 0.0) const;

    /** @brief True when every segment of the polyline is free (see segmentIsFree()). */
    bool pathIsFree(const std::vector<Vec3> &path, double radius, double margin = 0.0) const;

    /** @brief Indices of static obstacles whose bounding boxes intersect @p region (broad phase). */
    void staticObstaclesNear(const Aabb &region, std::vector<int> &indices) const;

    /**
     * @brief The boxes the NMPC keeps clear of for meshes and the map: every mesh's cover
     *        (MeshShape::cover(), conservative) and the map's boxes (exact), in one list.
     */
    const std::vector<Box> &coverBoxes() const { return coverBoxes_; }
    /** @brief Indices into coverBoxes() of the boxes intersecting @p region (broad phase). */
    void coverBoxesNear(const Aabb &region, std::vector<int> &indices) const;

    /**
     * @brief Indices of moving obstacles whose swept boxes over [t0, t1] intersect @p region.
     */
    void movingObstaclesNear(const Aabb &region, double t0, double t1, std::vector<int> &indices) const;

    /**
     * @brief The net's shape at time @p t as this world sees it (NetView), or null without a
     *        cage. The rigid cylinder when the cage has no `net`, or no current.
     */
    std::shared_ptr<const NetShape> netShape(double t = 0.0) const;

    /**
     * @brief The net as the site's forecast current (its speed and tide at @p t, without the
     *        random gusts) deforms it, whatever the view: what a vehicle that knows the forecast
     *        expects, with its material points (the coverage sweep's). The rigid cylinder when
     *        the net does not deform; nothing without a cage.
     */
    std::shared_ptr<const NetShape> forecastNetShape(double t = 0.0) const;

    /**
     * @brief @p world with its deforming net seen as the envelope of the shapes of @p speeds
     *        (NetView::Envelope with WorldDescription::netEnvelopeSpeeds), everything else the
     *        same. It shares @p world's solved shapes (by speed), so that a vehicle's belief can
     *        be rebuilt without solving the net again for speeds it has seen. @p world itself
     *        when its net does not deform.
     */
    static WorldPtr withNetEnvelope(const WorldPtr &world, const NetSpeedRange &speeds);

    /** @brief The speeds an envelope of @p speeds covers: from the 0.005 m/s grid point at or below
     *         speeds.low to the one at or above speeds.high (WorldDescription::netEnvelopeSpeeds). */
    static NetSpeedRange envelopeGrid(const NetSpeedRange &speeds);

    /** @brief True when the cage's net deforms with the current (`world.cage.net` and a current). */
    bool netDeforms() const { return netDeforms_; }

    /** @brief The largest radius of any moving obstacle (0 when there are none). */
    double maxMovingObstacleRadius() const { return maxMovingRadius_; }

private:
    struct BroadPhase;
    struct MovingIndex;
    struct NetState;
    struct ShapeCache;

    World(WorldDescription description, std::shared_ptr<ShapeCache> shapes);

    ClearanceResult staticWorldClearance(const Vec3 &p, double radius, unsigned scope, double t = 0.0) const;

    WorldDescription description_;
    std::unique_ptr<BroadPhase> broadPhase_;
    std::unique_ptr<BroadPhase> mapBroadPhase_;   ///< mapBoxes
    std::unique_ptr<BroadPhase> coverBroadPhase_; ///< coverBoxes_
    std::vector<Box> coverBoxes_;
    std::unique_ptr<MovingIndex> movingIndex_;
    std::unique_ptr<NetState> net_;
    bool netDeforms_{false};
    double maxMovingRadius_{0.0};
};

} // namespace auvplan::environment
