#include "core/tapping.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <utility>
#include <stdexcept>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define SILO_MC_WIDE 1
#else
#define SILO_MC_WIDE 0
#endif

#include "core/error.h"
#include "core/format.h"
#include "core/mc_index.h"
#include "core/validate.h"

namespace silo {

void validate_tap_options(const Tap_options& o) {
  require_amplitude(o.amplitude, "amplitude");
  require_non_negative_count(o.mc_sweeps, "mc_sweeps");
  require_delta(o.deposition.delta, "delta");
}

void expand_vertically(Packing& p, double amplitude) {
  for (double& y : p.y) y *= amplitude;
}

double max_radius(const Packing& p) {
  double r_max = 0;
  for (double r : p.r) r_max = std::max(r_max, r);
  return r_max;
}

Mc_index::Mc_index(const Packing& p, Kind kind) : width_(p.container.width), periodic_(p.container.periodic) {
  const std::size_t n = p.size();
  double r_min = std::numeric_limits<double>::infinity(), y_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    r_min = std::min(r_min, p.r[i]);
    r_max_ = std::max(r_max_, p.r[i]);
    y_max = std::max(y_max, p.y[i]);
  }
  if (kind == Kind::exclusive_cells && n > 0 && r_min > 0 && std::isfinite(y_max) && try_cells(p, r_min, y_max)) return;
  use_grid(p);
}

bool Mc_index::try_cells(const Packing& p, double r_min, double y_max) {
  // Side at most 2 r_min / sqrt 2 (1 - 1e-6): the diagonal is below every
  // contact distance by far more than the rounding of the centers and of
  // their cells, so two centers in one cell are closer than contact.
  const double side = 2 * r_min / std::sqrt(2.0) * (1 - 1e-6);
  const double cols = std::ceil(width_ / side);
  if (!(cols <= 1e6)) return false;
  cols_ = std::max<std::int64_t>(1, static_cast<std::int64_t>(cols));
  cell_ = width_ / static_cast<double>(cols_);
  inv_cell_ = 1 / cell_;
  // A query's block spans 2 reach <= 4 r_max (and the padding) per side.
  if (std::ceil(4 * r_max_ * (1 + 1e-9) * inv_cell_ + 1e-6) + 1 > static_cast<double>(max_block_side)) return false;
  max_cells_ = 64 * static_cast<std::int64_t>(p.size()) + 4096;
  rows_ = row_of(y_max) + 1;
  if (rows_ > max_cells_ / cols_) return false;
  stride_ = cols_ + 3;
  // The largest block spans floor(a) - floor(b) + 1 cells for a - b at most
  // 2 reach / cell (up to rounding, far below 1e-6).
  block4_ = !periodic_ && 2 * ((2 * r_max_) * (1 + 1e-9) + 1e-9) * inv_cell_ + 1e-6 < 3;
  resize_cells(rows_);
  where_.assign(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto c = static_cast<std::size_t>(cell_of(p.x[i], p.y[i]));
    if (cell_id_[c] >= 0) return false;  // two centers closer than the margin allows
    cell_x_[c] = p.x[i];
    cell_y_[c] = p.y[i];
    cell_r_[c] = p.r[i];
    cell_id_[c] = static_cast<int>(i);
    where_[i] = static_cast<std::int64_t>(c);
  }
  return true;
}

void Mc_index::resize_cells(std::int64_t rows) {
  const auto n = static_cast<std::size_t>((rows + 3) * stride_);
  cell_x_.resize(n, empty_x);
  cell_y_.resize(n, 0);
  cell_r_.resize(n, 0);
  cell_id_.resize(n, -1);
}

void Mc_index::use_grid(const Packing& p) {
  cell_x_ = {};
  cell_y_ = {};
  cell_r_ = {};
  cell_id_ = {};
  where_ = {};
  grid_ = std::make_unique<geo::Cell_grid>(width_, periodic_, std::max(2 * r_max_, 1e-6), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) grid_->insert(static_cast<int>(i), {p.x[i], p.y[i]});
}

