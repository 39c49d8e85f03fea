// Packing file, text version 1 (docs/formats.md):
//   # silo-packing 1
//   # width=24.78 aperture=0 periodic=0 [key=value ...]
//   id,x,y,r,s1,s2
//   0,12.25,0.5,0.5,base,
// Numbers are written in shortest round-trip form, so reading gives back the same
// doubles. The reader rejects a malformed file with "FILE:LINE: what is wrong".
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "core/packing.h"

namespace silo::io {

// Text of a packing file.
std::string format_packing(const Packing& packing);

// Parses packing text; `source` names it in error messages. Structural checks
// only: header, columns, numbers (finite, r > 0), contiguous ids, supports that
// name an existing other disk or base/left/right. Geometry (overlaps, disks
// outside the box) is judged by `silo check`, which needs to read such files.
Packing parse_packing(std::string_view text, const std::string& source);

// Reads and parses a file.
Packing read_packing(const std::filesystem::path& path);

// Writes atomically (temporary file + rename).
void write_packing(const std::filesystem::path& path, const Packing& packing);

// "base", "left", "right", "" or the disk id.
std::string support_to_string(Support s);

}  // namespace silo::io
