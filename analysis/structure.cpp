#include "analysis/structure.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "analysis/density.h"
#include "analysis/packing_fraction.h"
#include "core/error.h"
#include "core/format.h"
#include "core/io/packing_io.h"
#include "core/validate.h"
#include "core/walls.h"
#include "geometry/cell_area.h"

namespace silo::analysis {

namespace {

// Shortest cell edge that makes two disks cell neighbours, or a cell touch the free surface.
constexpr double min_edge_length = 1e-9;

// |(dx, dy)| (std::hypot guards against overflow that lengths in d never reach, at 5 times the cost).
inline double length(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

constexpr std::uint8_t bit(Structure_region r) { return static_cast<std::uint8_t>(1u << static_cast<int>(r)); }

// Which regions a point belongs to (bit mask over Structure_region).
class Region_test {
 public:
  Region_test(const Packing& p, const Region_box& box, const Structure_options& o)
      : width_(p.container.width),
        periodic_(p.container.periodic),
        band_(o.wall_band),
        bulk_(bulk_window(p, o.bulk_margin)),
        cone_(geo::Cell_shape{p.container.center_x(), 0.0, 0.0, 0.5 * p.container.width, 60.0, 120.0, box.x_lo,
                              box.x_hi, box.y_lo, box.y_hi}) {}

  std::uint8_t mask(double px, double py) const {
    std::uint8_t m = bit(Structure_region::all);
    if (px >= bulk_.x0 && px < bulk_.x1 && py >= bulk_.y0 && py < bulk_.y1) m |= bit(Structure_region::bulk);
    if (cone_.contains(px, py)) m |= bit(Structure_region::cone);
    if (!periodic_ && (px < band_ || px > width_ - band_)) m |= bit(Structure_region::walls);
    return m;
  }

 private:
  double width_;
  bool periodic_;
  double band_;
  Window bulk_;
  geo::Prepared_cell cone_;
};

double wrap_x(double x, double width) {
  double w = std::fmod(x, width);
  if (w < 0) w += width;
  if (w >= width) w = 0;
  return w;
}

// exp(6 i theta) of the direction (dx, dy), without trigonometry.
std::complex<double> sixfold(double dx, double dy) {
  const double len = length(dx, dy);
  if (len == 0) return 0.0;
  const std::complex<double> z(dx / len, dy / len);
  const std::complex<double> z2 = z * z;
  return z2 * z2 * z2;
}

void check_region(const Packing& p, const Structure_options& o, Region_box& box) {
  const std::size_t n = p.size();
  if (n == 0) throw Error("structure: the packing has no disks");
  require_positive(p.container.width, "structure: width");
  require_non_negative(o.contact_tolerance, "structure: contact tolerance");
  require_non_negative(o.wall_band, "structure: wall band");
  require_non_negative(o.bulk_margin, "structure: bulk margin");
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) top = std::max(top, p.y[i] + p.r[i]);
  double y_top = top;
  if (!std::isnan(o.y_top)) {
    y_top = require_finite(o.y_top, "structure: y_top");
    if (y_top < top)
      throw Error("structure: y_top = " + format_number(y_top) + " is below the highest disk top " +
                  format_number(top));
  }
  box = {0.0, p.container.width, 0.0, y_top};
  for (std::size_t i = 0; i < n; ++i) {
    const bool x_inside = p.container.periodic || (p.x[i] >= 0 && p.x[i] <= p.container.width);
    if (!std::isfinite(p.x[i]) || !x_inside || !(p.y[i] >= 0) || !(p.r[i] > 0))
      throw Error("structure: disk " + std::to_string(i) + " (x = " + format_number(p.x[i]) + ", y = " +
                  format_number(p.y[i]) + ", r = " + format_number(p.r[i]) + ") does not lie in the region [0, " +
                  format_number(box.x_hi) + "] x [0, " + format_number(box.y_hi) + "]");
  }
}

}  // namespace

std::string_view psi6_weighting_name(Psi6_weighting w) {
  switch (w) {
    case Psi6_weighting::cell_edges: return "cell-edges";
    case Psi6_weighting::cell_neighbors: return "cell-neighbors";
    case Psi6_weighting::contacts: return "contacts";
  }
  return "cell-edges";
}

Psi6_weighting parse_psi6_weighting(std::string_view name, std::string_view what) {
  for (auto w : {Psi6_weighting::cell_edges, Psi6_weighting::cell_neighbors, Psi6_weighting::contacts})
    if (name == psi6_weighting_name(w)) return w;
  throw Error(std::string(what) + " = " + std::string(name) + " must be one of cell-edges, cell-neighbors, contacts");
}

std::string_view region_name(Structure_region region) {
  switch (region) {
    case Structure_region::all: return "all";
    case Structure_region::bulk: return "bulk";
    case Structure_region::cone: return "cone";
    case Structure_region::walls: return "walls";
  }
  return "all";
}

Fabric fabric_tensor(std::span<const double> nx, std::span<const double> ny) {
  Fabric f;
  f.contacts = nx.size();
  if (nx.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    f.xx = f.xy = f.yy = f.major = f.minor = f.anisotropy = f.direction_deg = nan;
    return f;
  }
  Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
  for (std::size_t k = 0; k < nx.size(); ++k) {
    const Eigen::Vector2d v(nx[k], ny[k]);
    m += v * v.transpose() / v.squaredNorm();
  }
  m /= static_cast<double>(nx.size());
  f.xx = m(0, 0);
  f.xy = m(0, 1);
  f.yy = m(1, 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(m);
  // Eigenvalues in increasing order; renormalise their sum to exactly 1 (it is the trace,
  // 1 up to rounding).
  const double lo = solver.eigenvalues()(0), hi = solver.eigenvalues()(1), sum = lo + hi;
  f.major = hi / sum;
  f.minor = lo / sum;
  f.anisotropy = 2.0 * (f.major - f.minor);
  // An axis, not a vector: take the eigenvector's sign that points into the upper half plane.
  Eigen::Vector2d axis = solver.eigenvectors().col(1);
  if (axis(1) < 0 || (axis(1) == 0 && axis(0) < 0)) axis = -axis;
  double angle = std::atan2(axis(1), axis(0)) * 180.0 / std::numbers::pi;
  if (angle >= 180.0) angle = 0.0;
  f.direction_deg = angle;
  return f;
}

Packing_structure analyse_structure(const Packing& p, const Structure_options& options) {
  return analyse_structure(p, analyse_arches(p), options);
}

Packing_structure analyse_structure(const Packing& p, const Arch_report& arches, const Structure_options& o) {
  Packing_structure s;
  check_region(p, o, s.region);
  const std::size_t n = p.size();
  const double W = p.container.width;
  s.periodic = p.container.periodic;

  try {
    s.cells = geo::power_cells(p.x, p.y, p.r, {s.region.x_lo, s.region.x_hi, s.region.y_lo, s.region.y_hi, s.periodic});
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    if (what.starts_with("power_cells: ")) what.erase(0, 13);
    throw Error("structure: " + what);
  }
  // A hopper clips the cells to the container; the obstacles' disks come off their areas
  // (docs/structure.md, "Containers").
  const bool clipped = p.container.has_hopper() || !p.container.obstacles.empty();
  if (clipped) {
    geo::clip_power_cells(s.cells, container_half_planes(p.container));
    std::vector<geo::Vector_2d> polygon;
    for (std::size_t i = 0; i < n; ++i)
      for (const Obstacle& ob : p.container.obstacles) {
        polygon.clear();
        for (std::size_t v = s.cells.offset[i]; v < s.cells.offset[i + 1]; ++v)
          polygon.push_back({s.cells.vertex[v].x, s.cells.vertex[v].y});
        if (polygon.size() >= 3)
          s.cells.area[i] = std::max(0.0, s.cells.area[i] - geo::convex_polygon_disk_area(polygon, ob.x, ob.y, ob.radius));
      }
  }
  const geo::Power_cells& cells = s.cells;
  const std::vector<double>& cx = cells.center_x;

  // Cells.
  s.cell_area = cells.area;
  s.local_phi.resize(n);
  s.free_surface.assign(n, 0);
  double disk_area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = std::numbers::pi * p.r[i] * p.r[i];
    disk_area += a;
    s.cell_area_sum += cells.area[i];
    s.local_phi[i] = cells.area[i] > 0 ? a / cells.area[i] : std::numeric_limits<double>::quiet_NaN();
    const std::size_t b = cells.offset[i], e = cells.offset[i + 1];
    for (std::size_t v = b; v < e; ++v) {
      const geo::Point p0 = cells.vertex[v], p1 = cells.vertex[v + 1 < e ? v + 1 : b];
      if (cells.edge_bound[v] == geo::side_top && length(p1.x - p0.x, p1.y - p0.y) > min_edge_length)
        s.free_surface[i] = 1;
    }
  }
  // Per unit of free area: the region's (the cells tile it), or in a hopper or around
  // obstacles the region ∩ container less the obstacles, which the clipped cells tile.
  s.phi = clipped ? disk_area / s.cell_area_sum
                  : disk_area / ((s.region.x_hi - s.region.x_lo) * (s.region.y_hi - s.region.y_lo));

  // Contacts among the power neighbours (docs/structure.md: touching disks always are).
  s.coordination.assign(n, 0);
  s.wall_contacts.assign(n, 0);
  s.base_contacts.assign(n, 0);
  auto contact_point = [&](Contact& c) {
    c.px = cx[c.i] + p.r[c.i] * c.nx;
    c.py = p.y[c.i] + p.r[c.i] * c.ny;
    if (s.periodic) c.px = wrap_x(c.px, W);
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t m = cells.neighbor_offset[i]; m < cells.neighbor_offset[i + 1]; ++m) {
      const geo::Power_neighbor nb = cells.neighbor[m];
      const auto j = static_cast<std::size_t>(nb.id);
      if (j < i || (j == i && nb.shift_x <= 0)) continue;
      const double dx = cx[j] + nb.shift_x - cx[i], dy = p.y[j] - p.y[i];
      const double dist = length(dx, dy);
      const double gap = dist - p.r[i] - p.r[j];
      if (gap > o.contact_tolerance) continue;
      Contact c{i, static_cast<Support>(j), nb.shift_x, dx / dist, dy / dist, 0, 0, gap};
      contact_point(c);
      s.contacts.push_back(c);
      ++s.coordination[i];
      ++s.coordination[j];
    }
  const Slopes slopes = slopes_of(p.container);
  for (std::size_t i = 0; i < n; ++i) {
    auto add = [&](Support wall, double nx, double ny, double gap) {
      if (gap > o.contact_tolerance) return;
      Contact c{i, wall, 0, nx, ny, 0, 0, gap};
      contact_point(c);
      s.boundary_contacts.push_back(c);
      (wall == support_base ? s.base_contacts : s.wall_contacts)[i] += 1;
    };
    if (!s.periodic) {
      add(support_left, -1, 0, p.x[i] - p.r[i]);
      add(support_right, 1, 0, W - p.x[i] - p.r[i]);
    }
    if (!p.container.is_over_aperture(cx[i])) add(support_base, 0, -1, p.y[i] - p.r[i]);
    for (const Slope& wall : slopes.wall)  // the hopper walls, where they are (along >= 0)
      if (slopes.on && wall.along(p.x[i], p.y[i]) >= 0)
        add(wall.code, -wall.ux, -wall.uy, wall.gap(p.x[i], p.y[i]) - p.r[i]);
    for (std::size_t k = 0; k < p.container.obstacles.size(); ++k) {
      const Obstacle& ob = p.container.obstacles[k];
      const double dx = ob.x - p.x[i], dy = ob.y - p.y[i], d = length(dx, dy);
      add(obstacle_support(static_cast<int>(k)), dx / d, dy / d, d - p.r[i] - ob.radius);
    }
  }

  // Bond order.
  std::vector<std::complex<double>> sum(n, 0.0);
  std::vector<double> weight(n, 0.0);
  if (o.psi6 == Psi6_weighting::contacts) {
    // exp(6 i theta) is the same seen from either disk (theta and theta + 180 degrees).
    for (const Contact& c : s.contacts) {
      const auto z = sixfold(c.nx, c.ny);
      const auto j = static_cast<std::size_t>(c.j);
      sum[c.i] += z;
      sum[j] += z;
      weight[c.i] += 1;
      weight[j] += 1;
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t b = cells.offset[i], e = cells.offset[i + 1];
      for (std::size_t v = b; v < e; ++v) {
        const int j = cells.edge_bound[v];
        if (j < 0) continue;
        const geo::Point p0 = cells.vertex[v], p1 = cells.vertex[v + 1 < e ? v + 1 : b];
        const double len = length(p1.x - p0.x, p1.y - p0.y);
        const double w = o.psi6 == Psi6_weighting::cell_edges ? len : (len > min_edge_length ? 1.0 : 0.0);
        if (w == 0) continue;
        const auto jj = static_cast<std::size_t>(j);
        sum[i] += w * sixfold(cx[jj] + cells.edge_shift[v] - cx[i], p.y[jj] - p.y[i]);
        weight[i] += w;
      }
    }
  }
  s.psi6.resize(n);
  s.psi6_complex.resize(n);
  std::complex<double> total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::complex<double> psi = weight[i] > 0 ? sum[i] / weight[i] : 0.0;
    s.psi6_complex[i] = psi;
    s.psi6[i] = std::abs(psi);
    total += psi;
  }
  s.psi6_global = std::abs(total) / static_cast<double>(n);

