// Tests of the case-file reader: the bundled examples in SI, and every kind of bad input,
// each reported with file, line, column, field, value and the rule broken.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "casefile/case_file.hpp"
#include "support.hpp"

using namespace hstcad;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

using hstcad::test::edit;
using hstcad::test::line_of;
using hstcad::test::read_text;

namespace {

namespace fs = std::filesystem;

constexpr double pi = 3.14159265358979323846;

std::string example_path(const std::string& name) {
  return std::string(HSTCAD_EXAMPLES) + "/" + name;
}
std::string example(const std::string& name) {
  return read_text(example_path(name));
}
std::string ex1() {
  return example("ex1-cylinder.toml");
}
std::string hst2() {
  return example("hst-design2.toml");
}

/// 1-based column where `needle` (which occurs once) starts in `text`.
int column_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  if (at == std::string::npos) throw std::logic_error("test setup: \"" + needle + "\" not found");
  const auto nl = text.rfind('\n', at);
  return static_cast<int>(nl == std::string::npos ? at + 1 : at - nl);
}

const std::string case_path = "cases/job.toml";

/// The problems parse_case reports for `text`; fails the test if it reports none.
std::vector<problem> problems_of(const std::string& text) {
  try {
    parse_case(text, case_path);
  } catch (const input_error& e) {
    return e.problems();
  }
  FAIL("parse_case accepted the text");
  return {};
}

/// The single problem reported for `text`.
problem only_problem(const std::string& text) {
  const auto ps = problems_of(text);
  INFO(input_error(ps).what());
  REQUIRE(ps.size() == 1);
  return ps.front();
}

/// The problem about `field`; fails if there is none.
problem problem_for(const std::vector<problem>& ps, const std::string& field) {
  for (const auto& p : ps)
    if (p.field == field) return p;
  INFO(input_error(ps).what());
  FAIL("no problem reported for " + field);
  return {};
}

/// A fresh, empty directory for files a test writes.
fs::path scratch_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hstcad-casefile-test-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The examples

TEST_CASE("all three bundled examples read without problems") {
  for (const char* name : {"ex1-cylinder.toml", "hst-design1.toml", "hst-design2.toml"}) {
    INFO(name);
    case_file c;
    REQUIRE_NOTHROW(c = read_case(example_path(name)));
    CHECK(c.name == fs::path(name).stem().string());
    CHECK(c.path == example_path(name));
    CHECK(c.text == example(name));
  }
}

TEST_CASE("the cylinder example converts every value to SI") {
  const case_file c = read_case(example_path("ex1-cylinder.toml"));
  CHECK(c.title == "Translational load drive, job EX1 (thesis §5.1)");
  CHECK(c.job == "EX1");
  CHECK(c.circuit == circuit_kind::open);
  CHECK(c.actuator == actuator_kind::cylinder);
  CHECK(c.p_s == Approx(100 * 1e5));  // 100 bar

  REQUIRE(c.cyl);
  CHECK_FALSE(c.rot);
  CHECK(c.cyl->type == cylinder_type::ab);
  CHECK(c.cyl->F == Approx(60000));
  CHECK(c.cyl->friction_factor == Approx(1.15));
  CHECK(c.cyl->F * c.cyl->friction_factor == Approx(69000));  // §5.1: the design force
  CHECK(c.cyl->v == Approx(0.15));
  CHECK(c.cyl->stroke == Approx(1.2));  // 1200 mm

  CHECK(c.pump.type == pump_type::vane);
  CHECK(c.pump.control == pump_control::fixed);
  CHECK(c.pump.construction == pump_construction::none);
  CHECK(c.pump.n == Approx(1450 * 2 * pi / 60));  // 1450 rpm
  CHECK(c.pump.n == Approx(151.8436).epsilon(1e-6));

  CHECK(c.oil.nu == Approx(4.0e-5));
  CHECK(c.oil.rho == Approx(858.2));
  REQUIRE(c.sweep);
  CHECK(c.sweep->from == Approx(20e-6));  // 20 cSt
  CHECK(c.sweep->to == Approx(100e-6));
  CHECK(c.sweep->n == 9);

  CHECK(c.h_tank == Approx(2.0));
  struct expected_line {
    line_id id;
    double L;
    int n_T, n_L;
  };
  for (const auto& e :
       {expected_line{line_id::suction, 4.8, 0, 2}, expected_line{line_id::delivery, 5.4, 1, 2},
        expected_line{line_id::line_a, 8.1, 0, 3}, expected_line{line_id::line_b, 12.5, 0, 3},
        expected_line{line_id::ret, 9.7, 1, 4}}) {
    INFO(to_string(e.id));
    const auto& l = c.lines[static_cast<int>(e.id)];
    CHECK(l.present);
    CHECK(l.L == Approx(e.L));
    CHECK(l.n_T == e.n_T);
    CHECK(l.n_L == e.n_L);
  }
  // No [rules]: the thesis's constants.
  CHECK(c.rules.v_suction_max == Approx(1.5));
  CHECK(c.rules.v_delivery_max == Approx(4.5));
}

