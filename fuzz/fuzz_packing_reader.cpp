// libFuzzer target for the packing reader. A silo::Error is the expected outcome
// of bad input; any other exception, a crash or a sanitizer report is a bug.
// Accepted input must also round-trip: format_packing(parse(x)) parses back to
// the same packing, and the geometric check runs without crashing.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.h"
#include "core/io/packing_checks.h"
#include "core/io/packing_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  silo::Packing packing;
  try {
    packing = silo::io::parse_packing(text, "fuzz.csv");
  } catch (const silo::Error&) {
    return 0;
  }
  const std::string written = silo::io::format_packing(packing);  // must not throw for accepted input
  const silo::Packing again = silo::io::parse_packing(written, "roundtrip.csv");
  if (silo::io::format_packing(again) != written) std::abort();
  try {
    silo::io::require_inside_and_disjoint(packing, "fuzz.csv");
  } catch (const silo::Error&) {
  }
  return 0;
}
