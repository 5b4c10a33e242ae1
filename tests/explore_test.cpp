// hstcad explore: the [explore] table, the alternatives, an infeasible one's reason, the Pareto
// ranking on numbers worked out by hand, the CSV as another tool reads it, determinism across -j,
// and bad [explore] tables refused with their place.
#include "app/explore.hpp"

#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

#include "support.hpp"

using namespace hstcad;
using namespace hstcad::test;
using explore::better;

namespace {

const std::string table51 = example("table51-explore.toml");

std::string problems_of(const std::string& text) {
  try {
    parse_case(text, "x.toml");
  } catch (const input_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the table 5.1 exploration spans 3 motors x 2 drives x 3 pumps x 2 pressures = 36 alternatives") {
  const case_file c = read_case(table51);
  REQUIRE(c.explore.present);
  // By hand from the file: motor types radial_piston, axial_piston, gear; drives direct and N = 6;
  // pumps axial_piston/swash_plate, axial_piston/bent_axis, radial_piston; 120 and 240 bar.
  CHECK(c.explore.alternatives() == 36);
  const auto cases = explore::alternative_cases(c);
  REQUIRE(cases.size() == 36);
  // Enumeration order: motor types outermost, pressures innermost. a01 is design 1 of Table 5.1.
  const case_file& d1 = cases[0];
  CHECK(d1.rot->type == motor_type::radial_piston);
  CHECK(!d1.rot->red);
  CHECK(d1.pump.construction == pump_construction::swash_plate);
  CHECK(d1.p_s == Approx(120e5));
  // a22 = 1·12 + 1·6 + 1·2 + 1 + 1: axial piston, N = 6, bent axis, 240 bar, design 2.
  const case_file& d2 = cases[21];
  CHECK(d2.rot->type == motor_type::axial_piston);
  REQUIRE(d2.rot->red);
  CHECK(d2.rot->red->N == 6);
  CHECK(d2.rot->red->J_r1 == Approx(0.3));
  CHECK(d2.pump.construction == pump_construction::bent_axis);
  CHECK(d2.p_s == Approx(240e5));
  // The alternative's case names what it replaced, for its dossier's requirements page.
  bool found = false;
  for (const auto& g : d2.given)
    if (g.field == "case.system_pressure") found = g.written == "240 bar";
  CHECK(found);
}

TEST_CASE("an infeasible alternative keeps the rule and the closest catalogue entry") {
  const case_file c = read_case(table51);
  const auto cases = explore::alternative_cases(c);
  const auto lib = catalogue::load_library(HSTCAD_CATALOGUES);
  // a02: radial piston motor, direct, 240 bar. Every radial piston motor of motors.csv is rated
  // 160 bar; MR-151 to MR-629 fail that rule only (MR-108 is too small for 476 N·m at 240 bar,
  // MR-802 and larger are too slow for 210 rpm): the closest is the largest of them, MR-629.
  const auto a = explore::evaluate(cases[1], lib, 1, cases.size());
  CHECK(a.id == "a02");
  CHECK_FALSE(a.feasible);
  CHECK_THAT(a.reason, Catch::Contains("no radial piston motor in"));
  CHECK_THAT(a.reason, Catch::Contains("closest: MR-629"));
  CHECK_THAT(a.reason, Catch::Contains("pressure rating: 160 bar (needs >= 240 bar)"));
  // a05: a variable radial piston pump, of which pumps.csv has none.
  const auto b = explore::evaluate(cases[4], lib, 4, cases.size());
  CHECK_FALSE(b.feasible);
  CHECK_THAT(b.reason, Catch::Contains("no variable radial piston pump in"));
}

TEST_CASE("a cylinder case explores its pumps and pressures, ranked on shaft power and installed size") {
  const std::string text = read_text(example("ex1-cylinder.toml")) +
                           "\n[explore]\npump_types = [\"gear\", \"vane\"]\n"
                           "system_pressures = [\"100 bar\", \"160 bar\", \"250 bar\"]\n";
  const case_file c = parse_case(text, "cyl.toml");
  // 2 pump types x 3 pressures, the motor lists not allowed for a cylinder.
  CHECK(c.explore.alternatives() == 6);
  CHECK(explore::alternative_cases(c).size() == 6);
  CHECK_THAT(
      problems_of(text + "motor_types = [\"gear\"]\n"),
      Catch::Contains("explore.motor_types: an array: a cylinder case has no motor nor reductor to vary"));
}

TEST_CASE("dominance counts on a hand-made set of two criteria") {
  // Both smaller-is-better: A(1,4) B(2,2) C(3,3) D(4,1) E(4,4). C is dominated by B only; E by
  // A (equal in the second, better in the first), B, C and D. A, B and D form the front.
  const std::vector<std::vector<double>> v{{1, 4}, {2, 2}, {3, 3}, {4, 1}, {4, 4}};
  CHECK(explore::dominated_by(v, {better::smaller, better::smaller}) ==
        std::vector<std::size_t>{0, 0, 1, 0, 4});
  // The second criterion larger-is-better: A(1,4) dominates all the others; B(2,2) is dominated
  // by A; C(3,3) by A; D(4,1) by A, B, C and E (equal first, better second); E(4,4) by A only
  // (equal second, better first; B, C and D are worse in the second).
  CHECK(explore::dominated_by(v, {better::smaller, better::larger}) ==
        std::vector<std::size_t>{0, 1, 1, 4, 1});
  // Equal points do not dominate each other.
  CHECK(explore::dominated_by({{1, 1}, {1, 1}}, {better::smaller, better::smaller}) ==
        std::vector<std::size_t>{0, 0});
}

TEST_CASE(
    "the ranking orders by dominance, then the first criterion, then index, with infeasible ones last") {
  const auto k_power = explore::criterion_index("shaft_power");
  const auto k_zeta = explore::criterion_index("damping_uncompensated");
  const auto make = [&](std::size_t i, std::optional<double> P, std::optional<double> zeta,
                        bool feasible = true) {
    explore::alternative a;
    a.index = i;
    a.id = "a" + std::to_string(i + 1);
    a.feasible = feasible;
    a.values.assign(explore::explore_criteria().size(), std::nullopt);
    a.values[k_power] = P;
    a.values[k_zeta] = zeta;
    return a;
  };
  // Power smaller-is-better, ζ larger-is-better. a1 (10 kW, 0.5) a2 (12 kW, 0.7) a3 (11 kW, 0.4:
  // dominated by a1) a4 infeasible, a5 (10 kW, no ζ: the worst, so dominated by a1) a6 (12 kW, 0.7:
  // equal to a2, both on the front; a2 first by index).
  std::vector<explore::alternative> alts{make(0, 10e3, 0.5),          make(1, 12e3, 0.7),
                                         make(2, 11e3, 0.4),          make(3, 9e3, 0.9, false),
                                         make(4, 10e3, std::nullopt), make(5, 12e3, 0.7)};
  const auto order = explore::rank_alternatives(alts, {"shaft_power", "damping_uncompensated"});
  // Front a1 (10 kW), a2 and a6 (12 kW, by index); then a5 and a3, each dominated once, a5 first
  // by its power (10 < 11 kW); the infeasible a4 last.
  CHECK(order == std::vector<std::size_t>{0, 1, 5, 4, 2, 3});
  CHECK(alts[0].on_front());
  CHECK(alts[1].on_front());
  CHECK(alts[5].on_front());
  CHECK(*alts[2].dominated_by == 1);
  CHECK(*alts[4].dominated_by == 1);
  CHECK_FALSE(alts[3].dominated_by);
}

TEST_CASE("explore writes alternatives.csv that another tool reads, the same bytes with -j 1 and -j 2") {
  temp_dir t;
  const auto r1 = run("explore " + q(table51) + " --out " + q(t.path / "j1") + " -j 1");
  REQUIRE(r1.code == 0);
  const auto r2 = run("explore " + q(table51) + " --out " + q(t.path / "j2") + " -j 2 --png-dpi 30");
  REQUIRE(r2.code == 0);
  const auto r3 = run("explore " + q(table51) + " --out " + q(t.path / "j3") + " -j 1 --png-dpi 30");
  REQUIRE(r3.code == 0);
  const fs::path d1 = t.path / "j1" / "table51-explore-explore";
  for (const char* f : {"alternatives.csv", "explore.json", "dossier.pdf"}) {
    INFO(f);
    CHECK(read(d1 / f) == read(t.path / "j2" / "table51-explore-explore" / f));
  }
  // Every file of the two runs at the same resolution, byte for byte.
  for (const auto& e : fs::recursive_directory_iterator(t.path / "j2" / "table51-explore-explore")) {
    if (!e.is_regular_file()) continue;
    const auto rel = fs::relative(e.path(), t.path / "j2");
    INFO(rel.string());
    CHECK(read(e.path()) == read(t.path / "j3" / rel));
  }
  CHECK(fs::exists(d1 / "page-01.png"));

  const auto parsed = read_as_another_tool({d1 / "alternatives.csv"});
  INFO(parsed.err);
  REQUIRE(parsed.code == 0);
  const auto tables = other_tool_tables(parsed.out);
  const auto& rows = tables.begin()->second;
  REQUIRE(rows.size() == 36);
  int feasible = 0;
  for (const auto row : rows) {
    feasible += row["feasible"] == "1";
    if (row["feasible"] == "0") CHECK(row["reason"].rfind("no ", 0) == 0);
  }
  // The two thesis designs are among the feasible ones, with their catalogue ids.
  for (const auto row : rows) {
    if (row["alternative"] == "a22") {
      CHECK(row["feasible"] == "1");
      CHECK(row["motor_id"] == "MA-22.7");
      CHECK(row["reductor_ratio"] == "6");
      CHECK(row.number("system_pressure_pa") == Approx(240e5));
      // Table 5.1's design 2, by hand: the 28.1 cm3/rev pump (D_p >= 1.1·Q/n = 23.6 cm3/rev) and
      // the 22.7 cm3/rev motor, in m3/rad, and the installed displacement D_p + D_m.
      const double per_rad = 1e-6 / (2 * 3.141592653589793);
      const auto si = [&](const char* column) { return row.number(column); };
      CHECK(row["pump_id"] == "PV-AX-BA-28.1");
      CHECK(si("pump_displacement_m3_per_rad") == Approx(28.1 * per_rad).epsilon(1e-12));
      CHECK(si("motor_displacement_m3_per_rad") == Approx(22.7 * per_rad).epsilon(1e-12));
      CHECK(si("installed_displacement_m3_per_rad") == Approx((28.1 + 22.7) * per_rad).epsilon(1e-12));
    }
    if (row["alternative"] == "a01") {
      CHECK(row["feasible"] == "1");
      CHECK(row["motor_type"] == "radial_piston");
      CHECK(row["drive"] == "direct");
    }
  }
  CHECK(feasible > 2);
  // Feasible rows first, ranked 1, 2, …
  CHECK(rows[0]["rank"] == "1");
  CHECK(rows[0]["on_front"] == "1");
}

TEST_CASE("explore --dossiers 1 writes the top alternative's dossier into its folder") {
  temp_dir t;
  const auto r = run("explore " + q(table51) + " --out " + q(t.path) + " -j 2 --dossiers 1 --png-dpi 30");
  REQUIRE(r.code == 0);
  const fs::path dir = t.path / "table51-explore-explore";
  std::string first;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory() && e.path().filename() != "figures") first = e.path().filename().string();
  REQUIRE(!first.empty());
  CHECK(fs::exists(dir / first / "dossier.pdf"));
  CHECK(fs::exists(dir / first / "results.json"));
  CHECK(fs::exists(dir / first / "figures"));

  // The large-signal criteria of that alternative, worked out again from its dossier's
  // results.json: the worst speed overshoot of the settled current steps (Δm = 0) and the largest
  // relief energy of the current steps, per model.
  const auto parsed = read_as_another_tool({dir / "alternatives.csv"});
  REQUIRE(parsed.code == 0);
  const auto tables = other_tool_tables(parsed.out);
  const auto& rows = tables.begin()->second;
  csv_table::row row;
  for (const auto x : rows)
    if (x["alternative"] == first) row = x;
  REQUIRE(row.valid());
  const auto results = nlohmann::json::parse(read(dir / first / "results.json"));
  int steps = 0;
  for (const char* model : {"uncompensated", "compensated"}) {
    INFO(model);
    std::optional<double> overshoot, energy;
    for (const auto& run : results["dynamics"]["large_signal"]["runs"]) {
      if (run["model"] != model || run["step_torque_n_m"].get<double>() != 0 ||
          run["step_current_a"].get<double>() == 0 || !run["completed"].get<bool>())
        continue;
      ++steps;
      energy = std::max(energy.value_or(0.0), run["relief_energy_j"].get<double>());
      const auto& speed = run["metrics"]["speed"];
      if (speed["settled"].get<bool>() && speed["overshoot_pct"].is_number())
        overshoot = std::max(overshoot.value_or(0.0), speed["overshoot_pct"].get<double>());
    }
    const auto cell = [&](const std::string& column) -> std::optional<double> {
      const std::string v = row.text(column);
      if (v.empty()) return std::nullopt;
      return std::stod(v);
    };
    const auto e = cell(std::string("ls_relief_energy_") + model + "_j");
    const auto o = cell(std::string("ls_worst_overshoot_") + model + "_pct");
    REQUIRE(energy.has_value());
    REQUIRE(e.has_value());
    CHECK(*e == Approx(*energy).epsilon(1e-12));
    REQUIRE(o.has_value() == overshoot.has_value());
    if (o) CHECK(*o == Approx(*overshoot).epsilon(1e-12));
  }
  CHECK(steps >= 4);  // the default scenarios' current steps on both models

  // The alternative is a case file of its own (issue 22, item 8): beside its dossier, and `hstcad
  // dossier` of that file gives the same files, byte for byte.
  const std::string name = "table51-explore-" + first;
  const fs::path own = dir / first / (name + ".toml");
  REQUIRE(fs::exists(own));
  // Run from its folder, as its first lines say: results.json records the case's path as given.
  const auto again = sh("cd " + q(dir / first) + " && " + std::string(HSTCAD_BINARY) + " dossier " +
                        q(name + ".toml") + " --out " + q(t.path / "again") + " --png-dpi 30");
  INFO(again.output);
  REQUIRE(again.code == 0);
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(t.path / "again" / name)) {
    if (!e.is_regular_file()) continue;
    ++files;
    const auto rel = fs::relative(e.path(), t.path / "again" / name);
    INFO(rel);
    REQUIRE(fs::exists(dir / first / rel));
    CHECK(read(e.path()) == read(dir / first / rel));
  }
  CHECK(files > 10);
  // It has no [explore], its title names the alternative, and its dossier shows it as read.
  const std::string text = read(own);
  CHECK(text.find("[explore]") == std::string::npos);
  const auto j = nlohmann::json::parse(read(dir / first / "results.json"));
  CHECK_THAT(j["case"]["title"].get<std::string>(), Catch::Contains("alternative " + first));
  const auto pdf = sh("pdftotext " + q(dir / first / "dossier.pdf") + " -");
  REQUIRE(pdf.code == 0);
  CHECK_THAT(pdf.out, Catch::Contains("The case file " + name + ".toml as read"));
  CHECK_THAT(pdf.out, Catch::Contains("Alternative " + first + " of the exploration table51-explore.toml"));
}

