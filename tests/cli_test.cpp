// The hstcad executable as a user runs it: exit codes, messages, and what it writes (or does not).
#include <fmt/format.h>
#include <sys/wait.h>

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>

#include "core/strings.hpp"
#include "core/version.hpp"
#include "support.hpp"

using namespace hstcad::test;
using Catch::Matchers::Contains;

TEST_CASE("the version flag prints the tool version and the help flag the commands and exit codes") {
  const auto v = run("--version");
  CHECK(v.code == 0);
  CHECK_THAT(v.output, Catch::Matchers::Contains(std::string("hstcad ") + hstcad::version()));
  const auto h = run("--help");
  CHECK(h.code == 0);
  CHECK_THAT(h.output, Catch::Matchers::Contains("design"));
  CHECK_THAT(h.output, Catch::Matchers::Contains("2 no feasible design"));
}

TEST_CASE("design writes results.json with the documented keys and losses.csv") {
  temp_dir out;
  const auto r = run("design " + example("ex1-cylinder.toml") + " --out " + q(out.path));
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.output, Catch::Matchers::Contains("pump pressure"));
  CHECK_THAT(r.output, Catch::Matchers::Contains("CYL-AB-100-70"));
  const auto dir = out.path / "ex1-cylinder";
  const auto j = nlohmann::json::parse(read(dir / "results.json"));
  for (const char* ptr : {"/design/actuator/id",
                          "/design/actuator/piston_diameter_m",
                          "/design/actuator/rod_diameter_m",
                          "/design/load_pressure_pa",
                          "/design/required_flow_m3_s",
                          "/design/pump/id",
                          "/design/pump/displacement_m3_rad",
                          "/design/pump/actual_flow_m3_s",
                          "/design/return_flow_m3_s",
                          "/design/velocity_forward_m_s",
                          "/design/velocity_backward_m_s",
                          "/design/pipes/suction/dn_mm",
                          "/design/pipes/delivery/inner_diameter_m",
                          "/design/pipes/return/dn_mm",
                          "/design/directional_valve/ng",
                          "/design/relief_valve/ng",
                          "/design/filter/id",
                          "/design/candidates/pumps",
                          "/losses/items",
                          "/losses/total_pa",
                          "/losses/total_coefficient_pa_s2_m6",
                          "/losses/pump_inlet_pressure_pa",
                          "/losses/pump_pressure_pa",
                          "/losses/relief_setting_pa",
                          "/losses/hydraulic_power_w",
                          "/losses/shaft_power_w",
                          "/viscosity_sweep"}) {
    INFO(ptr);
    CHECK(j.contains(nlohmann::json::json_pointer(ptr)));
  }
  CHECK(j["/losses/items"_json_pointer].size() == 8);
  CHECK(j["/design/pipes/delivery/dn_mm"_json_pointer] == 20);
  CHECK(j["/losses/pump_pressure_pa"_json_pointer].get<double>() == Approx(96.84238e5).epsilon(1e-4));
  // Every candidate list marks exactly one chosen entry per role.
  for (const auto& [family, entries] : j["design"]["candidates"].items()) {
    std::map<std::string, int> chosen;
    for (const auto& e : entries) chosen[e["role"]] += e["chosen"].get<bool>();
    for (const auto& [role, n] : chosen) {
      INFO(family << " " << role);
      CHECK(n == 1);
    }
  }
  const std::string csv = read(dir / "losses.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 9);
  CHECK(csv.rfind("id,label,flow_m3_s,", 0) == 0);
}

TEST_CASE("a motor case writes the motor's displacement and no directional valve") {
  temp_dir out;
  const auto r = run("design " + example("hst-design2.toml") + " --out " + q(out.path));
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(read(out.path / "hst-design2" / "results.json"));
  CHECK(j["/design/actuator/displacement_m3_rad"_json_pointer].get<double>() ==
        Approx(22.7e-6 / (2 * 3.141592653589793)));
  CHECK(j["/design/directional_valve"_json_pointer].is_null());
  CHECK(j["/losses/items"_json_pointer].size() == 4);
}

TEST_CASE("a bad case file exits 1 with file, line and column and writes nothing") {
  temp_dir out;
  std::string text = read(example("ex1-cylinder.toml"));
  text.replace(text.find("\"100 bar\""), 9, "100");
  const auto bad = out.path / "bad.toml";
  write(bad, text);
  const auto r = run("design " + q(bad) + " --out " + q(out.path / "o"));
  CHECK(r.code == 1);
  CHECK_THAT(r.output,
             Catch::Matchers::Contains(bad.string() + ":9:19: case.system_pressure: 100: a bare number"));
  CHECK_FALSE(fs::exists(out.path / "o"));
}

TEST_CASE("an infeasible design exits 2 naming the family and writes nothing") {
  temp_dir out;
  std::string text = read(example("ex1-cylinder.toml"));
  text.replace(text.find("\"60000 N\""), 9, "\"6000000 N\"");
  const auto big = out.path / "big.toml";
  write(big, text);
  const auto r = run("design " + q(big) + " --out " + q(out.path / "o"));
  CHECK(r.code == 2);
  CHECK_THAT(r.output, Catch::Matchers::Contains("no cylinder of type AB"));
  CHECK_FALSE(fs::exists(out.path / "o"));
}

TEST_CASE("a missing catalogue directory exits 1") {
  temp_dir out;
  const auto r = run("design " + example("ex1-cylinder.toml") + " --catalogues " + q(out.path / "none") +
                     " --out " + q(out.path));
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("the catalogue directory does not exist"));
}

