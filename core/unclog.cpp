#include "core/unclog.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "core/discharge.h"
#include "core/error.h"
#include "core/mc_index.h"
#include "core/tapping.h"

namespace silo {

const char* to_string(Unclog_kind kind) { return kind == Unclog_kind::tap ? "tap" : "local"; }

Unclog_kind parse_unclog_kind(const std::string& name, const std::string& what) {
  if (name == "tap") return Unclog_kind::tap;
  if (name == "local") return Unclog_kind::local;
  throw Error(what + " = " + name + " must be tap or local");
}

const char* to_string(Sequence_end end) {
  switch (end) {
    case Sequence_end::clogs:
      return "clogs";
    case Sequence_end::emptied:
      return "emptied";
    case Sequence_end::stuck:
      return "stuck";
  }
  return "clogs";
}

double unclog_radius(const Unclog_options& options, double aperture) {
  return options.radius > 0 ? options.radius : aperture + 1.0;
}

void validate_unclog_options(const Unclog_options& o, Parameter_style style) {
  require_amplitude(o.amplitude, parameter_name("unclog_amplitude", style));
  require_non_negative(o.radius, parameter_name("unclog_radius", style));
  require_non_negative_count(o.mc_sweeps, parameter_name("unclog_sweeps", style));
}

std::uint64_t unclog_stream(Unclog_kind kind) { return 0x0c1090000ull + static_cast<std::uint64_t>(kind); }

namespace {

// True if disk i centered at (x, y) would be closer than contact to another disk
// (the Monte Carlo test, by a scan: only moves out of the silo need it).
bool overlaps_any(const Packing& p, std::size_t i, double x, double y) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (k == i) continue;
    const double ex = p.container.nearest_image_x(p.x[k], x) - x;
    const double ey = p.y[k] - y;
    const double contact = p.r[i] + p.r[k];
    if (ex * ex + ey * ey < contact * contact) return true;
  }
  return false;
}

// Disk d loses its support s (the engine's rule: a second support becomes the
// first; with none left, or only a wall, the disk falls).
void release(Packing& p, std::size_t d, Support s) {
  if (p.s1[d] == s) {
    p.s1[d] = p.s2[d];
    p.s2[d] = support_none;
  } else if (p.s2[d] == s) {
    p.s2[d] = support_none;
  }
  if (is_wall(p.s1[d]) && p.s2[d] == support_none) p.s1[d] = support_none;
}

// The shake's state: the packing, which disks it moves, and their renumbering
// when one leaves.
struct Shake {
  Packing& p;
  std::vector<int> original;        // per disk: its id in the packing given
  std::vector<char> moved;          // per disk: a move was accepted
  std::vector<std::size_t> shaken;  // the disks the sweeps move, ascending

  // Erases disk i (it left through the outlet): its dependents lose it, ids
  // above i shift down by one, in the packing and in `order` (the sweep's
  // remaining visits) alike.
  void erase(std::size_t i, std::vector<std::size_t>& order) {
    const auto id = static_cast<Support>(i);
    for (std::size_t d = 0; d < p.size(); ++d)
      if (p.s1[d] == id || p.s2[d] == id) release(p, d, id);
    const auto cut = [i](auto& v) { v.erase(v.begin() + static_cast<std::ptrdiff_t>(i)); };
    cut(p.x);
    cut(p.y);
    cut(p.r);
    cut(p.s1);
    cut(p.s2);
    cut(original);
    cut(moved);
    for (auto* s : {&p.s1, &p.s2})
      for (Support& v : *s)
        if (v > id) --v;
    shaken.erase(std::remove(shaken.begin(), shaken.end(), i), shaken.end());
    for (auto& k : shaken)
      if (k > i) --k;
    for (auto& k : order)
      if (k > i) --k;
  }
};

}  // namespace

