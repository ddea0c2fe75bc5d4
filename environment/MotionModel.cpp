#include "environment/MotionModel.h"

#include <algorithm>
#include <cmath>

namespace auvplan::environment
{
namespace
{
template <class... Ts> struct Overloaded : Ts...
{
    using Ts::operator()...;
};
template <class... Ts> Overloaded(Ts...) -> Overloaded<Ts...>;

constexpr double kPi = 3.14159265358979323846;

/// Index of the waypoint segment [i, i+1] containing t; assumes times.size() >= 2 and
/// times.front() <= t < times.back().
std::size_t segmentIndex(const WaypointMotion &m, double t)
{
    const auto it = std::upper_bound(m.times.begin(), m.times.end(), t);
    return static_cast<std::size_t>(std::distance(m.times.begin(), it)) - 1;
}

Vec3 waypointPosition(const WaypointMotion &m, double t)
{
    if (t <= m.times.front())
        return m.points.front();
    if (t >= m.times.back())
        return m.points.back();
    const std::size_t i = segmentIndex(m, t);
    const double s = (t - m.times[i]) / (m.times[i + 1] - m.times[i]);
    return m.points[i] + s * (m.points[i + 1] - m.points[i]);
}

Vec3 waypointVelocity(const WaypointMotion &m, double t)
{
    if (m.times.size() < 2 || t < m.times.front() || t >= m.times.back())
        return Vec3::Zero();
    const std::size_t i = segmentIndex(m, t);
    return (m.points[i + 1] - m.points[i]) / (m.times[i + 1] - m.times[i]);
}
} // namespace

MotionModel::MotionModel(Variant model)
  : model_(std::move(model))
{
}

Vec3 MotionModel::position(double t) const
{
    return std::visit(Overloaded{[t](const ConstantVelocityMotion &m) -> Vec3 { return m.start + m.velocity * t; },
                                 [t](const SinusoidMotion &m) -> Vec3
                                 { return m.center + m.amplitude * std::sin(m.omega * t + m.phase); },
                                 [t](const WaypointMotion &m) -> Vec3 { return waypointPosition(m, t); }},
                      model_);
}

Vec3 MotionModel::velocity(double t) const
{
    return std::visit(Overloaded{[](const ConstantVelocityMotion &m) -> Vec3 { return m.velocity; },
                                 [t](const SinusoidMotion &m) -> Vec3
                                 { return m.amplitude * (m.omega * std::cos(m.omega * t + m.phase)); },
                                 [t](const WaypointMotion &m) -> Vec3 { return waypointVelocity(m, t); }},
                      model_);
}

Aabb MotionModel::sweptBounds(double t0, double t1) const
{
    if (t1 < t0)
        std::swap(t0, t1);
    Aabb box = Aabb::fromPoints(position(t0), position(t1));
    std::visit(Overloaded{[](const ConstantVelocityMotion &) {},
                          [&](const SinusoidMotion &m)
                          {
                              // sin reaches +-1 where omega t + phase = pi/2 + k pi.
                              if (m.omega <= 0.0)
                                  return;
                              if (m.omega * (t1 - t0) >= 2.0 * kPi)
                              {
                                  const Vec3 extent = m.amplitude.cwiseAbs();
                                  box = {m.center - extent, m.center + extent};
                                  return;
                              }
                              const double a0 = m.omega * t0 + m.phase;
                              const double a1 = m.omega * t1 + m.phase;
                              for (double k = std::ceil((a0 - kPi / 2) / kPi); kPi / 2 + k * kPi <= a1; k += 1.0)
                                  box = box.extended(m.center + m.amplitude * std::sin(kPi / 2 + k * kPi));
                          },
                          [&](const WaypointMotion &m)
                          {
                              for (std::size_t i = 0; i < m.times.size(); ++i)
                                  if (m.times[i] > t0 && m.times[i] < t1)
                                      box = box.extended(m.points[i]);
                          }},
               model_);
    return box;
}

double MotionModel::maxSpeed() const
{
    return std::visit(Overloaded{[](const ConstantVelocityMotion &m) { return m.velocity.norm(); },
                                 [](const SinusoidMotion &m) { return m.amplitude.norm() * std::abs(m.omega); },
                                 [](const WaypointMotion &m)
                                 {
                                     double speed = 0.0;
                                     for (std::size_t i = 0; i + 1 < m.times.size(); ++i)
                                         speed = std::max(speed, (m.points[i + 1] - m.points[i]).norm() /
                                                                     (m.times[i + 1] - m.times[i]));
                                     return speed;
                                 }},
                      model_);
}

const char *MotionModel::name() const
{
    return std::visit(Overloaded{[](const ConstantVelocityMotion &) { return "constant_velocity"; },
                                 [](const SinusoidMotion &) { return "sinusoid"; },
                                 [](const WaypointMotion &) { return "waypoints"; }},
                      model_);
}

} // namespace auvplan::environment
