#include "dynamics/TranslationalModel.h"

#include "dynamics/Actuators.h"

#include <algorithm>
#include <sstream>

namespace auvplan::dynamics
{
std::string TranslationalModel::validate() const
{
    std::ostringstream why;
    const auto positive = [&why](const char *name, double value)
    {
        if (!(std::isfinite(value) && value > 0.0))
            why << name << " must be > 0, got " << value << "; ";
    };
    const auto nonNegative = [&why](const char *name, double value)
    {
        if (!(std::isfinite(value) && value >= 0.0))
            why << name << " must be >= 0, got " << value << "; ";
    };
    positive("horizontalMass", horizontalMass);
    positive("verticalMass", verticalMass);
    nonNegative("horizontalLinear", horizontalLinear);
    nonNegative("verticalLinear", verticalLinear);
    nonNegative("horizontalQuadratic", horizontalQuadratic);
    nonNegative("verticalQuadratic", verticalQuadratic);
    positive("maxHorizontalForce", maxHorizontalForce);
    if (fullyActuated)
        positive("maxVerticalForce", maxVerticalForce);
    positive("maxWaterSpeed", maxWaterSpeed);
    if (!std::isfinite(buoyancyMinusWeight))
        why << "buoyancyMinusWeight must be finite; ";
    std::string text = why.str();
    if (text.size() >= 2)
        text.resize(text.size() - 2);
    return text;
}

TranslationalModel translationalModel(const VehicleParameters &p, std::optional<double> maxThrustSpeed)
{
    TranslationalModel m;
    m.vehicle = p.name;
    m.fullyActuated = p.fullyActuated();
    const Matrix6 mass = p.totalMass();
    const int vertical = m.fullyActuated ? 2 : 0; // a finned vehicle moves along its axis
    m.horizontalMass = mass(0, 0);
    m.verticalMass = mass(vertical, vertical);
    m.horizontalLinear = p.linearDamping(0);
    m.verticalLinear = p.linearDamping(vertical);
    m.horizontalQuadratic = p.quadraticDamping(0, 0);
    m.verticalQuadratic = p.quadraticDamping(vertical, vertical);
    m.buoyancyMinusWeight = m.fullyActuated ? p.buoyancy() - p.weight() : 0.0;
    const Actuators actuators(p);
    m.maxHorizontalForce =
        m.fullyActuated ? std::min(actuators.maxForce(0), actuators.maxForce(1)) : actuators.maxForce(0);
    m.maxVerticalForce = m.fullyActuated ? actuators.maxForce(2) : actuators.maxForce(0);
    m.maxWaterSpeed = maxThrustSpeed ? *maxThrustSpeed : maxSurgeSpeed(p);
    return m;
}

} // namespace auvplan::dynamics
