#include "core/files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

#include "core/error.hpp"

namespace hstcad {

std::string read_input_file(const std::string& path, const std::string& what, std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (!fs::exists(st)) throw_input({path, 0, 0}, "", "", "no such " + what);
  if (fs::is_directory(st)) throw_input({path, 0, 0}, "", "", "is a directory, expected a " + what);
  const auto too_big = [&](const std::string& size) {
    throw_input({path, 0, 0}, "", "",
                fmt::format("the file has {} bytes; a {} is at most {} bytes", size, what, max_bytes));
  };
  // O_NONBLOCK: opening a FIFO that no one writes does not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw_input({path, 0, 0}, "", "", fmt::format("cannot open the {}: {}", what, std::strerror(errno)));
  struct closer {
    int fd;
    ~closer() { ::close(fd); }
  } close_at_end{fd};
  struct stat s {};
  if (::fstat(fd, &s) != 0)
    throw_input({path, 0, 0}, "", "", fmt::format("cannot read the {}: {}", what, std::strerror(errno)));
  const bool regular = S_ISREG(s.st_mode);
  // A regular file says its size: a 100 MB file is refused without reading it.
  if (regular && static_cast<std::uintmax_t>(s.st_size) > max_bytes) too_big(std::to_string(s.st_size));
  if (regular) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  // Others (a pipe, a device) are read up to one byte past the limit, for at most `timeout`: a
  // pipe whose writer neither writes nor closes cannot hold the run.
  constexpr auto timeout = std::chrono::seconds(10);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::string text;
  char buf[65536];
  for (;;) {
    bool hung_up = false;
    if (!regular) {
      // Wait for data or the writer's close, at most until the deadline. A FIFO whose writer has not
      // come yet reads as end of file, so a read is only tried once poll says there is something.
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      pollfd p{fd, POLLIN, 0};
      const int r = left.count() > 0 ? ::poll(&p, 1, static_cast<int>(left.count())) : 0;
      if (r < 0 && errno == EINTR) continue;
      if (r == 0)
        throw_input({path, 0, 0}, "", "",
                    fmt::format("the {} is not a regular file and gave no end of file within {} s", what,
                                timeout.count()));
      hung_up = (p.revents & (POLLHUP | POLLERR)) != 0;
    }
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) {
      // Only a FIFO's end of file can be "no writer yet"; a device's (/dev/null) is its end.
      if (regular || hung_up || !S_ISFIFO(s.st_mode)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));  // no writer yet
      continue;
    }
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK) continue;
      throw_input({path, 0, 0}, "", "", fmt::format("cannot read the {}: {}", what, std::strerror(errno)));
    }
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) too_big(fmt::format("more than {}", max_bytes));
  }
  return text;
}

regular_file_text read_regular_file(int dirfd, const std::string& name, std::uintmax_t max_bytes,
                                    bool follow) {
  regular_file_text r;
  // O_NONBLOCK: a FIFO nobody writes does not block the open; it is refused below, unread.
  const int fd = ::openat(dirfd, name.c_str(), O_RDONLY | (follow ? 0 : O_NOFOLLOW) | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    r.error = errno;
    r.refused = r.error == ELOOP && !follow ? read_refusal::link : read_refusal::cannot_open;
    return r;
  }
  struct closer {
    int fd;
    ~closer() { ::close(fd); }
  } close_at_end{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    r.error = errno;
    r.refused = read_refusal::cannot_open;
    return r;
  }
  if (!S_ISREG(st.st_mode)) {
    r.refused = read_refusal::not_regular;
    return r;
  }
  r.size = static_cast<std::uintmax_t>(st.st_size);
  if (r.size > max_bytes) {
    r.refused = read_refusal::too_large;
    return r;
  }
  r.text.resize(static_cast<std::size_t>(r.size));
  std::size_t done = 0;
  while (done < r.text.size()) {
    const ssize_t n = ::read(fd, r.text.data() + done, r.text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      r.error = errno;
      r.refused = read_refusal::read_error;
      r.text.clear();
      return r;
    }
    if (n == 0) break;  // the file shrank while it was read: what there is
    done += static_cast<std::size_t>(n);
  }
  r.text.resize(done);
  return r;
}

}  // namespace hstcad
