// Deterministic random numbers, identical on every platform and thread count.
// xoshiro256** seeded through splitmix64; uniform doubles and integers are made
// here (the std:: distributions are implementation-defined and would make
// results depend on the standard library).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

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

// Division of 64-bit numbers by a fixed divisor d >= 2 without a hardware
// division (a 64-bit division costs tens of cycles, a multiplication a few):
// libdivide's branch-free unsigned 64-bit division, Granlund and Montgomery's
// round-up method with a 65-bit multiplier 2^64 + magic. quotient(v) = (((v - h)
// >> 1) + h) >> shift, h the high word of magic v, is v / d for every v.
class Fixed_divisor {
 public:
  Fixed_divisor() = default;
  explicit Fixed_divisor(std::uint64_t d) : d_(d) {
    unsigned log2 = 63;
    while (!((d >> log2) & 1)) --log2;  // floor(log2 d) >= 1
    if ((d & (d - 1)) == 0) {
      magic_ = 0;  // v >> log2 = (v >> 1) >> (log2 - 1)
      shift_ = log2 - 1;
      return;
    }
    // proto = floor(2^(64 + log2) / d), rem the remainder: magic = 2 proto + (2 rem >= d) + 1.
    const U128 num = static_cast<U128>(1) << (64 + log2);
    auto proto = static_cast<std::uint64_t>(num / d);
    const auto rem = static_cast<std::uint64_t>(num % d);
    proto += proto;
    const std::uint64_t twice_rem = rem + rem;
    if (twice_rem >= d || twice_rem < rem) proto += 1;
    magic_ = proto + 1;
    shift_ = log2;
  }
  std::uint64_t divisor() const { return d_; }
  std::uint64_t quotient(std::uint64_t v) const {
    const auto h = static_cast<std::uint64_t>((static_cast<U128>(magic_) * v) >> 64);
    return (((v - h) >> 1) + h) >> shift_;
  }
  std::uint64_t remainder(std::uint64_t v) const { return v - quotient(v) * d_; }

 private:
  __extension__ using U128 = unsigned __int128;
  std::uint64_t d_ = 2, magic_ = 0;
  unsigned shift_ = 0;
};

// Rng::below(n) for every n in [2, n_max] without a hardware division:
// draw(rng, n) takes the same numbers from the generator as rng.below(n) and
// returns the same value. For loops that draw below n over and over (the
// Fisher-Yates shuffles of the Monte Carlo sweeps).
class Below_table {
 public:
  Below_table() = default;
  explicit Below_table(std::uint64_t n_max) { extend(n_max); }

  // Makes draw() usable for every n in [2, n_max].
  void extend(std::uint64_t n_max) {
    for (std::uint64_t n = entries_.size() + 2; n <= n_max; ++n)
      entries_.push_back({(~std::uint64_t{0} / n) * n, Fixed_divisor(n)});
  }
  // rng.below(n), for 2 <= n <= n_max.
  std::uint64_t draw(Rng& rng, std::uint64_t n) const {
    const Entry& e = entries_[n - 2];
    std::uint64_t v;
    do v = rng.next();
    while (v >= e.limit);
    return e.divisor.remainder(v);
  }

 private:
  struct Entry {
    std::uint64_t limit;  // below()'s (~0 / n) n
    Fixed_divisor divisor;
  };
  std::vector<Entry> entries_;
};

}  // namespace silo