  // Arches.
  s.arch = arch_labels(arches, n);

  // Regions.
  const Region_test test(p, s.region, o);
  s.region_mask.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.region_mask[i] = test.mask(cx[i], p.y[i]);
  std::vector<std::uint8_t> contact_mask(s.contacts.size());
  for (std::size_t k = 0; k < s.contacts.size(); ++k) contact_mask[k] = test.mask(s.contacts[k].px, s.contacts[k].py);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (Structure_region r : structure_regions) {
    const std::uint8_t b = bit(r);
    Region_summary& sum_r = s.regions[static_cast<int>(r)];
    double z = 0, psi = 0, lphi = 0, disk_a = 0, cell_a = 0;
    std::size_t inner = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(s.region_mask[i] & b)) continue;
      ++sum_r.disks;
      z += s.coordination[i];
      psi += s.psi6[i];
      if (s.free_surface[i]) continue;
      ++inner;
      lphi += s.local_phi[i];
      disk_a += std::numbers::pi * p.r[i] * p.r[i];
      cell_a += s.cell_area[i];
    }
    const auto count = static_cast<double>(sum_r.disks);
    sum_r.mean_coordination = sum_r.disks ? z / count : nan;
    sum_r.psi6_mean = sum_r.disks ? psi / count : nan;
    sum_r.mean_local_phi = inner ? lphi / static_cast<double>(inner) : nan;
    sum_r.phi = inner ? disk_a / cell_a : nan;
    std::vector<double> nx, ny;
    for (std::size_t k = 0; k < s.contacts.size(); ++k)
      if (contact_mask[k] & b) {
        nx.push_back(s.contacts[k].nx);
        ny.push_back(s.contacts[k].ny);
      }
    sum_r.fabric = fabric_tensor(nx, ny);
  }
  return s;
}

