// Scene loader and writer on toml++, driven by the schema (study/scene_schema.h):
// every key is read, checked and written as its one declaration says.
#include "study/scene_io.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "study/scene_schema.h"

namespace silo::study {

namespace {

const char* type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::none: return "nothing";
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "floating-point";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
  }
  return "unknown";
}

std::string one_line(std::string_view s) {
  std::string out(s);
  for (auto& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return out;
}

// Reads typed values out of one parsed document, naming the file and the
// dotted key in every message.
class Scene_reader {
 public:
  explicit Scene_reader(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& what) const { throw Error(source_ + ": " + what); }

  // "FILE: section.key", the name passed to the validate.h helpers.
  std::string name(std::string_view key) const { return source_ + ": " + std::string(key); }

  // Every key of `table` (named `prefix`) is one of `allowed`.
  const std::string& source() const { return source_; }

  void require_known_keys(const toml::table& table, std::string_view prefix,
                          const std::vector<std::string_view>& allowed) const {
    for (const auto& [key, node] : table) {
      const std::string_view k = key.str();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
        fail("unknown key '" + qualified(prefix, k) + "'");
    }
  }

  // The sub-table `key` of the root, or nullptr when absent.
  const toml::table* section(const toml::table& root, std::string_view key, bool required) const {
    const toml::node* node = root.get(key);
    if (!node) {
      if (required) fail("missing section [" + std::string(key) + "]");
      return nullptr;
    }
    if (!node->is_table()) type_error(key, "a table", *node);
    return node->as_table();
  }

  double number(const toml::node& n, const std::string& key) const {
    if (const auto* f = n.as_floating_point()) return f->get();
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    type_error(key, "a number", n);
  }
  std::int64_t integer(const toml::node& n, const std::string& key) const {
    if (const auto* i = n.as_integer()) return i->get();
    type_error(key, "an integer", n);
  }
  bool boolean(const toml::node& n, const std::string& key) const {
    if (const auto* b = n.as_boolean()) return b->get();
    type_error(key, "a boolean", n);
  }
  std::string string(const toml::node& n, const std::string& key) const {
    if (const auto* s = n.as_string()) return s->get();
    type_error(key, "a string", n);
  }
  // A number or an array of numbers; a single number becomes a one-element list.
  std::vector<double> numbers(const toml::node& n, const std::string& key, bool scalar_allowed) const {
    std::vector<double> out;
    if (const auto* a = n.as_array()) {
      for (std::size_t i = 0; i < a->size(); ++i) out.push_back(number((*a)[i], key + "[" + std::to_string(i) + "]"));
      return out;
    }
    if (!scalar_allowed) type_error(key, "an array of numbers", n);
    if (!n.is_number()) type_error(key, "a number or an array of numbers", n);
    out.push_back(number(n, key));
    return out;
  }
  // An array of tables {x = ..., y = ..., radius = ...}, as the numbers x, y, radius, x, ...
  std::vector<double> disks(const toml::node& n, const std::string& key) const {
    const auto* a = n.as_array();
    if (!a) type_error(key, "an array of tables {x = ..., y = ..., radius = ...}", n);
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string item = key + "[" + std::to_string(i) + "]";
      const toml::table* t = (*a)[i].as_table();
      if (!t) type_error(item, "a table {x = ..., y = ..., radius = ...}", (*a)[i]);
      require_known_keys(*t, item, {"x", "y", "radius"});
      for (const char* field : {"x", "y", "radius"}) {
        const toml::node* v = t->get(field);
        if (!v) fail("missing key '" + item + "." + field + "'");
        out.push_back(number(*v, item + "." + field));
      }
    }
    return out;
  }
  std::vector<std::string> strings(const toml::node& n, const std::string& key) const {
    const auto* a = n.as_array();
    if (!a) type_error(key, "an array of strings", n);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < a->size(); ++i) out.push_back(string((*a)[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }

  static std::string qualified(std::string_view prefix, std::string_view key) {
    return prefix.empty() ? std::string(key) : std::string(prefix) + "." + std::string(key);
  }

 private:
  [[noreturn]] void type_error(std::string_view key, const char* wanted, const toml::node& n) const {
    fail("key '" + std::string(key) + "' must be " + wanted + " (got " + type_name(n.type()) + ")");
  }

  const std::string& source_;
};

bool is_key_start(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '"' || c == '\'';
}

// toml++ 3.3 enters parse_key() on a table header such as "[&" or "[[[" without
// checking its precondition (an assertion in debug builds, undefined behaviour
// under clang with NDEBUG: marzer/tomlplusplus issue #294, fixed by PR #301).
// Found by fuzz/fuzz_scene_loader.cpp. Reject such headers before toml++ sees
// them: a line that starts (after indentation) with '[' or '[[' and whitespace
// must go on with a key or ']'. Inside a multi-line string or array this can
// also fire, but no valid scene has such a string or a nested array there.
void reject_malformed_table_headers(std::string_view text, const std::string& source) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // UTF-8 byte order mark
  std::size_t line = 1;
  for (std::size_t pos = 0; pos < text.size(); ++line) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::size_t i = pos;
    auto skip_blanks = [&] {
      while (i < end && (text[i] == ' ' || text[i] == '\t')) ++i;
    };
    skip_blanks();
    if (i < end && text[i] == '[') {
      ++i;
      if (i < end && text[i] == '[') ++i;
      skip_blanks();
      if (i == end)
        throw Error(source + ":" + std::to_string(line) + ": table header must start with a key, got the line end");
      if (text[i] != ']' && !is_key_start(text[i]))
        throw Error(source + ":" + std::to_string(line) + ": table header must start with a key, got '" +
                    one_line(text.substr(i, 1)) + "'");
    }
    pos = end + 1;
  }
}

