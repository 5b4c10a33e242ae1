#include "app/output.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <stdio.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <thread>
#include <tuple>

#include "core/error.hpp"
#include "core/strings.hpp"

namespace hstcad::app {

namespace {

/// A temporary file or staging folder of a write in progress: its name in the folder `dirfd` (a
/// descriptor of its own, closed when the entry is dropped) and its path for messages.
struct pending {
  int dirfd = -1;
  std::string name;
};

/// Staging directories and temporary files of writes in progress (see remove_staging). The mutex
/// also orders the renames that publish an output against remove_staging: a rename holds it, and
/// remove_staging takes it for good. Once an interrupt's clean-up has begun, no write publishes its
/// output or starts a new one (its thread blocks until the process exits), so the clean-up cannot
/// race a rename that would publish a folder while it is being emptied.
std::mutex staging_mutex;
/// Whether the command publishes one output as its last step (publish_is_last_step), and whether
/// it has (issue 25: 128+N means nothing new was published). Written under staging_mutex.
bool last_step_publishes = false, published = false;
std::map<long, pending>& in_progress() {
  static std::map<long, pending> s;
  return s;
}
long next_id = 0;

long track_locked(int dirfd, const std::string& name) {
  const long id = next_id++;
  in_progress()[id] = {::fcntl(dirfd, F_DUPFD_CLOEXEC, 0), name};
  return id;
}
void untrack_locked(long id) {
  auto& m = in_progress();
  if (const auto it = m.find(id); it != m.end()) {
    if (it->second.dirfd >= 0) ::close(it->second.dirfd);
    m.erase(it);
  }
}
void untrack(long id) {
  const std::lock_guard<std::mutex> lock(staging_mutex);
  untrack_locked(id);
}

/// 12 random hex digits: the names of temporaries and staging folders cannot be guessed.
std::string random_tag() {
  unsigned char b[6];
  if (::getrandom(b, sizeof b, 0) != static_cast<ssize_t>(sizeof b)) {
    static thread_local std::mt19937_64 gen{std::random_device{}()};
    for (auto& c : b) c = static_cast<unsigned char>(gen());
  }
  std::string s;
  for (const unsigned char c : b) s += fmt::format("{:02x}", c);
  return s;
}

/// Removes `name` in `dirfd` and, for a folder, everything in it, without following a symbolic
/// link: a link is removed, not its target. Returns 0 or the first errno.
int remove_tree_at(int dirfd, const std::string& name) {
  if (::unlinkat(dirfd, name.c_str(), 0) == 0) return 0;
  if (errno == ENOENT) return 0;
  if (errno != EISDIR && errno != EPERM) return errno;
  const int fd = ::openat(dirfd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return errno;
  DIR* d = ::fdopendir(fd);
  if (!d) {
    const int e = errno;
    ::close(fd);
    return e;
  }
  int first = 0;
  std::vector<std::string> names;
  while (const dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n != "." && n != "..") names.push_back(n);
  }
  for (const auto& n : names)
    if (const int e = remove_tree_at(::dirfd(d), n); e != 0 && first == 0) first = e;
  ::closedir(d);
  if (::unlinkat(dirfd, name.c_str(), AT_REMOVEDIR) != 0 && errno != ENOENT && first == 0) first = errno;
  return first;
}

/// The output root, created if missing, as a descriptor. The root is the user's choice and may be
/// a symbolic link; nothing below it is followed.
int open_root(const std::string& root) {
  namespace fs = std::filesystem;
  if (root.empty()) throw output_error("the output root (--out) is empty");
  std::error_code ec;
  struct stat st {};
  if (::stat(root.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
    throw output_error(
        fmt::format("cannot create the output directory {}: {}", root, std::strerror(ENOTDIR)));
  fs::create_directories(root, ec);
  if (ec) throw output_error(fmt::format("cannot create the output directory {}: {}", root, ec.message()));
  const int fd = ::open(root.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0)
    throw output_error(fmt::format("cannot open the output directory {}: {}", root, std::strerror(errno)));
  return fd;
}

/// Why `name` in `dirfd` cannot be opened as a folder, for a message.
std::string not_a_folder(int dirfd, const std::string& name, int e) {
  struct stat st {};
  if (::fstatat(dirfd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0) {
    if (S_ISLNK(st.st_mode))
      return "it is a symbolic link; hstcad does not write through links inside its output root";
    if (!S_ISDIR(st.st_mode)) return "it exists and is not a directory";
  }
  return std::strerror(e);
}

/// The folder `name` of `dirfd`, created if missing, opened without following a link.
int open_folder_at(int dirfd, const std::string& name, const std::string& shown) {
  if (::mkdirat(dirfd, name.c_str(), 0777) != 0 && errno != EEXIST)
    throw output_error(fmt::format("cannot create the output directory {}: {}", shown, std::strerror(errno)));
  const int fd = ::openat(dirfd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0)
    throw output_error(fmt::format("cannot write into {}: {}", shown, not_a_folder(dirfd, name, errno)));
  return fd;
}

/// The process's umask, read without changing it: umask(2) sets it too, and another thread may
/// create a file in between (batch writes cases on several threads).
mode_t process_umask() {
  static const mode_t mask = [] {
    std::ifstream in("/proc/self/status");
    for (std::string line; std::getline(in, line);)
      if (line.rfind("Umask:", 0) == 0)
        return static_cast<mode_t>(std::strtoul(line.c_str() + 6, nullptr, 8));
    return static_cast<mode_t>(022);
  }();
  return mask;
}

void check_name(const std::string& name, const std::string& root) {
  if (const std::string why = why_not_plain_name(name); !why.empty())
    throw output_error(fmt::format("cannot write \"{}\" under {}: {}", printable(name), root, why));
}

/// Writes a file completely or throws, retrying short writes and EINTR. The message names `shown`,
/// the path the file is written for: a temporary is gone when the user reads it. No fsync:
/// atomicity against an interrupted or failing run comes from the renames; surviving a power cut
/// is left to the file system.
void write_fd(int fd, std::string_view content, const std::string& shown) {
  const auto fail = [&](int e) {
    return output_error(fmt::format("cannot write {}: {}", shown, std::strerror(e)));
  };
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw fail(errno);
    }
    done += static_cast<std::size_t>(n);
  }
}

/// Writes the bytes of `f`, its content or its stream's chunks, as write_fd does.
void write_output(int fd, const output_file& f, const std::string& shown) {
  if (!f.stream) return write_fd(fd, f.content, shown);
  f.stream([&](std::string_view chunk) { write_fd(fd, chunk, shown); });
}

void close_checked(fd_holder& f, const std::string& shown) {
  const int fd = f.fd;
  f.fd = -1;
  if (::close(fd) != 0) throw output_error(fmt::format("cannot write {}: {}", shown, std::strerror(errno)));
}

}  // namespace

void test_pause_before_publish() {
  if (const char* ms = std::getenv("HSTCAD_TEST_PAUSE_BEFORE_PUBLISH"); ms && *ms)
    std::this_thread::sleep_for(std::chrono::milliseconds(std::atol(ms)));
}

/// The same after replace_directory has exchanged the folders, before it removes the previous
/// contents (HSTCAD_TEST_PAUSE_AFTER_PUBLISH): where a stop exits 0, the output in place.
void test_pause_after_publish() {
  if (const char* ms = std::getenv("HSTCAD_TEST_PAUSE_AFTER_PUBLISH"); ms && *ms)
    std::this_thread::sleep_for(std::chrono::milliseconds(std::atol(ms)));
}

namespace {

/// Writes `files` into the open folder `dirfd` (shown as `dir`): each into a temporary, then all
/// renamed into place.
void write_files_at(int dirfd, const std::string& dir, const std::vector<output_file>& files);

}  // namespace

void write_atomically(const std::string& root, const std::string& name,
                      const std::vector<output_file>& files) {
  namespace fs = std::filesystem;
  struct stat st {};
  if (name.empty() && ::stat(root.c_str(), &st) == 0 && !S_ISDIR(st.st_mode))
    throw output_error(fmt::format("cannot write into {}: it exists and is not a directory", root));
  const fd_holder rootfd(open_root(root));
  const std::string dir = name.empty() ? root : (fs::path(root) / name).string();
  if (name.empty()) return write_files_at(rootfd.fd, dir, files);
  check_name(name, root);
  const fd_holder sub(open_folder_at(rootfd.fd, name, dir));
  write_files_at(sub.fd, dir, files);
}

void write_shard_record(const std::string& out, const std::string& file, const std::string& text) {
  const fd_holder rootfd(open_root(out));
  const std::string dir = (std::filesystem::path(out) / shard_records_dir).string();
  // open_folder_at opens with O_NOFOLLOW: a link planted at the records' name is refused, so a
  // shard never writes, nor index later removes, anything outside the output root (issue 25).
  const fd_holder sub(open_folder_at(rootfd.fd, shard_records_dir, dir));
  check_name(file, dir);
  write_files_at(sub.fd, dir, {{file, text}});
}

namespace {

void write_files_at(int dirfd, const std::string& dir, const std::vector<output_file>& files) {
  namespace fs = std::filesystem;
  const std::string tag = fmt::format(".tmp-{}-", ::getpid());
  std::vector<std::pair<std::string, long>> temps;  // (name, tracking id)
  const auto remove_temps = [&](std::size_t from) {
    for (std::size_t k = from; k < temps.size(); ++k) {
      ::unlinkat(dirfd, temps[k].first.c_str(), 0);
      untrack(temps[k].second);
    }
  };
  try {
    for (const auto& f : files) {
      const std::string shown = (fs::path(dir) / f.name).string();
      // A new file under a name nobody can guess; O_EXCL|O_NOFOLLOW: never a file or link planted there.
      // Created and tracked under the lock: an interrupt's clean-up (remove_staging, which takes
      // the lock for good) either sees the file or comes before it exists.
      fd_holder out;
      std::string tmp;
      int e = 0;
      {
        const std::lock_guard<std::mutex> lock(staging_mutex);
        for (int attempt = 0; attempt < 100 && out.fd < 0; ++attempt) {
          tmp = "." + f.name + tag + random_tag();
          out.fd = ::openat(dirfd, tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
          if (out.fd < 0 && errno != EEXIST) break;
        }
        e = errno;
        if (out.fd >= 0) temps.emplace_back(tmp, track_locked(dirfd, tmp));
      }
      if (out.fd < 0) throw output_error(fmt::format("cannot write {}: {}", shown, std::strerror(e)));
      write_output(out.fd, f, shown);
      close_checked(out, shown);
    }
  } catch (...) {
    remove_temps(0);
    throw;
  }
  test_pause_before_publish();
  // Every rename under one hold of the lock: an interrupt's clean-up comes before the first or
  // after the last, never between, so the folder never holds a mix of old and new files.
  std::unique_lock<std::mutex> lock(staging_mutex);
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string target = (fs::path(dir) / files[i].name).string();
    // renameat replaces a link at the target's name; it never writes through it.
    if (::renameat(dirfd, temps[i].first.c_str(), dirfd, files[i].name.c_str()) != 0) {
      const int e = errno;
      lock.unlock();
      remove_temps(i);
      throw output_error(fmt::format("cannot write {}: {}", target, std::strerror(e)));
    }
    untrack_locked(temps[i].second);
  }
  published = true;
}

/// A new staging folder ".NAME.staging-PID-TAG" in the output root: mkdir fails if anything (a
/// folder, a link) is already at the name, so the folder is ours alone. Returns its name.
std::pair<std::string, long> make_staging(int rootfd, const std::string& name, const std::string& root,
                                          const std::string& target) {
  namespace fs = std::filesystem;
  std::string staging;
  int made = -1, e = 0;
  long id = -1;
  {
    // Made and tracked under the lock, as write_atomically's temporaries.
    const std::lock_guard<std::mutex> lock(staging_mutex);
    for (int attempt = 0; attempt < 100; ++attempt) {
      staging = fmt::format(".{}.staging-{}-{}", name, ::getpid(), random_tag());
      made = ::mkdirat(rootfd, staging.c_str(), 0700);
      if (made == 0 || errno != EEXIST) break;
    }
    e = errno;
    if (made == 0) id = track_locked(rootfd, staging);
  }
  if (made != 0)
    throw output_error(fmt::format("cannot write {}: cannot create {}: {}", target,
                                   (fs::path(root) / staging).string(), std::strerror(e)));
  return {staging, id};
}

/// Exchanges the staging folder with what is at `name` (the previous dossier, or a link, which
/// is replaced, not followed), else renames it into the free name. Another run may create or
/// remove the folder in between: then the other way is tried; the later writer wins. Returns
/// the errno of the failure (0 on success) and whether the two were exchanged.
std::pair<int, bool> swap_into_place(int rootfd, const std::string& staging, const std::string& name) {
  int e = 0;
  for (int attempt = 0; attempt < 10; ++attempt) {
    if (::renameat2(rootfd, staging.c_str(), rootfd, name.c_str(), RENAME_EXCHANGE) == 0) return {0, true};
    e = errno;
    if (e != ENOENT) break;
    if (::renameat2(rootfd, staging.c_str(), rootfd, name.c_str(), RENAME_NOREPLACE) == 0) return {0, false};
    e = errno;
    if (e != EEXIST) break;
  }
  return {e, false};
}

}  // namespace

staged_directory::staged_directory(const std::string& root, const std::string& name)
    : root_(root), name_(name) {
  namespace fs = std::filesystem;
  const fs::path target = fs::path(root) / name;
  check_name(name, root);
  rootfd_.fd = open_root(root);
  {
    struct stat st {};
    if (::fstatat(rootfd_.fd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISDIR(st.st_mode) &&
        !S_ISLNK(st.st_mode))
      throw output_error(
          fmt::format("cannot write into {}: it exists and is not a directory", target.string()));
  }
  std::tie(staging_, id_) = make_staging(rootfd_.fd, name, root, target.string());
  stagefd_.fd = ::openat(rootfd_.fd, staging_.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  struct stat st {};
  if (stagefd_.fd < 0 || ::fstat(stagefd_.fd, &st) != 0) {
    const int e = errno;
    discard();
    throw output_error(fmt::format("cannot write {}: cannot open {}: {}", target.string(),
                                   (fs::path(root) / staging_).string(), std::strerror(e)));
  }
  ino_ = st.st_ino;
  dev_ = st.st_dev;
}

staged_directory::~staged_directory() {
  for (const auto& [n, fd] : subdirs_) ::close(fd);
  discard();
}

void staged_directory::discard() {
  if (!done_ && id_ >= 0) {
    remove_tree_at(rootfd_.fd, staging_);
    untrack(id_);
  }
  done_ = true;
}

void staged_directory::add(const std::vector<output_file>& files) {
  namespace fs = std::filesystem;
  const fs::path target = fs::path(root_) / name_;
  for (const auto& f : files) {
    const std::string shown = (target / f.name).string();
    // Each level of "a01/figures/x.svg" is made once, relative to the level above it.
    int dirfd = stagefd_.fd;
    std::string leaf = f.name;
    for (std::size_t slash; (slash = leaf.find('/')) != std::string::npos;) {
      const std::string sub = f.name.substr(0, f.name.size() - leaf.size() + slash);
      auto it = subdirs_.find(sub);
      if (it == subdirs_.end()) {
        // Under the lock, as the files below: see the next comment.
        const std::lock_guard<std::mutex> lock(staging_mutex);
        it = subdirs_.emplace(sub, open_folder_at(dirfd, leaf.substr(0, slash), (target / sub).string()))
                 .first;
      }
      dirfd = it->second;
      leaf = leaf.substr(slash + 1);
    }
    // The staging folder is new and only its owner may write in it; O_NOFOLLOW all the same.
    // Created under the lock: once an interrupt's clean-up (remove_staging) holds it, no file or
    // folder appears in a staging folder while it is emptied (a writer that created files faster
    // than the clean-up removed them left the folder behind).
    fd_holder out;
    int e = 0;
    {
      const std::lock_guard<std::mutex> lock(staging_mutex);
      out.fd = ::openat(dirfd, leaf.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
      e = errno;
    }
    if (out.fd < 0) throw output_error(fmt::format("cannot write {}: {}", shown, std::strerror(e)));
    write_output(out.fd, f, shown);
    close_checked(out, shown);
  }
}

std::string staged_directory::publish() {
  namespace fs = std::filesystem;
  const fs::path target = fs::path(root_) / name_;
  const fs::path staging_path = fs::path(root_) / staging_;
  // Others read the dossier as they could read the one before it.
  ::fchmod(stagefd_.fd, 0777 & ~process_umask());
  test_pause_before_publish();
  // The staging name must still be the folder written: one swapped for a link in the meantime
  // would be published as OUT/<case>.
  {
    struct stat named {};
    if (::fstatat(rootfd_.fd, staging_.c_str(), &named, AT_SYMLINK_NOFOLLOW) != 0 ||
        !S_ISDIR(named.st_mode) || named.st_ino != ino_ || named.st_dev != dev_) {
      untrack(id_);  // not ours any more: left as it is
      done_ = true;
      throw output_error(
          fmt::format("cannot write {}: the staging folder {} was replaced while the run wrote it",
                      target.string(), staging_path.string()));
    }
  }
  std::unique_lock<std::mutex> lock(staging_mutex);
  const auto [e, exchanged] = swap_into_place(rootfd_.fd, staging_, name_);
  if (e != 0) {
    lock.unlock();
    throw output_error(fmt::format("cannot replace {}: {}", target.string(), std::strerror(e)));
  }
  published = true;
  done_ = true;
  if (!exchanged) {
    untrack_locked(id_);  // renamed into place: no longer a write in progress
    return "";
  }
  lock.unlock();
  test_pause_after_publish();
  // The staging name now holds the previous contents.
  const int r = remove_tree_at(rootfd_.fd, staging_);
  untrack(id_);
  if (r != 0)
    return fmt::format("wrote {}, but the previous contents could not be removed and are left in {}: {}",
                       target.string(), staging_path.string(), std::strerror(r));
  return "";
}

std::string replace_directory(const std::string& root, const std::string& name,
                              const std::vector<output_file>& files) {
  staged_directory d(root, name);
  d.add(files);
  return d.publish();
}

std::string bytes_of(const output_file& f) {
  if (!f.stream) return f.content;
  std::string out;
  f.stream([&out](std::string_view chunk) { out += chunk; });
  return out;
}

void publish_is_last_step() {
  const std::lock_guard<std::mutex> lock(staging_mutex);
  last_step_publishes = true;
}

bool remove_staging() {
  // Never unlocked: the process exits next (see staging_mutex).
  staging_mutex.lock();
  // No write creates a file or folder in a staging folder without the lock (write_staged,
  // write_atomically), so what is tracked now is all there is; the passes are for a removal that
  // fails on a busy file system.
  for (const auto& [id, p] : in_progress()) {
    struct stat st {};
    for (int pass = 0; pass < 10 && ::fstatat(p.dirfd, p.name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0; ++pass)
      remove_tree_at(p.dirfd, p.name);
  }
  in_progress().clear();
  return last_step_publishes && published;
}

}  // namespace hstcad::app
