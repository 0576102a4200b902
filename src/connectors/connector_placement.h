/// @file connector_placement.h
/// @brief Connectors for a finished BSP tree: every cut's cross-section is sampled on the search
/// grid and split into interface components (4-connected pixels between the same two parts);
/// a site is feasible where the pocket, its walls and its depth fit inside the solid on both
/// sides, clear of the parts' other cuts; annealing picks the subset (eq. 10); a component the
/// annealer leaves bare takes a smaller connector clear of the others where one fits; one whose
/// connectors would not carry the cut's load takes more; prism pegs
/// go on the side whose part still fits the printer with them, else the component falls back to
/// dowels; a component with no room for any peg gets a tongue and groove (tongue.h).
#pragma once

#include <string>
#include <vector>

#include "annealing.h"
#include "connector.h"
#include "joint_capacity.h"
#include "src/input/printer.h"
#include "src/search/bsp_tree.h"
#include "tongue.h"
#include "vdb_ops/sdf_grid.h"
#include "vdb_ops/sdf_sampling.h"

namespace chopper {

struct InterfaceComponent {
  int cut = 0;
  int parts[2] = {-1, -1};  ///< part ids, [0] on the negative side of the cut plane
  double area = 0;          ///< mm²
  vdbops::Vec3 centroid;
  double radius = 0;  ///< connector radius used (0: none fits)
  int connectors = 0;
  std::string problem;  ///< why it has no connector (empty when it has one)
};

struct ConnectorPlan {
  std::vector<Connector> connectors;
  std::vector<InterfaceComponent> components;
  double energy = 0;
  int interfering_pairs = 0;
  int candidate_sites = 0;
};

struct PlacementInput {
  const vdbops::SdfGrid& solid;         ///< interior-filled distance field (the search grid)
  const vdbops::SolidSamples& samples;  ///< its samples (the parts' index sets refer to them)
  const BspTree& tree;
  PrinterBox printer;
  bool rotate = true;
};

/// What tongues are designed from. A section too thin for any peg gets a tongue designed on
/// its exact outline in the input's triangles, where they are closed and consistently
/// oriented. Null mesh: no tongues, and why_not says why (it goes into those interfaces'
/// problem).
struct TongueInput {
  const vdbops::TriangleMesh* mesh = nullptr;  ///< mm
  double orientation = 1;                      ///< −1: the mesh winds inward
  std::string why_not = "no tongue: the input is not closed and oriented";
  TongueDesign design;
};

/// The load on each cut the joints must carry (the FEM's mean tension and shear over the seam
/// under self-weight, with --up): a component whose connectors would hold less than
/// safety × its share gets more, spread apart, where sites are free. Empty: no load known.
struct JointLoads {
  std::vector<double> tension_mpa, shear_mpa;  ///< per cut
  double material_shear_mpa = 0;
  double safety = kJointSafetyTarget;
};

ConnectorPlan plan_connectors(const PlacementInput& in, const ConnectorSpec& spec,
                              const AnnealParams& anneal, const TongueInput& tongues = {},
                              const JointLoads& loads = {});

}  // namespace chopper