// toml++ 3.3 reaches TOML_UNREACHABLE (undefined behaviour in every build) when
// it tests a code point in U+00A1..U+0499 or U+FBC6..U+FEFE for being whitespace
// (is_non_ascii_horizontal_whitespace has no case for those blocks). Found by
// fuzz/fuzz_scene_loader.cpp. TOML allows non-ASCII text only inside strings and
// comments, so reject it anywhere else before toml++ sees it.
void reject_non_ascii_outside_strings(std::string_view text, const std::string& source) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  std::size_t line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const std::string close(text.substr(i, 3) == std::string(3, c) ? 3 : 1, c);
      for (i += close.size(); i < text.size(); ++i) {
        if (text[i] == '\n') {
          ++line;
          if (close.size() == 1) break;  // unterminated: toml++ reports it
        } else if (c == '"' && text[i] == '\\') {
          if (i + 1 < text.size() && text[i + 1] == '\n') ++line;
          ++i;
        } else if (text.substr(i, close.size()) == close) {
          i += close.size() - 1;
          break;
        }
      }
    } else if (static_cast<unsigned char>(c) >= 0x80) {
      throw Error(source + ":" + std::to_string(line) + ": non-ASCII character outside a string or comment");
    }
  }
}

toml::table parse_toml(std::string_view text, const std::string& source) {
  reject_non_ascii_outside_strings(text, source);
  reject_malformed_table_headers(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw Error(source + ":" + std::to_string(e.source().begin.line) + ": " + one_line(e.description()));
  }
}

// How the scene spelled its keys (for messages): by "section.key" of the schema.
using Spellings = std::map<std::string, Key_name>;

