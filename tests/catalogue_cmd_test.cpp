// `hstcad catalogue check` and `hstcad catalogue list`, run as a user runs them; the expected
// rows are computed from the CSV files by a reader of this test's own.
#include "app/catalogue_cmd.hpp"

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "catalogue/catalogue.hpp"
#include "core/error.hpp"

// After units.hpp: <signal.h> defines a macro `si_value`.
#include <sys/wait.h>
#include <unistd.h>

#include "support.hpp"

using namespace hstcad::test;

namespace {

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (const char c : s) {
    if (c == sep)
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

/// A catalogue file read independently of hstcad: header and rows as maps column -> cell.
/// The bundled files have no quoted cells, which this reader checks rather than supports.
struct csv {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
};

csv read_csv(const std::string& path) {
  csv t;
  const auto ls = lines(read(path));
  REQUIRE(!ls.empty());
  for (const auto& l : ls) REQUIRE(l.find('"') == std::string::npos);
  t.header = split(ls.front(), ',');
  for (std::size_t i = 1; i < ls.size(); ++i) {
    if (ls[i].empty()) continue;
    const auto cells = split(ls[i], ',');
    REQUIRE(cells.size() == t.header.size());
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < cells.size(); ++c) row[t.header[c]] = cells[c];
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string catalogue(const std::string& family) {
  return std::string(HSTCAD_CATALOGUES) + "/" + family + ".csv";
}

/// The ids of the table rows `catalogue list` printed, in order (the first cell of each line
/// between the dashed rule and the count line).
std::vector<std::string> listed_ids(const std::string& out) {
  const auto ls = lines(out);
  std::vector<std::string> ids;
  REQUIRE(ls.size() >= 3);
  REQUIRE(ls[1].substr(0, 2) == "--");
  for (std::size_t i = 2; i + 1 < ls.size(); ++i) ids.push_back(ls[i].substr(0, ls[i].find(' ')));
  return ids;
}

std::vector<std::string> expected_ids(
    const std::string& family, const std::function<bool(const std::map<std::string, std::string>&)>& keep) {
  std::vector<std::string> ids;
  for (const auto& r : read_csv(catalogue(family)).rows)
    if (keep(r)) ids.push_back(r.at("id"));
  return ids;
}

/// Runs `catalogue list` expecting exit 1 with a message on stderr and no table on stdout.
void expect_error(const std::string& args, const std::vector<std::string>& parts) {
  const auto r = run("catalogue list " + args);
  INFO(args << "\nstdout: " << r.out << "\nstderr: " << r.err);
  CHECK(r.code == 1);
  CHECK(r.out.empty());
  for (const auto& p : parts) CHECK_THAT(r.err, Catch::Matchers::Contains(p));
}

}  // namespace

TEST_CASE("catalogue check on the bundled catalogues: one line per family and exit 0") {
  const auto r = run("catalogue check " + q(HSTCAD_CATALOGUES));
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  const auto ls = lines(r.out);
  const auto& families = hstcad::catalogue::family_names();
  REQUIRE(families.size() == 13);  // the thesis's seven and the charged loop's six (issue 20)
  REQUIRE(ls.size() == 14);
  for (std::size_t i = 0; i < families.size(); ++i) {
    const auto rows = read_csv(catalogue(families[i])).rows.size();
    CHECK(ls[i] == families[i] + ": " + std::to_string(rows) + " rows, " +
                       (fs::path(HSTCAD_CATALOGUES) / (families[i] + ".csv")).string());
  }
  CHECK(ls.back() == "all catalogues valid");

  // Without DIR it checks the default catalogues.
  const auto d = run("catalogue check");
  CHECK(d.code == 0);
  CHECK_THAT(d.out, Catch::Matchers::EndsWith("all catalogues valid\n"));
}

TEST_CASE("catalogue check reports the problems of every broken file at once and exits 1") {
  temp_dir dir;
  for (const auto& f : hstcad::catalogue::family_names())
    fs::copy_file(catalogue(f), dir.path / (f + ".csv"));
  // motors.csv, line 2: a mechanical efficiency above 1; relief_valves.csv, line 3: no number.
  auto motors = lines(read(dir.path / "motors.csv"));
  auto cells = split(motors.at(1), ',');
  const auto header = split(motors.front(), ',');
  const auto col = static_cast<std::size_t>(std::find(header.begin(), header.end(), "mechanical_efficiency") -
                                            header.begin());
  REQUIRE(col < cells.size());
  cells[col] = "1.5";
  std::string text;
  for (std::size_t i = 0; i < motors.size(); ++i) {
    std::string l;
    if (i == 1) {
      for (std::size_t c = 0; c < cells.size(); ++c) l += (c ? "," : "") + cells[c];
    } else {
      l = motors[i];
    }
    text += l + "\n";
  }
  write(dir.path / "motors.csv", text);
  std::string relief = read(dir.path / "relief_valves.csv");
  const auto at = relief.find("RV-NG6-315,6,315,");
  REQUIRE(at != std::string::npos);
  relief.replace(at, 17, "RV-NG6-315,6,abc,");
  write(dir.path / "relief_valves.csv", relief);

  const auto r = run("catalogue check " + q(dir.path.string()));
  INFO(r.out << r.err);
  CHECK(r.code == 1);
  const std::string m = (dir.path / "motors.csv").string();
  const std::string v = (dir.path / "relief_valves.csv").string();
  CHECK_THAT(r.err, Catch::Matchers::Contains(
                        m + ":2: mechanical_efficiency: 1.5: an efficiency must lie in (0, 1]"));
  CHECK_THAT(r.err, Catch::Matchers::Contains(v + ":3: max_pressure_bar: abc: not a number"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("motors: " + std::to_string(motors.size() - 1) + " rows, " + m +
                                              ": 1 problem\n"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("relief_valves: 12 rows, " + v + ": 1 problem\n"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("pumps: 78 rows, " + (dir.path / "pumps.csv").string() + "\n"));
  CHECK_THAT(r.out, Catch::Matchers::Contains("2 problems in 2 of 13 files"));
  CHECK_THAT(r.out, !Catch::Matchers::Contains("all catalogues valid"));

  // A missing file is a problem of its own, and the others are still reported.
  fs::remove(dir.path / "pipes.csv");
  const auto p = run("catalogue check " + q(dir.path.string()));
  CHECK(p.code == 1);
  CHECK_THAT(p.err,
             Catch::Matchers::Contains((dir.path / "pipes.csv").string() + ": no such catalogue file"));
  CHECK_THAT(p.err, Catch::Matchers::Contains("abc: not a number"));
  CHECK_THAT(p.out, Catch::Matchers::Contains("pipes: not readable, "));
  CHECK_THAT(p.out, Catch::Matchers::Contains("3 problems in 3 of 13 files"));

  const auto none = run("catalogue check " + q((dir.path / "none").string()));
  CHECK(none.code == 1);
  CHECK_THAT(none.err, Catch::Matchers::Contains("the catalogue directory does not exist"));
}

TEST_CASE("catalogue list prints the family with its columns, source last and truncated") {
  const auto r = run("catalogue list relief_valves --catalogues " + q(HSTCAD_CATALOGUES));
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const auto t = read_csv(catalogue("relief_valves"));
  const auto ls = lines(r.out);
  REQUIRE(ls.size() == t.rows.size() + 3);
  // The header names as in the file, in order, `source` last.
  std::vector<std::string> head;
  std::istringstream in(ls.front());
  for (std::string w; in >> w;) head.push_back(w);
  CHECK(head == t.header);
  CHECK(head.back() == "source");
  CHECK(listed_ids(r.out) == expected_ids("relief_valves", [](const auto&) { return true; }));
  CHECK(ls.back() == "12 of 12 rows shown");
  // Values as written, columns aligned: every row's source starts where the header's does.
  const auto src_col = ls.front().find("source");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const auto& line = ls[i + 2];
    const auto& row = t.rows[i];
    const std::string src = line.substr(src_col);
    if (row.at("source").size() > 40) {
      CHECK_THAT(src, Catch::Matchers::EndsWith("\u2026"));
      CHECK(src == row.at("source").substr(0, 39) + "\u2026");
    } else {
      CHECK(src == row.at("source"));
    }
    CHECK_THAT(line, Catch::Matchers::Contains(" " + row.at("max_flow_l_min") + "  "));
  }
  // The default catalogue directory is used without --catalogues.
  CHECK(run("catalogue list relief_valves").out == r.out);
}

TEST_CASE("catalogue list --where keeps the rows satisfying every condition, in file order") {
  const auto r = run("catalogue list pumps --where 'pressure>=350 bar' --where type==axial_piston");
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const auto want = expected_ids("pumps", [](const auto& row) {
    return std::stod(row.at("max_pressure_bar")) >= 350 && row.at("type") == "axial_piston";
  });
  REQUIRE(!want.empty());
  CHECK(want.size() < read_csv(catalogue("pumps")).rows.size());
  CHECK(listed_ids(r.out) == want);
  CHECK(lines(r.out).back() == std::to_string(want.size()) + " of 78 rows shown");
  // The same with full header names and the where options before the family.
  const auto f =
      run("catalogue list --where 'max_pressure_bar >= 35 MPa' --where 'type == axial_piston' pumps");
  CHECK(f.code == 0);
  CHECK(f.out == r.out);

  // != and a plain number for a unit-less column.
  const auto v = run("catalogue list relief_valves --where ng==10 --where 'id!=RV-NG10-315'");
  CHECK(v.code == 0);
  CHECK(listed_ids(v.out) == std::vector<std::string>{"RV-NG10-630"});
  const auto e = run("catalogue list motors --where 'mechanical_efficiency>0.9'");
  CHECK(listed_ids(e.out) == expected_ids("motors", [](const auto& row) {
          return std::stod(row.at("mechanical_efficiency")) > 0.9;
        }));

  // Nothing matches: the header, no rows, the count.
  const auto n = run("catalogue list pumps --where 'pressure>1000 bar'");
  CHECK(n.code == 0);
  CHECK(listed_ids(n.out).empty());
  CHECK(lines(n.out).back() == "0 of 78 rows shown");

  // An empty cell (a fixed pump's control data) satisfies no numeric condition.
  const auto c = run("catalogue list pumps --where 'max_swivel_angle!=1 deg'");
  CHECK(listed_ids(c.out) ==
        expected_ids("pumps", [](const auto& row) { return !row.at("max_swivel_angle_deg").empty(); }));
}

TEST_CASE("catalogue list --where compares in SI: units convert, equality holds across units") {
  const auto litre = run("catalogue list pumps --where 'displacement<=0.045 L/rev'");
  const auto cm3 = run("catalogue list pumps --where 'displacement<=45 cm3/rev'");
  INFO(litre.out << litre.err);
  REQUIRE(litre.code == 0);
  CHECK(litre.out == cm3.out);
  const auto want =
      expected_ids("pumps", [](const auto& row) { return std::stod(row.at("displacement_cm3_rev")) <= 45; });
  CHECK(listed_ids(litre.out) == want);
  CHECK(std::find(want.begin(), want.end(), "PF-AX-BA-45") != want.end());  // 45 cm3/rev == 0.045 L/rev

  const auto flow = run("catalogue list relief_valves --where 'flow>100 L/min'");
  CHECK(flow.out == run("catalogue list relief_valves --where 'flow>0.1 m3/min'").out);
  CHECK(listed_ids(flow.out) == expected_ids("relief_valves", [](const auto& row) {
          return std::stod(row.at("max_flow_l_min")) > 100;
        }));
  const auto dn = run("catalogue list pipes --where 'dn>=0.025 m' --where 'pressure<300 bar'");
  CHECK(listed_ids(dn.out) == expected_ids("pipes", [](const auto& row) {
          return std::stod(row.at("dn_mm")) >= 25 && std::stod(row.at("max_pressure_bar")) < 300;
        }));
}

TEST_CASE("catalogue list refuses bad families, columns, operators and values with exit 1") {
  expect_error("pumpz",
               {"\"pumpz\": unknown catalogue family", "did you mean \"pumps\"?", "\"relief_valves\""});
  expect_error("pumps --where 'presure>=250 bar'",
               {"--where: \"presure>=250 bar\": unknown column \"presure\" in pumps",
                "did you mean \"max_pressure_bar\"?", "(columns: id, type, "});
  expect_error("pumps --where 'current>0.1 A'",
               {"--where: \"current>0.1 A\": column \"current\" is ambiguous in pumps",
                "\"control_current_min_a\" or \"control_current_max_a\""});
  expect_error("pumps --where 'pressure=>250 bar'",
               {"--where: \"pressure=>250 bar\": unknown operator \"=>\"", ">=, <=, >, <, == or !="});
  expect_error("pumps --where 'pressure=250 bar'", {"unknown operator \"=\""});
  expect_error("pumps --where 'pressure 250 bar'", {"--where: \"pressure 250 bar\": no comparison operator"});
  expect_error("pumps --where '>=250 bar'", {"no column before the operator"});
  expect_error("pumps --where 'pressure>='", {"no value after the operator"});
  expect_error("pumps --where 'pressure>=250 N'",
               {"--where: \"pressure>=250 N\": column \"max_pressure_bar\": unit \"N\" is a force, expected "
                "a pressure"});
  expect_error(
      "pumps --where 'pressure>=250'",
      {"--where: \"pressure>=250\": column \"max_pressure_bar\": a bare number needs a unit of pressure",
       "\"250 bar\""});
  expect_error("pumps --where 'type>=vane'", {"column \"type\" holds words: only == and != compare it"});
  expect_error("pumps --where 'type==vanes'", {"unknown word \"vanes\"", "did you mean \"vane\"?"});
  expect_error("relief_valves --where 'ng==6 mm'",
               {"column \"ng\": unit \"mm\" is a length, expected a dimensionless"});
  expect_error("pumps --where 'pressure>=250 bar' --where 'flow>1 L/min'",
               {"unknown column \"flow\" in pumps"});
  expect_error("pumps --catalogues /nonexistent-hstcad-dir", {"the catalogue directory does not exist"});
}

TEST_CASE("catalogue list validates the family's file first") {
  temp_dir dir;
  std::string relief = read(catalogue("relief_valves"));
  relief.replace(relief.find("RV-NG6-315,6,315,"), 17, "RV-NG6-315,6,-5,");
  write(dir.path / "relief_valves.csv", relief);
  const auto r = run("catalogue list relief_valves --catalogues " + q(dir.path.string()));
  CHECK(r.code == 1);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::Matchers::Contains(
                        "relief_valves.csv:3: max_pressure_bar: -5: must be greater than zero"));
  // Another family's file is not needed.
  expect_error("pumps --catalogues " + q(dir.path.string()), {"pumps.csv: no such catalogue file"});
}

TEST_CASE("every column of the bundled catalogues is described and each word resolves") {
  using hstcad::app::column_kind;
  for (const auto& family : hstcad::catalogue::family_names()) {
    const auto header = read_csv(catalogue(family)).header;
    for (const auto& h : header) {
      const auto c = hstcad::app::describe_column(family, h);
      INFO(family << ": " << h);
      const bool is_text = h == "id" || h == "source";
      const bool is_word = h == "type" || h == "control" || h == "construction";
      CHECK((c.kind == column_kind::text) == is_text);
      CHECK((c.kind == column_kind::word) == is_word);
      if (c.kind == column_kind::number) {
        // The header's name ends in its unit, or the column is unit-less.
        CHECK(h.rfind(c.base, 0) == 0);
        CHECK(c.unit.empty() == (c.base == h));
        // A condition on the full header name and on the base name resolves to the column.
        const std::string value = c.unit.empty() ? "1" : "1 " + c.unit;
        CHECK(hstcad::app::parse_where(h + ">=" + value, family, header).column.header == h);
        CHECK(hstcad::app::parse_where(c.base + ">=" + value, family, header).column.header == h);
      }
    }
  }
  const std::vector<std::string> pumps = read_csv(catalogue("pumps")).header;
  CHECK(hstcad::app::parse_where("displacement<=30 cm3/rev", "pumps", pumps).column.header ==
        "displacement_cm3_rev");
  CHECK(hstcad::app::parse_where("current_max>0.5 A", "pumps", pumps).column.header ==
        "control_current_max_a");
  CHECK(hstcad::app::parse_where("control==fixed", "pumps", pumps).column.header == "control");
  CHECK(hstcad::app::parse_where("swivel_time<1 s", "pumps", pumps).column.header == "min_swivel_time_s");
  CHECK_THROWS_AS(hstcad::app::parse_where("efficiency>0.9", "pumps", pumps), hstcad::input_error);
}

TEST_CASE("catalogue list --where compares by the loader's schema: its kinds, units and words") {
  for (const auto& family : hstcad::catalogue::family_names()) {
    for (const auto& spec : hstcad::catalogue::family_columns(family)) {
      INFO(family << ": " << spec.name);
      const auto c = hstcad::app::describe_column(family, spec.name);
      CHECK(c.base == spec.base);
      CHECK(c.unit == spec.unit);
      CHECK(c.dims == spec.dims);
      CHECK(c.words == spec.words);
      const bool number = spec.kind == hstcad::catalogue::column_kind::number ||
                          spec.kind == hstcad::catalogue::column_kind::optional_number;
      CHECK((c.kind == hstcad::app::column_kind::number) == number);
    }
    // The schema is the files' header, in order.
    std::vector<std::string> names;
    for (const auto& spec : hstcad::catalogue::family_columns(family)) names.push_back(spec.name);
    CHECK(names == read_csv(catalogue(family)).header);
  }
}

TEST_CASE("dn_mm is a nominal size in mm: --where takes a length, the design reads DN20 as 20") {
  // The two used to disagree: the loader read dn_mm as a plain number, --where as a length.
  const auto* dn = hstcad::catalogue::find_column("pipes", "dn_mm");
  REQUIRE(dn != nullptr);
  CHECK(dn->unit == "mm");
  CHECK(dn->nominal);
  const auto lib = hstcad::catalogue::load_library(HSTCAD_CATALOGUES);
  const auto dn20 =
      std::find_if(lib.pipes.begin(), lib.pipes.end(), [](const auto& p) { return p.id == "SCH40-DN20"; });
  REQUIRE(dn20 != lib.pipes.end());
  CHECK(dn20->dn == 20);               // the designation, not 0.02 m
  CHECK(dn20->ID == Approx(20.9e-3));  // a measurement, in SI
  const auto mm = run("catalogue list pipes --where 'dn==20 mm'");
  INFO(mm.out << mm.err);
  REQUIRE(mm.code == 0);
  CHECK(listed_ids(mm.out) == std::vector<std::string>{"SCH40-DN20"});
  CHECK(run("catalogue list pipes --where 'dn==2 cm'").out == mm.out);
  CHECK(listed_ids(run("catalogue list pipes --where 'dn<=20 mm'").out) ==
        std::vector<std::string>{"SCH40-DN15", "SCH40-DN20"});
  expect_error("pipes --where 'dn<=20'", {"column \"dn_mm\": a bare number needs a unit of length"});
  // ng has no unit in its header: a plain number, as the loader reads it.
  CHECK(listed_ids(run("catalogue list relief_valves --where 'ng==6' --where 'pressure==315 bar'").out) ==
        std::vector<std::string>{"RV-NG6-315"});
}
