// The reference docs against the tables the code declares (issue 24): a catalogue column, a case
// parameter, an exploration criterion or a dossier section added to its table without its entry in
// the docs fails here, and so does a docs entry the code no longer has. A parameter's range and
// default are read from the docs as a user reads them and compared with the code's.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "casefile/parameters.hpp"
#include "catalogue/catalogue.hpp"
#include "report/explore.hpp"
#include "report/template.hpp"

namespace {

std::string read(const std::string& rel) {
  std::ifstream in(std::filesystem::path(HSTCAD_SOURCE_DIR) / rel, std::ios::binary);
  REQUIRE(in);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The first cells of the table rows ("| cell | …") under the heading that starts with `heading`,
/// up to the next heading.
std::set<std::string> first_cells(const std::string& text, const std::string& heading) {
  std::set<std::string> out;
  std::istringstream in(text);
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0) {
      inside = line.rfind(heading, 0) == 0;
      continue;
    }
    if (!inside || line.rfind("| ", 0) != 0) continue;
    const std::string cell = line.substr(2, line.find(" |", 2) - 2);
    if (cell != "column" && cell.find("---") == std::string::npos) out.insert(cell);
  }
  return out;
}

/// The words in backquotes of `line`.
std::vector<std::string> quoted_words(const std::string& line) {
  std::vector<std::string> out;
  const std::regex word("`([a-z_]+)`");
  for (std::sregex_iterator it(line.begin(), line.end(), word), end; it != end; ++it) out.push_back((*it)[1]);
  return out;
}

/// A row of a reference table of docs/case-format.md, for one of the keys its first cell names.
struct docs_row {
  std::string heading;                       ///< the heading the table is under
  std::map<std::string, std::string> cells;  ///< by the header's column name ("type", "range", …)
  std::size_t index = 0, keys = 1;  ///< this key's place among the first cell's keys, and their number
};

/// Splits "| a | b | c |" into its cells, trimmed. A `\|` inside a cell is not a separator.
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (line[i] == '|') {
      const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
      out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return out;
}

/// Every key of the tables headed "| key | …" under the headings that start with one of `headings`.
std::map<std::string, docs_row> key_rows(const std::string& text, const std::vector<std::string>& headings) {
  std::map<std::string, docs_row> out;
  std::istringstream in(text);
  std::string heading;
  std::vector<std::string> header;
  bool code = false;  // inside a fenced block, where "# …" is a TOML comment
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("```", 0) == 0) code = !code;
    if (code) continue;
    if (line.rfind("#", 0) == 0) {
      heading.clear();
      for (const auto& h : headings)
        if (line.rfind(h, 0) == 0) heading = h;
      header.clear();
      continue;
    }
    if (heading.empty() || line.rfind("|", 0) != 0) {
      header.clear();
      continue;
    }
    const auto cells = cells_of(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    if (header.front() != "key" || cells.front().find("---") != std::string::npos) continue;
    const auto keys = quoted_words(cells.front());
    for (std::size_t k = 0; k < keys.size(); ++k) {
      docs_row r{heading, {}, k, keys.size()};
      for (std::size_t c = 1; c < cells.size() && c < header.size(); ++c) r.cells[header[c]] = cells[c];
      CHECK(out.count(keys[k]) == 0);  // each key documented once
      out[keys[k]] = r;
    }
  }
  return out;
}

/// `s` with the docs' typography in the units' ASCII spelling: m³ → m3, N·m → N*m, µm → um.
std::string ascii_units(std::string s) {
  const std::pair<const char*, const char*> map[] = {
      {"³", "3"}, {"²", "2"}, {"·", "*"}, {"µ", "u"}, {"−", "-"}};
  for (const auto& [from, to] : map)
    for (auto at = s.find(from); at != std::string::npos; at = s.find(from))
      s.replace(at, std::strlen(from), to);
  return s;
}

