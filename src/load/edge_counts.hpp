#pragma once
// edge_counts.hpp — how many times each directed edge (a, b) of a mesh occurs, for the
// loader's winding repair and closed-mesh test: an open-addressing hash table sized once
// for the number of edges to be added (std::unordered_map allocates a node per edge, which
// was most of the cost of loading a large mesh).
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mode13 {

class EdgeCounts {
 public:
  // Room for `edges` calls of add(): the table is never more than half full.
  explicit EdgeCounts(size_t edges) : capacity_for_(edges) {
    int bits = 4;
    while ((size_t{1} << bits) < 2 * edges) ++bits;
    shift_ = 64 - bits;
    keys_.resize(size_t{1} << bits);
    counts_.resize(size_t{1} << bits, 0);
  }

  void add(uint32_t a, uint32_t b) {
    assert(added_++ < capacity_for_);
    const size_t i = slot(key(a, b));
    keys_[i] = key(a, b);
    ++counts_[i];
  }

  int count(uint32_t a, uint32_t b) const { return counts_[slot(key(a, b))]; }

  // Calls f(a, b, count) for every edge added.
  template <class F>
  void for_each(F f) const {
    for (size_t i = 0; i < keys_.size(); ++i) {
      if (counts_[i] != 0) {
        f(static_cast<uint32_t>(keys_[i] >> 32), static_cast<uint32_t>(keys_[i]), counts_[i]);
      }
    }
  }

 private:
  static uint64_t key(uint32_t a, uint32_t b) { return (uint64_t{a} << 32) | b; }

  // The slot holding `k`, or the empty one where it goes: Fibonacci hashing (the top bits of
  // k times 2^64 / golden ratio), then linear probing. A count of 0 marks an empty slot.
  size_t slot(uint64_t k) const {
    const size_t mask = keys_.size() - 1;
    size_t i = static_cast<size_t>((k * 0x9E3779B97F4A7C15ull) >> shift_);
    while (counts_[i] != 0 && keys_[i] != k) i = (i + 1) & mask;
    return i;
  }

  std::vector<uint64_t> keys_;
  std::vector<int> counts_;
  int shift_ = 0;
  size_t capacity_for_ = 0;
  size_t added_ = 0;
};

}  // namespace mode13
