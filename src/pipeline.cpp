#include "pipeline.h"

#include <chrono>
#include <cstdio>

#include "errors.h"
#include "io/mesh_writer.h"
#include "model_input.h"
#include "output_folder.h"
#include "resolution.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/sdf_to_mesh.h"

namespace chopper {
namespace {

class StageTimer {
 public:
  StageTimer(RunReport& report, Progress& progress, const std::string& name)
      : report_(report), name_(name), start_(std::chrono::steady_clock::now()) {
    progress.stage(name);
  }
  ~StageTimer() {
    report_.timings.emplace_back(
        name_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }

 private:
  RunReport& report_;
  std::string name_;
  std::chrono::steady_clock::time_point start_;
};

std::string part_name(size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "part_%02zu.stl", i);
  return buf;
}

LoadedModel load_stage(const RunOptions& opt, RunReport& report) {
  report.version = CHOPPER_VERSION;
  report.printer = opt.printer.size;
  report.units = opt.units;
  report.scale = opt.scale;
  report.threads = opt.threads;
  report.input_path = opt.input;
  LoadOptions lo;
  lo.scale = unit_scale(opt.units) * opt.scale;
  lo.read.max_file_bytes = uint64_t(opt.max_file_bytes);
  LoadedModel model = load_model(opt.input, lo);
  report.input_format = model.format;
  report.topology = model.topology;
  report.input_box = model.box;
  report.input_signed_volume = model.topology.signed_volume;
  report.repaired_faces = model.repaired_faces;
  return model;
}

}  // namespace

RunReport inspect_input(const RunOptions& opt) {
  RunReport report;
  load_stage(opt, report);
  return report;
}

RunReport run_pipeline(const RunOptions& opt, Progress& progress) {
  RunReport report;
  StagingFolder out(opt.output_dir, opt.overwrite);

  LoadedModel model;
  {
    StageTimer t(report, progress, "load");
    model = load_stage(opt, report);
  }

  // Coordinates beyond ~1e12 mm lose sub-millimetre precision in the single-precision grids.
  const double far = std::max(vdbops::norm(model.box.lo), vdbops::norm(model.box.hi));
  if (!(far < 1e12))
    throw InputError(opt.input + ": coordinates reach " + std::to_string(far) +
                     " mm, too large to voxelise (check --units / --scale)");
  const double theta0 = tiling_count(model.box.size(), opt.printer, opt.rotate);
  if (theta0 > 100000)
    throw InputError(opt.input + ": the model (" + std::to_string(int64_t(model.box.max_side())) +
                     " mm) would need over 100,000 printer volumes; check --units / --scale");

  ResolutionParams rp;
  rp.requested_voxel = opt.voxel_size;
  rp.max_memory_bytes = opt.max_memory_bytes;
  rp.interior_band_mm = opt.interior_band_mm;
  const Resolution res = choose_resolution(model.box, vdbops::surface_area(model.mesh), rp);
  report.voxel_size = res.voxel_size;
  report.voxel_size_auto = opt.voxel_size <= 0;

  vdbops::SdfGrid sdf;
  {
    StageTimer t(report, progress, "level set");
    vdbops::MeshToSdfParams mp;
    mp.voxel_size = res.voxel_size;
    mp.exterior_band_voxels = rp.exterior_band_voxels;
    mp.interior_band_mm = opt.interior_band_mm;
    mp.winding_number_sign = !model.topology.closed();
    mp.progress = [&](double f) { progress.update(f); };
    vdbops::MeshToSdfStats stats;
    sdf = vdbops::mesh_to_sdf(model.mesh, mp, &stats);
    report.sdf_method = stats.method;
  }
  if (sdf.empty())
    throw InputError(opt.input + ": the model encloses no volume at voxel size " +
                     std::to_string(res.voxel_size) + " mm (too thin or flat)");
  report.exterior_band_mm = sdf.exterior_band();
  report.interior_band_mm = sdf.interior_band();
  report.active_voxels = sdf.active_voxels();
  report.model_volume_mm3 = sdf.volume();
  report.model_area_mm2 = sdf.area();

  vdbops::TriangleMesh part;
  {
    StageTimer t(report, progress, "remesh");
    vdbops::SdfToMeshParams sp;
    sp.adaptivity = opt.adaptivity;
    part = vdbops::sdf_to_mesh(sdf, sp);
  }
  if (part.triangles.empty())
    throw InputError(opt.input + ": the model is thinner than the voxel size " +
                     std::to_string(res.voxel_size) + " mm; nothing to print (try --voxel-size)");
  // Until the search exists, a model that fits comes out as one repaired part.
  if (!fits_printer(vdbops::bounds(part).size(), opt.printer, opt.rotate))
    throw InputError(opt.input + ": the model does not fit the printer, and cutting is not "
                     "implemented yet");
  {
    StageTimer t(report, progress, "check + write");
    const vdbops::MeshTopology topo = vdbops::analyze_topology(part);
    if (!topo.closed_manifold_oriented() || topo.signed_volume <= 0)
      throw std::runtime_error("internal error: remeshed part is not closed, manifold and "
                               "outward-oriented (" +
                               std::to_string(topo.boundary_edges) + " boundary, " +
                               std::to_string(topo.nonmanifold_edges) + " non-manifold edges)");
    out.make_dir("parts");
    PartReport pr;
    pr.file = "parts/" + part_name(0);
    write_stl(out.path(pr.file), part);
    pr.volume_mm3 = topo.signed_volume;
    pr.box = vdbops::bounds(part);
    pr.triangles = part.triangles.size();
    pr.closed_manifold = true;
    report.parts.push_back(pr);
    write_report(out.path("report.json"), report);
  }
  progress.finish();
  out.commit();
  return report;
}

}  // namespace chopper