/// A bound as the docs print it, in SI: "20 m/s", "1e-2 m³/rad", or a bare number, which takes the
/// unit of `other` ("(0, 20 m/s]"). A plain number for a dimensionless key.
double bound_si(std::string text, const std::string& other, const hstcad::units::dimension& d) {
  text = ascii_units(text);
  if (d == hstcad::units::dim::none) return std::stod(text);
  std::size_t used = 0;
  (void)std::stod(text, &used);
  if (used == text.size()) {  // bare: the other bound's unit
    const std::string o = ascii_units(other);
    std::size_t n = 0;
    (void)std::stod(o, &n);
    text += o.substr(n);
  }
  return hstcad::units::parse_quantity(text, d).si;
}

/// The intervals a range cell prints, in order: "(0, 0.9 bar], (0, 0.99 bar]; p_v < p_gas" has two.
std::vector<std::smatch> intervals(const std::string& cell) {
  // A bound is text without brackets or commas, where a unit may hold a parenthesised group: m³/(rad·s).
  static const std::string bound = "((?:[^\\[\\](),]|\\([^()]*\\))+)";
  static const std::regex interval("([\\[(])" + bound + ", " + bound + "([\\])])");
  std::vector<std::smatch> out;
  for (std::sregex_iterator it(cell.begin(), cell.end(), interval), end; it != end; ++it) out.push_back(*it);
  return out;
}

/// Checks the rows of one parameter table against their documentation under `headings`.
/// `read_by_hand`: keys documented under the same headings that case_file.cpp reads itself.
template <class S>
void check_parameters(const std::vector<hstcad::casefile::parameter<S>>& rows,
                      const std::vector<std::string>& headings,
                      const std::set<std::string>& read_by_hand = {}) {
  using hstcad::casefile::parameter_kind;
  const auto docs = key_rows(read("docs/case-format.md"), headings);
  std::set<std::string> declared;
  const S defaults{};
  for (const auto& row : rows) {
    INFO(row.key);
    declared.insert(row.key);
    const auto it = docs.find(row.key);
    REQUIRE(it != docs.end());
    const docs_row& d = it->second;
    const std::string type = d.cells.count("type") ? d.cells.at("type") : "";
    // A key the reader requires is documented as required where the table has the column.
    if (row.required && d.cells.count("req.")) CHECK(d.cells.at("req.").rfind("yes", 0) == 0);
    switch (row.kind) {
      case parameter_kind::quantity: {
        // The docs name a dimension as the units module does, or in the words an engineer reads
        // better: "volume flow" for flow, "torque" for torque or energy, "acceleration" for m/s2.
        const std::map<std::string, std::string> docs_name = {
            {"flow", "volume flow"}, {"torque or energy", "torque"}, {"m/s2", "acceleration"}};
        std::string name = hstcad::units::name_of(row.dimension);
        if (docs_name.count(name)) name = docs_name.at(name);
        CHECK(type.rfind(name, 0) == 0);
        break;
      }
      case parameter_kind::number:
        CHECK(type == "number");
        break;
      case parameter_kind::flag:
        CHECK(type == "boolean");
        break;
      case parameter_kind::word: {
        CHECK(type.rfind("word: ", 0) == 0);
        const auto words = quoted_words(type);
        CHECK(std::set<std::string>(words.begin(), words.end()) ==
              std::set<std::string>(row.words.begin(), row.words.end()));
        break;
      }
    }
    const bool ranged = row.kind == parameter_kind::quantity || row.kind == parameter_kind::number;
    const std::string range_cell = d.cells.count("range") ? d.cells.at("range") : "";
    const auto found = intervals(range_cell);  // matches into range_cell
    if (!ranged) {
      CHECK(found.empty());
      continue;
    }
    // One interval for the row, or one for each of its keys in order.
    REQUIRE((found.size() == 1 || found.size() == d.keys));
    const std::smatch& m = found.size() == 1 ? found.front() : found[d.index];
    const auto& r = row.allowed;
    CHECK((m[1] == "(") == r.lo_open);
    CHECK((m[4] == ")") == r.hi_open);
    CHECK(bound_si(m[2], m[3], row.dimension) == Approx(r.lo).margin(1e-300));
    CHECK(bound_si(m[3], m[2], row.dimension) == Approx(r.hi));
    // A default the docs print as a value is the field's default (the struct's initialiser). A
    // required key has none (its cell is empty).
    if (d.cells.count("default") && !row.required)
      if (const auto* field = std::get_if<double S::*>(&row.field)) {
        const std::string text = d.cells.at("default");
        INFO("docs default: " << text);
        CHECK(bound_si(text, text, row.dimension) == Approx(defaults.*(*field)).margin(1e-300));
      }
  }
  std::set<std::string> documented;
  for (const auto& [key, row] : docs)
    if (!read_by_hand.count(key)) documented.insert(key);
  CHECK(documented == declared);
}

}  // namespace

