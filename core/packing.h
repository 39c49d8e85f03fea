// Packing state: structure-of-arrays centers, radii and the two supports of every
// disk (docs/protocol.md section 2), plus the container. Ids are array slots 0..n-1.
//
// A support is an int32: a disk id (>= 0) or one of the negative codes below.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/container.h"

namespace silo {

using Support = std::int32_t;
inline constexpr Support support_none = -1;
inline constexpr Support support_base = -2;
inline constexpr Support support_left = -3;
inline constexpr Support support_right = -4;

// A support code names a disk (an id) or a wall.
inline bool is_disk(Support s) { return s >= 0; }
inline bool is_wall(Support s) { return s == support_left || s == support_right; }

struct Packing {
  Container container;
  std::vector<double> x, y, r;
  std::vector<Support> s1, s2;
  // Free-form header keys of the packing file (besides width/aperture/periodic),
  // kept in order; e.g. seed, amplitude, tap.
  std::vector<std::pair<std::string, std::string>> metadata;

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) {
    x.resize(n);
    y.resize(n);
    r.resize(n);
    s1.resize(n, support_none);
    s2.resize(n, support_none);
  }
  void add_disk(double xi, double yi, double ri, Support a = support_none, Support b = support_none) {
    x.push_back(xi);
    y.push_back(yi);
    r.push_back(ri);
    s1.push_back(a);
    s2.push_back(b);
  }
  void clear_supports() {
    std::fill(s1.begin(), s1.end(), support_none);
    std::fill(s2.begin(), s2.end(), support_none);
  }
  // Value of a metadata key, or `fallback`.
  std::string meta(const std::string& key, const std::string& fallback = "") const {
    for (const auto& [k, v] : metadata)
      if (k == key) return v;
    return fallback;
  }
  void set_meta(const std::string& key, const std::string& value) {
    for (auto& [k, v] : metadata)
      if (k == key) {
        v = value;
        return;
      }
    metadata.emplace_back(key, value);
  }
};

}  // namespace silo
