#pragma once
/**
 * @file Net.h
 * @brief The net of a gravity cage under current (`world.cage.net` of the contract): a
 *        quasi-static model of its displaced shape, and the clearance queries on that shape.
 *
 * The model (docs/net.md has the derivation, the assumptions and the calibration):
 *  - The wall is cut into vertical strips hanging from the floating collar (radius R at the
 *    surface, fixed) down to the bottom ring. Each strip is an inextensible cable of length
 *    `depth` loaded by the netting's hydrodynamic force and held down at its lower end by its
 *    share of the sinker weight (the weight per metre of circumference times its width: a
 *    flexible bottom ring, individual sinkers or a chain, with no bending stiffness).
 *  - The force per square metre of netting is Loland's screen model (1991) at the panel's
 *    inflow angle theta (between the flow and the panel normal):
 *      C_D = 0.04 + (-0.04 + 0.33 Sn + 6.54 Sn^2 - 4.88 Sn^3) cos theta   along the flow,
 *      C_L = (-0.05 Sn + 2.3 Sn^2 - 1.76 Sn^3) sin 2 theta               across it,
 *    times rho U^2 / 2, with U the current at the panel's depth (the scenario's profile).
 *    Panels whose outward normal faces downstream are behind the upstream ones and see the
 *    reduced flow r U, r = 1 - 0.46 C_D(0) (Loland; Gao et al. 2024 use r = 0.8).
 *  - Each strip is integrated from the ring upwards: the tension above a segment holds the
 *    weight and every load below it, the segment lies along that tension, and its load is
 *    evaluated at that orientation (predictor-corrector per segment).
 *  - The bottom is the taut fan from the ring's centroid (at the ring's mean depth) to the
 *    ring; it carries the parallel-inflow drag 0.04 on its area.
 * In still water every strip hangs straight down: the shape is the rigid cylinder, and the
 * queries are exactly the rigid cage's (cageWallMargin(), cageBottomMargin()).
 *
 * Queries go through tables built once per shape: the wall as its radius around the cage
 * axis on a grid of azimuth x depth (where each ray meets the section of the strip mesh),
 * the bottom as its depth on a grid of azimuth x radius (on the fan's triangles). The wall
 * clearance is the radial gap over the gradient norm of (R(theta, z) - rho), the first-order
 * distance to the surface (exact for a cylinder and for planes), the bottom likewise.
 * Written by hand: no Debian package models net cages (FhSim and the FE packages are not
 * packaged).
 */

