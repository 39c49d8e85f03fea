// Crash-safe output: content is written to a temporary file in the same folder,
// flushed to disk, then renamed over the target, so a reader (or a resumed run)
// sees either the previous file or the complete new one, never a partial one.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

namespace silo::io {

// Writes `content` to `path` atomically; throws silo::Error naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// Reads a whole file; throws silo::Error naming the path if it cannot be read.
std::string read_file(const std::filesystem::path& path);

// Shortest decimal text that reads back as exactly the same double.
std::string format_double(double value);

}  // namespace silo::io
