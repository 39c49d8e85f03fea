// The CSV tables the study writes and reads back: ensembles/manifest.csv and
// phi_vs_tap.csv, a chain's phi_vs_tap.csv, discharge manifests, and the
// deposit lists `silo discharge-ensemble --manifest` takes. One reader, one
// strictness, for all of them.
//
// The format: a header row naming the columns, then one row per record with
// exactly as many fields (no quoting: fields never hold commas or line
// breaks); blank lines are skipped and a trailing '\r' is dropped. Every error
// is one line "FILE:LINE: what is wrong", naming the column.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace silo::study {

class Csv_table {
 public:
  // Parses `text`; `source` names it in messages. Throws silo::Error.
  static Csv_table parse(std::string_view text, std::string source);
  // Reads and parses a file.
  static Csv_table read(const std::filesystem::path& file);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t size() const { return rows_.size(); }

  // Position of a column; throws "SOURCE:1: no column 'NAME'".
  std::size_t column(std::string_view name) const;
  std::optional<std::size_t> find_column(std::string_view name) const;
  // Throws unless the header is exactly `names` (a file this project writes).
  void require_header(std::initializer_list<std::string_view> names) const;

  // "SOURCE:LINE" of a row, for messages.
  std::string where(std::size_t row) const;

  // Field values, each throwing "SOURCE:LINE: column 'NAME': 'TEXT' is not ..." when malformed.
  const std::string& text(std::size_t row, std::size_t column) const;
  double number(std::size_t row, std::size_t column) const;         // any double, "nan" included
  std::int64_t integer(std::size_t row, std::size_t column) const;  // decimal integer
  std::size_t count(std::size_t row, std::size_t column) const;     // non-negative integer
  bool flag(std::size_t row, std::size_t column) const;             // "0" or "1"

 private:
  [[noreturn]] void bad_field(std::size_t row, std::size_t column, const char* what) const;

  std::string source_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<std::size_t> lines_;  // line number of each row
};

}  // namespace silo::study
