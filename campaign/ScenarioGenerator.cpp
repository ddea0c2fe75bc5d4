#include "campaign/ScenarioGenerator.h"

#include "environment/Current.h"
#include "environment/Net.h"
#include "scenario/ScenarioLoader.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <variant>

namespace auvplan::mission
{
namespace
{
using environment::Aabb;
using environment::Box;
using environment::Cage;
using environment::MotionModel;
using environment::MovingObstacle;
using environment::Sphere;
using environment::World;
using environment::WorldDescription;

constexpr double kPi = 3.14159265358979323846;
/// Static clearance a reachability cell needs (m), beyond the vehicle radius.
constexpr double kCellMargin = 0.05;
/// Attempts before a placement is given up.
constexpr int kPlacementAttempts = 200;
/// With a deforming net: the span (s) of the planners' envelope that starts and goals keep
/// clear of (the mission's envelope covers limits.time_s, which is shorter for generated scenarios).
constexpr double kNetEnvelopeSpanS = 3600.0;
/// The lightest sinker weight a generated net gets, kg per metre of circumference in water (the
/// low end of the 25-50 kg/m López et al. 2015 give for sinker rings).
constexpr double kLightestSinkerKgPerM = 25.0;
constexpr double kGravity = 9.81;
/// The grid on which the generator measures what a net gives up (NetShape::tableVolume).
constexpr int kNetVolumeAngles = 90;
constexpr double kNetVolumeStep = 0.5;
/// The closest a generated net's wall comes to the cage axis at the site's strongest current,
/// as a share of the cage's radius.
constexpr double kNetNarrowest = 0.6;
/// m/s above the site's strongest current that a generated net is weighted for: the planners'
/// envelopes round their speeds up to 0.005 m/s (World::envelopeGrid).
constexpr double kNetSpeedMargin = 0.01;
/// The speeds (shares 1/n ... n/n of the strongest) at which the generator measures how far a
/// deformed net's wall gets from the cage axis, to draw the bounds round it.
constexpr int kNetBoundsSpeeds = 4;
/// Rounds of the whole layout before static obstacles are dropped one by one.
constexpr int kLayoutRounds = 6;

std::uint64_t splitmix64(std::uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

/// Random numbers defined here (not by a standard library's distributions), so that a seed
/// gives the same scenario with any compiler.
class Random
{
public:
    explicit Random(std::uint64_t seed)
      : engine_(splitmix64(seed))
    {
    }

    double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    double uniform(double a, double b) { return a + (b - a) * unit(); }
    int integer(int a, int b)
    {
        const auto span = static_cast<std::uint64_t>(b - a + 1);
        return a + static_cast<int>(engine_() % span);
    }
    bool chance(double p) { return unit() < p; }
    double angle() { return uniform(0.0, 2.0 * kPi); }
    /// A uniformly random unit vector.
    Vec3 direction()
    {
        const double z = uniform(-1.0, 1.0);
        const double a = angle();
        const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
        return {s * std::cos(a), s * std::sin(a), z};
    }

private:
    std::mt19937_64 engine_;
};

/// Values in files are rounded to centimetres (readable, and exactly what a run sees).
double cm(double v)
{
    return std::round(v * 100.0) / 100.0 + 0.0; // + 0.0: no "-0"
}

Vec3 cm(const Vec3 &p)
{
    return {cm(p.x()), cm(p.y()), cm(p.z())};
}

/// Free-water connectivity for one vehicle radius: a flood fill over grid cells whose
/// centres are free, linked when the segment between them is free (exact checks).
class ReachabilityGrid
{
public:
    ReachabilityGrid(const World &world, double radius, double cell)
      : world_(world)
      , radius_(radius)
      , cell_(cell)
      , origin_(world.bounds().min)
    {
        const Vec3 size = world.bounds().max - world.bounds().min;
        for (int a = 0; a < 3; ++a)
            n_[static_cast<std::size_t>(a)] = std::max(1, static_cast<int>(std::floor(size[a] / cell)) + 1);
        const std::size_t total =
            static_cast<std::size_t>(n_[0]) * static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(n_[2]);
        free_.assign(total, kUnknown);
        component_.assign(total, -1);
    }

    /// The component of free water @p p belongs to; -1 when no free cell is in reach of it.
    int component(const Vec3 &p)
    {
        const Vec3 g = (p - origin_) / cell_;
        std::array<int, 3> base{};
        for (int a = 0; a < 3; ++a)
            base[static_cast<std::size_t>(a)] = static_cast<int>(std::floor(g[a]));
        // The corners of the grid cube around p, nearest first.
        std::vector<std::pair<double, std::size_t>> corners;
        for (int dx = 0; dx <= 1; ++dx)
            for (int dy = 0; dy <= 1; ++dy)
                for (int dz = 0; dz <= 1; ++dz)
                {
                    const std::array<int, 3> c{base[0] + dx, base[1] + dy, base[2] + dz};
                    if (!inside(c))
                        continue;
                    const std::size_t i = index(c);
                    corners.emplace_back((centre(c) - p).norm(), i);
                }
        std::sort(corners.begin(), corners.end());
        for (const auto &corner : corners)
        {
            const std::size_t i = corner.second;
            if (!isFree(i) || !world_.segmentIsFree(p, centre(coordinates(i)), radius_, 0.0))
                continue;
            if (component_[i] < 0)
                flood(i, next_++);
            return component_[i];
        }
        return -1;
    }

private:
    static constexpr signed char kUnknown = -1;

    bool inside(const std::array<int, 3> &c) const
    {
        for (std::size_t a = 0; a < 3; ++a)
            if (c[a] < 0 || c[a] >= n_[a])
                return false;
        return true;
    }
    std::size_t index(const std::array<int, 3> &c) const
    {
        return (static_cast<std::size_t>(c[2]) * static_cast<std::size_t>(n_[1]) + static_cast<std::size_t>(c[1])) *
                   static_cast<std::size_t>(n_[0]) +
               static_cast<std::size_t>(c[0]);
    }
    std::array<int, 3> coordinates(std::size_t i) const
    {
        const auto nx = static_cast<std::size_t>(n_[0]);
        const auto ny = static_cast<std::size_t>(n_[1]);
        return {static_cast<int>(i % nx), static_cast<int>((i / nx) % ny), static_cast<int>(i / (nx * ny))};
    }
    Vec3 centre(const std::array<int, 3> &c) const
    {
        return origin_ + cell_ * Vec3(static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2]));
    }
    bool isFree(std::size_t i)
    {
        if (free_[i] == kUnknown)
            free_[i] = world_.clearance(centre(coordinates(i)), radius_).clearance >= kCellMargin ? 1 : 0;
        return free_[i] == 1;
    }
    void flood(std::size_t start, int id)
    {
        std::deque<std::size_t> queue{start};
        component_[start] = id;
        while (!queue.empty())
        {
            const std::size_t i = queue.front();
            queue.pop_front();
            const std::array<int, 3> c = coordinates(i);
            for (std::size_t a = 0; a < 3; ++a)
                for (const int step : {-1, 1})
                {
                    std::array<int, 3> d = c;
                    d[a] += step;
                    if (!inside(d))
                        continue;
                    const std::size_t j = index(d);
                    if (component_[j] >= 0 || !isFree(j))
                        continue;
                    if (!world_.segmentIsFree(centre(c), centre(d), radius_, 0.0))
                        continue;
                    component_[j] = id;
                    queue.push_back(j);
                }
        }
    }

