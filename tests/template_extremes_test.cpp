// Every template range at its extremes (issue 13): the dossier either keeps every word inside the
// page, checked independently of the layout code with the word boxes of `pdftotext -bbox`, or the
// template is refused (exit 1) naming the file. And title_block.date is a real date or "".
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support.hpp"

using namespace hstcad::test;
using Catch::Matchers::Contains;

namespace {

struct word_box {
  int page = 0;
  double x0, y0, x1, y1, page_w, page_h;
  std::string text;
};

/// The words of a PDF with their boxes in points, from pdftotext -bbox.
std::vector<word_box> words_of(const fs::path& pdf) {
  const auto r = sh("pdftotext -bbox " + q(pdf) + " -");
  REQUIRE(r.code == 0);
  std::vector<word_box> out;
  static const std::regex page(R"re(<page width="([0-9.]+)" height="([0-9.]+)">)re");
  static const std::regex word(
      R"re(<word xMin="([-0-9.]+)" yMin="([-0-9.]+)" xMax="([-0-9.]+)" yMax="([-0-9.]+)">([^<]*)</word>)re");
  int n = 0;
  double w = 0, h = 0;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, page)) {
      ++n;
      w = std::stod(m[1]);
      h = std::stod(m[2]);
    } else if (std::regex_search(line, m, word)) {
      out.push_back({n, std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4]), w, h, m[5]});
    }
  }
  return out;
}

/// The words outside their page, and those of the body that overlap the header or footer.
std::vector<std::string> misplaced(const std::vector<word_box>& words) {
  std::vector<std::string> bad;
  for (const auto& a : words) {
    if (a.x0 < -0.5 || a.y0 < -0.5 || a.x1 > a.page_w + 0.5 || a.y1 > a.page_h + 0.5)
      bad.push_back("page " + std::to_string(a.page) + ": \"" + a.text + "\" outside the page");
  }
  // Two words of one page whose boxes overlap by more than half the smaller one's height and width:
  // text printed over text (the body over the footer).
  for (std::size_t i = 0; i < words.size() && bad.size() < 20; ++i)
    for (std::size_t j = i + 1; j < words.size() && words[j].page == words[i].page; ++j) {
      const auto& a = words[i];
      const auto& b = words[j];
      const double ox = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
      const double oy = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
      if (ox > 0.5 * std::min(a.x1 - a.x0, b.x1 - b.x0) && oy > 0.5 * std::min(a.y1 - a.y0, b.y1 - b.y0))
        bad.push_back("page " + std::to_string(a.page) + ": \"" + a.text + "\" over \"" + b.text + "\"");
    }
  return bad;
}

struct outcome {
  int code;
  std::string output;
  std::vector<std::string> misplaced;
};

outcome dossier_with(const temp_dir& t, const std::string& tpl) {
  write(t.path / "t.toml", tpl);
  fs::remove_all(t.path / "out");
  const auto r = run("dossier " + example("ex1-cylinder.toml") + " --template " + q(t.path / "t.toml") +
                     " --out " + q(t.path / "out") + " --png-dpi 30");
  outcome o{r.code, r.output, {}};
  if (r.code == 0) o.misplaced = misplaced(words_of(t.path / "out" / "ex1-cylinder" / "dossier.pdf"));
  return o;
}

}  // namespace

TEST_CASE("the default template keeps every word of the dossier inside the page and off other words") {
  temp_dir t;
  const auto o = dossier_with(t, "");
  INFO(o.output);
  REQUIRE(o.code == 0);
  CHECK(o.misplaced == std::vector<std::string>{});
}

TEST_CASE(
    "every font at 40 pt is refused naming the template, not printed above the page and into the footer") {
  temp_dir t;
  const auto o = dossier_with(
      t, "[fonts]\nbody = 40\nsmall = 40\ntable = 40\nheading1 = 40\nheading2 = 40\ntitle = 40\n");
  INFO(o.output);
  CHECK(o.code == 1);
  CHECK_THAT(o.output, Contains((t.path / "t.toml").string() + ": with this template's fonts and margins"));
  CHECK_FALSE(fs::exists(t.path / "out" / "ex1-cylinder"));
}

