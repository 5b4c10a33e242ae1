// Every input of the fuzz corpora, and every malformed case, catalogue and unit string kept in
// fuzz/corpus/, run through the whole hstcad command (not only the parser): the exit code is never
// 4 (internal error), never a signal, and no run takes longer than its time limit.
//   fuzz/corpus/case/*       case files: `design`, then `dossier` (and `simulate` for HST cases)
//   fuzz/corpus/catalogue/*  the first byte picks the family (as fuzz/catalogue_fuzz.cpp), the rest
//                            replaces that family's CSV: `catalogue check`, `design` of EX1 and of
//                            HST design 1
//   fuzz/corpus/units/*      a unit string as the system pressure of EX1 and as V of design 1
// The corpora grown by scripts/fuzz in build/fuzz/corpus/ are replayed too when present, for at
// most HSTCAD_REPLAY_SECONDS (default 120) in all.
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support.hpp"

using namespace hstcad::test;

namespace {

const char* const families[] = {"cylinders",     "motors",  "pumps", "directional_valves",
                                "relief_valves", "filters", "pipes"};

/// The files of the corpus folders `names` under fuzz/corpus/ and build/fuzz/corpus/, sorted.
std::vector<fs::path> corpus(const std::vector<std::string>& names) {
  std::vector<fs::path> files;
  for (const auto& base : {fs::path(HSTCAD_SOURCE_DIR) / "fuzz" / "corpus",
                           fs::path(HSTCAD_SOURCE_DIR) / "build" / "fuzz" / "corpus"})
    for (const auto& n : names) {
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(base / n, ec))
        if (e.is_regular_file()) files.push_back(e.path());
    }
  std::sort(files.begin(), files.end());
  return files;
}

/// The time left of the replay's budget, shared by the three tests.
bool out_of_time() {
  static const auto end = std::chrono::steady_clock::now() + std::chrono::seconds([] {
                            const char* s = std::getenv("HSTCAD_REPLAY_SECONDS");
                            return s && *s ? std::atoi(s) : 120;
                          }());
  return std::chrono::steady_clock::now() > end;
}

/// Runs hstcad with `args` under a 30 s limit and checks the outcome is one a user may see.
void check_run(const std::string& what, const std::string& args) {
  // timeout exits 124 when the limit is hit; a signal gives -1 from sh() or 128+N from the shell.
  const auto r = sh("timeout -s KILL 30 " + std::string(HSTCAD_BINARY) + " " + args + " >/dev/null");
  INFO(what << "\n$ hstcad " << args << "\n" << r.err.substr(0, 2000));
  CHECK(r.code >= 0);
  CHECK(r.code != 4);
  CHECK(r.code != 124);
  CHECK(r.code != 137);
  CHECK((r.code <= 3 || r.code == 130 || r.code == 143));
}

/// `bytes` as the inside of a TOML basic string: quotes, backslashes and control characters escaped.
std::string toml_escaped(const std::string& bytes) {
  std::string s;
  for (const char c : bytes) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\')
      s += std::string("\\") + c;
    else if (u < 0x20 || u == 0x7F)
      s += "\\u00" + std::string(1, "0123456789ABCDEF"[u >> 4]) + "0123456789ABCDEF"[u & 15];
    else
      s += c;
  }
  return s;
}

}  // namespace

TEST_CASE("every case of the fuzz corpora run through design and dossier never exits 4") {
  const auto files = corpus({"case", "case_fuzz"});
  REQUIRE(files.size() >= 30);
  temp_dir t;
  std::size_t n = 0;
  for (const auto& f : files) {
    if (out_of_time()) break;
    const auto c = t.path / "case.toml";
    fs::copy_file(f, c, fs::copy_options::overwrite_existing);
    const auto out = t.path / "out";
    check_run(f.string(), "design " + q(c) + " --out " + q(out));
    check_run(f.string(), "simulate " + q(c) + " --out " + q(out));
    check_run(f.string(), "dossier " + q(c) + " --out " + q(out) + " --png-dpi 30");
    fs::remove_all(out);
    ++n;
  }
  WARN(n << " of " << files.size() << " case inputs replayed");
}

TEST_CASE("every catalogue of the fuzz corpora run through catalogue check and design never exits 4") {
  const auto files = corpus({"catalogue", "catalogue_fuzz"});
  REQUIRE(files.size() >= 10);
  temp_dir t;
  const auto cat = t.path / "catalogues";
  fs::copy(HSTCAD_CATALOGUES, cat);
  std::size_t n = 0;
  for (const auto& f : files) {
    if (out_of_time()) break;
    const std::string bytes = read(f);
    if (bytes.empty()) continue;
    const std::string family = families[static_cast<unsigned char>(bytes[0]) % 7];
    const auto target = cat / (family + ".csv");
    const std::string original = read(target);
    write(target, bytes.substr(1));
    check_run(f.string(), "catalogue check " + q(cat));
    for (const char* e : {"ex1-cylinder.toml", "hst-design1.toml"})
      check_run(f.string(),
                "design " + example(e) + " --catalogues " + q(cat) + " --out " + q(t.path / "out"));
    write(target, original);
    fs::remove_all(t.path / "out");
    ++n;
  }
  WARN(n << " of " << files.size() << " catalogue inputs replayed");
}

TEST_CASE(
    "every unit string of the fuzz corpora as a case value run through design and simulate never exits 4") {
  const auto files = corpus({"units", "units_fuzz"});
  REQUIRE(files.size() >= 10);
  temp_dir t;
  const std::string ex1 = read(example("ex1-cylinder.toml")), h1 = read(example("hst-design1.toml"));
  std::size_t n = 0;
  for (const auto& f : files) {
    if (out_of_time()) break;
    const std::string v = toml_escaped(read(f));
    write(t.path / "p.toml", edit(ex1, "system_pressure = \"100 bar\"", "system_pressure = \"" + v + "\""));
    check_run(f.string(), "design " + q(t.path / "p.toml") + " --out " + q(t.path / "out"));
    write(t.path / "v.toml", edit(h1, "volume = \"1.209e-3 m3\"", "volume = \"" + v + "\""));
    check_run(f.string(), "simulate " + q(t.path / "v.toml") + " --out " + q(t.path / "out"));
    fs::remove_all(t.path / "out");
    ++n;
  }
  WARN(n << " of " << files.size() << " unit inputs replayed");
}
