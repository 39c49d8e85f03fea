#include "core/io/folder_record.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/io/folder_lock.h"

namespace silo::io {

namespace fs = std::filesystem;

struct Folder_record::State {
  fs::path root;     // canonical
  fs::path lexical;  // absolute, as given
  fs::path journal;
  bool adopted = false;
  std::mutex m;
  struct Entry {
    std::string digest, previous;  // previous: the version before (a kill between record and rename)
    unsigned long long size = 0, previous_size = 0;
    bool verified = false;  // written by this process, or its bytes compared once
  };
  std::map<std::string, Entry> files;
  std::set<std::string> temporaries;
  std::uintmax_t replayed = 0;  // bytes of the journal read
  int fd = -1;                  // the journal, open for appending
  int users = 0;                // Folder_record objects sharing it (guarded by the registry's mutex)
  bool compacts = false;        // opened as the folder's writer: compacted when the last user ends

  std::string where() const { return (root / Folder_record::file_name).string(); }
  void replay(bool whole);
  void apply(const std::string& line, std::size_t number);
  void append(const std::string& line);
  Entry* find(const std::string& name) {
    auto it = files.find(name);
    if (it == files.end()) {
      replay(false);  // another rank may have written it
      it = files.find(name);
    }
    return it == files.end() ? nullptr : &it->second;
  }
};

using State = Folder_record::State;

namespace record_detail {

std::string hex16(unsigned long long h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", h);
  return buf;
}

bool is_stale_temporary_name(const std::string& name);

}  // namespace record_detail

namespace {

std::mutex registry_mutex;
std::vector<std::shared_ptr<Folder_record::State>> open_folders;
std::atomic<int> open_count{0};

std::atomic<bool> tracking{false};
std::mutex inputs_mutex;
std::map<std::pair<unsigned long long, unsigned long long>, std::string> inputs;

std::string escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else
      out += c;
  }
  return out;
}

std::string unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\\' || i + 1 == s.size()) {
      out += s[i];
      continue;
    }
    const char c = s[++i];
    out += c == 'n' ? '\n' : c == 't' ? '\t' : c;
  }
  return out;
}

fs::path canonical_of(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  if (ec) return p.lexically_normal();
  fs::path c = fs::weakly_canonical(a, ec);
  return ec ? a.lexically_normal() : c;
}

// `p` relative to `root` if inside it (not the root itself), else "".
std::string inside(const fs::path& p, const fs::path& root) {
  const fs::path rel = p.lexically_relative(root);
  if (rel.empty() || rel == ".") return {};
  const std::string s = rel.generic_string();
  if (s == ".." || s.rfind("../", 0) == 0) return {};
  return s;
}

// The innermost open folder holding `canonical`, and the path relative to it.
std::shared_ptr<Folder_record::State> folder_of(const fs::path& canonical, std::string& name) {
  std::lock_guard<std::mutex> g(registry_mutex);
  std::shared_ptr<Folder_record::State> best;
  for (const auto& s : open_folders) {
    const std::string rel = inside(canonical, s->root);
    if (!rel.empty() && (!best || s->root.native().size() > best->root.native().size())) {
      best = s;
      name = rel;
    }
  }
  return best;
}

bool under_prefix(const std::string& name, const std::string& folder) {
  return folder.empty() || (name.size() > folder.size() && name.compare(0, folder.size(), folder) == 0 &&
                            name[folder.size()] == '/');
}

// Names silo writes at the top of a folder: a folder holding one of them and no record is a
// study folder of an earlier version (docs/formats.md).
bool is_earlier_versions_file(const std::string& name) {
  if (name == "scene.toml" || name == "manifest.csv" || name == "phi_vs_tap.csv" || name == "summary.json")
    return true;
  return name.rfind("discharge-D", 0) == 0 && name.size() > 4 && name.compare(name.size() - 4, 4, ".csv") == 0;
}

}  // namespace

