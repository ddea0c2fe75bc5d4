#pragma once
/**
 * @file OmplRandomSession.h
 * @brief Seeding OMPL so that a plan depends on its seed only (internal to the OMPL planner).
 *
 * OMPL draws every random number from ompl::RNG instances. Each instance is seeded, when it
 * is constructed, from one process-wide seed generator, and planners, samplers, the path
 * simplifier and the informed samplers each construct their own, some of them lazily inside
 * solve(). OMPL 1.5's RNG::setSeed() reseeds that generator even after seeds were handed out
 * (it logs an error and goes on). So a plan is reproducible, in the same process and across
 * processes, when
 *  1. the generator is reseeded from the request's seed right before the plan's OMPL objects
 *     (space, planner, simplifier) are built, and
 *  2. nothing else constructs an RNG until the plan is over.
 * An OmplRandomSession does both: it holds a process-wide lock for the whole plan (OMPL
 * plans in one process therefore run one at a time) and reseeds the generator. On top of
 * that, the plan's uniform state samplers get a local seed derived from the request seed
 * (samplerSeed()), so the bulk of the sampling does not even depend on how many RNGs OMPL
 * constructs internally.
 *
 * Planning must also end for a reason that does not depend on the clock (first solution,
 * cost threshold, convergence, a planner that finishes by itself): a plan cut by its time
 * limit depends on how fast the machine ran. Planners that run threads (PRM, PRMstar,
 * LazyPRM*, SPARS, SPARStwo grow a roadmap in one thread and look for a solution in another)
 * are not reproducible either.
 */

#include <cstdint>
#include <mutex>

namespace auvplan::global
{
/** @brief RAII: the process-wide OMPL randomness lock plus a reseeded OMPL seed generator. */
class OmplRandomSession
{
public:
    /** @brief Blocks until no other OMPL plan runs, then reseeds OMPL from @p seed. */
    explicit OmplRandomSession(std::uint64_t seed);
    OmplRandomSession(const OmplRandomSession &) = delete;
    OmplRandomSession &operator=(const OmplRandomSession &) = delete;

    /** @brief The next seed for a state sampler of this plan (deterministic, never 0). */
    std::uint32_t samplerSeed();

    /** @brief A 32-bit seed OMPL accepts (1 .. 2^31 - 1) derived from @p seed by a hash. */
    static std::uint32_t omplSeed(std::uint64_t seed);

private:
    std::unique_lock<std::mutex> lock_;
    std::uint64_t state_;
};

/**
 * @brief Quiets OMPL's console once per process: log level at most LOG_WARN, and the
 *        "Random number generation already started" error of the per-plan reseed dropped.
 *        Other messages go to the output handler that was installed before.
 */
void quietOmplConsole();

} // namespace auvplan::global
