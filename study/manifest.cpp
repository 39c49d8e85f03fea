#include "study/manifest.h"

#include <algorithm>
#include <charconv>

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/csv.h"

namespace silo::study {

namespace {

template <class T>
bool parse_exact(const std::string& s, T& out) {
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && res.ec == std::errc() && res.ptr == s.data() + s.size();
}

}  // namespace

Csv_table Csv_table::parse(std::string_view text, std::string source) {
  Csv_table t;
  t.source_ = std::move(source);
  std::size_t line_no = 0;
  bool have_header = false;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string line(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!have_header) {
      if (line.empty()) throw Error(t.source_ + ":" + std::to_string(line_no) + ": expected a header row");
      t.header_ = io::split_csv_line(line);
      have_header = true;
      continue;
    }
    if (line.empty()) continue;
    auto fields = io::split_csv_line(line);
    if (fields.size() != t.header_.size())
      throw Error(t.source_ + ":" + std::to_string(line_no) + ": expected " + std::to_string(t.header_.size()) +
                  " fields, found " + std::to_string(fields.size()));
    t.rows_.push_back(std::move(fields));
    t.lines_.push_back(line_no);
  }
  if (!have_header) throw Error(t.source_ + ": empty file (expected a header row)");
  return t;
}

Csv_table Csv_table::read(const std::filesystem::path& file) { return parse(io::read_file(file), file.string()); }

std::optional<std::size_t> Csv_table::find_column(std::string_view name) const {
  const auto it = std::find(header_.begin(), header_.end(), name);
  if (it == header_.end()) return std::nullopt;
  return static_cast<std::size_t>(it - header_.begin());
}

std::size_t Csv_table::column(std::string_view name) const {
  if (const auto c = find_column(name)) return *c;
  throw Error(source_ + ":1: no column '" + std::string(name) + "'");
}

void Csv_table::require_header(std::initializer_list<std::string_view> names) const {
  std::string expected;
  for (std::string_view n : names) expected += (expected.empty() ? "" : ",") + std::string(n);
  if (!std::equal(header_.begin(), header_.end(), names.begin(), names.end()))
    throw Error(source_ + ":1: expected the header '" + expected + "'");
}

std::string Csv_table::where(std::size_t row) const { return source_ + ":" + std::to_string(lines_.at(row)); }

const std::string& Csv_table::text(std::size_t row, std::size_t column) const { return rows_.at(row).at(column); }

void Csv_table::bad_field(std::size_t row, std::size_t column, const char* what) const {
  throw Error(where(row) + ": column '" + header_.at(column) + "': '" + text(row, column) + "' is not " + what);
}

double Csv_table::number(std::size_t row, std::size_t column) const {
  double v = 0;
  if (!io::parse_double(text(row, column), v)) bad_field(row, column, "a number");
  return v;
}

std::int64_t Csv_table::integer(std::size_t row, std::size_t column) const {
  std::int64_t v = 0;
  if (!parse_exact(text(row, column), v)) bad_field(row, column, "an integer");
  return v;
}

std::size_t Csv_table::count(std::size_t row, std::size_t column) const {
  std::size_t v = 0;
  if (!parse_exact(text(row, column), v)) bad_field(row, column, "a count");
  return v;
}

bool Csv_table::flag(std::size_t row, std::size_t column) const {
  const std::string& s = text(row, column);
  if (s != "0" && s != "1") bad_field(row, column, "0 or 1");
  return s == "1";
}

}  // namespace silo::study