void Folder_record::State::apply(const std::string& line, std::size_t number) {
  const auto bad = [&] {
    throw Error(where() + ":" + std::to_string(number) + ": not a line of a silo record ('" + line.substr(0, 80) +
                "'); remove the study folder to run it again");
  };
  if (line.empty()) return;
  if (line == "silo-files 1") return;
  if (line == "A") {
    adopted = true;
    return;
  }
  if (line.size() < 3 || line[1] != ' ') bad();
  const std::string rest = line.substr(2);
  switch (line[0]) {
    case 'F': {
      if (rest.size() < 19 || rest[16] != ' ') bad();
      const std::string digest = rest.substr(0, 16);
      const auto space = rest.find(' ', 17);
      if (space == std::string::npos) bad();
      const unsigned long long size = std::strtoull(rest.substr(17, space - 17).c_str(), nullptr, 10);
      Entry& e = files[unescape(rest.substr(space + 1))];
      if (e.digest == digest && e.size == size) return;
      e.previous = e.digest;
      e.previous_size = e.size;
      e.digest = digest;
      e.size = size;
      e.verified = false;
      return;
    }
    case 'T':
      temporaries.insert(unescape(rest));
      return;
    case 'D':
      files.erase(unescape(rest));
      return;
    case 'R': {
      const auto tab = rest.find('\t');
      if (tab == std::string::npos) bad();
      const std::string from = unescape(rest.substr(0, tab)), to = unescape(rest.substr(tab + 1));
      std::vector<std::pair<std::string, Entry>> moved;
      for (auto it = files.begin(); it != files.end();) {
        if (under_prefix(it->first, from)) {
          moved.emplace_back(to + it->first.substr(from.size()), it->second);
          it = files.erase(it);
        } else {
          ++it;
        }
      }
      for (auto& m : moved) files[m.first] = m.second;
      return;
    }
    default:
      bad();
  }
}

