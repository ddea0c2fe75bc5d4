#include "coverage/Coverage.h"

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace auvplan::coverage
{
namespace
{
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
constexpr double kDegree = kPi / 180.0;
/// m: how far the bottom's pieces may be from their still-water place horizontally, at most,
/// for the camera's search (a 50 m cage at 0.5 m/s moves its ring by about 3 m).
constexpr double kBottomDrift = 6.0;

double wrapAngle(double a)
{
    a = std::fmod(a, kTwoPi);
    return a < 0.0 ? a + kTwoPi : a;
}
} // namespace

const char *toString(Pattern pattern)
{
    return pattern == Pattern::Circles ? "circles" : "lawnmower";
}

const char *toString(Gap gap)
{
    switch (gap)
    {
    case Gap::Obstacle:
        return "obstacle";
    case Gap::Fish:
        return "fish";
    case Gap::OutOfReach:
        return "out_of_reach";
    case Gap::NotViewed:
        return "not_viewed";
    case Gap::None:
        break;
    }
    return "";
}

std::string CoverageSpec::validate() const
{
    const auto bad = [](const char *key, const std::string &why) { return fmt::format("{}: {}", key, why); };
    if (!(standoff > 0.0))
        return bad("standoff", fmt::format("must be > 0, got {}", standoff));
    if (!(speed > 0.0))
        return bad("speed", fmt::format("must be > 0, got {}", speed));
    if (!(fovHorizontalDeg >= 1.0 && fovHorizontalDeg < 180.0) || !(fovVerticalDeg >= 1.0 && fovVerticalDeg < 180.0))
        return bad("camera_fov_deg",
                   fmt::format("both angles must be in [1, 180), got [{}, {}]", fovHorizontalDeg, fovVerticalDeg));
    if (!(maxIncidenceDeg > 0.0 && maxIncidenceDeg < 90.0))
        return bad("max_incidence_deg", fmt::format("must be in (0, 90), got {}", maxIncidenceDeg));
    if (!(depthMin >= 0.0 && depthMax > depthMin))
        return bad("depth",
                   fmt::format("must be [top, bottom] with 0 <= top < bottom, got [{}, {}]", depthMin, depthMax));
    if (!(standoffTolerance > 0.0 && standoffTolerance < standoff))
        return bad("standoff_tolerance",
                   fmt::format("must be > 0 and < the standoff ({}), got {}", standoff, standoffTolerance));
    if (!(overlap >= 0.0 && overlap <= 0.9))
        return bad("overlap", fmt::format("must be in [0, 0.9], got {}", overlap));
    if (!(cameraRange > standoff + standoffTolerance))
        return bad("camera_range", fmt::format("must be > standoff + standoff_tolerance ({}), got {}",
                                               standoff + standoffTolerance, cameraRange));
    if (!(patchSize >= 0.05 && patchSize <= 10.0))
        return bad("patch_size", fmt::format("must be in [0.05, 10] m, got {}", patchSize));
    if (!(target >= 0.0 && target <= 1.0))
        return bad("target", fmt::format("must be in [0, 1], got {}", target));
    if (!(frameRateHz > 0.0 && frameRateHz <= 20.0))
        return bad("frame_rate_hz",
                   fmt::format("must be in (0, 20] (the simulation step is 0.05 s), got {}", frameRateHz));
    return "";
}

double CoverageSpec::halfAngleHorizontal() const
{
    return std::min(0.5 * fovHorizontalDeg, maxIncidenceDeg) * kDegree;
}

double CoverageSpec::halfAngleVertical() const
{
    return std::min(0.5 * fovVerticalDeg, maxIncidenceDeg) * kDegree;
}

PatchGrid::PatchGrid(const environment::Cage &cage, const CoverageSpec &spec)
  : cage_(cage)
  , depthMin_(spec.depthMin)
{
    azimuths_ = std::max(4, static_cast<int>(std::lround(kTwoPi * cage.radius / spec.patchSize)));
    rows_ = std::max(1, static_cast<int>(std::ceil((spec.depthMax - spec.depthMin) / spec.patchSize - 1e-9)));
    azimuthStep_ = kTwoPi / azimuths_;
    depthStep_ = (spec.depthMax - spec.depthMin) / rows_;
    if (spec.bottom)
    {
        const int rings = std::max(1, static_cast<int>(std::lround(cage.radius / spec.patchSize)));
        const double dr = cage.radius / rings;
        for (int j = 0; j < rings; ++j)
        {
            const double r = (j + 0.5) * dr;
            const int cells = std::max(1, static_cast<int>(std::lround(kTwoPi * r / spec.patchSize)));
            for (int i = 0; i < cells; ++i)
            {
                bottomAzimuth_.push_back((i + 0.5) * kTwoPi / cells);
                bottomRadius_.push_back(r);
            }
        }
    }
}

double PatchGrid::radius(int k) const
{
    return isBottom(k) ? bottomRadius_[static_cast<std::size_t>(k - wallSize())] : cage_.radius;
}

double PatchGrid::azimuth(int k) const
{
    if (isBottom(k))
        return bottomAzimuth_[static_cast<std::size_t>(k - wallSize())];
    return (k % azimuths_ + 0.5) * azimuthStep_;
}

double PatchGrid::depth(int k) const
{
    if (isBottom(k))
        return cage_.depth;
    return depthMin_ + (k / azimuths_ + 0.5) * depthStep_;
}

PatchView viewOf(const CameraPose &camera, const Vec3 &point, const Vec3 &inward, const CoverageSpec &spec)
{
    PatchView view;
    const Vec3 r = point - camera.position;
    const double d = r.norm();
    if (d < 1e-9 || d > spec.cameraRange)
        return view;
    const Vec3 &a = camera.axis;
    Vec3 lateral = a.cross(Vec3::UnitZ());
    if (lateral.norm() < 1e-6)
        lateral = a.cross(Vec3::UnitX());
    lateral.normalize();
    const Vec3 vertical = lateral.cross(a);
    const double ahead = r.dot(a);
    if (ahead <= 0.0)
        return view;
    const double horizontal = std::atan2(std::abs(r.dot(lateral)), ahead);
    const double upDown = std::atan2(std::abs(r.dot(vertical)), ahead);
    view.inFrame = horizontal <= 0.5 * spec.fovHorizontalDeg * kDegree && upDown <= 0.5 * spec.fovVerticalDeg * kDegree;
    if (!view.inFrame)
        return view;
    const double cosine = -r.dot(inward) / d; // the inward normal faces the camera
    if (cosine <= 0.0)
    {
        view.inFrame = false; // the net's far side
        return view;
    }
    view.incidence = std::acos(std::min(1.0, cosine));
    view.standoff = d * cosine;
    view.counts = view.incidence <= spec.maxIncidenceDeg * kDegree + 1e-12 &&
                  std::abs(view.standoff - spec.standoff) <= spec.standoffTolerance + 1e-12;
    return view;
}

CameraPose facingNet(const environment::NetShape &net, const Vec3 &p, double tilt)
{
    const environment::Cage &cage = net.cage();
    const double dx = p.x() - cage.center.x();
    const double dy = p.y() - cage.center.y();
    const double azimuth = std::atan2(dy, dx);
    const environment::NetShape::WallPoint wp = net.wallPoint(azimuth, std::clamp(p.z(), 0.0, cage.depth));
    CameraPose camera;
    camera.position = p;
    Vec3 axis(-wp.inward.x(), -wp.inward.y(), 0.0);
    if (axis.norm() < 1e-6)
        axis = Vec3(std::cos(azimuth), std::sin(azimuth), 0.0);
    camera.axis = std::cos(tilt) * axis.normalized() + std::sin(tilt) * Vec3::UnitZ();
    return camera;
}

double tiltTowards(const SweepPoint &p)
{
    const Vec3 d = p.aim - p.position;
    return std::atan2(d.z(), std::hypot(d.x(), d.y()));
}

CoverageMap::CoverageMap(PatchGrid grid, CoverageSpec spec)
  : grid_(std::move(grid))
  , spec_(std::move(spec))
  , patches_(static_cast<std::size_t>(grid_.size()))
{
}

template <class F>
void CoverageMap::forPatchesInFrame(const CameraPose &camera, const environment::NetShape &net, F &&f) const
{
    const environment::Cage &cage = grid_.cage();
    const Vec3 &c = camera.position;
    const double azimuth = wrapAngle(std::atan2(c.y() - cage.center.y(), c.x() - cage.center.x()));
    // The camera sees at most cameraRange: over the wall (radius >= R / 2 where the camera can
    // see it) that is at most this much azimuth either way.
    const double window = std::min(kPi, (spec_.cameraRange + 1.0) / (0.5 * cage.radius));
    const int reach = static_cast<int>(std::ceil(window / grid_.azimuthStep()));
    const int centre = static_cast<int>(std::floor(azimuth / grid_.azimuthStep()));
    const int n = grid_.azimuths();
    const int first = std::max(centre - reach, centre - n / 2);
    const int last = std::min(centre + reach, first + n - 1);
    for (int j = 0; j < grid_.rows(); ++j)
        for (int ii = first; ii <= last; ++ii)
        {
            const int i = ((ii % n) + n) % n;
            const int k = grid_.index(i, j);
            const environment::NetShape::WallPoint wp = net.wallPoint(grid_.azimuth(k), grid_.depth(k));
            const PatchView view = viewOf(camera, wp.position, wp.inward, spec_);
            if (view.inFrame)
                f(k, view, wp.position);
        }
    // The bottom: the patches whose undeformed place is near the camera horizontally (the
    // bottom moves less than kBottomDrift with the current).
    const double near = spec_.cameraRange + kBottomDrift;
    for (int k = grid_.wallSize(); k < grid_.size(); ++k)
    {
        const double a = grid_.azimuth(k);
        const double r = grid_.radius(k);
        const double px = cage.center.x() + r * std::cos(a);
        const double py = cage.center.y() + r * std::sin(a);
        if ((px - c.x()) * (px - c.x()) + (py - c.y()) * (py - c.y()) > near * near)
            continue;
        const environment::NetShape::WallPoint bp = net.bottomPoint(a, r);
        const PatchView view = viewOf(camera, bp.position, bp.inward, spec_);
        if (view.inFrame)
            f(k, view, bp.position);
    }
}

void CoverageMap::observe(double t, const CameraPose &camera, const environment::NetShape &truth,
                          const Occlusion &occlusion)
{
    forPatchesInFrame(camera, truth,
                      [&](int k, const PatchView &view, const Vec3 &point)
                      {
                          if (!view.counts)
                              return;
                          PatchRecord &p = patches_[static_cast<std::size_t>(k)];
                          // The line of sight stops 2 cm short of the net, which is not in its own way.
                          const Vec3 towards = point - camera.position;
                          const Vec3 end = point - 0.02 * towards.normalized();
                          const Gap blocked = occlusion ? occlusion(camera.position, end) : Gap::None;
                          if (blocked == Gap::Obstacle)
                          {
                              ++p.blockedByObstacle;
                              return;
                          }
                          if (blocked == Gap::Fish)
                          {
                              ++p.blockedByFish;
                              return;
                          }
                          if (!p.seen())
                          {
                              p.firstSeen = t;
                              ++seen_;
                          }
                          if (!(std::abs(p.bestStandoff - spec_.standoff) <= std::abs(view.standoff - spec_.standoff)))
                              p.bestStandoff = view.standoff;
                          if (!(p.bestIncidence <= view.incidence))
                              p.bestIncidence = view.incidence;
                      });
    if (!targetTime_ && fraction() >= spec_.target)
        targetTime_ = t;
}

void CoverageMap::plan(const CameraPose &camera, const environment::NetShape &belief)
{
    forPatchesInFrame(camera, belief,
                      [&](int k, const PatchView &view, const Vec3 &)
                      {
                          if (view.counts)
                              patches_[static_cast<std::size_t>(k)].planned = true;
                      });
}

Gap CoverageMap::gap(int k) const
{
    const PatchRecord &p = patches_[static_cast<std::size_t>(k)];
    if (p.seen())
        return Gap::None;
    if (p.blockedByObstacle > 0 || p.blockedByFish > 0)
        return p.blockedByObstacle >= p.blockedByFish ? Gap::Obstacle : Gap::Fish;
    return p.planned ? Gap::NotViewed : Gap::OutOfReach;
}

Sector sectorOf(int index, int count)
{
    count = std::max(1, count);
    return {kTwoPi * index / count, kTwoPi * (index + 1) / count};
}

std::vector<std::vector<SweepPoint>> planSweep(const environment::NetShape &belief, const CoverageSpec &spec,
                                               const Sector &sector, const Vec3 &start,
                                               const std::function<bool(const Vec3 &)> &admissible,
                                               const std::function<bool(const Vec3 &, const Vec3 &)> &segmentFree,
                                               double spacing)
{
    const environment::Cage &cage = belief.cage();
    const double d = spec.standoff;
    const double footprintH = 2.0 * d * std::tan(spec.halfAngleHorizontal());
    const double footprintV = 2.0 * d * std::tan(spec.halfAngleVertical());
    const double keep = 0.5 * (1.0 - spec.overlap);
    const double depthMax = std::min(spec.depthMax, cage.depth);
    // Vertical passes see every depth they pass at a right angle, so they run the whole band
    // (the ends' points move off the bottom where the vehicle may not go); circles are
    // spaced inside it by their footprint, the naive rule.
    const bool vertical = spec.pattern == Pattern::Lawnmower;
    double top = vertical ? spec.depthMin : spec.depthMin + keep * footprintV;
    double bottom = vertical ? depthMax : depthMax - keep * footprintV;
    if (bottom < top)
        top = bottom = 0.5 * (spec.depthMin + depthMax);
    const double width = sector.to - sector.from;
    const auto onNet = [&](double azimuth, double depth)
    {
        const environment::NetShape::WallPoint wp = belief.wallPoint(azimuth, depth);
        return SweepPoint{wp.position + d * wp.inward, wp.position, wrapAngle(azimuth), depth};
    };
    const auto onCylinder = [&](double azimuth, double depth)
    {
        const double r = cage.radius - d;
        const Vec3 radial(std::cos(azimuth), std::sin(azimuth), 0.0);
        const Vec3 axis(cage.center.x(), cage.center.y(), depth);
        return SweepPoint{axis + r * radial, axis + cage.radius * radial, wrapAngle(azimuth), depth};
    };
    const auto place = [&](double azimuth, double depth)
    { return spec.pattern == Pattern::Circles ? onCylinder(azimuth, depth) : onNet(azimuth, depth); };
    // Points from (a0, s0) to (a1, s1) every `spacing` m or less (on the undeformed net), the first left out.
    std::vector<SweepPoint> sequence;
    const auto line = [&](double a0, double s0, double a1, double s1)
    {
        const double length = std::hypot((a1 - a0) * cage.radius, s1 - s0);
        const int n = std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9)));
        for (int k = sequence.empty() ? 0 : 1; k <= n; ++k)
            sequence.push_back(place(a0 + (a1 - a0) * k / n, s0 + (s1 - s0) * k / n));
    };
    if (spec.pattern == Pattern::Lawnmower)
    {
        // Vertical passes; the smallest number whose spacing is at most (1 - overlap) x the footprint.
        const int passes =
            std::max(1, static_cast<int>(std::ceil(width * cage.radius / ((1.0 - spec.overlap) * footprintH) - 1e-9)));
        double s = top;
        for (int i = 0; i < passes; ++i)
        {
            const double a = sector.from + (i + 0.5) * width / passes;
            if (i > 0)
                line(sector.from + (i - 0.5) * width / passes, s, a, s); // along the wall to the next pass
            const double s1 = i % 2 == 0 ? bottom : top;
            line(a, s, a, s1);
            s = s1;
        }
    }
    else
    {
        // Horizontal circles (arcs of the sector), the same rule for their spacing.
        const int rings =
            bottom > top ? 1 + static_cast<int>(std::ceil((bottom - top) / ((1.0 - spec.overlap) * footprintV) - 1e-9))
                         : 1;
        bool forward = true;
        for (int j = 0; j < rings; ++j)
        {
            const double s = rings > 1 ? top + (bottom - top) * j / (rings - 1) : top;
            const double a0 = forward ? sector.from : sector.to;
            const double a1 = forward ? sector.to : sector.from;
            if (j > 0)
            {
                const double before = top + (bottom - top) * (j - 1) / (rings - 1);
                line(a0, before, a0, s); // down to the next circle
            }
            line(a0, s, a1, s);
            forward = !forward;
        }
    }
    if (!sequence.empty() && (start - sequence.back().position).norm() < (start - sequence.front().position).norm())
        std::reverse(sequence.begin(), sequence.end());
    if (spec.bottom)
    {
        // Arcs of the sector over the bottom, from the wall inwards, looking down: spaced by
        // (1 - overlap) x the narrower footprint (a down-looking camera's frame does not turn
        // with the track). The outermost aims at the bottom's edge; next to the wall its points
        // move in and the camera tilts out to it.
        const double footprint = 2.0 * d * std::tan(std::min(spec.halfAngleHorizontal(), spec.halfAngleVertical()));
        const double arcSpacing = (1.0 - spec.overlap) * footprint;
        const double outer = cage.radius - 0.25 * arcSpacing;
        const int arcs = std::max(1, static_cast<int>(std::ceil(outer / arcSpacing - 1e-9)));
        const auto above = [&](double azimuth, double r)
        {
            const environment::NetShape::WallPoint bp = belief.bottomPoint(azimuth, r);
            return SweepPoint{bp.position + d * bp.inward, bp.position, wrapAngle(azimuth), cage.depth, true};
        };
        // Start at the sector's end nearer where the wall's sweep ended.
        const Vec3 from = sequence.empty() ? start : sequence.back().position;
        const auto azimuthOf = [&](const Vec3 &p)
        { return wrapAngle(std::atan2(p.y() - cage.center.y(), p.x() - cage.center.x())); };
        const double a = azimuthOf(from);
        const auto gap = [](double x, double y)
        {
            const double g = std::abs(wrapAngle(x - y));
            return std::min(g, kTwoPi - g);
        };
        bool forward = gap(a, sector.from) <= gap(a, sector.to);
        for (int k = 0; k < arcs; ++k)
        {
            const double r = std::max(0.0, outer - k * arcSpacing);
            const double a0 = forward ? sector.from : sector.to;
            const double a1 = forward ? sector.to : sector.from;
            const int n = std::max(1, static_cast<int>(std::ceil(std::abs(a1 - a0) * r / spacing - 1e-9)));
            for (int i = 0; i <= n; ++i)
                sequence.push_back(above(a0 + (a1 - a0) * i / n, r));
            forward = !forward;
        }
    }

    std::vector<std::vector<SweepPoint>> runs;
    bool open = false;
    const double maxLift = d * std::tan(spec.maxIncidenceDeg * kDegree);
    for (SweepPoint p : sequence)
    {
        if (!admissible(p.position))
        {
            // Next to the bottom (a wall point): higher up, looking down at the same aim. Next to
            // the wall (a bottom point): further in, looking out at it.
            Vec3 away = -Vec3::UnitZ();
            if (p.onBottom)
            {
                const Vec3 radial(p.position.x() - cage.center.x(), p.position.y() - cage.center.y(), 0.0);
                away = radial.norm() > 1e-9 ? Vec3(-radial.normalized()) : Vec3::Zero();
            }
            bool raised = false;
            for (double lift = 0.1; lift <= maxLift + 1e-9 && !raised && away.norm() > 0.0; lift += 0.1)
                if (const Vec3 q = p.position + lift * away; q.z() >= 0.0 && admissible(q))
                {
                    p.position = q;
                    raised = true;
                }
            if (!raised)
            {
                open = false;
                continue;
            }
        }
        // From the wall to the bottom is a new run: the way between them is a link, not a pass.
        if (open &&
            (runs.back().back().onBottom != p.onBottom || !segmentFree(runs.back().back().position, p.position)))
            open = false;
        if (!open)
        {
            runs.emplace_back();
            open = true;
        }
        runs.back().push_back(p);
    }
    return runs;
}

} // namespace auvplan::coverage
