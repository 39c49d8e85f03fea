// Conversions shared by the binding files of the Python module (bindings.cpp:
// packings and commands; study_bindings.cpp: scenes and silo.run): results as
// Python objects and NumPy arrays (copies).
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "analysis/density.h"
#include "core/error.h"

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

// A count, index or seed argument: an int, a NumPy integer or any object with
// __index__, as a Python int. bool (and numpy.bool_) is refused with TypeError
// naming the parameter: True is not a count.
inline py::int_ index_argument(const py::handle& value, const char* name) {
  const std::string type = py::str(py::type::of(value).attr("__name__")).cast<std::string>();
  if (PyBool_Check(value.ptr()) || type == "bool_" || type == "bool")
    throw py::type_error(std::string(name) + ": expected an integer, got " + type);
  PyObject* index = PyNumber_Index(value.ptr());
  if (index == nullptr) {
    PyErr_Clear();
    throw py::type_error(std::string(name) + ": expected an integer, got " + type);
  }
  return py::reinterpret_steal<py::int_>(index);
}

// An integer argument as an int64; a value out of range is a ValueError naming the
// parameter (pybind11's own conversion would raise TypeError).
inline std::int64_t int64_argument(const py::handle& object, const char* name) {
  const py::int_ value = index_argument(object, name);
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
  if (overflow != 0 || (v == -1 && PyErr_Occurred())) {
    PyErr_Clear();
    throw Error(std::string(name) + " = " + py::str(py::handle(value)).cast<std::string>() + " is out of range");
  }
  return v;
}

// A non-negative index argument (an amplitude's or aperture's position).
inline std::size_t position_argument(const py::handle& object, const char* name) {
  const std::int64_t v = int64_argument(object, name);
  if (v < 0) throw Error(std::string(name) + " = " + std::to_string(v) + " is not an index (>= 0)");
  return static_cast<std::size_t>(v);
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
  const std::pair<const char*, const std::vector<double>*> sizes[] = {
      {"phi_area", &table.phi_area},         {"phi_area_sem", &table.phi_area_sem}, {"phi_coverage", &table.phi_coverage},
      {"phi_coverage_sem", &table.phi_coverage_sem}, {"r_mean", &table.r_mean},     {"r_mean_sem", &table.r_mean_sem}};
  for (const auto& [name, column] : sizes) out[name] = array_copy(*column);
  return out;
}

// ----- calls in flight at the interpreter's exit ---------------------------------
//
// A silo call in a daemon thread that is still running when the interpreter exits
// would be killed inside C++ frames when it takes the GIL back (the thread exits
// by forced unwinding during finalization): a crash. So an atexit handler of the
// module sets `exiting` and waits, without the GIL, until every call in flight
// has ended: the engine's stop flag and progress checks make them throw
// Interpreter_exit at their next check (a sweep, a tap), which reaches Python as
// SystemExit (threading ignores it in a thread); a call started afterwards raises
// it at once.
struct Exit_registry {
  std::atomic<bool> exiting{false};
  std::mutex mutex;
  std::condition_variable idle;
  int in_flight = 0;
};
inline Exit_registry& exit_registry() {
  static Exit_registry* registry = new Exit_registry;  // never destroyed: threads may outlive statics
  return *registry;
}
struct Interpreter_exit : std::runtime_error {
  Interpreter_exit() : std::runtime_error("the interpreter is exiting: the silo call was stopped") {}
};
inline void throw_if_exiting() {
  if (exit_registry().exiting.load()) throw Interpreter_exit();
}
// Held (constructed with the GIL) for the whole of a call that releases the GIL.
class Call_in_flight {
 public:
  Call_in_flight() {
    throw_if_exiting();
    std::lock_guard lock(exit_registry().mutex);
    ++exit_registry().in_flight;
  }
  ~Call_in_flight() {
    Exit_registry& r = exit_registry();
    {
      std::lock_guard lock(r.mutex);
      --r.in_flight;
    }
    r.idle.notify_all();
  }
  Call_in_flight(const Call_in_flight&) = delete;
  Call_in_flight& operator=(const Call_in_flight&) = delete;
};
// The GIL released for a call that the exit handler waits for.
class Released_call {
 public:
  Released_call() = default;

