// Renumbering of a large bed's disks by position for one engine run
// (core/deposition.cpp, deposit): the disks are stored in rows of height 4
// r_max, by x within a row, so that a move's neighbours share cache lines;
// at the end the packing is put back in its own order. The engine breaks
// every tie by original id (ord), so the run gives the same bits
// (docs/model.md, "Renumbering").
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/packing.h"

namespace silo::engine {

class Renumbering {
 public:
  // Beds at least this large are renumbered (below it the copies cost more
  // than the locality saves; docs/performance.md, "Renumbering").
  static constexpr std::size_t min_disks = 50000;

  // Renumbers p in place: disk k of the run is disk ord()[k] of p.
  explicit Renumbering(Packing& p) : ord_(p.size()), slot_(p.size()) {
    const std::size_t n = p.size();
    double r_max = 0;
    for (const double r : p.r) r_max = std::max(r_max, r);
    const double row = 4 * r_max;
    {
      std::vector<std::pair<std::int64_t, double>> key(n);
      for (std::size_t i = 0; i < n; ++i) {
        ord_[i] = static_cast<int>(i);
        key[i] = {static_cast<std::int64_t>(std::floor(p.y[i] / row)), p.x[i]};
      }
      std::sort(ord_.begin(), ord_.end(), [&](int a, int b) { return key[a] < key[b] || (key[a] == key[b] && a < b); });
    }
    for (std::size_t k = 0; k < n; ++k) slot_[ord_[k]] = static_cast<int>(k);
    permute(p.x, ord_);
    permute(p.y, ord_);
    permute(p.r, ord_);
    map_supports(p, slot_);
    permute(p.s1, ord_);
    permute(p.s2, ord_);
  }

  const int* ord() const { return ord_.data(); }    // run id -> original id
  const int* slot() const { return slot_.data(); }  // original id -> run id

  // Puts p (as the run left it, nothing erased) back in the original order and
  // numbering; removed: run ids, made original ids.
  void restore(Packing& p, std::vector<int>& removed) const {
    map_supports(p, ord_);
    permute(p.x, slot_);
    permute(p.y, slot_);
    permute(p.r, slot_);
    permute(p.s1, slot_);
    permute(p.s2, slot_);
    for (int& i : removed) i = ord_[static_cast<std::size_t>(i)];
  }

 private:
  // a[k] = a[from[k]] for every k.
  template <class T>
  static void permute(std::vector<T>& a, const std::vector<int>& from) {
    std::vector<T> b(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) b[k] = a[static_cast<std::size_t>(from[k])];
    a.swap(b);
  }
  // Every disk support s becomes to[s].
  static void map_supports(Packing& p, const std::vector<int>& to) {
    for (auto* s : {&p.s1, &p.s2})
      for (Support& v : *s)
        if (is_disk(v)) v = static_cast<Support>(to[static_cast<std::size_t>(v)]);
  }

  std::vector<int> ord_, slot_;
};

}  // namespace silo::engine
