// Validation helpers shared by the command-line front ends and the scene loader.
#include "core/validate.h"

#include <cmath>

#include "core/error.h"
#include "core/io/atomic_file.h"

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

std::string value_text(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return io::format_double(value);
}

double require_finite(double v, std::string_view name) {
  if (!std::isfinite(v)) reject(name, value_text(v), "a finite number");
  return v;
}

double require_positive(double v, std::string_view name) {
  require_finite(v, name);
  if (!(v > 0)) reject(name, value_text(v), "> 0");
  return v;
}

double require_non_negative(double v, std::string_view name) {
  require_finite(v, name);
  if (!(v >= 0)) reject(name, value_text(v), ">= 0");
  return v;
}

double require_amplitude(double a, std::string_view name) {
  require_finite(a, name);
  if (!(a > 1)) reject(name, value_text(a), "> 1 (a tap lifts every disk by the factor A)");
  if (!(a <= max_tap_amplitude))
    reject(name, value_text(a),
           "<= " + value_text(max_tap_amplitude) + " (beyond, the bed is a dilute gas: a new deposit, not a tap)");
  return a;
}

double require_aperture(double d, double width, std::string_view name) {
  require_finite(d, name);
  if (!(d > 0 && d < width)) reject(name, value_text(d), "> 0 and < the container width " + value_text(width));
  return d;
}

double require_fraction(double f, std::string_view name) {
  require_finite(f, name);
  if (!(f >= 0 && f <= 1)) reject(name, value_text(f), "in [0, 1]");
  return f;
}

std::int64_t require_count(std::int64_t n, std::string_view name) {
  if (n < 1) reject(name, std::to_string(n), "an integer >= 1");
  return n;
}

std::int64_t require_non_negative_count(std::int64_t n, std::string_view name) {
  if (n < 0) reject(name, std::to_string(n), "an integer >= 0");
  return n;
}

std::int64_t require_disk_count(std::int64_t n, std::string_view name) {
  require_count(n, name);
  if (n > max_disk_count) reject(name, std::to_string(n), "<= " + std::to_string(max_disk_count));
  return n;
}

double require_fill_fraction(double phi, std::string_view name) {
  require_finite(phi, name);
  if (!(phi > 0 && phi <= max_fill_fraction))
    reject(name, value_text(phi),
           "> 0 and <= " + value_text(max_fill_fraction) + " (random non-overlapping placement jams near 0.547)");
  return phi;
}

double filling_height(std::int64_t count, double width, double mean_disk_area, double fill_fraction) {
  return static_cast<double>(count) * mean_disk_area / (fill_fraction * width);
}

void require_fillable(std::int64_t count, double width, double max_radius, std::string_view count_name,
                      std::string_view width_name) {
  require_disk_count(count, count_name);
  require_positive(width, width_name);
  require_positive(max_radius, "disk radius");
  if (width < 2 * max_radius)
    reject(width_name, value_text(width), ">= the largest disk diameter " + value_text(2 * max_radius));
}

}  // namespace silo
