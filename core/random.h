// Deterministic random numbers, identical on every platform and thread count.
// xoshiro256** seeded through splitmix64; uniform doubles and integers are made
// here (the std:: distributions are implementation-defined and would make
// results depend on the standard library).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>

namespace silo {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1, std::uint64_t stream = 0) { reseed(seed, stream); }

  // Independent stream `stream` of seed `seed` (e.g. one per chain or deposit).
  void reseed(std::uint64_t seed, std::uint64_t stream = 0) {
    std::uint64_t z = seed ^ (0x9E3779B97F4A7C15ull * (stream + 1));
    for (auto& word : s_) word = splitmix(z);
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform in {0, ..., n-1} (n > 0), without modulo bias.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = (~std::uint64_t{0} / n) * n;
    std::uint64_t v;
    do v = next();
    while (v >= limit);
    return v % n;
  }
  bool coin() { return (next() >> 63) != 0; }
  // Standard normal (Box-Muller, one value per call), for synthetic test series.
  double normal() {
    double u;
    do u = uniform();
    while (u == 0);
    return std::sqrt(-2 * std::log(u)) * std::cos(6.283185307179586 * uniform());
  }

  // The full generator state, for checkpoints: a generator given back this
  // state continues with exactly the same numbers.
  using State = std::array<std::uint64_t, 4>;
  State state() const { return {s_[0], s_[1], s_[2], s_[3]}; }
  void set_state(const State& state) {
    for (int k = 0; k < 4; ++k) s_[k] = state[static_cast<std::size_t>(k)];
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix(std::uint64_t& z) {
    std::uint64_t x = (z += 0x9E3779B97F4A7C15ull);
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  }
  std::uint64_t s_[4];
};

}  // namespace silo