TEST_CASE("an output path that is a file exits 3 and a failed run leaves earlier results intact") {
  temp_dir out;
  write(out.path / "file", "x");
  const auto r = run("design " + example("ex1-cylinder.toml") + " --out " + q(out.path / "file"));
  CHECK(r.code == 3);
  CHECK_THAT(r.output, Catch::Matchers::Contains("cannot"));

  // A good run, then a failing one into the same folder: the first results stay as they were.
  REQUIRE(run("design " + example("ex1-cylinder.toml") + " --out " + q(out.path)).code == 0);
  const std::string before = read(out.path / "ex1-cylinder" / "results.json");
  const auto bad = out.path / "ex1-cylinder.toml";
  std::string text = read(example("ex1-cylinder.toml"));
  text.replace(text.find("\"0.15 m/s\""), 10, "\"0.15 N\"");
  write(bad, text);
  CHECK(run("design " + q(bad) + " --out " + q(out.path)).code == 1);
  CHECK(read(out.path / "ex1-cylinder" / "results.json") == before);
  for (const auto& e : fs::directory_iterator(out.path / "ex1-cylinder"))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("a viscosity sweep on the command line overrides the case's and bad syntax exits 1") {
  temp_dir out;
  const auto r = run("design " + example("hst-design1.toml") + " --out " + q(out.path) +
                     " --viscosity-sweep '10 cSt:50 cSt:5'");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(read(out.path / "hst-design1" / "results.json"));
  REQUIRE(j["viscosity_sweep"].size() == 5);
  CHECK(j["viscosity_sweep"][0]["viscosity_m2_s"].get<double>() == Approx(10e-6));
  CHECK(j["viscosity_sweep"][4]["viscosity_m2_s"].get<double>() == Approx(50e-6));
  const auto b = run("design " + example("hst-design1.toml") + " --out " + q(out.path) +
                     " --viscosity-sweep '10 cSt:50'");
  CHECK(b.code == 1);
  CHECK_THAT(b.output, Catch::Matchers::Contains("--viscosity-sweep"));
}

TEST_CASE("simulate writes transients.csv and the dynamics part of results.json") {
  temp_dir out;
  const auto r = run("simulate " + example("hst-design2.toml") + " --out " + q(out.path));
  INFO(r.output);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.output, Catch::Matchers::Contains("Poles and damping"));
  const auto dir = out.path / "hst-design2";
  const auto j = nlohmann::json::parse(read(dir / "results.json"));
  for (const char* ptr : {"/dynamics/parameters/inertia_kg_m2",
                          "/dynamics/parameters/viscous_friction_n_m_s_rad",
                          "/dynamics/parameters/load_torque_n_m",
                          "/dynamics/parameters/bulk_modulus_pa",
                          "/dynamics/parameters/volume_m3",
                          "/dynamics/parameters/kq_m3_rad_s",
                          "/dynamics/parameters/ks_rad_a",
                          "/dynamics/parameters/tau_p_s",
                          "/dynamics/parameters/kp_rad_pa",
                          "/dynamics/parameters/displacement_m3_rad",
                          "/dynamics/parameters/mechanical_efficiency",
                          "/dynamics/parameters/volumetric_efficiency",
                          "/dynamics/parameters/relief_setting_pa",
                          "/dynamics/operating_point/speed_rad_s",
                          "/dynamics/operating_point/pressure_pa",
                          "/dynamics/operating_point/current_a",
                          "/dynamics/models/uncompensated/a",
                          "/dynamics/models/compensated/eigenvalues_re",
                          "/dynamics/models/compensated/eigenvalues_im",
                          "/dynamics/models/compensated/natural_frequency_rad_s",
                          "/dynamics/models/uncompensated/damping_ratio",
                          "/dynamics/runs/0/metrics/speed/settling_time_s",
                          "/dynamics/runs/0/relief_energy_j",
                          "/dynamics/runs/0/step_current_a",
                          "/design/pump/id",
                          "/losses/pump_pressure_pa"}) {
    INFO(ptr);
    CHECK(j.contains(nlohmann::json::json_pointer(ptr)));
  }
  // The default scenarios: 3 current and 2 torque steps on both models.
  CHECK(j["dynamics"]["runs"].size() == 10);
  CHECK(j["/dynamics/parameters/relief_setting_pa"_json_pointer].get<double>() == Approx(270e5));
  const std::string csv = read(dir / "transients.csv");
  CHECK(csv.substr(0, csv.find('\n')) ==
        "scenario,model,simulation,t_s,speed_rad_s,load_pressure_pa,flow_m3_s,speed_deviation_rad_s,"
        "load_pressure_deviation_pa,flow_deviation_m3_s,relief_open,line_a_pressure_gauge_pa,line_b_pressure_"
        "gauge_pa,swivel_angle_rad,relief_flow_m3_s,makeup_flow_m3_s,charge_relief_return_m3_s");
  // Design 2's slowest pole has σ = ζ·ω_n = 0.104 × 8.24 = 0.857 1/s: six time constants are
  // 7.0 s, rounded up to 10 s, which settles every run; 10 runs of 10 s at 1 ms, both ends, on
  // the linear and on the large-signal model.
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 2 * 10 * 10001);
  CHECK(csv.find("\nu +10 % U_m,uncompensated,linear,0,96,") !=
        std::string::npos);  // Ω_0 = 6 × 16 rad/s (§5.2)
  CHECK(csv.find("\nu +10 % U_m,uncompensated,large_signal,0,96,") != std::string::npos);
}

