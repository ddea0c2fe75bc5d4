#pragma once
/**
 * @file FarmMeshes.h
 * @brief Closed triangle meshes of fish-farm structures, made by the project: a floating
 *        collar ring, a feed barge, and a box, for the shipped assets, the tests and the bench.
 *
 * Frame NED (z down); each mesh is a closed, outward-oriented solid (environment::makeSolid()
 * accepts it unchanged). Dimensions are parameters; the defaults are the ones the shipped
 * files use (scripts/make-farm-assets.sh), with their sources in docs/meshes-and-maps.md.
 */

#include "environment/MeshShape.h"

namespace auvplan::assets
{
/**
 * @brief A floating collar: a torus around the vertical axis through the origin, its pipe
 *        centred at depth @p centreDepth (negative: above the water).
 * @param ringRadius  radius of the pipe's centre line (m)
 * @param pipeRadius  radius of the pipe (m)
 * @param around      segments around the ring, >= 3
 * @param aroundPipe  segments around the pipe, >= 3 (triangles: 2 * around * aroundPipe)
 */
environment::TriangleMesh collarRing(double ringRadius = 12.0, double pipeRadius = 0.25, double centreDepth = 0.0,
                                     int around = 96, int aroundPipe = 16);

/**
 * @brief A feed barge: a hull of @p length x @p beam (x, y) from @p freeboard above the water to
 *        @p draft below it, its bottom edges chamfered by @p chamfer, with a deckhouse on top.
 *        Centred on the origin in x and y.
 */
environment::TriangleMesh feedBarge(double length = 24.0, double beam = 12.0, double draft = 2.5,
                                    double freeboard = 1.5, double chamfer = 1.0);

/**
 * @brief A cage site's seabed as a sonar map would see it, for the shipped OctoMap and the
 *        bench: true where @p p (a cell centre, NED) is occupied.
 *
 * The seabed at depth 30 m with a gentle relief (+-2 m), four concrete mooring blocks of
 * 3 x 3 x 2 m on it at (+-22, +-22), and a lost feed pipe section lying on it (a box of
 * 12 x 1 x 1 m). @p seabedDepth moves the whole floor; @p ripple adds ripples of that
 * amplitude (m) and a few metres' wavelength (a rougher map, many more leaves: the bench's).
 */
bool siteOccupied(const environment::Vec3 &p, double seabedDepth = 30.0, double ripple = 0.0);

/** @brief An axis-aligned box with each face split into @p split x @p split quads. */
environment::TriangleMesh boxMesh(const environment::Vec3 &min, const environment::Vec3 &max, int split = 1);

} // namespace auvplan::assets
