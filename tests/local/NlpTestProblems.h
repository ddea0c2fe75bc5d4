#pragma once
// Small NLPs both solver backends are tested on (IpoptSolverTest.cpp, NloptSolverTest.cpp).
#include "local/NmpcProblem.h"

namespace auvplan::local::test
{
/// A straight leg (0, 0, 2) -> (10, 0, 2) in @p intervals, the initial guess zig-zagging off it.
inline NmpcProblemSpec straightProblem(int intervals)
{
    NmpcProblemSpec spec;
    spec.start = Vec3(0, 0, 2);
    spec.end = Vec3(10, 0, 2);
    spec.intervals = intervals;
    for (int i = 0; i <= intervals; ++i)
        spec.initialGuess.push_back(spec.start + (spec.end - spec.start) * (double(i) / intervals) +
                                    Vec3(0, 0.3 * (i % 2), 0));
    return spec;
}

/// A sphere right on the straight line (thesis Figure 6), sampled at the states and the
/// segment midpoints.
inline NmpcProblemSpec obstacleOnTheLine()
{
    NmpcProblemSpec spec = straightProblem(10);
    NlpObstacle o;
    o.center = Vec3(5, 0.05, 2);
    o.keepOut = 1.5;
    spec.obstacles = {o};
    for (int i = 0; i < spec.intervals; ++i)
        for (const double a : {0.0, 0.5})
            if (i > 0 || a > 0)
                spec.clearanceTerms.push_back({0, i, a});
    // Start off the line so the solver knows which side to take.
    for (std::size_t i = 1; i + 1 < spec.initialGuess.size(); ++i)
        spec.initialGuess[i].y() = 0.5;
    return spec;
}

} // namespace auvplan::local::test
