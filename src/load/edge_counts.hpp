#pragma once
// edge_counts.hpp — how many times each directed edge (a, b) of a mesh's polygons occurs,
// for the loader's winding repair and closed-mesh test. The edges are bucketed by their
// first corner (a counting sort: one array of offsets per position, one of second corners,
// each bucket sorted), so that building and asking walk memory mostly in order: a hash
// table of a large mesh's edges is tens of MB touched at random, and std::unordered_map
// also allocates a node per edge — most of the cost of loading a large mesh.
// Every corner index must be below `positions`.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mode13/mesh_data.hpp"

namespace mode13 {

class EdgeCounts {
 public:
  EdgeCounts(const std::vector<PolygonData>& polygons, size_t positions) : first_(positions + 1, 0) {
    size_t edges = 0;
    for (const PolygonData& p : polygons) {
      edges += p.corners.size();
      for (uint32_t a : p.corners) ++first_[a + 1];
    }
    for (size_t i = 1; i < first_.size(); ++i) first_[i] += first_[i - 1];
    second_.resize(edges);
    std::vector<size_t> next(first_.begin(), first_.end() - 1);
    for (const PolygonData& p : polygons) {
      const size_t n = p.corners.size();
      for (size_t i = 0; i < n; ++i) second_[next[p.corners[i]]++] = p.corners[i + 1 < n ? i + 1 : 0];
    }
    for (size_t a = 0; a + 1 < first_.size(); ++a) {
      std::sort(second_.begin() + static_cast<std::ptrdiff_t>(first_[a]),
                second_.begin() + static_cast<std::ptrdiff_t>(first_[a + 1]));
    }
  }

  int count(uint32_t a, uint32_t b) const {
    const auto begin = second_.begin() + static_cast<std::ptrdiff_t>(first_[a]);
    const auto end = second_.begin() + static_cast<std::ptrdiff_t>(first_[a + 1]);
    const auto [lo, hi] = std::equal_range(begin, end, b);
    return static_cast<int>(hi - lo);
  }

  // Calls f(a, b, count) once for every distinct edge.
  template <class F>
  void for_each(F f) const {
    for (size_t a = 0; a + 1 < first_.size(); ++a) {
      for (size_t i = first_[a]; i < first_[a + 1];) {
        size_t j = i;
        while (j < first_[a + 1] && second_[j] == second_[i]) ++j;
        f(static_cast<uint32_t>(a), second_[i], static_cast<int>(j - i));
        i = j;
      }
    }
  }

 private:
  std::vector<size_t> first_;     // edges from position a: second_[first_[a] .. first_[a + 1])
  std::vector<uint32_t> second_;  // their second corners, sorted within each bucket
};

}  // namespace mode13