inline void Mc_index::move(const Packing& p, std::size_t i) {
  const double x = p.x[i], y = p.y[i];
  if (grid_) {
    grid_->move(static_cast<int>(i), {x, y});
    return;
  }
  const std::int64_t c = cell_of(x, y), old = where_[i];
  if (c == old) {
    cell_x_[static_cast<std::size_t>(c)] = x;
    cell_y_[static_cast<std::size_t>(c)] = y;
    return;
  }
  relocate(p, i, c);
}

void Mc_index::relocate(const Packing& p, std::size_t i, std::int64_t c) {
  const std::int64_t row = c / stride_;
  if (row >= rows_) {
    const std::int64_t rows = row + 1 + rows_ / 8;
    if (rows > max_cells_ / cols_) {
      use_grid(p);
      return;
    }
    rows_ = rows;
    resize_cells(rows_);
  }
  const auto e = static_cast<std::size_t>(c);
  // (The center in that cell would have been closer than contact: overlaps() found it.)
  if (cell_id_[e] >= 0) throw std::logic_error("Monte Carlo index: a move into an occupied cell");
  clear_cell(static_cast<std::size_t>(where_[i]));
  cell_x_[e] = p.x[i];
  cell_y_[e] = p.y[i];
  cell_r_[e] = p.r[i];
  cell_id_[e] = static_cast<int>(i);
  where_[i] = c;
}

// The queries of Mc_index (declared and described in core/mc_index.h; only
// try_move uses them, so they are defined, and inlined, here).
// overlaps and overlaps_wide: the same query, with Block4 for the 4 x 4 blocks.
template <bool (Mc_index::*Block4)(double, double, double) const>
[[gnu::always_inline]] inline bool Mc_index::overlaps_with(const Packing& packing, std::size_t i, double x, double y,
                                                           double r) {
  if (grid_) return overlaps_in_grid(packing, i, x, y, r);
  // i's own cell reads as empty meanwhile (a NaN center is never closer than contact).
  double& own_x = cell_x_[static_cast<std::size_t>(where_[i])];
  const double x_i = own_x;
  own_x = empty_x;
  const bool hit = periodic_ ? overlaps_in_periodic_cells(x, y, r)
                   : block4_ ? (this->*Block4)(x, y, r)
                             : overlaps_in_cells(x, y, r);
  own_x = x_i;
  return hit;
}

inline bool Mc_index::overlaps(const Packing& packing, std::size_t i, double x, double y, double r) {
  return overlaps_with<&Mc_index::overlaps_in_block4>(packing, i, x, y, r);
}

[[gnu::noinline]] bool Mc_index::overlaps_in_grid(const Packing& packing, std::size_t i, double x, double y, double r) const {
  return grid_->any_within({x, y}, r + r_max_, [&](int id, double shift) {
    const auto k = static_cast<std::size_t>(id);
    if (k == i) return false;
    const double ex = packing.x[k] + shift - x;
    const double ey = packing.y[k] - y;
    const double contact = r + packing.r[k];
    return ex * ex + ey * ey < contact * contact;
  });
}