namespace {

// A contact's other body as the packing files name it: a disk id, left, right, base,
// hopper-left, hopper-right or obstacle-K.
std::string body_name(Support j) { return io::support_to_string(j); }

std::string side_name(int bound) {
  switch (bound) {
    case geo::side_left: return "left";
    case geo::side_right: return "right";
    case geo::side_bottom: return "bottom";
    case geo::side_top: return "top";
    case geo::side_clip: return "hopper-left";
    case geo::side_clip - 1: return "hopper-right";
    default: return std::to_string(bound);
  }
}

}  // namespace

std::string format_structure_disks_csv(const Packing& p, const Packing_structure& s) {
  std::ostringstream out;
  out << "id,x,y,r,cell_area,local_phi,free_surface,coordination,wall_contacts,base_contacts,psi6,arch,bulk,cone,"
         "walls\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto m = s.region_mask[i];
    out << i << ',' << format_number(p.x[i]) << ',' << format_number(p.y[i]) << ',' << format_number(p.r[i]) << ','
        << format_number(s.cell_area[i]) << ',' << format_number(s.local_phi[i]) << ',' << int(s.free_surface[i]) << ','
        << s.coordination[i] << ',' << s.wall_contacts[i] << ',' << s.base_contacts[i] << ','
        << format_number(s.psi6[i]) << ',' << s.arch[i] << ',' << ((m & bit(Structure_region::bulk)) ? 1 : 0) << ','
        << ((m & bit(Structure_region::cone)) ? 1 : 0) << ',' << ((m & bit(Structure_region::walls)) ? 1 : 0) << '\n';
  }
  return out.str();
}

std::string format_structure_contacts_csv(const Packing_structure& s) {
  std::ostringstream out;
  out << "i,j,shift_x,nx,ny,px,py,gap\n";
  for (const auto* list : {&s.contacts, &s.boundary_contacts})
    for (const Contact& c : *list)
      out << c.i << ',' << body_name(c.j) << ',' << format_number(c.shift_x) << ',' << format_number(c.nx) << ','
          << format_number(c.ny) << ',' << format_number(c.px) << ',' << format_number(c.py) << ','
          << format_number(c.gap) << '\n';
  return out.str();
}

std::string format_structure_cells_csv(const Packing_structure& s) {
  std::ostringstream out;
  out << "id,vertex,x,y,bound\n";
  const geo::Power_cells& c = s.cells;
  for (std::size_t k = 0; k < c.size(); ++k)
    for (std::size_t v = c.offset[k]; v < c.offset[k + 1]; ++v)
      out << k << ',' << (v - c.offset[k]) << ',' << format_number(c.vertex[v].x) << ',' << format_number(c.vertex[v].y)
          << ',' << side_name(c.edge_bound[v]) << '\n';
  return out.str();
}

}  // namespace silo::analysis
