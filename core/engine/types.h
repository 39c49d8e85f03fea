// The engine's plain values (core/deposition.cpp and core/engine/): the events
// of a move, the candidates of a move and their canonical order, the sweep
// order's keys, and the buffers the engine's per-sweep lists live in.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/packing.h"

namespace silo::engine {

enum class Event { none, step, support_end, disk, wall, base, slope };  // slope: a hopper wall

struct Candidate {
  int id;
  double shift;
};

// The canonical order of candidates (id, then image shift). Events at the same
// parameter go to the earlier candidate in this order, so the result does not
// depend on the order in which an index backend reports them (and needs no sort).
inline bool precedes(const Candidate& a, const Candidate& b) { return a.id < b.id || (a.id == b.id && a.shift < b.shift); }
// The same order in a renumbered run (core/engine/renumber.h): by original id
// ord[id] (ord null: ids are the original ones). Ties are rare: only they read ord.
inline bool precedes(const Candidate& a, const Candidate& b, const int* ord) {
  if (!ord) return precedes(a, b);
  return ord[a.id] < ord[b.id] || (a.id == b.id && a.shift < b.shift);
}

// Position in the sweep order: center height at the start of the sweep, then
// original id (ord: the id a renumbered run's disk id has outside it,
// core/engine/renumber.h; id itself otherwise; it fills the key's padding).
struct Sweep_key {
  double y;
  int id;
  int ord;
};
// A disk with these supports is stable: on the base, or on two supports.
inline bool rests(Support s1, Support s2) { return s1 == support_base || (s1 != support_none && s2 != support_none); }

inline bool key_less(const Sweep_key& a, const Sweep_key& b) { return a.y < b.y || (a.y == b.y && a.ord < b.ord); }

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
  std::span<const T> contents() const { return {buf.data(), n}; }
  // Room for m elements (the size unchanged).
  void reserve(std::size_t m) {
    if (buf.size() < m) grow(m);
  }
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

// Inserts *k into its place in the sorted keys [lo, k); returns how many keys
// it moved over.
inline std::size_t insert_sorted(Sweep_key* lo, Sweep_key* k) {
  const Sweep_key v = *k;
  Sweep_key* m = k;
  for (; m != lo && key_less(v, *(m - 1)); --m) *m = *(m - 1);
  *m = v;
  return static_cast<std::size_t>(k - m);
}
// Sorts the keys [lo, hi) by key_less, by insertion (a part known to be nearly
// in order: each key a few places from its own).
inline void insertion_sort(Sweep_key* lo, Sweep_key* hi) {
  if (hi - lo < 2) return;
  for (Sweep_key* k = lo + 1; k != hi; ++k) insert_sorted(lo, k);
}
// The same for a part that is only likely to be nearly in order: by insertion
// while that stays cheap, else, once the keys moved exceed 8 per key, by
// std::sort. (y, ord) is a strict total order: the same sequence either way.
inline void sort_nearly_sorted(Sweep_key* lo, Sweep_key* hi) {
  const auto n = static_cast<std::size_t>(hi - lo);
  if (n < 2) return;
  std::size_t budget = 8 * n;
  for (Sweep_key* k = lo + 1; k != hi; ++k) {
    const std::size_t moved = insert_sorted(lo, k);
    if (moved > budget) {
      std::sort(lo, hi, [](const Sweep_key& a, const Sweep_key& b) { return key_less(a, b); });
      return;
    }
    budget -= moved;
  }
}

// Merges the sorted parts v[0, mid) and v[mid, n) (what std::inplace_merge
// does, without its temporary buffer each sweep): the new part is copied to buf
// (it only grows) and merged from the back, so the old part moves only above
// the least new key. (y, id) is a strict total order: every merge gives the
// same sequence.
inline void merge_sorted_parts(Sweep_key* v, std::size_t mid, std::size_t n, std::vector<Sweep_key>& buf) {
  if (mid == 0 || mid == n) return;
  const std::size_t n_new = n - mid;
  if (buf.size() < n_new) buf.resize(std::max(n_new, 2 * buf.size()));
  const Sweep_key* const b = buf.data();
  std::copy(v + mid, v + n, buf.data());
  Sweep_key* out = v + n;
  Sweep_key* a = v + mid;          // the old part's unmerged end
  const Sweep_key* e = b + n_new;  // the new part's
  // (Each new key from the greatest down: the old keys above it move up, then it.)
  while (e != b) {
    const Sweep_key k = *--e;
    while (a != v && key_less(k, *(a - 1))) *--out = *--a;
    *--out = k;
    if (a == v) {  // the new keys left go below it (out - a == e - b)
      std::copy(b, e, v);
      return;
    }
  }
}

// Erases the disks marked removed, renumbering the rest (in order) and remapping their supports.
inline void erase_removed(Packing& p, const std::vector<char>& removed) {
  const std::size_t n = p.size();
  std::vector<int> new_id(n, -1);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!removed[i]) new_id[i] = static_cast<int>(m++);
  auto remap = [&](Support s) { return is_disk(s) ? static_cast<Support>(new_id[s]) : s; };
  for (std::size_t i = 0; i < n; ++i) {
    if (removed[i]) continue;
    const auto k = static_cast<std::size_t>(new_id[i]);
    p.x[k] = p.x[i];
    p.y[k] = p.y[i];
    p.r[k] = p.r[i];
    p.s1[k] = remap(p.s1[i]);
    p.s2[k] = remap(p.s2[i]);
  }
  p.x.resize(m);
  p.y.resize(m);
  p.r.resize(m);
  p.s1.resize(m);
  p.s2.resize(m);
}

// The sweep of a near list or certificate that is void (before any real sweep).
constexpr std::int64_t stale_sweep = std::numeric_limits<std::int64_t>::min() / 4;

}  // namespace silo::engine