[[gnu::noinline]] bool Mc_index::overlaps_in_cells(double x, double y, double r) const {
  const double reach = (r + r_max_) * (1 + 1e-9) + 1e-9;  // rounding of the block's bounds
  const std::int64_t row_lo = row_of(y - reach), row_hi = std::min(row_of(y + reach), rows_ - 1);
  const std::int64_t col_lo = std::max<std::int64_t>(col_of(x - reach), 0);
  const std::int64_t col_hi = std::min<std::int64_t>(col_of(x + reach), cols_ - 1);
#if defined(__SSE2__)
  const __m128d vx = _mm_set1_pd(x), vy = _mm_set1_pd(y), vr = _mm_set1_pd(r);
  for (std::int64_t row = row_lo; row <= row_hi; ++row) {
    const auto base = static_cast<std::size_t>(row * stride_);
    const double* cx = &cell_x_[base];
    const double* cy = &cell_y_[base];
    const double* cr = &cell_r_[base];
    __m128d hit = _mm_setzero_pd();
    for (std::int64_t col = col_lo; col <= col_hi; col += 2) {
      const __m128d ex = _mm_sub_pd(_mm_loadu_pd(cx + col), vx);
      const __m128d ey = _mm_sub_pd(_mm_loadu_pd(cy + col), vy);
      const __m128d contact = _mm_add_pd(vr, _mm_loadu_pd(cr + col));
      const __m128d d2 = _mm_add_pd(_mm_mul_pd(ex, ex), _mm_mul_pd(ey, ey));
      hit = _mm_or_pd(hit, _mm_cmplt_pd(d2, _mm_mul_pd(contact, contact)));
    }
    if (_mm_movemask_pd(hit) != 0) return true;
  }
  return false;
#else
  for (std::int64_t row = row_lo; row <= row_hi; ++row) {
    const auto base = static_cast<std::size_t>(row * stride_);
    bool hit = false;
    for (std::int64_t col = col_lo; col <= col_hi; ++col) hit |= hits(base + static_cast<std::size_t>(col), x, y, r, 0.0);
    if (hit) return true;
  }
  return false;
#endif
}

// The first cell (lowest row, leftmost column) of the 4 x 4 block a query of a
// disk of radius r at (x, y) reads, clamped into the container's cells.
[[gnu::always_inline]] inline std::size_t Mc_index::block4_base(double x, double y, double r) const {
  const double reach = (r + r_max_) * (1 + 1e-9) + 1e-9;  // rounding of the block's bounds
  const std::int64_t row_lo = std::min(row_of(y - reach), rows_ - 1);
  const std::int64_t col_lo = std::clamp<std::int64_t>(col_of(x - reach), 0, cols_ - 1);
  return static_cast<std::size_t>(row_lo * stride_ + col_lo);
}

inline bool Mc_index::overlaps_in_block4(double x, double y, double r) const {
  const std::size_t base = block4_base(x, y, r);
  const auto stride = static_cast<std::size_t>(stride_);
  const double* cx = cell_x_.data() + base;
  const double* cy = cell_y_.data() + base;
  const double* cr = cell_r_.data() + base;
#if defined(__SSE2__)
  const __m128d vx = _mm_set1_pd(x), vy = _mm_set1_pd(y), vr = _mm_set1_pd(r);
  const auto pair = [&](std::size_t c) {
    const __m128d ex = _mm_sub_pd(_mm_loadu_pd(cx + c), vx);
    const __m128d ey = _mm_sub_pd(_mm_loadu_pd(cy + c), vy);
    const __m128d contact = _mm_add_pd(vr, _mm_loadu_pd(cr + c));
    const __m128d d2 = _mm_add_pd(_mm_mul_pd(ex, ex), _mm_mul_pd(ey, ey));
    return _mm_cmplt_pd(d2, _mm_mul_pd(contact, contact));
  };
  // The rows of the center first (row_lo + 1 or + 2): most disks closer than
  // contact are beside the moved disk (a tap expands vertically).
  for (const std::size_t row : {stride, 2 * stride, std::size_t{0}, 3 * stride})
    if (_mm_movemask_pd(_mm_or_pd(pair(row), pair(row + 2))) != 0) return true;
#else
  for (std::size_t row = 0; row < 4 * stride; row += stride) {
    bool hit = false;
    for (std::size_t col = row; col < row + 4; ++col) hit |= hits(base + col, x, y, r, 0.0);
    if (hit) return true;
  }
#endif
  return false;
}

bool Mc_index::cpu_has_wide() {
#if SILO_MC_WIDE
  static const bool has = __builtin_cpu_supports("avx");
  return has;
#else
  return false;
#endif
}

