#pragma once
/**
 * @file Coverage.h
 * @brief Net inspection coverage (issue 17): the net's patches, a camera that sees them, the
 *        sweep that covers them, and the record of what was seen.
 *
 * The wall is cut into patches on a regular grid of azimuth x depth on the *undeformed* net,
 * as net.csv names its points: a patch is a piece of netting, and it moves with the net
 * (NetShape::wallPoint). A camera frame counts for a patch when the patch lies in the field of
 * view and the camera's range, its standoff (the camera's distance to the patch's tangent
 * plane) is within the band around the wanted standoff, and the angle between the line of
 * sight and the net's normal is at most max_incidence_deg; and nothing lies on the line of
 * sight (the caller's occlusion test: obstacles, other vehicles, fish).
 *
 * Written by hand: no Debian package plans coverage of a deforming surface.
 */

#include "environment/Geometry.h"
#include "environment/Net.h"

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace auvplan::coverage
{
using environment::Vec3;

/** @brief Clearance a sweep point keeps beyond the planner's safety margin (m): room for the
 *         dynamic NMPC's tracking margin (0.15 m) and the NLP's chord allowance, so that the
 *         NMPC can hold it. */
inline constexpr double kSweepClearance = 0.25;

/** @brief The largest number of patches a scenario may ask for (wall and bottom). */
inline constexpr double kMaxPatches = 2e6;

/** @brief The sweep's shape (`planner.coverage.pattern`, auvplan extension). */
enum class Pattern
{
    Lawnmower, ///< boustrophedon on the net as believed: vertical passes at the standoff, joined along the wall
    Circles,   ///< the naive plan: horizontal circles at fixed depths on the rigid cylinder, R - standoff
};

/** @brief "lawnmower", "circles". */
const char *toString(Pattern pattern);

/** @brief `planner.coverage`: what to cover and with which camera. */
struct CoverageSpec
{
    double standoff{1.5};          ///< m from the (deformed) net to the camera
    double speed{0.25};            ///< m/s along the sweep (the vehicle's speed is capped to it there)
    double fovHorizontalDeg{60.0}; ///< camera_fov_deg[0]
    double fovVerticalDeg{45.0};   ///< camera_fov_deg[1]
    double maxIncidenceDeg{30.0};  ///< a view counts only this close to the net normal
    double depthMin{1.0};          ///< depth[0]: the band of net to cover (m, on the undeformed net)
    double depthMax{15.0};         ///< depth[1]
    // auvplan extensions (documented in docs/coverage.md).
    double standoffTolerance{0.5}; ///< m: the standoff band is standoff +- this
    double overlap{0.2};           ///< share of the footprint neighbouring passes overlap, in [0, 0.9]
    double cameraRange{4.0};       ///< m: nothing farther is seen (water clarity)
    double patchSize{0.5};         ///< m: the patches' nominal side on the undeformed net
    double target{0.95};           ///< fraction of the band's area the run must cover to succeed
    double frameRateHz{2.0};       ///< camera frames per second that are evaluated
    Pattern pattern{Pattern::Lawnmower};
    bool bottom{false}; ///< the net's bottom too: patches on it, and arcs over it after the wall

    /** @brief Empty when valid, else what is wrong (key: message). */
    std::string validate() const;

    /** @brief The footprint's half-angles that count: the field of view's, within the incidence limit (rad). */
    double halfAngleHorizontal() const;
    double halfAngleVertical() const;
};

/**
 * @brief The patch grid on the undeformed wall between the band's depths (indices 0 ..
 *        wallSize() - 1), and with CoverageSpec::bottom the undeformed bottom disk (wallSize()
 *        .. size() - 1): rings every about patch_size, each cut into cells about patch_size wide,
 *        so that every patch has about the same area.
 */
class PatchGrid
{
public:
    PatchGrid(const environment::Cage &cage, const CoverageSpec &spec);

    int azimuths() const { return azimuths_; }
    int rows() const { return rows_; }
    int wallSize() const { return azimuths_ * rows_; }
    int size() const { return wallSize() + static_cast<int>(bottomAzimuth_.size()); }
    int bottomSize() const { return static_cast<int>(bottomAzimuth_.size()); }
    bool isBottom(int k) const { return k >= wallSize(); }
    double azimuthStep() const { return azimuthStep_; } ///< rad
    double depthStep() const { return depthStep_; }     ///< m
    int index(int i, int j) const { return j * azimuths_ + i; }
    double azimuth(int k) const; ///< rad in [0, 2 pi), the patch's centre
    double depth(int k) const;   ///< m, the patch's centre on the undeformed net (the cage depth on the bottom)
    double radius(int k) const;  ///< m from the axis: the cage radius on the wall, the ring's on the bottom
    const environment::Cage &cage() const { return cage_; }

private:
    environment::Cage cage_;
    double depthMin_{0.0};
    int azimuths_{0};
    int rows_{0};
    double azimuthStep_{0.0};
    double depthStep_{0.0};
    std::vector<double> bottomAzimuth_;
    std::vector<double> bottomRadius_;
};

/** @brief Where a camera is and where it looks. */
struct CameraPose
{
    Vec3 position{Vec3::Zero()};
    Vec3 axis{1.0, 0.0, 0.0}; ///< unit optical axis
};

/** @brief How one patch looks from one camera pose (geometry only). */
struct PatchView
{
    bool counts{false};                                         ///< in the field of view, range, band and incidence
    bool inFrame{false};                                        ///< in the field of view and range, whatever the band
    double standoff{std::numeric_limits<double>::quiet_NaN()};  ///< m to the patch's tangent plane
    double incidence{std::numeric_limits<double>::quiet_NaN()}; ///< rad between the line of sight and the normal
};

/** @brief The view of the net point @p point with inward normal @p inward from @p camera. */
PatchView viewOf(const CameraPose &camera, const Vec3 &point, const Vec3 &inward, const CoverageSpec &spec);

/**
 * @brief The camera of a vehicle at @p p facing the net @p net: horizontal, along the
 *        net's outward normal at the vehicle's azimuth and depth (an inspection ROV yaws to face
 *        the net), tilted down by @p tilt (rad; a sweep point raised off the net bottom looks
 *        down at its aim).
 */
CameraPose facingNet(const environment::NetShape &net, const Vec3 &p, double tilt = 0.0);

/** @brief Why a patch was not seen (coverage_gaps.csv "reason"). */
enum class Gap
{
    None,       ///< seen
    Obstacle,   ///< "obstacle": in view, but an obstacle or a vehicle was in the line of sight
    Fish,       ///< "fish": in view, but fish were in the line of sight
    OutOfReach, ///< "out_of_reach": no position of the sweep the vehicles may be at sees it
    NotViewed,  ///< "not_viewed": the sweep would have seen it, the vehicles did not (off track, time)
};

/** @brief "obstacle", "fish", "out_of_reach", "not_viewed" ("" for None). */
const char *toString(Gap gap);

/** @brief What blocks a line of sight (Gap::None when nothing does). */
using Occlusion = std::function<Gap(const Vec3 &from, const Vec3 &to)>;

/** @brief What is known of one patch. */
struct PatchRecord
{
    double firstSeen{std::numeric_limits<double>::quiet_NaN()};
    double bestStandoff{std::numeric_limits<double>::quiet_NaN()}; ///< the counted view's closest to the standoff
    double bestIncidence{std::numeric_limits<double>::quiet_NaN()};
    int blockedByObstacle{0}; ///< frames it would have counted in, with an obstacle in the way
    int blockedByFish{0};
    bool planned{false}; ///< some pose of the sweep sees it (on the net as believed)

    bool seen() const { return firstSeen == firstSeen; }
};

/** @brief The coverage of the band over a run. */
class CoverageMap
{
public:
    CoverageMap(PatchGrid grid, CoverageSpec spec);

    /** @brief One camera frame at time @p t against the true net @p truth. */
    void observe(double t, const CameraPose &camera, const environment::NetShape &truth, const Occlusion &occlusion);
    /** @brief A pose of the planned sweep, on the net as believed: what it would see is reachable. */
    void plan(const CameraPose &camera, const environment::NetShape &belief);

    const PatchGrid &grid() const { return grid_; }
    const CoverageSpec &spec() const { return spec_; }
    const std::vector<PatchRecord> &patches() const { return patches_; }
    int seen() const { return seen_; }
    double fraction() const { return grid_.size() > 0 ? static_cast<double>(seen_) / grid_.size() : 0.0; }
    std::optional<double> targetTime() const { return targetTime_; } ///< when the fraction first reached the target
    Gap gap(int k) const;

private:
    /// Calls @p f(k, view) for every patch near @p camera that is in its frame.
    template <class F> void forPatchesInFrame(const CameraPose &camera, const environment::NetShape &net, F &&f) const;

    PatchGrid grid_;
    CoverageSpec spec_;
    std::vector<PatchRecord> patches_;
    int seen_{0};
    std::optional<double> targetTime_;
};

/** @brief The azimuth sector [from, to) one vehicle sweeps (rad, to > from). */
struct Sector
{
    double from{0.0};
    double to{2.0 * 3.14159265358979323846};
};

/** @brief Vehicle @p index of @p count: the fixed sector assignment (equal sectors from azimuth 0). */
Sector sectorOf(int index, int count);

/** @brief One point of a sweep: where the vehicle goes and the net point it looks at. */
struct SweepPoint
{
    Vec3 position{Vec3::Zero()};
    Vec3 aim{Vec3::Zero()}; ///< the net point it looks at (the camera tilts to it: tiltTowards())
    double azimuth{0.0};    ///< rad, of the net point aimed at
    double depth{0.0};      ///< m, on the undeformed net
    bool onBottom{false};   ///< over the bottom (looking down), not along the wall
};

/** @brief The camera tilt (rad, positive down) that looks from sweep point @p p at its aim. */
double tiltTowards(const SweepPoint &p);

/**
 * @brief The sweep of @p sector on the net @p belief (what the vehicle believes), in order,
 *        from the sector's end nearer @p start: runs of points a vehicle may be at, every
 *        `spacing` m or less apart, each run free to fly straight (@p admissible and
 *        @p segmentFree); a point the vehicle may not be at (next to the net bottom) is raised
 *        by up to standoff x tan(max_incidence), in 0.1 m steps, the camera tilted down to its aim;
 *        where that does not help the sweep is cut and the next run starts where it can again
 *        (the caller links the runs).
 */
std::vector<std::vector<SweepPoint>> planSweep(const environment::NetShape &belief, const CoverageSpec &spec,
                                               const Sector &sector, const Vec3 &start,
                                               const std::function<bool(const Vec3 &)> &admissible,
                                               const std::function<bool(const Vec3 &, const Vec3 &)> &segmentFree,
                                               double spacing = 0.5);

} // namespace auvplan::coverage
