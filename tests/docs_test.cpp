// The reference docs against the tables the code declares (issue 24): a catalogue column, or a
// dossier section, added to its table without its entry in the docs fails here, and so does a
// docs entry the code no longer has.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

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

}  // namespace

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
  for (const auto& c : hstcad::report::explore_criteria())
    table.insert(c.key + " " + c.column + " " +
                 (c.sense == hstcad::report::better::smaller ? "smaller" : "larger"));
  CHECK(rows == table);
  CHECK(table.size() == hstcad::explore_criterion_count);
}
