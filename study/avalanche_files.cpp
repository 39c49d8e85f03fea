#include "study/avalanche_files.h"

#include <cerrno>
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "analysis/packing_fraction.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/csv.h"
#include "core/io/packing_io.h"

namespace silo::study {

namespace fs = std::filesystem;

std::string state_file_name(std::size_t clog) {
  char name[48];
  std::snprintf(name, sizeof name, "state_%04zu.packing", clog);
  return name;
}

Sequence_options checked_sequence_options(const Avalanche_settings& a, const Packing& packing,
                                          const Deposition_options& engine, Parameter_style style) {
  const auto name = [style](std::string_view field) { return parameter_name(field, style); };
  Sequence_options o;
  o.deposition = engine;
  o.deposition.seed = a.seed;
  o.seed = a.seed;
  o.unclog.kind = parse_unclog_kind(a.unclog, name("unclog"));
  o.unclog.amplitude = a.amplitude;
  if (a.radius) {
    if (o.unclog.kind != Unclog_kind::local)
      throw Error(name("unclog_radius") + " = " + format_number(*a.radius) + " applies to " + name("unclog") +
                  " local only");
    o.unclog.radius = require_positive(*a.radius, name("unclog_radius"));
  }
  o.unclog.mc_sweeps = static_cast<int>(require_non_negative_count(a.sweeps, name("unclog_sweeps")));
  validate_unclog_options(o.unclog, style);
  o.max_clogs = require_count(a.max_avalanches, name("max_avalanches"));
  o.max_attempts = static_cast<int>(require_count(a.max_attempts, name("max_attempts")));
  o.aperture = require_aperture(a.aperture, packing.container.width, name("aperture"));
  return o;
}

void require_fresh_sequence_folder(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error(name + " = " + dir.string() + " is not a folder");
  if (fs::is_directory(dir, ec)) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string f = entry.path().filename().string();
      if (f == "avalanches.csv" || f == "sequence.json" || (f.rfind("state_", 0) == 0 && entry.path().extension() == ".packing"))
        throw Error(name + " = " + dir.string() + " already holds a sequence (" + f + "); choose a new folder");
    }
    return;
  }
  fs::create_directories(dir);
}

Avalanche_sequence run_avalanche_rows(Packing& p, const Avalanche_run& run,
                                      const std::function<void(const Avalanche_row&, const Packing&)>& row_done) {
  Avalanche_sequence seq;
  seq.initial = p.size();
  double height_before = silo::bed_height(p);
  std::size_t clogs = 0;
  const Sequence_result result = run_avalanche_sequence(p, run.options, [&](const Avalanche& a, const Packing& now) {
    Avalanche_row row;
    row.avalanche = a;
    row.bed_height = height_before;
    if (a.clogged) {
      row.clogs = ++clogs;
      row.arch = analysis::blocking_arch_geometry(now);
      if (run.save_states) row.state_file = state_file_name(clogs);
    } else {
      row.clogs = clogs;
    }
    height_before = silo::bed_height(now);
    seq.rows.push_back(row);
    if (row_done) row_done(seq.rows.back(), now);
  });
  seq.end = result.end;
  return seq;
}

Avalanche_sequence run_avalanche_folder(Packing& p, const Avalanche_run& run, const fs::path& dir,
                                        const std::function<void(const Avalanche_row&)>& row_done) {
  const std::size_t initial = p.size();
  std::size_t removed = 0;
  Avalanche_sequence seq = run_avalanche_rows(p, run, [&](const Avalanche_row& row, const Packing& now) {
    removed += row.avalanche.size;
    if (!row.state_file.empty()) {
      Packing state = now;
      state.set_meta("avalanche", std::to_string(row.avalanche.index));
      state.set_meta("clog", std::to_string(row.clogs));
      state.set_meta("initial", std::to_string(initial));
      state.set_meta("removed_total", std::to_string(removed));
      state.set_meta("unclog", to_string(run.options.unclog.kind));
      state.set_meta("unclog_amplitude", format_double(run.options.unclog.amplitude));
      state.set_meta("sequence_seed", std::to_string(run.options.seed));
      io::write_packing(dir / row.state_file, state);
    }
    if (row_done) row_done(row);
  });
  io::write_file_atomically(dir / "avalanches.csv", avalanches_csv(seq));
  io::write_file_atomically(dir / "sequence.json", sequence_json(seq, run).dump(2) + "\n");
  return seq;
}

