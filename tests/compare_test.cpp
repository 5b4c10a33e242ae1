// hstcad compare as a user runs it: Table 5.1's two designs of the same task side by side, a
// comparison of different tasks, the same case twice, and bad input.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>

#include "support.hpp"
#include "units/display.hpp"

using namespace hstcad::test;
using json = nlohmann::json;
using Catch::Matchers::Contains;

namespace {

const json& figure(const json& j, const std::string& key) {
  for (const auto& k : j["key_figures"])
    if (k["key"] == key) return k;
  FAIL("no key figure " << key);
  static const json none;
  return none;
}

std::string pdf_text(const fs::path& pdf) {
  const auto r = sh("pdftotext -layout " + q(pdf) + " -");
  REQUIRE(r.code == 0);
  return r.out;
}

}  // namespace

TEST_CASE("compare sets Table 5.1's designs 1 and 2 side by side as the same task at the same load speed") {
  temp_dir t;
  const auto r = run("compare " + q(example("hst-design1.toml")) + " " + q(example("hst-design2.toml")) +
                     " --out " + q(t.path) + " --png-dpi 30");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("hst-design1-vs-hst-design2/dossier.pdf"));
  const auto dir = t.path / "hst-design1-vs-hst-design2";
  for (const char* f : {"dossier.pdf", "page-01.png", "comparison.json", "figures/losses-vs-flow.svg",
                        "figures/scenario-1-speed.svg", "figures/scenario-1-pressure.svg",
                        "figures/scenario-1-flow.svg", "figures/compare-bode-speed_per_current-magnitude.svg",
                        "figures/compare-bode-speed_per_torque-phase.svg"})
    CHECK(fs::exists(dir / f));
  CHECK(sh("qpdf --check " + q(dir / "dossier.pdf")).code == 0);

  const json j = json::parse(read(dir / "comparison.json"));
  CHECK(j["same_task"] == true);
  CHECK(j["task_differences"].empty());
  CHECK(j["a"]["case"] == "hst-design1");
  CHECK(j["b"]["case"] == "hst-design2");

  // Table 5.1: pump displacements 0.872e-5 and 0.447e-5 m³/rad, shown in cm³/rev; delivery pipes
  // DN20 and DN15; design 2's reductor N = 6.
  using hstcad::units::display::cm3_rev;
  CHECK(figure(j, "pump_displacement")["a"].get<double>() == Approx(0.872e-5 / cm3_rev).epsilon(2e-3));
  CHECK(figure(j, "pump_displacement")["b"].get<double>() == Approx(0.447e-5 / cm3_rev).epsilon(2e-3));
  CHECK(figure(j, "delivery_dn")["a"] == 20);
  CHECK(figure(j, "delivery_dn")["b"] == 15);
  CHECK(figure(j, "gear_ratio")["a"] == 1);
  CHECK(figure(j, "gear_ratio")["b"] == 6);
  // §5.2: the same load speed, 16 rad/s, is Ω_m1 = 16 and Ω_m2 = 96 rad/s at the motors.
  CHECK(j["a"]["results"]["dynamics"]["operating_point"]["speed_rad_s"].get<double>() == Approx(16));
  CHECK(j["b"]["results"]["dynamics"]["operating_point"]["speed_rad_s"].get<double>() == Approx(96));
  // Shaft power = hydraulic power / (η_v·η_m) of each design's pump (eq. 2.17, 2.18).
  for (const char* side : {"a", "b"}) {
    const auto& pump = j[side]["results"]["design"]["pump"];
    const double eta =
        pump["volumetric_efficiency"].get<double>() * pump["mechanical_efficiency"].get<double>();
    CHECK(figure(j, "shaft_power")[side].get<double>() ==
          Approx(figure(j, "hydraulic_power")[side].get<double>() / eta).epsilon(1e-9));
  }

  // The overlaid runs span the same time. Each design alone runs six time constants of its
  // slowest pole, rounded up to 1-2-5: design 1's uncompensated pair −1.25 ± 13.25j 1/s gives
  // 6/1.25 = 4.8 → 5 s; design 2's ω_n = 8.24 rad/s, ζ = 0.104 (σ = 0.857 1/s) gives 7.0 → 10 s.
  // Design 1's runs are lengthened to design 2's.
  for (const char* side : {"a", "b"})
    for (const auto& run : j[side]["results"]["dynamics"]["runs"])
      CHECK(run["duration_s"].get<double>() == Approx(10));

  // The speed is compared at the load: the motor's deviation divided by N.
  int matched = 0;
  for (const auto& m : j["transient_metrics"]) {
    if (m["state"] != "load speed") continue;
    for (const char* side : {"a", "b"}) {
      const double N = figure(j, "gear_ratio")[side].get<double>();
      for (const auto& run : j[side]["results"]["dynamics"]["runs"])
        if (run["name"] == m["scenario"] && run["model"] == m["model"]) {
          CHECK(m[std::string("peak_") + side].get<double>() ==
                Approx(run["metrics"]["speed"]["peak_rad_s"].get<double>() / N).epsilon(1e-12));
          ++matched;
        }
    }
  }
  CHECK(matched == 2 * 2 * 5);  // two designs × two models × five default scenarios

  const std::string text = pdf_text(dir / "dossier.pdf");
  CHECK_THAT(text, Contains("Design comparison"));
  CHECK_THAT(text, Contains("hstcad design comparison · 2026-12-14"));
  CHECK_THAT(text, Contains("Both cases describe the same task"));
  CHECK_THAT(text, Contains("PV-AX-SW-54.8"));
  CHECK_THAT(text, Contains("PV-AX-BA-28.1"));
  CHECK_THAT(text, Contains("Scenario “u +10 % U_m”"));
  CHECK_THAT(text, Contains("At a glance"));
  // A 10 % torque step raises the pressure by a few bar, far from the relief margins of 39.3 and
  // 91.0 bar (P_set − P_0 of Table 5.1's operating points): named, not drawn.
  CHECK_THAT(text,
             Contains("The relief settings, 39.3 bar (A) and 91.0 bar (B) above P_0, are off the scale."));
  CHECK_FALSE(std::regex_search(text, std::regex(R"(\b(nan|inf)\b)", std::regex::icase)));
}