TEST_CASE(
    "every key of [rules], [dynamics] and [dynamics.large_signal] has its row in docs/case-format.md, "
    "with its type, range and default, and no other") {
  using namespace hstcad::casefile;
  SECTION("[rules]") {
    check_parameters(rules_parameters(), {"## `[rules]`", "## The charged loop"});
  }
  SECTION("[dynamics]") {
    check_parameters(dynamics_parameters(),
                     {"### Inputs of derivations", "### Overrides of derived parameters"});
  }
  SECTION("[dynamics.large_signal]") {
    check_parameters(large_signal_parameters(), {"### `[dynamics.large_signal]`"});
  }
  SECTION("[prime_mover]") {
    check_parameters(prime_mover_parameters(), {"## `[prime_mover]`"}, {"torque_curve"});
  }
  SECTION("[dynamics.speed_control]") {
    check_parameters(speed_control_parameters(), {"### `[dynamics.speed_control]`"});
  }
  SECTION("[load] of a cylinder") {
    check_parameters(cylinder_load_parameters(), {"### Cylinder load"});
  }
  SECTION("[load] of a motor") {
    check_parameters(motor_load_parameters(), {"### Motor load"});
  }
  SECTION("[reductor]") {
    check_parameters(reductor_parameters(), {"## `[reductor]`"});
  }
  SECTION("[oil]") {
    check_parameters(oil_parameters(), {"## `[oil]`"}, {"viscosity_sweep", "viscosity_points"});
  }
  SECTION("[thermal]") {
    check_parameters(thermal_parameters(), {"## `[thermal]`"});
  }
}

TEST_CASE("the rules' source column of docs/case-format.md starts with the thesis source each row declares") {
  const auto docs = key_rows(read("docs/case-format.md"), {"## `[rules]`"});
  for (const auto& row : hstcad::casefile::rules_parameters()) {
    if (row.charged_only) continue;  // the charged loop's table has no source column
    INFO(row.key);
    REQUIRE(docs.count(row.key) == 1);
    CHECK(docs.at(row.key).cells.at("thesis source").rfind(row.source, 0) == 0);
  }
}

TEST_CASE("every column of the catalogue loader's schema has its row in docs/catalogues.md, and no other") {
  const std::string docs = read("docs/catalogues.md");
  // The thesis's seven families have a section each; the charged loop's share their schemas
  // (catalogue::record_family) and are listed in one table of their own.
  for (std::size_t i = 0; i < hstcad::catalogue::thesis_families; ++i) {
    const std::string family = hstcad::catalogue::family_names()[i];
    INFO(family);
    const auto rows = first_cells(docs, "### " + family + ".csv");
    std::set<std::string> columns;
    for (const auto& c : hstcad::catalogue::family_columns(family))
      if (c.name != "source") columns.insert(c.name);  // `source` is a rule of the format, above the tables
    CHECK(rows == columns);
  }
}

TEST_CASE("every dossier section is named in docs/dossier.md and in the default template's order") {
  const std::vector<std::string>& known = hstcad::report::known_sections();
  const std::set<std::string> sections(known.begin(), known.end());
  // docs/dossier.md: the row of `sections.order` in the template reference names them all.
  const std::string docs = read("docs/dossier.md");
  const auto at = docs.find("| `sections.order` |");
  REQUIRE(at != std::string::npos);
  const std::string row = docs.substr(at, docs.find('\n', at) - at);
  const auto named = quoted_words(row.substr(row.find("The names are")));
  CHECK(std::set<std::string>(named.begin(), named.end()) == sections);
  CHECK(named.size() == known.size());
  // The default template orders every one of them.
  const std::string tpl = read("templates/default.toml");
  const auto order = tpl.find("\norder = [");
  REQUIRE(order != std::string::npos);
  const std::string line = tpl.substr(order + 1, tpl.find('\n', order + 1) - order - 1);
  std::set<std::string> in_default;
  const std::regex word("\"([a-z_]+)\"");
  for (std::sregex_iterator it(line.begin(), line.end(), word), end; it != end; ++it)
    in_default.insert((*it)[1]);
  CHECK(in_default == sections);
}

