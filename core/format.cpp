#include "core/format.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace silo {

std::string format_double(double value) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, result.ptr);
}

std::string format_number(double value) { return std::isnan(value) ? "nan" : format_double(value); }

std::string excerpt(std::string_view text, std::size_t max) {
  auto escape = [](std::string_view s) {
    std::string out;
    for (const char c : s) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7f) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02x", u);
        out += buf;
      } else {
        out += c;
      }
    }
    return out;
  };
  if (max < 24) max = 24;
  if (text.size() <= max) return escape(text);
  const std::size_t head = max * 2 / 3, tail = max / 6;
  return escape(text.substr(0, head)) + "...[" + std::to_string(text.size()) + " characters]..." +
         escape(text.substr(text.size() - tail));
}

}  // namespace silo
