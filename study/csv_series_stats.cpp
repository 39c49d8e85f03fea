// The report of `silo stats` (see csv_series_stats.h).
#include "study/csv_series_stats.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>
#include <stdexcept>

#include "analysis/statistics.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/csv.h"
#include "core/io/packing_io.h"
#include "study/command_json.h"

namespace silo::study {

namespace {

constexpr std::size_t min_values = 10;

struct Selection {
  std::string column;
  double value = 0;
  std::size_t index = 0;
};

Selection parse_selection(const std::string& text) {
  const auto eq = text.find('=');
  Selection s;
  if (eq == std::string::npos || eq == 0 || !io::parse_double(std::string_view(text).substr(eq + 1), s.value))
    throw Error("--select '" + text + "': expected COLUMN=NUMBER");
  s.column = text.substr(0, eq);
  return s;
}

struct Series {
  double replica = 0;                // the --replica-column value (0 without one)
  std::vector<double> values, taps;  // taps empty without a tap column
};

std::size_t column_index(const std::vector<std::string>& columns, const std::string& name, const std::string& file) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it != columns.end()) return static_cast<std::size_t>(it - columns.begin());
  std::string list;
  for (const auto& c : columns) list += (list.empty() ? "" : ", ") + c;
  throw Error(file + ": no column '" + name + "' (columns: " + list + ")");
}

// Header row (after any '#' comment lines), then one row per value; every row has the
// header's number of fields and a finite number in each column used.
// With --replica-column, one series per value of that column, in order of appearance.
std::vector<Series> read_series(const Csv_series_options& o) {
  std::istringstream in(io::read_file(o.input));
  std::string line;
  std::size_t line_no = 0;
  std::vector<Series> groups;
  std::vector<std::string> columns;
  bool header = false;
  std::size_t value_col = 0, tap_col = 0, replica_col = 0;
  bool has_tap = false;
  std::vector<Selection> selections;
  for (const auto& text : o.selections) selections.push_back(parse_selection(text));
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    const auto fields = io::split_csv_line(line);
    const std::string where = o.input + ":" + std::to_string(line_no);
    if (!header) {
      header = true;
      columns = fields;
      value_col = column_index(fields, o.column, o.input);
      const std::string tap_name = o.tap_column.empty() ? "tap" : o.tap_column;
      if (std::find(fields.begin(), fields.end(), tap_name) != fields.end()) {
        tap_col = column_index(fields, tap_name, o.input);
        has_tap = true;
      } else if (!o.tap_column.empty()) {
        column_index(fields, o.tap_column, o.input);  // throws, naming the columns
      }
      for (auto& sel : selections) sel.index = column_index(fields, sel.column, o.input);
      if (!o.replica_column.empty()) replica_col = column_index(fields, o.replica_column, o.input);
      continue;
    }
    if (fields.size() != columns.size())
      throw Error(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                  std::to_string(columns.size()));
    const auto number = [&](std::size_t col) {
      double v = 0;
      if (!io::parse_double(fields[col], v) || !std::isfinite(v))
        throw Error(where + ": column '" + columns[col] + "': '" + fields[col] + "' is not a finite number");
      return v;
    };
    bool selected = true;
    for (const auto& sel : selections) selected = selected && number(sel.index) == sel.value;
    if (!selected) continue;
    const double replica = o.replica_column.empty() ? 0 : number(replica_col);
    auto group = std::find_if(groups.begin(), groups.end(), [&](const Series& g) { return g.replica == replica; });
    if (group == groups.end()) group = groups.insert(groups.end(), Series{replica, {}, {}});
    group->values.push_back(number(value_col));
    if (has_tap) group->taps.push_back(number(tap_col));
  }
  if (!header) throw Error(o.input + ": empty file (expected a header row)");
  if (groups.empty()) groups.emplace_back();
  for (const Series& g : groups)
    if (g.values.size() < min_values)
      throw Error(o.input + ": " + std::to_string(g.values.size()) + " values in column '" + o.column + "'" +
                  (o.replica_column.empty() ? "" : " for " + o.replica_column + " " + format_double(g.replica)) +
                  (selections.empty() ? "" : " after --select") + "; silo stats needs at least " +
                  std::to_string(min_values));
  return groups;
}

double tap_of(const Series& s, std::size_t i) { return s.taps.empty() ? static_cast<double>(i) : s.taps[i]; }

// The region of --from: the first row whose tap is at least TAP.
analysis::Series_options region_options(const Csv_series_options& o, const Series& s) {
  analysis::Series_options so;
  if (o.from.empty()) return so;
  double from = 0;
  if (!io::parse_double(o.from, from) || !std::isfinite(from)) throw Error("--from '" + o.from + "': not a number");
  std::size_t start = 0;
  while (start < s.values.size() && tap_of(s, start) < from) ++start;
  if (start + min_values > s.values.size())
    throw Error("--from " + o.from + ": leaves " + std::to_string(s.values.size() - start) + " values of " + o.input +
                "; silo stats needs at least " + std::to_string(min_values));
  so.region_start = start;
  return so;
}