TEST_CASE(
    "another tool reads results.json, losses.csv, transients.csv and frequency_response.csv: strict CSV, "
    "numbers, the JSON schema") {
  temp_dir out;
  REQUIRE(run("design " + example("ex1-cylinder.toml") + " --out " + q(out.path)).code == 0);
  REQUIRE(run("simulate " + example("hst-design1.toml") + " --out " + q(out.path)).code == 0);
  const auto ex1 = out.path / "ex1-cylinder", d1 = out.path / "hst-design1";
  const auto r =
      read_as_another_tool({ex1 / "results.json", ex1 / "losses.csv", d1 / "results.json", d1 / "losses.csv",
                            d1 / "transients.csv", d1 / "frequency_response.csv"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto parsed = other_tool_tables(r.out);
  const auto num = [](const csv_table::row& row, const char* column) { return row.number(column); };

  // results.json: the layout version and the case's date (examples/*.toml give 2026-12-14).
  const auto j = nlohmann::json::parse(read(d1 / "results.json"));
  CHECK(j["schema_version"] == 4);
  CHECK(read(d1 / "results.json").rfind("{\n  \"schema_version\": 4,\n", 0) == 0);  // the first key
  CHECK(j["/case/date"_json_pointer] == "2026-12-14");

  // losses.csv of EX1: the thesis's valve loss P→A, 5.76551 bar at Q_p = 63 cm3/rev × 1450 rpm × 0.85,
  // under an ASCII label.
  const auto& losses = parsed.at((ex1 / "losses.csv").string());
  REQUIRE(losses.size() == 8);
  CHECK(losses[2]["id"] == "valve_p_a");
  CHECK(losses[2]["label"] == "directional valve P->A");
  CHECK(num(losses[2], "flow_m3_s") == Approx(63e-6 * 1450 / 60 * 0.85).epsilon(1e-9));
  CHECK(num(losses[2], "dp_pa") == Approx(5.76551e5).epsilon(1e-5));
  CHECK(losses[2]["length_m"] == "");

  // transients.csv of design 1: 10 runs at 1 ms, each from the operating point of Table 5.1:
  // Ω_0 = 16 rad/s, P_0 = (M + B·Ω_0)/(D_m·η_m) with M 36 N·m, B 20 N·m·s/rad, D_m 298 cm3/rev,
  // η_m 0.93; Q_0 = D_m·Ω_0/η_v with η_v 0.90. The relief valve holds P_set = 120 bar.
  const double D_m = 298e-6 / (2 * 3.141592653589793), Omega_0 = 16, P_0 = (36 + 20 * 16) / (D_m * 0.93),
               Q_0 = D_m * 16 / 0.90, P_set = 120e5;
  CHECK(P_0 == Approx(80.708e5).epsilon(1e-4));
  const auto& rows = parsed.at((d1 / "transients.csv").string());
  // Each run has round(duration/T) + 1 rows, its duration as results.json gives it.
  // Linear and large-signal runs alike.
  std::map<std::tuple<std::string, std::string, std::string>, int> expected;
  std::size_t total = 0;
  for (const auto& run : j["dynamics"]["runs"]) {
    const int n = static_cast<int>(std::lround(run["duration_s"].get<double>() / 1e-3)) + 1;
    expected[{run["name"], run["model"], "linear"}] = n;
    expected[{run["name"], run["model"], "large_signal"}] = n;
    total += 2 * static_cast<std::size_t>(n);
  }
  REQUIRE(expected.size() == 20);
  REQUIRE(rows.size() == total);
  // The large-signal model's defaults (docs/dynamics.md §9.2): relief valves passing their rated
  // flow at 10 % over the setting, with the opening smoothed over 5 % of that (so at most
  // 1.025 × 10 % over it); a finite charge pump (15 % of Q_p,max) whose pressure may fall when the
  // loop takes more, so that a line is bounded only by the vapour pressure, 0.01 bar absolute.
  const double p_floor = 0.01e5 - 1e5, override = 0.1 * P_set;
  std::map<std::tuple<std::string, std::string, std::string>, int> samples;
  int open = 0, open_large = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto row = rows[i];
    const int k = samples[{row.text("scenario"), row.text("model"), row.text("simulation")}]++;
    INFO("row " << i + 2 << ": " << row.dump());
    REQUIRE(num(row, "t_s") == Approx(k * 1e-3).margin(1e-12));
    CHECK(num(row, "speed_rad_s") == Approx(Omega_0 + num(row, "speed_deviation_rad_s")).epsilon(1e-8));
    CHECK(num(row, "load_pressure_pa") == Approx(P_0 + num(row, "load_pressure_deviation_pa")).epsilon(1e-8));
    CHECK(num(row, "flow_m3_s") == Approx(Q_0 + num(row, "flow_deviation_m3_s")).epsilon(1e-8));
    if (row["simulation"] == "large_signal") {
      const double pA = num(row, "line_a_pressure_gauge_pa"), pB = num(row, "line_b_pressure_gauge_pa");
      CHECK(num(row, "load_pressure_pa") == Approx(pA - pB).epsilon(1e-8));
      CHECK(std::min(pA, pB) > p_floor);
      CHECK(num(row, "load_pressure_pa") <= P_set + 1.025 * override);
      // The charge circuit's flow, split by its sign: never both at once.
      CHECK(num(row, "makeup_flow_m3_s") >= 0);
      CHECK(num(row, "charge_relief_return_m3_s") >= 0);
      CHECK(num(row, "makeup_flow_m3_s") * num(row, "charge_relief_return_m3_s") == 0);
      if (row["relief_open"] == "1") {
        ++open_large;
        CHECK(num(row, "load_pressure_pa") > P_set);
        CHECK(num(row, "relief_flow_m3_s") > 0);
      }
      continue;
    }
    CHECK(row["line_a_pressure_gauge_pa"] == "");
    CHECK(num(row, "load_pressure_pa") <= P_set * (1 + 1e-8));
    if (row["relief_open"] == "1") {
      ++open;
      CHECK(num(row, "load_pressure_pa") == Approx(P_set).epsilon(1e-8));
    }
    if (k == 0) {
      CHECK(num(row, "speed_rad_s") == Omega_0);
      CHECK(num(row, "load_pressure_pa") == Approx(P_0).epsilon(1e-8));
      CHECK(num(row, "flow_m3_s") == Approx(Q_0).epsilon(1e-8));
    }
  }
  CHECK(samples == expected);
  CHECK(open > 0);        // the +20 % and +50 % steps reach the relief setting
  CHECK(open_large > 0);  // and open the large-signal model's relief valves

  // frequency_response.csv: 2 models × 3 transfer functions × 400 frequencies. At the lowest one,
  // a decade below the slowest pole, |ω_m/u| of the uncompensated model is its DC gain
  // K_s·K_q·η_v/D_m = 0.66987 × 4.6954e-3 × 0.9/D_m (Table 5.1) to 0.1 dB.
  const auto& fr = parsed.at((d1 / "frequency_response.csv").string());
  REQUIRE(fr.size() == 2 * 3 * 400);
  CHECK(fr[0]["model"] == "uncompensated");
  CHECK(fr[0]["transfer_function"] == "speed_per_current");
  CHECK(num(fr[0], "magnitude_db_re_gain_unit") ==
        Approx(20 * std::log10(0.66987 * 4.6954e-3 * 0.9 / D_m)).margin(0.1));
  CHECK(num(fr[0], "discrete_magnitude_db_re_gain_unit") ==
        Approx(num(fr[0], "magnitude_db_re_gain_unit")).margin(1e-3));
  // The pressure gain re 1 bar/A, as the dossier plots it: 100 dB below its value re 1 Pa/A.
  const auto at = std::find_if(fr.begin(), fr.end(), [](const auto& row) {
    return row["transfer_function"] == "pressure_per_current";
  });
  REQUIRE(at != fr.end());
  CHECK((*at)["gain_unit"] == "bar/A");
}

TEST_CASE(
    "the reader of the outputs refuses a ragged row, a formula cell and a results.json off the schema") {
  // The checks of the test above can fail: tests/read_outputs.py on broken files.
  temp_dir t;
  REQUIRE(run("design " + example("ex1-cylinder.toml") + " --out " + q(t.path)).code == 0);
  const auto dir = t.path / "ex1-cylinder";
  std::string losses = read(dir / "losses.csv");
  const std::string header = losses.substr(0, losses.find('\n') + 1);
  write(t.path / "losses.csv", losses + "suction,L1\n");
  auto r = read_as_another_tool({t.path / "losses.csv"});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Matchers::Contains("row 10: 2 cells, the header has 18"));
  write(t.path / "losses.csv", header + "x,=1+1,1,,,,,,,,,,,,,,,0\n");
  r = read_as_another_tool({t.path / "losses.csv"});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Matchers::Contains("label: '=1+1' would run as a spreadsheet formula"));
  write(t.path / "losses.csv", header + "x,y,fast,,,,,,,,,,,,,,,0\n");
  r = read_as_another_tool({t.path / "losses.csv"});
  CHECK_THAT(r.err, Catch::Matchers::Contains("flow_m3_s: 'fast' is not a number"));
  std::string json = read(dir / "results.json");
  write(t.path / "results.json", edit(json, "\"schema_version\": 4", "\"schema_version\": 1"));
  r = read_as_another_tool({t.path / "results.json"});
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Matchers::Contains("/schema_version: 4 was expected"));
}