// One key's value from its TOML node, by the schema's type.
Scene_value read_value(const Scene_reader& in, const Scene_key& key, const toml::node& n) {
  const std::string name = key.dotted();
  switch (key.type) {
    case Key_type::boolean: return in.boolean(n, name);
    case Key_type::integer: return in.integer(n, name);
    case Key_type::number: return in.number(n, name);
    case Key_type::string: return in.string(n, name);
    case Key_type::choice: {
      const std::string value = in.string(n, name);
      for (std::size_t i = 0; i < key.choices.size(); ++i)
        if (value == key.choices[i]) return static_cast<std::int64_t>(i);
      std::string list;
      for (auto c : key.choices) list += (list.empty() ? "\"" : ", \"") + std::string(c) + "\"";
      in.fail(name + " = \"" + one_line(value) + "\" must be one of " + list);
    }
    case Key_type::numbers: return in.numbers(n, name, false);
    case Key_type::number_or_numbers:
      if (n.is_array()) return in.numbers(n, name, true);
      return in.numbers(n, name, true).front();
    case Key_type::strings: return in.strings(n, name);
    case Key_type::disks: return in.disks(n, name);
  }
  in.fail("key '" + name + "' has no type");
}

// Every key of the schema read from `root` into `s`, table by table in schema order.
// For a sweep point, `set_by_point` lists the keys its values set: a key of the base
// scene (any other) that the point's values leave unused is dropped (a gaussian base's
// sigma at a bidisperse point), while an unused key the point sets is an error.
void read_scene(const Scene_reader& in, const toml::table& root, Scene& s, Spellings& spelled,
                const std::vector<std::string>* set_by_point = nullptr) {
  std::vector<std::string_view> tables;
  for (const Scene_section& sec : scene_sections()) tables.push_back(sec.name);
  in.require_known_keys(root, "", tables);
  for (const Scene_section& sec : scene_sections()) {
    const toml::table* t = in.section(root, sec.name, sec.required);
    if (!t) continue;
    if (sec.create) sec.create(s);
    std::vector<std::string_view> names;
    for (const Scene_key& key : scene_keys())
      if (key.section == sec.name) names.push_back(key.name);
    in.require_known_keys(*t, sec.name, names);
    for (const Scene_key& key : scene_keys()) {
      if (key.section != sec.name) continue;
      const toml::node* n = t->get(key.name);
      if (!n) {
        if (key.required && key.required(s)) in.fail("missing key '" + key.dotted() + "'");
        if (key.absent) key.absent(s);
        continue;
      }
      if (key.not_used) {
        const std::string why = key.not_used(s);
        if (!why.empty() && set_by_point &&
            std::find(set_by_point->begin(), set_by_point->end(), key.dotted()) == set_by_point->end()) {
          if (key.absent) key.absent(s);
          continue;
        }
        if (!why.empty()) in.fail("key '" + key.dotted() + "' is not used by " + why);
      }
      std::string target = key.dotted();
      if (!key.alias_of.empty()) {  // another spelling: the scene gives one of the two
        target = std::string(key.alias_of);
        if (root.at_path(key.alias_of).node())
          in.fail("give the aperture as " + target + " or as " + key.dotted() + ", not both");
      }
      key.set(s, read_value(in, key, *n));
      spelled[target] = Key_name{in.source(), key.dotted(), !n->is_array()};
    }
  }
}

// Every bound of every key that applies (scene_schema.cpp), in schema order.
void validate(const Scene& s, const std::string& source, const Spellings& spelled) {
  for (const Scene_section& sec : scene_sections()) {
    if (sec.present && !sec.present(s)) continue;
    for (const Scene_key& key : scene_keys()) {
      if (key.section != sec.name || !key.check) continue;
      if (key.not_used && !key.not_used(s).empty()) continue;
      const auto it = spelled.find(key.dotted());
      key.check(s, it != spelled.end() ? it->second : Key_name{source, key.dotted(), false});
    }
  }
}

// TOML text of a double: shortest round-trip digits, always recognisable as a float.
std::string toml_number(double v) {
  std::string s = format_double(v);
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
}

std::string toml_list(const std::vector<double>& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + toml_number(values[i]);
  return s + "]";
}