TEST_CASE("every value read is kept as written with its SI value, in file order") {
  const case_file c = parse_case(ex1(), "ex1-cylinder.toml");
  const given_value* force = nullptr;
  const given_value* pressure = nullptr;
  std::size_t i_force = 0, i_pressure = 0;
  for (std::size_t i = 0; i < c.given.size(); ++i) {
    if (c.given[i].field == "load.force") force = &c.given[i], i_force = i;
    if (c.given[i].field == "case.system_pressure") pressure = &c.given[i], i_pressure = i;
  }
  REQUIRE(force);
  REQUIRE(pressure);
  CHECK(force->written == "60000 N");
  CHECK(force->si == Approx(60000));
  CHECK(force->si_unit == "N");
  CHECK(pressure->written == "100 bar");
  CHECK(pressure->si == Approx(1e7));
  CHECK(pressure->si_unit == "Pa");
  CHECK(i_pressure < i_force);
}

TEST_CASE("the reductor example reads a motor load, a reductor and a closed circuit") {
  const case_file c = read_case(example_path("hst-design2.toml"));
  CHECK(c.circuit == circuit_kind::closed);
  CHECK(c.actuator == actuator_kind::motor);
  CHECK(c.p_s == Approx(240e5));
  REQUIRE(c.rot);
  CHECK_FALSE(c.cyl);
  CHECK(c.rot->type == motor_type::axial_piston);
  CHECK(c.rot->M_l == Approx(36));
  CHECK(c.rot->Omega_l == Approx(210 * 2 * pi / 60));  // 21.99 rad/s
  CHECK(c.rot->J_l == Approx(7.9));
  CHECK(c.rot->B_l == Approx(20));
  CHECK(c.rot->M_fl == Approx(0).margin(1e-12));
  REQUIRE(c.rot->red);
  CHECK(c.rot->red->N == Approx(6));
  CHECK(c.rot->red->J_r1 == Approx(0.3));
  CHECK(c.rot->red->J_r2 == Approx(0.1));
  CHECK(c.rot->red->B_r == Approx(0.01));
  CHECK(c.rot->red->M_fr == Approx(0.5));
  CHECK(c.pump.type == pump_type::axial_piston);
  CHECK(c.pump.control == pump_control::variable);
  CHECK(c.pump.construction == pump_construction::bent_axis);
  CHECK(c.oil.nu == Approx(40e-6));  // 40 cSt
  CHECK_FALSE(c.sweep);
  CHECK(c.h_tank == Approx(0.5));
  // A closed circuit has no directional valve, so no lines A and B (Fig. 3.2).
  CHECK(c.lines[static_cast<int>(line_id::suction)].present);
  CHECK(c.lines[static_cast<int>(line_id::delivery)].L == Approx(2.5));
  CHECK_FALSE(c.lines[static_cast<int>(line_id::line_a)].present);
  CHECK_FALSE(c.lines[static_cast<int>(line_id::line_b)].present);
  CHECK(c.lines[static_cast<int>(line_id::ret)].present);
}

TEST_CASE("the straight-drive example has no reductor") {
  const case_file c = read_case(example_path("hst-design1.toml"));
  REQUIRE(c.rot);
  CHECK_FALSE(c.rot->red);
  CHECK(c.rot->type == motor_type::radial_piston);
  CHECK(c.pump.construction == pump_construction::swash_plate);
  CHECK(c.p_s == Approx(120e5));
}

