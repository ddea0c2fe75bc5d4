#include "local/ActivePerception.h"

#include <limits>

namespace auvplan::local
{
std::optional<PerceptionChoice> activePerception(const Path &guess, const std::vector<PointOfInterestTarget> &pois,
                                                 const PerceptionSettings &settings)
{
    if (guess.size() < 3 || pois.empty())
        return std::nullopt;
    double best = std::numeric_limits<double>::infinity();
    std::optional<PerceptionChoice> choice;
    for (const PointOfInterestTarget &poi : pois)
    {
        for (std::size_t i = 1; i + 1 < guess.size(); ++i)
        {
            const double d = (guess[i] - poi.point).norm();
            if (d < best && d <= settings.reach)
            {
                best = d;
                PerceptionTerm term;
                term.point = poi.point;
                term.state = static_cast<int>(i);
                term.minDistance = settings.vehicleRadius + settings.touchMargin;
                term.maxDistance =
                    std::max(term.minDistance + 1e-3,
                             settings.vehicleRadius + settings.target * settings.observationDistance);
                term.weight = settings.weight;
                choice = PerceptionChoice{poi.index, term};
            }
        }
    }
    return choice;
}

bool isObserved(const Vec3 &vehicle, const Vec3 &poi, double vehicleRadius, double observationDistance)
{
    return (vehicle - poi).norm() <= vehicleRadius + observationDistance;
}

}  // namespace auvplan::local