std::string toml_string(std::string_view value) {
  std::string s = "\"";
  for (const char c : value) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      s += buf;
    } else {
      s += c;
    }
  }
  return s + "\"";
}

// A value in TOML, as parse_scene reads it back.
std::string toml_value(const Scene_key& key, const Scene_value& v) {
  switch (key.type) {
    case Key_type::boolean: return std::get<bool>(v) ? "true" : "false";
    case Key_type::integer: return std::to_string(std::get<std::int64_t>(v));
    case Key_type::number: return toml_number(std::get<double>(v));
    case Key_type::string: return toml_string(std::get<std::string>(v));
    case Key_type::choice: return toml_string(key.choices.at(static_cast<std::size_t>(std::get<std::int64_t>(v))));
    case Key_type::numbers:
    case Key_type::number_or_numbers: {
      const auto& list = std::get<std::vector<double>>(v);
      return list.empty() && !key.none_text.empty() ? std::string(key.none_text) : toml_list(list);
    }
    case Key_type::disks: {
      const auto& xyr = std::get<std::vector<double>>(v);
      std::string text = "[";
      for (std::size_t i = 0; i + 2 < xyr.size(); i += 3)
        text += (i ? ", {x = " : "{x = ") + toml_number(xyr[i]) + ", y = " + toml_number(xyr[i + 1]) +
                ", radius = " + toml_number(xyr[i + 2]) + "}";
      return text + "]";
    }
    case Key_type::strings: {
      std::string text = "[";
      const auto& list = std::get<std::vector<std::string>>(v);
      for (std::size_t i = 0; i < list.size(); ++i) text += (i ? ", " : "") + toml_string(list[i]);
      return text + "]";
    }
  }
  return "";
}

// The scene of `text`, not yet validated; `spelled` records how the text names each key.
Scene read_scene_text(std::string_view text, const std::string& source, Spellings& spelled) {
  const toml::table root = parse_toml(text, source);
  const Scene_reader in(source);
  if (root.contains("sweep")) in.fail("[[sweep]] tables make a sweep of scenes (silo run runs it; load_sweep reads it)");
  Scene s;
  read_scene(in, root, s, spelled);
  return s;
}

// Validates `s` (its keys named as `spelled`) and records the values that passed.
void validate_and_record(Scene& s, const std::string& source, const Spellings& spelled) {
  validate(s, source, spelled);
  Scene passed = s;
  passed.validation = {};
  s.validation.passed = std::make_shared<const Scene>(std::move(passed));
}

}  // namespace

Scene parse_scene(std::string_view text, const std::string& source) {
  Spellings spelled;
  Scene s = read_scene_text(text, source, spelled);
  validate_and_record(s, source, spelled);
  return s;
}

void validate_scene(const Scene& scene, const std::string& source) { validate(scene, source, {}); }

bool scene_is_validated(const Scene& scene) {
  return scene.validation.passed && *scene.validation.passed == scene;
}

namespace {

// A swept value as labels and sweep.json show it: a number's shortest round trip, a
// string itself, an array's elements joined by "+".
std::string sweep_value_text(const toml::node& n) {
  if (const auto* v = n.as_integer()) return std::to_string(v->get());
  if (const auto* v = n.as_floating_point()) return format_double(v->get());
  if (const auto* v = n.as_boolean()) return v->get() ? "true" : "false";
  if (const auto* v = n.as_string()) return v->get();
  if (const auto* a = n.as_array()) {
    std::string text;
    for (std::size_t i = 0; i < a->size(); ++i) text += (i ? "+" : "") + sweep_value_text(*a->get(i));
    return text;
  }
  if (const auto* t = n.as_table()) {  // {x = 1, y = 2, radius = 0.5}: x=1,y=2,radius=0.5
    std::string text;
    for (const auto& [key, value] : *t) text += (text.empty() ? "" : ",") + std::string(key.str()) + "=" + sweep_value_text(value);
    return text;
  }
  return "?";
}

// A folder name: letters, digits and ._=+- kept, anything else '_' (a comma would break the manifests).
std::string folder_safe(std::string text) {
  for (char& c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      std::string_view("._=+-").find(c) != std::string_view::npos;
    if (!keep) c = '_';
  }
  return text;
}

}  // namespace

