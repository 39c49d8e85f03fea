#include "study/analysis_cache.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"
#include "study/scene_io.h"

namespace silo::study {

namespace fs = std::filesystem;

namespace {

constexpr const char* magic = "silo-analysis 1\n";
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

class Writer {
 public:
  std::string bytes;
  template <class T>
  requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  void put(T v) {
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
  void put(const analysis::Arch_summary& a) {
    put(a.fraction_in_arches);
    put(a.size_counts);
    put(a.blocking_size);
  }
  void put(const analysis::Cage_tracker& t) {
    const auto s = t.state();
    put(s.cage);
    put(s.frozen);
    put(s.x0);
    put(s.y0);
    put(s.deposits);
    put(s.max_fraction);
    put(s.last_mean);
  }
  void put(const Discharge_outcome& o) {
    put(o.removed);
    put(o.clogged);
  }
  void put(const analysis::Density_map& m) {
    put(m.params.family);
    put(m.params.rho);
    put(m.params.dtheta);
    put(m.params.aperture);
    put(m.container.width);
    put(m.container.aperture);
    put(m.container.periodic);
    put(m.container.origin_x);
    put(m.container.origin_y);
    put(m.height);
    put(m.mean_disk_area);
    put(static_cast<std::uint64_t>(m.cells.size()));
    for (const auto& c : m.cells) {
      put(c.index);
      const auto& s = c.shape;
      for (const double v : {s.ox, s.oy, s.r_in, s.r_out, s.theta_lo, s.theta_hi, s.x_lo, s.x_hi, s.y_lo, s.y_hi})
        put(v);
      put(c.area);
    }
    put(static_cast<std::uint64_t>(m.stats.size()));
    for (const auto& c : m.stats) {
      put(c.n_configs);
      put(c.density);
      put(c.density_sem);
      put(c.phi);
    }
  }
  void put(const analysis::Structure_ensemble& e) {
    put(e.configurations);
    for (const auto& r : e.regions) {
      put(r.disks);
      put(r.contacts);
      for (const auto* v :
           {&r.mean_coordination, &r.psi6_mean, &r.mean_local_phi, &r.phi, &r.anisotropy, &r.fabric_major})
        put(*v);
      put(r.coordination_counts);
      put(r.local_phi.lo);
      put(r.local_phi.hi);
      put(r.local_phi.counts);
      put(r.local_phi.below);
      put(r.local_phi.above);
    }
    put(e.psi6_global);
  }
};

class Reader {
 public:
  Reader(std::string bytes, fs::path file) : bytes_(std::move(bytes)), file_(std::move(file)) {}
  bool at_end() const { return at_ == bytes_.size(); }
  template <class T>
  requires std::is_arithmetic_v<T> || std::is_enum_v<T>
  void get(T& v) {
    need(sizeof v);
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
  }
  template <class T>
  T take() {
    T v{};
    get(v);
    return v;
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
    const auto n = size();
    v.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      T x{};
      get(x);
      v.push_back(std::move(x));
    }
  }
  template <class T>
  void get(std::optional<T>& v) {
    if (!take<bool>()) {
      v.reset();
      return;
    }
    T x{};
    get(x);
    v = std::move(x);
  }
  void get(analysis::Arch_summary& a) {
    get(a.fraction_in_arches);
    get(a.size_counts);
    get(a.blocking_size);
  }
  void get(analysis::Cage_tracker& t) {
    analysis::Cage_tracker::State s;
    get(s.cage);
    get(s.frozen);
    get(s.x0);
    get(s.y0);
    get(s.deposits);
    get(s.max_fraction);
    get(s.last_mean);
    t = analysis::Cage_tracker::from_state(std::move(s));
  }
  void get(Discharge_outcome& o) {
    get(o.removed);
    get(o.clogged);
  }
  void get(analysis::Density_map& m) {
    get(m.params.family);
    get(m.params.rho);
    get(m.params.dtheta);
    get(m.params.aperture);
    get(m.container.width);
    get(m.container.aperture);
    get(m.container.periodic);
    get(m.container.origin_x);
    get(m.container.origin_y);
    get(m.height);
    get(m.mean_disk_area);
    m.cells.resize(size());
    for (auto& c : m.cells) {
      get(c.index);
      auto& s = c.shape;
      for (double* v : {&s.ox, &s.oy, &s.r_in, &s.r_out, &s.theta_lo, &s.theta_hi, &s.x_lo, &s.x_hi, &s.y_lo, &s.y_hi})
        get(*v);
      get(c.area);
    }
    m.stats.resize(size());
    for (auto& c : m.stats) {
      get(c.n_configs);
      get(c.density);
      get(c.density_sem);
      get(c.phi);
    }
  }
  void get(analysis::Structure_ensemble& e) {
    get(e.configurations);
    for (auto& r : e.regions) {
      get(r.disks);
      get(r.contacts);
      for (auto* v : {&r.mean_coordination, &r.psi6_mean, &r.mean_local_phi, &r.phi, &r.anisotropy, &r.fabric_major})
        get(*v);
      get(r.coordination_counts);
      get(r.local_phi.lo);
      get(r.local_phi.hi);
      get(r.local_phi.counts);
      get(r.local_phi.below);
      get(r.local_phi.above);
    }
    get(e.psi6_global);
  }
  std::size_t size() {
    const auto n = take<std::uint64_t>();
    if (n > bytes_.size()) truncated();
    return static_cast<std::size_t>(n);
  }

