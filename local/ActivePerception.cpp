#include "local/ActivePerception.h"

#include <limits>

namespace auvplan::local
{
std::optional<PerceptionChoice> activePerception(const Path &guess, const std::vector<PointOfInterestTarget> &pois,
                                                 const PerceptionSettings &settings, const Path &reference)
{
    if (guess.size() < 3 || pois.empty())
        return std::nullopt;
    const Polyline window = reference.size() >= 2 ? Polyline(reference) : Polyline();
    // The point the vehicle passes first: its nearest state has the smallest index (ties: the
    // nearer point). Taking the globally nearest instead would let a point further along, whose
    // viewpoint the initial path already passes closely, steal the constraint before the first
    // one is observed.
    std::size_t bestState = guess.size();
    double best = std::numeric_limits<double>::infinity();
    std::optional<PerceptionChoice> choice;
    for (const PointOfInterestTarget &poi : pois)
    {
        std::size_t nearestState = 0;
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t i = 1; i + 1 < guess.size(); ++i)
        {
            const double d = (guess[i] - poi.point).norm();
            if (d < nearest)
            {
                nearest = d;
                nearestState = i;
            }
        }
        double distance = nearest;
        if (distance > settings.reach && !window.empty()) // only needed when the guess is out of reach
            distance = std::min(distance,
                                (window.pointAt(window.project(poi.point, 0.0, window.length())) - poi.point).norm());
        if (distance > settings.reach || nearestState > bestState || (nearestState == bestState && nearest >= best))
            continue;
        best = nearest;
        bestState = nearestState;
        PerceptionTerm term;
        term.point = poi.point;
        term.state = static_cast<int>(nearestState);
        term.minDistance = settings.vehicleRadius + settings.touchMargin;
        term.maxDistance =
            std::max(term.minDistance + 1e-3, settings.vehicleRadius + settings.target * settings.observationDistance);
        term.weight = settings.weight;
        choice = PerceptionChoice{poi.index, term};
    }
    return choice;
}

bool isObserved(const Vec3 &vehicle, const Vec3 &poi, double vehicleRadius, double observationDistance)
{
    return (vehicle - poi).norm() <= vehicleRadius + observationDistance;
}

} // namespace auvplan::local
