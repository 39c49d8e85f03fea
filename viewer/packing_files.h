// The page of `silo view` for packing files (docs/viewer.md): one group of snapshots, in
// the order given; disks matched between consecutive files by match_disks (displacements,
// removed disks); per-disk fields from CSV files or `silo structure` folders; the density
// overlays of the five families comparing the first file ("before") with the last ("after")
// on the same cells (the column only when some packing has an aperture). Reads and checks
// every file; writes nothing (write_viewer_page does).
#pragma once
#include <string>
#include <vector>

#include "viewer/viewer_page.h"

namespace silo::viewer {

struct Files_view_options {
  std::vector<std::string> packings;  // packing files, in order
  std::vector<std::string> fields;    // the k-th goes with the k-th packing (at most one each)
  std::string title;                  // empty: from the file names
  double rho = 1.0, dtheta = 10.0;    // density overlays: ring thickness (d), sector opening (degrees)
  bool density = true;
  bool structure = false;  // also the per-disk structure fields (structure_fields)
};

// Throws silo::Error naming the file or option.
Viewer_data view_of_files(const Files_view_options& options);

}  // namespace silo::viewer