TEST_CASE("a [rules] table overrides a design constant") {
  const auto c = parse_case(
      ex1() + "\n[rules]\nsuction_velocity_max = \"1.2 m/s\"\nt_joint_coefficient = 0.2\n", case_path);
  CHECK(c.rules.v_suction_max == Approx(1.2));
  CHECK(c.rules.K_T == Approx(0.2));
  CHECK(c.rules.v_delivery_max == Approx(4.5));
}

// ---------------------------------------------------------------------------------------------
// Quantities

TEST_CASE("a bare number where a pressure is needed names the field and the accepted units") {
  const auto text = edit(ex1(), "system_pressure = \"100 bar\"", "system_pressure = 100");
  const auto p = only_problem(text);
  CHECK(p.where.file == case_path);
  CHECK(p.where.line == line_of(text, "system_pressure = 100"));
  CHECK(p.where.column == column_of(text, "100   #"));
  CHECK(p.field == "case.system_pressure");
  CHECK(p.value == "100");
  CHECK_THAT(p.rule, Contains("bare number"));
  CHECK_THAT(p.rule, Contains("pressure"));
  CHECK_THAT(p.rule, Contains("bar"));
  CHECK_THAT(p.message(), StartsWith(case_path + ":" + std::to_string(p.where.line) + ":" +
                                     std::to_string(p.where.column) + ": case.system_pressure: 100: "));
}

TEST_CASE("a unit of the wrong dimension names both dimensions") {
  const auto text = edit(ex1(), "velocity = \"0.15 m/s\"", "velocity = \"0.15 N\"");
  const auto p = only_problem(text);
  CHECK(p.field == "load.velocity");
  CHECK(p.value == "\"0.15 N\"");
  CHECK(p.where.line == line_of(text, "\"0.15 N\""));
  CHECK(p.where.column == column_of(text, "\"0.15 N\""));
  CHECK_THAT(p.rule, Contains("force"));
  CHECK_THAT(p.rule, Contains("velocity"));
  CHECK_THAT(p.rule, Contains("m/s"));
}

TEST_CASE("an unknown unit is named with the unit probably meant") {
  const auto text = edit(ex1(), "\"100 bar\"", "\"100 barr\"");
  const auto p = only_problem(text);
  CHECK(p.field == "case.system_pressure");
  CHECK(p.value == "\"100 barr\"");
  CHECK_THAT(p.rule, Contains("unknown unit \"barr\""));
  CHECK_THAT(p.rule, Contains("did you mean \"bar\""));
}

TEST_CASE("a quantity that is not a finite number is rejected") {
  for (const std::string bad : {"nan bar", "inf bar"}) {
    INFO(bad);
    const auto p = only_problem(edit(ex1(), "\"100 bar\"", "\"" + bad + "\""));
    CHECK(p.field == "case.system_pressure");
    CHECK(p.value == "\"" + bad + "\"");
    CHECK_THAT(p.rule, Contains("finite"));
  }
}

TEST_CASE("a negative pipe length is outside the allowed range") {
  const auto text = edit(ex1(), "length = \"4.8 m\"", "length = \"-4.8 m\"");
  const auto p = only_problem(text);
  CHECK(p.field == "layout.suction.length");
  CHECK(p.value == "\"-4.8 m\"");
  CHECK(p.where.line == line_of(text, "\"-4.8 m\""));
  CHECK(p.where.column == column_of(text, "\"-4.8 m\""));
  CHECK_THAT(p.rule, Contains("(0 m, 1000 m]"));
}

TEST_CASE("a zero velocity is rejected because a velocity must be greater than zero") {
  const auto p = only_problem(edit(ex1(), "\"0.15 m/s\"", "\"0 m/s\""));
  CHECK(p.field == "load.velocity");
  CHECK(p.value == "\"0 m/s\"");
  CHECK_THAT(p.rule, Contains("(0 m/s, 10 m/s]"));
}

TEST_CASE("a 10 km pipe is longer than any line hstcad designs") {
  const auto p = only_problem(edit(ex1(), "\"9.7 m\"", "\"10 km\""));
  CHECK(p.field == "layout.return.length");
  CHECK(p.value == "\"10 km\"");
  CHECK_THAT(p.rule, Contains("1000 m"));
}

