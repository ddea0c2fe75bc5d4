#pragma once
/**
 * @file ScenarioGenerator.h
 * @brief Seeded random fish-farm scenarios for reliability campaigns (`auvplan campaign`).
 *
 * A scenario is a net cage of a real size (20-50 m in diameter, 15-48 m deep) with what is
 * found in one: buoys and ballast weights (spheres, some on or through the net), feed pipes,
 * beams through the net and sensor frames (boxes), fish schools circling or swimming back and
 * forth and ROVs crossing (the three motion models, at most ~1.5 m/s), points of interest on
 * or near the net and on structures, 1-3 vehicles (0.3-0.7 m radius, 0.6-1.5 m/s) with 1-4
 * goals each, and planner settings around the thesis's (some with turn or climb limits, known
 * motion prediction or opportunistic inspection).
 *
 * Every scenario is valid by the contract and fair:
 *  - starts and goals keep `freeMargin` of static clearance (beyond the vehicle radius and the
 *    net clearance); starts are `vehicleSeparation` apart and `movingStartMargin` from every
 *    moving obstacle at t = 0;
 *  - every goal is connected to its vehicle's start through free water: a flood fill over a
 *    grid of `reachabilityCell` metres, cells and the segments between them checked exactly
 *    (World::segmentIsFree). Goals in pockets walled off by structures and the net are not
 *    generated (a planner cannot reach them; the grid may also reject goals reachable only
 *    through passages narrower than about one cell);
 *  - goals of different vehicles keep apart (a vehicle parks at its last goal);
 *  - no moving obstacle parks for good: circling schools circle past the time limit,
 *    oscillations repeat, crossing ROVs leave;
 *  - the time limit is three times a straight-line estimate of the mission plus a minute.
 * Nothing else is excluded, and some hard cases are made on purpose: a structure on the
 * straight line of a leg (for up to one leg per vehicle, when the scenario stays fair), ROVs
 * and schools aimed at where a vehicle would be if it flew straight; obstacles may crowd the
 * vehicles, moving obstacles may be faster than the vehicles and cross their goals, points of
 * interest may be impossible to observe (on the net, closer than the net clearance allows).
 *
 * The same seed gives the same file with the same generator version (kGeneratorVersion);
 * the file, not the seed, is what replays a run across versions.
 */