    const World &world_;
    double radius_;
    double cell_;
    Vec3 origin_;
    std::array<int, 3> n_{};
    std::vector<signed char> free_;
    std::vector<int> component_;
    int next_{0};
};

/// What the generator knows about the cage while it places things.
struct CageFrame
{
    Vec3 centre{Vec3::Zero()}; ///< on the surface
    double radius{0.0};
    double depth{0.0};
    double netClearance{0.0};

    Vec3 at(double rho, double theta, double z) const
    {
        return {centre.x() + rho * std::cos(theta), centre.y() + rho * std::sin(theta), z};
    }
    double radial(const Vec3 &p) const { return std::hypot(p.x() - centre.x(), p.y() - centre.y()); }
};

class Generator
{
public:
    Generator(std::uint64_t seed, const GeneratorOptions &options)
      : seed_(seed)
      , options_(options)
      , random_(seed)
    {
    }

    GeneratedScenario run()
    {
        drawCage();
        drawVehicles();
        if (options_.sea.enabled)
            drawSea();
        if (options_.net)
            drawNet();
        drawStaticObstacles();
        for (int round = 0;; ++round)
        {
            buildStaticWorld();
            if (placeStartsAndGoals())
                break;
            if (round >= kLayoutRounds)
            {
                if (obstacles_.empty())
                    throw std::logic_error(fmt::format("scenario generator: seed {}: no valid layout", seed_));
                obstacles_.pop_back();
                obstacleComments_.pop_back();
                ++dropped_;
            }
        }
        drawObstaclesOnLegs();
        drawPlanner();
        drawPointsOfInterest();
        drawLimits();
        drawMovingObstacles();
        return finish();
    }

private:
    // --- the cage -----------------------------------------------------------------------
    void drawCage()
    {
        cage_.radius = cm(0.5 * random_.uniform(options_.minCageDiameter, options_.maxCageDiameter));
        cage_.depth = cm(random_.uniform(options_.minCageDepth, options_.maxCageDepth));
        cage_.netClearance = cm(random_.uniform(0.5, 1.5));
        // Off the origin, so that nothing depends on the cage being centred there.
        cage_.centre = cm(Vec3(random_.uniform(-40.0, 40.0), random_.uniform(-40.0, 40.0), 0.0));
        bounds_.min = cm(Vec3(cage_.centre.x() - cage_.radius - 1.0, cage_.centre.y() - cage_.radius - 1.0, 0.0));
        bounds_.max =
            cm(Vec3(cage_.centre.x() + cage_.radius + 1.0, cage_.centre.y() + cage_.radius + 1.0, cage_.depth + 1.0));
    }

    /// A uniformly random point of the cylinder that keeps @p inset from the net wall and
    /// bottom and @p top below the surface.
    Vec3 pointInCage(double inset, double top = 0.0)
    {
        const double rho = std::max(0.0, cage_.radius - inset) * std::sqrt(random_.unit());
        const double z = random_.uniform(top, std::max(top, cage_.depth - inset));
        return cage_.at(rho, random_.angle(), z);
    }

    // --- vehicles -----------------------------------------------------------------------
    void drawVehicles()
    {
        const int count = random_.integer(1, options_.maxVehicles);
        for (int i = 0; i < count; ++i)
        {
            VehicleSpec v;
            v.name = fmt::format("auv{}", i + 1);
            v.radius = cm(random_.uniform(0.3, 0.7));
            v.speed = cm(random_.uniform(0.6, 1.5));
            goalCounts_.push_back(random_.integer(1, options_.maxGoals));
            vehicles_.push_back(std::move(v));
        }
    }

