#pragma once
/**
 * @file HorizonExtension.h
 * @brief Prediction Horizon Extension (thesis Section 9.4, Algorithm 4): when the horizon
 *        end x_N lies in an obstacle, move it along the path to the first free state.
 */

#include "local/Path.h"

#include <functional>

namespace auvplan::local
{
/**
 * @brief Algorithm 4: N + the number of consecutive states from index N on that collide
 *        (eq. 16), so that path[result] is the first free state at or after N. Stops at the
 *        last state of the path and at @p maxIndex.
 *
 * @param collides  true when state @p index of @p path is in collision (eq. 16 over every
 *                  obstacle, including those placed by collision prediction)
 */
int extendHorizon(const Path &path, int horizon, const std::function<bool(int index)> &collides, int maxIndex);

} // namespace auvplan::local