TEST_CASE("an exploration without the large-signal model leaves its criteria empty and its table out") {
  temp_dir t;
  const fs::path c = t.path / "nols.toml";
  write(c, read(table51) + "\n[dynamics.large_signal]\nenabled = false\n");
  const auto r = run("explore " + q(c) + " --out " + q(t.path) + " -j 2 --png-dpi 30");
  INFO(r.output);
  REQUIRE(r.code == 0);
  const fs::path dir = t.path / "nols-explore";
  const auto parsed = read_as_another_tool({dir / "alternatives.csv"});
  REQUIRE(parsed.code == 0);
  const auto tables = other_tool_tables(parsed.out);
  int feasible = 0;
  for (const auto row : tables.begin()->second) {
    if (row["feasible"] != "1") continue;
    ++feasible;
    CHECK(row["worst_overshoot_uncompensated_pct"] != "");  // the linear criteria are there
    for (const char* col : {"ls_worst_overshoot_uncompensated_pct", "ls_worst_overshoot_compensated_pct",
                            "ls_relief_energy_uncompensated_j", "ls_relief_energy_compensated_j"})
      CHECK(row[col] == "");
  }
  CHECK(feasible > 2);
  const auto text = sh("pdftotext " + q(dir / "dossier.pdf") + " -").output;
  CHECK_THAT(text, Catch::Matchers::Contains("Dynamic criteria (linear models)"));
  CHECK_THAT(text, !Catch::Matchers::Contains("Dynamic criteria (large-signal model)"));
}

