#include "app/output.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <fmt/format.h>

#include "core/error.hpp"

namespace hstcad::app {

namespace {

/// Staging directories and temporary files of writes in progress (see remove_staging). The mutex
/// also orders the renames that publish an output against remove_staging: a rename holds it, and
/// remove_staging takes it for good. Once an interrupt's clean-up has begun, no write publishes its
/// output or starts a new one (its thread blocks until the process exits), so the clean-up cannot
/// race a rename that would publish a folder while it is being emptied.
std::mutex staging_mutex;
std::set<std::string>& in_progress() {
  static std::set<std::string> s;
  return s;
}
void track(const std::string& p) {
  const std::lock_guard<std::mutex> lock(staging_mutex);
  in_progress().insert(p);
}
void untrack(const std::string& p) {
  const std::lock_guard<std::mutex> lock(staging_mutex);
  in_progress().erase(p);
}

/// Writes a file completely or throws, retrying short writes and EINTR. The message names `shown`,
/// the path the file is written for: `path` is a temporary that is gone when the user reads it.
/// No fsync: atomicity against an interrupted or failing run comes from the renames; surviving a
/// power cut is left to the file system.
void write_whole(const std::string& path, const std::string& content, const std::string& shown) {
  const auto fail = [&](int e) { return output_error(fmt::format("cannot write {}: {}", shown, std::strerror(e))); };
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw fail(errno);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      throw fail(e);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw fail(errno);
}

}  // namespace

void write_atomically(const std::string& dir, const std::vector<output_file>& files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw output_error(fmt::format("cannot write into {}: it exists and is not a directory", dir));
  fs::create_directories(dir, ec);
  if (ec) throw output_error(fmt::format("cannot create the output directory {}: {}", dir, ec.message()));

  const std::string tag = fmt::format(".tmp-{}", ::getpid());
  std::vector<std::string> temps;
  try {
    for (const auto& f : files) {
      const std::string tmp = (fs::path(dir) / ("." + f.name + tag)).string();
      temps.push_back(tmp);
      track(tmp);
      write_whole(tmp, f.content, (fs::path(dir) / f.name).string());
    }
  } catch (...) {
    for (const auto& t : temps) {
      fs::remove(t, ec);
      untrack(t);
    }
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string target = (fs::path(dir) / files[i].name).string();
    int e = 0;
    {
      const std::lock_guard<std::mutex> lock(staging_mutex);
      if (std::rename(temps[i].c_str(), target.c_str()) != 0)
        e = errno;
      else
        in_progress().erase(temps[i]);
    }
    if (e != 0) {
      for (std::size_t k = i; k < temps.size(); ++k) {
        fs::remove(temps[k], ec);
        untrack(temps[k]);
      }
      throw output_error(fmt::format("cannot write {}: {}", target, std::strerror(e)));
    }
  }
}

void replace_directory(const std::string& dir, const std::vector<output_file>& files) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = fs::absolute(dir, ec);
  if (fs::exists(target, ec) && !fs::is_directory(target, ec))
    throw output_error(fmt::format("cannot write into {}: it exists and is not a directory", dir));
  const fs::path parent = target.parent_path();
  fs::create_directories(parent, ec);
  if (ec) throw output_error(fmt::format("cannot create the output directory {}: {}", parent.string(), ec.message()));
  const fs::path staging = parent / fmt::format(".{}.staging-{}", target.filename().string(), ::getpid());
  fs::remove_all(staging, ec);
  track(staging.string());
  const auto cleanup = [&] {
    std::error_code e2;
    fs::remove_all(staging, e2);
    untrack(staging.string());
  };
  try {
    fs::create_directories(staging, ec);
    if (ec)
      throw output_error(
          fmt::format("cannot write {}: cannot create {}: {}", target.string(), staging.string(), ec.message()));
    for (const auto& f : files) {
      const fs::path p = staging / f.name;
      if (p.has_parent_path() && p.parent_path() != staging) {
        fs::create_directories(p.parent_path(), ec);
        if (ec) throw output_error(fmt::format("cannot write {}: {}", (target / f.name).string(), ec.message()));
      }
      write_whole(p.string(), f.content, (target / f.name).string());
    }
  } catch (...) {
    cleanup();
    throw;
  }
  std::unique_lock<std::mutex> lock(staging_mutex);
  if (fs::exists(target, ec)) {
    // Swap in one step, then remove what was there before.
    const int e = ::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0 ? errno : 0;
    lock.unlock();
    cleanup();  // on success, staging now holds the previous contents
    if (e != 0) throw output_error(fmt::format("cannot replace {}: {}", target.string(), std::strerror(e)));
  } else if (std::rename(staging.c_str(), target.c_str()) != 0) {
    const int e = errno;
    lock.unlock();
    cleanup();
    throw output_error(fmt::format("cannot write {}: {}", target.string(), std::strerror(e)));
  } else {
    in_progress().erase(staging.string());  // renamed into place: no longer a write in progress
  }
}

void remove_staging() {
  // Never unlocked: the process exits next (see staging_mutex).
  staging_mutex.lock();
  namespace fs = std::filesystem;
  std::error_code ec;
  // A write still in progress may add a file while its folder is emptied; remove_all then fails
  // on the folder, and another pass takes the latecomer.
  for (const auto& p : in_progress())
    for (int pass = 0; pass < 10 && fs::exists(fs::symlink_status(p, ec)); ++pass) fs::remove_all(p, ec);
  in_progress().clear();
}

}  // namespace hstcad::app
