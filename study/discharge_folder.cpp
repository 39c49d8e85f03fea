#include "study/discharge_folder.h"

#include <atomic>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>

#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/background_writer.h"
#include "core/io/folder_lock.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"
#include "core/parallel.h"
#include "study/commands.h"
#include "study/manifest.h"

namespace silo::study {

namespace {

bool parse_size(const std::string& s, std::size_t& out) {
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && res.ec == std::errc() && res.ptr == s.data() + s.size();
}

const char* numeric_name(geo::Numeric_mode m) {
  return m == geo::Numeric_mode::filtered ? "filtered" : m == geo::Numeric_mode::plain_double ? "double" : "extended";
}

// What the result of discharge `index` depends on besides the engine's fixed
// rules, as header keys of its output: a resume must find the same values.
std::vector<std::pair<std::string, std::string>> inputs_of(const std::string& deposit_text,
                                                           const Ensemble_discharge_options& options,
                                                           std::size_t index) {
  return {{"discharge_source", io::content_hash(deposit_text)},
          {"discharge_base_seed", std::to_string(options.seed)},
          {"discharge_index", std::to_string(index)},
          {"discharge_delta", format_double(options.engine.delta)},
          {"discharge_numeric", numeric_name(options.engine.numeric)}};
}

// What each key means to a user, for the message naming the difference.
std::string described(const std::string& key) {
  if (key == "discharge_source") return "the deposit file's content (hash)";
  if (key == "discharge_base_seed") return "the seed";
  if (key == "discharge_index") return "the deposit's position in the list";
  if (key == "discharge_delta") return "delta";
  if (key == "discharge_numeric") return "the numeric mode";
  return key;
}

// Row of a discharge already on disk, from its header; refuses an output made
// from other inputs, naming what differs.
Discharge_record read_back(const std::filesystem::path& output, const std::string& deposit_file, double aperture,
                           const std::vector<std::pair<std::string, std::string>>& inputs,
                           const Ensemble_discharge_options& options, std::size_t index) {
  const Packing p = io::read_packing(output);
  Discharge_record rec;
  rec.deposit_file = deposit_file;
  rec.aperture = p.container.aperture;
  rec.remaining = p.size();
  rec.output_file = output.filename().string();
  rec.resumed = true;
  const std::string removed = p.meta("removed"), clogged = p.meta("clogged");
  if (!parse_size(removed, rec.removed) || (clogged != "0" && clogged != "1"))
    throw Error(output.string() + ": existing output lacks valid removed=/clogged= header keys (not a discharge?)");
  rec.clogged = clogged == "1";
  if (rec.aperture != aperture)
    throw Error(output.string() + ": existing output has aperture=" + format_double(rec.aperture) +
                ", not the requested " + format_double(aperture));
  for (const auto& [key, value] : inputs) {
    const std::string was = p.meta(key);
    if (was != value)
      throw Error(output.string() + ": existing output was made with other inputs: " + described(key) + " was " +
                  (was.empty() ? "not recorded" : "'" + excerpt(was) + "'") + ", now '" + value + "' (key " + key +
                  "); remove the output folder or choose another --out");
  }
  if (options.on_read_back) options.on_read_back(index, p);
  return rec;
}

// `file` as the manifest in `dir` names it: relative to that folder when both
// are on one tree, so the manifest does not depend on how --out was typed.
std::string relative_to(const std::filesystem::path& file, const std::filesystem::path& dir) {
  std::error_code ec;
  const auto f = std::filesystem::weakly_canonical(std::filesystem::absolute(file, ec), ec);
  const auto d = std::filesystem::weakly_canonical(std::filesystem::absolute(dir, ec), ec);
  if (ec) return file.string();
  const auto rel = f.lexically_relative(d);
  return rel.empty() ? f.string() : rel.string();
}

}  // namespace

void record_discharge(Packing& discharged, const Discharge_result& result, std::uint64_t seed) {
  erase_tap_chain(discharged);  // an open silo cannot be tapped: the chain ends here
  discharged.set_meta("removed", std::to_string(result.avalanche()));
  discharged.set_meta("clogged", result.clogged ? "1" : "0");
  discharged.set_meta("initial", std::to_string(result.initial));
  discharged.set_meta("discharge_seed", std::to_string(seed));
  // Ids (in the deposit) of the disks that left, in order of leaving: the viewer matches the
  // survivors with the deposit's disks through them (viewer::match_disks).
  std::string removed_ids;
  for (const int id : result.removed) removed_ids += (removed_ids.empty() ? "" : ",") + std::to_string(id);
  discharged.set_meta("removed_ids", removed_ids);
}

std::string discharge_output_name(const std::filesystem::path& deposit, double aperture) {
  return deposit.stem().string() + ".discharge-D" + format_double(aperture) + ".packing";
}

std::string discharge_manifest_name(double aperture) { return "discharge-D" + format_double(aperture) + ".csv"; }

std::vector<std::string> discharge_output_names(const std::vector<std::filesystem::path>& deposits, double aperture) {
  std::vector<std::string> names;
  std::map<std::string, std::size_t> seen;
  bool unique = true;
  for (const auto& d : deposits) {
    if (d.string().find_first_of(",\n\r") != std::string::npos)
      throw Error(d.string() + ": a deposit path with a comma or line break cannot be listed in the manifest CSV");
    names.push_back(discharge_output_name(d, aperture));
    unique = seen.emplace(names.back(), names.size() - 1).second && unique;
  }
  if (unique) return names;
  seen.clear();
  for (std::size_t k = 0; k < deposits.size(); ++k) {
    const std::string folder = deposits[k].parent_path().filename().string();
    if (!folder.empty()) names[k] = folder + "_" + names[k];
    const auto [it, fresh] = seen.emplace(names[k], k);
    if (!fresh)
      throw Error(deposits[k].string() + ": same file name as " + deposits[it->second].string() +
                  " (outputs would collide)");
  }
  return names;
}

Discharge_record discharge_one(const std::filesystem::path& deposit, const std::filesystem::path& out_dir,
                               const std::string& output_name, const Ensemble_discharge_options& options,
                               std::size_t index) {
  const io::Folder_record record(out_dir, io::Folder_record::Mode::own);  // shared with a study's or a lock's
  const std::string source = deposit.string();
  const std::string listed = relative_to(deposit, out_dir);
  const std::filesystem::path output = out_dir / output_name;
  const std::string text = io::read_file(deposit);
  const auto inputs = inputs_of(text, options, index);
  if (std::filesystem::exists(output)) return read_back(output, listed, options.aperture, inputs, options, index);
  Packing p = io::parse_packing(text, source);
  io::require_inside_and_disjoint(p, source);
  Deposition_options o = ensemble_discharge_options(options.engine, options.seed, index);
  o.stop = options.stop;
  Discharge_result res;
  try {
    res = discharge(p, options.aperture, o);
  } catch (const Error& e) {
    throw Error(source + ": " + e.what());
  }
  record_discharge(p, res, o.seed);
  for (const auto& [key, value] : inputs) p.set_meta(key, value);
  if (options.writer)
    options.writer->write(output, io::format_packing(p));
  else
    io::write_packing(output, p);
  return {listed, options.aperture, res.avalanche(), res.clogged, res.remaining(), output.filename().string(), false};
}

std::vector<Discharge_record> discharge_ensemble(const std::vector<std::filesystem::path>& deposits,
                                                 const std::filesystem::path& out_dir,
                                                 const Ensemble_discharge_options& options,
                                                 const Run_control& control) {
  const double aperture = options.aperture;
  if (!std::isfinite(aperture) || !(aperture > 0))
    throw Error("aperture " + format_double(aperture) + " must be a finite number > 0");
  const io::Folder_record record(out_dir, io::Folder_record::Mode::own);
  const std::vector<std::string> names = discharge_output_names(deposits, aperture);
  io::create_folder(out_dir);
  io::remove_stale_temporaries(out_dir);
  Ensemble_discharge_options opts = options;
  if (!opts.stop) opts.stop = control.stop;

  std::vector<Discharge_record> records(deposits.size());
  std::atomic<bool> skipped{false};
  std::size_t done = 0;
  Progress_task bar(control, options.task, "discharges", static_cast<double>(deposits.size()));
  run_jobs_in_parallel(deposits.size(), control.threads, [&](std::size_t k) {
    if (control.stop_requested()) {
      skipped = true;
      return;
    }
    try {
      records[k] = discharge_one(deposits[k], out_dir, names[k], opts, k);
    } catch (const Interrupted&) {
      skipped = true;  // stopped inside the discharge: nothing of it is kept
      return;
    }
#pragma omp critical(silo_discharge_progress)
    bar.advance(static_cast<double>(++done));
  });
  if (skipped) {
    bar.finish("(stopped)");
    throw Stopped("stopped; finished discharges are kept in " + out_dir.string() +
                  " (run the same command again to resume)");
  }
  std::size_t resumed = 0;
  for (const auto& r : records) resumed += r.resumed;
  bar.finish(resumed ? "(" + std::to_string(resumed) + " already done)" : "");
  io::write_file_atomically(out_dir / discharge_manifest_name(aperture), format_discharge_manifest(records));
  return records;
}

std::string format_discharge_manifest(const std::vector<Discharge_record>& records) {
  std::string out = "deposit_file,aperture,removed,clogged,remaining,output_file\n";
  for (const auto& r : records) {
    out += r.deposit_file + "," + format_double(r.aperture) + "," + std::to_string(r.removed) + "," +
           (r.clogged ? "1" : "0") + "," + std::to_string(r.remaining) + "," + r.output_file + "\n";
  }
  return out;
}

std::vector<Discharge_record> read_discharge_manifest(const std::filesystem::path& manifest) {
  const Csv_table t = Csv_table::read(manifest);
  t.require_header({"deposit_file", "aperture", "removed", "clogged", "remaining", "output_file"});
  std::vector<Discharge_record> records;
  for (std::size_t i = 0; i < t.size(); ++i)
    records.push_back({t.text(i, 0), t.number(i, 1), t.count(i, 2), t.flag(i, 3), t.count(i, 4), t.text(i, 5), false});
  return records;
}

std::vector<std::filesystem::path> read_deposit_list(const std::filesystem::path& manifest) {
  const Csv_table t = Csv_table::read(manifest);
  std::optional<std::size_t> column;
  for (const char* name : {"deposit_file", "file", "packing", "path"})
    if (!column) column = t.find_column(name);
  if (!column) throw Error(manifest.string() + ":1: no column deposit_file, file, packing or path in the header");
  const auto dir = manifest.parent_path();
  std::vector<std::filesystem::path> files;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t.text(i, *column).empty()) throw Error(t.where(i) + ": missing the file name");
    const std::filesystem::path p = t.text(i, *column);
    files.push_back(p.is_absolute() ? p : dir / p);
  }
  if (files.empty()) throw Error(manifest.string() + ": lists no deposits");
  return files;
}

}  // namespace silo::study
