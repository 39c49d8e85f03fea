// libFuzzer target for the scene loader. A silo::Error is the expected outcome of
// bad input; any other exception, a crash or a sanitizer report is a bug. An
// accepted scene, and every point of an accepted sweep, must round-trip through
// scene_to_toml unchanged.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.h"
#include "study/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  silo::study::Scene scene;
  try {
    scene = silo::study::parse_scene(text, "fuzz.toml");
  } catch (const silo::Error&) {
    // A scene with [[sweep]] tables: every point loaded and validated, and each round-trips.
    try {
      if (const auto sweep = silo::study::parse_sweep(text, "fuzz.toml", "fuzz"))
        for (const auto& point : sweep->points)
          if (!(silo::study::parse_scene(silo::study::scene_to_toml(point.scene), "roundtrip.toml") == point.scene))
            std::abort();
    } catch (const silo::Error&) {
    }
    return 0;
  }
  const silo::study::Scene again = silo::study::parse_scene(silo::study::scene_to_toml(scene), "roundtrip.toml");
  if (!(again == scene)) std::abort();
  return 0;
}
