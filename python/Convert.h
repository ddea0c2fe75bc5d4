#pragma once
/**
 * @file Convert.h
 * @brief Points between numpy and Eigen: a point is a float64 array of 3, a list of points
 *        an (N, 3) array. (Not pybind11/eigen.h, whose caster for fixed-size vectors trips
 *        GCC 12's -Wmaybe-uninitialized.)
 */

#include "environment/Geometry.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <string>
#include <vector>

namespace auvplan::python
{
/** @brief @p p as a new float64 array of 3. */
inline pybind11::array_t<double> toArray(const environment::Vec3 &p)
{
    pybind11::array_t<double> a(3);
    double *d = a.mutable_data();
    d[0] = p.x();
    d[1] = p.y();
    d[2] = p.z();
    return a;
}

/** @brief @p points as a new (N, 3) float64 array. */
inline pybind11::array_t<double> toArray(const std::vector<environment::Vec3> &points)
{
    pybind11::array_t<double> a({static_cast<pybind11::ssize_t>(points.size()), pybind11::ssize_t{3}});
    double *d = a.mutable_data();
    for (const environment::Vec3 &p : points)
    {
        *d++ = p.x();
        *d++ = p.y();
        *d++ = p.z();
    }
    return a;
}

/** @brief Any array-like of 3 numbers as a point. @throws pybind11::value_error naming @p what otherwise. */
inline environment::Vec3 toPoint(const pybind11::handle &value, const char *what)
{
    const auto a = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>::ensure(value);
    if (!a || a.size() != 3 || a.ndim() != 1)
        throw pybind11::value_error(std::string(what) + " must be 3 numbers (x, y, z), got " +
                                    pybind11::repr(value).cast<std::string>());
    return {a.data()[0], a.data()[1], a.data()[2]};
}

} // namespace auvplan::python