    // --- static obstacles ---------------------------------------------------------------
    void drawStaticObstacles()
    {
        const int count = random_.integer(0, options_.maxStaticObstacles);
        for (int i = 0; i < count; ++i)
        {
            switch (random_.integer(0, 5))
            {
            case 0: // a buoy at the surface
            {
                const double r = random_.uniform(0.5, 2.0);
                const Vec3 c = pointInCage(r + 0.5);
                add(Sphere{cm(Vec3(c.x(), c.y(), random_.uniform(0.0, 3.0))), cm(r)}, "buoy");
                break;
            }
            case 1: // a ballast weight, in the water or on the bottom
            {
                const double r = random_.uniform(0.5, 2.5);
                Vec3 c = pointInCage(r + 0.5, r);
                const bool onBottom = random_.chance(0.4);
                if (onBottom)
                    c.z() = cage_.depth + random_.uniform(-0.5 * r, 0.5 * r);
                add(Sphere{cm(c), cm(r)}, onBottom ? "ballast weight on the net bottom" : "ballast weight");
                break;
            }
            case 2: // a float or weight on the net, partly outside it
            {
                const double r = random_.uniform(0.5, 2.5);
                const double rho = cage_.radius + random_.uniform(-r, 0.5 * r);
                add(Sphere{cm(cage_.at(rho, random_.angle(), random_.uniform(1.0, cage_.depth - 1.0))), cm(r)},
                    "float on the net");
                break;
            }
            case 3: // a feed pipe down from the surface
            {
                const double w = random_.uniform(0.3, 1.2);
                const Vec3 c = pointInCage(0.2 * cage_.radius);
                const double bottom = random_.uniform(0.3, 0.9) * cage_.depth;
                add(Box{cm(Vec3(c.x() - 0.5 * w, c.y() - 0.5 * w, 0.0)),
                        cm(Vec3(c.x() + 0.5 * w, c.y() + 0.5 * w, bottom))},
                    "feed pipe");
                break;
            }
            case 4: // a beam through the net wall
            {
                const double theta = random_.angle();
                const Vec3 onNet = cage_.at(cage_.radius, theta, random_.uniform(1.0, cage_.depth - 1.0));
                const double length = random_.uniform(3.0, 12.0);
                const double t = random_.uniform(0.3, 1.0);
                const int axis = std::abs(std::cos(theta)) > std::abs(std::sin(theta)) ? 0 : 1;
                const double outward = (axis == 0 ? std::cos(theta) : std::sin(theta)) > 0.0 ? 1.0 : -1.0;
                Vec3 a = onNet - Vec3::Constant(0.5 * t);
                Vec3 b = onNet + Vec3::Constant(0.5 * t);
                a[axis] = std::min(onNet[axis] - outward * length, onNet[axis] + outward * 1.0);
                b[axis] = std::max(onNet[axis] - outward * length, onNet[axis] + outward * 1.0);
                add(Box{cm(a), cm(b)}, "beam through the net");
                break;
            }
            default: // a sensor frame
            {
                const Vec3 size(random_.uniform(0.5, 4.0), random_.uniform(0.5, 4.0), random_.uniform(0.5, 4.0));
                const Vec3 c = pointInCage(0.5 * size.head<2>().norm(), 0.5 * size.z());
                add(Box{cm(Vec3(c - 0.5 * size)), cm(Vec3(c + 0.5 * size))}, "sensor frame");
                break;
            }
            }
        }
    }

    void add(environment::StaticShape shape, const char *what)
    {
        // Rounding may make a thin box empty on an axis; keep it at least a centimetre thick.
        if (auto *b = std::get_if<Box>(&shape))
            for (int a = 0; a < 3; ++a)
                if (!(b->min[a] < b->max[a]))
                    b->max[a] = b->min[a] + 0.01;
        obstacles_.push_back(shape);
        obstacleComments_.push_back(what);
    }

    void buildStaticWorld()
    {
        WorldDescription d;
        d.bounds = bounds_;
        d.cage = cageWith(net_);
        d.obstacles = obstacles_;
        if (net_)
        {
            // Starts, goals and the reachability grid keep to the envelope the planners keep to.
            d.current = seaCurrent_;
            d.netView = environment::NetView::Envelope;
            d.netEnvelopeSpanS = kNetEnvelopeSpanS;
        }
        staticWorld_ = World::create(std::move(d));
        grids_.clear();
        for (const VehicleSpec &v : vehicles_)
            grids_.push_back(std::make_unique<ReachabilityGrid>(*staticWorld_, v.radius, options_.reachabilityCell));
    }

    bool staticallyFree(const Vec3 &p, double radius) const
    {
        return staticWorld_->clearance(p, radius).clearance >= options_.freeMargin;
    }

    // --- starts and goals ---------------------------------------------------------------
    bool placeStartsAndGoals()
    {
        for (std::size_t i = 0; i < vehicles_.size(); ++i)
        {
            vehicles_[i].goals.clear();
            if (!placeStart(i))
                return false;
        }
        for (std::size_t i = 0; i < vehicles_.size(); ++i)
            if (!placeGoals(i))
                return false;
        return true;
    }

    bool placeStart(std::size_t i)
    {
        VehicleSpec &v = vehicles_[i];
        for (int attempt = 0; attempt < kPlacementAttempts; ++attempt)
        {
            const Vec3 p = cm(pointInCage(v.radius + cage_.netClearance + options_.freeMargin, options_.freeMargin));
            if (!staticallyFree(p, v.radius))
                continue;
            bool apart = true;
            for (std::size_t j = 0; j < i; ++j)
                apart = apart &&
                        (p - vehicles_[j].start).norm() - v.radius - vehicles_[j].radius >= options_.vehicleSeparation;
            if (!apart || grids_[i]->component(p) < 0)
                continue;
            v.start = p;
            return true;
        }
        return false;
    }

    bool placeGoals(std::size_t i)
    {
        VehicleSpec &v = vehicles_[i];
        const int wanted = goalCounts_[i];
        const int home = grids_[i]->component(v.start);
        for (int g = 0; g < wanted; ++g)
        {
            const Vec3 previous = v.goals.empty() ? v.start : v.goals.back();
            bool placed = false;
            for (int attempt = 0; attempt < kPlacementAttempts && !placed; ++attempt)
            {
                const Vec3 p =
                    cm(pointInCage(v.radius + cage_.netClearance + options_.freeMargin, options_.freeMargin));
                if ((p - previous).norm() < options_.goalSeparation + 2.0 * v.radius || !staticallyFree(p, v.radius))
                    continue;
                bool apart = true;
                for (std::size_t j = 0; j < vehicles_.size() && apart; ++j)
                    if (j != i)
                        for (const Vec3 &other : vehicles_[j].goals)
                            apart =
                                apart && (p - other).norm() - v.radius - vehicles_[j].radius >= options_.goalSeparation;
                if (!apart || grids_[i]->component(p) != home)
                    continue;
                v.goals.push_back(p);
                placed = true;
            }
            if (!placed)
                break;
        }
        return !v.goals.empty();
    }

