// Inputs the fuzzers of fuzz/ (run by scripts/fuzz) found, each now rejected with a clean
// input_error or parse_error instead of a crash, undefined behaviour or an infinite value; each
// test says what the input did before.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "casefile/case_file.hpp"
#include "core/error.hpp"
#include "support.hpp"
#include "units/units.hpp"

using namespace hstcad;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

using hstcad::test::edit;
using hstcad::test::line_of;
using hstcad::test::read_text;

namespace {

namespace dim = units::dim;

std::string hst1() {
  return read_text(std::string(HSTCAD_EXAMPLES) + "/hst-design1.toml");
}

/// The problems parse_case reports for `text` (as the case fuzzer calls it); fails if none.
std::vector<problem> case_problems(const std::string& text) {
  try {
    parse_case(text, "fuzz.toml");
  } catch (const input_error& e) {
    return e.problems();
  }
  FAIL("parse_case accepted the text");
  return {};
}

/// The single problem reported for `text`.
problem only_problem(const std::string& text) {
  const auto ps = case_problems(text);
  INFO(input_error(ps).what());
  REQUIRE(ps.size() == 1);
  return ps.front();
}

/// The what() of the parse_error parse_quantity throws; fails if it throws none.
std::string quantity_error(const std::string& text, const units::dimension& d) {
  try {
    units::parse_quantity(text, d);
  } catch (const units::parse_error& e) {
    return e.what();
  }
  FAIL("parse_quantity accepted \"" + text + "\"");
  return {};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// units_fuzz

TEST_CASE("nested powers cannot overflow a dimension's exponents", "[fuzz]") {
  // Each level multiplied the exponents by 99: 99^5 overflowed int (undefined behaviour).
  const std::string unit = "(((((m99)99)99)99)99)";
  CHECK_THROWS_WITH(units::parse_unit(unit), "cannot read unit \"" + unit + "\": power is too large");
  CHECK(quantity_error("1 " + unit, dim::length) == "cannot read unit \"" + unit + "\": power is too large");
  // Products add exponents; they are held to the same bound.
  CHECK_THROWS_WITH(units::parse_unit("m99*m99"), "cannot read unit \"m99*m99\": power is too large");
  CHECK_THROWS_WITH(units::parse_unit("1/(s99*s)"), "cannot read unit \"1/(s99*s)\": power is too large");
  // The bound itself is still a unit.
  CHECK(units::parse_unit("m99/m98").dims == dim::length);
}

TEST_CASE("a quantity whose SI value overflows is out of range, not infinite", "[fuzz]") {
  // 1e308 is a finite number, but 1e308 GPa is not a finite number of pascal.
  CHECK(quantity_error("1e308 GPa", dim::pressure) == "value 1e308 GPa is out of range");
  CHECK(quantity_error("-1e300 km3", dim::volume) == "value -1e300 km3 is out of range");
  CHECK(units::parse_quantity("1e300 Pa", dim::pressure).si == 1e300);
}

// ---------------------------------------------------------------------------------------------
// case_fuzz

TEST_CASE("a case date of dashes is a bad date, not an uncaught std::invalid_argument", "[fuzz]") {
  // "----------" has dashes at 4 and 7 and nothing but digits and dashes, so std::stoi saw "----".
  for (const std::string date : {"----------", "2026-1--14", "-026-12-14", "2026-12-1-", "2026--2-14"}) {
    INFO(date);
    const std::string text = edit(hst1(), "date = \"2026-12-14\"", "date = \"" + date + "\"");
    const problem p = only_problem(text);
    CHECK(p.message() == "fuzz.toml:" + std::to_string(line_of(text, "date =")) + ":8: case.date: \"" + date +
                             "\": expected an ISO date such as \"2026-12-14\"");
  }
}

TEST_CASE("a step whose SI value overflows is reported at the scenario", "[fuzz]") {
  // Steps have no range of their own; before, "1e308 kN*m" became an infinite torque step.
  const std::string text = hst1() + "\n[[dynamics.scenario]]\nname = \"huge\"\ntorque = \"1e308 kN*m\"\n";
  const problem p = only_problem(text);
  CHECK(p.message() ==
        "fuzz.toml:" + std::to_string(line_of(text, "torque = \"1e308")) +
            ":10: dynamics.scenario[0].torque: \"1e308 kN*m\": value 1e308 kN*m is out of range; "
            "or a percentage such as \"20 %\"");
}

TEST_CASE("non-ASCII characters outside strings are malformed TOML", "[fuzz]") {
  // toml++ 3.3.0 reaches TOML_UNREACHABLE for these code points (marzer/tomlplusplus#190,
  // #295) and assumes a bare key after "[" in parse_key(); Debian's compiled library reports
  // a parse error for each. These pin that down for the day toml++ changes.
  for (const std::string& text :
       {std::string("\xcc\xaa"), std::string("a = \xc2\xa7\n"), std::string("[!]\n"),
        std::string("[\xc2\xa7]\n"), std::string("[[\xc3\xa9]]\n"), std::string("a = [1, \xc2\xb0]\n"),
        std::string("a = 1\xc2\xb5\n")}) {
    INFO(text);
    const problem p = only_problem(text);
    CHECK_THAT(p.message(), StartsWith("fuzz.toml:1:"));
    CHECK_THAT(p.rule, StartsWith("malformed TOML: "));
  }
}

TEST_CASE("a non-ASCII character after a line-ending backslash stays in the string", "[fuzz]") {
  // The other path of marzer/tomlplusplus#190: valid TOML, read as such.
  const std::string text = hst1() + "\n[rules]\nnote = \"\"\"\\\n  \xc2\xa7 5.2\"\"\"\n";
  const problem p = only_problem(text);
  CHECK(p.field == "rules.note");
  CHECK(p.where.line == line_of(text, "note ="));
  CHECK_THAT(p.rule, StartsWith("unknown key"));
}
