// Standalone driver for the fuzz targets where libFuzzer is not available (GCC):
// replays every file given on the command line, and every file inside each folder
// given, through LLVMFuzzerTestOneInput. A crash, a sanitizer report or abort()
// in the target fails the run, exactly as under libFuzzer; exit 0 means every
// input was handled. Flags that libFuzzer would take (-max_total_time=...) are
// ignored, so the same command line works with both builds.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

int replay(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "replay: cannot read %s\n", file.c_str());
    return 1;
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.starts_with("-")) continue;  // a libFuzzer flag
    const std::filesystem::path path(arg);
    if (std::filesystem::is_directory(path)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(path))
        if (e.is_regular_file()) files.push_back(e.path());
    } else {
      files.push_back(path);
    }
  }
  std::sort(files.begin(), files.end());
  int status = 0;
  for (const auto& f : files) status |= replay(f);
  std::fprintf(stderr, "replay: %zu input(s) replayed\n", files.size());
  return status;
}