TEST_CASE(
    "compare of a cylinder case and a motor case names the differences of the task and has no dynamics") {
  temp_dir t;
  const auto r = run("compare " + q(example("ex1-cylinder.toml")) + " " + q(example("hst-design1.toml")) +
                     " --out " + q(t.path) + " --png-dpi 30");
  REQUIRE(r.code == 0);
  const auto dir = t.path / "ex1-cylinder-vs-hst-design1";
  const json j = json::parse(read(dir / "comparison.json"));
  CHECK(j["same_task"] == false);
  const std::string diff = j["task_differences"].dump();
  CHECK_THAT(diff, Contains("circuit: open vs closed"));
  CHECK_THAT(diff, Contains("actuator: cylinder vs motor"));
  CHECK_THAT(diff, Contains("load.force: 60000 N vs not given"));
  // A quantity only one design has is null on the other side, not zero.
  CHECK(figure(j, "motor_displacement")["a"].is_null());
  CHECK(figure(j, "motor_displacement")["b"].get<double>() == Approx(298));
  CHECK(figure(j, "piston_diameter")["b"].is_null());
  CHECK(j["transient_metrics"].size() == 5 * 2 * 3);  // design 1's runs only
  for (const auto& m : j["transient_metrics"]) CHECK(m["peak_a"].is_null());
  CHECK_FALSE(fs::exists(dir / "figures/scenario-1-speed.svg"));
  const std::string text = pdf_text(dir / "dossier.pdf");
  CHECK_THAT(text, Contains("do not describe the same task"));
  CHECK_THAT(text, Contains("has no dynamic model"));
  CHECK_THAT(text, !Contains("Poles and damping"));
}

