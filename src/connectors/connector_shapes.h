/// @file connector_shapes.h
/// @brief Connector solids as implicit functions for level-set CSG: the male pentagonal peg
/// (tip chamfered at 45° so it prints without support and finds its pocket), its pocket (flats and
/// bottom moved out by the clearance), the dowel hole and the dowel pin.
#pragma once

#include <vector>

#include "connector.h"
#include "vdb_ops/shape_csg.h"
#include "vdb_ops/triangle_mesh.h"

namespace chopper {

/// The edits that carve and grow part @p part_id for all its connectors.
std::vector<vdbops::ShapeEdit> connector_edits(const std::vector<Connector>& connectors,
                                               const ConnectorSpec& spec, int part_id);

/// Peg and pocket edits for a prism connector alone (the fit-test coupon uses these).
vdbops::ShapeEdit peg_edit(const Connector& c, const ConnectorSpec& spec);
vdbops::ShapeEdit pocket_edit(const Connector& c, const ConnectorSpec& spec);

/// A dowel pin of radius @p r standing on z = 0 (axis +z), closed and manifold, remeshed from its
/// level set at voxel @p h.
vdbops::TriangleMesh pin_mesh(const ConnectorSpec& spec, double r, double h);

/// The peg's corners at its tip, world mm (what the peg adds to its part's box).
std::vector<vdbops::Vec3> peg_tip_points(const Connector& c, const ConnectorSpec& spec);

/// Exact volumes of the solids, mm³: the peg beyond its cut face, the pocket (both of a dowel's),
/// the pin.
double peg_volume(const ConnectorSpec& spec, double r);
double pocket_volume(const ConnectorSpec& spec, double r, ConnectorType t);
double pin_volume(const ConnectorSpec& spec, double r);

}  // namespace chopper
