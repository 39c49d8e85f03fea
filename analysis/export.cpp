#include "analysis/export.h"

#include <algorithm>
#include <map>

#include "analysis/arches.h"
#include "core/format.h"
#include "core/io/atomic_file.h"
#include "core/walls.h"

namespace silo::analysis {

namespace {

double top_of(const Packing& p) {
  double top = 1.0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i] + p.r[i]);
  return top;
}

std::string box_bounds(const Packing& p) {
  const char* xb = p.container.periodic ? "pp" : "ff";
  return std::string("ITEM: BOX BOUNDS ") + xb + " ff pp\n0 " + format_double(p.container.width) + "\n0 " +
         format_double(top_of(p)) + "\n-0.5 0.5\n";
}

// A support as a file numbers it: disk ids shifted by `first_id`, obstacle K as the id of
// its row (after the disks), other negative codes as they are.
std::string support_code(const Packing& p, Support s, int first_id) {
  if (is_obstacle(s)) return std::to_string(static_cast<int>(p.size()) + obstacle_index(s) + first_id);
  return std::to_string(is_disk(s) ? s + first_id : s);
}

// The hopper walls' ends, (upper, lower) per wall: the upper on the side wall.
std::vector<std::pair<double, double>> wall_ends(const Packing& p) {
  std::vector<std::pair<double, double>> ends;
  const Slopes slopes = slopes_of(p.container);
  if (!slopes.on) return ends;
  ends.push_back({0.0, slopes.wall[0].top});
  ends.push_back({slopes.wall[0].x0, 0.0});
  ends.push_back({p.container.width, slopes.wall[1].top});
  ends.push_back({slopes.wall[1].x0, 0.0});
  return ends;
}

}  // namespace

std::vector<int> arch_of_disks(const Packing& p) {
  std::vector<int> arch(p.size(), -1);
  const Arch_report report = analyse_arches(p);
  for (std::size_t k = 0; k < report.arches.size(); ++k)
    for (const std::size_t i : report.arches[k].disks) arch[i] = static_cast<int>(k);
  return arch;
}

std::vector<Support_bond> support_bonds(const Packing& p) {
  const Arch_report report = analyse_arches(p);
  std::map<std::pair<int, int>, Bond_type> arch_pairs;  // (low id, high id)
  for (std::size_t k = 0; k < report.arches.size(); ++k) {
    const auto& d = report.arches[k].disks;
    const auto type = report.blocking && *report.blocking == k ? Bond_type::blocking_arch : Bond_type::arch;
    for (std::size_t m = 0; m + 1 < d.size(); ++m)
      arch_pairs[{static_cast<int>(std::min(d[m], d[m + 1])), static_cast<int>(std::max(d[m], d[m + 1]))}] = type;
  }
  std::vector<Support_bond> out;
  std::map<std::pair<int, int>, bool> seen;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (const Support s : {p.s1[i], p.s2[i]}) {
      if (!is_disk(s) && !is_obstacle(s)) continue;
      const int a = static_cast<int>(i), b = is_obstacle(s) ? static_cast<int>(p.size()) + obstacle_index(s) : s;
      const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
      if (seen[key]) continue;
      seen[key] = true;
      const auto it = arch_pairs.find(key);
      out.push_back({a, b, it == arch_pairs.end() ? Bond_type::support : it->second});
    }
  std::sort(out.begin(), out.end(),
            [](const Support_bond& x, const Support_bond& y) { return std::pair(x.a, x.b) < std::pair(y.a, y.b); });
  return out;
}

std::string format_lammps_dump(const Packing& p) {
  const auto arch = arch_of_disks(p);
  const auto& obstacles = p.container.obstacles;
  std::string out = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" + std::to_string(p.size() + obstacles.size()) +
                    "\n" + box_bounds(p);
  out += "ITEM: ATOMS id type radius x y z s1 s2 arch\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    out += std::to_string(i + 1) + " 1 " + format_double(p.r[i]) + " " + format_double(p.x[i]) + " " +
           format_double(p.y[i]) + " 0 " + support_code(p, p.s1[i], 1) + " " + support_code(p, p.s2[i], 1) + " " +
           std::to_string(arch[i]) + "\n";
  // The obstacles: fixed disks of type 2, after the disks.
  for (std::size_t k = 0; k < obstacles.size(); ++k)
    out += std::to_string(p.size() + k + 1) + " 2 " + format_double(obstacles[k].radius) + " " +
           format_double(obstacles[k].x) + " " + format_double(obstacles[k].y) + " 0 -1 -1 -1\n";
  return out;
}

