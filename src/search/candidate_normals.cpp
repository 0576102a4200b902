#include "candidate_normals.h"

#include <cstdlib>

namespace chopper {

std::vector<vdbops::Vec3> octahedron_normals(int subdivisions) {
  // Octahedron faces subdivided n = 2^s times: lattice points with |i| + |j| + |k| = n.
  const int n = 1 << subdivisions;
  std::vector<vdbops::Vec3> out;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const int rest = n - std::abs(i) - std::abs(j);
      if (rest < 0) continue;
      for (int sign : {1, -1}) {
        if (rest == 0 && sign < 0) continue;  // k = 0 once
        const int k = sign * rest;
        // One of each opposite pair: the first non-zero of (k, j, i) positive.
        const int lead = k != 0 ? k : (j != 0 ? j : i);
        if (lead < 0) continue;
        out.push_back(vdbops::normalized(vdbops::Vec3(i, j, k)));
      }
    }
  return out;
}

}  // namespace chopper
