/// @file grid_components.h
/// @brief 4-connected components of a 2D pixel grid (cross-sections sampled on a plane).
#pragma once

#include <algorithm>
#include <vector>

namespace chopper {

/// Components of the pixels with @p cls ≥ 0, two pixels joining when they touch by an edge and
/// have the same class; each component's pixel indices (j·nu + i) ascending, components in the
/// order of their first pixel.
inline std::vector<std::vector<int>> grid_components(int nu, int nv, const std::vector<int>& cls) {
  std::vector<std::vector<int>> comps;
  std::vector<char> seen(cls.size(), 0);
  std::vector<int> stack;
  for (int start = 0; start < int(cls.size()); ++start) {
    if (cls[start] < 0 || seen[start]) continue;
    comps.emplace_back();
    seen[start] = 1;
    stack.assign(1, start);
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      comps.back().push_back(c);
      const int i = c % nu, j = c / nu;
      const int nb[4][2] = {{i + 1, j}, {i - 1, j}, {i, j + 1}, {i, j - 1}};
      for (const auto& n : nb) {
        if (n[0] < 0 || n[1] < 0 || n[0] >= nu || n[1] >= nv) continue;
        const int k = n[1] * nu + n[0];
        if (!seen[k] && cls[k] == cls[start]) {
          seen[k] = 1;
          stack.push_back(k);
        }
      }
    }
    std::sort(comps.back().begin(), comps.back().end());
  }
  return comps;
}

}  // namespace chopper