std::string format_lammps_contacts(const Packing& p) {
  const auto contacts = support_bonds(p);
  std::string out =
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF BONDS\n" + std::to_string(contacts.size()) + "\n" + box_bounds(p);
  out += "ITEM: BONDS index ParticleIdentifiers.A ParticleIdentifiers.B BondType\n";
  for (std::size_t k = 0; k < contacts.size(); ++k)
    out += std::to_string(k + 1) + " " + std::to_string(contacts[k].a + 1) + " " + std::to_string(contacts[k].b + 1) +
           " " + std::to_string(static_cast<int>(contacts[k].type)) + "\n";
  return out;
}

std::string format_vtp(const Packing& p) {
  const auto contacts = support_bonds(p);
  const auto arch = arch_of_disks(p);
  const std::size_t n = p.size();
  // After the disks: the obstacles (points with their radius, vertices as the disks), then
  // the hopper walls' ends (radius 0), joined by one line per wall.
  const auto& obstacles = p.container.obstacles;
  const auto ends = wall_ends(p);
  const std::size_t disks = n + obstacles.size(), points = disks + ends.size(), walls = ends.size() / 2;
  std::vector<double> px(p.x), py(p.y), pr(p.r);
  for (const Obstacle& o : obstacles) px.push_back(o.x), py.push_back(o.y), pr.push_back(o.radius);
  for (const auto& [x, y] : ends) px.push_back(x), py.push_back(y), pr.push_back(0.0);
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  out += "<Piece NumberOfPoints=\"" + std::to_string(points) + "\" NumberOfVerts=\"" + std::to_string(disks) +
         "\" NumberOfLines=\"" + std::to_string(contacts.size() + walls) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < points; ++i) out += format_double(px[i]) + " " + format_double(py[i]) + " 0\n";
  out += "</DataArray>\n</Points>\n<PointData Scalars=\"radius\">\n";
  out += "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < points; ++i) out += format_double(pr[i]) + "\n";
  const auto int_array = [&](const char* name, auto value) {
    out += std::string("</DataArray>\n<DataArray type=\"Int32\" Name=\"") + name + "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < points; ++i) out += value(i) + "\n";
  };
  int_array("id", [](std::size_t i) { return std::to_string(i); });
  int_array("s1", [&](std::size_t i) { return i < n ? support_code(p, p.s1[i], 0) : std::string("-1"); });
  int_array("s2", [&](std::size_t i) { return i < n ? support_code(p, p.s2[i], 0) : std::string("-1"); });
  int_array("arch", [&](std::size_t i) { return i < n ? std::to_string(arch[i]) : std::string("-1"); });
  // What a point is (only beyond the flat box): 1 a disk, 2 an obstacle, 3 a wall's end.
  if (points > n)
    int_array("kind", [&](std::size_t i) { return std::string(i < n ? "1" : i < disks ? "2" : "3"); });
  out += "</DataArray>\n</PointData>\n";
  out += "<CellData>\n<DataArray type=\"Int32\" Name=\"BondType\" format=\"ascii\">\n";
  // Cells are the vertices first, then the lines: the vertices get 0 ("a disk"), the
  // hopper walls 4.
  for (std::size_t i = 0; i < disks; ++i) out += "0\n";
  for (const auto& c : contacts) out += std::to_string(static_cast<int>(c.type)) + "\n";
  for (std::size_t w = 0; w < walls; ++w) out += "4\n";
  out += "</DataArray>\n</CellData>\n";
  out += "<Verts>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < disks; ++i) out += std::to_string(i) + "\n";
  out += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < disks; ++i) out += std::to_string(i + 1) + "\n";
  out += "</DataArray>\n</Verts>\n<Lines>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& c : contacts) out += std::to_string(c.a) + " " + std::to_string(c.b) + "\n";
  for (std::size_t w = 0; w < walls; ++w)
    out += std::to_string(disks + 2 * w) + " " + std::to_string(disks + 2 * w + 1) + "\n";
  out += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < contacts.size() + walls; ++k) out += std::to_string(2 * (k + 1)) + "\n";
  out += "</DataArray>\n</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return out;
}

void export_packing(const Packing& p, const std::filesystem::path& prefix) {
  const std::string dump = format_lammps_dump(p), contacts = format_lammps_contacts(p), vtp = format_vtp(p);
  io::write_file_atomically(prefix.string() + ".dump", dump);
  io::write_file_atomically(prefix.string() + ".contacts.dump", contacts);
  io::write_file_atomically(prefix.string() + ".vtp", vtp);
}

}  // namespace silo::analysis
