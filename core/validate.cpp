// Validation helpers shared by the command-line front ends and the scene loader.
#include "core/validate.h"

#include <climits>
#include <cmath>
#include <cstdint>

#include "core/bounds.h"
#include "core/error.h"
#include "core/format.h"

namespace silo {

namespace {

[[noreturn]] void reject(std::string_view name, const std::string& value, std::string_view rule) {
  throw Error(std::string(name) + " = " + value + " must be " + std::string(rule));
}

}  // namespace

std::string parameter_name(std::string_view field, Parameter_style style) {
  std::string name(field);
  if (style == Parameter_style::keyword) return name;
  for (char& c : name)
    if (c == '_') c = '-';
  return "--" + name;
}

std::string_view bare_name(std::string_view name) {
  const std::size_t colon = name.rfind(": ");
  return colon == std::string_view::npos ? name : name.substr(colon + 2);
}

double require_finite(double v, std::string_view name) {
  if (!std::isfinite(v)) reject(name, format_number(v), "a finite number");
  return v;
}

double require_positive(double v, std::string_view name) {
  require_finite(v, name);
  if (!(v > 0)) reject(name, format_number(v), "> 0");
  return v;
}

double require_non_negative(double v, std::string_view name) {
  require_finite(v, name);
  if (!(v >= 0)) reject(name, format_number(v), ">= 0");
  return v;
}

double require_amplitude(double a, std::string_view name) {
  require_finite(a, name);
  if (!(a > 1)) reject(name, format_number(a), "> 1 (a tap lifts every disk by the factor A)");
  if (!(a <= max_tap_amplitude))
    reject(name, format_number(a),
           "<= " + format_number(max_tap_amplitude) + " (beyond, the bed is a dilute gas: a new deposit, not a tap)");
  return a;
}

double require_aperture(double d, double width, std::string_view name) {
  require_finite(d, name);
  if (!(d > 0 && d < width)) reject(name, format_number(d), "> 0 and < the container width " + format_number(width));
  return d;
}

double require_fraction(double f, std::string_view name) {
  require_finite(f, name);
  if (!(f >= 0 && f <= 1)) reject(name, format_number(f), "in [0, 1]");
  return f;
}

std::int64_t require_count(std::int64_t n, std::string_view name) {
  if (n < 1) reject(name, std::to_string(n), "an integer >= 1");
  if (n > max_count) reject(name, std::to_string(n), "<= " + std::to_string(max_count));
  return n;
}

std::int64_t require_non_negative_count(std::int64_t n, std::string_view name) {
  if (n < 0) reject(name, std::to_string(n), "an integer >= 0");
  if (n > max_count) reject(name, std::to_string(n), "<= " + std::to_string(max_count));
  return n;
}

void require_stored_deposits(std::int64_t production, std::int64_t save_every, std::string_view production_name,
                             std::string_view save_every_name) {
  require_count(production, production_name);
  require_count(save_every, save_every_name);
  if (save_every > production)
    reject(save_every_name, std::to_string(save_every),
           "<= " + std::string(bare_name(production_name)) + " = " + std::to_string(production) +
               " (no deposit would be stored)");
}

std::int64_t require_replicas(std::int64_t n, std::string_view name) {
  require_count(n, name);
  if (n > max_replicas) reject(name, std::to_string(n), "<= " + std::to_string(max_replicas));
  return n;
}

std::int64_t require_thread_count(std::int64_t n, std::string_view name) {
  if (n < 0 || n > max_threads)
    reject(name, std::to_string(n), "an integer in [0, " + std::to_string(max_threads) + "] (0 = all cores)");
  return n;
}

std::int64_t require_seed(std::int64_t seed, std::string_view name) {
  if (seed < 0) reject(name, std::to_string(seed), "an integer >= 0");
  return seed;
}

double require_delta(double delta, std::string_view name) {
  require_positive(delta, name);
  if (!(delta <= max_delta)) reject(name, format_number(delta), "<= " + format_number(max_delta) + " (diameter)");
  if (!(delta >= min_delta))
    reject(name, format_number(delta),
           ">= " + format_number(min_delta) + " (the work of a deposit grows as 1/delta: at 1e-6 a deposit of 1500 disks takes minutes)");
  return delta;
}

double max_resolved_coordinate(double delta) { return std::ldexp(delta, 48); }

double require_radius(double r, std::string_view name) {
  require_positive(r, name);
  if (!(r >= min_radius))
    reject(name, format_number(r),
           ">= " + format_number(min_radius) + " (four orders above the contact band of 1e-10 diameters)");
  return r;
}

double require_check_tolerance(double tolerance, std::string_view name) {
  require_finite(tolerance, name);
  if (!(tolerance >= 0 && tolerance <= max_check_tolerance))
    reject(name, format_number(tolerance), "in [0, " + format_number(max_check_tolerance) + "] (diameters)");
  return tolerance;
}

std::int64_t parse_decimal_integer(std::string_view text, std::string_view name) {
  std::string shown(text.substr(0, 40));
  if (text.size() > 40) shown += "...";
  std::string_view digits = text;
  const bool negative = !digits.empty() && digits[0] == '-';
  if (!digits.empty() && (digits[0] == '-' || digits[0] == '+')) digits.remove_prefix(1);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string_view::npos)
    reject(name, "'" + shown + "'", "an integer written in decimal digits");
  while (digits.size() > 1 && digits[0] == '0') digits.remove_prefix(1);  // 010 is ten, not octal eight
  // Accumulate towards the sign so that INT64_MIN is representable.
  std::int64_t v = 0;
  for (const char c : digits) {
    const int d = c - '0';
    if (negative ? v < (INT64_MIN + d) / 10 : v > (INT64_MAX - d) / 10)
      reject(name, shown, "within [" + std::to_string(INT64_MIN) + ", " + std::to_string(INT64_MAX) + "]");
    v = v * 10 + (negative ? -d : d);
  }
  return v;
}

std::int64_t require_disk_count(std::int64_t n, std::string_view name) {
  require_count(n, name);
  if (n > max_disk_count) reject(name, std::to_string(n), "<= " + std::to_string(max_disk_count));
  return n;
}

double require_fill_fraction(double phi, std::string_view name) {
  require_finite(phi, name);
  if (!(phi > 0 && phi <= max_fill_fraction))
    reject(name, format_number(phi),
           "> 0 and <= " + format_number(max_fill_fraction) + " (random non-overlapping placement jams near 0.547)");
  return phi;
}

void require_fillable(std::int64_t count, double width, double max_radius, std::string_view count_name,
                      std::string_view width_name) {
  require_disk_count(count, count_name);
  require_positive(width, width_name);
  require_positive(max_radius, "disk radius");
  if (width < 2 * max_radius)
    reject(width_name, format_number(width), ">= the largest disk diameter " + format_number(2 * max_radius));
}

}  // namespace silo
