// The engine's plain values (core/deposition.cpp and core/engine/): the events
// of a move, the candidates of a move and their canonical order, the sweep
// order's keys, and the buffers the engine's per-sweep lists live in.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/packing.h"

namespace silo::engine {

enum class Event { none, step, support_end, disk, wall, base };

struct Candidate {
  int id;
  double shift;
};

// The canonical order of candidates (id, then image shift). Events at the same
// parameter go to the earlier candidate in this order, so the result does not
// depend on the order in which an index backend reports them (and needs no sort).
inline bool precedes(const Candidate& a, const Candidate& b) { return a.id < b.id || (a.id == b.id && a.shift < b.shift); }

// Position in the sweep order: center height at the start of the sweep, then id.
struct Sweep_key {
  double y;
  int id;
};
// A disk with these supports is stable: on the base, or on two supports.
inline bool rests(Support s1, Support s2) { return s1 == support_base || (s1 != support_none && s2 != support_none); }

inline bool key_less(const Sweep_key& a, const Sweep_key& b) { return a.y < b.y || (a.y == b.y && a.id < b.id); }

// A sequence whose storage only grows (the engine's per-sweep lists): size
// changes write no elements and free nothing, and push_back's capacity check is
// inline with its growth out of line.
template <class T>
struct Growing_buffer {
  std::vector<T> buf;
  std::size_t n = 0;
  T* data() { return buf.data(); }
  const T* data() const { return buf.data(); }
  T* begin() { return buf.data(); }
  T* end() { return buf.data() + n; }
  const T* begin() const { return buf.data(); }
  const T* end() const { return buf.data() + n; }
  std::size_t size() const { return n; }
  bool empty() const { return n == 0; }
  T& operator[](std::size_t k) { return buf[k]; }
  const T& operator[](std::size_t k) const { return buf[k]; }
  // m elements; those beyond the old size are unspecified (to be written).
  void resize(std::size_t m) {
    if (buf.size() < m) grow(m);
    n = m;
  }
  void push_back(const T& v) {
    if (n == buf.size()) grow(n + 1);
    buf[n++] = v;
  }
  [[gnu::noinline]] void grow(std::size_t m) { buf.resize(std::max<std::size_t>({m, 2 * buf.size(), 64})); }
};

// The sweep of a near list or certificate that is void (before any real sweep).
constexpr std::int64_t stale_sweep = std::numeric_limits<std::int64_t>::min() / 4;

}  // namespace silo::engine
