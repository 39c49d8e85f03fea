#include "study/analysis_cache.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "study/labels.h"
#include "study/scene_io.h"

namespace silo::study {

namespace fs = std::filesystem;

namespace {

constexpr const char* magic = "silo-analysis 2\n";
constexpr std::uint32_t byte_order_mark = 0x01020304;

// The key a file is made for: the effective scene without the thread count.
std::string scene_key(const Study& st) {
  Scene sc = st.scene;
  sc.run.threads = 0;
  return scene_to_toml(sc);
}

std::string relative_name(const Study& st, const fs::path& file) {
  return file.lexically_relative(st.out).generic_string();
}

// One description of each stored type's fields, for writing and reading alike:
// `ar(x, ...)` writes or reads each field in turn.
template <class Ar>
void fields(Ar& ar, analysis::Arch_summary& a) {
  ar(a.fraction_in_arches, a.size_counts, a.blocking_size);
}
template <class Ar>
void fields(Ar& ar, analysis::Cage_tracker::State& s) {
  ar(s.cage, s.frozen, s.x0, s.y0, s.deposits, s.max_fraction, s.last_mean);
}
template <class Ar>
void fields(Ar& ar, Discharge_outcome& o) {
  ar(o.removed, o.clogged);
}
template <class Ar>
void fields(Ar& ar, analysis::Density_cell& c) {
  auto& s = c.shape;
  ar(c.index, s.ox, s.oy, s.r_in, s.r_out, s.theta_lo, s.theta_hi, s.x_lo, s.x_hi, s.y_lo, s.y_hi, c.area);
}
template <class Ar>
void fields(Ar& ar, analysis::Cell_statistics& c) {
  ar(c.n_configs, c.density, c.density_sem, c.phi, c.phi_area, c.phi_area_sem, c.phi_coverage, c.phi_coverage_sem,
     c.r_mean, c.r_mean_sem);
}
template <class Ar>
void fields(Ar& ar, analysis::Density_map& m) {
  ar(m.params.family, m.params.rho, m.params.dtheta, m.params.aperture, m.container.width, m.container.aperture,
     m.container.periodic, m.container.origin_x, m.container.origin_y, m.height, m.mean_disk_area, m.cells, m.stats,
     m.segregation, m.segregation_sem, m.segregation_configs);
}
template <class Ar>
void fields(Ar& ar, analysis::Density_before_after& d) {
  ar(d.before, d.after);
}
template <class Ar>
void fields(Ar& ar, analysis::Histogram& h) {
  ar(h.lo, h.hi, h.counts, h.below, h.above);
}
template <class Ar>
void fields(Ar& ar, analysis::Structure_region_statistics& r) {
  ar(r.disks, r.contacts, r.mean_coordination, r.psi6_mean, r.mean_local_phi, r.phi, r.anisotropy, r.fabric_major,
     r.coordination_counts, r.local_phi);
}
template <class Ar>
void fields(Ar& ar, analysis::Structure_ensemble& e) {
  ar(e.configurations);
  for (auto& r : e.regions) ar(r);
  ar(e.psi6_global);
}

template <class T>
concept Plain = std::is_arithmetic_v<T> || std::is_enum_v<T>;

class Writer {
 public:
  std::string bytes;
  template <class... T>
  void operator()(const T&... v) {
    (put(v), ...);
  }

 private:
  template <Plain T>
  void put(const T& v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    bytes.append(b, sizeof v);
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes += s;
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    for (const auto& x : v) put(x);
  }
  template <class T>
  void put(const std::optional<T>& v) {
    put(v.has_value());
    if (v) put(*v);
  }
  template <class K, class V>
  void put(const std::map<K, V>& m) {
    put(static_cast<std::uint64_t>(m.size()));
    for (const auto& [k, v] : m) (*this)(k, v);
  }
  void put(const analysis::Cage_tracker& t) {
    auto s = t.state();
    fields(*this, s);
  }
  template <class T>
  void put(const T& x) {
    fields(*this, const_cast<T&>(x));  // fields() only reads through a Writer
  }
};

class Reader {
 public:
  Reader(std::string bytes, fs::path file) : bytes_(std::move(bytes)), file_(std::move(file)) {}
  bool at_end() const { return at_ == bytes_.size(); }
  template <class... T>
  void operator()(T&... v) {
    (get(v), ...);
  }
  template <class T>
  T take() {
    T v{};
    get(v);
    return v;
  }
  // A count, at most the bytes left (each element takes at least one).
  std::size_t size() {
    const auto n = take<std::uint64_t>();
    if (n > bytes_.size() - at_) truncated();
    return static_cast<std::size_t>(n);
  }

