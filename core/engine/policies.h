// The engine's numeric policies (Deposition_options::numeric): the number type
// of the constructions and whether the predicates fall back to exact arithmetic.
#pragma once

namespace silo::engine {

struct Filtered_policy {
  using Real = double;
  static constexpr bool exact = true;
};
struct Plain_policy {
  using Real = double;
  static constexpr bool exact = false;
};
struct Extended_policy {
  using Real = long double;
  static constexpr bool exact = true;
};

}  // namespace silo::engine