TEST_CASE("a pump speed of a million rpm is out of range, with the bound in rpm") {
  const auto p = only_problem(edit(ex1(), "\"1450 rpm\"", "\"1e6 rpm\""));
  CHECK(p.field == "pump.speed");
  CHECK(p.value == "\"1e6 rpm\"");
  CHECK_THAT(p.rule, Contains("20000 rpm"));
}

TEST_CASE("a viscosity of 1e5 cSt is out of range, with the bounds in cSt") {
  const auto p = only_problem(edit(ex1(), "\"4.0e-5 m2/s\"", "\"1e5 cSt\""));
  CHECK(p.field == "oil.viscosity");
  CHECK(p.value == "\"1e5 cSt\"");
  CHECK_THAT(p.rule, Contains("[1 cSt, 10000 cSt]"));
}

TEST_CASE("a friction factor below 1 would reduce the load and is rejected") {
  const auto text = edit(ex1(), "friction_factor = 1.15", "friction_factor = 0.5");
  const auto p = only_problem(text);
  CHECK(p.field == "load.friction_factor");
  CHECK(p.value == "0.5");
  CHECK(p.where.line == line_of(text, "friction_factor = 0.5"));
  CHECK(p.where.column == column_of(text, "0.5 "));
  CHECK_THAT(p.rule, Contains("[1, 3]"));
}

// ---------------------------------------------------------------------------------------------
// Keys and tables

TEST_CASE("a misspelt key is reported where it stands with the key probably meant") {
  const auto text = edit(ex1(), "velocity = \"0.15 m/s\"", "velocty = \"0.15 m/s\"");
  const auto ps = problems_of(text);
  REQUIRE(ps.size() == 2);  // the unknown key, and the velocity it leaves missing
  const auto unknown = problem_for(ps, "load.velocty");
  CHECK(unknown.where.line == line_of(text, "velocty"));
  CHECK(unknown.where.column == 1);
  CHECK_THAT(unknown.rule, Contains("unknown key"));
  CHECK_THAT(unknown.rule, Contains("did you mean \"velocity\""));
  const auto missing = problem_for(ps, "load.velocity");
  CHECK_THAT(missing.rule, Contains("missing"));
}

TEST_CASE("a misspelt table is reported with the table probably meant") {
  const auto text = edit(ex1(), "[pump]", "[pmup]");
  const auto ps = problems_of(text);
  REQUIRE(ps.size() == 2);
  const auto unknown = problem_for(ps, "pmup");
  CHECK(unknown.where.line == line_of(text, "[pmup]"));
  CHECK_THAT(unknown.rule, Contains("did you mean \"pump\""));
  CHECK_THAT(problem_for(ps, "pump").rule, Contains("missing"));
}

TEST_CASE("an unknown table with no close match lists the known ones") {
  const auto text = ex1() + "\n[notes]\ntext = \"x\"\n";
  const auto p = only_problem(text);
  CHECK(p.field == "notes");
  CHECK(p.where.line == line_of(text, "[notes]"));
  CHECK_THAT(p.rule, Contains("\"layout\""));
  CHECK_THAT(p.rule, Contains("\"pump\""));
}

TEST_CASE("a missing key names its table's location and the kind of value expected") {
  const auto text = edit(ex1(), "stroke = \"1200 mm\"", "");
  const auto p = only_problem(text);
  CHECK(p.field == "load.stroke");
  CHECK(p.value.empty());
  CHECK(p.where.file == case_path);
  CHECK(p.where.line == line_of(text, "[load]"));
  CHECK_THAT(p.rule, Contains("missing"));
  CHECK_THAT(p.rule, Contains("length"));
  CHECK_THAT(p.rule, Contains("mm"));
}

TEST_CASE("a missing table is named") {
  const auto full = ex1();
  const auto from = full.find("[oil]");
  const auto to = full.find("[layout]");
  const auto text = full.substr(0, from) + full.substr(to);
  const auto p = only_problem(text);
  CHECK(p.field == "oil");
  CHECK(p.where.file == case_path);
  CHECK_THAT(p.rule, Contains("missing"));
  CHECK_THAT(p.rule, Contains("[oil]"));
}