TEST_CASE(
    "every template value at either end of its range gives a dossier with every word in place, or is "
    "refused for the reason stated") {
  // Each extreme with what it must give (issue 24: the test once passed with 23 of 24 refused):
  // "" renders, with every word inside the page and off the others (pdftotext's boxes); else the
  // refusal names the template and its first fault, which the text names here.
  const std::string header = "(first: page 1: \"ex1-cylinde";  // the running header, above the page
  const std::string footer = "(first: page 1: \"page 1 of";    // the footer, below it
  const std::string overlap = "\" over \"";                    // a table's cells printed over each other
  std::vector<std::pair<std::string, std::string>> cases;      // (template, expected refusal or "")
  const auto page = [](const char* k, const char* v) {
    return std::string("[page]\n") + k + " = \"" + v + "\"\n";
  };
  cases.emplace_back(page("margin_top", "5 mm"), header);  // no room for the header in 5 mm
  cases.emplace_back(page("margin_top", "60 mm"), "");
  cases.emplace_back(page("margin_bottom", "5 mm"), footer);  // nor for the footer
  cases.emplace_back(page("margin_bottom", "60 mm"), "");
  for (const char* k : {"margin_left", "margin_right"})
    for (const char* v : {"5 mm", "60 mm"}) cases.emplace_back(page(k, v), "");
  for (const char* k : {"body", "small", "table", "heading1", "heading2", "title"})
    for (const char* v : {"4", "40"}) {
      std::string why;
      if (std::string(k) == "small" && std::string(v) == "40")
        why = header;  // the header is in the small font
      if (std::string(k) == "table" && std::string(v) == "40") why = overlap;  // no column holds its numbers
      cases.emplace_back(std::string("[fonts]\n") + k + " = " + v + "\n", why);
    }
  for (const auto& [k, lo, hi] : {std::array<const char*, 3>{"height", "20 mm", "200 mm"},
                                  std::array<const char*, 3>{"svg_width", "40 mm", "500 mm"},
                                  std::array<const char*, 3>{"svg_height", "30 mm", "500 mm"}})
    for (const char* v : {lo, hi})
      cases.emplace_back(std::string("[plots]\n") + k + " = \"" + v + "\"\n", "");
  cases.emplace_back("[page]\npaper = \"Letter\"\norientation = \"landscape\"\n", "");
  // A text area of 90 mm: the loss table's unit headers overlap.
  cases.emplace_back(
      "[page]\nmargin_top = \"60 mm\"\nmargin_bottom = \"60 mm\"\nmargin_left = \"60 mm\"\nmargin_right = "
      "\"60 mm\"\n",
      overlap);
  cases.emplace_back(
      "[page]\nmargin_top = \"5 mm\"\nmargin_bottom = \"5 mm\"\nmargin_left = \"5 mm\"\nmargin_right = \"5 "
      "mm\"\n",
      header);
  cases.emplace_back("[fonts]\nbody = 4\nsmall = 4\ntable = 4\nheading1 = 4\nheading2 = 4\ntitle = 4\n", "");
  temp_dir t;
  std::size_t rendered = 0;
  for (const auto& [tpl, why] : cases) {
    INFO(tpl);
    const auto o = dossier_with(t, tpl);
    INFO(o.output);
    if (why.empty()) {
      CHECK(o.code == 0);
      CHECK(o.misplaced == std::vector<std::string>{});
      rendered += o.code == 0;
    } else {
      CHECK(o.code == 1);
      CHECK_THAT(o.output,
                 Contains((t.path / "t.toml").string() + ": with this template's fonts and margins"));
      CHECK_THAT(o.output, Contains(why));
    }
  }
  CHECK(rendered == 24);
}

TEST_CASE("title_block.date is validated as the case date is") {
  temp_dir t;
  for (const char* d : {"2026-02-30", "not a date", "2026-1-1"}) {
    INFO(d);
    const auto o = dossier_with(t, std::string("[title_block]\ndate = \"") + d + "\"\n");
    CHECK(o.code == 1);
    CHECK_THAT(o.output, Contains("title_block.date: \"" + std::string(d) + "\": expected an ISO date"));
  }
  CHECK(dossier_with(t, "[title_block]\ndate = \"2028-02-29\"\n").code == 0);
}