    // --- obstacles in the way ----------------------------------------------------------
    /// The points a vehicle visits, start first.
    static std::vector<Vec3> route(const VehicleSpec &v)
    {
        std::vector<Vec3> points{v.start};
        points.insert(points.end(), v.goals.begin(), v.goals.end());
        return points;
    }

    /// Everything placed so far still holds with @p shape added: starts and goals keep their
    /// margin and every goal stays connected to its start.
    bool stillFair(const environment::StaticShape &shape)
    {
        for (const VehicleSpec &v : vehicles_)
            for (const Vec3 &p : route(v))
                if (environment::signedDistance(shape, p) - v.radius < options_.freeMargin)
                    return false;
        obstacles_.push_back(shape);
        buildStaticWorld();
        bool fair = true;
        for (std::size_t i = 0; i < vehicles_.size() && fair; ++i)
        {
            const int home = grids_[i]->component(vehicles_[i].start);
            for (const Vec3 &g : vehicles_[i].goals)
                fair = fair && home >= 0 && grids_[i]->component(g) == home;
        }
        obstacles_.pop_back();
        if (!fair)
            buildStaticWorld();
        return fair;
    }

    /// Structures right on the straight line of some legs, so that the straight path is not
    /// free and the planners have to go around (kept only when the scenario stays fair).
    void drawObstaclesOnLegs()
    {
        for (std::size_t i = 0; i < vehicles_.size(); ++i)
        {
            if (!random_.chance(0.5))
                continue;
            const std::vector<Vec3> points = route(vehicles_[i]);
            const int leg = random_.integer(0, static_cast<int>(points.size()) - 2);
            const Vec3 a = points[static_cast<std::size_t>(leg)];
            const Vec3 b = points[static_cast<std::size_t>(leg) + 1];
            const Vec3 on = cm(Vec3(a + random_.uniform(0.3, 0.7) * (b - a)));
            const double room = std::min((on - a).norm(), (on - b).norm()) - vehicles_[i].radius - options_.freeMargin;
            if (room < 0.5)
                continue;
            const double size = random_.uniform(0.5, std::min(2.5, room));
            environment::StaticShape shape;
            if (random_.chance(0.5))
                shape = Sphere{on, cm(size)};
            else
                shape = Box{cm(Vec3(on - Vec3::Constant(0.7 * size))), cm(Vec3(on + Vec3::Constant(0.7 * size)))};
            if (!stillFair(shape))
                continue;
            obstacles_.push_back(shape);
            obstacleComments_.push_back(fmt::format("in the way of {}'s leg {}", vehicles_[i].name, leg));
        }
        buildStaticWorld();
    }

    // --- planner and limits -------------------------------------------------------------
    void drawPlanner()
    {
        planner_.horizon = random_.integer(8, 14);
        planner_.step = cm(random_.uniform(0.8, 1.5));
        planner_.rateHz = 5.0;
        planner_.observationDistance = cm(random_.uniform(1.5, 3.0));
        planner_.prediction = random_.chance(0.2) ? Prediction::KnownMotion : Prediction::ConstantVelocity;
        planner_.inspection = random_.chance(0.15) ? Inspection::Opportunistic : Inspection::Route;
        planner_.global.algorithm = "RRTstar";
        planner_.global.timeLimitS = 1.0;
        planner_.global.seed = seed_ % 1000000007u;
        if (random_.chance(0.2))
            planner_.local.maxTurnAngle = cm(random_.uniform(0.6, 1.2));
        if (random_.chance(0.2))
            planner_.local.maxClimbAngle = cm(random_.uniform(0.6, 1.2));
    }

    void drawLimits()
    {
        // Three times the straight-line mission (the legs, plus a vehicle's share of the
        // detours to the points of interest: there and back from the nearest start or goal),
        // plus a minute.
        double poiDetour = 0.0;
        for (const Vec3 &poi : pois_)
        {
            double nearest = std::numeric_limits<double>::infinity();
            for (const VehicleSpec &v : vehicles_)
            {
                nearest = std::min(nearest, (poi - v.start).norm());
                for (const Vec3 &g : v.goals)
                    nearest = std::min(nearest, (poi - g).norm());
            }
            poiDetour += 2.0 * nearest;
        }
        double longest = 0.0;
        for (const VehicleSpec &v : vehicles_)
        {
            double length = 0.0;
            Vec3 at = v.start;
            for (const Vec3 &g : v.goals)
            {
                length += (g - at).norm();
                at = g;
            }
            length += poiDetour / static_cast<double>(vehicles_.size());
            longest = std::max(longest, length / groundSpeed(v));
        }
        limits_.timeS = std::ceil((3.0 * longest + 60.0) / 10.0) * 10.0;
        limits_.goalTolerance = 0.5;
    }

    // --- moving obstacles ---------------------------------------------------------------
    bool clearOfStarts(const MovingObstacle &m) const
    {
        const Vec3 p = m.motion.position(0.0);
        for (const VehicleSpec &v : vehicles_)
            if ((p - v.start).norm() - m.radius - v.radius < options_.movingStartMargin)
                return false;
        return true;
    }

    void drawMovingObstacles()
    {
        const int count = random_.integer(0, options_.maxMovingObstacles);
        for (int i = 0; i < count; ++i)
        {
            const int kind = random_.integer(0, 3);
            for (int attempt = 0; attempt < kPlacementAttempts; ++attempt)
            {
                std::optional<std::pair<MovingObstacle, std::string>> m;
                if (kind == 0)
                    m = circlingSchool();
                else if (kind == 1)
                    m = oscillation();
                else if (kind == 2)
                    m = crossing();
                else
                    m = interceptor();
                if (m && clearOfStarts(m->first))
                {
                    moving_.push_back(m->first);
                    movingComments_.push_back(m->second);
                    break;
                }
            }
        }
    }

