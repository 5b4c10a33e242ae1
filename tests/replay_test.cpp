// Every input of the fuzz corpora, and every malformed case, catalogue and unit string kept in
// fuzz/corpus/, run through the whole hstcad command (not only the parser): the exit code is never
// 4 (internal error), never a signal, and no run takes longer than its time limit.
//   fuzz/corpus/case/*       case files: `design`, then `dossier` (and `simulate` for HST cases)
//   fuzz/corpus/catalogue/*  the first byte picks the family (as fuzz/catalogue_fuzz.cpp), the rest
//                            replaces that family's CSV: `catalogue check`, `design` of EX1 and of
//                            HST design 1
//   fuzz/corpus/units/*      a unit string as the system pressure of EX1 and as V of design 1
// An exit of 1 must name the input it refuses. Every file of the repository's corpora is replayed,
// always (issue 24: a time budget once let the test pass after one file); the corpora grown by
// scripts/fuzz in build/fuzz/corpus/ are replayed too when present, within HSTCAD_REPLAY_SECONDS
// (default 120) in all, and the test says how many of them it reached.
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

/// The files of the corpus folders `names` under fuzz/corpus/ (the repository's: every one is
/// replayed) and then under build/fuzz/corpus/ (grown by scripts/fuzz: replayed within the
/// budget), each sorted; `kept` is how many come first from the repository.
std::vector<fs::path> corpus(const std::vector<std::string>& names, std::size_t& kept) {
  std::vector<fs::path> files;
  kept = 0;
  bool first = true;
  for (const auto& base : {fs::path(HSTCAD_SOURCE_DIR) / "fuzz" / "corpus",
                           fs::path(HSTCAD_SOURCE_DIR) / "build" / "fuzz" / "corpus"}) {
    const std::size_t from = files.size();
    for (const auto& n : names) {
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(base / n, ec))
        if (e.is_regular_file()) files.push_back(e.path());
    }
    std::sort(files.begin() + static_cast<std::ptrdiff_t>(from), files.end());
    if (first) kept = files.size();
    first = false;
  }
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

/// Whether to replay the `i`-th file: every file of the repository's corpus, the grown ones
/// while the budget lasts.
bool replay(std::size_t i, std::size_t kept) {
  return i < kept || !out_of_time();
}

/// Runs hstcad with `args` under a 30 s limit and checks the outcome is one a user may see: an exit
/// code it documents, and for an input error (1) a message that names `input`, the file refused.
void check_run(const std::string& what, const std::string& args, const std::string& input) {
  // timeout exits 124 when the limit is hit; a signal gives -1 from sh() or 128+N from the shell.
  const auto r = sh("timeout -s KILL 30 " + std::string(HSTCAD_BINARY) + " " + args + " >/dev/null");
  INFO(what << "\n$ hstcad " << args << "\n" << r.err.substr(0, 2000));
  CHECK(r.code >= 0);
  CHECK(r.code != 4);
  CHECK(r.code != 124);
  CHECK(r.code != 137);
  CHECK((r.code <= 3 || r.code == 130 || r.code == 143));
  if (r.code == 1) CHECK_THAT(r.err, Catch::Matchers::Contains(input));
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
  std::size_t kept = 0;
  const auto files = corpus({"case", "case_fuzz"}, kept);
  REQUIRE(kept >= 30);
  temp_dir t;
  std::size_t n = 0;
  for (std::size_t i = 0; i < files.size() && replay(i, kept); ++i) {
    const auto& f = files[i];
    const auto c = t.path / "case.toml";
    fs::copy_file(f, c, fs::copy_options::overwrite_existing);
    const auto out = t.path / "out";
    check_run(f.string(), "design " + q(c) + " --out " + q(out), "case.toml");
    check_run(f.string(), "simulate " + q(c) + " --out " + q(out), "case.toml");
    check_run(f.string(), "dossier " + q(c) + " --out " + q(out) + " --png-dpi 30", "case.toml");
    fs::remove_all(out);
    ++n;
  }
  CHECK(n >= kept);
  WARN(n << " of " << files.size() << " case inputs replayed, the " << kept << " of fuzz/corpus/ among them");
}

TEST_CASE("every catalogue of the fuzz corpora run through catalogue check and design never exits 4") {
  std::size_t kept = 0;
  const auto files = corpus({"catalogue", "catalogue_fuzz"}, kept);
  REQUIRE(kept >= 10);
  temp_dir t;
  const auto cat = t.path / "catalogues";
  fs::copy(HSTCAD_CATALOGUES, cat);
  std::size_t n = 0;
  for (std::size_t i = 0; i < files.size() && replay(i, kept); ++i) {
    const auto& f = files[i];
    const std::string bytes = read(f);
    ++n;
    if (bytes.empty()) continue;
    const std::string family = families[static_cast<unsigned char>(bytes[0]) % 7];
    const auto target = cat / (family + ".csv");
    const std::string original = read(target);
    write(target, bytes.substr(1));
    check_run(f.string(), "catalogue check " + q(cat), family + ".csv");
    for (const char* e : {"ex1-cylinder.toml", "hst-design1.toml"})
      check_run(f.string(),
                "design " + example(e) + " --catalogues " + q(cat) + " --out " + q(t.path / "out"),
                family + ".csv");
    write(target, original);
    fs::remove_all(t.path / "out");
  }
  CHECK(n >= kept);
  WARN(n << " of " << files.size() << " catalogue inputs replayed, the " << kept
         << " of fuzz/corpus/ among them");
}

TEST_CASE(
    "every unit string of the fuzz corpora as a case value run through design and simulate never exits 4") {
  std::size_t kept = 0;
  const auto files = corpus({"units", "units_fuzz"}, kept);
  REQUIRE(kept >= 10);
  temp_dir t;
  const std::string ex1 = read(example("ex1-cylinder.toml")), h1 = read(example("hst-design1.toml"));
  std::size_t n = 0;
  for (std::size_t i = 0; i < files.size() && replay(i, kept); ++i) {
    const auto& f = files[i];
    const std::string v = toml_escaped(read(f));
    write(t.path / "p.toml", edit(ex1, "system_pressure = \"100 bar\"", "system_pressure = \"" + v + "\""));
    check_run(f.string(), "design " + q(t.path / "p.toml") + " --out " + q(t.path / "out"), "p.toml");
    write(t.path / "v.toml", edit(h1, "volume = \"1.209e-3 m3\"", "volume = \"" + v + "\""));
    check_run(f.string(), "simulate " + q(t.path / "v.toml") + " --out " + q(t.path / "out"), "v.toml");
    fs::remove_all(t.path / "out");
    ++n;
  }
  CHECK(n >= kept);
  WARN(n << " of " << files.size() << " unit inputs replayed, the " << kept << " of fuzz/corpus/ among them");
}