TEST_CASE(
    "a scenario name that a spreadsheet would run as a formula is written as quoted text in transients.csv") {
  temp_dir t;
  const auto c = t.path / "formula.toml";
  write(
      c,
      read(example("hst-design2.toml")) +
          "\n[[dynamics.scenario]]\nname = \"=HYPERLINK(\\\"http://x\\\", \\\"y\\\")\"\ncurrent = \"-10 %\"\n"
          "duration = \"0.01 s\"\nmodels = [\"compensated\"]\n");
  const auto r = run("simulate " + q(c) + " --out " + q(t.path));
  INFO(r.output);
  REQUIRE(r.code == 0);
  const std::string csv = read(t.path / "formula" / "transients.csv");
  CHECK(csv.find("\n\"'=HYPERLINK(\"\"http://x\"\", \"\"y\"\")\",compensated,linear,0,") !=
        std::string::npos);
  const auto parsed = read_as_another_tool({t.path / "formula" / "transients.csv"});
  INFO(parsed.err);
  REQUIRE(parsed.code == 0);
  const auto rows = other_tool_tables(parsed.out).at((t.path / "formula" / "transients.csv").string());
  REQUIRE(rows.size() == 2 * 11);  // 0.01 s at 1 ms, both ends, linear and large-signal
  CHECK(rows[0]["scenario"] == "'=HYPERLINK(\"http://x\", \"y\")");
}

TEST_CASE(
    "the case's project, designer, checker and revision fill the dossier's title block over the template's") {
  temp_dir t;
  const auto c = t.path / "titled.toml";
  write(c, edit(read(example("ex1-cylinder.toml")), "job = \"EX1\"\n",
                "job = \"EX1\"\nproject = \"Press line 4\"\ndesigner = \"A. Engineer\"\nchecker = \"B. "
                "Checker\"\n"));
  const auto r =
      run("dossier " + q(c) + " " + example("ex1-cylinder.toml") + " --out " + q(t.path) + " --png-dpi 30");
  INFO(r.output);
  REQUIRE(r.code == 0);
  const auto page1 = [&](const std::string& name) {
    return sh("pdftotext -f 1 -l 1 " + q(t.path / name / "dossier.pdf") + " -").out;
  };
  const std::string titled = page1("titled"), plain = page1("ex1-cylinder");
  // The case's values, and the template's revision where the case gives none.
  for (const char* v : {"Press line 4", "A. Engineer", "B. Checker", "revision A"})
    CHECK_THAT(titled, Contains(v));
  CHECK_THAT(sh("pdfinfo " + q(t.path / "titled" / "dossier.pdf")).out, Contains("A. Engineer"));
  // Without them, templates/default.toml's.
  CHECK_THAT(plain, Contains("hstcad example cases"));
  CHECK_FALSE(plain.find("A. Engineer") != std::string::npos);
  const auto j = nlohmann::json::parse(read(t.path / "titled" / "results.json"));
  CHECK(j["/case/designer"_json_pointer] == "A. Engineer");
  CHECK(j["/case/revision"_json_pointer] == "");
  // A bad entry is bad input: exit 1, file:line:column, nothing written.
  write(c, edit(read(c), "designer = \"A. Engineer\"", "designer = \"\""));
  const auto bad = run("dossier " + q(c) + " --out " + q(t.path / "bad"));
  CHECK(bad.code == 1);
  CHECK_THAT(bad.err, Contains(c.string() + ":9:12: case.designer: \"\": must not be empty or blank"));
  CHECK_FALSE(fs::exists(t.path / "bad"));
}

