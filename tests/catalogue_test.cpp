// Tests of the catalogue loader: the bundled catalogues in SI, every validation rule with its
// file, line, column name, value and rule, and the CSV details (CRLF, BOM, quotes, UTF-8).
#include "catalogue/catalogue.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "support.hpp"
#include "units/display.hpp"

using namespace hstcad;
using namespace hstcad::catalogue;
using Catch::Matchers::Contains;

using hstcad::test::read_text;

namespace {

namespace fs = std::filesystem;

constexpr double pi = 3.14159265358979323846;

const std::string relief_header = "id,ng,max_pressure_bar,max_flow_l_min,source\n";
const std::string motor_header =
    "id,type,displacement_cm3_rev,max_speed_rpm,max_pressure_bar,inertia_kg_m2,mechanical_efficiency,"
    "volumetric_efficiency,source\n";
const std::string pump_header =
    "id,type,control,construction,displacement_cm3_rev,max_speed_rpm,max_pressure_bar,volumetric_efficiency,"
    "mechanical_efficiency,max_swivel_angle_deg,control_current_min_a,control_current_max_a,min_swivel_time_"
    "s,"
    "source\n";

/// Loads one family from text; throws what load_family throws.
library load(const std::string& family, const std::string& text, const std::string& path) {
  library lib;
  load_family(family, text, path, lib);
  return lib;
}

/// The problems load_family reports; fails the test if it reports none.
std::vector<problem> problems_of(const std::string& family, const std::string& text,
                                 const std::string& path) {
  try {
    load(family, text, path);
  } catch (const input_error& e) {
    return e.problems();
  }
  FAIL("load_family accepted the text");
  return {};
}

/// The single problem reported.
problem only_problem(const std::string& family, const std::string& text, const std::string& path) {
  const auto ps = problems_of(family, text, path);
  INFO(input_error(ps).what());
  REQUIRE(ps.size() == 1);
  return ps.front();
}

/// A fresh directory holding a copy of the bundled catalogues.
fs::path catalogue_copy(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hstcad-catalogue-test-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  for (const auto& f : family_names())
    fs::copy_file(fs::path(HSTCAD_CATALOGUES) / (f + ".csv"), d / (f + ".csv"));
  return d;
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

template <class Rows>
void check_ids_unique(const Rows& rows) {
  std::set<std::string> ids;
  for (const auto& r : rows) {
    INFO(r.id);
    CHECK(ids.insert(r.id).second);
    CHECK_FALSE(r.origin.source.empty());
    CHECK(r.origin.line >= 2);
  }
}

template <class Rows>
const auto& by_id(const Rows& rows, const std::string& id) {
  for (const auto& r : rows)
    if (r.id == id) return r;
  throw std::logic_error("no row " + id);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The bundled catalogues

TEST_CASE("the bundled catalogues load, each family with at least 12 rows of unique ids") {
  const library lib = load_library(HSTCAD_CATALOGUES);
  CHECK(lib.dir == HSTCAD_CATALOGUES);
  REQUIRE(lib.files.size() == family_names().size());
  for (std::size_t i = 0; i < lib.files.size(); ++i)
    CHECK(fs::path(lib.files[i]).filename().string() == family_names()[i] + ".csv");
  CHECK(lib.cylinders.size() >= 12);
  CHECK(lib.motors.size() >= 12);
  CHECK(lib.pumps.size() >= 12);
  CHECK(lib.directional_valves.size() >= 12);
  CHECK(lib.relief_valves.size() >= 12);
  CHECK(lib.filters.size() >= 12);
  CHECK(lib.pipes.size() >= 12);
  check_ids_unique(lib.cylinders);
  check_ids_unique(lib.motors);
  check_ids_unique(lib.pumps);
  check_ids_unique(lib.directional_valves);
  check_ids_unique(lib.relief_valves);
  check_ids_unique(lib.filters);
  check_ids_unique(lib.pipes);
}

TEST_CASE("the EX1 vane pump is converted to SI") {
  const library lib = load_library(HSTCAD_CATALOGUES);
  const catalogue::pump& p = by_id(lib.pumps, "PF-VN-63");
  CHECK(p.type == pump_type::vane);
  CHECK(p.control == pump_control::fixed);
  CHECK(p.construction == pump_construction::none);
  CHECK(p.D_p == Approx(63e-6 / (2 * pi)));  // 63 cm3/rev
  CHECK(p.D_p == Approx(1.0027e-5).epsilon(1e-4));
  CHECK(p.n_max == Approx(1800 * 2 * pi / 60));  // 1800 rpm
  CHECK(p.n_max == Approx(188.5).epsilon(1e-3));
  CHECK(p.p_max == Approx(175e5));  // 175 bar
  CHECK(p.eta_v == Approx(0.85));
  CHECK(p.eta_m == Approx(0.92));
  CHECK_FALSE(p.ctrl);
  CHECK(fs::path(p.origin.file).filename() == "pumps.csv");
  CHECK(read_text(p.origin.file).find("\nPF-VN-63,") != std::string::npos);
}

TEST_CASE("a variable pump carries its control data in SI") {
  const library lib = load_library(HSTCAD_CATALOGUES);
  const catalogue::pump& p = by_id(lib.pumps, "PV-AX-SW-10");
  CHECK(p.construction == pump_construction::swash_plate);
  REQUIRE(p.ctrl);
  CHECK(p.ctrl->phi_max == Approx(15 * pi / 180));
  CHECK(p.ctrl->I_0 == Approx(0.2));
  CHECK(p.ctrl->I_max == Approx(0.6));
  CHECK(p.ctrl->T_swivel == Approx(0.5));
}

TEST_CASE("the EX1 directional valve's cubic fit gives the printout's pressure drops in SI") {
  const library lib = load_library(HSTCAD_CATALOGUES);
  const directional_valve& v = by_id(lib.directional_valves, "DV-NG10-315");
  CHECK(v.ng == Approx(10));
  CHECK(v.p_max == Approx(315e5));
  CHECK(v.Q_max == Approx(120e-3 / 60));
  // c_k bar/(L/min)^k = c_k * 1e5 Pa / (1/60000 m3/s)^k.
  const double lpm = units::display::lpm.scale;
  CHECK(v.pa.c1 == Approx(0.01 * 1e5 / lpm));
  CHECK(v.pa.c2 == Approx(0.000819723043099 * 1e5 / (lpm * lpm)));
  CHECK(v.pa.c3 == Approx(0.0000001 * 1e5 / (lpm * lpm * lpm)));
  // Appendix E, EX1: P->A 5.76551 bar at 77.6475 L/min; B->T 2.12301 bar at 39.600225 L/min.
  CHECK(v.pa(77.6475 * lpm) == Approx(5.76551e5).epsilon(1e-5));
  CHECK(v.bt(39.600225 * lpm) == Approx(2.12301e5).epsilon(1e-5));
}

TEST_CASE("a pipe's wall thickness, a filter's loss coefficient and a cylinder's sizes are in SI") {
  const library lib = load_library(HSTCAD_CATALOGUES);
  const catalogue::pipe& p = by_id(lib.pipes, "SCH40-DN15");
  CHECK(p.OD == Approx(21.3e-3));
  CHECK(p.ID == Approx(15.8e-3));
  CHECK(p.t() == Approx(2.75e-3));
  CHECK(p.E == Approx(195.3e9));
  const catalogue::filter& f = by_id(lib.filters, "RF-20-10");
  CHECK(f.Q_max == Approx(20e-3 / 60));
  CHECK(f.filtration == Approx(10e-6));
  CHECK(f.K_f == Approx(2.7e6 * 1e5));  // bar/(m3/s)2 -> Pa*s2/m6
  const catalogue::cylinder& c = by_id(lib.cylinders, "CYL-AB-100-70");
  CHECK(c.D_p == Approx(0.1));
  CHECK(c.D_r == Approx(0.07));
  CHECK(c.stroke_max == Approx(1.275));
  CHECK(c.p_max == Approx(250e5));
}

// ---------------------------------------------------------------------------------------------
// Validation rules

TEST_CASE("an unknown column is named with the column probably meant") {
  const auto text = "id,ng,max_presure_bar,max_flow_l_min,source\nRV-1,6,630,60,test\n";
  const auto ps = problems_of("relief_valves", text, "rv.csv");
  INFO(input_error(ps).what());
  REQUIRE(ps.size() == 2);  // the unknown column, and the one it leaves missing
  CHECK(ps[0].where.file == "rv.csv");
  CHECK(ps[0].where.line == 1);
  CHECK(ps[0].field == "max_presure_bar");
  CHECK_THAT(ps[0].rule, Contains("unknown column"));
  CHECK_THAT(ps[0].rule, Contains("did you mean \"max_pressure_bar\""));
  CHECK(ps[1].field == "max_pressure_bar");
  CHECK_THAT(ps[1].rule, Contains("missing column"));
}

TEST_CASE("a missing column is named") {
  const auto p = only_problem("relief_valves",
                              "id,max_pressure_bar,max_flow_l_min,source\nRV-1,630,60,test\n", "rv.csv");
  CHECK(p.where.line == 1);
  CHECK(p.field == "ng");
  CHECK(p.rule == "missing column");
}

TEST_CASE("a column given twice is rejected") {
  const auto p = only_problem(
      "relief_valves", "id,ng,ng,max_pressure_bar,max_flow_l_min,source\nRV-1,6,6,630,60,t\n", "rv.csv");
  CHECK(p.field == "ng");
  CHECK_THAT(p.rule, Contains("twice"));
}

TEST_CASE("a cell that is not a number is named by line, column and value") {
  const auto p =
      only_problem("relief_valves", relief_header + "RV-1,6,630,60,a\nRV-2,6,630,sixty,b\n", "rv.csv");
  CHECK(p.where.file == "rv.csv");
  CHECK(p.where.line == 3);
  CHECK(p.field == "max_flow_l_min");
  CHECK(p.value == "sixty");
  CHECK_THAT(p.rule, Contains("not a number"));
  CHECK(p.message() == "rv.csv:3: max_flow_l_min: sixty: not a number");
}

TEST_CASE("a number with a unit in the cell is not a number") {
  const auto p = only_problem("relief_valves", relief_header + "RV-1,6,630,60 L/min,a\n", "rv.csv");
  CHECK(p.field == "max_flow_l_min");
  CHECK(p.value == "60 L/min");
}

TEST_CASE("an empty number cell is rejected") {
  const auto p = only_problem("relief_valves", relief_header + "RV-1,6,,60,a\n", "rv.csv");
  CHECK(p.field == "max_pressure_bar");
  CHECK(p.where.line == 2);
  CHECK_THAT(p.rule, Contains("number"));
}

TEST_CASE("an empty id or source is rejected") {
  const auto ps = problems_of("relief_valves", relief_header + ",6,630,60,a\nRV-2,6,630,60,\n", "rv.csv");
  INFO(input_error(ps).what());
  REQUIRE(ps.size() == 2);
  CHECK(ps[0].field == "id");
  CHECK(ps[0].where.line == 2);
  CHECK(ps[1].field == "source");
  CHECK(ps[1].where.line == 3);
  CHECK_THAT(ps[1].rule, Contains("empty"));
}

TEST_CASE("a size of zero or less is rejected") {
  const auto ps =
      problems_of("relief_valves", relief_header + "RV-1,0,630,60,a\nRV-2,6,630,-60,b\n", "rv.csv");
  INFO(input_error(ps).what());
  REQUIRE(ps.size() == 2);
  CHECK(ps[0].where.line == 2);
  CHECK(ps[0].field == "ng");
  CHECK(ps[0].value == "0");
  CHECK_THAT(ps[0].rule, Contains("greater than zero"));
  CHECK(ps[1].where.line == 3);
  CHECK(ps[1].field == "max_flow_l_min");
  CHECK(ps[1].value == "-60");
  CHECK_THAT(ps[1].rule, Contains("greater than zero"));
}

TEST_CASE("a duplicate id is reported at its second row") {
  const auto p = only_problem(
      "relief_valves", relief_header + "RV-1,6,630,60,a\nRV-2,6,315,80,b\nRV-1,10,630,120,c\n", "rv.csv");
  CHECK(p.where.line == 4);
  CHECK(p.field == "id");
  CHECK(p.value == "RV-1");
  CHECK_THAT(p.rule, Contains("duplicate"));
}

// check_table records an id only for rows without problems, so a later row with the same id
// is not reported until the first row is repaired.
TEST_CASE("a duplicate of an id whose first row has another problem is reported too") {
  const auto ps = problems_of("relief_valves", relief_header + "RV-1,6,630,0,a\nRV-1,6,630,60,b\n", "rv.csv");
  INFO(input_error(ps).what());
  REQUIRE(ps.size() == 2);
  CHECK(ps[1].where.line == 3);
  CHECK(ps[1].field == "id");
  CHECK_THAT(ps[1].rule, Contains("duplicate"));
}

TEST_CASE("an efficiency of 0 or above 1 is rejected and exactly 1 is accepted") {
  const auto row = [](const std::string& eta_m) {
    return "MG-1,gear,6.5,5000,250,0.00065," + eta_m + ",0.9,t\n";
  };
  SECTION("0") {
    const auto p = only_problem("motors", motor_header + row("0"), "m.csv");
    CHECK(p.where.line == 2);
    CHECK(p.field == "mechanical_efficiency");
    CHECK(p.value == "0");
    CHECK_THAT(p.rule, Contains("(0, 1]"));
  }
  SECTION("1.2") {
    const auto p = only_problem("motors", motor_header + row("1.2"), "m.csv");
    CHECK(p.field == "mechanical_efficiency");
    CHECK(p.value == "1.2");
    CHECK_THAT(p.rule, Contains("(0, 1]"));
  }
  SECTION("1.0") {
    const auto lib = load("motors", motor_header + row("1.0"), "m.csv");
    REQUIRE(lib.motors.size() == 1);
    CHECK(lib.motors[0].eta_m == 1.0);
  }
}

TEST_CASE("a variable pump without its control columns names each missing one") {
  const auto text = pump_header + "PV-1,axial_piston,variable,swash_plate,10,5000,350,0.93,0.92,,,,,t\n";
  const auto ps = problems_of("pumps", text, "p.csv");
  INFO(input_error(ps).what());
  REQUIRE(ps.size() == 4);
  const std::vector<std::string> cols = {"max_swivel_angle_deg", "control_current_min_a",
                                         "control_current_max_a", "min_swivel_time_s"};
  for (std::size_t i = 0; i < cols.size(); ++i) {
    CHECK(ps[i].where.line == 2);
    CHECK(ps[i].field == cols[i]);
    CHECK_THAT(ps[i].rule, Contains("variable pump"));
  }
}

TEST_CASE("a fixed pump with control data is rejected") {
  const auto text = pump_header + "PF-1,vane,fixed,none,63,1800,175,0.85,0.92,15,,,,t\n";
  const auto p = only_problem("pumps", text, "p.csv");
  CHECK(p.where.line == 2);
  CHECK(p.field == "max_swivel_angle_deg");
  CHECK(p.value == "15");
  CHECK_THAT(p.rule, Contains("fixed pump"));
}

TEST_CASE("a variable pump's current range must rise") {
  const auto text =
      pump_header + "PV-1,axial_piston,variable,swash_plate,10,5000,350,0.93,0.92,15,0.6,0.2,0.5,t\n";
  const auto p = only_problem("pumps", text, "p.csv");
  CHECK(p.field == "control_current_max_a");
  CHECK(p.value == "0.2");
}

TEST_CASE("an axial piston pump with construction none is rejected") {
  const auto text = pump_header + "PF-1,axial_piston,fixed,none,12,6000,400,0.95,0.95,,,,,t\n";
  const auto p = only_problem("pumps", text, "p.csv");
  CHECK(p.where.line == 2);
  CHECK(p.field == "construction");
  CHECK(p.value == "none");
  CHECK_THAT(p.rule, Contains("swash_plate"));
  CHECK_THAT(p.rule, Contains("bent_axis"));
}

TEST_CASE("a vane pump with a construction is rejected") {
  const auto text = pump_header + "PF-1,vane,fixed,bent_axis,63,1800,175,0.85,0.92,,,,,t\n";
  const auto p = only_problem("pumps", text, "p.csv");
  CHECK(p.field == "construction");
  CHECK(p.value == "bent_axis");
  CHECK_THAT(p.rule, Contains("none"));
}

TEST_CASE("a family with a header and no rows is rejected") {
  const auto p = only_problem("relief_valves", relief_header, "rv.csv");
  CHECK(p.where.file == "rv.csv");
  CHECK(p.where.line == 1);
  CHECK_THAT(p.rule, Contains("no rows"));
}

TEST_CASE("an empty catalogue file is rejected") {
  const auto p = only_problem("relief_valves", "\n\n", "rv.csv");
  CHECK(p.where.file == "rv.csv");
  CHECK_THAT(p.rule, Contains("empty"));
}

TEST_CASE("a row with too few cells gives both counts") {
  const auto p = only_problem("relief_valves", relief_header + "RV-1,6,630,60,a\nRV-2,6,630\n", "rv.csv");
  CHECK(p.where.line == 3);
  CHECK_THAT(p.rule, Contains("3 cells"));
  CHECK_THAT(p.rule, Contains("5"));
}

TEST_CASE("an unknown word in a kind column is named with the word probably meant") {
  const auto text = pump_header + "PF-1,vain,fixed,none,63,1800,175,0.85,0.92,,,,,t\n";
  const auto p = only_problem("pumps", text, "p.csv");
  CHECK(p.where.line == 2);
  CHECK(p.field == "type");
  CHECK(p.value == "vain");
  CHECK_THAT(p.rule, Contains("did you mean \"vane\""));
  CHECK_THAT(p.rule, Contains("\"radial_piston\""));
}

TEST_CASE("a cylinder whose rod is as thick as its piston is rejected") {
  const auto text =
      "id,type,piston_diameter_mm,rod_diameter_mm,max_stroke_mm,max_pressure_bar,source\n"
      "CYL-1,AB,40,40,155,250,t\n";
  const auto p = only_problem("cylinders", text, "c.csv");
  CHECK(p.where.line == 2);
  CHECK(p.field == "rod_diameter_mm");
  CHECK(p.value == "40");
}

TEST_CASE("a pipe whose inner diameter is not below its outer diameter is rejected") {
  const auto text =
      "id,dn_mm,outer_diameter_mm,inner_diameter_mm,max_pressure_bar,elastic_modulus_gpa,source\n"
      "P-1,15,21.3,21.3,309,195.3,t\n";
  const auto p = only_problem("pipes", text, "pp.csv");
  CHECK(p.field == "inner_diameter_mm");
  CHECK(p.value == "21.3");
}

TEST_CASE("every problem of a catalogue file is reported at once") {
  const auto text = relief_header +
                    "RV-1,6,630,60,a\n"
                    "RV-2,x,630,60,b\n"
                    "RV-3,6,-1,60,c\n"
                    "RV-1,10,630,120,d\n"
                    "RV-5,6\n"
                    "RV-6,6,630,0,\n";
  const auto ps = problems_of("relief_valves", text, "rv.csv");
  INFO(input_error(ps).what());
  REQUIRE(ps.size() == 6);
  const std::vector<int> lines = {3, 4, 5, 6, 7, 7};
  for (std::size_t i = 0; i < ps.size(); ++i) CHECK(ps[i].where.line == lines[i]);
}

// ---------------------------------------------------------------------------------------------
// CSV details

TEST_CASE("CRLF line endings are accepted") {
  const auto lib = load(
      "relief_valves",
      "id,ng,max_pressure_bar,max_flow_l_min,source\r\nRV-1,6,630,60,a\r\nRV-2,6,315,80,b\r\n", "rv.csv");
  REQUIRE(lib.relief_valves.size() == 2);
  CHECK(lib.relief_valves[1].origin.source == "b");
  CHECK(lib.relief_valves[1].origin.line == 3);
}

TEST_CASE("a bundled catalogue with CRLF line endings loads the same rows") {
  std::string lf = read_text(std::string(HSTCAD_CATALOGUES) + "/pumps.csv"), crlf;
  for (char c : lf) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  const auto a = load("pumps", lf, "pumps.csv");
  const auto b = load("pumps", crlf, "pumps.csv");
  REQUIRE(a.pumps.size() == b.pumps.size());
  CHECK(a.pumps.back().origin.source == b.pumps.back().origin.source);
}

TEST_CASE("a UTF-8 byte-order mark is accepted") {
  const auto lib = load("relief_valves", "\xEF\xBB\xBF" + relief_header + "RV-1,6,630,60,a\n", "rv.csv");
  REQUIRE(lib.relief_valves.size() == 1);
  CHECK(lib.relief_valves[0].id == "RV-1");
}

TEST_CASE("a quoted cell may hold commas and doubled quotes") {
  const auto lib =
      load("relief_valves", relief_header + "\"RV-1\",6,630,60,\"Appendix E, job EX1 (\"\"630 bar\"\")\"\n",
           "rv.csv");
  REQUIRE(lib.relief_valves.size() == 1);
  CHECK(lib.relief_valves[0].id == "RV-1");
  CHECK(lib.relief_valves[0].origin.source == "Appendix E, job EX1 (\"630 bar\")");
}

TEST_CASE("UTF-8 text in a cell is accepted") {
  const auto lib =
      load("relief_valves", relief_header + "RV-1,6,630,60,Δp ≈ 3 bar at 60 L/min (µm)\n", "rv.csv");
  REQUIRE(lib.relief_valves.size() == 1);
  CHECK(lib.relief_valves[0].origin.source == "Δp ≈ 3 bar at 60 L/min (µm)");
}

TEST_CASE("bytes that are not UTF-8 are rejected at their line") {
  const auto p = only_problem("relief_valves",
                              relief_header + "RV-1,6,630,60,a\nRV-2,6,315,80,Latin-1 \xB5m\n", "rv.csv");
  CHECK(p.where.file == "rv.csv");
  CHECK(p.where.line == 3);
  CHECK_THAT(p.rule, Contains("UTF-8"));
}

TEST_CASE("an unterminated quote is rejected at the line where it opens") {
  const auto p = only_problem(
      "relief_valves", relief_header + "RV-1,6,630,60,a\nRV-2,6,315,80,\"open\nRV-3,6,315,80,c\n", "rv.csv");
  CHECK(p.where.file == "rv.csv");
  CHECK(p.where.line == 3);
  CHECK_THAT(p.rule, Contains("unterminated"));
}

TEST_CASE("blank lines are skipped and later rows keep their own line numbers") {
  const auto lib =
      load("relief_valves", relief_header + "\nRV-1,6,630,60,a\n\n\nRV-2,6,315,80,b\n", "rv.csv");
  REQUIRE(lib.relief_valves.size() == 2);
  CHECK(lib.relief_valves[0].origin.line == 3);
  CHECK(lib.relief_valves[1].origin.line == 6);
}

TEST_CASE("a catalogue with NUL bytes is rejected") {
  const auto p =
      only_problem("relief_valves", relief_header + std::string("RV-1,6,630,60,a\0\n", 17), "rv.csv");
  CHECK(p.where.file == "rv.csv");
  CHECK_THAT(p.rule, Contains("NUL"));
}

// ---------------------------------------------------------------------------------------------
// Loading a directory

TEST_CASE("a catalogue directory missing one file names that file") {
  const auto dir = catalogue_copy("missing");
  fs::remove(dir / "filters.csv");
  try {
    load_library(dir.string());
    FAIL("load_library accepted a directory without filters.csv");
  } catch (const input_error& e) {
    REQUIRE(e.problems().size() == 1);
    CHECK(e.problems()[0].where.file == (dir / "filters.csv").string());
    CHECK_THAT(e.what(), Contains("filters.csv"));
  }
  fs::remove_all(dir);
}

TEST_CASE("a catalogue directory that does not exist is named") {
  const std::string dir = std::string(HSTCAD_TEST_DATA) + "/cat-no-such-directory";
  REQUIRE_THROWS_WITH(load_library(dir), Contains(dir) && Contains("does not exist"));
}

TEST_CASE("header problems in several catalogue files are all reported together") {
  const auto dir = catalogue_copy("headers");
  write_file(dir / "cylinders.csv",
             "id,typ,piston_diameter_mm,rod_diameter_mm,max_stroke_mm,max_pressure_bar,source\n"
             "CYL-1,AB,40,20,155,250,t\n");
  write_file(dir / "pipes.csv", "id\n");
  try {
    load_library(dir.string());
    FAIL("load_library accepted broken files");
  } catch (const input_error& e) {
    INFO(e.what());
    int in_cylinders = 0, in_pipes = 0;
    for (const auto& p : e.problems()) {
      in_cylinders += p.where.file == (dir / "cylinders.csv").string();
      in_pipes += p.where.file == (dir / "pipes.csv").string();
    }
    CHECK(in_cylinders == 2);  // "typ" unknown, "type" missing
    CHECK(in_pipes == 6);      // every column but id missing
    CHECK(e.problems().size() == 8);
  }
  fs::remove_all(dir);
}

// load_library shares one problem list between the files, and check_table stops before the
// rows when that list is not empty (catalogue.cpp: `if (!problems.empty()) return {};`), so
// after the first broken file the rows of every later file go unchecked.
TEST_CASE("a broken catalogue file does not stop the rows of later files from being checked") {
  const auto dir = catalogue_copy("several");
  write_file(dir / "relief_valves.csv", relief_header + "RV-1,6,630,sixty,a\n");
  auto motors = read_text((dir / "motors.csv").string());
  motors.replace(motors.find(",0.85,0.9,"), 10, ",1.2,0.9,");
  write_file(dir / "motors.csv", motors);
  std::vector<problem> ps;
  try {
    load_library(dir.string());
  } catch (const input_error& e) {
    ps = e.problems();
  }
  fs::remove_all(dir);
  INFO(input_error(ps).what());
  REQUIRE(ps.size() == 2);
  CHECK(ps[0].where.file == (dir / "motors.csv").string());
  CHECK(ps[0].where.line == 2);
  CHECK(ps[0].field == "mechanical_efficiency");
  CHECK(ps[1].where.file == (dir / "relief_valves.csv").string());
  CHECK(ps[1].field == "max_flow_l_min");
}
