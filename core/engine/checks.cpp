// The engine's test-only switches and verifications (core/engine/checks.h).
#include "core/engine/checks.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace silo::engine {

Checks& checks() {
  static Checks c;
  return c;
}

void check_sweep_set(const Packing& p, const char* removed, const Free_fall_group* group, const int* ord,
                     std::span<const Sweep_key> visit, std::int64_t sweep) {
  std::vector<Sweep_key> all;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int id = static_cast<int>(i);
    if (!removed[i] && !rests(p.s1[i], p.s2[i]) && !(group && group->contains(id))) all.push_back({p.y[i], id, ord ? ord[i] : id});
  }
  std::sort(all.begin(), all.end(), key_less);
  const auto same = [](const Sweep_key& a, const Sweep_key& b) { return a.y == b.y && a.id == b.id && a.ord == b.ord; };
  if (!std::equal(all.begin(), all.end(), visit.begin(), visit.end(), same))
    throw Error("sweep " + std::to_string(sweep) + ": " + std::to_string(visit.size()) +
                " disks to move, a scan finds " + std::to_string(all.size()) + " unstable");
}

void check_mover(const Packing& p, const char* removed, int i, std::int64_t sweep) {
  if (removed[i] || rests(p.s1[i], p.s2[i]))
    throw Error("sweep " + std::to_string(sweep) + ": disk " + std::to_string(i) + " is " +
                (removed[i] ? "removed" : "stable") + " at its turn");
}

void check_candidates(int i, std::span<const Candidate> got_span, std::vector<Candidate> query, std::int64_t sweep) {
  std::vector<Candidate> got(got_span.begin(), got_span.end());
  const auto by_id = [](const Candidate& a, const Candidate& b) { return precedes(a, b); };
  std::sort(query.begin(), query.end(), by_id);
  std::sort(got.begin(), got.end(), by_id);
  const auto same = [](const Candidate& a, const Candidate& b) { return a.id == b.id && a.shift == b.shift; };
  if (!std::equal(query.begin(), query.end(), got.begin(), got.end(), same))
    throw Error("near list of disk " + std::to_string(i) + " at sweep " + std::to_string(sweep) + ": " +
                std::to_string(got.size()) + " candidates, the index query gives " + std::to_string(query.size()));
}

}  // namespace silo::engine
