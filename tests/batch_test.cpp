// hstcad batch as a user runs it: every case into out/<case>/, a failing case reported without
// stopping the others, the archive index, and unchanged cases skipped on a second run.
#include <sys/wait.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support.hpp"

using namespace hstcad::test;

TEST_CASE("batch writes every dossier and an index, reports a broken case, and skips unchanged cases") {
  temp_dir t;
  const auto cases = t.path / "cases";
  fs::create_directories(cases);
  for (const char* ex : {"ex1-cylinder.toml", "hst-design1.toml", "hst-design2.toml"})
    fs::copy_file(fs::path(HSTCAD_EXAMPLES) / ex, cases / ex);
  std::ofstream(cases / "broken.toml") << "[case]\ncircuit = \"closd\"\n";
  std::ofstream(cases / "=1+1.toml") << "[case]\n";  // a name a spreadsheet would run as a formula
  const auto out = t.path / "out";
  const std::string cmd =
      std::string(HSTCAD_BINARY) + " batch " + q(cases) + " --out " + q(out) + " -j 2 --png-dpi 40";

  const auto first = sh(cmd);
  INFO(first.output);
  CHECK(first.code == 1);  // one case failed
  CHECK_THAT(first.output, Catch::Matchers::Contains("broken: failed"));
  CHECK_THAT(first.output, Catch::Matchers::Contains("case.circuit: \"closd\": unknown word"));
  for (const char* c : {"ex1-cylinder", "hst-design1", "hst-design2"}) {
    INFO(c);
    CHECK(fs::exists(out / c / "dossier.pdf"));
    CHECK(fs::exists(out / c / "inputs.sha256"));
    CHECK_THAT(first.output, Catch::Matchers::Contains(std::string(c) + ": written"));
  }
  CHECK_FALSE(fs::exists(out / "broken"));
  const std::string index = read(out / "index.csv");
  CHECK_THAT(index, Catch::Matchers::Contains("\nbroken,failed,"));
  CHECK_THAT(index, Catch::Matchers::Contains("\nhst-design2,written,closed,MA-22.7,PV-AX-BA-28.1,"));
  CHECK_THAT(index, Catch::Matchers::Contains("hst-design2/dossier.pdf"));
  CHECK_THAT(index, Catch::Matchers::Contains("\n\"'=1+1\",failed,"));

  // As another tool reads it: strict RFC 4180, the documented columns, numbers that parse.
  const auto parsed = read_as_another_tool({out / "index.csv"});
  INFO(parsed.err);
  REQUIRE(parsed.code == 0);
  const auto rows = other_tool_tables(parsed.out).at((out / "index.csv").string());
  REQUIRE(rows.size() == 5);
  std::map<std::string, csv_table::row> by_case;
  for (const auto row : rows) by_case[row.text("case")] = row;
  // A failed case: its status, exit code and every problem, as `hstcad design` reports them; no dossier.
  const auto& broken = by_case.at("broken");
  CHECK(broken["status"] == "failed");
  CHECK(broken["exit_code"] == "1");
  CHECK(broken["dossier"] == "");
  CHECK(broken["pump_pressure_pa"] == "");
  const auto alone = run("design " + q(cases / "broken.toml") + " --out " + q(t.path / "alone"));
  REQUIRE(alone.code == 1);
  CHECK(broken.text("message") + "\n" == alone.err);
  CHECK(std::count(alone.err.begin(), alone.err.end(), '\n') == 7);  // five missing tables, two bad keys
  CHECK(by_case.at("'=1+1")["status"] == "failed");
  // A written case: its numbers in SI and at full precision, the same doubles as its results.json.
  const auto& d2 = by_case.at("hst-design2");
  CHECK(d2["exit_code"] == "0");
  CHECK(d2["message"] == "");
  CHECK(d2["dossier"] == "hst-design2/dossier.pdf");
  CHECK(d2["actuator_id"] == "MA-22.7");
  const auto results = nlohmann::json::parse(read(out / "hst-design2" / "results.json"));
  for (const auto& [column, pointer] : std::map<std::string, std::string>{
           {"pump_pressure_pa", "/losses/pump_pressure_pa"},
           {"relief_setting_pa", "/losses/relief_setting_pa"},
           {"shaft_power_w", "/losses/shaft_power_w"},
           {"damping_ratio_uncompensated", "/dynamics/models/uncompensated/damping_ratio"},
           {"damping_ratio_compensated", "/dynamics/models/compensated/damping_ratio"}}) {
    INFO(column);
    CHECK(d2.number(column) == results[nlohmann::json::json_pointer(pointer)].get<double>());
  }
  // docs/validation.md: design 2's pump pressure 239.47126 bar on hstcad's line layout, and its
  // compensated pair's ζ 0.9897.
  CHECK(d2.number("pump_pressure_pa") == Approx(239.47126e5).epsilon(1e-7));
  CHECK(d2.number("damping_ratio_compensated") == Approx(0.9897).epsilon(1e-4));
  CHECK(by_case.at("ex1-cylinder")["damping_ratio_compensated"] == "");
  CHECK(sh("qpdf --check " + q(out / "index.pdf")).code == 0);

  // A second run: nothing changed, nothing is rendered again.
  const auto pdf_before = read(out / "hst-design1" / "dossier.pdf");
  const auto mtime = fs::last_write_time(out / "hst-design1" / "dossier.pdf");
  const auto second = sh(cmd);
  CHECK_THAT(second.output, Catch::Matchers::Contains("hst-design1: unchanged"));
  CHECK_THAT(second.output, Catch::Matchers::Contains("ex1-cylinder: unchanged"));
  CHECK(fs::last_write_time(out / "hst-design1" / "dossier.pdf") == mtime);
  CHECK_THAT(read(out / "index.csv"), Catch::Matchers::Contains("\nhst-design1,unchanged,closed,"));

  // A changed case is rendered again; --force renders them all.
  std::ofstream(cases / "hst-design1.toml", std::ios::app) << "\n# a comment changes the inputs' hash\n";
  const auto mtime2 = fs::last_write_time(out / "hst-design2" / "dossier.pdf");
  const auto third = sh(cmd);
  CHECK(fs::last_write_time(out / "hst-design2" / "dossier.pdf") == mtime2);
  CHECK_THAT(third.output, Catch::Matchers::Contains("hst-design1: written"));
  CHECK_THAT(third.output, Catch::Matchers::Contains("hst-design2: unchanged"));
  // The comment is in the dossier's appendix and fingerprint, so that dossier changed; the other did not.
  CHECK(read(out / "hst-design1" / "dossier.pdf") != pdf_before);
  const auto forced = sh(cmd + " --force");
  CHECK_THAT(forced.output, Catch::Matchers::Contains("hst-design2: written"));
}

