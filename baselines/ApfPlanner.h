#pragma once
/**
 * @file ApfPlanner.h
 * @brief An artificial potential field local planner (Khatib's method, the classic baseline
 *        the thesis discusses in Section 5.1), behind the same LocalPlanner interface as the
 *        NMPC: `planner.local.algorithm: apf`.
 *
 * Each cycle the path x_0 .. x_N follows the negative gradient of
 *   U(p) = k_att |p - c(p)|                                  (attraction to a carrot point c
 *                                                             a lookahead ahead on the global path)
 *        + sum_j 1/2 eta (1/d_j(p) - 1/d_0)^2   for d_j < d_0 (repulsion from every obstacle,
 *                                                             the net and moving obstacles at
 *                                                             their predicted positions)
 * in steps of |k|. It stops early at a local minimum (the field's known weakness, for example
 * in narrow passages). Every path passes the same checks as the NMPC's (PlanCheck.h); when it
 * does not, the planner holds or evades.
 */

#include "local/LocalPlanner.h"

namespace auvplan::baselines
{
using local::LocalPlanner;
using local::LocalPlannerSettings;
using local::LocalPlanRequest;
using local::LocalPlanResult;
using local::Path;
using local::Polyline;
using local::ProgressMonitor;
using local::Vec3;

/** @brief Parameters of the potential field. */
struct ApfOptions
{
    double attraction{1.0};    ///< k_att
    double repulsion{2.0};     ///< eta
    double influence{2.5};     ///< d_0, m of clearance beyond which obstacles do not repel
    double lookahead{3.0};     ///< m along the global path to the carrot point
    double minimumForce{1e-3}; ///< below this the field is at a local minimum

    /** @brief Empty when valid, else what is wrong. */
    std::string validate() const;

    /** @brief The defaults with @p given applied (`planner.local.options` of "apf": attraction,
     *         repulsion, influence, lookahead, minimum_force); @p problems receives what is wrong. */
    static ApfOptions read(const PlannerOptions &given, std::vector<OptionProblem> *problems = nullptr);
};

class ApfPlanner final : public LocalPlanner
{
public:
    ApfPlanner(environment::WorldPtr world, LocalPlannerSettings settings, ApfOptions options = {});

    std::string name() const override { return "apf"; }
    void setReference(const Path &reference) override;

    /** @brief The field's force (negative gradient of U) at @p p for predictions at time @p t. */
    Vec3 force(const Vec3 &p, double progress, double t, const LocalPlanRequest &request) const;

protected:
    LocalPlanResult solve(const LocalPlanRequest &request) override;

private:
    ApfOptions options_;
    Polyline reference_;
    double progress_{0.0};
    ProgressMonitor progressMonitor_;
};

} // namespace auvplan::baselines
