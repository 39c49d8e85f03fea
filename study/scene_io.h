// Scene files (TOML, docs/formats.md section 5): loading with strict
// validation and writing back a complete, re-loadable scene. toml++ stays inside
// scene_io.cpp. Every error is one line naming the file and the key:
//   FILE:LINE: <TOML syntax error>
//   FILE: unknown key 'section.key'
//   FILE: missing key 'section.key'
//   FILE: key 'deposition.delta' must be a number (got string)
//   FILE: deposition.delta = -1 must be > 0
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "study/scene.h"
#include "study/sweep.h"

namespace silo::study {

// The one check of a whole scene, before any work: every value against the
// bounds of core/validate.h and the engine's own checks (the filling, the tap
// amplitudes, the sector openings of the analysis), so that a scene that loads
// runs to its end. Messages "SOURCE: section.key = VALUE must be ...". Throws
// silo::Error. parse_scene and load_scene call it (once, naming the keys as the
// text spells them); study_work_job calls it for a scene built or changed in code.
void validate_scene(const Scene& scene, const std::string& source);

// True if the scene holds exactly the values its validation passed: a scene from
// parse_scene or load_scene, unchanged since (Scene::validation).
bool scene_is_validated(const Scene& scene);

// Parses scene text; `source` names it in messages. Throws silo::Error.
Scene parse_scene(std::string_view text, const std::string& source);

// Reads and parses a scene file; an absent run.name defaults to the file's stem.
Scene load_scene(const std::filesystem::path& path);

// A scene with [[sweep]] tables (study/sweep.h): every table is `key = "section.name"`
// (a key of the schema; not run.name or run.threads) and a non-empty `values` array of
// distinct values; each point of their product is the scene without the tables, the
// point's values set, loaded and validated as parse_scene does, before anything runs.
// A point's error names it: "FILE (sweep point particles.sigma = 0.05): ...". A point's
// run.name is its label. A table may list `points` instead, inline tables setting several
// keys each (docs/run.md "Sweeps"). At most max_sweep_points points. nullopt: the text has no [[sweep]] tables (a plain scene).
constexpr std::size_t max_sweep_points = 10000;  // the most points a sweep may have
std::optional<Sweep> parse_sweep(std::string_view text, const std::string& source, const std::string& default_name);
std::optional<Sweep> load_sweep(const std::filesystem::path& path);

// A complete TOML scene with every key written out (defaults included), such that
// parse_scene(scene_to_toml(s), ...) == s. Used to record the effective scene of a run.
std::string scene_to_toml(const Scene& scene);

}  // namespace silo::study
