// Conversions shared by the binding files of the Python module (bindings.cpp:
// packings and commands; study_bindings.cpp: scenes and silo.run): results as
// Python objects and NumPy arrays (copies).
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "analysis/density.h"

namespace silo::python {

namespace py = pybind11;

// A JSON value (the reports of study/command_json.h, summary.json) as dicts, lists,
// str, int, float, bool and None.
inline py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : j) list.append(to_python(item));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, value] : j.items()) dict[py::str(key)] = to_python(value);
      return dict;
    }
    default: return py::none();
  }
}

template <typename T>
py::array_t<T> array_copy(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// A density map as the density CSV's columns, in its order: family (str),
// index and n_configs (int64), the others float64; lengths times `length_scale`.
inline py::dict table_dict(const analysis::Density_map& map, double length_scale) {
  const analysis::Density_table table = analysis::density_table(map, length_scale);
  py::dict out;
  out["family"] = py::array(py::cast(std::vector<std::string>(table.size(), table.family)));
  out["index"] = array_copy(table.index);
  const std::pair<const char*, const std::vector<double>*> columns[] = {
      {"r_in", &table.r_in},         {"r_out", &table.r_out}, {"theta_lo", &table.theta_lo},
      {"theta_hi", &table.theta_hi}, {"x_lo", &table.x_lo},   {"x_hi", &table.x_hi},
      {"y_lo", &table.y_lo},         {"y_hi", &table.y_hi},   {"area", &table.area}};
  for (const auto& [name, column] : columns) out[name] = array_copy(*column);
  out["n_configs"] = array_copy(std::vector<std::int64_t>(table.n_configs.begin(), table.n_configs.end()));
  out["density"] = array_copy(table.density);
  out["density_sem"] = array_copy(table.density_sem);
  out["phi"] = array_copy(table.phi);
  return out;
}

// The scene and silo.run part of the module (study_bindings.cpp).
void bind_study(py::module_& m);

}  // namespace silo::python
