#include "study/ensemble_folder.h"

#include <algorithm>
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "analysis/statistics.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/background_writer.h"
#include "core/io/folder_lock.h"
#include "core/io/packing_io.h"
#include "core/validate.h"
#include "study/labels.h"
#include "study/manifest.h"

namespace silo::study {

namespace fs = std::filesystem;
using nlohmann::json;

std::string chain_folder_name(const Chain_id& c) {
  return amplitude_stem(c.amplitude) + "_r" + std::to_string(c.replica);
}

std::string deposit_file_name(std::int64_t tap) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "deposit_%06" PRId64 ".csv", tap);
  return buf;
}

namespace {

constexpr const char* parameters_file = "ensemble.json";
constexpr const char* checkpoint_file = "checkpoint.csv";
constexpr const char* chain_phi_file = "phi_vs_tap.csv";
constexpr const char* chain_phi_header = "tap,phi_bulk,phi_global\n";

json parameters(const Ensemble_folder_options& o) {
  const Ensemble_protocol& p = o.protocol;
  const Deposition_options& d = p.deposition;
  json j;
  j["format"] = "silo-ensemble 1";
  j["amplitudes"] = o.amplitudes;
  j["replicas"] = o.replicas;
  j["equilibration_taps"] = p.equilibration_taps;
  j["production_taps"] = p.production_taps;
  j["save_every"] = p.save_every;
  j["checkpoint_every"] = p.checkpoint_every;
  j["mc_sweeps"] = p.mc_sweeps;
  j["bulk_margin"] = p.bulk_margin;
  j["seed"] = p.seed;
  j["delta"] = d.delta;
  j["index"] = geo::to_string(d.index);
  j["numeric"] = d.numeric == geo::Numeric_mode::filtered       ? "filtered"
                 : d.numeric == geo::Numeric_mode::plain_double ? "double"
                                                                : "extended";
  j["lazy_free_fall"] = d.lazy_free_fall;
  // The protocol options of docs/statistics.md, recorded only when used, so that
  // folders of the fixed schedule made before them still resume.
  if (p.equilibration != Ensemble_protocol::Equilibration::fixed) j["equilibration"] = "auto";
  if (p.store != Ensemble_protocol::Store::every) j["store"] = "decorrelated";
  if (p.target_sem > 0) j["target_sem"] = p.target_sem;
  j["start"] = o.start_description;
  if (!o.start.packing) {
    j["n"] = o.start.n;
    j["width"] = o.start.container.width;
    j["periodic"] = o.start.container.periodic;
    j["radius"] = o.start.radius;
    j["fill_fraction"] = o.start.fill_fraction;
    if (o.start.sizes) {
      const Filling_spec& z = *o.start.sizes;
      j["distribution"] = to_string(z.distribution);
      j["radius2"] = z.radius2;
      j["fraction2"] = z.fraction2;
      j["radius_min"] = z.radius_min;
      j["radius_max"] = z.radius_max;
      j["sigma"] = z.sigma;
    }
  }
  return j;
}

// Resumes only into a folder made with the same parameters.
void prepare_folder(const Ensemble_folder_options& o, const json& params) {
  const fs::path file = o.out / parameters_file;
  if (fs::exists(file)) {
    json old;
    try {
      old = json::parse(io::read_file(file));
    } catch (const json::exception& e) {
      throw Error(file.string() + ": not a valid ensemble parameter file: " + e.what());
    }
    for (auto it = params.begin(); it != params.end(); ++it)
      if (!old.contains(it.key()) || old[it.key()] != it.value())
        throw Error(o.out.string() + ": holds an ensemble with other parameters (key '" + it.key() + "' was " +
                    (old.contains(it.key()) ? old[it.key()].dump() : "missing") + ", now " + it.value().dump() +
                    "); use another --out folder");
    for (auto it = old.begin(); it != old.end(); ++it)
      if (!params.contains(it.key()))
        throw Error(o.out.string() + ": holds an ensemble with other parameters (key '" + it.key() + "' was " +
                    it.value().dump() + ", now missing); use another --out folder");
  } else {
    io::create_folder(o.out);
    io::write_file_atomically(file, params.dump(2) + "\n");
  }
}

std::string hex_state(const Rng::State& s) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "%016" PRIx64 ":%016" PRIx64 ":%016" PRIx64 ":%016" PRIx64, s[0], s[1], s[2], s[3]);
  return buf;
}