 private:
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

std::string amplitude_label(double a) { return a > 0 ? "A" + io::format_double(a) : "deposits"; }

}  // namespace

fs::path analysis_cache_file(const Study& st, std::size_t amplitude) {
  return st.out / "analysis" / (amplitude_label(st.amplitudes.at(amplitude).amplitude) + ".bin");
}

void write_analysis_cache(const Study& st, std::size_t amplitude) {
  const Amplitude_results& a = st.amplitudes.at(amplitude);
  Writer w;
  w.bytes = magic;
  w.put(byte_order_mark);
  w.put(scene_key(st));
  w.put(a.amplitude);
  std::vector<std::string> files;
  for (const auto& f : a.deposit_files) files.push_back(relative_name(st, f));
  w.put(files);
  w.put(a.phi_bulk);
  w.put(a.phi_global);
  w.put(a.replicas);
  w.put(a.taps);
  w.put(a.sampling_height);
  w.put(a.bed_heights);
  w.put(a.chain_positions);
  w.put(a.arches_before);
  w.put(static_cast<std::uint64_t>(a.apertures.size()));
  for (const auto& r : a.apertures) {
    w.put(r.aperture);
    files.clear();
    for (const auto& f : r.discharged_files) files.push_back(relative_name(st, f));
    w.put(files);
    w.put(r.outcomes);
    w.put(r.arches_after);
    w.put(r.density_csvs);
    w.put(static_cast<std::uint64_t>(r.density.size()));
    for (const auto& [stem, maps] : r.density) {
      w.put(stem);
      w.put(maps.before);
      w.put(maps.after);
    }
    w.put(r.structure_before);
    w.put(r.structure_after);
  }
  w.put(a.structure);
  w.put(a.structure_rows.configurations);
  w.put(a.structure_rows.distributions);
  const fs::path file = analysis_cache_file(st, amplitude);
  io::create_folder(file.parent_path());
  io::write_file_atomically(file, w.bytes);
}

bool read_analysis_cache(Study& st, std::size_t amplitude) {
  const fs::path file = analysis_cache_file(st, amplitude);
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string head = magic;
  if (bytes.compare(0, head.size(), head) != 0) return false;
  Reader r(bytes.substr(head.size()), file);
  if (r.take<std::uint32_t>() != byte_order_mark) return false;
  std::string key;
  r.get(key);
  Amplitude_results& a = st.amplitudes.at(amplitude);
  if (key != scene_key(st) || r.take<double>() != a.amplitude) return false;
  std::vector<std::string> files;
  r.get(files);
  if (files.size() != a.deposit_files.size()) return false;
  for (std::size_t k = 0; k < files.size(); ++k)
    if (files[k] != relative_name(st, a.deposit_files[k])) return false;
  Amplitude_results got;
  got.amplitude = a.amplitude;
  got.deposit_files = a.deposit_files;
  r.get(got.phi_bulk);
  r.get(got.phi_global);
  r.get(got.replicas);
  r.get(got.taps);
  r.get(got.sampling_height);
  r.get(got.bed_heights);
  r.get(got.chain_positions);
  r.get(got.arches_before);
  got.apertures.resize(r.size());
  for (auto& ap : got.apertures) {
    r.get(ap.aperture);
    r.get(files);
    for (const auto& f : files) ap.discharged_files.push_back(st.out / fs::path(f));
    r.get(ap.outcomes);
    ap.stats = discharge_statistics(ap.outcomes);
    r.get(ap.arches_after);
    r.get(ap.density_csvs);
    const std::size_t maps = r.size();
    for (std::size_t m = 0; m < maps; ++m) {
      std::string stem;
      r.get(stem);
      auto& both = ap.density[stem];
      r.get(both.before);
      r.get(both.after);
    }
    r.get(ap.structure_before);
    r.get(ap.structure_after);
  }
  r.get(got.structure);
  r.get(got.structure_rows.configurations);
  r.get(got.structure_rows.distributions);
  if (!r.at_end()) throw Error(file.string() + ": damaged analysis file (remove it to analyse again)");
  a = std::move(got);
  return true;
}

void remove_analysis_caches(const Study& st) {
  std::error_code ec;
  fs::remove_all(st.out / "analysis", ec);
}

}  // namespace silo::study