 private:
  Call_in_flight call_;  // first made, last undone: the GIL is held again when the call ends
  py::gil_scoped_release release_;
};
// The module's atexit handler (registered at import).
inline void stop_calls_in_flight() {
  Exit_registry& r = exit_registry();
  r.exiting = true;
  py::gil_scoped_release release;
  std::unique_lock lock(r.mutex);
  r.idle.wait(lock, [&r] { return r.in_flight == 0; });
}

// Makes `cls(...)` and `cls.__new__(cls)` raise TypeError saying `how` to get one:
// pybind11 would otherwise give an instance with no C++ object behind it. The
// module's functions still return instances (pybind11 allocates them itself).
inline void forbid_new(py::handle cls, const std::string& how) {
  const std::string message =
      "silo." + py::str(cls.attr("__name__")).cast<std::string>() + " cannot be created directly; " + how;
  cls.attr("__new__") = py::cpp_function([message](const py::args&, const py::kwargs&) -> py::object {
    throw py::type_error(message);
  });
}

// pybind11's signature line "name(a: T, b: T = d, *, c: T = e) -> R" as CPython's
// text signature "name(a, b=d, *, c=e)\n--\n\n", which inspect.signature() reads
// (annotations are in the type stubs). Nothing for a docstring in another form.
inline std::optional<std::string> text_signature_doc(const std::string& doc) {
  const std::size_t open = doc.find('(');
  if (open == std::string::npos || open == 0) return std::nullopt;
  for (std::size_t k = 0; k < open; ++k)
    if (!std::isalnum(static_cast<unsigned char>(doc[k])) && doc[k] != '_') return std::nullopt;
  std::vector<std::string> params;
  std::string current;
  int depth = 0;
  char quote = 0;
  std::size_t k = open + 1;
  for (; k < doc.size(); ++k) {
    const char c = doc[k];
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '(' || c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}' || (c == ')' && depth > 0)) {
      --depth;
    } else if (c == ')') {
      break;
    } else if (c == ',' && depth == 0) {
      params.push_back(current);
      current.clear();
      continue;
    } else if (c == '\n') {
      return std::nullopt;
    }
    current += c;
  }
  if (k == doc.size()) return std::nullopt;
  if (current.find_first_not_of(' ') != std::string::npos) params.push_back(current);
  std::string out = doc.substr(0, open) + "(";
  for (std::size_t p = 0; p < params.size(); ++p) {
    std::string param = params[p];
    param.erase(0, param.find_first_not_of(' '));
    const std::size_t colon = param.find(':');
    const std::size_t equals = param.find(" = ");
    std::string name = param.substr(0, std::min(colon, equals));
    while (!name.empty() && name.back() == ' ') name.pop_back();
    out += (p ? ", " : "") + name + (equals == std::string::npos ? "" : "=" + param.substr(equals + 3));
  }
  out += ")\n--\n\n";
  const std::size_t line_end = doc.find('\n', k);
  if (line_end != std::string::npos) out += doc.substr(doc.find_first_not_of('\n', line_end) == std::string::npos
                                                           ? doc.size()
                                                           : doc.find_first_not_of('\n', line_end));
  return out;
}

// Gives every function of `scope` (a module or a class: functions, methods, static
// methods) its text signature, so that inspect.signature(silo.deposit) works.
inline void add_text_signatures(py::handle scope) {
  const py::dict members = scope.attr("__dict__");
  for (const auto& [key, value] : members) {
    py::handle f = value;
    if (py::isinstance<py::staticmethod>(f) || PyInstanceMethod_Check(f.ptr())) f = f.attr("__func__");
    if (!PyCFunction_Check(f.ptr())) continue;
    PyMethodDef* def = reinterpret_cast<PyCFunctionObject*>(f.ptr())->m_ml;
    if (def->ml_doc == nullptr) continue;
    const std::optional<std::string> doc = text_signature_doc(def->ml_doc);
    if (!doc) continue;
    char* old = const_cast<char*>(def->ml_doc);
    def->ml_doc = strdup(doc->c_str());
    std::free(old);  // pybind11 allocated it with strdup and frees what ml_doc holds
  }
}

// The scene and silo.run part of the module (study_bindings.cpp).
void bind_study(py::module_& m);

}  // namespace silo::python
