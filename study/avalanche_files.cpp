#include "study/avalanche_files.h"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "analysis/packing_fraction.h"
#include "core/error.h"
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
      state.set_meta("unclog_amplitude", io::format_double(run.options.unclog.amplitude));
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

std::string number_or_empty(double v) { return std::isfinite(v) ? io::format_double(v) : std::string(); }

}  // namespace

std::string avalanches_csv(const Avalanche_sequence& seq) {
  std::ostringstream out;
  out << avalanches_csv_header << "\n";
  for (const Avalanche_row& row : seq.rows) {
    const Avalanche& a = row.avalanche;
    out << a.index << ',' << a.size << ',' << (a.clogged ? 1 : 0) << ',' << row.arch.disks << ','
        << number_or_empty(row.arch.span) << ',' << number_or_empty(row.arch.max_angle) << ','
        << number_or_empty(row.arch.height) << ',' << a.attempts << ',' << a.unclog_removed << ',' << a.remaining
        << ',' << io::format_double(row.bed_height) << ',' << a.flow.sweeps << ',' << a.flow.total_moves() << ','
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
  std::ifstream in(file);
  if (!in) throw File_error(file.string() + ": cannot be read", errno);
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
  return j;
}

}  // namespace silo::study