#include "environment/Geometry.h"

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace auvplan::environment
{
/** @brief Loland's drag coefficient of a net panel of solidity @p solidity at inflow angle
 *         @p theta (rad, 0: the flow normal to the panel). */
double lolandDrag(double solidity, double theta);

/** @brief Loland's lift coefficient (across the flow) at inflow angle @p theta. */
double lolandLift(double solidity, double theta);

/** @brief The flow reduction behind a panel, r = 1 - 0.46 C_D(0). */
double netFlowReduction(double solidity);

/** @brief The current a net shape is solved for: a horizontal direction and a speed at the
 *         surface, scaled with depth by @c factor. */
struct NetFlow
{
    Eigen::Vector2d direction{1.0, 0.0};  ///< unit, horizontal (NED x, y)
    double speed{0.0};                    ///< m/s at the surface, >= 0
    std::function<double(double)> factor; ///< f(depth); empty: 1 everywhere
};

/**
 * @brief The full-scale calibration (`world.cage.net.calibration: full_scale`, docs/net.md).
 *
 * Full-scale gravity cages lose about 20 % of their volume at 0.13 m/s and 40 % at 0.35 m/s
 * (Lader et al. 2008), about 40 % above 0.5 m/s (Klebert et al. 2014). The model's loads alone
 * (`mechanical`) give 1.2, 15.7 and 32 % on the reference cage. Calibrated, the loads are scaled
 * by the factor k with which the model loses L(Q) = L_inf (1 - exp(-Q / Q0)): Q is netLoadRatio(),
 * L_inf = kFullScaleMaxLoss, and Q0 makes the reference cage (157 m circumference, 15 m deep,
 * Sn 0.25, 40 kN) lose 20 % at 0.13 m/s. The shape is the model's; only its size is calibrated.
 */
inline constexpr double kFullScaleMaxLoss = 0.40;

/** @brief Calibrated, no strip comes nearer the axis (along its own azimuth) than this share of
 *         the radius: where the curve's loss would take it past, the loads are scaled less. */
inline constexpr double kFullScaleNarrowest = 0.5;

/** @brief Q: the drag on the undeformed wall's projected area (2 R x depth) at normal inflow
 *         (Loland's C_D(Sn, 0), the flow's speed and profile) over the sinker weight. */
double netLoadRatio(const Cage &cage, const NetFlow &flow);

/** @brief Q0 of the full-scale calibration (the reference cage's Q at 0.13 m/s over ln 2). */
double fullScaleLoadRatioScale();

/** @brief The full-scale cages' volume loss at load ratio @p loadRatio: L_inf (1 - exp(-Q / Q0)). */
double fullScaleVolumeLoss(double loadRatio);

/** @brief Resolution of the model and of its query tables. */
struct NetModelOptions
{
    int strips{72};              ///< vertical strips around the wall (5 degrees each)
    int segments{60};            ///< cable segments per strip
    int tableAngles{180};        ///< azimuths of the query tables (2 degrees)
    double tableDepthStep{0.5};  ///< m between the wall table's rows
    double tableRadialStep{0.5}; ///< m between the bottom table's columns
};

/** @brief A cylinder (or a cone, with a slope) that lies inside the net over a region: what the NLP keeps to. */
struct LocalCage
{
    Eigen::Vector2d center{Eigen::Vector2d::Zero()};
    double radius{0.0}; ///< the net is at least radius + slope (z - depth) from center (horizontally) over the region
    double bottom{0.0}; ///< the net bottom is at least this deep over the region
    double slope{0.0};  ///< dR/dz of the cone's wall (0: a cylinder)
    double depth{0.0};  ///< z where the wall's radius is `radius`
};

struct NetMeshIndex; // FCL's BVH over a shape's strip mesh (Net.cpp)

/** @brief One shape of the net. Immutable; queries are thread-safe. */
class NetShape
{
public:
    /** @brief The rigid cylinder of @p cage (still water). */
    static std::shared_ptr<const NetShape> rigid(const Cage &cage, const NetModelOptions &options = {});

    /** @brief The shape of @p cage's net (`cage.net` must be set) in the current @p flow:
     *         with `calibration: full_scale` the loads scaled so that the volume loss is
     *         fullScaleVolumeLoss() within 0.01 % of itself (a root of the loss in ln k, some 4-8
     *         solves of the strips; the best one after 30 steps) unless that takes a strip nearer the axis than
     *         kFullScaleNarrowest of the radius (then the largest load that does not:
     *         calibrationLimited()); with `mechanical` the model's loads as they are.
     *
     *         @p limited, a limited shape of the same cage, direction and profile at another speed:
     *         where the curve asks at least its loss, the limit binds here too, at the same load
     *         k U^2 (the search for it does not depend on the speed), so that shape is the answer
     *         and is given back without a solve (a cache's shortcut for gusts; within the limit's
     *         bisection tolerance of what a solve gives). */
    static std::shared_ptr<const NetShape> solve(const Cage &cage, const NetFlow &flow,
                                                 const NetModelOptions &options = {},
                                                 const std::shared_ptr<const NetShape> &limited = nullptr);

    /** @brief The factor the loads were scaled by (1: mechanical, rigid or still water; an
     *         envelope: the largest of its shapes'). */
    double loadFactor() const { return loadFactor_; }

    /** @brief Calibrated, and the loss is less than the curve's: kFullScaleNarrowest held it (an
     *         envelope: one of its shapes). */
    bool calibrationLimited() const { return calibrationLimited_; }

    /** @brief The smallest distance of a wall node from the axis along its own strip's outward
     *         azimuth, as a share of the radius (negative: past the axis; 1 when rigid). */
    double narrowestShare() const;

    /**
     * @brief The region inside every one of @p shapes (all of one cage and options): the
     *        smallest wall radius and the shallowest bottom at every table point. What a
     *        planner keeps to when it knows the net takes one of these shapes but not which.
     *        It has tables only (no strips, no volume).
     */
    static std::shared_ptr<const NetShape> envelope(const std::vector<std::shared_ptr<const NetShape>> &shapes);

    /** @brief True when the shape is the rigid cylinder. */
    bool isRigid() const { return rigid_; }

    /** @brief Like cageWallMargin(): the first-order distance from the vehicle surface to the
     *         wall minus the net clearance (negative outside or too close). */
    double wallMargin(const Vec3 &p, double vehicleRadius) const;

    /** @brief Like cageBottomMargin(), on the displaced bottom. */
    double bottomMargin(const Vec3 &p, double vehicleRadius) const;

    /** @brief The exact distance from a point to the net and whether the bottom is nearest. */
    struct SurfaceDistance
    {
        double distance{0.0}; ///< m, >= 0
        bool bottom{false};   ///< the nearest triangle is the bottom's fan, not the wall
    };

    /**
     * @brief The exact distance from @p p to the net's surface as its nodes make it: the wall's
     *        strip mesh (two triangles per cell between neighbouring strips, the mesh volume()
     *        integrates) and the bottom's fan from its centre to the ring; for an envelope (it
     *        keeps no strips), the surface of its tables (two triangles per table cell of the wall
     *        and of the bottom). FCL's BVH (OBBRSS) over those triangles, built on first use
     *        (thread-safe). Empty for the rigid net, whose margins are exact.
     *
     *        wallMargin() and bottomMargin() are first-order: exact for a cylinder and planes, but
     *        where a strongly deformed wall curves towards the point (the side walls' lower part,
     *        which the strips sweep downstream) they may say up to several decimetres more than
     *        this (docs/net.md, "Queries"). The true world measures with this; a planner's plan
     *        check measures its belief with it (World's kScopeExactNet).
     */
    std::optional<SurfaceDistance> surfaceDistance(const Vec3 &p) const;

    /** @brief The wall's radius around the cage axis at azimuth @p theta (rad) and @p depth. */
    double wallRadius(double theta, double depth) const;

    /** @brief The bottom's depth at horizontal point (@p x, @p y). */
    double bottomDepth(double x, double y) const;

    /**
     * @brief A cylinder inside the net over the ball around @p centre of @p radius (infinite:
     *        everywhere): no net point of the ball is closer than LocalCage::radius to its axis
     *        nor shallower than LocalCage::bottom. The axis is the one of a few candidates
     *        (the cage axis and shifts towards and away from the ball) that leaves @p centre
     *        the most room. Sound for the ball: the cylinder's part in the ball holds no net
     *        point and (when it holds @p centre) is inside the net.
     *
     *        With @p maxSlope > 0 the wall may lean: a cone rho <= radius + slope (z - centre.z)
     *        with |slope| <= maxSlope (in steps of 0.05), chosen with the axis to leave @p centre
     *        the most room once the NLP keeps @p keep off it (perpendicular to the cone: keep x
     *        sqrt(1 + slope^2) horizontally). The same argument holds: a cone's part in a ball is
     *        convex. A pushed-in wall leans, and a cylinder under it gives away the room above.
     */
    LocalCage inscribed(const Vec3 &centre, double radius, double maxSlope = 0.0, double keep = 0.0) const;

    /** @brief Volume inside the net (m^3, from the strip mesh; the rigid cylinder's when rigid). */
    double volume() const { return volume_; }

    /** @brief 1 - volume / the rigid cylinder's volume. */
    double volumeLoss() const;

    /**
     * @brief The volume inside the query tables (m^3): what a planner that keeps to this shape
     *        has. Where a section folds, the tables take each ray's first crossing, so this is
     *        at most volume() (an envelope has only this). The wall radius and the bottom depth
     *        integrated on a polar grid of @p angles azimuths and @p step (m) in radius and depth.
     */
    double tableVolume(int angles = 180, double step = 0.25) const;

    /** @brief The farthest the wall gets from the cage axis (m). */
    double maxRadius() const { return maxRadius_; }

    /** @brief Strips and segments of the node grid (0 for an envelope). */
    int strips() const { return strips_; }
    int segments() const { return segments_; }

    /** @brief Node @p k (0: the collar, segments(): the ring) of strip @p j (azimuth 360 j / strips). */
    const Vec3 &wallNode(int j, int k) const
    {
        return nodes_[static_cast<std::size_t>(j) * static_cast<std::size_t>(segments_ + 1) +
                      static_cast<std::size_t>(k)];
    }

    /** @brief A material point of the wall and the net's inward unit normal there. */
    struct WallPoint
    {
        Vec3 position{Vec3::Zero()};
        Vec3 inward{Vec3::Zero()}; ///< unit, towards the cage's inside
    };

    /**
     * @brief Where the piece of wall that hangs at azimuth @p theta (rad) and depth @p s
     *        (m along the strip: the depth it has in still water) is now, and its inward
     *        normal: bilinear between the strips' nodes (periodic in azimuth), the normal from
     *        the cross product of the interpolant's two tangents. For the rigid net, the
     *        cylinder's point and normal exactly. An envelope (which keeps no strips) gives
     *        its surface at azimuth theta and depth s instead. @p s is clamped to [0, depth].
     */
    WallPoint wallPoint(double theta, double s) const;

    /**
     * @brief Where the piece of bottom that lies at azimuth @p theta and radius @p rho in
     *        still water is now, and its inward (upward) normal: on the fan from the bottom's
     *        centre to the ring (bottomNode), bilinear between strips. For the rigid net the
     *        flat disk exactly; an envelope gives its surface at (theta, rho).
     */
    WallPoint bottomPoint(double theta, double rho) const;

    /** @brief The bottom point a fraction @p u (0: the centre, 1: the ring) of the way from the
     *         bottom's centre to strip @p j's ring node. */
    Vec3 bottomNode(int j, double u) const;

    /** @brief The largest distance between corresponding nodes of two shapes of one model. */
    double maxNodeDistance(const NetShape &other) const;

    const Cage &cage() const { return cage_; }

private:
    NetShape() = default;
    /// The strips in @p flow with every load times @p loadFactor, and their volume (no tables).
    static std::shared_ptr<NetShape> solveStrips(const Cage &cage, const NetFlow &flow, const NetModelOptions &options,
                                                 double loadFactor);
    void buildTables();
    void computeVolume();
    /// @p f(a, b, c) for every triangle of the closed strip mesh below the collar (node indices;
    /// nodes_.size() is the bottom's centre): what volume() and surfaceDistance() measure.
    template <class F> void forEachTriangle(F &&f) const;
    /// FCL's BVH over the strip mesh, or over an envelope's tables (surfaceDistance()).
    std::shared_ptr<const NetMeshIndex> buildMeshIndex() const;

    /// A table's bilinear value at a point and its two partial derivatives.
    struct TableSample
    {
        double value{0.0};
        double first{0.0};  ///< wall: dR/dtheta; bottom: dD/drho
        double second{0.0}; ///< wall: dR/dz; bottom: dD/dtheta
    };
    TableSample wallSample(double theta, double depth) const; ///< the wall's radius at azimuth theta, depth
    TableSample bottomSample(double theta, double rho) const; ///< the bottom's depth at azimuth theta, radius rho
    /// The strips on either side of azimuth @p theta and the share of the way to the second.
    std::tuple<int, int, double> stripsAround(double theta) const;

    /// The BVH of surfaceDistance(), built on first use (a copy starts without one).
    struct LazyIndex
    {
        LazyIndex() = default;
        LazyIndex(const LazyIndex &) {}
        LazyIndex &operator=(const LazyIndex &) { return *this; }
        std::once_flag once;
        std::shared_ptr<const NetMeshIndex> index;
    };

    Cage cage_;
    NetModelOptions options_;
    mutable LazyIndex meshIndex_;
    bool rigid_{true};
    double loadFactor_{1.0};
    bool calibrationLimited_{false};
    int strips_{0};
    int segments_{0};
    std::vector<Vec3> nodes_; ///< strips x (segments + 1), NED
    Vec3 bottomCentre_{Vec3::Zero()};
    double volume_{0.0};
    double maxRadius_{0.0};
    // Query tables.
    int angles_{0};
    int rows_{0};                             ///< wall rows at depth k * depthStep (the last at cage depth)
    int columns_{0};                          ///< bottom columns at radius m * radialStep
    std::vector<double> wall_;                ///< rows_ x angles_: radius
    std::vector<double> bottom_;              ///< angles_ x columns_: depth
    std::vector<Eigen::Vector2d> directions_; ///< the tables' azimuths as unit vectors
};

} // namespace auvplan::environment
