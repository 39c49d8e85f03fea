// The scene schema: every key of a TOML scene, declared once (scene_schema.cpp),
// with its name, type, default, bounds and meaning, the field of `Scene` it fills
// and the check of its bounds. The schema drives everything done with keys:
// reading and writing TOML (study/scene_io.cpp), validation (validate_scene, one
// message per bound) and the key table of docs/run.md (scene_keys_markdown(),
// printed by `silo run --list-keys`; a test keeps the docs equal to it).
//
// Adding a key: a field in study/scene.h, one entry in scene_keys() in
// scene_schema.cpp (in the order scene.toml lists it), and the table in
// docs/run.md regenerated (`silo run --list-keys`). Nothing else names the key.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "study/scene.h"

namespace silo::study {

enum class Key_type {
  boolean,
  integer,
  number,
  string,
  choice,             // a string out of Scene_key::choices
  numbers,            // an array of numbers
  number_or_numbers,  // a number (held as a double) or an array of numbers
  strings,            // an array of strings
  disks,              // an array of tables {x = ..., y = ..., radius = ...}, held as numbers x, y, radius, x, ...
};
const char* to_string(Key_type type);  // "boolean", "integer", "number", ...

// A key's value as TOML gives it. A choice is held as its position in
// Scene_key::choices (an std::int64_t); a number_or_numbers as a double when
// given as one number, else as an array.
using Scene_value = std::variant<bool, std::int64_t, double, std::string, std::vector<double>, std::vector<std::string>>;

// How messages name a key: "SOURCE: section.key", and element i of an array
// "SOURCE: section.key[i]" (the key itself when it was given as one number).
struct Key_name {
  std::string source;
  std::string key;      // as the scene spelled it ("discharge.aperture")
  bool scalar = false;  // given as one number
  std::string full() const { return source + ": " + key; }
  std::string at(std::size_t i) const { return scalar ? full() : full() + "[" + std::to_string(i) + "]"; }
  // Another key of the same scene ("particles.radius"), for checks that name two keys.
  std::string other(std::string_view dotted) const { return source + ": " + std::string(dotted); }
  [[noreturn]] void fail(const std::string& what) const;  // throws silo::Error "SOURCE: what"
};

struct Scene_key {
  std::string_view section, name;  // TOML table and key
  Key_type type;
  std::string_view default_text;  // the default as docs/run.md shows it ("required", "absent", ...)
  std::string_view bounds;        // the bounds as docs/run.md shows them
  std::string_view help;          // one sentence
  std::vector<std::string_view> choices;  // Key_type::choice: the spellings, in the order of the enum's values

  Scene_value (*get)(const Scene&);
  void (*set)(Scene&, const Scene_value&);
  // Checks the value against its bounds (each bound one message, through
  // core/validate.h); null: no bound beyond its type (and its choices).
  void (*check)(const Scene&, const Key_name&) = nullptr;
  // Empty if the key applies to this scene, else why not ("distribution = \"mono\""):
  // a key that does not apply must not be given, and is not written. Null: always applies.
  std::string (*not_used)(const Scene&) = nullptr;
  bool (*required)(const Scene&) = nullptr;  // null: optional
  bool (*written)(const Scene&) = nullptr;   // null: written whenever it applies
  void (*absent)(Scene&) = nullptr;          // sets the default when it depends on other keys
  std::string_view alias_of{};               // another spelling of this key ("container.aperture")
  std::string_view none_text{};              // written for an empty array ("0.0": no aperture)

  std::string dotted() const { return std::string(section) + "." + std::string(name); }
};

struct Scene_section {
  std::string_view name;
  bool required;  // a scene without the table is refused
  // Optional tables whose presence is a choice of the scene ([analysis], [structure]):
  // whether the scene has it, and making it. Null: the table always exists (defaults).
  bool (*present)(const Scene&) = nullptr;
  void (*create)(Scene&) = nullptr;
};

// The tables and the keys, in the order of scene.toml.
const std::vector<Scene_section>& scene_sections();
const std::vector<Scene_key>& scene_keys();
const Scene_key* find_scene_key(std::string_view section, std::string_view name);

// The key table of docs/run.md, generated from the schema (Markdown).
std::string scene_keys_markdown();

}  // namespace silo::study
