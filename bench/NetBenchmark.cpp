#include "bench/NetBenchmark.h"

#include "environment/Net.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

namespace auvplan::bench
{
namespace
{
using environment::Cage;
using environment::NetFlow;
using environment::NetShape;
using environment::Vec3;
using Clock = std::chrono::steady_clock;

using environment::NetCalibration;

Cage makeCage(const NetBenchCage &c, double weight, NetCalibration calibration = NetCalibration::FullScale)
{
    Cage cage;
    cage.radius = c.radius;
    cage.depth = c.depth;
    cage.net = environment::NetSpec{c.solidity, weight};
    cage.net->calibration = calibration;
    return cage;
}

std::shared_ptr<const NetShape> shapeAt(const NetBenchCage &c, double weight, double speed, NetCalibration calibration)
{
    NetFlow flow;
    flow.speed = speed;
    return NetShape::solve(makeCage(c, weight, calibration), flow);
}

/// The weight with which the mechanical model loses @p target at @p speed (bisection in log
/// weight; the loss falls as the weight grows), or 0 when none in [100 N, 10 MN] does.
double mechanicalWeightFor(const NetBenchCage &c, double speed, double target)
{
    const auto lossAt = [&](double weight)
    { return shapeAt(c, weight, speed, NetCalibration::Mechanical)->volumeLoss(); };
    double lo = std::log(100.0), hi = std::log(1e7);
    if (lossAt(std::exp(lo)) < target || lossAt(std::exp(hi)) > target)
        return 0.0;
    for (int i = 0; i < 40; ++i)
    {
        const double mid = 0.5 * (lo + hi);
        (lossAt(std::exp(mid)) > target ? lo : hi) = mid;
    }
    return std::exp(0.5 * (lo + hi));
}

/// Median nanoseconds per call of @p f over @p calls calls, repeated @p repeats times.
template <typename F> double timeIt(F &&f, int calls, int repeats)
{
    std::vector<double> ns;
    for (int r = 0; r < repeats; ++r)
    {
        const auto start = Clock::now();
        for (int i = 0; i < calls; ++i)
            f(i);
        ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - start).count() / calls);
    }
    std::sort(ns.begin(), ns.end());
    return ns[ns.size() / 2];
}
} // namespace

std::vector<NetLossRow> runNetLossBenchmark(const NetBenchCage &cage)
{
    struct Published
    {
        double speed;
        double loss;
        const char *source;
    };
    // aquaculture.md, "Net cages under current".
    const Published published[] = {{0.13, 0.20, "Lader et al. 2008 (Varaldsoy)"},
                                   {0.35, 0.40, "Lader et al. 2008 (Hestur)"},
                                   {0.5, 0.40, "Klebert et al. 2014 (above 0.5 m/s)"},
                                   {0.75, 0.40, "Klebert et al. 2014 (above 0.5 m/s)"}};
    std::vector<NetLossRow> rows;
    for (const double speed : {0.05, 0.1, 0.13, 0.2, 0.3, 0.35, 0.5, 0.75, 1.0})
    {
        NetLossRow row;
        row.speed = speed;
        const auto calibrated = shapeAt(cage, cage.sinkerWeightN, speed, NetCalibration::FullScale);
        row.volumeLoss = calibrated->volumeLoss();
        row.loadFactor = calibrated->loadFactor();
        row.limited = calibrated->calibrationLimited();
        row.mechanicalLoss = shapeAt(cage, cage.sinkerWeightN, speed, NetCalibration::Mechanical)->volumeLoss();
        for (const Published &p : published)
            if (std::abs(p.speed - speed) < 1e-9)
            {
                row.published = p.loss;
                row.source = p.source;
                row.mechanicalWeightFor = mechanicalWeightFor(cage, speed, p.loss);
            }
        rows.push_back(row);
    }
    return rows;
}