#include "scenario/Scenario.h"
#include "scenario/ScenarioWriter.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace auvplan::mission
{
/** @brief Bumped whenever the same seed would give a different scenario. */
inline constexpr int kGeneratorVersion = 1;

/** @brief What the generator draws from. Aggregate with defaults; validate() explains. */
/** @brief The sea a generated scenario gets on top of its world (issue 14), drawn from its own
 *         random stream so that the same seed gives the same cage, obstacles and goals with the
 *         sea as without (a like-for-like comparison). */
struct SeaOptions
{
    bool enabled{false};
    double maxCurrent{0.5};       ///< m/s: surface speeds uniform in [0, this], any direction
    double profileShare{0.4};     ///< share of scenarios with a depth profile (factor 0.4-0.9 at the bottom)
    double tidalShare{0.3};       ///< ... with a tide (amplitude up to 30 % of the speed)
    double gaussMarkovShare{0.4}; ///< ... with a Gauss-Markov variation (sigma 0.01-0.05, tau 30-120 s)
    std::string vehicleModel{"bluerov2_heavy"}; ///< every vehicle's model
    double minSpeed{0.3};                       ///< m/s, cruise speeds uniform in [min, max]
    double maxSpeed{0.6};
    /// m/s, a finned vehicle's (the REMUS 100's) cruise speeds instead: its fins steer only
    /// above about 0.5 m/s through the water (dynamics::ControlGains::minimumSpeed), and a
    /// torpedo cruises near its nominal speed (1.54 m/s for the REMUS 100, Prestero 2001).
    double finnedMinSpeed{1.0};
    double finnedMaxSpeed{1.5};
    bool sensors{true}; ///< range 10-30 m, position noise 0-0.2 m, 2/5/10 Hz, navigation noise 0-0.1 m
    /// planner.local.model of every scenario; none: the default (dynamic for these vehicles)
    std::optional<local::PlanningModel> planningModel;
    /// planner.prediction of every scenario: periodic (coordinated-turn tracks, and a track that
    /// repeats itself predicted by its history: on 1,000 fresh sea scenarios 4 with a collision
    /// against 9 with coordinated_turn alone, which left 1 against constant_velocity's 3 on the
    /// 1,000 from 100001; docs/benchmarks.md section 7); none: drawn (constant_velocity, or
    /// known_motion, which sensors ignore)
    std::optional<Prediction> prediction{Prediction::Periodic};
};

struct GeneratorOptions
{
    double minCageDiameter{20.0}; ///< m
    double maxCageDiameter{50.0}; ///< m
    double minCageDepth{15.0};    ///< m
    double maxCageDepth{48.0};    ///< m
    int maxVehicles{3};           ///< 1 .. this many vehicles
    int maxGoals{4};              ///< 1 .. this many goals per vehicle
    int maxStaticObstacles{8};    ///< 0 .. this many spheres and boxes (plus up to one per vehicle in the way of a leg)
    int maxMovingObstacles{4};    ///< 0 .. this many moving obstacles
    int maxPointsOfInterest{6};   ///< 0 .. this many points of interest
    double maxObstacleSpeed{1.5}; ///< m/s, fastest moving obstacle
    double freeMargin{1.0};       ///< m of static clearance around starts and goals
    double movingStartMargin{3.0}; ///< m between a start and every moving obstacle at t = 0 (surfaces)
    double vehicleSeparation{2.0}; ///< m between the vehicles' starts (surfaces)
    double goalSeparation{2.0};    ///< m between goals of different vehicles (surfaces), and between consecutive goals
    double reachabilityCell{1.0};  ///< m, grid of the reachability flood fill
    SeaOptions sea;                ///< the sea (off: still water, kinematic vehicles, exact perception)
    /** A school of 1,000 fish in every cage (issue 16): 0.5 m salmon at 0.3-0.9 body lengths per
        second (Johansson et al. 2014), a depth band of 6-10 m inside the cage, reaction
        distance 2-4 m; drawn from a stream of its own (the rest of the scenario is the seed's). */
    bool fish{false};
    /** A deforming net in every cage (`world.cage.net`; issue 16); needs the sea. Solidity
        0.15-0.3 (typical nets, aquaculture.md) and a sinker weight of at least 25 kg/m of
        circumference in water (the low end of López et al. 2015's 25-50 kg/m). It is more where,
        at the site's strongest current (+ 0.01 m/s), the planners would otherwise give up more
        than a drawn 10-40 % of the cage (the tables' volume, NetShape::tableVolume; the range of
        volume losses Lader et al. 2008 and Klebert et al. 2014 measured on full-scale cages), or
        the wall would come closer than 60 % of the radius to the axis: a farm weights its net for
        its site. Starts and goals keep their free margin to the planners' envelope of the net
        over an hour. Drawn from a stream of its own. */
    bool net{false};
    /** With net: `world.cage.net.calibration` of every net (the weight is drawn with it). With
        full_scale, a deep, narrow cage may stay held at the calibration's half-radius limit up to
        the heaviest weight the generator tries (64 times the lightest); it then keeps that. */
    environment::NetCalibration netCalibration{environment::NetCalibration::FullScale};
    /** planner.local.solver of every scenario (issue 18); none: the default (fast), left out of the file. */
    std::optional<local::NlpBackend> solver;

    /** @brief Empty when valid, else what is wrong. */
    std::string validate() const;
};

/** @brief A generated scenario. */
struct GeneratedScenario
{
    std::uint64_t seed{0};
    std::string text;  ///< the scenario file (auvplan-scenario/1)
    Scenario scenario; ///< loadScenarioText(text), so exactly what a run of the file sees
    ScenarioComments comments;
};

/**
 * @brief The seed of scenario @p index of a campaign with seed @p campaignSeed:
 *        campaignSeed + index (so that scenario names read random_<seed> in order, and any
 *        shard derives the same seeds).
 */
std::uint64_t campaignScenarioSeed(std::uint64_t campaignSeed, std::size_t index);

/**
 * @brief The scenario of @p seed, named `random_<seed>`. Throws std::invalid_argument for
 *        invalid options, std::logic_error when the generated file does not load (a
 *        generator defect).
 */
GeneratedScenario generateScenario(std::uint64_t seed, const GeneratorOptions &options = {});

} // namespace auvplan::mission