TEST_CASE("batch refuses a missing path and two cases of the same name") {
  temp_dir t;
  fs::create_directories(t.path / "a");
  fs::create_directories(t.path / "b");
  fs::copy_file(fs::path(HSTCAD_EXAMPLES) / "ex1-cylinder.toml", t.path / "a" / "x.toml");
  fs::copy_file(fs::path(HSTCAD_EXAMPLES) / "ex1-cylinder.toml", t.path / "b" / "x.toml");
  const auto dup = sh(std::string(HSTCAD_BINARY) + " batch " + q(t.path / "a") + " " + q(t.path / "b") +
                      " --out " + q(t.path / "out"));
  CHECK(dup.code == 1);
  CHECK_THAT(dup.output, Catch::Matchers::Contains("two cases named \"x\""));
  const auto missing =
      sh(std::string(HSTCAD_BINARY) + " batch " + q(t.path / "nope") + " --out " + q(t.path / "out"));
  CHECK(missing.code == 1);
  CHECK_THAT(missing.output, Catch::Matchers::Contains("no such case file or directory"));
  CHECK_FALSE(fs::exists(t.path / "out"));
}

TEST_CASE("an interrupted batch leaves earlier dossiers intact and no staging directory behind") {
  temp_dir t;
  const auto cases = t.path / "cases";
  fs::create_directories(cases);
  // Four cases at -j 1: the SIGINT comes while the first is written, so the last is not reached.
  constexpr int n = 4;
  for (int k = 0; k < n; ++k)
    fs::copy_file(fs::path(HSTCAD_EXAMPLES) / "hst-design2.toml",
                  cases / ("c" + std::to_string(k) + ".toml"));
  const auto out = t.path / "out";
  const std::string base = std::string(HSTCAD_BINARY) + " batch " + q(cases) + " --out " + q(out) + " -j 1";
  REQUIRE(sh(base + " --png-dpi 40").code == 0);
  const auto last = out / ("c" + std::to_string(n - 1));
  const std::string before = read(last / "dossier.pdf");
  // Again with --force at 150 dpi (slower), interrupted with SIGINT once the first staging folder
  // appears (at most 30 s). Not after a fixed time: a background job of sh starts with SIGINT
  // ignored, and a signal that arrives before hstcad has blocked it for its signal thread (a slow
  // start under load) is discarded, and the batch runs to its end.
  const auto r = sh(base + " --force & pid=$!; i=0; until ls -a " + q(out) +
                    " | grep -q staging || [ $i -ge 600 ]; do sleep 0.05; i=$((i+1)); done; kill -INT $pid; "
                    "wait $pid; echo \"exit=$?\"");
  INFO(r.output);
  CHECK_THAT(r.output, Catch::Matchers::Contains("exit=130"));
  for (const auto& e : fs::directory_iterator(out))
    CHECK(e.path().filename().string().find("staging") == std::string::npos);
  // Each case folder holds a whole dossier: the old one or, if it finished in time, a new one.
  for (int k = 0; k < n; ++k) {
    const auto d = out / ("c" + std::to_string(k));
    INFO(d);
    CHECK(fs::exists(d / "dossier.pdf"));
    CHECK(fs::exists(d / "inputs.sha256"));
    for (const auto& e : fs::directory_iterator(d))
      CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
  }
  CHECK(read(last / "dossier.pdf") == before);
  CHECK(sh("qpdf --check " + q(last / "dossier.pdf")).code == 0);
}