const char* const avalanches_csv_header =
    "avalanche,size,clogged,arch_disks,arch_span,arch_max_angle,arch_height,unclog_attempts,unclog_removed,"
    "remaining,bed_height,sweeps,moves,mc_trials,mc_accepted";

namespace {

std::string number_or_empty(double v) { return std::isfinite(v) ? format_double(v) : std::string(); }

}  // namespace

std::string avalanches_csv(const Avalanche_sequence& seq) {
  std::ostringstream out;
  out << avalanches_csv_header << "\n";
  for (const Avalanche_row& row : seq.rows) {
    const Avalanche& a = row.avalanche;
    out << a.index << ',' << a.size << ',' << (a.clogged ? 1 : 0) << ',' << row.arch.disks << ','
        << number_or_empty(row.arch.span) << ',' << number_or_empty(row.arch.max_angle) << ','
        << number_or_empty(row.arch.height) << ',' << a.attempts << ',' << a.unclog_removed << ',' << a.remaining
        << ',' << format_double(row.bed_height) << ',' << a.flow.sweeps << ',' << a.flow.total_moves() << ','
        << a.mc_trials << ',' << a.mc_accepted << "\n";
  }
  return out.str();
}

namespace {

template <class T>
T parse_integer(const std::string& s, const std::string& where) {
  T v{};
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) throw Error(where + ": '" + s + "' is not an integer");
  return v;
}

double parse_number(const std::string& s, const std::string& where) {
  if (s.empty()) return NAN;
  double v = 0;
  if (!io::parse_double(s, v) || !std::isfinite(v))
    throw Error(where + ": '" + s + "' is not a finite number");
  return v;
}

}  // namespace