#if SILO_MC_WIDE
// overlaps_in_block4 with the four cells of a row in one AVX register (the
// same IEEE operations per cell; no contraction: -ffp-contract=off).
[[gnu::target("avx")]] inline bool Mc_index::overlaps_in_block4_wide(double x, double y, double r) const {
  const std::size_t base = block4_base(x, y, r);
  const auto stride = static_cast<std::size_t>(stride_);
  const double* cx = cell_x_.data() + base;
  const double* cy = cell_y_.data() + base;
  const double* cr = cell_r_.data() + base;
  const __m256d vx = _mm256_set1_pd(x), vy = _mm256_set1_pd(y), vr = _mm256_set1_pd(r);
  for (const std::size_t row : {stride, 2 * stride, std::size_t{0}, 3 * stride}) {
    const __m256d ex = _mm256_sub_pd(_mm256_loadu_pd(cx + row), vx);
    const __m256d ey = _mm256_sub_pd(_mm256_loadu_pd(cy + row), vy);
    const __m256d contact = _mm256_add_pd(vr, _mm256_loadu_pd(cr + row));
    const __m256d d2 = _mm256_add_pd(_mm256_mul_pd(ex, ex), _mm256_mul_pd(ey, ey));
    if (_mm256_movemask_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(contact, contact), _CMP_LT_OQ)) != 0) return true;
  }
  return false;
}

[[gnu::target("avx")]] inline bool Mc_index::overlaps_wide(const Packing& packing, std::size_t i, double x, double y,
                                                           double r) {
  return overlaps_with<&Mc_index::overlaps_in_block4_wide>(packing, i, x, y, r);
}
#else
bool Mc_index::overlaps_wide(const Packing& packing, std::size_t i, double x, double y, double r) {
  return overlaps(packing, i, x, y, r);
}
#endif

inline bool Mc_index::hits(std::size_t c, double x, double y, double r, double shift) const {
  const double ex = (cell_x_[c] + shift) - x;
  const double ey = cell_y_[c] - y;
  const double contact = r + cell_r_[c];
  return ex * ex + ey * ey < contact * contact;
}

[[gnu::noinline]] bool Mc_index::overlaps_in_periodic_cells(double x, double y, double r) const {
  const double reach = (r + r_max_) * (1 + 1e-9) + 1e-9;  // rounding of the block's bounds
  const std::int64_t row_lo = row_of(y - reach), row_hi = std::min(row_of(y + reach), rows_ - 1);
  const std::int64_t col_lo = col_of(x - reach), col_hi = col_of(x + reach);
  const std::int64_t k_lo = col_lo >= 0 ? col_lo / cols_ : -((cols_ - 1 - col_lo) / cols_);
  for (std::int64_t row = row_lo; row <= row_hi; ++row) {
    const auto base = static_cast<std::size_t>(row * stride_);
    std::int64_t k = k_lo, c = col_lo - k_lo * cols_;
    double shift = static_cast<double>(k) * width_;
    bool hit = false;
    for (std::int64_t col = col_lo; col <= col_hi; ++col) {
      hit |= hits(base + static_cast<std::size_t>(c), x, y, r, shift);
      if (++c == cols_) {
        c = 0;
        shift = static_cast<double>(++k) * width_;
      }
    }
    if (hit) return true;
  }
  return false;
}