void Folder_record::State::replay(bool whole) {
  if (whole) replayed = 0;
  const int in = ::open(journal.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (in < 0) return;
  struct stat st {};
  if (::fstat(in, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(in);
    throw Error(where() + ": is not a regular file");
  }
  std::string text;
  char chunk[1 << 15];
  for (std::uintmax_t at = replayed;;) {
    const ssize_t got = ::pread(in, chunk, sizeof chunk, static_cast<off_t>(at));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    text.append(chunk, static_cast<std::size_t>(got));
    at += static_cast<std::uintmax_t>(got);
  }
  ::close(in);
  if (replayed == 0 && !text.empty() && text.rfind("silo-files 1\n", 0) != 0)
    throw Error(where() + ":1: not a silo record (expected 'silo-files 1'); remove the study folder to run it again");
  std::size_t start = 0, number = 0;
  for (std::size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1)
    apply(text.substr(start, nl - start), ++number);
  replayed += start;  // a line being written by another process is read next time
}

void Folder_record::State::append(const std::string& line) {
  if (fd < 0) {
    fd = ::open(journal.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0644);
    std::string head;
    if (fd >= 0) {
      head = "silo-files 1\n";
    } else if (errno == EEXIST) {
      fd = ::open(journal.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC | O_NOFOLLOW);
    }
    if (fd < 0) throw File_error(where() + ": cannot write the folder's record: " + std::strerror(errno), errno);
    if (!head.empty()) {
      if (::write(fd, head.data(), head.size()) != static_cast<ssize_t>(head.size()))
        throw File_error(where() + ": cannot write the folder's record: " + std::strerror(errno), errno);
      if (replayed == 0) replayed = head.size();
    }
  }
  const std::string text = line + "\n";
  const ssize_t n = ::write(fd, text.data(), text.size());  // one write: lines of several ranks do not mix
  if (n != static_cast<ssize_t>(text.size()))
    throw File_error(where() + ": cannot write the folder's record: " + std::strerror(errno), errno);
  const off_t end = ::lseek(fd, 0, SEEK_CUR);
  if (end >= 0 && static_cast<std::uintmax_t>(end) == replayed + text.size()) replayed = static_cast<std::uintmax_t>(end);
}

Folder_record::Folder_record(const fs::path& dir, Mode mode) {
  const fs::path root = canonical_of(dir);
  std::lock_guard<std::mutex> registry(registry_mutex);
  // A folder inside one open already (a study's ensembles/, a lock taken in a process that
  // holds the folder): that record is shared.
  for (const auto& o : open_folders)
    if (o->root == root || !inside(root, o->root).empty()) {
      state_ = o;
      ++o->users;
      return;
    }
  state_ = std::make_shared<State>();
  State& s = *state_;
  std::error_code ec;
  s.lexical = fs::absolute(dir, ec).lexically_normal();
  s.root = root;
  s.journal = s.root / file_name;
  s.compacts = mode == Mode::own;
  if (mode == Mode::own) {
    if (fs::exists(fs::symlink_status(s.journal, ec))) {
      s.replay(true);
    } else {
      std::vector<std::string> foreign;
      bool earlier = false;
      for (const auto& e : fs::directory_iterator(s.root, ec)) {
        const std::string name = e.path().filename().string();
        if (name == Folder_lock::file_name) continue;
        if (is_earlier_versions_file(name) && e.is_regular_file(ec)) earlier = true;
        foreign.push_back(name);
      }
      if (!foreign.empty() && !earlier) {
        std::sort(foreign.begin(), foreign.end());
        std::string list;
        for (std::size_t k = 0; k < foreign.size() && k < 3; ++k) list += (k ? ", " : "") + foreign[k];
        if (foreign.size() > 3) list += ", and " + std::to_string(foreign.size() - 3) + " more";
        throw Error(dir.string() + ": holds files silo did not write (" + list +
                    "); refusing to write into it (choose an empty or new folder)");
      }
      if (earlier) {
        s.adopted = true;
        s.append("A");  // kept: the folder's older files stay adoptable on later runs
      }
    }
  }
  s.users = 1;
  open_folders.push_back(state_);
  ++open_count;
}

namespace {
void compact(Folder_record::State& s);
}

Folder_record::~Folder_record() {
  {
    std::lock_guard<std::mutex> g(registry_mutex);
    if (--state_->users > 0) return;
    open_folders.erase(std::remove(open_folders.begin(), open_folders.end(), state_), open_folders.end());
    --open_count;
  }
  State& s = *state_;
  std::lock_guard<std::mutex> g(s.m);
  if (s.fd >= 0) ::close(s.fd);
  s.fd = -1;
  if (!s.compacts) return;
  try {
    compact(s);
  } catch (...) {  // out of memory, a damaged record: the journal stays as it is, complete
  }
}

namespace {

void compact(Folder_record::State& s) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(s.journal, ec))) return;
  s.replay(false);  // what the other ranks added
  // Compacted: the current digest of each file, the temporaries still on disk.
  std::string text = s.adopted ? "silo-files 1\nA\n" : "silo-files 1\n";
  for (const auto& [name, e] : s.files) text += "F " + e.digest + " " + std::to_string(e.size) + " " + escape(name) + "\n";
  for (const auto& t : s.temporaries)
    if (fs::exists(fs::symlink_status(s.root / t, ec))) text += "T " + escape(t) + "\n";
  const fs::path next = s.root / (std::string(Folder_record::file_name) + ".new");
  const int out = ::open(next.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (out < 0) return;
  const bool ok = ::write(out, text.data(), text.size()) == static_cast<ssize_t>(text.size()) && ::fsync(out) == 0;
  ::close(out);
  if (!ok || ::rename(next.c_str(), s.journal.c_str()) != 0) ::unlink(next.c_str());
}

}  // namespace

