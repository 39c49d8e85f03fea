// What a silo folder holds that silo wrote (docs/formats.md, "The record of a folder").
//
// A folder-writing command (silo run, ensemble, discharge-ensemble, Python's silo.run) keeps
// DIR/.silo.files, next to its lock: every file it writes there with the FNV-1a digest and size
// of its bytes, and every temporary file it is about to create. While the folder is open
// (Folder_record below, taken with the folder's lock), io::write_file_atomically and io::read_file
// consult it for every path inside DIR:
//  - a write replaces only a file of the record (or a new path); a file silo did not write is
//    refused by name, and so is a path that leaves DIR through a symbolic link;
//  - a read of a recorded file compares its bytes with the recorded digest, once per process
//    (files this process wrote are known), and refuses a changed file by name;
//  - removing and renaming (remove_recorded, remove_recorded_tree, rename_recorded_folder) touch
//    recorded files only; stale temporaries are those the record announced.
// The packing files' own bytes are not touched: the digests are the record's.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

namespace silo::io {

class Folder_record {
 public:
  enum class Mode {
    own,   // the folder's writer (under its lock): decides whether DIR may be written, see below
    join,  // an MPI rank other than 0 writing into the folder rank 0 owns: records only
  };
  // Mode::own: DIR with a record is opened as it is; DIR empty (or only the lock) gets a new
  // record; DIR of an earlier version (no record, but a scene.toml, manifest.csv, phi_vs_tap.csv or
  // discharge-D*.csv silo writes) is adopted: the files the study writes or reads there become its
  // own as it touches them. Any other non-empty DIR is refused: "DIR: holds files silo did not
  // write (NAME, ...); ...". The record file is written at the first write, so a refused command
  // leaves none.
  // A folder inside (or equal to) one already open in this process shares that record.
  Folder_record(const std::filesystem::path& dir, Mode mode);
  ~Folder_record();  // compacts the record (Mode::own) and closes the folder
  Folder_record(const Folder_record&) = delete;
  Folder_record& operator=(const Folder_record&) = delete;
  static constexpr const char* file_name = ".silo.files";
  struct State;

 private:
  std::shared_ptr<State> state_;
};

// Removes `path` if the record of an open folder holds it; returns whether it did. A path in no
// open folder, or not recorded, is left as it is.
bool remove_recorded(const std::filesystem::path& path);
// Removes the recorded files under the folder `dir`, then its subfolders left empty and `dir`
// itself if empty. With `require_empty`, throws naming the first file left ("a file silo did not
// write is in the way"). Returns whether `dir` is gone.
bool remove_recorded_tree(const std::filesystem::path& dir, bool require_empty);
// Renames the folder `from` to `to` (both inside one open folder) and its entries with it.
void rename_recorded_folder(const std::filesystem::path& from, const std::filesystem::path& to);

// For the command line: remember the identity (device, inode) of every file io::read_file reads
// outside an open folder, so that write_file_atomically refuses to replace one of this command's
// inputs ("OUT: is the input FILE of this command"). Python does not track: a script may rewrite
// its files.
void track_inputs(bool on);
// Forget an input that the command means to rewrite (study-accuracy --update).
void forget_input(const std::filesystem::path& path);

namespace record_detail {  // hooks of core/io/atomic_file.cpp
struct Claim {
  std::shared_ptr<Folder_record::State> state;
  std::string name;  // the target relative to the folder
};
// Before a write of `path` (whose end of links is `target`): checks it and returns the folder's
// claim (no state outside open folders). Throws naming `path` if refused.
Claim claim_output(const std::filesystem::path& path, const std::filesystem::path& target);
void announce_temporary(const Claim& c, const std::filesystem::path& temp);
void forget_temporary(const Claim& c, const std::filesystem::path& temp) noexcept;
// After the temporary file is complete and before it is renamed over the target.
void record_written(const Claim& c, const std::string& digest, unsigned long long size);
// After `text` was read from `path` (regular file, `dev`/`ino` its identity).
void check_read(const std::filesystem::path& path, const std::string& text, unsigned long long dev,
                unsigned long long ino);
// 64-bit FNV-1a, continued from `h`.
inline unsigned long long fnv1a(unsigned long long h, const char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 0x100000001b3ull;
  return h;
}
constexpr unsigned long long fnv1a_start = 0xcbf29ce484222325ull;
std::string hex16(unsigned long long h);
bool is_stale_temporary_name(const std::string& name);
}  // namespace record_detail

}  // namespace silo::io