TEST_CASE(
    "init writes a case file that designs and simulates as written, and never overwrites without --force") {
  temp_dir t;
  // cylinder: to stdout and to a file, the same text; it is job EX1, so the thesis's pump pressure.
  const auto out = run("init cylinder");
  REQUIRE(out.code == 0);
  CHECK_THAT(out.out, Contains("docs/case-format.md"));
  const auto cyl = t.path / "cyl.toml";
  const auto w = run("init cylinder " + q(cyl));
  INFO(w.output);
  REQUIRE(w.code == 0);
  CHECK(read(cyl) == out.out);
  const auto d = run("design " + q(cyl) + " --out " + q(t.path / "o"));
  INFO(d.output);
  REQUIRE(d.code == 0);
  const auto jc = nlohmann::json::parse(read(t.path / "o" / "cyl" / "results.json"));
  CHECK(jc["/design/actuator/id"_json_pointer] == "CYL-AB-100-70");
  CHECK(jc["/losses/pump_pressure_pa"_json_pointer].get<double>() == Approx(96.84238e5).epsilon(1e-5));

  // hst: simulates as written (Table 5.1 design 1: the thesis's pump and motor), one scenario of 2 s.
  const auto hst = t.path / "sub" / "hst.toml";
  REQUIRE(run("init hst " + q(hst)).code == 0);
  const auto s = run("simulate " + q(hst) + " --out " + q(t.path / "o"));
  INFO(s.output);
  REQUIRE(s.code == 0);
  const auto jh = nlohmann::json::parse(read(t.path / "o" / "hst" / "results.json"));
  CHECK(jh["/design/actuator/id"_json_pointer] == "MR-298");
  CHECK(jh["/design/pump/id"_json_pointer] == "PV-AX-SW-54.8");
  CHECK(jh["/dynamics/runs"_json_pointer].size() == 2);
  CHECK(jh["/dynamics/models/compensated/damping_ratio"_json_pointer].get<double>() ==
        Approx(0.7).epsilon(1e-9));
  const std::string tr = read(t.path / "o" / "hst" / "transients.csv");
  CHECK(std::count(tr.begin(), tr.end(), '\n') == 1 + 2 * 2 * 2001);  // linear and large-signal

  // An existing file stays as it was without --force; with it, it is replaced.
  write(cyl, "# mine\n");
  const auto again = run("init hst " + q(cyl));
  CHECK(again.code == 1);
  CHECK_THAT(again.err,
             Contains(cyl.string() + ": the file exists; hstcad init does not overwrite it (use --force"));
  CHECK(read(cyl) == "# mine\n");
  REQUIRE(run("init hst " + q(cyl) + " --force").code == 0);
  CHECK(read(cyl) == read(hst));
  // A directory, an unknown kind: exit 1, nothing written.
  const auto dir = run("init hst " + q(t.path / "sub"));
  CHECK(dir.code == 1);
  CHECK_THAT(dir.err, Contains("is a directory"));
  const auto kind = run("init hts " + q(t.path / "x.toml"));
  CHECK(kind.code == 1);
  CHECK_THAT(
      kind.err,
      Contains(
          "init: \"hts\": unknown kind of case; accepted: \"cylinder\" or \"hst\" (did you mean \"hst\"?)"));
  CHECK_FALSE(fs::exists(t.path / "x.toml"));
  for (const auto& e : fs::directory_iterator(t.path))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("CSV text cells are quoted per RFC 4180 and kept from running as spreadsheet formulas") {
  CHECK(hstcad::csv_text("u +10 % U_m") == "u +10 % U_m");
  CHECK(hstcad::csv_text("") == "");
  CHECK(hstcad::csv_text("a,b") == "\"a,b\"");
  CHECK(hstcad::csv_text("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(hstcad::csv_text("two\nlines") == "\"two\nlines\"");
  CHECK(hstcad::csv_text("cr\rinside") == "\"cr\rinside\"");
  for (const char* f : {"=1+1", "+1", "-10 % U_m", "@SUM(A1)", "\tx", "\rx"})
    CHECK(hstcad::csv_text(f) == "\"'" + std::string(f) + "\"");
  CHECK(hstcad::csv_text("=HYPERLINK(\"http://x\")") == "\"'=HYPERLINK(\"\"http://x\"\")\"");
}

TEST_CASE("simulate refuses a cylinder case and a bad step size") {
  temp_dir out;
  const auto c = run("simulate " + example("ex1-cylinder.toml") + " --out " + q(out.path));
  CHECK(c.code == 1);
  CHECK_THAT(c.output, Catch::Matchers::Contains("closed-circuit HST with a motor"));
  const auto s = run("simulate " + example("hst-design1.toml") + " --out " + q(out.path) + " --step 5kg");
  CHECK(s.code == 1);
  CHECK_THAT(s.output, Catch::Matchers::Contains("command line: --step: \"5kg\""));
  const auto big = run("simulate " + example("hst-design1.toml") + " --out " + q(out.path) + " --step 100ms");
  CHECK(big.code == 1);
  CHECK_THAT(big.output, Catch::Matchers::Contains("below the fastest time constant"));
  CHECK_FALSE(fs::exists(out.path / "hst-design1"));
  CHECK_FALSE(fs::exists(out.path / "ex1-cylinder"));
}

TEST_CASE("a broken catalogue exits 1 naming file, line, column and rule, and writes nothing") {
  temp_dir out;
  const auto cat = out.path / "cat";
  fs::create_directories(cat);
  for (const auto& e : fs::directory_iterator(HSTCAD_CATALOGUES))
    fs::copy_file(e.path(), cat / e.path().filename());
  // Row 2 of pumps.csv: make its volumetric efficiency 1.5.
  std::string pumps = read(cat / "pumps.csv");
  const auto line2 = pumps.find('\n') + 1;
  std::string row = pumps.substr(line2, pumps.find('\n', line2) - line2);
  std::vector<std::string> cells;
  for (std::size_t a = 0, b; a <= row.size(); a = b + 1) {
    b = row.find(',', a);
    if (b == std::string::npos) b = row.size();
    cells.push_back(row.substr(a, b - a));
  }
  cells[7] = "1.5";  // volumetric_efficiency
  std::string fixed;
  for (std::size_t i = 0; i < cells.size(); ++i) fixed += (i ? "," : "") + cells[i];
  pumps.replace(line2, row.size(), fixed);
  write(cat / "pumps.csv", pumps);
  const auto r = run("design " + example("ex1-cylinder.toml") + " --catalogues " + q(cat) + " --out " +
                     q(out.path / "o"));
  CHECK(r.code == 1);
  CHECK_THAT(r.output,
             Catch::Matchers::Contains((cat / "pumps.csv").string() +
                                       ":2: volumetric_efficiency: 1.5: an efficiency must lie in (0, 1]"));
  CHECK_FALSE(fs::exists(out.path / "o"));
}

namespace {
/// Runs a shell command, returns its stdout and sets `code`.
std::string shell(const std::string& cmd, int& code) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int status = pclose(p);
  code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}
std::map<std::string, std::string> all_files(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[fs::relative(e.path(), dir).string()] = read(e.path());
  return m;
}
}  // namespace

TEST_CASE("dossier writes a PDF that qpdf and pdfinfo accept, PNG pages and SVG figures") {
  temp_dir out;
  const auto r = run("dossier " + example("hst-design2.toml") + " --out " + q(out.path));
  INFO(r.output);
  REQUIRE(r.code == 0);
  const auto dir = out.path / "hst-design2";
  int code = -1;
  shell("qpdf --check " + q(dir / "dossier.pdf"), code);
  CHECK(code == 0);
  const std::string info = shell("pdfinfo " + q(dir / "dossier.pdf"), code);
  REQUIRE(code == 0);
  std::size_t pngs = 0, svgs = 0;
  for (const auto& e : fs::directory_iterator(dir)) pngs += e.path().extension() == ".png";
  for (const auto& e : fs::directory_iterator(dir / "figures")) svgs += e.path().extension() == ".svg";
  CHECK_THAT(info, Catch::Matchers::Contains("Pages:           " + std::to_string(pngs)));
  CHECK_THAT(info, Catch::Matchers::Contains("Title:           Design dossier"));
  CHECK(pngs >= 10);
  // Losses vs flow, 3 transfer functions × (magnitude, phase), the root locus, 3 K_p charts, and
  // 5 scenarios × (3 states + the large-signal line pressures and swivel angle).
  CHECK(svgs == 1 + 6 + 1 + 3 + 5 * (3 + 2));
  // docs/dossier.md says so, and names every figure (issue 22: docs that cannot drift).
  const std::string doc = read(fs::path(HSTCAD_EXAMPLES) / ".." / "docs" / "dossier.md");
  CHECK_THAT(doc, Catch::Matchers::Contains(
                      fmt::format("`examples/hst-design2.toml` gives {} pages and {} SVGs", pngs, svgs)));
  for (const auto& e : fs::directory_iterator(dir / "figures")) {
    std::string name = e.path().stem().string();
    if (name.rfind("scenario-", 0) == 0) name = "scenario-<k>-" + name.substr(name.find('-', 9) + 1);
    if (name.rfind("bode-", 0) == 0) {
      const auto tf = name.substr(5, name.rfind('-') - 5);
      CHECK_THAT(doc, Catch::Matchers::Contains("`" + tf + "`"));
      name = "bode-<transfer function>" + name.substr(name.rfind('-'));
      if (name.ends_with("-phase")) name = "-phase";
    }
    INFO(e.path().filename());
    CHECK_THAT(doc, Catch::Matchers::Contains("`" + name + "`"));
  }
  // The verdict page follows the title page and names the design control current out of range.
  const std::string verdict = shell("pdftotext -f 2 -l 2 -layout " + q(dir / "dossier.pdf") + " -", code);
  CHECK_THAT(verdict, Catch::Matchers::Contains("Verdict"));
  CHECK_THAT(verdict, Catch::Matchers::Contains("The design does not pass"));
  CHECK_THAT(verdict, Catch::Matchers::Contains("U_m = 0.467 A, out of range"));
  CHECK_THAT(verdict, Catch::Matchers::Contains("Every run stays"));
  CHECK(verdict.find("⟦") == std::string::npos);  // every page reference resolved
  for (const char* f :
       {"results.json", "losses.csv", "transients.csv", "frequency_response.csv", "page-01.png"})
    CHECK(fs::exists(dir / f));
  // The key figures, as results.json has them, are in the PDF's text.
  const auto j = nlohmann::json::parse(read(dir / "results.json"));
  const std::string text = shell("pdftotext -layout " + q(dir / "dossier.pdf") + " -", code);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.5f bar", j["losses"]["pump_pressure_pa"].get<double>() / 1e5);
  CHECK_THAT(text, Catch::Matchers::Contains(buf));
  std::snprintf(buf, sizeof buf, "%.5f bar", j["losses"]["relief_setting_pa"].get<double>() / 1e5);
  CHECK_THAT(text, Catch::Matchers::Contains(buf));
  std::snprintf(buf, sizeof buf, "%.5g",
                j["dynamics"]["models"]["compensated"]["eigenvalues_re"][0].get<double>());
  CHECK_THAT(text, Catch::Matchers::Contains(buf));
  CHECK_THAT(text, Catch::Matchers::Contains("Poles and damping"));
  // The speed at full control current beside the design speed (dynamics.md §2.3).
  CHECK_THAT(text, Catch::Matchers::Contains("Speed at full control current"));
  for (const char* key : {"design_speed_rad_s", "uncompensated_rad_s", "compensated_rad_s"}) {
    std::snprintf(buf, sizeof buf, "%.5g rad/s", j["dynamics"]["reachable_speed"][key].get<double>());
    CHECK_THAT(text, Catch::Matchers::Contains(buf));
  }
}

// Its own case, so that the sanitizer stages can leave it to the Release stage with the other
// byte-equality tests: what it checks is determinism, and the dossier's code runs under them above.
TEST_CASE("a second dossier run gives the same bytes in every file") {
  temp_dir out;
  REQUIRE(run("dossier " + example("hst-design2.toml") + " --out " + q(out.path)).code == 0);
  const auto dir = out.path / "hst-design2";
  const auto first = all_files(dir);
  REQUIRE(run("dossier " + example("hst-design2.toml") + " --out " + q(out.path)).code == 0);
  CHECK(all_files(dir) == first);
}

TEST_CASE("a cylinder dossier has no dynamics pages and a failed run leaves the previous dossier whole") {
  temp_dir out;
  REQUIRE(run("dossier " + example("ex1-cylinder.toml") + " --out " + q(out.path)).code == 0);
  const auto dir = out.path / "ex1-cylinder";
  int code = -1;
  const std::string text = shell("pdftotext " + q(dir / "dossier.pdf") + " -", code);
  CHECK_THAT(text, !Catch::Matchers::Contains("Dynamic model"));
  CHECK_THAT(text, Catch::Matchers::Contains("96.8425"));  // pump pressure, bar
  CHECK_FALSE(fs::exists(dir / "transients.csv"));
  std::size_t pngs = 0, svgs = 0;
  for (const auto& e : fs::directory_iterator(dir)) pngs += e.path().extension() == ".png";
  for (const auto& e : fs::directory_iterator(dir / "figures")) svgs += e.path().extension() == ".svg";
  const std::string doc = read(fs::path(HSTCAD_EXAMPLES) / ".." / "docs" / "dossier.md");
  CHECK_THAT(doc, Catch::Matchers::Contains(fmt::format("`examples/ex1-cylinder.toml` {} pages and {} SVG{}",
                                                        pngs, svgs, svgs == 1 ? "" : "s")));
  const auto before = all_files(dir);
  // The same case name with a broken template: exit 1, nothing changed, no staging left behind.
  write(out.path / "bad.toml", "[page]\npapr = \"A4\"\n");
  const auto r = run("dossier " + example("ex1-cylinder.toml") + " --template " + q(out.path / "bad.toml") +
                     " --out " + q(out.path));
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("page.papr: unknown key; did you mean \"paper\"?"));
  CHECK(all_files(dir) == before);
  for (const auto& e : fs::directory_iterator(out.path))
    CHECK(e.path().filename().string().find("staging") == std::string::npos);
}

