// Numbers and text as the project writes them in files and one-line messages,
// in one place: every packing file, CSV, scene.toml and validation message
// formats its doubles here, never through its own stream settings.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace silo {

// Shortest decimal text that reads back as exactly the same double (std::to_chars):
// "0.1", "1e-05", "inf", "-inf"; a NaN is "nan" or "-nan" after its sign bit.
std::string format_double(double value);

// format_double, but every NaN is "nan" whatever its sign bit (x86 gives 0/0 a
// negative sign): the text of a missing value in CSV files and messages.
std::string format_number(double value);

// `text` for a one-line message: at most `max` characters (longer text keeps its
// start and end around "...[N characters]..."), control characters as \xNN.
std::string excerpt(std::string_view text, std::size_t max = 80);

}  // namespace silo
