#include "core/files.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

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
  // A regular file says its size: a 100 MB file is refused without reading it.
  if (fs::is_regular_file(st))
    if (const auto size = fs::file_size(path, ec); !ec && size > max_bytes) too_big(std::to_string(size));
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw_input({path, 0, 0}, "", "", fmt::format("cannot open the {}: {}", what, std::strerror(errno)));
  // Others (a pipe, a device) are read up to one byte past the limit.
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) too_big(fmt::format("more than {}", max_bytes));
  }
  if (in.bad())
    throw_input({path, 0, 0}, "", "", fmt::format("cannot read the {}: {}", what, std::strerror(errno)));
  return text;
}

}  // namespace hstcad
