// One validation layer for user-supplied values. Every command-line flag and every
// scene key goes through these helpers, so the same bad value is rejected the same
// way everywhere. Each helper returns its (accepted) value, or throws silo::Error
// with one line "NAME = VALUE must be ..." where NAME is what the user wrote, e.g.
// "--delta" or "scene.toml: deposition.delta".
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace silo {

// Largest disk count any command accepts: beyond this the state alone needs
// gigabytes and a deposit would take days, so the request is surely a typo.
inline constexpr std::int64_t max_disk_count = 10'000'000;

// Random sequential filling of a plane jams near packing fraction 0.547; above
// this bound the non-overlapping random placement would not terminate quickly.
inline constexpr double max_fill_fraction = 0.5;

// How a parameter is named in messages: as a command-line flag ("--radius-min")
// or as a keyword argument of the Python module ("radius_min"). Functions
// shared by both front ends take the style and name their parameters with it.
enum class Parameter_style { flag, keyword };

// `field` (written as the keyword, e.g. "radius_min") in `style`.
std::string parameter_name(std::string_view field, Parameter_style style);

// The value as it appears in messages: shortest round-trip decimal, "nan", "inf".
std::string value_text(double value);

// v is finite (not nan, not +-inf).
double require_finite(double v, std::string_view name);
// v is finite and > 0 (lengths, steps, radii).
double require_positive(double v, std::string_view name);
// v is finite and >= 0.
double require_non_negative(double v, std::string_view name);
// Tap amplitude: finite, A > 1 (SPEC section 3) and A <= max_tap_amplitude
// (docs/tapping.md: expanded coordinates stay below ~1e4 diameters, where
// rounding is far inside the contact tolerance; a larger dilation is a new
// deposit from a dilute gas, not a tap).
inline constexpr double max_tap_amplitude = 100;
double require_amplitude(double a, std::string_view name);
// Aperture: finite and 0 < D < width (SPEC section 4).
double require_aperture(double d, double width, std::string_view name);
// Fraction in the closed interval [0, 1].
double require_fraction(double f, std::string_view name);
// Integer count >= 1.
std::int64_t require_count(std::int64_t n, std::string_view name);
// Integer count >= 0 (e.g. equilibration taps, Monte Carlo sweeps).
std::int64_t require_non_negative_count(std::int64_t n, std::string_view name);
// Disk count: 1 <= n <= max_disk_count.
std::int64_t require_disk_count(std::int64_t n, std::string_view name);
// Packing fraction of the initial random filling: 0 < phi <= max_fill_fraction.
double require_fill_fraction(double phi, std::string_view name);

// Height of the box the initial filling needs to hold `count` disks of mean area
// `mean_disk_area` at packing fraction `fill_fraction` in a container of `width`.
double filling_height(std::int64_t count, double width, double mean_disk_area, double fill_fraction);

// The initial filling is possible: the largest disk fits between the walls
// (width >= 2 * max_radius) and count is a sane disk count. `width_name` and
// `count_name` name the two values in the message.
void require_fillable(std::int64_t count, double width, double max_radius, std::string_view count_name,
                      std::string_view width_name);

}  // namespace silo