TEST_CASE("a bad [explore] table is refused with file, line, field, value and rule") {
  const std::string base = read_text(table51);
  SECTION("a pressure outside the case's range") {
    const std::string text = edit(base, "system_pressures = [\"120 bar\", \"240 bar\"]",
                                  "system_pressures = [\"120 bar\", \"2400 bar\"]");
    const std::string m = problems_of(text);
    CHECK_THAT(m, Catch::Contains(fmt::format("x.toml:{}:", line_of(text, "system_pressures ="))));
    CHECK_THAT(m, Catch::Contains("explore.system_pressures: \"2400 bar\": must lie in [1 bar, 1000 bar]"));
  }
  SECTION("an unknown motor type, with the closest word") {
    const std::string text = edit(base, "\"axial_piston\", \"gear\"]", "\"axial_pistn\", \"gear\"]");
    const std::string m = problems_of(text);
    CHECK_THAT(m, Catch::Contains(fmt::format("x.toml:{}:", line_of(text, "motor_types ="))));
    CHECK_THAT(m, Catch::Contains("explore.motor_types: \"axial_pistn\": unknown word"));
    CHECK_THAT(m, Catch::Contains("did you mean \"axial_piston\""));
  }
  SECTION("direct_drive = false without a reductor leaves no drive (it explored the direct drive)") {
    const std::string text = read_text(example("hst-design1.toml")) +
                             "\n[explore]\ndirect_drive = false\nsystem_pressures = [\"120 bar\"]\n";
    const std::string m = problems_of(text);
    CHECK_THAT(m, Catch::Contains(fmt::format("x.toml:{}:", line_of(text, "direct_drive = false"))));
    CHECK_THAT(m, Catch::Contains("explore.direct_drive: false: leaves no drive to explore"));
  }
  SECTION("an unknown criterion") {
    const std::string text = edit(base, "direct_drive = true", "direct_drive = true\ncriteria = [\"cost\"]");
    CHECK_THAT(problems_of(text), Catch::Contains("explore.criteria: \"cost\": unknown word"));
  }
  SECTION("a reductor without its data") {
    const std::string text = edit(base, "dry_friction = \"0.5 N*m\"            # M_fr", "");
    const std::string m = problems_of(text);
    CHECK_THAT(m, Catch::Contains(fmt::format("x.toml:{}:", line_of(text, "[[explore.reductor]]"))));
    CHECK_THAT(m, Catch::Contains("explore.reductor[0].dry_friction"));
  }
  SECTION("more combinations than the limit, before any is designed") {
    // 3 motors x 2 drives x 3 pumps x 1000 pressures = 18 000 > 10 000.
    std::string list;
    for (int i = 1; i <= 1000; ++i) list += (i > 1 ? ", " : "") + fmt::format("\"{} bar\"", i);
    const std::string text =
        edit(base, "system_pressures = [\"120 bar\", \"240 bar\"]", "system_pressures = [" + list + "]");
    const std::string m = problems_of(text);
    CHECK_THAT(m, Catch::Contains(fmt::format("x.toml:{}:", line_of(text, "\n[explore]\n") + 1)));
    CHECK_THAT(m,
               Catch::Contains("explore: 18000 alternatives: an exploration has at most 10000 alternatives"));
  }
  SECTION("an axial piston pump type where neither the case nor [explore] names a construction") {
    std::string text = edit(base, "pump_constructions = [\"swash_plate\", \"bent_axis\"]\n", "");
    text = edit(text, "construction = \"swash_plate\"\n", "");
    text = edit(text, "type = \"axial_piston\"\ncontrol", "type = \"gear\"\ncontrol");
    text = edit(text, "control = \"variable\"", "control = \"fixed\"");
    const std::string m = problems_of(text);
    CHECK_THAT(m, Catch::Contains(
                      "explore.pump_types: \"axial_piston\": an axial piston pump needs a construction"));
  }
  SECTION("a case without [explore] is refused by the command") {
    temp_dir t;
    const auto r = run("explore " + q(example("hst-design1.toml")) + " --out " + q(t.path));
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("the case has no [explore] table"));
    CHECK(fs::is_empty(t.path));
  }
}
