// Structure of one packing, per disk and per region (docs/structure.md):
// - cells: the radical (power) tessellation of the disks clipped to the region
//   [0, W] x [0, y_top] (geometry/power_cells.h); cell_area, local_phi = pi r^2 / cell_area,
//   and whether the cell reaches the top of the region (the free surface);
// - contacts: pairs of disks whose surfaces are within the contact tolerance (1e-9 d),
//   found among the power neighbours; wall and base contacts counted apart;
// - bond order: |psi6| per disk, neighbours weighted by the length of the shared cell edge
//   (or, as options, equal weights over cell neighbours or over contacts);
// - fabric: the tensor <n n> of the contact normals over a region, its eigenvalues (they sum
//   to 1), anisotropy 2 (l1 - l2) and the direction of the major axis (Eigen);
// - the arch each disk belongs to (analysis/arches.h).
// Regions: the whole packing, the bulk window of the packing fraction (packing_fraction.h),
// the cone 60 <= theta < 120 about the outlet up to radius W/2 (as density family (c)), and
// the bands within `wall_band` of either wall. A disk belongs to a region by its center, a
// contact by its contact point.
//
// Read-only on packings; no I/O. Throws silo::Error (one line naming the disk or value) for
// an impossible request: no disks, a disk outside the region, y_top below the highest disk top,
// or overlapping disks that hide a cell.
#pragma once
#include <complex>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "analysis/arches.h"
#include "core/packing.h"
#include "geometry/power_cells.h"

namespace silo::analysis {

// Weights of the neighbours in psi6_i = |sum_j w_j exp(6 i theta_ij)| / sum_j w_j.
enum class Psi6_weighting {
  cell_edges,      // w_j = length of the cell edge shared with j (Mickel et al. 2013; default)
  cell_neighbors,  // w_j = 1 for every disk sharing a cell edge longer than 1e-9 d
  contacts,        // w_j = 1 for every disk in contact
};
// "cell-edges" | "cell-neighbors" | "contacts".
std::string_view psi6_weighting_name(Psi6_weighting w);
// Inverse of psi6_weighting_name; throws silo::Error "WHAT = VALUE must be ...".
Psi6_weighting parse_psi6_weighting(std::string_view name, std::string_view what);

struct Structure_options {
  // Top of the region; NaN: the highest disk top. Must be at least that top.
  double y_top = std::numeric_limits<double>::quiet_NaN();
  double contact_tolerance = 1e-9;  // largest surface gap that is a contact, in d
  double wall_band = 2.0;           // width of the near-wall regions, in d
  double bulk_margin = 2.0;         // margin of the bulk window (packing_fraction.h)
  Psi6_weighting psi6 = Psi6_weighting::cell_edges;
};

struct Region_box {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
};

// One contact of disk i: with disk j (j >= 0; its image at x-shift `shift_x` in a periodic
// container) or with a wall or the base (j = support_left / support_right / support_base).
struct Contact {
  std::size_t i = 0;
  Support j = support_none;
  double shift_x = 0;
  double nx = 0, ny = 0;  // unit normal from c_i toward the other body
  double px = 0, py = 0;  // contact point c_i + r_i n (x wrapped into [0, W) if periodic)
  double gap = 0;         // surface distance (negative: overlap)
};

// The fabric tensor <n n> of a set of contact normals.
struct Fabric {
  std::size_t contacts = 0;
  double xx = 0, xy = 0, yy = 0;  // components of <n n> (xx + yy = 1); all NaN for no contacts
  double major = 0, minor = 0;    // eigenvalues, major >= minor, summing to 1
  double anisotropy = 0;          // 2 (major - minor), in [0, 2]: 0 isotropic
  double direction_deg = 0;       // angle of the major eigenvector from +x, in [0, 180)
};

// Fabric of the unit normals (nx[k], ny[k]); NaN fields when there are none.
Fabric fabric_tensor(std::span<const double> nx, std::span<const double> ny);

enum class Structure_region { all, bulk, cone, walls };
inline constexpr Structure_region structure_regions[] = {Structure_region::all, Structure_region::bulk,
                                                         Structure_region::cone, Structure_region::walls};
std::string_view region_name(Structure_region region);  // "all", "bulk", "cone", "walls"

// Averages over the disks whose centers lie in a region (NaN where there are none).
struct Region_summary {
  std::size_t disks = 0;
  double mean_coordination = 0;  // disk-disk contacts per disk
  double psi6_mean = 0;          // mean of |psi6|
  double mean_local_phi = 0;     // over the disks whose cells do not reach the free surface
  double phi = 0;                // sum pi r^2 / sum cell_area over the same disks
  Fabric fabric;                 // disk-disk contacts whose contact point lies in the region
};

struct Packing_structure {
  Region_box region;  // the tessellated region [0, W] x [0, y_top]
  bool periodic = false;

  // Per disk (index = disk id).
  std::vector<double> cell_area, local_phi, psi6;  // psi6: |psi6_i|
  std::vector<std::complex<double>> psi6_complex;  // psi6_i itself (0 for a disk without neighbours)
  std::vector<std::uint8_t> free_surface;  // 1 if the cell has an edge on y = y_top
  std::vector<int> coordination;           // disk-disk contacts
  std::vector<int> wall_contacts;          // contacts with a side wall, a hopper wall or an obstacle
  std::vector<int> base_contacts;          // 1 if the disk touches the base (not over the aperture)
  std::vector<int> arch;                   // index into Arch_report::arches, -1 if none

  // Bit (1 << Structure_region) set when the disk's center lies in that region.
  std::vector<std::uint8_t> region_mask;

  std::vector<Contact> contacts;           // disk-disk contacts, each once (i < j, or i = j and shift > 0)
  std::vector<Contact> boundary_contacts;  // contacts with the walls and the base
  geo::Power_cells cells;                  // the clipped cells with their edges

  double psi6_global = 0;                                // |mean of the complex psi6_i| over all disks
  double phi = 0;                                        // sum pi r^2 / region area
  double cell_area_sum = 0;                              // equals the region area up to rounding (the cells tile it)
  Region_summary regions[std::size(structure_regions)];  // indexed by Structure_region
  const Region_summary& summary(Structure_region r) const { return regions[static_cast<int>(r)]; }
};

// The structure of `packing` (see the header comment); `arches` is analyse_arches(packing),
// passed in when the caller already has it.
Packing_structure analyse_structure(const Packing& packing, const Arch_report& arches,
                                    const Structure_options& options = {});
Packing_structure analyse_structure(const Packing& packing, const Structure_options& options = {});

// CSV text, numbers round-trip exact (format_double), NaN written as "nan":
// disks:    id,x,y,r,cell_area,local_phi,free_surface,coordination,wall_contacts,base_contacts,psi6,arch,
//           bulk,cone,walls   (the last three: 1 if the center lies in that region)
// contacts: i,j,shift_x,nx,ny,px,py,gap   (j a disk id, or left / right / base)
// cells:    id,vertex,x,y,bound   (vertices counter-clockwise; bound: what bounds the edge to
//           the next vertex, a disk id or left / right / bottom / top)
std::string format_structure_disks_csv(const Packing& packing, const Packing_structure& s);
std::string format_structure_contacts_csv(const Packing_structure& s);
std::string format_structure_cells_csv(const Packing_structure& s);

}  // namespace silo::analysis
