/// @file search_fixture.h
/// @brief Search inputs (filled search grid, samples, context) for a test mesh.
#pragma once

#include <memory>

#include "src/input/printer.h"
#include "src/search/beam_search.h"
#include "src/search/cut_evaluation.h"
#include "src/search/search_context.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/sdf_sampling.h"

namespace test {

using namespace chopper;

/// Search inputs for a mesh at search voxel @p h.
struct Fixture {
  vdbops::SdfGrid grid;
  vdbops::SolidSamples samples;
  std::unique_ptr<SearchContext> ctx;
  Fixture(const vdbops::TriangleMesh& m, double h, const std::string& printer) {
    vdbops::MeshToSdfParams p;
    p.voxel_size = h / 2;
    grid = vdbops::resample_filled(vdbops::mesh_to_sdf(m, p), h);
    samples = vdbops::sample_solid(grid);
    SearchParams sp;
    sp.printer = parse_printer(printer);
    sp.connector_sizes = {{3, 6}};
    sp.fragility_tau = 9;
    ctx.reset(new SearchContext{grid,
                                samples,
                                std::vector<float>(samples.surface.points.size(), 1.f),
                                1.0,
                                1.0,
                                sp,
                                std::nullopt,
                                {},
                                0.0,
                                0.0,
                                nullptr});
    const BspTree root = root_tree(*ctx);
    ctx->theta0 = root.leaves[0]->theta;
    ctx->d0 = vdbops::norm(root.leaves[0]->obb.size());
    ctx->fragility_rays = cast_fragility_rays(*ctx);
  }
};

}  // namespace test
