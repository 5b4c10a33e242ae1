#include "app/output.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "core/error.hpp"

namespace hstcad::app {

namespace {

void write_whole(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw output_error(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      throw output_error(fmt::format("cannot write {}: {}", path, std::strerror(e)));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0)
    throw output_error(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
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
      write_whole(tmp, f.content);
    }
  } catch (...) {
    for (const auto& t : temps) fs::remove(t, ec);
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string target = (fs::path(dir) / files[i].name).string();
    if (std::rename(temps[i].c_str(), target.c_str()) != 0) {
      const int e = errno;
      for (std::size_t k = i; k < temps.size(); ++k) fs::remove(temps[k], ec);
      throw output_error(fmt::format("cannot write {}: {}", target, std::strerror(e)));
    }
  }
}

}  // namespace hstcad::app
