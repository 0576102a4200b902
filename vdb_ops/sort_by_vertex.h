/// @file sort_by_vertex.h
/// @brief Sorting a mesh's edges, faces or corners whose order starts with a vertex index: a
/// counting pass over the vertices, then a sort within each vertex's few items. The result is
/// what std::sort with @p less gives (a mesh's half-edges: O(n) instead of O(n log n), and the
/// most frequent sort of the parts stage).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace vdbops {

/// Sorts @p items by @p less, which must order by @p first(item) (a vertex index below
/// @p vertices) before anything else.
template <typename T, typename First, typename Less>
void sort_by_vertex(std::vector<T>& items, size_t vertices, First first, Less less) {
  std::vector<uint32_t> start(vertices + 1, 0);
  for (const T& x : items) ++start[size_t(first(x)) + 1];
  for (size_t v = 0; v < vertices; ++v) start[v + 1] += start[v];
  std::vector<T> sorted(items.size());
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (const T& x : items) sorted[fill[size_t(first(x))]++] = x;
  for (size_t v = 0; v < vertices; ++v)
    if (start[v + 1] - start[v] > 1)
      std::sort(sorted.begin() + start[v], sorted.begin() + start[v + 1], less);
  items = std::move(sorted);
}

}  // namespace vdbops