namespace {

// The trial move of disk i by (dx, dy) (see try_displacement), inlined into
// the sweep's loop (no call, prologue and argument passing per trial).
// Walled: the moves of a hopper or obstacles also test `walls` (null otherwise);
// the box's instantiation has no such test.
template <bool Wide, bool Walled>
[[gnu::always_inline]] inline bool try_move(Packing& p, Mc_index& index, const Mc_walls* walls, std::size_t i,
                                            double dx, double dy) {
  const double r = p.r[i];
  const double W = p.container.width;
  double x = p.x[i] + dx;
  const double y = p.y[i] + dy;
  if (y - r < 0) return false;
  if (p.container.periodic) {
    x -= W * std::floor(x / W);
    if (x >= W) x = 0;  // rounding of a tiny negative x
  } else if (x - r < 0 || x + r > W) {
    return false;
  }
  if constexpr (Walled) {
    if (!walls->clear(x, y, r)) return false;
  }
  if (Wide ? index.overlaps_wide(p, i, x, y, r) : index.overlaps(p, i, x, y, r)) return false;
  p.x[i] = x;
  p.y[i] = y;
  index.move(p, i);
  return true;
}

}  // namespace

bool try_displacement(Packing& p, Mc_index& index, std::size_t i, double dx, double dy) {
  return try_move<false, false>(p, index, nullptr, i, dx, dy);
}

bool try_displacement(Packing& p, Mc_index& index, const Mc_walls& walls, std::size_t i, double dx, double dy) {
  return try_move<false, true>(p, index, &walls, i, dx, dy);
}

namespace {

template <bool Wide, bool Walled>
[[gnu::always_inline]] inline std::int64_t sweep(Packing& p, Mc_index& index, const Mc_walls* walls, double max_step,
                                                 Rng& rng) {
  const std::size_t n = p.size();
  thread_local std::vector<std::size_t> order;
  thread_local Below_table below;  // rng.below(k) without a division
  below.extend(n);
  order.resize(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t k = n; k > 1; --k) std::swap(order[k - 1], order[below.draw(rng, k)]);
  std::int64_t accepted = 0;
  for (const std::size_t i : order) {
    // Length uniform in the open interval (0, max_step): u = 0 is redrawn.
    double u;
    do u = rng.uniform();
    while (u == 0.0);
    const double length = max_step * u;
    const double angle = 2 * M_PI * rng.uniform();
    if (try_move<Wide, Walled>(p, index, walls, i, length * std::cos(angle), length * std::sin(angle))) ++accepted;
  }
  return accepted;
}

#if SILO_MC_WIDE
[[gnu::target("avx")]] std::int64_t sweep_wide(Packing& p, Mc_index& index, double max_step, Rng& rng) {
  return sweep<true, false>(p, index, nullptr, max_step, rng);
}
[[gnu::target("avx")]] std::int64_t sweep_wide_walled(Packing& p, Mc_index& index, const Mc_walls& walls,
                                                      double max_step, Rng& rng) {
  return sweep<true, true>(p, index, &walls, max_step, rng);
}
#endif

}  // namespace

std::int64_t monte_carlo_sweep(Packing& p, Mc_index& index, double max_step, Rng& rng) {
#if SILO_MC_WIDE
  if (index.wide()) return sweep_wide(p, index, max_step, rng);
#endif
  return sweep<false, false>(p, index, nullptr, max_step, rng);
}

std::int64_t monte_carlo_sweep(Packing& p, Mc_index& index, const Mc_walls& walls, double max_step, Rng& rng) {
#if SILO_MC_WIDE
  if (index.wide()) return sweep_wide_walled(p, index, walls, max_step, rng);
#endif
  return sweep<false, true>(p, index, &walls, max_step, rng);
}

