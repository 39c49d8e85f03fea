// Minimal CSV reading for the project's own manifests (no quoting: fields never
// hold commas): one line into its fields, a trailing comma giving an empty field.
#pragma once
#include <sstream>
#include <string>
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

}  // namespace silo::io