Rng::State parse_state(const std::string& text, const std::string& source) {
  Rng::State s{};
  unsigned long long w[4];
  char tail;
  if (text.size() != 67 ||
      std::sscanf(text.c_str(), "%16llx:%16llx:%16llx:%16llx%c", &w[0], &w[1], &w[2], &w[3], &tail) != 4)
    throw Error(source + ": rng state '" + text + "' is not 4 hex words");
  for (int k = 0; k < 4; ++k) s[static_cast<std::size_t>(k)] = w[k];
  if ((s[0] | s[1] | s[2] | s[3]) == 0) throw Error(source + ": rng state is all zero");
  return s;
}

// Appends the rows of records h[from..] to `out`.
void append_records(std::string& out, const std::vector<Tap_record>& h, std::size_t from) {
  for (std::size_t k = from; k < h.size(); ++k) {
    const Tap_record& r = h[k];
    out += std::to_string(r.tap);
    out += ',';
    out += format_double(r.phi_bulk);
    out += ',';
    out += format_double(r.phi_global);
    out += '\n';
  }
}

// A chain's phi_vs_tap.csv as its checkpoints rewrite it: the text of the records
// formatted so far is kept, and a checkpoint formats only the taps since the last one
// (a chain's history only grows; formatting it whole at every checkpoint was quadratic
// in the chain's length).
struct Records_text {
  std::string text;
  std::size_t rows = 0;
  const std::string& of(const std::vector<Tap_record>& h) {
    if (h.size() < rows || text.empty()) {
      text = chain_phi_header;
      rows = 0;
    }
    append_records(text, h, rows);
    rows = h.size();
    return text;
  }
};

// History of taps 0..taps_done from a chain's phi_vs_tap.csv (rows past the
// checkpoint, written just before a kill, are dropped).
std::vector<Tap_record> read_records(const fs::path& file, std::int64_t taps_done) {
  const Csv_table t = Csv_table::read(file);
  t.require_header({"tap", "phi_bulk", "phi_global"});
  std::vector<Tap_record> h;
  for (std::size_t i = 0; i < t.size() && static_cast<std::int64_t>(h.size()) <= taps_done; ++i) {
    const Tap_record r{t.integer(i, 0), t.number(i, 1), t.number(i, 2)};
    if (r.tap != static_cast<std::int64_t>(h.size()))
      throw Error(t.where(i) + ": tap " + t.text(i, 0) + " out of sequence");
    h.push_back(r);
  }
  if (static_cast<std::int64_t>(h.size()) != taps_done + 1)
    throw Error(file.string() + ": has " + std::to_string(h.size()) + " taps, the checkpoint needs " +
                std::to_string(taps_done + 1));
  return h;
}

void erase_meta(Packing& p, const std::string& key) {
  std::erase_if(p.metadata, [&](const auto& kv) { return kv.first == key; });
}

std::optional<Chain_state> read_checkpoint(const fs::path& dir, const Ensemble_protocol& protocol) {
  const fs::path file = dir / checkpoint_file;
  if (!fs::exists(file)) return std::nullopt;
  Chain_state s;
  s.packing = io::read_packing(file);
  const std::string taps = s.packing.meta("taps_done");
  const auto parsed = std::from_chars(taps.data(), taps.data() + taps.size(), s.taps_done);
  if (taps.empty() || parsed.ec != std::errc() || parsed.ptr != taps.data() + taps.size() || s.taps_done < 0)
    throw Error(file.string() + ": taps_done '" + taps + "' is not a tap count");
  s.rng = parse_state(s.packing.meta("rng"), file.string());
  erase_meta(s.packing, "taps_done");
  erase_meta(s.packing, "rng");
  s.history = read_records(dir / chain_phi_file, s.taps_done);
  if (s.packing.meta("production_start").empty()) {
    fixed_schedule_decisions(s, protocol);  // a checkpoint written before the decisions were recorded
    return s;
  }
  const auto tap_count = [&](const std::string& key, std::string_view text) {
    std::int64_t v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < 0)
      throw Error(file.string() + ": " + key + " '" + std::string(text) + "' is not a tap count");
    return v;
  };
  s.production_start = tap_count("production_start", s.packing.meta("production_start"));
  s.stats_start = tap_count("stats_start", s.packing.meta("stats_start"));
  s.next_store = tap_count("next_store", s.packing.meta("next_store"));
  s.ended = tap_count("ended", s.packing.meta("ended")) != 0;
  const std::string stored = s.packing.meta("stored");
  for (std::size_t pos = 0; pos < stored.size();) {
    const std::size_t end = std::min(stored.find(';', pos), stored.size());
    s.stored.push_back(tap_count("stored", std::string_view(stored).substr(pos, end - pos)));
    pos = end + 1;
  }
  for (const char* key : {"production_start", "stats_start", "next_store", "ended", "stored"})
    erase_meta(s.packing, key);
  return s;
}