namespace record_detail {

Claim claim_output(const fs::path& path, const fs::path& target) {
  struct stat st {};
  const bool exists = ::lstat(target.c_str(), &st) == 0;
  if (exists && tracking) {
    std::lock_guard<std::mutex> g(inputs_mutex);
    const auto it = inputs.find({static_cast<unsigned long long>(st.st_dev), static_cast<unsigned long long>(st.st_ino)});
    if (it != inputs.end())
      throw Error(path.string() + ": is the input " + it->second +
                  " of this command; refusing to replace it (choose another output)");
  }
  if (open_count == 0) return {};
  const fs::path canonical = canonical_of(target);
  Claim c;
  c.state = folder_of(canonical, c.name);
  if (!c.state) {
    // Given inside an open folder but leading out of it: a link in the folder.
    std::error_code ec;
    const fs::path given = fs::absolute(path, ec).lexically_normal();
    std::lock_guard<std::mutex> g(registry_mutex);
    for (const auto& s : open_folders)
      if (!inside(given, s->lexical).empty() || !inside(given, s->root).empty())
        throw Error(path.string() + ": leads out of the folder " + s->lexical.string() +
                    " through a symbolic link (to " + canonical.string() +
                    "); refusing to write through it (remove the link)");
    return {};
  }
  State& s = *c.state;
  if (c.name == Folder_record::file_name || c.name == Folder_lock::file_name)
    throw Error(path.string() + ": is the folder's own record; refusing to replace it");
  std::lock_guard<std::mutex> g(s.m);
  if (exists && !s.find(c.name) && !s.adopted)
    throw Error(path.string() + ": a file silo did not write (not in " + s.where() +
                "); refusing to replace it (move it away, or choose another --out)");
  return c;
}

void announce_temporary(const Claim& c, const fs::path& temp) {
  if (!c.state) return;
  const fs::path name = fs::path(c.name).parent_path() / temp.filename();
  std::lock_guard<std::mutex> g(c.state->m);
  c.state->append("T " + escape(name.generic_string()));
  c.state->temporaries.insert(name.generic_string());
}

void forget_temporary(const Claim& c, const fs::path& temp) noexcept {
  if (!c.state) return;
  try {  // called from destructors: out of memory here only leaves an entry that names no file
    const fs::path name = fs::path(c.name).parent_path() / temp.filename();
    std::lock_guard<std::mutex> g(c.state->m);
    c.state->temporaries.erase(name.generic_string());
  } catch (...) {
  }
}

void record_written(const Claim& c, const std::string& digest, unsigned long long size) {
  if (!c.state) return;
  State& s = *c.state;
  std::lock_guard<std::mutex> g(s.m);
  State::Entry& e = s.files[c.name];
  if (e.digest != digest || e.size != size) {
    e.previous = e.digest;
    e.previous_size = e.size;
  }
  e.digest = digest;
  e.size = size;
  e.verified = true;
  s.append("F " + digest + " " + std::to_string(size) + " " + escape(c.name));
}

void check_read(const fs::path& path, const std::string& text, unsigned long long dev, unsigned long long ino) {
  std::string name;
  std::shared_ptr<State> s = open_count == 0 ? nullptr : folder_of(canonical_of(path), name);
  if (!s) {
    if (tracking) {
      std::lock_guard<std::mutex> g(inputs_mutex);
      inputs.emplace(std::make_pair(dev, ino), path.string());
    }
    return;
  }
  State::Entry want;
  {
    std::lock_guard<std::mutex> g(s->m);
    State::Entry* e = s->find(name);
    if (!e) {
      // Not written by silo: an input the user placed here, or (in a folder of an earlier
      // version) a file of that version, which becomes the study's own as it is read.
      if (s->adopted) {
        State::Entry& n = s->files[name];
        n.digest = content_hash(text);
        n.size = text.size();
        n.verified = true;
        s->append("F " + n.digest + " " + std::to_string(n.size) + " " + escape(name));
      }
      return;
    }
    if (e->verified) return;
    want = *e;
  }
  const std::string got = content_hash(text);
  const auto matches = [&](const State::Entry& e) {
    return (got == e.digest && text.size() == e.size) ||
           (!e.previous.empty() && got == e.previous && text.size() == e.previous_size);
  };
  bool same = matches(want);
  if (!same) {  // another rank may have rewritten it since this one read the record
    std::lock_guard<std::mutex> g(s->m);
    s->replay(false);
    if (const State::Entry* e = s->find(name)) {
      want = *e;
      same = matches(want);
    }
  }
  if (!same)
    throw Error(path.string() + ": changed since silo wrote it (" + std::to_string(text.size()) + " bytes of digest " +
                got + ", recorded " + std::to_string(want.size) + " bytes of digest " + want.digest + " in " +
                s->where() + "); refusing to reuse it (restore it, or run the study into a new folder)");
  std::lock_guard<std::mutex> g(s->m);
  if (State::Entry* e = s->find(name)) e->verified = true;
}

}  // namespace record_detail

