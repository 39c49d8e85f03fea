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
// A name without its source: "scene.toml: tapping.save_every" -> "tapping.save_every",
// for a second name in one message.
std::string_view bare_name(std::string_view name);

// Largest repetition count (taps, Monte Carlo sweeps, replicas, checkpoints):
// a billion taps of the smallest bed take decades, so a larger count is a typo;
// the bound also keeps every sum and product of counts far from int64 overflow
// (counts near 2^63 used to wrap into "0 taps").
inline constexpr std::int64_t max_count = 1'000'000'000;

// Most threads any command or scene may ask for (0 means all hardware threads);
// beyond it OpenMP runtimes abort while creating the team.
inline constexpr std::int64_t max_threads = 1024;

// Longest step of falls and rolls, in diameters (docs/protocol.md section 2: delta << d).
inline constexpr double max_delta = 1.0;

// Most independent chains per amplitude (each holds a packing in memory).
inline constexpr std::int64_t max_replicas = 100'000;

// Largest overlap or support gap `silo check` accepts as a tolerance, in diameters.
inline constexpr double max_check_tolerance = 1e-3;

// Largest seed: the range of a TOML integer, so that every seed a command takes
// can be written into a scene and back.
inline constexpr std::int64_t max_seed = INT64_MAX;

// v is finite (not nan, not +-inf).
double require_finite(double v, std::string_view name);
// v is finite and > 0 (lengths, steps, radii).
double require_positive(double v, std::string_view name);
// v is finite and >= 0.
double require_non_negative(double v, std::string_view name);
// Tap amplitude: finite, A > 1 (docs/protocol.md section 3) and A <= max_tap_amplitude
// (docs/tapping.md: expanded coordinates stay below ~1e4 diameters, where
// rounding is far inside the contact tolerance; a larger dilation is a new
// deposit from a dilute gas, not a tap).
inline constexpr double max_tap_amplitude = 100;
double require_amplitude(double a, std::string_view name);
// Aperture: finite and 0 < D < width (docs/protocol.md section 4).
double require_aperture(double d, double width, std::string_view name);
// Fraction in the closed interval [0, 1].
double require_fraction(double f, std::string_view name);
// Integer count: 1 <= n <= max_count.
std::int64_t require_count(std::int64_t n, std::string_view name);
// Integer count: 0 <= n <= max_count (e.g. equilibration taps, Monte Carlo sweeps).
std::int64_t require_non_negative_count(std::int64_t n, std::string_view name);
// A production that stores deposits: 1 <= save_every <= production (both counts),
// else a chain would run and store nothing.
void require_stored_deposits(std::int64_t production, std::int64_t save_every, std::string_view production_name,
                             std::string_view save_every_name);
// Replicas per amplitude: 1 <= n <= max_replicas.
std::int64_t require_replicas(std::int64_t n, std::string_view name);
// Thread count: 0 <= n <= max_threads (0 = all hardware threads).
std::int64_t require_thread_count(std::int64_t n, std::string_view name);
// Seed: 0 <= seed <= max_seed.
std::int64_t require_seed(std::int64_t seed, std::string_view name);
// Step length of falls and rolls: finite, 0 < delta <= max_delta.
double require_delta(double delta, std::string_view name);
// Tolerance of the packing check: finite, 0 <= tolerance <= max_check_tolerance.
double require_check_tolerance(double tolerance, std::string_view name);
// Integer written in decimal, as typed on a command line: optional sign, digits
// (leading zeros are decimal, never octal; no "0x"), within int64. Returns the
// value or throws "NAME = TEXT must be ...".
std::int64_t parse_decimal_integer(std::string_view text, std::string_view name);
// Disk count: 1 <= n <= max_disk_count.
std::int64_t require_disk_count(std::int64_t n, std::string_view name);
// Packing fraction of the initial random filling: 0 < phi <= max_fill_fraction.
double require_fill_fraction(double phi, std::string_view name);

// The initial filling is possible: the largest disk fits between the walls, or in
// one period (width >= 2 * max_radius: equality is a single column of disks
// touching both walls), and count is a sane disk count. `width_name` and
// `count_name` name the two values in the message.
void require_fillable(std::int64_t count, double width, double max_radius, std::string_view count_name,
                      std::string_view width_name);

}  // namespace silo
