// chopper-fem-bench: the voxel FEM against closed-form answers, then its time and memory on the
// sculpture sample voxelised to ~50k, 200k and 1M interior voxels. Prints markdown tables.
//   build/chopper-fem-bench [samples/sculpture.stl]
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "fem/validation.h"
#include "src/input/mesh_reader.h"
#include "vdb_ops/mesh_to_sdf.h"
#include "vdb_ops/sdf_sampling.h"

namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string model = argc > 1 ? argv[1] : "samples/sculpture.stl";
  std::printf("## Validation\n\n| case | FEM (MPa) | theory (MPa) | error |\n|---|---|---|---|\n");
  const fem::ColumnCheck col = fem::column_under_self_weight(1.0, 10, 100);
  for (size_t i = 0; i < col.z.size(); ++i)
    std::printf("| column 10x10x100, h 1, sigma_zz at z = %.1f | %.4e | %.4e | %.2f %% |\n",
                col.z[i], col.fem[i], col.theory[i], 100 * (col.fem[i] / col.theory[i] - 1));
  for (double x : {10.0, 50.0}) {
    const fem::CantileverCheck c = fem::cantilever_under_self_weight(1.25, 200, 10, x);
    std::printf(
        "| cantilever 200x10x10, h 1.25, fibre stress at x = %.0f | %.4e | %.4e | %.2f %% |\n", x,
        c.fem, c.theory, 100 * (c.fem / c.theory - 1));
  }
  std::printf("\n| cantilever refinement, h | root fibre stress (MPa) | change |\n|---|---|---|\n");
  double prev = 0;
  for (double h : {2.5, 1.25, 0.625}) {
    const double s = fem::cantilever_under_self_weight(h, 200, 10, 10).fem;
    if (prev == 0)
      std::printf("| %.3f | %.5e | |\n", h, s);
    else
      std::printf("| %.3f | %.5e | %.3e |\n", h, s, s - prev);
    prev = s;
  }

  chopper::ReadOptions ro;
  const vdbops::TriangleMesh mesh = chopper::read_mesh(model, ro).mesh;
  std::printf("\n## Time and memory on %s (support: lowest 5%%, gravity -z, PLA)\n\n",
              model.c_str());
  std::printf(
      "| target voxels | voxels | voxel mm | dofs | levels | CG iterations | residual | seconds | "
      "peak RSS MB |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  const double volume = vdbops::signed_volume(mesh);
  for (double target : {50e3, 200e3, 1e6}) {
    const double h = std::cbrt(volume / target);
    vdbops::MeshToSdfParams mp;
    mp.voxel_size = h;
    const vdbops::SdfGrid grid = vdbops::resample_filled(vdbops::mesh_to_sdf(mesh, mp), h);
    const vdbops::SolidSamples samples = vdbops::sample_solid(grid);
    std::vector<fem::Voxel> voxels;
    const vdbops::Vec3 p0 = samples.interior[0].d();
    for (const auto& p : samples.interior) {
      const vdbops::Vec3 q = (p.d() - p0) * (1.0 / h);
      voxels.push_back({int(std::lround(q.x)), int(std::lround(q.y)), int(std::lround(q.z))});
    }
    const fem::FemResult r = fem::solve_self_weight(voxels, h, fem::FemSettings{});
    std::printf("| %.0fk | %zu | %.2f | %zu | %d | %d | %.1e | %.2f | %.0f |\n", target / 1e3,
                voxels.size(), h, r.dofs, r.levels, r.iterations, r.residual, r.seconds,
                peak_rss_mb());
    std::fflush(stdout);
  }
  return 0;
}