TEST_CASE("a quoted number where a plain number is needed is a type error") {
  const auto text = edit(ex1(), "friction_factor = 1.15", "friction_factor = \"1.15\"");
  const auto p = only_problem(text);
  CHECK(p.field == "load.friction_factor");
  CHECK(p.value == "\"1.15\"");
  CHECK(p.where.column == column_of(text, "\"1.15\""));
  CHECK_THAT(p.rule, Contains("plain number"));
}

TEST_CASE("a fractional joint count is rejected because a count is a whole number") {
  const auto text = edit(ex1(), "t_joints = 0\nl_joints = 2", "t_joints = 1.5\nl_joints = 2");
  const auto p = only_problem(text);
  CHECK(p.field == "layout.suction.t_joints");
  CHECK(p.value == "1.5");
  CHECK(p.where.line == line_of(text, "t_joints = 1.5"));
  CHECK(p.where.column == column_of(text, "1.5"));
  CHECK_THAT(p.rule, Contains("whole number"));
}

TEST_CASE("an unknown pump type is named with the accepted words and the word probably meant") {
  const auto text = edit(ex1(), "type = \"vane\"", "type = \"vain\"");
  const auto p = only_problem(text);
  CHECK(p.field == "pump.type");
  CHECK(p.value == "\"vain\"");
  CHECK(p.where.line == line_of(text, "\"vain\""));
  CHECK(p.where.column == column_of(text, "\"vain\""));
  CHECK_THAT(p.rule, Contains("did you mean \"vane\""));
  for (const char* w : {"\"gear\"", "\"vane\"", "\"axial_piston\"", "\"radial_piston\""})
    CHECK_THAT(p.rule, Contains(w));
}

// An unknown word must not make the reader guess a default and then report what follows from
// that guess: the user made one mistake.
TEST_CASE("a misspelt axial piston pump type is the only problem reported") {
  const auto text = edit(hst2(), "type = \"axial_piston\"\ncontrol", "type = \"axial_pistn\"\ncontrol");
  const auto ps = problems_of(text);
  INFO(input_error(ps).what());
  CHECK(ps.size() == 1);
  CHECK(problem_for(ps, "pump.type").value == "\"axial_pistn\"");
}

TEST_CASE("a misspelt actuator kind is the only problem reported") {
  const auto text = edit(ex1(), "kind = \"cylinder\"", "kind = \"cylindr\"");
  const auto ps = problems_of(text);
  INFO(input_error(ps).what());
  CHECK(ps.size() == 1);
  CHECK_THAT(problem_for(ps, "actuator.kind").rule, Contains("did you mean \"cylinder\""));
}

TEST_CASE("a misspelt closed circuit is the only problem reported") {
  const auto text = edit(hst2(), "circuit = \"closed\"", "circuit = \"closd\"");
  const auto ps = problems_of(text);
  INFO(input_error(ps).what());
  CHECK(ps.size() == 1);
  CHECK_THAT(problem_for(ps, "case.circuit").rule, Contains("did you mean \"closed\""));
}

// ---------------------------------------------------------------------------------------------
// Rules across keys

TEST_CASE("a closed circuit with a line A is rejected because it has no directional valve") {
  const auto text = hst2() + "\n[layout.line_a]\nlength = \"3 m\"\nt_joints = 0\nl_joints = 1\n";
  const auto p = only_problem(text);
  CHECK(p.field == "layout.line_a");
  CHECK(p.where.line == line_of(text, "[layout.line_a]"));
  CHECK_THAT(p.rule, Contains("closed circuit"));
  CHECK_THAT(p.rule, Contains("line A"));
}

TEST_CASE("a cylinder in a closed circuit is rejected because a closed HST drives a motor") {
  const auto text = edit(ex1(), "circuit = \"open\"", "circuit = \"closed\"");
  const auto ps = problems_of(text);
  const auto p = problem_for(ps, "actuator.kind");
  CHECK(p.value == "\"cylinder\"");
  CHECK(p.where.line == line_of(text, "kind = \"cylinder\""));
  CHECK_THAT(p.rule, Contains("closed"));
  CHECK_THAT(p.rule, Contains("motor"));
}