std::vector<Avalanche_row> read_avalanches_csv(const fs::path& file) {
  std::istringstream in(io::read_file(file));  // checked against the folder's record on resume
  std::string line;
  if (!std::getline(in, line) || line != avalanches_csv_header)
    throw Error(file.string() + ":1: not an avalanches.csv header (expected " + avalanches_csv_header + ")");
  std::vector<Avalanche_row> rows;
  std::size_t number = 1, clogs = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::string where = file.string() + ":" + std::to_string(number);
    const auto f = io::split_csv_line(line);
    if (f.size() != 15) throw Error(where + ": " + std::to_string(f.size()) + " fields, expected 15");
    Avalanche_row row;
    Avalanche& a = row.avalanche;
    a.index = parse_integer<std::size_t>(f[0], where);
    a.size = parse_integer<std::size_t>(f[1], where);
    a.clogged = parse_integer<int>(f[2], where) != 0;
    row.arch.disks = parse_integer<std::size_t>(f[3], where);
    row.arch.span = parse_number(f[4], where);
    row.arch.max_angle = parse_number(f[5], where);
    row.arch.height = parse_number(f[6], where);
    a.attempts = parse_integer<int>(f[7], where);
    a.unclog_removed = parse_integer<std::size_t>(f[8], where);
    a.remaining = parse_integer<std::size_t>(f[9], where);
    row.bed_height = parse_number(f[10], where);
    a.flow.sweeps = parse_integer<std::int64_t>(f[11], where);
    a.flow.moves = parse_integer<std::int64_t>(f[12], where);
    a.mc_trials = parse_integer<std::int64_t>(f[13], where);
    a.mc_accepted = parse_integer<std::int64_t>(f[14], where);
    if (a.clogged) ++clogs;
    row.clogs = clogs;
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json sequence_json(const Avalanche_sequence& seq, const Avalanche_run& run) {
  const Sequence_options& o = run.options;
  nlohmann::json j;
  j["in"] = run.source;
  j["aperture"] = o.aperture;
  j["unclog"] = to_string(o.unclog.kind);
  j["unclog_amplitude"] = o.unclog.amplitude;
  j["unclog_radius"] =
      o.unclog.kind == Unclog_kind::local ? nlohmann::json(unclog_radius(o.unclog, o.aperture)) : nlohmann::json();
  j["unclog_sweeps"] = o.unclog.mc_sweeps;
  j["max_avalanches"] = o.max_clogs;
  j["seed"] = o.seed;
  j["initial"] = seq.initial;
  std::size_t removed = 0, clogs = 0;
  for (const auto& row : seq.rows) {
    removed += row.avalanche.size;
    clogs += row.avalanche.clogged ? 1 : 0;
  }
  j["avalanches"] = seq.rows.size();
  j["clogs"] = clogs;
  j["removed_total"] = removed;
  j["remaining"] = seq.initial - removed;
  j["end"] = to_string(seq.end);
  j["statistics"] = statistics_json(analysis::sequence_statistics(sequence_sample(seq.rows), o.seed));
  j["arches"] = arches_json(analysis::arch_distributions(clog_records(seq.rows)));
  return j;
}

analysis::Sequence_sample sequence_sample(const std::vector<Avalanche_row>& rows) {
  analysis::Sequence_sample sample;
  for (const Avalanche_row& row : rows) {
    if (row.avalanche.index < 2) continue;  // the opening under the deposit
    if (row.avalanche.clogged)
      sample.sizes.push_back(static_cast<double>(row.avalanche.size));
    else
      sample.censored += static_cast<double>(row.avalanche.size);
  }
  return sample;
}

std::vector<analysis::Clog_record> clog_records(const std::vector<Avalanche_row>& rows) {
  std::vector<analysis::Clog_record> clogs;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (!rows[k].avalanche.clogged) continue;
    analysis::Clog_record c;
    c.arch = rows[k].arch;
    if (k + 1 < rows.size()) {
      const Avalanche& next = rows[k + 1].avalanche;
      if (next.clogged) c.next_size = static_cast<double>(next.size);
      c.next_attempts = next.attempts;
    }
    clogs.push_back(c);
  }
  return clogs;
}

void Sequence_pool::add(const std::vector<Avalanche_row>& rows) {
  const analysis::Sequence_sample s = sequence_sample(rows);
  sample.sizes.insert(sample.sizes.end(), s.sizes.begin(), s.sizes.end());
  sample.censored += s.censored;
  const auto c = clog_records(rows);
  clogs.insert(clogs.end(), c.begin(), c.end());
}

nlohmann::json statistics_json(const analysis::Sequence_statistics& s) {
  nlohmann::json j;
  j["clogs"] = s.clogs;
  j["mean_size"] = s.mean_size;
  j["sem"] = s.sem;
  j["sem_naive"] = s.sem_naive;
  j["g"] = s.g;
  j["n_eff"] = s.n_eff;
  j["exp_rate"] = s.exp_rate;
  j["exp_rate_error"] = s.exp_rate_error;
  j["tail_from"] = s.tail_from;
  j["tail_n"] = s.tail_n;
  j["tail_cv"] = s.tail_cv;
  j["ks_d"] = s.ks_d;
  j["ks_p"] = s.ks_p;
  j["ks_bootstrap"] = s.ks_bootstrap;
  j["clog_probability_per_disk"] = s.clog_probability_per_disk;
  j["clog_probability_error"] = s.clog_probability_error;
  j["mean_size_censored"] = s.mean_size_censored;
  j["mean_size_censored_error"] = s.mean_size_censored_error;
  return j;
}

namespace {

nlohmann::json histogram_json(const analysis::Bin_histogram& h) {
  return {{"from", h.from}, {"bin_width", h.bin_width}, {"counts", h.counts}};
}

nlohmann::json mean_sem_json(const analysis::Mean_sem& m) {
  return {{"n", m.n}, {"mean", m.mean}, {"sem", m.sem}};
}

}  // namespace