TEST_CASE("dossier goes on after a failing case and exits with its code") {
  temp_dir out;
  write(out.path / "broken.toml", "[case]\ncircuit = 3\n");
  const auto r = run("dossier " + q(out.path / "broken.toml") + " " + example("ex1-cylinder.toml") +
                     " --out " + q(out.path / "o") + " --png-dpi 40");
  CHECK(r.code == 1);
  CHECK(fs::exists(out.path / "o" / "ex1-cylinder" / "dossier.pdf"));
  CHECK_FALSE(fs::exists(out.path / "o" / "broken"));
}

TEST_CASE("a template naming a font fontconfig lacks is bad input and the next case still runs") {
  temp_dir out;
  write(out.path / "font.toml", "[fonts]\nfamily = \"No Such Font Family\"\n");
  const auto r =
      run("dossier " + example("ex1-cylinder.toml") + " " + example("hst-design1.toml") + " --template " +
          q(out.path / "font.toml") + " --out " + q(out.path / "o") + " --png-dpi 40");
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("fonts: font family \"No Such Font Family\""));
  CHECK_FALSE(fs::exists(out.path / "o" / "ex1-cylinder"));
  CHECK_FALSE(fs::exists(out.path / "o" / "hst-design1"));  // same template, same problem, reported twice
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') >= 2);
}