TEST_CASE("a construction given for a vane pump is rejected") {
  const auto text = edit(ex1(), "control = \"fixed\"", "control = \"fixed\"\nconstruction = \"swash_plate\"");
  const auto p = only_problem(text);
  CHECK(p.field == "pump.construction");
  CHECK(p.where.line == line_of(text, "construction = \"swash_plate\""));
  CHECK_THAT(p.rule, Contains("axial piston"));
}

TEST_CASE("an axial piston pump without a construction asks for swash_plate or bent_axis") {
  const auto text = edit(hst2(), "construction = \"bent_axis\"\n", "");
  const auto p = only_problem(text);
  CHECK(p.field == "pump.construction");
  CHECK(p.where.line == line_of(text, "[pump]"));
  CHECK_THAT(p.rule, Contains("missing"));
  CHECK_THAT(p.rule, Contains("\"swash_plate\""));
  CHECK_THAT(p.rule, Contains("\"bent_axis\""));
}

TEST_CASE("a variable gear pump is rejected because gear pumps are fixed-displacement") {
  auto text = edit(ex1(), "type = \"vane\"", "type = \"gear\"");
  text = edit(text, "control = \"fixed\"", "control = \"variable\"");
  const auto p = only_problem(text);
  CHECK(p.field == "pump.control");
  CHECK(p.value == "\"variable\"");
  CHECK(p.where.line == line_of(text, "control = \"variable\""));
  CHECK_THAT(p.rule, Contains("fixed"));
}

TEST_CASE("a reductor in a cylinder case is rejected") {
  const auto text = edit(ex1(), "[pump]", "[reductor]\nratio = 2\n\n[pump]");
  const auto p = only_problem(text);
  CHECK(p.field == "reductor");
  CHECK(p.where.line == line_of(text, "[reductor]"));
  CHECK_THAT(p.rule, Contains("cylinder"));
}

TEST_CASE("a motor load with no torque and no friction is rejected as nothing to design for") {
  auto text = edit(hst2(), "torque = \"36 N*m\"", "torque = \"0 N*m\"");
  text = edit(text, "viscous_friction = \"20 N*m*s/rad\"", "viscous_friction = \"0 N*m*s/rad\"");
  const auto p = only_problem(text);
  CHECK(p.field == "load.torque");
  CHECK(p.where.line == line_of(text, "torque = \"0 N*m\""));
  CHECK_THAT(p.rule, Contains("nothing to design for"));
}

TEST_CASE("a motor key in a cylinder load is rejected") {
  const auto text = edit(ex1(), "stroke = \"1200 mm\"", "stroke = \"1200 mm\"\ntorque = \"10 N*m\"");
  const auto p = only_problem(text);
  CHECK(p.field == "load.torque");
  CHECK(p.where.line == line_of(text, "torque = "));
  CHECK_THAT(p.rule, Contains("motor"));
}

TEST_CASE("every problem of a file is reported together") {
  auto text = ex1();
  text = edit(text, "system_pressure = \"100 bar\"", "system_pressure = 100");
  text = edit(text, "\"0.15 m/s\"", "\"0.15 N\"");
  text = edit(text, "type = \"vane\"", "type = \"vain\"");
  text = edit(text, "\"4.0e-5 m2/s\"", "\"1e5 cSt\"");
  text = edit(text, "t_joints = 0\nl_joints = 2", "t_joints = 1.5\nl_joints = 2");
  const auto ps = problems_of(text);
  CHECK(ps.size() == 5);
  for (const char* f :
       {"case.system_pressure", "load.velocity", "pump.type", "oil.viscosity", "layout.suction.t_joints"})
    CHECK(problem_for(ps, f).where.line > 0);
  // The exception's text has one line per problem.
  try {
    parse_case(text, case_path);
  } catch (const input_error& e) {
    const std::string what = e.what();
    CHECK(std::count(what.begin(), what.end(), '\n') == 4);
  }
}

// ---------------------------------------------------------------------------------------------
// The file itself