void write_decisions(Packing& p, const Chain_state& s) {
  p.set_meta("production_start", std::to_string(s.production_start));
  p.set_meta("stats_start", std::to_string(s.stats_start));
  p.set_meta("next_store", std::to_string(s.next_store));
  p.set_meta("ended", s.ended ? "1" : "0");
  std::string stored;
  for (const std::int64_t t : s.stored) stored += (stored.empty() ? "" : ";") + std::to_string(t);
  p.set_meta("stored", stored);
}

bool contains(const std::vector<std::int64_t>& sorted, std::int64_t t) {
  return std::binary_search(sorted.begin(), sorted.end(), t);
}

}  // namespace

namespace {

std::vector<Chain_id> validate_options(const Ensemble_folder_options& o, const Run_control& control) {
  o.protocol.validate();
  if (o.amplitudes.empty()) throw Error("no amplitude given");
  require_replicas(o.replicas, "replicas");
  for (std::size_t a = 0; a < o.amplitudes.size(); ++a) {
    require_amplitude(o.amplitudes[a], "amplitude");
    for (std::size_t b = 0; b < a; ++b)
      if (o.amplitudes[b] == o.amplitudes[a])
        throw Error("amplitude " + format_double(o.amplitudes[a]) + " is given twice");
  }
  require_thread_count(control.threads, "threads");
  const std::vector<Chain_id> chains = ensemble_chains(o.amplitudes, o.replicas);
  for (const std::size_t k : o.chains)
    if (k >= chains.size())
      throw Error("chain " + std::to_string(k) + " does not exist (the ensemble has " + std::to_string(chains.size()) +
                  ")");
  return chains;
}

}  // namespace

std::int64_t prepare_ensemble_folder(const Ensemble_folder_options& o, const Run_control& control) {
  Ensemble_folder_options all = o;
  all.chains.clear();
  const std::vector<Chain_id> chains = validate_options(all, control);
  prepare_folder(all, parameters(all));
  io::remove_stale_temporaries(all.out);
  std::int64_t taps = 0;
  for (const Chain_id& c : chains)
    if (const auto s = read_checkpoint(all.out / chain_folder_name(c), all.protocol)) taps += s->taps_done;
  return taps;
}

Chain_state finished_chain_state(const Ensemble_folder_options& o, const Chain_id& chain) {
  const fs::path dir = o.out / chain_folder_name(chain);
  std::optional<Chain_state> s = read_checkpoint(dir, o.protocol);
  if (!s || !s->ended) throw Error(dir.string() + ": the chain has not finished");
  return std::move(*s);
}

