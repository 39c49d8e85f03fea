#include "core/io/packing_io.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/container_checks.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/csv.h"

namespace silo::io {

namespace {

constexpr std::string_view magic = "# silo-packing 1";
constexpr std::string_view columns = "id,x,y,r,s1,s2";

[[noreturn]] void fail(const std::string& source, std::size_t line, const std::string& what) {
  throw Error(source + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const auto pos = s.find(sep, start);
    if (pos == std::string_view::npos) {
      parts.push_back(s.substr(start));
      return parts;
    }
    parts.push_back(s.substr(start, pos - start));
    start = pos + 1;
  }
}

// A disk row split at its commas as split(row, ',') does, without allocating (a
// packing is read many times by `silo run`: the vector of every row's fields was a
// third of the parse): the first 6 fields go to `fields`; returns how many there are.
std::size_t split_row(std::string_view s, std::array<std::string_view, 6>& fields) {
  std::size_t n = 0, start = 0;
  while (true) {
    const auto pos = s.find(',', start);
    const std::size_t end = pos == std::string_view::npos ? s.size() : pos;
    if (n < fields.size()) fields[n] = s.substr(start, end - start);
    ++n;
    if (pos == std::string_view::npos) return n;
    start = pos + 1;
  }
}

// A signed decimal integer.
bool parse_int(std::string_view field, long long& out) {
  if (field.empty()) return false;
  const auto res = std::from_chars(field.data(), field.data() + field.size(), out);
  return res.ec == std::errc() && res.ptr == field.data() + field.size();
}

// A disk id as written by format_packing: decimal digits only (no sign).
bool parse_id(std::string_view field, long long& out) {
  if (field.empty() || field.front() < '0' || field.front() > '9') return false;
  return parse_int(field, out);
}

// A field in an error message: quoted, control characters escaped, and at most
// 80 characters (a field of millions of characters is not echoed whole).
std::string quote_field(std::string_view s) { return "'" + excerpt(s, 80) + "'"; }

bool is_reserved_header_key(std::string_view key) {
  return key == "width" || key == "aperture" || key == "periodic" || key == "n" || key == "base_x" || key == "base_y" ||
         key == "aperture_x" || key == "wall_angle" || key == "hopper_outlet" || key == "obstacles";
}

// A metadata key or value that the reader splits back unchanged: no spaces or
// control characters (and no '=' in keys).
bool is_header_token(std::string_view s, bool is_key) {
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u == 0x7f || (is_key && c == '=')) return false;
  }
  return !is_key || !s.empty();
}

// The text of a support written at `at` (a disk's index, or a name; nothing for
// none); returns its end. Room for 20 characters is enough.
char* write_support(char* at, char* end, Support s) {
  switch (s) {
    case support_none: return at;
    case support_base: return std::copy_n("base", 4, at);
    case support_left: return std::copy_n("left", 4, at);
    case support_right: return std::copy_n("right", 5, at);
    case support_hopper_left: return std::copy_n("hopper-left", 11, at);
    case support_hopper_right: return std::copy_n("hopper-right", 12, at);
    default:
      if (is_obstacle(s)) return std::to_chars(std::copy_n("obstacle-", 9, at), end, obstacle_index(s)).ptr;
      return std::to_chars(at, end, s).ptr;
  }
}
}  // namespace

std::string support_to_string(Support s) {
  char text[24];
  return std::string(text, write_support(text, text + sizeof text, s));
}