    /// A fish school circling in the cage (waypoints), past the time limit.
    std::optional<std::pair<MovingObstacle, std::string>> circlingSchool()
    {
        const double r = random_.uniform(0.8, 2.0);
        const double rhoMax = cage_.radius - r - 0.5;
        const double rhoMin = 0.3 * cage_.radius;
        if (rhoMax <= rhoMin)
            return std::nullopt;
        const double rho = random_.uniform(rhoMin, rhoMax);
        const double depth = random_.uniform(r, cage_.depth - r);
        const double speed = random_.uniform(0.2, std::min(1.2, options_.maxObstacleSpeed));
        const double direction = random_.chance(0.5) ? 1.0 : -1.0;
        const double theta0 = random_.angle();
        environment::WaypointMotion w;
        double t = 0.0;
        Vec3 at = cm(cage_.at(rho, theta0, depth));
        w.times.push_back(0.0);
        w.points.push_back(at);
        for (int k = 1; t <= limits_.timeS + 60.0; ++k)
        {
            const double z = std::clamp(depth + random_.uniform(-1.0, 1.0), r, cage_.depth - r);
            const Vec3 next = cm(cage_.at(rho, theta0 + direction * k * kPi / 6.0, z));
            // Centisecond times, rounded up: the speed stays at most the drawn one.
            t = std::ceil((t + (next - at).norm() / speed) * 100.0) / 100.0;
            w.times.push_back(t);
            w.points.push_back(next);
            at = next;
        }
        return std::pair{MovingObstacle{cm(r), MotionModel(std::move(w))},
                         fmt::format("fish school circling at {:.1f} m/s", speed)};
    }

    /// A school or an ROV swimming back and forth along a line (sinusoid).
    std::optional<std::pair<MovingObstacle, std::string>> oscillation()
    {
        const double r = random_.uniform(0.5, 2.0);
        const Vec3 c = cm(pointInCage(r + 0.5, r));
        Vec3 dir = random_.direction();
        dir.z() *= 0.3;
        dir.normalize();
        const double wanted = random_.uniform(2.0, std::max(2.0, 0.6 * cage_.radius));
        // The largest amplitude along dir that keeps the obstacle's centre in the cage.
        double amplitude = wanted;
        while (amplitude >= 1.0)
        {
            const Vec3 a = c + amplitude * dir;
            const Vec3 b = c - amplitude * dir;
            const auto in = [&](const Vec3 &p)
            { return cage_.radial(p) <= cage_.radius - r && p.z() >= 0.0 && p.z() <= cage_.depth; };
            if (in(a) && in(b))
                break;
            amplitude *= 0.8;
        }
        if (amplitude < 1.0)
            return std::nullopt;
        const Vec3 amp = cm(Vec3(amplitude * dir));
        const double speed = random_.uniform(0.2, options_.maxObstacleSpeed);
        // Peak speed |amplitude| omega; omega rounded down so that it stays at most speed.
        const double omega = std::floor(speed / amp.norm() * 1e4) / 1e4;
        if (!(omega > 0.0))
            return std::nullopt;
        const double phase = cm(random_.angle());
        return std::pair{MovingObstacle{cm(r), MotionModel(environment::SinusoidMotion{c, amp, omega, phase})},
                         fmt::format("{} swimming back and forth, up to {:.1f} m/s", r > 1.0 ? "fish school" : "ROV",
                                     omega * amp.norm())};
    }

    /// An ROV crossing the cage at constant velocity (it leaves through the far side).
    std::optional<std::pair<MovingObstacle, std::string>> crossing()
    {
        const double r = random_.uniform(0.4, 0.9);
        const double theta = random_.angle();
        const double depth = random_.uniform(1.0, cage_.depth - 1.0);
        const Vec3 from = cm(cage_.at(random_.uniform(0.7, 0.9) * cage_.radius, theta, depth));
        const Vec3 to = cage_.at(random_.uniform(0.0, 0.9) * cage_.radius, theta + kPi + random_.uniform(-1.0, 1.0),
                                 random_.uniform(1.0, cage_.depth - 1.0));
        const double speed = random_.uniform(0.2, options_.maxObstacleSpeed);
        Vec3 velocity = (to - from).normalized() * speed;
        velocity = Vec3(std::trunc(velocity.x() * 100.0) / 100.0 + 0.0, std::trunc(velocity.y() * 100.0) / 100.0 + 0.0,
                        std::trunc(velocity.z() * 100.0) / 100.0 + 0.0);
        if (velocity.norm() < 0.1)
            return std::nullopt;
        return std::pair{MovingObstacle{cm(r), MotionModel(environment::ConstantVelocityMotion{from, velocity})},
                         fmt::format("ROV crossing at {:.1f} m/s", velocity.norm())};
    }

