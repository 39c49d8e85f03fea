#include "core/io/packing_io.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/io/atomic_file.h"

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

bool parse_double(std::string_view field, double& out) {
  if (field.empty()) return false;
  if (field.front() == '+') field.remove_prefix(1);
  const auto res = std::from_chars(field.data(), field.data() + field.size(), out);
  return res.ec == std::errc() && res.ptr == field.data() + field.size();
}

bool parse_int(std::string_view field, long long& out) {
  if (field.empty()) return false;
  const auto res = std::from_chars(field.data(), field.data() + field.size(), out);
  return res.ec == std::errc() && res.ptr == field.data() + field.size();
}

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

}  // namespace

std::string support_to_string(Support s) {
  switch (s) {
    case support_none: return "";
    case support_base: return "base";
    case support_left: return "left";
    case support_right: return "right";
    default: return std::to_string(s);
  }
}

std::string format_packing(const Packing& p) {
  std::string out;
  out.reserve(64 + p.size() * 64);
  out += magic;
  out += "\n# width=" + format_double(p.container.width) + " aperture=" + format_double(p.container.aperture) +
         " periodic=" + (p.container.periodic ? "1" : "0") + " n=" + std::to_string(p.size()) + "\n";
  for (const auto& [k, v] : p.metadata) out += "# " + k + "=" + v + "\n";
  out += columns;
  out += '\n';
  for (std::size_t i = 0; i < p.size(); ++i) {
    out += std::to_string(i);
    out += ',';
    out += format_double(p.x[i]);
    out += ',';
    out += format_double(p.y[i]);
    out += ',';
    out += format_double(p.r[i]);
    out += ',';
    out += support_to_string(p.s1[i]);
    out += ',';
    out += support_to_string(p.s2[i]);
    out += '\n';
  }
  return out;
}

Packing parse_packing(std::string_view text, const std::string& source) {
  Packing p;
  p.container.width = -1;
  if (text.empty()) throw Error(source + ": empty packing file");
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool seen_columns = false;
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
            fail(source, line_no, "header token " + quoted(token) + " is not key=value");
          const std::string key(token.substr(0, eq));
          const std::string_view value = token.substr(eq + 1);
          if (key == "width") {
            if (!parse_double(value, p.container.width) || !std::isfinite(p.container.width) ||
                p.container.width <= 0)
              fail(source, line_no, "width " + quoted(value) + " is not a positive number");
          } else if (key == "aperture") {
            if (!parse_double(value, p.container.aperture) || !std::isfinite(p.container.aperture) ||
                p.container.aperture < 0)
              fail(source, line_no, "aperture " + quoted(value) + " is not a number >= 0");
          } else if (key == "periodic") {
            if (value != "0" && value != "1") fail(source, line_no, "periodic must be 0 or 1");
            p.container.periodic = value == "1";
          } else if (key == "n") {
            if (!parse_int(value, declared_n) || declared_n < 0)
              fail(source, line_no, "n " + quoted(value) + " is not a count");
          } else {
            p.set_meta(key, std::string(value));
          }
        }
        continue;
      }
      if (line != columns)
        fail(source, line_no, "expected the column header '" + std::string(columns) + "', got " + quoted(line));
      seen_columns = true;
      continue;
    }
    if (line.empty()) {
      if (pos >= text.size()) break;
      fail(source, line_no, "empty line inside the disk rows");
    }
    const auto fields = split(line, ',');
    if (fields.size() != 6)
      fail(source, line_no, "expected 6 columns (id,x,y,r,s1,s2), found " + std::to_string(fields.size()));
    long long id = 0;
    if (!parse_int(fields[0], id)) fail(source, line_no, "id " + quoted(fields[0]) + " is not an integer");
    if (id != static_cast<long long>(p.size()))
      fail(source, line_no, "id " + std::to_string(id) + " out of sequence (expected " + std::to_string(p.size()) + ")");
    double v[3];
    const char* names[3] = {"x", "y", "r"};
    for (int k = 0; k < 3; ++k) {
      if (!parse_double(fields[1 + k], v[k]) || !std::isfinite(v[k]))
        fail(source, line_no, std::string(names[k]) + " " + quoted(fields[1 + k]) + " is not a finite number");
    }
    if (v[2] <= 0) fail(source, line_no, "r " + quoted(fields[3]) + " must be positive");
    p.add_disk(v[0], v[1], v[2]);
    pending.push_back({fields[4], fields[5], line_no});
  }
  if (line_no < 2 || !seen_columns) fail(source, line_no, "truncated packing file: no column header");
  if (p.container.width < 0) throw Error(source + ": header has no width=");
  if (declared_n >= 0 && declared_n != static_cast<long long>(p.size()))
    fail(source, line_no, "truncated packing file: header says n=" + std::to_string(declared_n) + " but " +
                              std::to_string(p.size()) + " disk rows");
  if (!ended_with_newline && declared_n < 0 && p.size() > 0)
    fail(source, line_no, "truncated packing file: last row has no line end");
  const auto n = static_cast<long long>(p.size());
  for (std::size_t i = 0; i < pending.size(); ++i) {
    Support* slots[2] = {&p.s1[i], &p.s2[i]};
    std::string_view fields[2] = {pending[i].s1, pending[i].s2};
    for (int k = 0; k < 2; ++k) {
      const auto f = fields[k];
      Support s = support_none;
      if (f.empty()) s = support_none;
      else if (f == "base") s = support_base;
      else if (f == "left") s = support_left;
      else if (f == "right") s = support_right;
      else {
        long long id = 0;
        if (!parse_int(f, id)) fail(source, pending[i].line, "support " + quoted(f) + " is not a disk id, base, left or right");
        if (id < 0 || id >= n) fail(source, pending[i].line, "support " + quoted(f) + " names no disk");
        if (id == static_cast<long long>(i)) fail(source, pending[i].line, "disk " + std::to_string(i) + " names itself as support");
        s = static_cast<Support>(id);
      }
      *slots[k] = s;
    }
    if (p.s1[i] == support_none && p.s2[i] != support_none)
      fail(source, pending[i].line, "s2 given without s1");
    if (p.s1[i] != support_none && p.s1[i] == p.s2[i])
      fail(source, pending[i].line, "s1 and s2 are the same support");
  }
  return p;
}

Packing read_packing(const std::filesystem::path& path) {
  return parse_packing(read_file(path), path.string());
}

void write_packing(const std::filesystem::path& path, const Packing& packing) {
  write_file_atomically(path, format_packing(packing));
}

}  // namespace silo::io
