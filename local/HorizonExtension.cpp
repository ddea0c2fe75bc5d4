#include "local/HorizonExtension.h"

#include <algorithm>

namespace auvplan::local
{
int extendHorizon(const Path &path, int horizon, const std::function<bool(int index)> &collides, int maxIndex)
{
    const int last = std::min(static_cast<int>(path.size()) - 1, maxIndex);
    int index = std::min(horizon, last);
    int extension = 0;
    while (index + extension < last && collides(index + extension))
        ++extension;          // Algorithm 4, lines 5-14
    return index + extension; // line 15: N = N + Index
}

} // namespace auvplan::local
