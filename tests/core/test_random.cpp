// The generator's integer draws without a hardware division (core/random.h):
// Fixed_divisor is v / d for every v, Below_table draws exactly what below() draws.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core/random.h"

namespace silo {
namespace {

TEST(Random, FixedDivisorIsTheQuotientForEveryKindOfDivisor) {
  Rng rng(17, 3);
  std::vector<std::uint64_t> divisors;
  for (std::uint64_t d = 2; d < 5000; ++d) divisors.push_back(d);
  for (int s = 1; s < 64; ++s)  // powers of two and their neighbours
    for (int o = -2; o <= 2; ++o) divisors.push_back((std::uint64_t{1} << s) + static_cast<std::uint64_t>(o));
  divisors.push_back(~std::uint64_t{0});
  for (int k = 0; k < 2000; ++k) divisors.push_back(rng.next() >> rng.below(63));
  constexpr std::uint64_t top = ~std::uint64_t{0};
  for (const std::uint64_t d : divisors) {
    if (d < 2) continue;
    const Fixed_divisor f(d);
    const std::uint64_t limit = (top / d) * d;
    for (const std::uint64_t v : {std::uint64_t{0}, std::uint64_t{1}, d - 1, d, d + 1, 2 * d - 1, top, top - 1, limit,
                                  limit - 1, rng.next(), rng.next() >> 17, rng.next() >> 40}) {
      ASSERT_EQ(f.quotient(v), v / d) << "v " << v << " d " << d;
      ASSERT_EQ(f.remainder(v), v % d) << "v " << v << " d " << d;
    }
  }
}

TEST(Random, BelowTableDrawsWhatBelowDraws) {
  Rng a(5, 1), b(5, 1);
  Below_table table(3000);
  for (int round = 0; round < 3; ++round)
    for (std::uint64_t n = 3000; n >= 2; --n) ASSERT_EQ(table.draw(a, n), b.below(n)) << "n " << n;
  EXPECT_EQ(a.next(), b.next());  // the same numbers taken from the generator
  table.extend(70000);
  for (std::uint64_t n = 65530; n <= 65540; ++n) ASSERT_EQ(table.draw(a, n), b.below(n));
}

}  // namespace
}  // namespace silo