Unclog_stats unclog(Packing& p, const Unclog_options& o, Rng& rng, const std::atomic<bool>* stop) {
  validate_unclog_options(o, Parameter_style::keyword);
  const Container& c = p.container;
  if (!(c.aperture > 0)) throw Error("unclogging needs an open outlet, but the packing has aperture 0");
  Unclog_stats stats;
  const bool whole = o.kind == Unclog_kind::tap;
  Shake shake{p, std::vector<int>(p.size()), std::vector<char>(p.size(), 0), {}};
  std::iota(shake.original.begin(), shake.original.end(), 0);
  // A hopper or obstacles: the walled expansion and moves (core/mc_index.h), chosen once.
  const std::optional<Mc_walls> walls =
      c.has_hopper() || !c.obstacles.empty() ? std::optional<Mc_walls>(c) : std::nullopt;
  if (whole && walls)
    expand_in_container(p, o.amplitude);
  else if (whole)
    expand_vertically(p, o.amplitude);
  const double radius = unclog_radius(o, c.aperture);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = c.nearest_image_x(p.x[i], c.center_x()) - c.center_x();
    if (whole || dx * dx + p.y[i] * p.y[i] <= radius * radius) shake.shaken.push_back(i);
  }
  stats.shaken = shake.shaken.size();
  if (o.mc_sweeps > 0 && !shake.shaken.empty()) {
    auto index = std::make_unique<Mc_index>(p);
    const double max_step = o.amplitude - 1.0;
    const double W = c.width;
    std::vector<std::size_t> order;
    for (int s = 0; s < o.mc_sweeps && !shake.shaken.empty(); ++s) {
      if (stop && stop->load(std::memory_order_relaxed)) throw Interrupted();
      order = shake.shaken;  // Fisher-Yates, as a tap's sweep
      for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[rng.below(k)]);
      for (std::size_t pos = 0; pos < order.size(); ++pos) {
        const std::size_t i = order[pos];
        double u;
        do u = rng.uniform();
        while (u == 0.0);
        const double length = max_step * u;
        const double angle = 2 * M_PI * rng.uniform();
        const double dx = length * std::cos(angle), dy = length * std::sin(angle);
        ++stats.mc_trials;
        double x = p.x[i] + dx;
        const double y = p.y[i] + dy;
        if (c.periodic) {
          x -= W * std::floor(x / W);
          if (x >= W) x = 0;
        }
        if (y - p.r[i] < 0 && c.is_over_aperture(x)) {
          // Below the base level over the opening: out of the silo, if the place is free.
          if (!c.periodic && (x - p.r[i] < 0 || x + p.r[i] > W)) continue;
          if (overlaps_any(p, i, x, y)) continue;
          if (walls && !walls->clear_of_obstacles(x, y, p.r[i])) continue;  // (a wall's tip is never an obstacle)
          ++stats.mc_accepted;
          stats.removed.push_back(shake.original[i]);
          shake.erase(i, order);
          index = std::make_unique<Mc_index>(p);
          continue;
        }
        if (walls ? try_displacement(p, *index, *walls, i, dx, dy) : try_displacement(p, *index, i, dx, dy)) {
          ++stats.mc_accepted;
          shake.moved[i] = 1;
        }
      }
    }
  }
  if (whole) {
    p.clear_supports();
    return stats;
  }
  // Local: the moved disks start afresh; the disks they held lose them.
  for (std::size_t d = 0; d < p.size(); ++d) {
    if (shake.moved[d]) continue;
    for (const Support s : {p.s1[d], p.s2[d]})
      if (is_disk(s) && shake.moved[static_cast<std::size_t>(s)]) release(p, d, s);
  }
  for (std::size_t d = 0; d < p.size(); ++d)
    if (shake.moved[d]) p.s1[d] = p.s2[d] = support_none;
  return stats;
}

std::size_t Sequence_result::clogs() const {
  return static_cast<std::size_t>(std::count_if(avalanches.begin(), avalanches.end(),
                                                [](const Avalanche& a) { return a.clogged; }));
}

namespace {

void add_stats(Deposition_stats& sum, const Deposition_stats& s) {
  sum.sweeps += s.sweeps;
  sum.moves += s.moves;
  sum.falls += s.falls;
  sum.rolls += s.rolls;
  sum.lazy_moves += s.lazy_moves;
  sum.certified_rolls += s.certified_rolls;
  sum.watched_rolls += s.watched_rolls;
}

}  // namespace

Sequence_result run_avalanche_sequence(Packing& p, const Sequence_options& o,
                                       const std::function<void(const Avalanche&, const Packing&)>& after) {
  validate_aperture(o.aperture, p.container.width);
  validate_unclog_options(o.unclog, Parameter_style::keyword);
  require_count(o.max_clogs, "max_avalanches");
  require_count(o.max_attempts, "max_attempts");
  Sequence_result result;
  Rng rng(o.seed, unclog_stream(o.unclog.kind));
  std::size_t flows = 0;  // discharge() calls so far: the k-th uses discharge_seed(seed, k)
  const auto flow = [&](Avalanche& a) {
    Deposition_options d = o.deposition;
    d.seed = discharge_seed(o.seed, flows++);
    const Discharge_result r = discharge(p, o.aperture, d);
    a.size += r.avalanche();
    a.clogged = r.clogged;
    add_stats(a.flow, r.stats);
  };
  Avalanche first;
  first.index = 1;
  flow(first);
  for (;;) {
    Avalanche& last = result.avalanches.emplace_back(std::move(first));
    last.remaining = p.size();
    if (after) after(last, p);
    if (!last.clogged) {
      result.end = Sequence_end::emptied;
      return result;
    }
    if (static_cast<std::int64_t>(result.clogs()) >= o.max_clogs) {
      result.end = Sequence_end::clogs;
      return result;
    }
    Avalanche next;
    next.index = last.index + 1;
    do {  // an attempt after which no disk left and the arch holds is repeated
      if (next.attempts == o.max_attempts) {
        result.end = Sequence_end::stuck;
        return result;
      }
      ++next.attempts;
      const Unclog_stats s = unclog(p, o.unclog, rng, o.deposition.stop);
      next.unclog_removed += s.removed.size();
      next.size += s.removed.size();
      next.mc_trials += s.mc_trials;
      next.mc_accepted += s.mc_accepted;
      flow(next);
    } while (next.size == 0 && next.clogged);
    first = std::move(next);
  }
}

}  // namespace silo