// The fields of one analysed chain (those of docs/formats.md first).
nlohmann::json series_json(const analysis::Series_analysis& a, const Series& s, analysis::Verdict verdict,
                           std::size_t acf_lags) {
  nlohmann::json j;
  j["n"] = a.n;
  j["t0"] = tap_of(s, a.equilibration.t0);
  j["t0_index"] = a.equilibration.t0;
  j["region_start"] = tap_of(s, a.region_start);
  j["region_n"] = a.region.n;
  j["g"] = number_or_null(a.region.g);
  j["tau_int"] = number_or_null(a.region.g / 2);
  j["n_eff"] = number_or_null(a.region.n_eff);
  j["mean"] = number_or_null(a.region.mean);
  j["sem"] = number_or_null(a.region.sem);
  j["sem_corrected"] = number_or_null(a.region.sem_corrected);
  j["verdict"] = analysis::to_string(verdict);
  j["verdict_values"] = analysis::to_string(a.verdict);
  nlohmann::json changes = nlohmann::json::array();
  for (const auto& c : a.changes)
    changes.push_back({{"tap", tap_of(s, c.index)},
                       {"index", c.index},
                       {"mean_before", c.mean_before},
                       {"mean_after", c.mean_after},
                       {"p_value", number_or_null(c.p_value)}});
  j["change_points"] = std::move(changes);
  j["thirds_test"] = {
      {"tested", a.thirds.tested},
      {"means",
       {number_or_null(a.thirds.means[0]), number_or_null(a.thirds.means[1]), number_or_null(a.thirds.means[2])}},
      {"sem", number_or_null(a.thirds.sem)},
      {"chi2", number_or_null(a.thirds.chi2)},
      {"p_value", number_or_null(a.thirds.p_value)}};
  j["repeat_fraction"] = a.repeats;
  if (acf_lags > 0) {
    const auto rho = analysis::autocorrelation(std::span(s.values).subspan(a.region_start), acf_lags);
    nlohmann::json acf = nlohmann::json::array();
    for (double r : rho) acf.push_back(number_or_null(r));
    j["acf"] = std::move(acf);
  }
  return j;
}

}  // namespace

Csv_series_stats csv_series_stats(const Csv_series_options& o) {
  const std::vector<Series> groups = read_series(o);
  if (groups.size() > 1 && !o.deposits.empty())
    throw Error("--deposits: one chain's deposits; with --replica-column " + o.replica_column + " the file holds " +
                std::to_string(groups.size()) + " chains");
  std::unique_ptr<analysis::Cage_tracker> cages;
  if (!o.deposits.empty()) {
    cages = std::make_unique<analysis::Cage_tracker>();
    for (const auto& file : o.deposits) {
      const Packing p = io::read_packing(file);
      try {
        cages->add(p.x, p.y);
      } catch (const std::invalid_argument&) {
        throw Error(file + ": " + std::to_string(p.size()) + " disks, unlike the first deposit given");
      }
    }
  }
  std::vector<std::span<const double>> values, taps;
  std::vector<analysis::Series_options> options;
  for (const Series& g : groups) {
    values.emplace_back(g.values);
    taps.emplace_back(g.taps);
    options.push_back(region_options(o, g));
  }
  const analysis::Replica_analysis r = analysis::analyse_replicas(values, options, {cages.get()});
  const auto warnings = analysis::replica_warnings(r, o.input, o.column, taps, {cages.get()});

  nlohmann::json j;
  if (groups.size() == 1) {
    const auto& a = r.replicas.front();
    j = series_json(a, groups.front(), analysis::combined_verdict(a, cages.get()), o.acf_lags);
  } else {
    // Several replicas: the combined estimate first, each replica's analysis in "replicas".
    double t0 = 0;
    for (std::size_t k = 0; k < groups.size(); ++k)
      t0 = std::max(t0, tap_of(groups[k], r.replicas[k].equilibration.t0));
    j["n"] = r.n;
    j["t0"] = t0;
    j["g"] = number_or_null(r.g);
    j["n_eff"] = number_or_null(r.n_eff);
    j["mean"] = number_or_null(r.mean);
    j["sem"] = number_or_null(r.sem);
    j["sem_corrected"] = number_or_null(r.sem_corrected);
    j["verdict"] = analysis::to_string(r.verdict);
    j["sem_between"] = number_or_null(r.sem_between);
    j["rhat"] = number_or_null(r.rhat);
    j["replicas_agree"] = r.replicas_agree;
    j["heterogeneity"] = {{"q", number_or_null(r.heterogeneity.q)},
                          {"p_value", number_or_null(r.heterogeneity.p_value)},
                          {"i2", number_or_null(r.heterogeneity.i2)}};
    nlohmann::json list = nlohmann::json::array();
    for (std::size_t k = 0; k < groups.size(); ++k) {
      nlohmann::json e = series_json(r.replicas[k], groups[k], r.replicas[k].verdict, o.acf_lags);
      e[o.replica_column] = groups[k].replica;
      list.push_back(std::move(e));
    }
    j["replicas"] = std::move(list);
  }
  j["file"] = o.input;
  j["column"] = o.column;
  if (cages)
    j["positions"] = {{"deposits", cages->deposits()},
                      {"cage", cages->cage()},
                      {"max_escaped_fraction", number_or_null(cages->max_escaped_fraction())},
                      {"last_mean_displacement", number_or_null(cages->last_mean_displacement())},
                      {"frozen", cages->is_frozen()}};
  j["warnings"] = warnings;
  return {j.dump(), warnings};
}

}  // namespace silo::study