namespace {

// The scene key a sweep names, or a one-line error starting `where` ("sweep[0].key =",
// "sweep[0].points[1]:").
const Scene_key& sweep_key(const Scene_reader& in, const std::string& where, const std::string& dotted) {
  const auto dot = dotted.find('.');
  const Scene_key* key = dot == std::string::npos ? nullptr
                                                  : find_scene_key(std::string_view(dotted).substr(0, dot),
                                                                   std::string_view(dotted).substr(dot + 1));
  if (!key) in.fail(where + " \"" + one_line(dotted) + "\" is not a scene key (silo run --list-keys lists them)");
  if (dotted == "run.name" || dotted == "run.threads")
    in.fail(where + " \"" + dotted + "\" cannot be swept (a point's name is its label; threads are the run's)");
  return *key;
}

// One value of a sweep table: the keys it sets and their nodes.
struct Sweep_value {
  std::vector<const Scene_key*> keys;
  std::vector<const toml::node*> nodes;
};

// The settings of one inline table of `points`: "section.name" = value (quoted), or
// section.name = value / section = {name = value} (nested), and an optional label.
void flatten_point(const Scene_reader& in, const std::string& where, const toml::table& t, const std::string& prefix,
                   Sweep_value& value, std::string& label) {
  for (const auto& [k, node] : t) {
    const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (name == "label") {
      label = in.string(node, where + ".label");
      if (label.empty()) in.fail(where + ".label must not be empty");
      continue;
    }
    if (const toml::table* sub = node.as_table(); sub && prefix.empty()) {
      flatten_point(in, where, *sub, name, value, label);
      continue;
    }
    const Scene_key& key = sweep_key(in, where + ":", name);
    if (std::find(value.keys.begin(), value.keys.end(), &key) != value.keys.end())
      in.fail(where + ": \"" + name + "\" is set twice");
    value.keys.push_back(&key);
    value.nodes.push_back(&node);
  }
}

}  // namespace