    /// An ROV (or a school) crossing a vehicle's straight route where the vehicle would be at
    /// that time if it flew straight: a conflict the planners have to resolve.
    std::optional<std::pair<MovingObstacle, std::string>> interceptor()
    {
        const VehicleSpec &v =
            vehicles_[static_cast<std::size_t>(random_.integer(0, static_cast<int>(vehicles_.size()) - 1))];
        const double r = random_.uniform(0.4, 1.5);
        const double meetAt = random_.uniform(3.0, 25.0);
        // Where v would be after meetAt seconds along its straight route.
        const std::vector<Vec3> points = route(v);
        double travel = v.speed * meetAt;
        std::optional<Vec3> meet;
        for (std::size_t k = 0; k + 1 < points.size() && !meet; ++k)
        {
            const double length = (points[k + 1] - points[k]).norm();
            if (travel <= length)
                meet = points[k] + travel / length * (points[k + 1] - points[k]);
            travel -= length;
        }
        if (!meet)
            return std::nullopt;
        Vec3 dir = random_.direction();
        dir.z() *= 0.3;
        dir.normalize();
        const double speed = std::min(random_.uniform(0.2, options_.maxObstacleSpeed), 1.6 * cage_.radius / meetAt);
        Vec3 velocity = dir * speed;
        velocity = Vec3(std::trunc(velocity.x() * 100.0) / 100.0 + 0.0, std::trunc(velocity.y() * 100.0) / 100.0 + 0.0,
                        std::trunc(velocity.z() * 100.0) / 100.0 + 0.0);
        if (velocity.norm() < 0.1)
            return std::nullopt;
        const Vec3 from = cm(Vec3(*meet - meetAt * velocity));
        if (cage_.radial(from) > cage_.radius - r || from.z() < 0.0 || from.z() > cage_.depth)
            return std::nullopt;
        return std::pair{MovingObstacle{cm(r), MotionModel(environment::ConstantVelocityMotion{from, velocity})},
                         fmt::format("{} crossing {}'s route at t = {:.0f} s, {:.1f} m/s",
                                     r > 1.0 ? "fish school" : "ROV", v.name, meetAt, velocity.norm())};
    }

    // --- points of interest -------------------------------------------------------------
    void drawPointsOfInterest()
    {
        const int count = random_.integer(0, options_.maxPointsOfInterest);
        for (int i = 0; i < count; ++i)
        {
            const double u = random_.unit();
            if (u < 0.7 || (u >= 0.85 && obstacles_.empty()))
            {
                const double rho = cage_.radius - random_.uniform(0.0, 1.0);
                pois_.push_back(cm(cage_.at(rho, random_.angle(), random_.uniform(1.0, cage_.depth - 1.0))));
                poiComments_.push_back(rho >= cage_.radius ? "on the net" : "near the net");
            }
            else if (u < 0.85)
            {
                const double rho = random_.uniform(0.0, 0.7) * cage_.radius;
                pois_.push_back(cm(cage_.at(rho, random_.angle(), cage_.depth)));
                poiComments_.push_back("on the net bottom");
            }
            else
            {
                const auto &shape =
                    obstacles_[static_cast<std::size_t>(random_.integer(0, static_cast<int>(obstacles_.size()) - 1))];
                Vec3 p;
                if (const auto *s = std::get_if<Sphere>(&shape))
                    p = s->center + s->radius * random_.direction();
                else
                {
                    const Box &b = std::get<Box>(shape);
                    p = Vec3(random_.uniform(b.min.x(), b.max.x()), random_.uniform(b.min.y(), b.max.y()),
                             random_.uniform(b.min.z(), b.max.z()));
                    const int axis = random_.integer(0, 2);
                    p[axis] = random_.chance(0.5) ? b.min[axis] : b.max[axis];
                }
                pois_.push_back(cm(p));
                poiComments_.push_back("on a structure");
            }
        }
    }

    // --- the sea ------------------------------------------------------------------------
    /// Current, vehicle models and speeds, sensors, from a random stream of their own (the
    /// main stream, and so the cage, obstacles and goals, stay those of the seed without the
    /// sea). Drawn before the limits and the moving obstacles, which depend on the speeds.
    void drawSea()
    {
        const SeaOptions &sea = options_.sea;
        Random r(seed_ ^ 0x5ea5ea5ea5ea5ea5ull);
        const double speed = r.uniform(0.0, sea.maxCurrent);
        const double heading = r.angle();
        environment::CurrentSpec current;
        current.velocity = cm(Vec3(speed * std::cos(heading), speed * std::sin(heading), 0.0));
        if (r.chance(sea.profileShare))
            current.profile = {{0.0, 1.0}, {cm(cage_.depth), cm(r.uniform(0.4, 0.9))}};
        if (r.chance(sea.tidalShare))
            current.tidal = environment::TidalVariation{cm(r.uniform(0.0, 0.3) * speed), 44712.0, cm(r.angle())};
        if (r.chance(sea.gaussMarkovShare))
            current.gaussMarkov =
                environment::GaussMarkovVariation{cm(r.uniform(0.01, 0.05)), cm(r.uniform(30.0, 120.0)), seed_};
        if (current.velocity.norm() > 0.0) // a current needs a velocity; 0 m/s is still water
            seaCurrent_ = current;
        dynamics::VehicleParameters model;
        if (!dynamics::vehicleByName(sea.vehicleModel, model))
            throw std::invalid_argument("scenario generator: unknown sea vehicle model " + sea.vehicleModel);
        for (VehicleSpec &v : vehicles_)
        {
            const bool finned = !model.fullyActuated();
            v.speed =
                cm(r.uniform(finned ? sea.finnedMinSpeed : sea.minSpeed, finned ? sea.finnedMaxSpeed : sea.maxSpeed));
            v.model.name = sea.vehicleModel;
            v.model.dynamics = model;
        }
        if (sea.sensors)
        {
            SensorSpec sensors;
            sensors.range = cm(r.uniform(10.0, 30.0));
            sensors.positionNoise = cm(r.uniform(0.0, 0.2));
            sensors.rateHz = std::array<double, 3>{2.0, 5.0, 10.0}[static_cast<std::size_t>(r.integer(0, 2))];
            sensors.navigationNoise = cm(r.uniform(0.0, 0.1));
            seaSensors_ = sensors;
        }
    }

    /// The slowest a vehicle may make over ground: its cruise speed, or what its thrust makes of
    /// it against the strongest current (at least 0.1 m/s).
    double groundSpeed(const VehicleSpec &v) const
    {
        if (v.model.kinematic() || !seaCurrent_)
            return v.speed;
        const double water = *v.model.speedThroughWater();
        return std::max(0.1, std::min(v.speed, water - environment::CurrentField(*seaCurrent_).maxSpeed()));
    }