TEST_CASE("malformed TOML is reported at its line and column") {
  const auto text = edit(ex1(), "stroke = \"1200 mm\"", "stroke = \"1200 mm");
  const auto p = only_problem(text);
  CHECK(p.where.file == case_path);
  CHECK(p.where.line == line_of(text, "stroke = \"1200 mm"));
  CHECK(p.where.column > 0);
  CHECK_THAT(p.rule, Contains("malformed TOML"));
}

TEST_CASE("a key given twice is malformed TOML at the second one") {
  const auto text = edit(ex1(), "stroke = \"1200 mm\"", "stroke = \"1200 mm\"\nstroke = \"1300 mm\"");
  const auto p = only_problem(text);
  CHECK(p.where.line == line_of(text, "stroke = \"1300 mm\""));
  CHECK_THAT(p.rule, Contains("malformed TOML"));
}

TEST_CASE("an empty case file is reported as empty") {
  const auto dir = scratch_dir("empty");
  for (const std::string bytes : {"", "  \n\n\t\n"}) {
    write_file(dir / "empty.toml", bytes);
    const auto path = (dir / "empty.toml").string();
    REQUIRE_THROWS_WITH(read_case(path), Contains(path) && Contains("empty"));
  }
  fs::remove_all(dir);
}

TEST_CASE("empty case text reports each required table as missing") {
  const auto ps = problems_of("");
  CHECK(ps.size() == 6);
  for (const char* t : {"case", "actuator", "load", "pump", "oil", "layout"})
    CHECK_THAT(problem_for(ps, t).rule, Contains("missing"));
}

TEST_CASE("a case file that does not exist is named") {
  const std::string path = std::string(HSTCAD_TEST_DATA) + "/case-no-such-file.toml";
  try {
    read_case(path);
    FAIL("read_case accepted a missing file");
  } catch (const input_error& e) {
    REQUIRE(e.problems().size() == 1);
    CHECK(e.problems()[0].where.file == path);
    CHECK_THAT(e.problems()[0].rule, Contains("no such"));
  }
}

TEST_CASE("a directory given as the case file is reported as a directory") {
  const std::string dir = HSTCAD_EXAMPLES;
  REQUIRE_THROWS_WITH(read_case(dir), Contains(dir) && Contains("directory"));
}

TEST_CASE("a binary file with NUL bytes is rejected as not a case file") {
  const auto dir = scratch_dir("binary");
  const auto path = (dir / "case.bin").string();
  write_file(path, std::string("\x7f"
                               "ELF\x02\x01\x01\0\0\0\0\0\0\0\0\0",
                               16) +
                       "[case]\n");
  REQUIRE_THROWS_WITH(read_case(path), Contains(path) && Contains("NUL"));
  fs::remove_all(dir);
  // The same through parse_case, with the NUL in the middle of valid text.
  const auto text = edit(ex1(), "job = \"EX1\"", std::string("job = \"EX\0\"", 11));
  REQUIRE_THROWS_WITH(parse_case(text, case_path), Contains(case_path) && Contains("NUL"));
}

// ---------------------------------------------------------------------------------------------
// The viscosity sweep

TEST_CASE("a viscosity sweep without a count asks for FROM:TO:COUNT") {
  const auto text = edit(ex1(), "\"20 cSt:100 cSt:9\"", "\"20 cSt:100 cSt\"");
  const auto p = only_problem(text);
  CHECK(p.field == "oil.viscosity_sweep");
  CHECK(p.value == "\"20 cSt:100 cSt\"");
  CHECK(p.where.line == line_of(text, "\"20 cSt:100 cSt\""));
  CHECK(p.where.column == column_of(text, "\"20 cSt:100 cSt\""));
  CHECK_THAT(p.rule, Contains("FROM:TO:COUNT"));
}

TEST_CASE("a viscosity sweep of one value is rejected because a sweep needs at least two") {
  const auto p = only_problem(edit(ex1(), "\"20 cSt:100 cSt:9\"", "\"20 cSt:100 cSt:1\""));
  CHECK(p.field == "oil.viscosity_sweep");
  CHECK(p.value == "\"20 cSt:100 cSt:1\"");
  CHECK_THAT(p.rule, Contains("[2, 1000]"));
}

TEST_CASE("a viscosity sweep that runs downwards is rejected") {
  const auto p = only_problem(edit(ex1(), "\"20 cSt:100 cSt:9\"", "\"100 cSt:20 cSt:9\""));
  CHECK(p.field == "oil.viscosity_sweep");
  CHECK_THAT(p.rule, Contains("TO must be greater than FROM"));
}