std::optional<Sweep> parse_sweep(std::string_view text, const std::string& source, const std::string& default_name) {
  toml::table root = parse_toml(text, source);
  const toml::node* node = root.get("sweep");
  if (!node) return std::nullopt;
  const Scene_reader in(source);
  const toml::array* tables = node->as_array();
  if (!tables || tables->empty() || !tables->is_array_of_tables())
    in.fail("sweep must be [[sweep]] tables, each with key = \"section.name\" and values = [...], or points = [{...}]");
  Sweep sweep;
  std::vector<const Scene_key*> swept;          // every key any table sets
  std::vector<std::vector<Sweep_value>> values;  // per table, per value
  for (std::size_t i = 0; i < tables->size(); ++i) {
    const toml::table& t = *tables->get(i)->as_table();
    const std::string where = "sweep[" + std::to_string(i) + "]";
    in.require_known_keys(t, where, {"key", "values", "points"});
    const toml::node* k = t.get("key");
    const toml::node* v = t.get("values");
    const toml::node* pts = t.get("points");
    if (pts && (k || v)) in.fail(where + " has points = [...] and key/values: give one of the two");
    Sweep_axis axis;
    std::vector<Sweep_value> table_values;
    std::vector<const Scene_key*> table_keys;
    if (!pts) {
      if (!k) in.fail("missing key '" + where + ".key'");
      if (!v) in.fail("missing key '" + where + ".values'");
      axis.key = in.string(*k, where + ".key");
      const Scene_key& key = sweep_key(in, where + ".key =", axis.key);
      table_keys.push_back(&key);
      const toml::array* list = v->as_array();
      if (!list || list->empty()) in.fail(where + ".values must be a non-empty array of the key's values");
      for (std::size_t j = 0; j < list->size(); ++j) {
        const toml::node& value = *list->get(j);
        const std::string value_text = sweep_value_text(value);
        if (std::find(axis.values.begin(), axis.values.end(), value_text) != axis.values.end())
          in.fail(where + ".values[" + std::to_string(j) + "] = " + one_line(value_text) + " is listed twice");
        axis.values.push_back(value_text);
        table_values.push_back({{&key}, {&value}});
      }
    } else {
      const toml::array* list = pts->as_array();
      if (!list || list->empty() || !list->is_array_of_tables())
        in.fail(where + ".points must be a non-empty array of inline tables {\"section.name\" = value, ...}");
      std::vector<std::string> canonical;  // each point's settings, sorted: no point twice
      for (std::size_t j = 0; j < list->size(); ++j) {
        const std::string pwhere = where + ".points[" + std::to_string(j) + "]";
        Sweep_value value;
        std::string label;
        flatten_point(in, pwhere, *list->get(j)->as_table(), "", value, label);
        if (value.keys.empty()) in.fail(pwhere + " sets no key");
        {  // toml++ keeps a table's keys sorted: back to the file's order
          std::vector<std::size_t> order(value.keys.size());
          for (std::size_t s = 0; s < order.size(); ++s) order[s] = s;
          auto position = [&](std::size_t s) {
            const toml::source_position b = value.nodes[s]->source().begin;
            return std::pair(b.line, b.column);
          };
          std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return position(x) < position(y); });
          Sweep_value sorted;
          for (const std::size_t s : order) {
            sorted.keys.push_back(value.keys[s]);
            sorted.nodes.push_back(value.nodes[s]);
          }
          value = std::move(sorted);
        }
        std::vector<std::string> parts;
        std::string automatic;
        for (std::size_t s = 0; s < value.keys.size(); ++s) {
          const std::string vt = sweep_value_text(*value.nodes[s]);
          parts.push_back(value.keys[s]->dotted() + "=" + vt);
          automatic += (s ? "_" : "") + std::string(value.keys[s]->name) + "=" + vt;
          if (std::find(table_keys.begin(), table_keys.end(), value.keys[s]) == table_keys.end())
            table_keys.push_back(value.keys[s]);
        }
        std::sort(parts.begin(), parts.end());
        std::string joined;
        for (const auto& part : parts) joined += part + "\n";
        if (std::find(canonical.begin(), canonical.end(), joined) != canonical.end())
          in.fail(pwhere + " sets the same values as another point");
        canonical.push_back(joined);
        if (label.empty()) label = automatic;
        if (std::find(axis.values.begin(), axis.values.end(), label) != axis.values.end())
          in.fail(pwhere + ": label " + one_line(label) + " is that of another point");
        axis.values.push_back(label);
        table_values.push_back(std::move(value));
      }
    }
    for (const Scene_key* key : table_keys) {
      if (std::find(swept.begin(), swept.end(), key) != swept.end())
        in.fail(where + (pts ? ": \"" : ".key = \"") + key->dotted() + "\" is swept twice");
      swept.push_back(key);
    }
    // Per value its settings; a number for each value when every value sets one and the same key to a number.
    bool one_number = true;
    for (const Sweep_value& value : table_values) {
      std::vector<Sweep_setting> settings;
      for (std::size_t s = 0; s < value.keys.size(); ++s)
        settings.push_back({value.keys[s]->dotted(), sweep_value_text(*value.nodes[s]),
                            value.nodes[s]->is_number() ? value.nodes[s]->value<double>().value_or(0.0)
                                                        : std::numeric_limits<double>::quiet_NaN()});
      one_number = one_number && settings.size() == 1 && settings[0].key == table_values[0].keys[0]->dotted();
      axis.settings.push_back(std::move(settings));
    }
    for (const auto& settings : axis.settings)
      axis.numbers.push_back(one_number ? settings[0].number : std::numeric_limits<double>::quiet_NaN());
    values.push_back(std::move(table_values));
    sweep.axes.push_back(std::move(axis));
  }
  {  // every point is a study: a product beyond any study of its own is refused before it is built
    double product = 1;
    for (const auto& v : values) product *= static_cast<double>(v.size());
    if (product > static_cast<double>(max_sweep_points))
      in.fail("the [[sweep]] tables give " + format_double(product) + " points; at most " +
              std::to_string(max_sweep_points));
  }
  toml::table base = root;
  base.erase("sweep");
  {  // the base scene alone: its own errors name the file only
    const Scene_reader bin(source);
    Scene s;
    Spellings spelled;
    read_scene(bin, base, s, spelled);
    sweep.name = s.run.name.empty() ? default_name : s.run.name;
  }
  std::vector<std::size_t> at(values.size(), 0);
  for (bool more = true; more;) {
    toml::table point = base;
    std::string what, label;
    std::vector<std::string> set_here;  // the keys this point's values set
    for (std::size_t a = 0; a < values.size(); ++a) {
      const Sweep_value& value = values[a][at[a]];
      for (std::size_t s = 0; s < value.keys.size(); ++s) {
        const Scene_key& key = *value.keys[s];
        const std::string section(key.section), name(key.name);
        if (!point.contains(section)) point.insert(section, toml::table{});
        if (toml::table* sec = point.get(section)->as_table())
          value.nodes[s]->visit([&](const auto& v) { sec->insert_or_assign(name, v); });
        what += (what.empty() ? "" : ", ") + key.dotted() + " = " + one_line(sweep_value_text(*value.nodes[s]));
        set_here.push_back(key.dotted());
      }
      const Sweep_axis& axis = sweep.axes[a];
      label += (a ? "_" : "") + (axis.points_table() ? "" : std::string(value.keys[0]->name) + "=") + axis.values[at[a]];
    }
    const std::string point_source = source + " (sweep point " + what + ")";
    const Scene_reader pin(point_source);
    Sweep_point p;
    p.label = folder_safe(label);
    p.values = at;
    Spellings spelled;
    read_scene(pin, point, p.scene, spelled, &set_here);
    p.scene.run.name = p.label;
    validate_and_record(p.scene, pin.source(), spelled);
    for (const Sweep_point& q : sweep.points)
      if (q.label == p.label) pin.fail("its folder name " + p.label + " is that of another point");
    sweep.points.push_back(std::move(p));
    // The next point: the last table's values turn fastest.
    more = false;
    for (std::size_t a = values.size(); a-- > 0;) {
      if (++at[a] < values[a].size()) {
        more = true;
        break;
      }
      at[a] = 0;
    }
  }
  return sweep;
}

std::optional<Sweep> load_sweep(const std::filesystem::path& path) {
  return parse_sweep(io::read_file(path), path.string(), path.stem().string());
}

Scene load_scene(const std::filesystem::path& path) {
  Spellings spelled;
  Scene s = read_scene_text(io::read_file(path), path.string(), spelled);
  if (s.run.name.empty()) s.run.name = path.stem().string();
  validate_and_record(s, path.string(), spelled);
  return s;
}

std::string scene_to_toml(const Scene& s) {
  std::string out = "# Effective scene (every key written out); `silo run` reads it back unchanged.\n";
  for (const Scene_section& sec : scene_sections()) {
    if (sec.present && !sec.present(s)) continue;
    std::string lines;
    for (const Scene_key& key : scene_keys()) {
      if (key.section != sec.name) continue;
      if (key.not_used && !key.not_used(s).empty()) continue;
      if (key.written && !key.written(s)) continue;
      lines += std::string(key.name) + " = " + toml_value(key, key.get(s)) + "\n";
    }
    if (!lines.empty()) out += "\n[" + std::string(sec.name) + "]\n" + lines;
  }
  return out;
}

}  // namespace silo::study