namespace {
// The text of a packing file into `out` (a std::string, or a Chunked_file:
// appended to by += and append(first, last)).
template <class Out>
void format_packing_into(const Packing& p, Out& out) {
  out += magic;
  out += "\n# width=" + format_double(p.container.width) + " aperture=" + format_double(p.container.aperture) +
         " periodic=" + (p.container.periodic ? "1" : "0") + " n=" + std::to_string(p.size());
  // The origin is written only when set, so the file of a container at the
  // origin is byte for byte what it was before origins existed.
  const double ox = p.container.origin_x, oy = p.container.origin_y;
  if (ox != 0 || oy != 0) out += " base_x=" + format_double(ox) + " base_y=" + format_double(oy);
  // So is the container beyond the box (docs/containers.md), in container coordinates.
  const Container& c = p.container;
  if (c.off_centre()) out += " aperture_x=" + format_double(c.aperture_x);
  if (c.has_hopper())
    out += " wall_angle=" + format_double(c.wall_angle) + " hopper_outlet=" + format_double(c.hopper_outlet);
  for (std::size_t k = 0; k < c.obstacles.size(); ++k)
    out += (k == 0 ? " obstacles=" : ";") + format_double(c.obstacles[k].x) + "," + format_double(c.obstacles[k].y) +
           "," + format_double(c.obstacles[k].radius);
  out += "\n";
  for (const auto& [k, v] : p.metadata) {
    if (is_reserved_header_key(k))
      throw Error("packing metadata key " + quote_field(k) + " is reserved for the container");
    if (!is_header_token(k, true) || !is_header_token(v, false))
      throw Error("packing metadata " + quote_field(k) + " = " + quote_field(v) +
                  " cannot be written: keys and values take no spaces or control characters");
    out += "# " + k + "=" + v + "\n";
  }
  out += columns;
  out += '\n';
  // Each row is formatted into a buffer with the conversions format_double and
  // support_to_string use (std::to_chars: the same characters), without a string per
  // field; a radius equal (bit for bit) to the row before's reuses its characters.
  char row[160];
  char* const end = row + sizeof row;
  char radius[32];
  std::size_t radius_size = 0;
  std::uint64_t radius_bits = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    char* at = std::to_chars(row, end, i).ptr;
    *at++ = ',';
    // Only a set origin is added: x + 0 would turn -0 into +0.
    at = std::to_chars(at, end, ox != 0 ? p.x[i] + ox : p.x[i]).ptr;
    *at++ = ',';
    at = std::to_chars(at, end, oy != 0 ? p.y[i] + oy : p.y[i]).ptr;
    *at++ = ',';
    const auto bits = std::bit_cast<std::uint64_t>(p.r[i]);
    if (i == 0 || bits != radius_bits) {
      radius_bits = bits;
      radius_size = static_cast<std::size_t>(std::to_chars(radius, radius + sizeof radius, p.r[i]).ptr - radius);
    }
    at = std::copy_n(radius, radius_size, at);
    *at++ = ',';
    at = write_support(at, end, p.s1[i]);
    *at++ = ',';
    at = write_support(at, end, p.s2[i]);
    *at++ = '\n';
    out.append(row, at);
  }
}

// The text written to a crash-safe file in pieces of about 64 kB, not held
// whole (a packing of 10^6 disks is 60 MB of text: docs/performance.md, "Large beds").
struct Chunked_file {
  Atomic_file_writer& file;
  std::string chunk;
  static constexpr std::size_t piece = std::size_t{1} << 16;
  void operator+=(std::string_view text) { append(text.data(), text.data() + text.size()); }
  void operator+=(char c) { append(&c, &c + 1); }
  void append(const char* first, const char* last) {
    chunk.append(first, last);
    if (chunk.size() >= piece) flush();
  }
  void flush() {
    file.write(chunk);
    chunk.clear();
  }
};
}  // namespace

std::string format_packing(const Packing& p) {
  std::string out;
  out.reserve(64 + p.size() * 64);
  format_packing_into(p, out);
  return out;
}