    /// The share of the rigid cage a planner that keeps to @p shape gives up (its tables' volume,
    /// on a coarser grid than the run's summary.json uses).
    static double plannedLoss(const environment::NetShape &shape)
    {
        const Cage &cage = shape.cage();
        return 1.0 -
               shape.tableVolume(kNetVolumeAngles, kNetVolumeStep) / (kPi * cage.radius * cage.radius * cage.depth);
    }

    /// The wall's smallest radius around the cage axis (its tables on the same grid), as a share of
    /// the cage's radius.
    static double narrowest(const environment::NetShape &shape)
    {
        double smallest = std::numeric_limits<double>::infinity();
        for (int i = 0; i < kNetVolumeAngles; ++i)
            for (double z = 0.5 * kNetVolumeStep; z < shape.cage().depth; z += kNetVolumeStep)
                smallest = std::min(smallest, shape.wallRadius(2.0 * kPi * (i + 0.5) / kNetVolumeAngles, z));
        return smallest / shape.cage().radius;
    }

    /// The flow the site's current (seaCurrent_, present) puts on a net: its direction, its profile
    /// with depth, and its strongest speed (CurrentField::maxSpeed).
    environment::NetFlow siteFlow() const
    {
        const auto field = std::make_shared<environment::CurrentField>(*seaCurrent_);
        environment::NetFlow flow;
        flow.direction = seaCurrent_->velocity.head<2>().normalized();
        flow.speed = field->maxSpeed();
        flow.factor = [field](double depth) { return field->profileFactor(depth); };
        return flow;
    }

    /// The drawn cage with @p net.
    Cage cageWith(const std::optional<environment::NetSpec> &net) const
    {
        return Cage{cage_.centre.head<2>(), cage_.radius, cage_.depth, cage_.netClearance, net};
    }

    /// The deforming net (GeneratorOptions::net), from a stream of its own: the solidity, and the
    /// lightest sinker weight (at least kLightestSinkerKgPerM) with which the planners give up no
    /// more than a drawn share of the cage at the site's strongest current.
    void drawNet()
    {
        Random r(seed_ ^ 0x4e7a4e7a4e7a4e7aull);
        environment::NetSpec net;
        net.calibration = options_.netCalibration;
        net.solidity = cm(r.uniform(0.15, 0.3));
        const double target = r.uniform(0.10, 0.40);
        const double lightest = kLightestSinkerKgPerM * kGravity * 2.0 * kPi * cage_.radius;
        double weight = lightest;
        double loss = 0.0;
        double speed = 0.0;
        if (seaCurrent_)
        {
            environment::NetFlow flow = siteFlow();
            speed = flow.speed;
            flow.speed = speed + kNetSpeedMargin;
            // Too light: the planners would give up more than the target, or the wall would come
            // closer to the axis than kNetNarrowest of the radius (a collapsed net no farm runs;
            // near that the model's folded sections change fast with the speed).
            const auto tooLight = [&](double w)
            {
                net.sinkerWeightN = w;
                const auto shape = environment::NetShape::solve(cageWith(net), flow);
                loss = plannedLoss(*shape);
                return loss > target || narrowest(*shape) < kNetNarrowest;
            };
            if (tooLight(weight))
            {
                double lo = weight;
                double hi = 2.0 * weight;
                while (tooLight(hi) && hi < 64.0 * lightest)
                    hi *= 2.0;
                for (int i = 0; i < 10; ++i)
                {
                    const double mid = std::sqrt(lo * hi);
                    (tooLight(mid) ? lo : hi) = mid;
                }
                weight = hi;
                tooLight(weight);
            }
        }
        net.sinkerWeightN = std::ceil(weight / 100.0) * 100.0;
        net_ = net;
        if (seaCurrent_)
            holdDeformedNet(net, speed + kNetSpeedMargin);
        netDescription_ = fmt::format(
            " A deforming net: solidity {:g}, sinker weight {:.0f} N ({:.0f} kg/m in water), {:.0f} % of the cage "
            "given up to the planners at the strongest current ({:.2f} m/s).",
            net.solidity, net.sinkerWeightN, net.sinkerWeightN / (kGravity * 2.0 * kPi * cage_.radius), 100.0 * loss,
            speed);
    }

    /// Widens the bounds (drawn round the rigid cage) to hold the deformed wall: the downstream
    /// wall bulges beyond the rigid radius, and a vehicle inside the net must not leave the bounds
    /// there. The farthest the wall gets from the axis at kNetBoundsSpeeds shares of @p strongest
    /// (m/s), taken in every direction, since the current may turn.
    void holdDeformedNet(const environment::NetSpec &net, double strongest)
    {
        environment::NetFlow flow = siteFlow();
        const Cage cage = cageWith(net);
        double farthest = cage_.radius;
        for (int i = 1; i <= kNetBoundsSpeeds; ++i)
        {
            flow.speed = strongest * i / kNetBoundsSpeeds;
            farthest = std::max(farthest, environment::NetShape::solve(cage, flow)->maxRadius());
        }
        const double half = std::ceil(100.0 * (farthest + 1.0)) / 100.0;
        bounds_.min.head<2>() = cm(Vec3(cage_.centre.x() - half, cage_.centre.y() - half, 0.0)).head<2>();
        bounds_.max.head<2>() = cm(Vec3(cage_.centre.x() + half, cage_.centre.y() + half, 0.0)).head<2>();
    }

