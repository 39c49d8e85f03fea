#include "core/io/export.h"

#include <algorithm>

#include "core/io/atomic_file.h"

namespace silo::io {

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
}  // namespace

std::vector<std::pair<int, int>> support_contacts(const Packing& p) {
  std::vector<std::pair<int, int>> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (const Support s : {p.s1[i], p.s2[i]})
      if (is_disk(s)) out.emplace_back(static_cast<int>(i), s);
  return out;
}

std::string format_lammps_dump(const Packing& p) {
  std::string out = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" + std::to_string(p.size()) + "\n" + box_bounds(p);
  out += "ITEM: ATOMS id type radius x y z\n";
  for (std::size_t i = 0; i < p.size(); ++i)
    out += std::to_string(i + 1) + " 1 " + format_double(p.r[i]) + " " + format_double(p.x[i]) + " " +
           format_double(p.y[i]) + " 0\n";
  return out;
}

std::string format_lammps_contacts(const Packing& p) {
  const auto contacts = support_contacts(p);
  std::string out = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ENTRIES\n" + std::to_string(contacts.size()) + "\n" + box_bounds(p);
  out += "ITEM: ENTRIES index atom1 atom2\n";
  for (std::size_t k = 0; k < contacts.size(); ++k)
    out += std::to_string(k + 1) + " " + std::to_string(contacts[k].first + 1) + " " +
           std::to_string(contacts[k].second + 1) + "\n";
  return out;
}

std::string format_vtp(const Packing& p) {
  const auto contacts = support_contacts(p);
  const std::size_t n = p.size();
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  out += "<Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" + std::to_string(n) +
         "\" NumberOfLines=\"" + std::to_string(contacts.size()) + "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out += format_double(p.x[i]) + " " + format_double(p.y[i]) + " 0\n";
  out += "</DataArray>\n</Points>\n<PointData Scalars=\"radius\">\n";
  out += "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out += format_double(p.r[i]) + "\n";
  out += "</DataArray>\n<DataArray type=\"Int32\" Name=\"id\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out += std::to_string(i) + "\n";
  out += "</DataArray>\n</PointData>\n";
  out += "<Verts>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out += std::to_string(i) + "\n";
  out += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out += std::to_string(i + 1) + "\n";
  out += "</DataArray>\n</Verts>\n<Lines>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& [a, b] : contacts) out += std::to_string(a) + " " + std::to_string(b) + "\n";
  out += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < contacts.size(); ++k) out += std::to_string(2 * (k + 1)) + "\n";
  out += "</DataArray>\n</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return out;
}

void export_packing(const Packing& p, const std::filesystem::path& prefix) {
  write_file_atomically(prefix.string() + ".dump", format_lammps_dump(p));
  write_file_atomically(prefix.string() + ".contacts.dump", format_lammps_contacts(p));
  write_file_atomically(prefix.string() + ".vtp", format_vtp(p));
}

}  // namespace silo::io