TEST_CASE("an impossible case date is refused") {
  temp_dir out;
  std::string text = read(example("ex1-cylinder.toml"));
  text.replace(text.find("2026-12-14"), 10, "2026-02-30");
  write(out.path / "d.toml", text);
  const auto r = run("design " + q(out.path / "d.toml") + " --out " + q(out.path));
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Catch::Matchers::Contains("case.date: \"2026-02-30\": expected an ISO date"));
}

TEST_CASE("a long catalogue family lists the chosen and the feasible candidates and counts the rest") {
  // 60 pipes more, each rated 1 bar (below EX1's 100 bar): 75 pipe candidates per role, of which
  // the 60 miss the pressure rule. The Alternatives list at most 40 of a family and count the rest.
  temp_dir t;
  const auto cat = t.path / "catalogues";
  fs::create_directories(cat);
  for (const auto& e : fs::directory_iterator(HSTCAD_CATALOGUES))
    fs::copy_file(e.path(), cat / e.path().filename());
  {
    std::ofstream pipes(cat / "pipes.csv", std::ios::app);
    for (int i = 0; i < 60; ++i) pipes << "WEAK-" << i << ",40,48.3,40.9,1,195.3,test row\n";
  }
  const auto r = run("dossier " + example("ex1-cylinder.toml") + " --catalogues " + q(cat) + " --out " +
                     q(t.path / "o") + " --png-dpi 30");
  INFO(r.output);
  REQUIRE(r.code == 0);
  std::string text = sh("pdftotext " + q(t.path / "o" / "ex1-cylinder" / "dossier.pdf") + " -").out;
  std::replace(text.begin(), text.end(), '\n', ' ');  // wrapped lines read as one
  CHECK_THAT(text, Catch::Matchers::Contains("of 75 candidates listed"));
  CHECK_THAT(text, Catch::Matchers::Contains("that miss a rule"));
  CHECK_THAT(text, !Catch::Matchers::Contains("WEAK-59"));
  // results.json keeps every candidate.
  const auto j = nlohmann::json::parse(read(t.path / "o" / "ex1-cylinder" / "results.json"));
  CHECK(j.dump().find("WEAK-59") != std::string::npos);
}

