#pragma once
/**
 * @file NmpcProblem.h
 * @brief The NMPC path-planning NLP of the thesis (eq. 2-7), with its derivatives.
 *
 * States s_0 .. s_n in R^3; s_0 = x_init (the vehicle, eq. 4) and s_n = x_N (the horizon
 * end, eq. 4) are fixed, s_1 .. s_{n-1} are the decision variables (3(n-1) of them, plus one
 * slack when active perception is on).
 *
 *   minimise   sum_{i=0}^{n-1} ||s_{i+1} - s_i||^2  + w_obs * sigma                 (eq. 3)
 *              [+ the fish disturbance cost, DisturbanceTerm, when the spec has one]
 *              [+ w_f sum_{i=1}^{n-1} ||s_i - r_i||^2, FollowTerm: the reference held (net following)]
 *   subject to, for every clearance term (obstacle j, sample p = (1-a) s_i + a s_{i+1}):
 *                ||p - c_j||^2 >= R_j^2               sphere j, R_j = r_j + r_robot + margin
 *                                                     (a = 0: eq. 5; a = 1/2: eq. 6)
 *                sd_box_j(p)   >= R_j                 box j (signed distance, C^1 outside)
 *              (x_i - cx)^2 + (y_i - cy)^2 <= Rc^2    cage net wall, every free state (a cone when
 *                                                     the deformed wall leans: cageSlope)
 *              lower <= s_i <= upper                  bounds and net bottom (variable bounds)
 *              l_min^2 <= ||s_{i+1} - s_i||^2 <= L^2  segment length (L keeps culling sound;
 *                                                     l_min, with the turn limit, makes it exact)
 *              ||s_{i+1} - 2 s_i + s_{i-1}||^2 <= T   turn limit (optional; see below)
 *              tan^2(phi) |d_xy|^2 - d_z^2 >= 0       climb/dive limit on d = s_{i+1} - s_i (optional)
 *              ||s_k - x_poi||^2 >= (r_robot + m)^2   active perception, lower part of eq. 7
 *              ||s_k - x_poi||^2 - sigma <= (r_robot + d_obsrv)^2, sigma >= 0   upper part, soft
 *              |w_i|^2 <= U^2, thrustUse_i <= share     the dynamic formulation (NmpcDynamics.h)
 *
 * The turn limit bounds the second difference: for consecutive segments of equal length l
 * meeting at angle theta, ||d_i - d_{i-1}||^2 = 2 l^2 (1 - cos theta), so T = 2 l^2 (1 - cos
 * theta_max) limits the angle at the nominal spacing while keeping the constraint convex; with
 * every segment at least l long (l_min = l) the angle is at most theta_max for any lengths,
 * since ||b - a||^2 = (|a| - |b|)^2 + 2 |a| |b| (1 - cos theta) >= 2 l^2 (1 - cos theta).
 *
 * Every constraint is g = phi(p) (- sigma) where p = sum_m w_m s_m + offset is a linear
 * combination of at most three states, so values, the sparse Jacobian and the sparse Hessian
 * of the Lagrangian all come from phi, its gradient and its Hessian in R^3. The Hessian is
 * block-banded (3 x 3 blocks, bandwidth 1, or 2 with the turn limit).
 *
 * This class knows nothing about Ipopt: see IpoptSolver.h for the adapter.
 */