nlohmann::json arches_json(const analysis::Arch_distributions& a) {
  nlohmann::json j;
  j["clogs"] = a.clogs;
  j["without_arch"] = a.without_arch;
  j["size_counts"] = a.size_counts;
  j["span"] = histogram_json(a.span);
  j["max_angle"] = histogram_json(a.max_angle);
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& b : a.by_angle)
    bins.push_back({{"lo", b.lo},
                    {"hi", b.hi},
                    {"arches", b.arches},
                    {"next_size", mean_sem_json(b.next_size)},
                    {"next_attempts", mean_sem_json(b.next_attempts)}});
  j["by_max_angle"] = bins;
  j["angle_next_size_correlation"] = a.angle_next_size_correlation;
  return j;
}

namespace {

nlohmann::json model_json(const analysis::Model_fit& f) {
  nlohmann::json j;
  j["converged"] = f.converged;
  for (const auto& p : f.parameters) j[p.name] = {{"value", p.value}, {"error", p.error}};
  j["chi2"] = f.chi2;
  j["points"] = f.points;
  j["dof"] = f.dof;
  j["aic"] = f.aic;
  if (f.model == "power_law") {
    j["runaway"] = f.runaway;
    j["limit_rate"] = f.limit_rate;
  }
  return j;
}

}  // namespace

nlohmann::json clogging_fit_json(const analysis::Clogging_fit& f) {
  nlohmann::json j;
  j["power_law"] = model_json(f.power_law);
  j["exponential"] = model_json(f.exponential);
  j["preferred"] = f.preferred.empty() ? nlohmann::json() : nlohmann::json(f.preferred);
  j["delta_aic"] = f.delta_aic;
  j["relative_likelihood"] = f.relative_likelihood;
  return j;
}

nlohmann::json avalanche_statistics_json(const std::vector<fs::path>& folders, std::size_t bootstrap,
                                         std::uint64_t seed) {
  struct Pool {
    double aperture;
    std::vector<std::string> folders;
    Sequence_pool pooled;
  };
  std::vector<Pool> pools;
  for (const fs::path& dir : folders) {
    const fs::path summary = dir / "sequence.json";
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(io::read_file(summary));
    } catch (const nlohmann::json::exception& e) {
      throw Error(summary.string() + ": not a sequence summary (" + e.what() + ")");
    }
    if (!j.contains("aperture") || !j["aperture"].is_number())
      throw Error(summary.string() + ": no aperture");
    const double d = j["aperture"].get<double>();
    const auto rows = read_avalanches_csv(dir / "avalanches.csv");
    auto it = std::find_if(pools.begin(), pools.end(), [d](const Pool& p) { return p.aperture == d; });
    if (it == pools.end()) it = pools.insert(pools.end(), Pool{d, {}, {}});
    it->folders.push_back(dir.string());
    it->pooled.add(rows);
  }
  std::sort(pools.begin(), pools.end(), [](const Pool& a, const Pool& b) { return a.aperture < b.aperture; });
  nlohmann::json out;
  nlohmann::json per = nlohmann::json::array();
  std::vector<double> d, mean, sem, mean_c, sem_c;
  for (const Pool& p : pools) {
    const analysis::Sequence_statistics st = analysis::sequence_statistics(p.pooled.sample, seed, bootstrap);
    nlohmann::json j;
    j["aperture"] = p.aperture;
    j["folders"] = p.folders;
    j["sequence"] = statistics_json(st);
    j["arches"] = arches_json(analysis::arch_distributions(p.pooled.clogs));
    per.push_back(j);
    d.push_back(p.aperture);
    mean.push_back(st.mean_size);
    sem.push_back(st.sem);
    mean_c.push_back(st.mean_size_censored);
    sem_c.push_back(st.mean_size_censored_error);
  }
  out["apertures"] = per;
  out["clogging_fit"] = clogging_fit_json(analysis::fit_clogging(d, mean, sem));
  out["clogging_fit_censored"] = clogging_fit_json(analysis::fit_clogging(d, mean_c, sem_c));
  return out;
}

}  // namespace silo::study