TEST_CASE("a duty cycle's dossier shows its sections, and its results.json closes each run's balance") {
  temp_dir t;
  const auto r = run("dossier " + example("winch-cycle.toml") + " --out " + q(t.path) + " --png-dpi 30");
  INFO(r.output);
  REQUIRE(r.code == 0);
  const auto dir = t.path / "winch-cycle";
  const std::string text = sh("pdftotext " + q(dir / "dossier.pdf") + " -").out;
  for (const char* v :
       {"Duty cycles", "Cycle “hoist, hold, lower, hold”: 10 points over 22 s, active load",
        "where the cycle's energy went", "energy balance residual", "given back to its shaft", "Prime mover",
        "torque against speed, with the duty cycles' paths", "The prime mover in each run"})
    CHECK_THAT(text, Contains(v));
  // results.json: both models' runs, each closing the balance that another tool sums from the file:
  // what the prime mover gave = the load's work + every loss + the stored change.
  const auto j = nlohmann::json::parse(read(dir / "results.json"));
  const auto& cycles = j["dynamics"]["cycles"];
  // three cycles (the current's, the speed's and the snag's) on two models
  REQUIRE(cycles.size() == 6);
  for (const auto& c : cycles) {
    REQUIRE(c["completed"] == true);
    const auto& E = c["energies_j"];
    double sum = 0;
    for (const char* k :
         {"load", "pump", "motor", "relief", "charge_circuit", "friction", "viscous", "stored_change"})
      sum += E[k].get<double>();
    CHECK(E["prime_mover"].get<double>() == Approx(sum).epsilon(1e-6));
    for (const char* k :
         {"pump", "motor", "relief", "charge_circuit", "friction", "viscous", "lines_estimate"})
      CHECK(E[k].get<double>() >= 0);
    // Lowering: the load drives the motor, and the pump gives power back to its shaft.
    if (c["name"] == "hoist into a snag") continue;
    CHECK(E["load_in"].get<double>() > 0);
    CHECK(E["regenerated"].get<double>() > 0);
  }
  // The diesel: the snag pulls it below its anti-stall speed on the uncompensated model only (the
  // compensated pump de-strokes with the pressure itself), and it never stalls.
  const auto& pm = j["dynamics"]["prime_mover"];
  CHECK(pm["kind"] == "diesel");
  REQUIRE(pm["runs"].size() == 4 + 6);
  for (const auto& run : pm["runs"]) {
    CHECK(run["stall_time_s"].is_null());
    CHECK(std::abs(run["energy_balance_residual"].get<double>()) < 1e-6);
    const bool snag = run["name"] == "hoist into a snag";
    CHECK((run["time_anti_stall_s"].get<double>() > 0) == (snag && run["model"] == "uncompensated"));
    CHECK(run["min_speed_rad_s"].get<double>() >
          pm["anti_stall_speed_rad_s"].get<double>() - pm["anti_stall_band_rad_s"].get<double>());
  }
  // The speed loop: both models tuned and stable, the PI removing the load step's droop.
  const auto& sc = j["dynamics"]["speed_control"];
  REQUIRE(sc["loops"].size() == 2);
  for (const auto& l : sc["loops"]) {
    CHECK(l["tuned"] == true);
    CHECK(l["stable"] == true);
    CHECK(l["phase_margin_deg"].get<double>() == Approx(60).epsilon(1e-4));
  }
  // The speed step is reached exactly. The load step of 20 % of M asks the winch for more than its
  // relief valves hold: the loop drives the current to U_max and the load still wins, so the loop's
  // error is the open loop's, with the current saturated.
  std::map<std::string, double> final_error, saturated;
  for (const auto& run : sc["runs"]) {
    REQUIRE(run["completed"] == true);
    const std::string key = run["model"].get<std::string>() + ": " + run["name"].get<std::string>();
    final_error[key] = run["final_speed_error_rad_s"].get<double>();
    saturated[key] = run["saturated_time_s"].get<double>();
  }
  for (const char* m : {"uncompensated", "compensated"}) {
    const std::string M(m);
    CHECK(std::abs(final_error[M + ": speed step, PI"]) < 1e-6);
    CHECK(final_error[M + ": load step, PI"] <= final_error[M + ": load step, open loop"] + 1e-9);
    if (std::abs(final_error[M + ": load step, PI"]) > 1e-6) CHECK(saturated[M + ": load step, PI"] > 0);
  }
}

// Its own case, so that the sanitizer stage can leave it to the Release stage as it leaves "another
// tool reads results.json, …": Python reading 28 MB of CSV, and the test parsing what it prints.
TEST_CASE(
    "another tool reads a duty cycle's results.json, cycles.csv, frequency_response.csv and "
    "prime_mover.csv") {
  temp_dir t;
  const auto r = run("simulate " + example("winch-cycle.toml") + " --out " + q(t.path));
  INFO(r.output);
  REQUIRE(r.code == 0);
  const auto dir = t.path / "winch-cycle";
  const auto parsed = read_as_another_tool(
      {dir / "results.json", dir / "cycles.csv", dir / "frequency_response.csv", dir / "prime_mover.csv"});
  INFO(parsed.err);
  REQUIRE(parsed.code == 0);
  // cycles.csv: 22 s at 1 ms on both models, from rest: t = 0 at zero speed and zero deviation.
  const auto files = other_tool_tables(parsed.out);
  const auto& rows = files.at((dir / "cycles.csv").string());
  REQUIRE(rows.size() == 4 * 22001 + 2 * 13001);
  const auto& engine_rows = files.at((dir / "prime_mover.csv").string());
  REQUIRE(engine_rows.size() == 4 * 3001 + 4 * 22001 + 2 * 13001);  // the four scenario runs, then the cycles
  CHECK(rows[0]["t_s"] == "0");
  CHECK(rows[0].number("speed_rad_s") == Approx(0).margin(1e-9));
  CHECK(rows[0].number("current_deviation_a") == 0);
  // Hoisting at 5 s (the design control current above the holding one): forwards; lowering at 16 s:
  // backwards.
  CHECK(rows[5000].number("speed_rad_s") > 0);
  CHECK(rows[16000].number("speed_rad_s") < 0);
  // The speed-commanded cycle (rows from 2 × 22001, uncompensated): its command in its column, and
  // the speed at the command while it hoists; the current cycle leaves the column empty.
  const auto hoist = rows[2 * 22001 + 5000];
  CHECK(hoist["cycle"] == "hoist, hold, lower, hold at a commanded speed");
  CHECK(hoist.number("speed_command_rad_s") == Approx(36));
  CHECK(hoist.number("speed_rad_s") == Approx(36).epsilon(1e-3));
  CHECK(rows[5000]["speed_command_rad_s"] == "");
}