 private:
  template <Plain T>
  void get(T& v) {
    need(sizeof v);
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
  }
  void get(std::string& s) {
    const auto n = size();
    need(n);
    s.assign(bytes_, at_, n);
    at_ += n;
  }
  template <class T>
  void get(std::vector<T>& v) {
    v.clear();
    v.resize(size());
    for (auto& x : v) get(x);
  }
  template <class T>
  void get(std::optional<T>& v) {
    v.reset();
    if (take<bool>()) get(v.emplace());
  }
  template <class K, class V>
  void get(std::map<K, V>& m) {
    m.clear();
    for (std::size_t n = size(); n > 0; --n) {
      K k{};
      get(k);
      get(m[k]);
    }
  }
  void get(analysis::Cage_tracker& t) {
    analysis::Cage_tracker::State s;
    fields(*this, s);
    t = analysis::Cage_tracker::from_state(std::move(s));
  }
  template <class T>
  void get(T& x) {
    fields(*this, x);
  }
  void need(std::size_t n) {
    if (n > bytes_.size() - at_) truncated();
  }
  [[noreturn]] void truncated() const {
    throw Error(file_.string() + ": truncated or damaged analysis file (remove it to analyse again)");
  }
  std::string bytes_;
  fs::path file_;
  std::size_t at_ = 0;
};

// The fields of one aperture's results, its discharged files as names in the folder.
template <class Ar>
void aperture_fields(Ar& ar, Amplitude_results::Aperture_results& r, std::vector<std::string>& discharged) {
  ar(r.aperture, discharged, r.outcomes, r.arches_after, r.density_csvs, r.density, r.structure_before,
     r.structure_after);
}

// The derived fields of an amplitude (its apertures aside).
template <class Ar>
void amplitude_fields(Ar& ar, Amplitude_results& a) {
  ar(a.phi_bulk, a.phi_global, a.replicas, a.taps, a.sampling_height, a.bed_heights, a.chain_positions, a.arches_before,
     a.structure, a.structure_rows.configurations, a.structure_rows.distributions);
}

}  // namespace

fs::path analysis_cache_file(const Study& st, std::size_t amplitude) {
  return st.out / "analysis" / (amplitude_stem(st.amplitudes.at(amplitude).amplitude) + ".bin");
}

std::string encode_analysis(const Study& st, std::size_t amplitude) {
  Amplitude_results& a = const_cast<Amplitude_results&>(st.amplitudes.at(amplitude));  // only read
  Writer w;
  w.bytes = magic;
  std::vector<std::string> files;
  for (const auto& f : a.deposit_files) files.push_back(relative_name(st, f));
  w(byte_order_mark, scene_key(st), a.amplitude, files);
  amplitude_fields(w, a);
  w(static_cast<std::uint64_t>(a.apertures.size()));
  for (auto& r : a.apertures) {
    files.clear();
    for (const auto& f : r.discharged_files) files.push_back(relative_name(st, f));
    aperture_fields(w, r, files);
  }
  return std::move(w.bytes);
}

void write_analysis_cache(const Study& st, std::size_t amplitude) {
  const fs::path file = analysis_cache_file(st, amplitude);
  io::create_folder(file.parent_path());
  io::write_file_atomically(file, encode_analysis(st, amplitude));
}

bool read_analysis_cache(Study& st, std::size_t amplitude) {
  const fs::path file = analysis_cache_file(st, amplitude);
  std::error_code ec;
  if (!fs::exists(file, ec)) return false;
  const std::string bytes = io::read_file(file);  // checked against the folder's record
  return decode_analysis(st, amplitude, bytes, file.string());
}

bool decode_analysis(Study& st, std::size_t amplitude, const std::string& bytes, const std::string& source) {
  const fs::path file = source;
  const std::string head = magic;
  if (bytes.compare(0, head.size(), head) != 0) return false;
  Reader r(bytes.substr(head.size()), file);
  if (r.take<std::uint32_t>() != byte_order_mark) return false;
  Amplitude_results& a = st.amplitudes.at(amplitude);
  if (r.take<std::string>() != scene_key(st) || r.take<double>() != a.amplitude) return false;
  std::vector<std::string> files = r.take<std::vector<std::string>>();
  if (files.size() != a.deposit_files.size()) return false;
  for (std::size_t k = 0; k < files.size(); ++k)
    if (files[k] != relative_name(st, a.deposit_files[k])) return false;
  Amplitude_results got;
  got.amplitude = a.amplitude;
  got.deposit_files = a.deposit_files;
  amplitude_fields(r, got);
  got.apertures.resize(r.size());
  for (auto& ap : got.apertures) {
    aperture_fields(r, ap, files);
    for (const auto& f : files) ap.discharged_files.push_back(st.out / fs::path(f));
    ap.stats = discharge_statistics(ap.outcomes);
  }
  if (!r.at_end()) throw Error(file.string() + ": damaged analysis file (remove it to analyse again)");
  a = std::move(got);
  return true;
}

void remove_analysis_caches(const Study& st) {
  // Only the caches this study recorded (core/io/folder_record.h): a user's file in
  // OUT/analysis/ stays, and with it the folder.
  io::remove_recorded_tree(st.out / "analysis", false);
}

}  // namespace silo::study
