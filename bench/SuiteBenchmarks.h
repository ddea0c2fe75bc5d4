#pragma once
/**
 * @file SuiteBenchmarks.h
 * @brief The side-by-side benchmarks of docs/benchmarks.md besides the NMPC one
 *        (NmpcBenchmark.h): world size, local planners on missions, whole missions.
 */

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace auvplan::bench
{
// --- Scaling with world size ------------------------------------------------------------

/** @brief One world size. */
struct ScalingRow
{
    int obstacles{0}; ///< total in the world: half static (spheres and boxes), half moving
    int cycles{0};
    double p50Ms{0.0};
    double p95Ms{0.0};
    double meanObstaclesInNlp{0.0}; ///< after culling (static and predicted)
    double meanConstraints{0.0};
    bool reached{false};
    double minClearance{0.0};
};

/**
 * @brief The NMPC flying the same 40 m route through the same cluttered core (nine spheres
 *        along the route, two moving obstacles crossing it), in a cage of radius 150 m whose
 *        other obstacles (static and moving, 50/50) are at least 12 m from the route. With
 *        sound culling the far ones never enter the NLP: time per cycle stays flat.
 */
std::vector<ScalingRow> runScalingBenchmark(const std::vector<int> &sizes, int maxCycles = 0);
std::string toMarkdown(const std::vector<ScalingRow> &rows);

// --- Local planners on missions -----------------------------------------------------------

/** @brief One local planner on one scenario. */
struct LocalPlannerRow
{
    std::string planner;
    std::string scenario;
    bool success{false};
    int goalsReached{0};
    int goalsTotal{0};
    bool collided{false};
    double pathLength{0.0};
    double minClearance{0.0};
    double p50Ms{0.0};
    double p95Ms{0.0};
    int poisObserved{0};
    int poisTotal{0};
    std::string failure;
};

/**
 * @brief Every planner on every scenario file and on @p randomCount random scenarios from the
 *        scenario generator (seeds derived from @p randomSeed); in this process, deterministic mode.
 */
std::vector<LocalPlannerRow>
runLocalPlannerBenchmark(const std::vector<std::string> &planners, const std::vector<std::string> &scenarioFiles,
                         int randomCount, std::uint64_t randomSeed,
                         const std::function<void(const LocalPlannerRow &)> &progress = {});
std::string toMarkdown(const std::vector<LocalPlannerRow> &rows);

// --- What the NMPC assumes: kinematic against dynamic -----------------------------------

/** @brief One planning model on one scenario (the nmpc local planner). */
struct PlanningModelRow
{
    std::string scenario;
    std::string model; ///< "kinematic", "kinematic+margin" (the dynamic model's tracking margin added), "dynamic"
    bool success{false};
    int goalsReached{0};
    int goalsTotal{0};
    bool collided{false};
    double minClearance{0.0}; ///< m, against the true world
    double trackingRms{0.0};  ///< m, largest over the vehicles
    double trackingMax{0.0};  ///< m
    double missionTimeS{0.0}; ///< simulated
    double energyJ{0.0};      ///< all vehicles
    double p50Ms{0.0};        ///< per cycle
    double p95Ms{0.0};
    double realTimeFactor{0.0}; ///< simulated / wall, deterministic, in this process
    int horizon{0};             ///< N
    std::string failure;
};

/**
 * @brief The nmpc local planner under each of @p models (kinematic, kinematic+margin, dynamic)
 *        on the same scenarios: the files and @p randomCount generated sea scenarios (seeds from
 *        @p randomSeed, current up to @p maxCurrent), with the horizon set to @p horizon when it
 *        is > 0; deterministic, in this process. Scenarios with a kinematic vehicle are skipped.
 */
std::vector<PlanningModelRow>
runPlanningModelBenchmark(const std::vector<std::string> &models, const std::vector<std::string> &scenarioFiles,
                          int randomCount, std::uint64_t randomSeed, double maxCurrent, int horizon,
                          const std::function<void(const PlanningModelRow &)> &progress = {});
std::string toMarkdown(const std::vector<PlanningModelRow> &rows);

/** @brief One disturbance weight on one scenario with fish (the nmpc local planner). */
struct DisturbanceRow
{
    std::string scenario;
    double weight{0.0};      ///< planner.local.disturbance_weight
    double routeWeight{0.0}; ///< planner.global.disturbance_weight
    bool success{false};
    int goalsReached{0};
    int goalsTotal{0};
    bool collided{false}; ///< against the true world (the true net, when it deforms)
    int contacts{0};
    double disturbance{0.0}; ///< fish-seconds within the reaction distance
    double missionTimeS{0.0};
    double p95Ms{0.0};
    std::string failure;
};

/**
 * @brief The nmpc local planner with each of @p weights as its disturbance weight, and the
 *        global route with the same element of @p routeWeights (empty: 0 for all; else as many
 *        as @p weights, or std::invalid_argument), on the same scenarios: the files (a school of
 *        the contract's defaults added where they have none) and @p randomCount generated sea
 *        scenarios with fish (seeds from @p randomSeed); deterministic, in this process.
 */
std::vector<DisturbanceRow> runDisturbanceBenchmark(const std::vector<double> &weights,
                                                    const std::vector<double> &routeWeights,
                                                    const std::vector<std::string> &scenarioFiles, int randomCount,
                                                    std::uint64_t randomSeed,
                                                    const std::function<void(const DisturbanceRow &)> &progress = {});
std::string toMarkdown(const std::vector<DisturbanceRow> &rows);

// --- Whole missions ---------------------------------------------------------------------

/** @brief One scenario flown by the `auvplan` binary in its own process. */
struct MissionRow
{
    std::string scenario;
    bool success{false};        ///< every repetition succeeded
    int successes{0};           ///< repetitions that succeeded (real-time runs differ from run to run)
    double simulatedS{0.0};     ///< median over the repetitions
    double wallS{0.0};          ///< median over the repetitions
    double realTimeFactor{0.0}; ///< median simulated / median wall
    double peakRssMb{0.0};      ///< maximum resident set size of the process
    double globalPlanningS{0.0};
    double localP50Ms{0.0}; ///< of the last repetition
    double localP95Ms{0.0}; ///< of the last repetition
    int repetitions{0};
};

/**
 * @brief Runs `@p auvplanBinary run FILE --quiet` @p repetitions times per scenario (real-time
 *        mode, as a user runs it) and reads wall time and peak memory from the child's rusage.
 */
std::vector<MissionRow> runMissionBenchmark(const std::string &auvplanBinary,
                                            const std::vector<std::string> &scenarioFiles, int repetitions,
                                            const std::function<void(const MissionRow &)> &progress = {});
std::string toMarkdown(const std::vector<MissionRow> &rows);

} // namespace auvplan::bench