Ensemble_folder_result run_ensemble_folder(const Ensemble_folder_options& o, const Run_control& control) {
  const std::vector<Chain_id> chains = validate_options(o, control);
  const io::Folder_record record(o.out, io::Folder_record::Mode::own);  // shared with a study's or a lock's
  std::vector<Chain_id> selected;
  for (const std::size_t k : o.chains) selected.push_back(chains[k]);
  if (o.chains.empty()) selected = chains;
  prepare_folder(o, parameters(o));
  // Other processes may be writing the other chains' folders: only a call that
  // runs every chain cleans the whole folder.
  if (o.chains.empty())
    io::remove_stale_temporaries(o.out);
  else
    for (const Chain_id& c : selected) io::remove_stale_temporaries(o.out / chain_folder_name(c));

  std::vector<Chain_state> last(chains.size());  // last checkpoint of each chain (own slot per chain)
  std::int64_t already = 0;
  std::vector<std::optional<Chain_state>> resumed(chains.size());
  std::vector<bool> is_selected(chains.size(), false);
  for (const Chain_id& c : selected) is_selected[c.index] = true;
  for (const Chain_id& c : chains) {
    if (is_selected[c.index]) {
      resumed[c.index] = read_checkpoint(o.out / chain_folder_name(c), o.protocol);
      continue;
    }
    // Another call's chain: its checkpoint only says whether the ensemble is complete. One that
    // cannot be read (damaged) counts as unfinished, and the call
    // that runs that chain reports it.
    try {
      resumed[c.index] = read_checkpoint(o.out / chain_folder_name(c), o.protocol);
    } catch (const Error&) {
      resumed[c.index].reset();
    }
  }
  for (const Chain_id& c : selected)
    if (resumed[c.index]) already += resumed[c.index]->taps_done;
  const std::int64_t total = static_cast<std::int64_t>(selected.size()) * o.protocol.total_taps();

  Progress_task bar(control, "ensemble", "taps", static_cast<double>(total - already));
  std::atomic<std::int64_t> taps_here{0};

  Chain_callbacks cb;
  cb.tap_done = [&](const Chain_id&, const Tap_record&) {
    bar.advance(static_cast<double>(++taps_here));
  };
  // The chains' files are written (and synced) in order on the writer's thread while
  // the chains tap on; every one is in place when this call returns.
  io::Background_writer writer;
  std::vector<Records_text> records(chains.size());  // own slot per chain
  cb.deposit_stored = [&](const Chain_id& c, const Packing& p, const Tap_record& r) {
    writer.write(o.out / chain_folder_name(c) / deposit_file_name(r.tap), io::format_packing(p));
  };
  cb.checkpoint = [&](const Chain_id& c, const Chain_state& s) {
    const fs::path dir = o.out / chain_folder_name(c);
    io::create_folder(dir);
    // The records first, the checkpoint last: the checkpoint is the commit point.
    writer.write(dir / chain_phi_file, records[c.index].of(s.history));
    Packing p = s.packing;
    p.set_meta("taps_done", std::to_string(s.taps_done));
    p.set_meta("rng", hex_state(s.rng));
    write_decisions(p, s);
    writer.write(dir / checkpoint_file, io::format_packing(p));
    last[c.index] = s;
  };
  if (control.stop) cb.stop_requested = [&control] { return control.stop_requested(); };

  // Chains this call does not run count as finished if their checkpoint says so.
  std::vector<bool> finished(chains.size(), false);
  for (const Chain_id& c : chains)
    if (resumed[c.index]) {
      last[c.index] = *resumed[c.index];
      finished[c.index] = resumed[c.index]->ended;
    }
  auto resume = [&](const Chain_id& c) -> std::optional<Chain_state> { return std::move(resumed[c.index]); };
  const std::vector<Chain_status> status =
      run_ensemble(selected, o.protocol, o.start, resume, cb, control.threads, o.stop_after_taps);
  writer.flush();  // a failed write fails the call (a failed chain's error came first)
  for (std::size_t k = 0; k < selected.size(); ++k) finished[selected[k].index] = status[k] == Chain_status::finished;

  Ensemble_folder_result result;
  result.taps_this_run = taps_here.load();
  result.complete = true;
  for (const bool f : finished) result.complete = result.complete && f;
  for (const Chain_id& c : chains) {
    Chain_summary sum;
    sum.chain = c;
    const Chain_state& s = last[c.index];
    sum.taps_done = s.taps_done;
    std::vector<double> bulk, global;
    sum.production_start = s.production_start;
    for (const Tap_record& r : s.history)
      if (contains(s.stored, r.tap)) {
        bulk.push_back(r.phi_bulk);
        global.push_back(r.phi_global);
      }
    sum.deposits = static_cast<std::int64_t>(bulk.size());
    const auto b = analysis::mean_sem(bulk), g = analysis::mean_sem(global);
    sum.phi_bulk_mean = b.mean;
    sum.phi_bulk_sem = b.sem;
    sum.phi_global_mean = g.mean;
    sum.phi_global_sem = g.sem;
    result.chains.push_back(sum);
  }
  if (!result.complete) {
    bar.finish("(stopped)");
    return result;
  }
  std::string manifest = "amplitude,replica,tap,file,phi_bulk,phi_global,seed\n";
  std::string phi = "amplitude,replica,tap,phi_bulk,phi_global\n";
  std::string schedule = "amplitude,replica,taps,production_start,stats_start,stored\n";
  const std::string seed = std::to_string(o.protocol.seed);
  for (const Chain_id& c : chains) {
    const std::string a = format_double(c.amplitude), rep = std::to_string(c.replica);
    const Chain_state& s = last[c.index];
    schedule += a + "," + rep + "," + std::to_string(s.taps_done) + "," + std::to_string(s.production_start) + "," +
                std::to_string(s.stats_start) + "," + std::to_string(s.stored.size()) + "\n";
    for (const Tap_record& r : s.history) {
      const std::string values = format_double(r.phi_bulk) + "," + format_double(r.phi_global);
      phi += a + "," + rep + "," + std::to_string(r.tap) + "," + values + "\n";
      if (contains(s.stored, r.tap))
        manifest += a + "," + rep + "," + std::to_string(r.tap) + "," + chain_folder_name(c) + "/" +
                    deposit_file_name(r.tap) + "," + values + "," + seed + "\n";
    }
  }
  io::write_file_atomically(o.out / "phi_vs_tap.csv", phi);
  io::write_file_atomically(o.out / "chains.csv", schedule);
  io::write_file_atomically(o.out / "manifest.csv", manifest);
  bar.finish();
  return result;
}

}  // namespace silo::study
