// Shared helpers for the tests: running the silo binary, temporary folders, hashing.
#pragma once
#include <sys/wait.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>

namespace silo::test {

struct Run_result {
  int exit_code;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline std::filesystem::path temp_dir(const std::string& name) {
  static std::random_device rd;
  auto dir = std::filesystem::temp_directory_path() / ("silo-test-" + name + "-" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `PREFIX silo ARGS` capturing stdout and stderr.
inline Run_result run_silo_with_prefix(const std::string& prefix, const std::string& args) {
  const auto dir = temp_dir("run");
  const auto out = dir / "stdout", err = dir / "stderr";
  const std::string cmd = prefix + std::string(SILO_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  Run_result r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  std::filesystem::remove_all(dir);
  return r;
}

// Runs `silo ARGS` capturing stdout and stderr.
inline Run_result run_silo(const std::string& args) { return run_silo_with_prefix("", args); }

// Runs `silo ARGS` under `timeout -s KILL SECONDS`, so a hang ends as exit 137.
inline Run_result run_silo_limited(const std::string& args, int seconds) {
  return run_silo_with_prefix("timeout -s KILL " + std::to_string(seconds) + " ", args);
}

inline std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// Every regular file under `dir`, by its path relative to `dir`, with its bytes.
inline std::map<std::string, std::string> folder_files(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[std::filesystem::relative(e.path(), dir).string()] = slurp(e.path());
  return files;
}

inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace silo::test
