// What the tests that run the hstcad executable share: a temp directory removed at scope end,
// running a command and keeping its exit code, stdout and stderr, reading and writing files
// byte for byte, shell quoting, and the paths of the bundled examples.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "binary.hpp"
#include "other_tool.hpp"

namespace hstcad::test {

namespace fs = std::filesystem;

/// A fresh, empty directory under the system's temp dir, removed at scope end.
class temp_dir {
 public:
  temp_dir() {
    static int n = 0;
    path =
        fs::temp_directory_path() / ("hstcad-test-" + std::to_string(::getpid()) + "-" + std::to_string(n++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~temp_dir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  temp_dir(const temp_dir&) = delete;
  temp_dir& operator=(const temp_dir&) = delete;
  fs::path path;
};

inline std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

/// The bytes of a file the test needs (an example, a fixture); a missing one stops the test.
inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("test setup: cannot read " + path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `text` with its one occurrence of `from` replaced by `to`.
inline std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos)
    throw std::logic_error("test setup: \"" + from + "\" is not in the text exactly once");
  return text.replace(at, from.size(), to);
}

/// 1-based line of the one occurrence of `needle` in `text`.
inline int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) throw std::logic_error("test setup: \"" + needle + "\" not found");
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

/// A path or word quoted for /bin/sh.
inline std::string q(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
inline std::string q(const fs::path& p) {
  return q(p.string());
}
inline std::string q(const char* s) {
  return q(std::string(s));
}

inline std::string example(const std::string& name) {
  return std::string(HSTCAD_EXAMPLES) + "/" + name;
}

struct command_result {
  int code = -1;       ///< exit code; -1 when killed by a signal
  std::string out;     ///< stdout
  std::string err;     ///< stderr
  std::string output;  ///< stdout, then stderr
};

/// Runs a shell command line and waits for it.
inline command_result sh(const std::string& cmd) {
  temp_dir d;
  const auto err = d.path / "stderr";
  command_result r;
  FILE* p = popen((cmd + " 2>" + q(err)).c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read(err);
  r.output = r.out + r.err;
  return r;
}

/// Runs the hstcad executable with `args` (already quoted where needed).
inline command_result run(const std::string& args) {
  return sh(std::string(HSTCAD_BINARY) + " " + args);
}

/// tests/read_outputs.py on `files`: reads them as another tool would, with Python's csv module
/// (strict RFC 4180) and json module, and checks results.json against docs/results.schema.json.
/// Its stdout is a JSON object of the parsed CSV rows (other_tool_tables reads it), its stderr the
/// problems (exit 1).
inline command_result read_as_another_tool(const std::vector<fs::path>& files) {
  const fs::path root = fs::path(HSTCAD_EXAMPLES).parent_path();
  std::string cmd = "python3 " + q(root / "tests" / "read_outputs.py") + " --schema " +
                    q(root / "docs" / "results.schema.json");
  for (const auto& f : files) cmd += " " + q(f);
  return sh(cmd);
}

}  // namespace hstcad::test