#include "environment/Geometry.h"
#include "local/NmpcDynamics.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace auvplan::local
{
using environment::Vec3;

/** @brief An obstacle as the NLP sees it, already inflated by the radius and margins to keep. */
struct NlpObstacle
{
    enum class Shape
    {
        Sphere, ///< keep ||p - center|| >= keepOut
        Box,    ///< keep sd_box(p) >= keepOut
    };
    Shape shape{Shape::Sphere};
    Vec3 center{Vec3::Zero()}; ///< sphere centre
    Vec3 min{Vec3::Zero()};    ///< box corner
    Vec3 max{Vec3::Zero()};    ///< box corner
    double keepOut{0.0};       ///< sphere: distance from the centre; box: distance from the surface
    int source{-1}; ///< static obstacle index (then World::coverBoxes() after them), or -(1 + moving obstacle id)
};

/** @brief One clearance constraint: obstacle @c obstacle at p = (1 - alpha) s_i + alpha s_{i+1}. */
struct ClearanceTerm
{
    int obstacle{0};
    int segment{0}; ///< i in [0, n - 1]
    double alpha{0.0};
};

/** @brief Active perception (eq. 7) on one state. */
struct PerceptionTerm
{
    Vec3 point{Vec3::Zero()}; ///< the point of interest x_k
    int state{1};             ///< the state pulled towards it (1 .. n-1)
    double minDistance{0.0};  ///< r_robot (+ margin): do not touch
    double maxDistance{0.0};  ///< r_robot + d_obsrv: close enough to observe
    double weight{100.0};     ///< penalty on the slack of the upper bound (exact penalty)
};

/**
 * @brief The fish disturbance cost (issue 16), added to the objective:
 *          sum over free states i and fish cells c of  w_c (1 - ||s_i - c_c||^2 / R^2)^3
 *        where ||s_i - c_c|| < R (twice continuously differentiable, zero at R and beyond).
 *        w_c is the cost weight times the cell's fish and the vehicle's speed factor.
 */
struct DisturbanceTerm
{
    std::vector<Vec3> centres;
    std::vector<double> weights;
    double radius{3.0}; ///< R: the distance at which the fish react
};

/**
 * @brief Holding the reference (issue 17's net following): w sum over the free states of
 *        ||s_i - r_i||^2, r_i the reference's point at the same share of the horizon. Convex,
 *        with the constant Hessian 2 w I on the diagonal blocks.
 */
struct FollowTerm
{
    std::vector<Vec3> points; ///< r_0 .. r_n (r_0 and r_n are not used)
    double weight{0.0};
};

/** @brief Everything that defines one NLP. */
struct NmpcProblemSpec
{
    Vec3 start{Vec3::Zero()};       ///< s_0 = x_init
    Vec3 end{Vec3::Zero()};         ///< s_n = x_N
    int intervals{1};               ///< n >= 1
    std::vector<Vec3> initialGuess; ///< n + 1 states (s_0 and s_n are ignored)

    std::vector<NlpObstacle> obstacles;
    std::vector<ClearanceTerm> clearanceTerms;

    environment::Aabb stateBounds; ///< box every free state stays in (bounds, net bottom)
    bool hasStateBounds{false};

    std::optional<Eigen::Vector2d> cageCenter; ///< net axis when there is a cage
    double cageMaxRadius{0.0};                 ///< Rc: the radius the vehicle centre stays within (at cageDepth)
    /** dRc/dz: a leaning wall (a deformed net, NetShape::inscribed) makes the row a cone,
        sqrt(dx^2 + dy^2 + eps^2) - slope (z - cageDepth) <= Rc; 0: the cylinder (x - cx)^2 + (y - cy)^2 <= Rc^2. */
    double cageSlope{0.0};
    double cageDepth{0.0}; ///< z where the cone's radius is Rc

    std::optional<double> maxSegmentLength;    ///< L
    std::optional<double> minSegmentLength;    ///< keeps segments long enough for the turn limit to hold
    std::optional<double> maxSecondDifference; ///< T (turn limit), see the file comment
    /** The first turn term's bound (from initialDirection) when it differs from T: a turn radius
        limits the turn from a heading to half a chord's corner (LocalPlannerSettings::headingTurnLimit). */
    std::optional<double> maxInitialDifference;
    std::optional<Vec3> initialDirection;  ///< unit heading at s_0 for the first turn term
    double nominalSegmentLength{1.0};      ///< l used with initialDirection
    std::optional<double> maxClimbTangent; ///< tan(phi_max)

    std::optional<PerceptionTerm> perception;

    /// The dynamic formulation (planner.local.model: dynamic); needs minSegmentLength > 0.
    std::optional<DynamicTerms> dynamic;
    /// The fish disturbance cost (planner.local.disturbance_weight), in the objective only.
    std::optional<DisturbanceTerm> disturbance;
    /// Holding the reference (LocalPlanRequest::followWeight), in the objective only.
    std::optional<FollowTerm> follow;

    /** @brief Empty when consistent, else what is wrong. */
    std::string validate() const;
};

/** @brief The NLP: sizes, bounds, values and exact sparse derivatives. */
class NmpcProblem
{
public:
    /** @brief What a constraint row is; exposed for diagnostics and tests. */
    enum class RowKind
    {
        SphereClearance,
        BoxClearance,
        CageWall,
        SegmentLength,
        Turn,
        Climb,
        PerceptionNear,
        PerceptionFar,
        WaterSpeed, ///< dynamic: |w_i|^2 <= U^2
        Thrust,     ///< dynamic: the thrust the reduced model needs at a corner
        Fin,        ///< dynamic, finned vehicle: the turn through the water its fins must give at a corner
    };

    explicit NmpcProblem(NmpcProblemSpec spec);

    int numVariables() const { return numVariables_; }
    int numConstraints() const { return static_cast<int>(rows_.size()); }
    int numJacobianNonzeros() const { return static_cast<int>(jacobianRows_.size()); }
    int numHessianNonzeros() const { return static_cast<int>(hessianRows_.size()); }
    int intervals() const { return spec_.intervals; }
    const NmpcProblemSpec &spec() const { return spec_; }
    bool hasSlack() const { return spec_.perception.has_value(); }

    void variableBounds(double *lower, double *upper) const;
    void constraintBounds(double *lower, double *upper) const;
    /** @brief The initial guess as a variable vector (slack starts at its least feasible value). */
    void initialPoint(double *x) const;

    double objective(const double *x) const;
    void objectiveGradient(const double *x, double *gradient) const;
    void constraints(const double *x, double *g) const;

    void jacobianStructure(int *rows, int *cols) const;
    void jacobianValues(const double *x, double *values) const;
    /** @brief Lower triangle of the Hessian of the Lagrangian. */
    void hessianStructure(int *rows, int *cols) const;
    void hessianValues(const double *x, double objectiveFactor, const double *lambda, double *values) const;

    /** @brief States s_0 .. s_n for a variable vector. */
    std::vector<Vec3> states(const double *x) const;
    /** @brief A variable vector for states s_0 .. s_n (slack set to what they need). */
    std::vector<double> variablesFor(const std::vector<Vec3> &states) const;

    /** @brief Largest constraint and bound violation at @p x (0 when feasible). */
    double maxViolation(const double *x) const;

    RowKind rowKind(int row) const { return rows_[static_cast<std::size_t>(row)].kind; }

private:
    struct Row
    {
        RowKind kind{RowKind::SphereClearance};
        int count{0};                   ///< number of states in p
        std::array<int, 3> state{};     ///< which states
        std::array<double, 3> weight{}; ///< their weights in p
        Vec3 offset{Vec3::Zero()};      ///< constant part of p
        int parameter{-1};              ///< obstacle index
        double lower{0.0};
        double upper{0.0};
        bool slack{false}; ///< g = phi(p) - sigma
        bool first{false}; ///< Thrust at s_0 (w_{-1} is the vehicle's own)
    };

    Vec3 state(const double *x, int i) const;
    Vec3 samplePoint(const Row &row, const double *x) const;
    double phi(const Row &row, const Vec3 &p, Vec3 *gradient, Eigen::Matrix3d *hessian) const;
    /// The disturbance cost at one state, with its gradient and Hessian when asked.
    double disturbanceAt(const Vec3 &s, Vec3 *gradient, Eigen::Matrix3d *hessian) const;
    /// A Thrust row: value, and gradient / Hessian over the stacked states (before, at, after).
    double thrustPhi(const Row &row, const double *x, Eigen::Matrix<double, 9, 1> *gradient,
                     Eigen::Matrix<double, 9, 9> *hessian) const;
    void addRow(Row row);
    void buildRows();
    void buildSparsity();
    int hessianBlock(int a, int b) const; // offset of block (a, b), a >= b, free-state indices
    void addBlockLower(double *values, int a, int b, const Eigen::Matrix3d &h) const;

    NmpcProblemSpec spec_;
    int numFree_{0};
    int numVariables_{0};
    int bandwidth_{1};
    std::vector<Row> rows_;
    std::vector<int> jacobianRows_;
    std::vector<int> jacobianCols_;
    std::vector<int> hessianRows_;
    std::vector<int> hessianCols_;
    std::vector<int> blockOffsets_; // index [a * (bandwidth + 1) + (a - b)]
};

} // namespace auvplan::local
