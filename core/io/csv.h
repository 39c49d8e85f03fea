// Minimal CSV reading for the project's own files (no quoting: fields never hold
// commas): one line into its fields, a trailing comma giving an empty field; one
// field into a number.
#pragma once
#include <charconv>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace silo::io {

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// A decimal or hexadecimal ("0x1.8p+1", docs/formats.md) floating-point number with
// an optional sign; nothing else in the field (no spaces). nan and inf parse: callers
// that need finite values check.
inline bool parse_double(std::string_view field, double& out) {
  bool negative = false;
  if (!field.empty() && (field.front() == '+' || field.front() == '-')) {
    negative = field.front() == '-';
    field.remove_prefix(1);
  }
  // from_chars takes no '+' and a '-' only before the digits: after the sign we
  // need a digit, a '.', or the letters of nan/inf (rejected later as not finite).
  if (field.empty() || field.front() == '+' || field.front() == '-') return false;
  auto format = std::chars_format::general;
  if (field.size() > 2 && field[0] == '0' && (field[1] == 'x' || field[1] == 'X')) {
    field.remove_prefix(2);
    format = std::chars_format::hex;
    if (field.front() == '+' || field.front() == '-') return false;
  }
  const auto res = std::from_chars(field.data(), field.data() + field.size(), out, format);
  if (res.ec != std::errc() || res.ptr != field.data() + field.size()) return false;
  if (negative) out = -out;
  return true;
}

}  // namespace silo::io