namespace {

// The temporaries the record announced under `folder` ("" = all) whose process is gone.
std::size_t remove_stale_temporaries_of(Folder_record::State& s, const std::string& folder) {
  std::lock_guard<std::mutex> g(s.m);
  s.replay(false);
  std::size_t removed = 0;
  for (auto it = s.temporaries.begin(); it != s.temporaries.end();) {
    struct stat st {};
    const fs::path file = s.root / *it;
    if (!under_prefix(*it, folder)) {
      ++it;
    } else if (::lstat(file.c_str(), &st) != 0) {
      it = s.temporaries.erase(it);  // renamed into place, or removed
    } else if (S_ISREG(st.st_mode) && record_detail::is_stale_temporary_name(file.filename().string())) {
      removed += ::unlink(file.c_str()) == 0;
      it = s.temporaries.erase(it);
    } else {
      ++it;
    }
  }
  return removed;
}

}  // namespace

bool remove_recorded(const fs::path& path) {
  std::string name;
  const std::shared_ptr<Folder_record::State> s = open_count == 0 ? nullptr : folder_of(canonical_of(path), name);
  if (!s) return false;
  std::lock_guard<std::mutex> g(s->m);
  if (!s->find(name)) return false;
  if (::unlink((s->root / name).c_str()) != 0 && errno != ENOENT) return false;
  s->files.erase(name);
  s->append("D " + escape(name));
  return true;
}

bool remove_recorded_tree(const fs::path& dir, bool require_empty) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir, ec))) return true;
  std::string folder;
  const std::shared_ptr<Folder_record::State> s = open_count == 0 ? nullptr : folder_of(canonical_of(dir), folder);
  if (s && fs::is_directory(fs::symlink_status(dir, ec))) {
    remove_stale_temporaries_of(*s, folder);
    std::lock_guard<std::mutex> g(s->m);
    s->replay(false);
    std::vector<std::string> names;
    for (const auto& f : s->files)
      if (under_prefix(f.first, folder)) names.push_back(f.first);
    for (const auto& n : names) {
      if (::unlink((s->root / n).c_str()) != 0 && errno != ENOENT) continue;
      s->files.erase(n);
      s->append("D " + escape(n));
    }
    // The folders left empty, deepest first.
    std::vector<fs::path> folders;
    for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::none, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->is_directory(ec) && !it->is_symlink(ec)) folders.push_back(it->path());
    std::sort(folders.begin(), folders.end(),
              [](const fs::path& a, const fs::path& b) { return a.native().size() > b.native().size(); });
    for (const auto& f : folders) ::rmdir(f.c_str());
    ::rmdir(dir.c_str());
  }
  if (!fs::exists(fs::symlink_status(dir, ec))) return true;
  if (require_empty) {
    fs::path first = dir;
    for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::none, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (!it->is_directory(ec) || it->is_symlink(ec)) {
        first = it->path();
        break;
      }
    throw Error(first.string() + ": a file silo did not write is in the way" +
                (s ? " (not in " + s->where() + ")" : std::string()) + "; move it away to run this part again");
  }
  return false;
}

void rename_recorded_folder(const fs::path& from, const fs::path& to) {
  std::string a, b;
  const std::shared_ptr<Folder_record::State> s = open_count == 0 ? nullptr : folder_of(canonical_of(from), a);
  const std::shared_ptr<Folder_record::State> t = open_count == 0 ? nullptr : folder_of(canonical_of(to), b);
  if (s && s == t) {
    std::lock_guard<std::mutex> g(s->m);
    s->append("R " + escape(a) + "\t" + escape(b));
    s->apply("R " + escape(a) + "\t" + escape(b), 0);
  }
  fs::rename(from, to);
}

std::size_t remove_stale_temporaries(const fs::path& dir) {
  if (open_count == 0) return 0;
  const fs::path c = canonical_of(dir);
  std::string folder;
  std::shared_ptr<Folder_record::State> s = folder_of(c, folder);
  if (!s) {  // `dir` is an open folder itself
    std::lock_guard<std::mutex> g(registry_mutex);
    for (const auto& o : open_folders)
      if (o->root == c) s = o;
  }
  return s ? remove_stale_temporaries_of(*s, folder) : 0;
}

void track_inputs(bool on) { tracking = on; }

void forget_input(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;
  std::lock_guard<std::mutex> g(inputs_mutex);
  inputs.erase({static_cast<unsigned long long>(st.st_dev), static_cast<unsigned long long>(st.st_ino)});
}

}  // namespace silo::io