    // --- the file -----------------------------------------------------------------------
    GeneratedScenario finish()
    {
        Scenario s;
        s.name = fmt::format("random_{}", seed_);
        int goals = 0;
        for (const VehicleSpec &v : vehicles_)
            goals += static_cast<int>(v.goals.size());
        s.description = fmt::format(
            "Random fish-cage scenario (auvplan scenario generator v{}, seed {}): a cage {:g} m in diameter and "
            "{:g} m deep, {} static obstacle(s), {} moving obstacle(s), {} point(s) of interest, {} vehicle(s), {} "
            "goal(s).",
            kGeneratorVersion, seed_, 2.0 * cage_.radius, cage_.depth, obstacles_.size(), moving_.size(), pois_.size(),
            vehicles_.size(), goals);
        WorldDescription d;
        d.current = seaCurrent_;
        s.sensors = seaSensors_;
        if (options_.sea.enabled)
            s.description += fmt::format(" In the sea: a {:.2f} m/s current, {} vehicles{}.",
                                         seaCurrent_ ? seaCurrent_->velocity.norm() : 0.0, options_.sea.vehicleModel,
                                         seaSensors_ ? ", sensors with range and noise" : "");
        d.bounds = bounds_;
        d.cage = cageWith(net_);
        d.obstacles = obstacles_;
        d.movingObstacles = moving_;
        d.pointsOfInterest = pois_;
        s.world = World::create(std::move(d));
        if (net_)
            s.description += netDescription_;
        s.vehicles = vehicles_;
        s.planner = planner_;
        if (options_.sea.enabled && options_.sea.planningModel)
            s.planner.local.model = options_.sea.planningModel;
        if (options_.solver)
            s.planner.local.solver = options_.solver;
        if (options_.sea.enabled && options_.sea.prediction)
            s.planner.prediction = *options_.sea.prediction;
        s.limits = limits_;
        if (options_.fish)
        {
            Random r(seed_ ^ 0xf154f154f154f154ull);
            fish::SchoolSpec school;
            school.speedBlS = cm(r.uniform(0.3, 0.9));
            const double band = std::min(cm(r.uniform(6.0, 10.0)), cage_.depth - 2.0);
            school.depthMin = cm(r.uniform(1.0, std::max(1.0, cage_.depth - 1.0 - band)));
            school.depthMax = cm(school.depthMin + band);
            school.reactionDistance = cm(r.uniform(2.0, 4.0));
            s.fish = school;
            s.description += fmt::format(" A school of {} fish at {:g} body lengths per second, {:g}-{:g} m deep.",
                                         school.count, school.speedBlS, school.depthMin, school.depthMax);
        }

        GeneratedScenario out;
        out.seed = seed_;
        out.comments.header = fmt::format(
            "Generated by auvplan's scenario generator (version {}) from seed {}.\n"
            "Replay: auvplan run {}.yaml --deterministic{}",
            kGeneratorVersion, seed_, s.name,
            dropped_ > 0 ? fmt::format("\n{} static obstacle(s) were dropped to leave every vehicle a goal.", dropped_)
                         : std::string());
        out.comments.obstacles = obstacleComments_;
        out.comments.movingObstacles = movingComments_;
        out.comments.pointsOfInterest = poiComments_;
        out.text = writeScenarioText(s, out.comments);
        LoadResult loaded = loadScenarioText(out.text, s.name + ".yaml");
        if (!loaded.ok())
            throw std::logic_error(fmt::format("scenario generator: seed {}: the generated file is invalid:\n{}", seed_,
                                               loaded.errorText()));
        out.scenario = std::move(*loaded.scenario);
        return out;
    }

    std::uint64_t seed_;
    GeneratorOptions options_;
    Random random_;
    CageFrame cage_;
    Aabb bounds_;
    std::vector<VehicleSpec> vehicles_;
    std::vector<int> goalCounts_;
    std::vector<environment::StaticShape> obstacles_;
    std::vector<std::string> obstacleComments_;
    std::vector<MovingObstacle> moving_;
    std::vector<std::string> movingComments_;
    std::vector<Vec3> pois_;
    std::vector<std::string> poiComments_;
    PlannerSpec planner_;
    Limits limits_;
    environment::WorldPtr staticWorld_;
    std::vector<std::unique_ptr<ReachabilityGrid>> grids_;
    int dropped_{0};
    std::optional<environment::CurrentSpec> seaCurrent_;
    std::optional<SensorSpec> seaSensors_;
    std::optional<environment::NetSpec> net_;
    std::string netDescription_;
};
} // namespace

std::string GeneratorOptions::validate() const
{
    std::string why;
    const auto require = [&why](bool ok, const char *text)
    {
        if (!ok)
            why += (why.empty() ? "" : "; ") + std::string(text);
    };
    require(minCageDiameter > 0.0 && minCageDiameter <= maxCageDiameter, "cage diameters must be 0 < min <= max");
    require(
        minCageDepth > 2.0 * (1.5 + 0.7 + freeMargin) && minCageDepth <= maxCageDepth,
        "cage depths must leave room for a vehicle (min > 2 (net clearance + radius + free margin)) and min <= max");
    require(minCageDiameter > 4.0 * (1.5 + 0.7 + freeMargin), "the smallest cage must leave room for a vehicle");
    require(maxVehicles >= 1, "maxVehicles must be >= 1");
    require(maxGoals >= 1, "maxGoals must be >= 1");
    require(maxStaticObstacles >= 0 && maxMovingObstacles >= 0 && maxPointsOfInterest >= 0,
            "obstacle and point counts must be >= 0");
    require(maxObstacleSpeed >= 0.2, "maxObstacleSpeed must be >= 0.2 m/s");
    require(freeMargin >= 0.0 && movingStartMargin >= 0.0 && vehicleSeparation >= 0.0 && goalSeparation >= 0.0,
            "margins must be >= 0");
    require(reachabilityCell > 0.1, "reachabilityCell must be > 0.1 m");
    require(!net || sea.enabled, "a deforming net (net) needs the sea (sea.enabled): it deforms with the current");
    return why;
}

std::uint64_t campaignScenarioSeed(std::uint64_t campaignSeed, std::size_t index)
{
    return campaignSeed + static_cast<std::uint64_t>(index);
}

GeneratedScenario generateScenario(std::uint64_t seed, const GeneratorOptions &options)
{
    if (const std::string why = options.validate(); !why.empty())
        throw std::invalid_argument("scenario generator options: " + why);
    return Generator(seed, options).run();
}

} // namespace auvplan::mission