TEST_CASE("a viscosity sweep with a bad unit names the unit") {
  const auto p = only_problem(edit(ex1(), "\"20 cSt:100 cSt:9\"", "\"20 cSt:100 bar:9\""));
  CHECK(p.field == "oil.viscosity_sweep");
  CHECK_THAT(p.rule, Contains("\"bar\""));
}

TEST_CASE("parse_viscosity_sweep converts both ends to SI") {
  const auto s = parse_viscosity_sweep("20 cSt:100 cSt:9", {case_path, 3, 4}, "oil.viscosity_sweep");
  CHECK(s.from == Approx(20e-6));
  CHECK(s.to == Approx(1e-4));
  CHECK(s.n == 9);
}

// ---------------------------------------------------------------------------------------------
// The title block of [case]

TEST_CASE("[case] project, designer, checker and revision are read as written, empty when absent") {
  const std::string text =
      edit(ex1(), "job = \"EX1\"\n",
           "job = \"EX1\"\nproject = \"Presse 4, Halle Süd\"\ndesigner = \"A. Engineer\"\n"
           "checker = \"B. Checker\"\nrevision = \"C\"\n");
  const case_file c = parse_case(text, case_path);
  CHECK(c.project == "Presse 4, Halle Süd");
  CHECK(c.designer == "A. Engineer");
  CHECK(c.checker == "B. Checker");
  CHECK(c.revision == "C");
  const case_file plain = parse_case(ex1(), case_path);
  CHECK(plain.project.empty());
  CHECK(plain.designer.empty());
  CHECK(plain.checker.empty());
  CHECK(plain.revision.empty());
  // 100 characters (not bytes: "ü" is two) are allowed.
  const std::string hundred = std::string(98, 'x') + "üü";
  CHECK(
      parse_case(edit(ex1(), "job = \"EX1\"\n", "job = \"EX1\"\nproject = \"" + hundred + "\"\n"), case_path)
          .project == hundred);
}

TEST_CASE(
    "a blank, over-long or multi-line title block entry, or one that is not a string, is reported where it "
    "stands") {
  const std::string text = edit(ex1(), "job = \"EX1\"\n",
                                "job = \"EX1\"\ndesigner = \"  \"\nproject = \"" + std::string(101, 'p') +
                                    "\"\nchecker = \"B.\\nChecker\"\nrevision = 3\n");
  const auto ps = problems_of(text);
  INFO(input_error(ps).what());
  CHECK(ps.size() == 4);
  const auto d = problem_for(ps, "case.designer");
  CHECK(d.where.file == case_path);
  CHECK(d.where.line == line_of(text, "designer = "));
  CHECK(d.where.column == column_of(text, "\"  \""));
  CHECK(d.value == "\"  \"");
  CHECK_THAT(d.rule, Contains("must not be empty or blank"));
  const auto p = problem_for(ps, "case.project");
  CHECK(p.where.line == line_of(text, "project = "));
  CHECK(p.value == "\"" + std::string(40, 'p') + "…\"");
  CHECK(p.rule == "too long: 101 characters, at most 100 are allowed");
  const auto k = problem_for(ps, "case.checker");
  CHECK(k.where.line == line_of(text, "checker = "));
  CHECK(k.value == "\"B.\\u000AChecker\"");  // the line feed escaped, not printed
  CHECK_THAT(k.rule, Contains("control character U+000A"));
  const auto r = problem_for(ps, "case.revision");
  CHECK(r.value == "an integer");
  CHECK(r.rule == "expected a string");
}

TEST_CASE("a title block entry with a bidirectional override or a C1 control is rejected") {
  for (const char* bad : {"\\u202Eevil", "a\\u0085b", "tab\\there", "del\\u007F"}) {
    INFO(bad);
    const auto pr = only_problem(
        edit(ex1(), "job = \"EX1\"\n", std::string("job = \"EX1\"\ndesigner = \"") + bad + "\"\n"));
    CHECK(pr.field == "case.designer");
    CHECK_THAT(pr.rule, Contains("control character U+"));
  }
}