std::vector<NetTimingRow> runNetTimingBenchmark(const NetBenchCage &c, bool quick)
{
    const Cage cage = makeCage(c, c.sinkerWeightN);
    NetFlow flow;
    flow.speed = 0.35;
    std::vector<NetTimingRow> rows;
    const int repeats = quick ? 3 : 9;
    std::shared_ptr<const NetShape> shape;
    rows.push_back({"solve a shape, full_scale (72 strips x 60 segments, tables)",
                    timeIt([&](int) { shape = NetShape::solve(cage, flow); }, quick ? 3 : 20, repeats)});
    Cage mechanical = cage;
    mechanical.net->calibration = NetCalibration::Mechanical;
    rows.push_back({"solve a shape, mechanical",
                    timeIt([&](int) { NetShape::solve(mechanical, flow); }, quick ? 3 : 20, repeats)});
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-c.radius, c.radius), z(0.0, c.depth);
    std::vector<Vec3> points(4096);
    for (Vec3 &p : points)
        p = Vec3(u(rng), u(rng), z(rng));
    double sink = 0.0;
    const int calls = quick ? 20000 : 200000;
    rows.push_back({"clearance query: wall and bottom margin of a point",
                    timeIt(
                        [&](int i)
                        {
                            const Vec3 &p = points[static_cast<std::size_t>(i) & 4095u];
                            sink += std::min(shape->wallMargin(p, 0.5), shape->bottomMargin(p, 0.5));
                        },
                        calls, repeats)});
    rows.push_back(
        {"the NLP's cylinder over a 6 m ball (inscribed)",
         timeIt([&](int i) { sink += shape->inscribed(points[static_cast<std::size_t>(i) & 4095u], 6.0).radius; },
                quick ? 200 : 2000, repeats)});
    // Exact distances (NetShape::surfaceDistance, FCL's BVH), from points within 3 m inside the
    // wall: where the true world and the plan check measure exactly (kExactNetBand).
    std::uniform_real_distribution<double> azimuth(-M_PI, M_PI), inwards(0.0, 3.0);
    std::vector<Vec3> near(4096);
    for (Vec3 &p : near)
    {
        const double theta = azimuth(rng), depth = z(rng);
        const double rho = std::max(0.0, shape->wallRadius(theta, depth) - inwards(rng));
        p = Vec3(cage.center.x() + rho * std::cos(theta), cage.center.y() + rho * std::sin(theta), depth);
    }
    NetFlow slower = flow;
    slower.speed = 0.3;
    const auto envelope = NetShape::envelope({shape, NetShape::solve(cage, slower)});
    const int exactCalls = quick ? 500 : 5000;
    for (const auto &[what, measured] :
         {std::pair{"exact distance to a shape's strip mesh, a point within 3 m (the truth)", shape},
          std::pair{"exact distance to an envelope's tables, a point within 3 m (the plan check)", envelope}})
    {
        measured->surfaceDistance(near.front()); // the BVH is built on first use
        rows.push_back(
            {what, timeIt([&](int i)
                          { sink += measured->surfaceDistance(near[static_cast<std::size_t>(i) & 4095u])->distance; },
                          exactCalls, repeats)});
    }
    if (sink == 42.0) // keep the calls
        rows.back().what += " ";
    return rows;
}

std::string toMarkdown(const NetBenchCage &cage, const std::vector<NetLossRow> &loss,
                       const std::vector<NetTimingRow> &timing)
{
    std::string out =
        fmt::format("Cage: radius {:g} m ({:.0f} m circumference), depth {:g} m, solidity {:g}, sinker weight {:g} N "
                    "({:.1f} kg/m in water)\n\n",
                    cage.radius, 2 * M_PI * cage.radius, cage.depth, cage.solidity, cage.sinkerWeightN,
                    cage.sinkerWeightN / 9.81 / (2 * M_PI * cage.radius));
    out += "| current (m/s) | volume loss (full_scale) | load factor k | published | source | volume loss "
           "(mechanical) | sinker weight with which mechanical gives the figure (N, kg/m) |\n";
    out += "|---|---|---|---|---|---|---|\n";
    for (const NetLossRow &r : loss)
    {
        out += fmt::format("| {:g} | {:.1f} %{} | {:.2f} | ", r.speed, 100 * r.volumeLoss,
                           r.limited ? " (limited)" : "", r.loadFactor);
        if (r.published >= 0)
            out += fmt::format("{:.0f} % | {} | {:.1f} % | {} |\n", 100 * r.published, r.source, 100 * r.mechanicalLoss,
                               r.mechanicalWeightFor > 0
                                   ? fmt::format("{:.0f} N, {:.1f} kg/m", r.mechanicalWeightFor,
                                                 r.mechanicalWeightFor / 9.81 / (2 * M_PI * cage.radius))
                                   : std::string("none in 100 N .. 10 MN"));
        else
            out += fmt::format("| | {:.1f} % | |\n", 100 * r.mechanicalLoss);
    }
    out += "\n| query | per call |\n|---|---|\n";
    for (const NetTimingRow &r : timing)
        out += r.nanoseconds >= 1e6 ? fmt::format("| {} | {:.2f} ms |\n", r.what, r.nanoseconds / 1e6)
                                    : fmt::format("| {} | {:.0f} ns |\n", r.what, r.nanoseconds);
    return out;
}

} // namespace auvplan::bench