TEST_CASE(
    "every exploration criterion has its row in docs/explore.md with its key and column, and no other") {
  const std::string docs = read("docs/explore.md");
  std::set<std::string> rows;
  const std::regex row("^\\| `([a-z_]+)` \\| `([a-z0-9_]+)` \\| (smaller|larger) \\|");
  std::istringstream in(docs);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, row)) rows.insert(m[1].str() + " " + m[2].str() + " " + m[3].str());
  }
  std::set<std::string> table;
  for (const auto& c : hstcad::explore::explore_criteria())
    table.insert(c.key + " " + c.column + " " +
                 (c.sense == hstcad::explore::better::smaller ? "smaller" : "larger"));
  CHECK(rows == table);
  CHECK(table.size() == hstcad::explore_criterion_count);
}

TEST_CASE("docs/results.md names every design rule results.json records, under its key, with its default") {
  using namespace hstcad::casefile;
  const std::string docs = read("docs/results.md");
  // Every pointer of a row that starts with /design/rules/: "/design/rules/x" or, after it, "/y".
  std::map<std::string, std::string> documented;  // key -> the default column, "" if none
  std::istringstream in(docs);
  const std::regex pointer("`(/[a-z0-9_/]+)`");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `/design/rules/", 0) != 0) continue;
    const auto cells = cells_of(line);
    for (std::sregex_iterator it(line.begin(), line.end(), pointer), end; it != end; ++it) {
      std::string p = (*it)[1];
      if (p.rfind("/design/rules/", 0) == 0) p = p.substr(std::strlen("/design/rules"));
      documented[p.substr(1)] = cells.size() == 4 ? cells[3] : "";
    }
  }
  const hstcad::design_rules defaults{};
  std::set<std::string> keys;
  for (const auto& row : rules_parameters()) {
    const std::string key = json_key(row);
    INFO(key);
    keys.insert(key);
    REQUIRE(documented.count(key) == 1);
    if (const auto* field = std::get_if<double hstcad::design_rules::*>(&row.field);
        field && !row.charged_only)
      CHECK(std::stod(documented.at(key)) == Approx(defaults.*(*field)));
  }
  std::set<std::string> named;
  for (const auto& [k, v] : documented) named.insert(k);
  CHECK(named == keys);
}

TEST_CASE(
    "docs/results.md's table of a metrics object has every field results.json writes, with its type and "
    "unit, and no other") {
  using namespace hstcad::dynamics;
  const std::string docs = read("docs/results.md");
  const auto at = docs.find("Each `metrics` object has these fields");
  REQUIRE(at != std::string::npos);
  std::map<std::string, std::vector<std::string>> rows;  // "/peak_<u>" -> its cells
  std::istringstream in(docs.substr(docs.find("\n| `/", at) + 1));
  for (std::string line; std::getline(in, line) && line.rfind("|", 0) == 0;) {
    const auto cells = cells_of(line);
    REQUIRE(cells.size() == 4);
    rows[cells[0].substr(1, cells[0].size() - 2)] = cells;
  }
  std::set<std::string> keys;
  for (const auto& f : metric_fields()) {
    const std::string key = "/" + metric_key(f, "<u>");
    INFO(key);
    keys.insert(key);
    REQUIRE(rows.count(key) == 1);
    CHECK(rows.at(key)[1] == f.type);  // cells_of reads the docs' "n\|null" as n|null
    const char* unit = f.unit == metric_unit::signal    ? "state"
                       : f.unit == metric_unit::second  ? "s"
                       : f.unit == metric_unit::percent ? "%"
                                                        : "–";
    CHECK(rows.at(key)[2] == unit);
  }
  std::set<std::string> documented;
  for (const auto& [k, v] : rows) documented.insert(k);
  CHECK(documented == keys);
}