void expand_in_container(Packing& p, double amplitude) {
  if (p.container.obstacles.empty()) {  // the box and a hopper: y -> A y keeps every disk inside
    expand_vertically(p, amplitude);
    return;
  }
  const std::vector<Obstacle>& obstacles = p.container.obstacles;
  const std::size_t n = p.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.y[a] < p.y[b]; });
  std::vector<std::size_t> placed, displaced;
  placed.reserve(n);
  // The open interval of heights where a disk at x of radius r overlaps the disk (cx, cy, cr), if any.
  const auto blocked = [](double x, double r, double cx, double cy, double cr, double& lo, double& hi) {
    const double ex = x - cx, contact = r + cr;
    if (!(std::abs(ex) < contact)) return false;
    const double h = std::sqrt(contact * contact - ex * ex);
    lo = cy - h;
    hi = cy + h;
    return true;
  };
  const auto overlaps = [&](double x, double y, double r, double cx, double cy, double cr) {
    const double ex = x - cx, ey = y - cy, contact = r + cr;
    return ex * ex + ey * ey < contact * contact;
  };
  std::vector<double> ends;
  std::vector<std::pair<double, double>> spans;
  for (const std::size_t i : order) {
    const double x = p.x[i], r = p.r[i], y0 = p.y[i], target = y0 * amplitude;
    bool conflict = false;
    for (const Obstacle& o : obstacles) conflict = conflict || overlaps(x, target, r, o.x, o.y, o.radius);
    for (const std::size_t d : displaced) conflict = conflict || overlaps(x, target, r, p.x[d], p.y[d], p.r[d]);
    if (!conflict) {
      p.y[i] = target;
      placed.push_back(i);
      continue;
    }
    // The free height nearest to the target, not below where the disk was (ties: the higher).
    spans.clear();
    ends.assign({y0});
    double lo = 0, hi = 0;
    const auto add = [&](double cx, double cy, double cr) {
      if (!blocked(x, r, cx, cy, cr, lo, hi)) return;
      spans.emplace_back(lo, hi);
      const double margin = 1e-9 * (1 + std::abs(cy));  // clear by more than the rounding of the ends
      ends.push_back(lo - margin);
      ends.push_back(hi + margin);
    };
    for (const Obstacle& o : obstacles) add(o.x, o.y, o.radius);
    for (const std::size_t j : placed) add(p.x[j], p.y[j], p.r[j]);
    double best = std::numeric_limits<double>::infinity();
    for (const double c : ends) {
      if (c < y0) continue;
      bool free = true;
      for (const auto& [a, b] : spans) free = free && !(c > a && c < b);
      if (!free) continue;
      const double d = std::abs(c - target), db = std::abs(best - target);
      if (d < db || (d == db && c > best)) best = c;
    }
    p.y[i] = best;
    placed.push_back(i);
    displaced.push_back(i);
  }
}

Tap_stats tap(Packing& p, const Tap_options& options, Rng& rng) {
  validate_tap_options(options);
  return tap_validated(p, options, rng);
}

Tap_stats tap_validated(Packing& p, const Tap_options& options, Rng& rng) {
  if (p.container.aperture > 0)
    throw Error("tapping needs a closed base, but the packing has aperture " + format_number(p.container.aperture));
  Tap_stats stats;
  // A hopper or obstacles: the walled sweeps, chosen once per tap (the box's are unchanged);
  // expand_in_container is the box's expansion wherever there are no obstacles.
  const bool walled = p.container.has_hopper() || !p.container.obstacles.empty();
  expand_in_container(p, options.amplitude);
  if (options.mc_sweeps > 0 && p.size() > 0) {
    Mc_index index(p);
    const double max_step = options.amplitude - 1.0;
    const std::optional<Mc_walls> walls = walled ? std::optional<Mc_walls>(p.container) : std::nullopt;
    for (int s = 0; s < options.mc_sweeps; ++s) {
      if (options.deposition.stop && options.deposition.stop->load(std::memory_order_relaxed)) throw Interrupted();
      stats.mc_accepted += walls ? monte_carlo_sweep(p, index, *walls, max_step, rng)
                                 : monte_carlo_sweep(p, index, max_step, rng);
      stats.mc_trials += static_cast<std::int64_t>(p.size());
    }
  }
  p.clear_supports();
  Deposition_options d = options.deposition;
  d.seed = rng.next();
  const Deposition_result res = deposit(p, d);
  if (!res.removed.empty()) throw Error("tap lost " + std::to_string(res.removed.size()) + " disks");
  stats.deposition = res.stats;
  return stats;
}

}  // namespace silo