TEST_CASE("compare names a load that differs and not a speed written in other units") {
  temp_dir t;
  std::string text = read(example("hst-design2.toml"));
  text.replace(text.find("\"36 N*m\""), 8, "\"40 N*m\"");
  // 210 rpm = 210·2π/60 rad/s: the same requirement written otherwise.
  text.replace(text.find("\"210 rpm\""), 9, "\"21.991148575128552 rad/s\"");
  write(t.path / "heavier.toml", text);
  const auto r = run("compare " + q(example("hst-design2.toml")) + " " + q(t.path / "heavier.toml") +
                     " --out " + q(t.path / "out") + " --png-dpi 30");
  REQUIRE(r.code == 0);
  const json j = json::parse(read(t.path / "out/hst-design2-vs-heavier/comparison.json"));
  CHECK(j["same_task"] == false);
  REQUIRE(j["task_differences"].size() == 1);
  CHECK(j["task_differences"][0] == "load.torque: 36 N*m vs 40 N*m");
  // Through the reductor, 4 N·m more at the load is 4/N more at the motor (eq. 2.5, 2.8).
  CHECK(figure(j, "motor_torque")["b"].get<double>() - figure(j, "motor_torque")["a"].get<double>() ==
        Approx(4.0 / 6).epsilon(1e-9));
}

TEST_CASE("the same case compared with itself differs in nothing") {
  temp_dir t;
  const auto r = run("compare " + q(example("ex1-cylinder.toml")) + " " + q(example("ex1-cylinder.toml")) +
                     " --name self --out " + q(t.path) + " --png-dpi 30");
  REQUIRE(r.code == 0);
  const json j = json::parse(read(t.path / "self/comparison.json"));
  CHECK(j["same_task"] == true);
  for (const auto& k : j["key_figures"]) CHECK(k["a"] == k["b"]);
  const std::string text = pdf_text(t.path / "self/dossier.pdf");
  CHECK_THAT(text, Contains("+0.0"));
  CHECK_THAT(text, Contains("equal"));
}

TEST_CASE("compare writes the same bytes twice, replacing the previous comparison as a whole") {
  temp_dir t;
  const std::string args = "compare " + q(example("ex1-cylinder.toml")) + " " +
                           q(example("hst-design2.toml")) + " --out " + q(t.path) + " --png-dpi 30";
  REQUIRE(run(args).code == 0);
  const auto dir = t.path / "ex1-cylinder-vs-hst-design2";
  const std::string pdf = read(dir / "dossier.pdf"), json_text = read(dir / "comparison.json");
  write(dir / "stale.txt", "from an earlier run");
  REQUIRE(run(args).code == 0);
  CHECK(read(dir / "dossier.pdf") == pdf);
  CHECK(read(dir / "comparison.json") == json_text);
  CHECK_FALSE(fs::exists(dir / "stale.txt"));
  for (const auto& e : fs::directory_iterator(t.path))
    CHECK(e.path().filename().string().find("staging") == std::string::npos);
}

TEST_CASE("bad input to compare exits with the case's code, names the file and writes nothing") {
  temp_dir t;
  const auto out = t.path / "out";
  SECTION("a malformed case B") {
    write(t.path / "broken.toml", "[case\ntitle = 1\n");
    const auto r = run("compare " + q(example("ex1-cylinder.toml")) + " " + q(t.path / "broken.toml") +
                       " --out " + q(out));
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains("broken.toml:1"));
  }
  SECTION("an infeasible case A") {
    std::string text = read(example("ex1-cylinder.toml"));
    text.replace(text.find("\"60000 N\""), 9, "\"6000000 N\"");
    write(t.path / "big.toml", text);
    const auto r =
        run("compare " + q(t.path / "big.toml") + " " + q(example("ex1-cylinder.toml")) + " --out " + q(out));
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains("big.toml") && Contains("no cylinder of type AB"));
  }
  SECTION("a folder name that leaves --out") {
    const auto r = run("compare " + q(example("ex1-cylinder.toml")) + " " + q(example("ex1-cylinder.toml")) +
                       " --name ../elsewhere --out " + q(out));
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains("--name") && Contains("../elsewhere"));
  }
  SECTION("a folder name no folder under --out may have, refused before the designs (issue 25)") {
    const auto r = run("compare " + q(example("ex1-cylinder.toml")) + " " + q(example("ex1-cylinder.toml")) +
                       " --name " + std::string(250, 'n') + " --out " + q(out));
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains("--name") && Contains("the name is longer than 200 bytes"));
  }
  SECTION("one case only") {
    const auto r = run("compare " + q(example("ex1-cylinder.toml")) + " --out " + q(out));
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains("case_b"));
  }
  CHECK_FALSE(fs::exists(out));
}
