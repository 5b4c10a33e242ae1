// Input files are read whole, with a limit on their size: a file over it, /dev/zero or a pipe that
// does not end is refused, naming the file, after at most the limit + 1 bytes.
#include "core/files.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <csignal>
#include <functional>
#include <thread>

#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"
#include "catalogue/csv.hpp"
#include "core/error.hpp"
#include "report/template.hpp"
#include "support.hpp"

using namespace hstcad;
using namespace hstcad::test;
using Catch::Matchers::Contains;

namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const input_error& e) {
    return e.what();
  }
  return "(no input_error)";
}

/// A sparse file of `bytes` bytes: no disk space, no time.
void sparse(const fs::path& p, std::uintmax_t bytes) {
  write(p, "");
  fs::resize_file(p, bytes);
}

}  // namespace

TEST_CASE("a file of exactly the limit is read and one byte more is refused with both sizes") {
  temp_dir t;
  write(t.path / "a.toml", std::string(1000, '#'));
  CHECK(read_input_file((t.path / "a.toml").string(), "case file", 1000).size() == 1000);
  write(t.path / "b.toml", std::string(1001, '#'));
  CHECK(message_of([&] { read_input_file((t.path / "b.toml").string(), "case file", 1000); }) ==
        fmt::format("{}: the file has 1001 bytes; a case file is at most 1000 bytes",
                    (t.path / "b.toml").string()));
}

TEST_CASE("a 100 MB case file is refused by its size, /dev/zero and an endless pipe after the limit") {
  temp_dir t;
  sparse(t.path / "huge.toml", 100'000'000);
  CHECK_THAT(message_of([&] { read_case((t.path / "huge.toml").string()); }),
             Contains("huge.toml: the file has 100000000 bytes; a case file is at most 1048576 bytes"));
  CHECK_THAT(
      message_of([] { read_case("/dev/zero"); }),
      Contains("/dev/zero: the file has more than 1048576 bytes; a case file is at most 1048576 bytes"));
  const auto fifo = t.path / "pipe.toml";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // The writer offers 3 MB; the reader stops after 1 MiB + 1 and the writer then sees EPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  std::thread writer([&] {
    std::ofstream out(fifo, std::ios::binary);
    const std::string block(65536, '#');
    for (int i = 0; i < 48 && out; ++i) out << block;
  });
  CHECK_THAT(message_of([&] { read_case(fifo.string()); }),
             Contains("pipe.toml: the file has more than 1048576 bytes"));
  writer.join();
}

TEST_CASE("missing files and directories are named as the kind of file expected") {
  temp_dir t;
  CHECK(message_of([&] { read_input_file((t.path / "none.csv").string(), "catalogue file", 10); }) ==
        fmt::format("{}: no such catalogue file", (t.path / "none.csv").string()));
  CHECK(message_of([&] { read_input_file(t.path.string(), "template file", 10); }) ==
        fmt::format("{}: is a directory, expected a template file", t.path.string()));
}

TEST_CASE("a template over 1 MiB and a catalogue over 32 MiB are refused naming the file") {
  temp_dir t;
  sparse(t.path / "big-template.toml", (1u << 20) + 1);
  CHECK_THAT(
      message_of([&] {
        report::read_template(std::string(HSTCAD_TEMPLATES) + "/default.toml",
                              (t.path / "big-template.toml").string());
      }),
      Contains("big-template.toml: the file has 1048577 bytes; a template file is at most 1048576 bytes"));
  for (const auto& e : fs::directory_iterator(HSTCAD_CATALOGUES))
    fs::copy(e.path(), t.path / e.path().filename());
  sparse(t.path / "pipes.csv", catalogue::max_catalogue_bytes + 1);
  CHECK_THAT(message_of([&] { catalogue::load_library(t.path.string()); }),
             Contains("pipes.csv: the file has 33554433 bytes; a catalogue file is at most 33554432 bytes"));
}

TEST_CASE("a binary template is refused naming the file and an empty one changes nothing") {
  temp_dir t;
  const std::string def = std::string(HSTCAD_TEMPLATES) + "/default.toml";
  write(t.path / "binary.toml", std::string("[page]\0\x01\x02", 9));
  CHECK_THAT(message_of([&] { report::read_template(def, (t.path / "binary.toml").string()); }),
             Contains("binary.toml: the file contains NUL bytes; expected a TOML template"));
  write(t.path / "empty.toml", "");
  const auto a = report::read_template(def);
  const auto b = report::read_template(def, (t.path / "empty.toml").string());
  CHECK(b.sections == a.sections);
  CHECK(b.png_dpi == a.png_dpi);
  CHECK(b.title.project == a.title.project);
  CHECK(b.files.size() == 2);
}

namespace {
/// `sha256sum`'s digest of a file: a route to the fingerprint that shares no code with hstcad's.
std::string sha256sum(const fs::path& p) {
  const auto r = sh("sha256sum " + q(p));
  REQUIRE(r.code == 0);
  REQUIRE(r.out.size() >= 64);
  return r.out.substr(0, 64);
}
}  // namespace

TEST_CASE("the catalogue fingerprints are of the bytes parsed, taken when the files were read") {
  temp_dir t;
  for (const auto& e : fs::directory_iterator(HSTCAD_CATALOGUES))
    fs::copy(e.path(), t.path / e.path().filename());
  std::vector<std::string> before;
  for (const auto& family : catalogue::family_names())
    before.push_back(sha256sum(t.path / (family + ".csv")));
  const catalogue::library lib = catalogue::load_library(t.path.string());
  // A file changed after loading: the library keeps the fingerprint of the text its rows came from.
  write(t.path / "pipes.csv", read(t.path / "pipes.csv") + "# changed after loading\n");
  REQUIRE(lib.file_sha256.size() == lib.files.size());
  REQUIRE(lib.files.size() == before.size());
  for (std::size_t i = 0; i < lib.files.size(); ++i) {
    INFO(lib.files[i]);
    CHECK(lib.file_sha256[i] == before[i]);
  }
  const auto pipes = static_cast<std::size_t>(
      std::find(catalogue::family_names().begin(), catalogue::family_names().end(), "pipes") -
      catalogue::family_names().begin());
  CHECK(lib.file_sha256.at(pipes) != sha256sum(t.path / "pipes.csv"));
}

TEST_CASE("the template fingerprints are of the text parsed, taken when the files were read") {
  temp_dir t;
  const std::string def = std::string(HSTCAD_TEMPLATES) + "/default.toml";
  const fs::path user = t.path / "user.toml";
  write(user, "[output]\npng_dpi = 72\n");
  const std::string user_before = sha256sum(user);
  const auto tpl = report::read_template(def, user.string());
  write(user, "[output]\npng_dpi = 96\n");
  REQUIRE(tpl.file_sha256.size() == 2);
  CHECK(tpl.file_sha256[0] == sha256sum(def));
  CHECK(tpl.file_sha256[1] == user_before);
  CHECK(tpl.file_sha256[1] != sha256sum(user));
  // And a known vector, without a file: the SHA-256 of no bytes (FIPS 180-2) for an empty text.
  report::dossier_template direct;
  report::apply_template("", "empty.toml", direct);
  CHECK(direct.file_sha256.back() == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}