TEST_CASE("a batch re-run after changing a symlinked case, catalogue and template renders that case again") {
  // Issue 25: the inputs' hash read through O_NOFOLLOW, so a linked input hashed as empty and the
  // case stayed "unchanged", its old dossier kept, after the link's target changed.
  temp_dir t;
  const auto real = t.path / "real", cases = t.path / "cases", out = t.path / "out";
  fs::create_directories(real);
  fs::create_directories(cases);
  fs::copy_file(example("ex1-cylinder.toml"), real / "ex1-cylinder.toml");
  fs::copy(HSTCAD_CATALOGUES, real / "catalogues", fs::copy_options::recursive);
  std::ofstream(real / "template.toml") << "[plots]\nheight = \"60 mm\"\n";
  fs::create_symlink(real / "ex1-cylinder.toml", cases / "ex1-cylinder.toml");
  fs::create_directory_symlink(real / "catalogues", t.path / "catalogues");
  fs::create_symlink(real / "template.toml", t.path / "template.toml");
  const std::string cmd = "batch " + q(cases) + " --png-dpi 30 --catalogues " + q(t.path / "catalogues") +
                          " --template " + q(t.path / "template.toml") + " --out " + q(out);
  const auto status = [&] {
    const auto r = run(cmd);
    INFO(r.output);
    REQUIRE(r.code == 0);
    return r.out.find("ex1-cylinder: written") != std::string::npos     ? std::string("written")
           : r.out.find("ex1-cylinder: unchanged") != std::string::npos ? std::string("unchanged")
                                                                        : r.out;
  };
  CHECK(status() == "written");
  CHECK(status() == "unchanged");
  // Each target changed in turn: the case, a catalogue the case chooses from, the template.
  std::ofstream(real / "ex1-cylinder.toml", std::ios::app) << "\n# the target changed\n";
  CHECK(status() == "written");
  CHECK(status() == "unchanged");
  std::ofstream(real / "catalogues" / "cylinders.csv", std::ios::app) << "\n";
  CHECK(status() == "written");
  CHECK(status() == "unchanged");
  std::ofstream(real / "template.toml", std::ios::trunc) << "[plots]\nheight = \"64 mm\"\n";
  CHECK(status() == "written");
}