Packing parse_packing(std::string_view text, const std::string& source) {
  Packing p;
  p.container.width = -1;
  if (text.empty()) throw Error(source + ": empty packing file");
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool seen_columns = false;
  std::size_t header_line = 1;  // last line of the header, for errors about the header as a whole
  std::vector<std::string> header_keys;
  long long declared_n = -1;
  struct Pending {
    std::string_view s1, s2;
    std::size_t line;
  };
  std::vector<Pending> pending;
  bool ended_with_newline = !text.empty() && text.back() == '\n';
  while (pos < text.size()) {
    auto end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_no == 1) {
      if (line != magic) fail(source, 1, "not a silo packing file (first line must be '# silo-packing 1')");
      continue;
    }
    if (!seen_columns) {
      if (!line.empty() && line.front() == '#') {
        line.remove_prefix(1);
        for (auto token : split(line, ' ')) {
          if (token.empty()) continue;
          const auto eq = token.find('=');
          if (eq == std::string_view::npos || eq == 0)
            fail(source, line_no, "header token " + quote_field(token) + " is not key=value");
          if (!is_header_token(token, false))
            fail(source, line_no, "header token " + quote_field(token) + " contains a control character");
          const std::string key(token.substr(0, eq));
          const std::string_view value = token.substr(eq + 1);
          if (std::find(header_keys.begin(), header_keys.end(), key) != header_keys.end())
            fail(source, line_no, "header key " + quote_field(key) + " given twice");
          header_keys.push_back(key);
          if (key == "width") {
            if (!parse_double(value, p.container.width) || !std::isfinite(p.container.width) || p.container.width <= 0)
              fail(source, line_no, "width " + quote_field(value) + " is not a positive number");
          } else if (key == "aperture") {
            if (!parse_double(value, p.container.aperture) || !std::isfinite(p.container.aperture) ||
                p.container.aperture < 0)
              fail(source, line_no, "aperture " + quote_field(value) + " is not a number >= 0");
          } else if (key == "periodic") {
            if (value != "0" && value != "1") fail(source, line_no, "periodic must be 0 or 1");
            p.container.periodic = value == "1";
          } else if (key == "base_x" || key == "base_y") {
            double& origin = key == "base_x" ? p.container.origin_x : p.container.origin_y;
            if (!parse_double(value, origin) || !std::isfinite(origin))
              fail(source, line_no, std::string(key) + " " + quote_field(value) + " is not a finite number");
          } else if (key == "aperture_x" || key == "wall_angle" || key == "hopper_outlet") {
            double& v = key == "aperture_x" ? p.container.aperture_x
                        : key == "wall_angle" ? p.container.wall_angle
                                              : p.container.hopper_outlet;
            if (!parse_double(value, v) || !std::isfinite(v))
              fail(source, line_no, key + " " + quote_field(value) + " is not a finite number");
          } else if (key == "obstacles") {
            for (auto item : split(value, ';')) {
              const auto f = split(item, ',');
              Obstacle o;
              if (f.size() != 3 || !parse_double(f[0], o.x) || !parse_double(f[1], o.y) ||
                  !parse_double(f[2], o.radius))
                fail(source, line_no, "obstacles " + quote_field(item) + " is not x,y,radius");
              p.container.obstacles.push_back(o);
            }
          } else if (key == "n") {
            if (!parse_int(value, declared_n) || declared_n < 0)
              fail(source, line_no, "n " + quote_field(value) + " is not a count");
          } else {
            p.set_meta(key, std::string(value));
          }
        }
        header_line = line_no;
        continue;
      }
      if (line != columns)
        fail(source, line_no, "expected the column header '" + std::string(columns) + "', got " + quote_field(line));
      seen_columns = true;
      // Room for the declared rows (a bounded guess: the rows decide, and a wrong n is refused below).
      if (declared_n > 0) {
        const auto rows = static_cast<std::size_t>(std::min<long long>(declared_n, 1 << 16));
        p.x.reserve(rows);
        p.y.reserve(rows);
        p.r.reserve(rows);
        p.s1.reserve(rows);
        p.s2.reserve(rows);
        pending.reserve(rows);
      }
      continue;
    }
    if (line.empty()) {
      if (pos >= text.size()) break;
      fail(source, line_no, "empty line inside the disk rows");
    }
    std::array<std::string_view, 6> fields;
    const std::size_t count = split_row(line, fields);
    if (count != 6) fail(source, line_no, "expected 6 columns (id,x,y,r,s1,s2), found " + std::to_string(count));
    long long id = 0;
    if (!parse_id(fields[0], id)) fail(source, line_no, "id " + quote_field(fields[0]) + " is not an integer");
    if (id != static_cast<long long>(p.size()))
      fail(source, line_no,
           "id " + std::to_string(id) + " out of sequence (expected " + std::to_string(p.size()) + ")");
    double v[3];
    const char* names[3] = {"x", "y", "r"};
    for (int k = 0; k < 3; ++k) {
      if (!parse_double(fields[1 + k], v[k]) || !std::isfinite(v[k]))
        fail(source, line_no, std::string(names[k]) + " " + quote_field(fields[1 + k]) + " is not a finite number");
    }
    if (v[2] <= 0) fail(source, line_no, "r " + quote_field(fields[3]) + " must be positive");
    // Container coordinates: the engine's base is at y = 0, its left wall at x = 0.
    const double ox = p.container.origin_x, oy = p.container.origin_y;
    p.add_disk(ox != 0 ? v[0] - ox : v[0], oy != 0 ? v[1] - oy : v[1], v[2]);
    pending.push_back({fields[4], fields[5], line_no});
  }
  if (line_no < 2 || !seen_columns) fail(source, line_no, "truncated packing file: no column header");
  if (p.container.width < 0) fail(source, header_line, "header has no width=");
  if (p.container.aperture >= p.container.width)
    fail(source, header_line,
         "aperture '" + format_double(p.container.aperture) + "' must be smaller than the width " +
             format_double(p.container.width));
  if (const std::string problem = container_problem(p.container); !problem.empty()) fail(source, header_line, problem);
  // A cut inside the last row can leave a valid-looking shorter number, so a
  // missing final line end is a truncation even when the row count matches.
  if (!ended_with_newline && p.size() > 0) fail(source, line_no, "truncated packing file: last row has no line end");
  if (declared_n >= 0 && declared_n != static_cast<long long>(p.size()))
    fail(source, line_no,
         std::string(declared_n > static_cast<long long>(p.size()) ? "truncated packing file: " : "") +
             "header says n=" + std::to_string(declared_n) + " but " + std::to_string(p.size()) + " disk rows");
  const auto n = static_cast<long long>(p.size());
  for (std::size_t i = 0; i < pending.size(); ++i) {
    Support* slots[2] = {&p.s1[i], &p.s2[i]};
    std::string_view fields[2] = {pending[i].s1, pending[i].s2};
    for (int k = 0; k < 2; ++k) {
      const auto f = fields[k];
      Support s = support_none;
      if (f.empty())
        s = support_none;
      else if (f == "base")
        s = support_base;
      else if (f == "left")
        s = support_left;
      else if (f == "right")
        s = support_right;
      else if (f == "hopper-left" || f == "hopper-right") {
        if (!p.container.has_hopper())
          fail(source, pending[i].line, "support " + quote_field(f) + ": the container has no hopper");
        s = f == "hopper-left" ? support_hopper_left : support_hopper_right;
      } else if (f.starts_with("obstacle-")) {
        long long k = 0;
        if (!parse_id(f.substr(9), k) || k >= static_cast<long long>(p.container.obstacles.size()))
          fail(source, pending[i].line, "support " + quote_field(f) + " names no obstacle of the container");
        s = obstacle_support(static_cast<int>(k));
      } else {
        long long id = 0;
        if (!parse_int(f, id))
          fail(source, pending[i].line,
               "support " + quote_field(f) + " is not a disk id, base, left, right, hopper-left, hopper-right or obstacle-K");
        if (id < 0 || id >= n) fail(source, pending[i].line, "support " + quote_field(f) + " names no disk");
        if (id == static_cast<long long>(i))
          fail(source, pending[i].line, "disk " + std::to_string(i) + " names itself as support");
        s = static_cast<Support>(id);
      }
      *slots[k] = s;
    }
    if (p.s1[i] == support_none && p.s2[i] != support_none) fail(source, pending[i].line, "s2 given without s1");
    if (p.s1[i] != support_none && p.s1[i] == p.s2[i]) fail(source, pending[i].line, "s1 and s2 are the same support");
  }
  return p;
}

Packing read_packing(const std::filesystem::path& path) { return parse_packing(read_file(path), path.string()); }

void write_packing(const std::filesystem::path& path, const Packing& packing) {
  Atomic_file_writer file(path);
  Chunked_file out{file, {}};
  out.chunk.reserve(Chunked_file::piece + 256);
  format_packing_into(packing, out);
  out.flush();
  file.commit();
}

}  // namespace silo::io
