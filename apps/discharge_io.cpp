#include "apps/discharge_io.h"

#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/csv.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"
#include "core/parallel.h"

namespace silo::app {

namespace {

constexpr const char* manifest_columns = "deposit_file,aperture,removed,clogged,remaining,output_file";

using io::split_csv_line;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

bool parse_size(const std::string& s, std::size_t& out) {
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && res.ec == std::errc() && res.ptr == s.data() + s.size();
}

bool parse_number(const std::string& s, double& out) {
  const auto res = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && res.ec == std::errc() && res.ptr == s.data() + s.size();
}

// Row of a discharge already on disk, from its header.
Discharge_record read_back(const std::filesystem::path& output, const std::string& deposit_file, double aperture) {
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
    throw Error(output.string() + ": existing output has aperture=" + io::format_double(rec.aperture) +
                ", not the requested " + io::format_double(aperture));
  return rec;
}

}  // namespace

std::string discharge_output_name(const std::filesystem::path& deposit, double aperture) {
  return deposit.stem().string() + ".discharge-D" + io::format_double(aperture) + ".packing";
}

std::string discharge_manifest_name(double aperture) { return "discharge-D" + io::format_double(aperture) + ".csv"; }

std::vector<Discharge_record> discharge_ensemble(const std::vector<std::filesystem::path>& deposits,
                                                 const std::filesystem::path& out_dir,
                                                 const Ensemble_discharge_options& options) {
  const double aperture = options.aperture;
  if (!std::isfinite(aperture) || !(aperture > 0))
    throw Error("aperture " + io::format_double(aperture) + " must be a finite number > 0");
  std::map<std::string, std::string> owner;
  std::vector<std::filesystem::path> outputs;
  for (const auto& d : deposits) {
    if (d.string().find_first_of(",\n\r") != std::string::npos)
      throw Error(d.string() + ": a deposit path with a comma or line break cannot be listed in the manifest CSV");
    const std::string name = discharge_output_name(d, aperture);
    const auto [it, fresh] = owner.emplace(name, d.string());
    if (!fresh) throw Error(d.string() + ": same file name as " + it->second + " (outputs would collide)");
    outputs.push_back(out_dir / name);
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw Error(out_dir.string() + ": cannot create folder: " + ec.message());

  std::vector<Discharge_record> records(deposits.size());
  std::size_t done = 0;
  run_jobs_in_parallel(deposits.size(), options.threads, [&](std::size_t k) {
    const std::string source = deposits[k].string();
    if (std::filesystem::exists(outputs[k])) {
      records[k] = read_back(outputs[k], source, aperture);
    } else {
      Packing p = io::read_admissible_packing(deposits[k]);
      const Deposition_options o = ensemble_discharge_options(options.engine, options.seed, k);
      Discharge_result res;
      try {
        res = discharge(p, aperture, o);
      } catch (const Error& e) {
        throw Error(source + ": " + e.what());
      }
      record_discharge(p, res, o.seed);
      io::write_packing(outputs[k], p);
      records[k] = {source, aperture, res.avalanche(), res.clogged, res.remaining(), outputs[k].filename().string(),
                    false};
    }
#pragma omp critical(silo_discharge_progress)
    {
      ++done;
      if (options.progress) options.progress(done, deposits.size());
    }
  });
  io::write_file_atomically(out_dir / discharge_manifest_name(aperture), format_discharge_manifest(records));
  return records;
}

std::string format_discharge_manifest(const std::vector<Discharge_record>& records) {
  std::string out = std::string(manifest_columns) + "\n";
  for (const auto& r : records) {
    out += r.deposit_file + "," + io::format_double(r.aperture) + "," + std::to_string(r.removed) + "," +
           (r.clogged ? "1" : "0") + "," + std::to_string(r.remaining) + "," + r.output_file + "\n";
  }
  return out;
}

std::vector<Discharge_record> read_discharge_manifest(const std::filesystem::path& manifest) {
  const auto lines = lines_of(io::read_file(manifest));
  const std::string where = manifest.string();
  if (lines.empty() || lines[0] != manifest_columns)
    throw Error(where + ":1: expected the header '" + std::string(manifest_columns) + "'");
  std::vector<Discharge_record> records;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const auto f = split_csv_line(lines[i]);
    const std::string at = where + ":" + std::to_string(i + 1) + ": ";
    if (f.size() != 6) throw Error(at + "expected 6 fields, found " + std::to_string(f.size()));
    Discharge_record r;
    r.deposit_file = f[0];
    if (!parse_number(f[1], r.aperture)) throw Error(at + "aperture '" + f[1] + "' is not a number");
    if (!parse_size(f[2], r.removed)) throw Error(at + "removed '" + f[2] + "' is not a count");
    if (f[3] != "0" && f[3] != "1") throw Error(at + "clogged '" + f[3] + "' is not 0 or 1");
    r.clogged = f[3] == "1";
    if (!parse_size(f[4], r.remaining)) throw Error(at + "remaining '" + f[4] + "' is not a count");
    r.output_file = f[5];
    records.push_back(r);
  }
  return records;
}

std::vector<std::filesystem::path> read_deposit_list(const std::filesystem::path& manifest) {
  const auto lines = lines_of(io::read_file(manifest));
  const std::string where = manifest.string();
  if (lines.empty()) throw Error(where + ": empty manifest");
  const auto header = split_csv_line(lines[0]);
  int column = -1;
  for (const char* name : {"deposit_file", "file", "packing", "path"}) {
    for (std::size_t c = 0; c < header.size() && column < 0; ++c)
      if (header[c] == name) column = static_cast<int>(c);
    if (column >= 0) break;
  }
  if (column < 0) throw Error(where + ":1: no column deposit_file, file, packing or path in the header");
  const auto dir = manifest.parent_path();
  std::vector<std::filesystem::path> files;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const auto f = split_csv_line(lines[i]);
    if (static_cast<int>(f.size()) <= column || f[column].empty())
      throw Error(where + ":" + std::to_string(i + 1) + ": missing the file name");
    const std::filesystem::path p = f[column];
    files.push_back(p.is_absolute() ? p : dir / p);
  }
  if (files.empty()) throw Error(where + ": lists no deposits");
  return files;
}

}  // namespace silo::app
