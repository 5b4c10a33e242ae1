// Page layout without rendering: a fixed-advance measurer stands in for Pango, so that every
// position can be checked by hand. Also the dossier templates.
#include "report/layout.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <string>

#include "core/error.hpp"
#include "report/assemble.hpp"
#include "report/template.hpp"

using namespace hstcad::report;

namespace {

/// Every code point advances 0.5 em; lines are 1.2 em apart (1 pt = 25.4/72 mm).
class fixed_measurer : public text_measurer {
 public:
  double width_mm(std::string_view text, const font& f) const override {
    std::size_t n = 0;
    for (unsigned char c : text) n += (c & 0xC0) != 0x80;
    return static_cast<double>(n) * 0.5 * f.size_pt * 25.4 / 72;
  }
  double line_height_mm(const font& f) const override { return 1.2 * f.size_pt * 25.4 / 72; }
};

const fixed_measurer M;

std::vector<const placed_text*> texts(const page& p) {
  std::vector<const placed_text*> out;
  for (const auto& it : p.items)
    if (const auto* t = std::get_if<placed_text>(&it)) out.push_back(t);
  return out;
}

bool has_text(const page& p, const std::string& s) {
  for (const auto* t : texts(p))
    if (t->text == s) return true;
  return false;
}

document one_section(std::vector<block> blocks) {
  document d;
  d.meta.case_name = "case";
  d.meta.revision = "A";
  d.meta.date = "2026-12-14";
  d.sections.push_back({"s", "Section", std::move(blocks)});
  return d;
}

}  // namespace

TEST_CASE("wrapped lines never exceed the width and keep every word") {
  const font f{"x", 10};  // 0.5 em = 1.7639 mm per character
  const std::string text = "the quick brown fox jumps over the lazy dog again and again";
  const auto lines = wrap(text, f, 20, M);  // 20 mm: at most 11 characters a line
  std::string joined;
  for (const auto& l : lines) {
    CHECK(M.width_mm(l, f) <= 20 + 1e-9);
    joined += (joined.empty() ? "" : " ") + l;
  }
  CHECK(joined == text);
  CHECK(lines.size() == 6);  // "the quick", "brown fox", "jumps over", "the lazy", "dog again", "and again"
}

TEST_CASE("a word longer than the width is broken and newlines are kept") {
  const font f{"x", 10};
  const auto lines = wrap("abcdefghijklmnopqrstuvwxyz\nend", f, 10, M);  // 5 characters a line
  REQUIRE(lines.size() == 7);
  CHECK(lines[0] == "abcde");
  CHECK(lines[5] == "z");
  CHECK(lines[6] == "end");
  font mono = f;
  mono.monospace = true;
  CHECK(wrap("a b c d e f g h i j k l m n o p", mono, 100, M).size() == 1);  // preformatted: not at spaces
  // A preformatted line wider than the page is broken where it must be, not run off the page.
  const auto long_mono = wrap("a b c d e f g h i j k l m n o p", mono, 20, M);
  CHECK(long_mono.size() == 3);  // 11 characters a line
  for (const auto& l : long_mono) CHECK(M.width_mm(l, mono) <= 20 + 1e-9);
}

TEST_CASE("decimal points of a column line up") {
  const font f{"x", 10};
  const double frac = M.width_mm(".25", f);
  const double w = 30, pad = 1;
  // The point sits at w − pad − frac for every number.
  for (const std::string v : {"1.5", "12.25", "-100.0", "7"}) {
    INFO(v);
    const double x = aligned_x(v, align::decimal, w, pad, frac, f, M);
    const auto int_len = v.find('.') == std::string::npos ? v.size() : v.find('.');
    CHECK(x + M.width_mm(v.substr(0, int_len), f) == Approx(w - pad - frac));
  }
  // A text that is not a number is right-aligned.
  CHECK(aligned_x("n/a", align::decimal, w, pad, frac, f, M) == Approx(w - pad - M.width_mm("n/a", f)));
  CHECK(fractional_part("12.50") == ".50");
  CHECK(fractional_part("7") == "");
  CHECK(fractional_part("-3.2e-5") == ".2e-5");
  CHECK(fractional_part("abc") == "");
}

TEST_CASE("a table split across pages repeats its header and every cell's text fits its cell") {
  data_table t;
  t.title = "Numbers";
  t.columns = {
      {"name", "", align::left, 2}, {"value", "bar", align::decimal, 1}, {"note", "", align::left, 3}};
  for (int i = 0; i < 150; ++i)
    t.rows.push_back(
        {"row " + std::to_string(i), std::to_string(i) + "." + std::to_string(i % 10),
         "a fairly long remark that has to wrap inside its narrow column number " + std::to_string(i)});
  const document doc = one_section({heading{1, "Section"}, t});
  const auto lo = lay_out(doc, page_geometry{}, styles{}, M);
  REQUIRE(lo.pages.size() >= 3);
  const styles s;
  int pages_with_rows = 0;
  for (const auto& p : lo.pages) {
    bool rows = false;
    for (const auto* x : texts(p)) rows = rows || x->text.rfind("row ", 0) == 0;
    if (!rows) continue;
    ++pages_with_rows;
    INFO("page " << p.number);
    CHECK(has_text(p, "name"));
    CHECK(has_text(p, "value"));
    CHECK(has_text(p, "[bar]"));
    CHECK((has_text(p, "Numbers") || has_text(p, "Numbers (continued)")));
    for (const auto* x : texts(p)) {
      CHECK(M.width_mm(x->text, x->f) <= x->width + 1e-6);
      // Inside the page's text area, and not below its bottom margin.
      CHECK(x->x >= lo.geometry.margin_left - 1e-6);
      CHECK(x->x + M.width_mm(x->text, x->f) <= lo.geometry.width_mm - lo.geometry.margin_right + 1e-6);
    }
  }
  CHECK(pages_with_rows == static_cast<int>(lo.pages.size()));
  CHECK(has_text(lo.pages[1], "Numbers (continued)"));
  // Every row appears exactly once.
  std::set<std::string> seen;
  for (const auto& p : lo.pages)
    for (const auto* x : texts(p))
      if (x->text.rfind("row ", 0) == 0) CHECK(seen.insert(x->text).second);
  CHECK(seen.size() == 150);
}

TEST_CASE("nothing is placed below the bottom margin") {
  std::vector<block> blocks{heading{1, "Section"}};
  for (int i = 0; i < 40; ++i) blocks.push_back(paragraph{std::string(300, 'x') + " end", false, false});
  const document doc = one_section(blocks);
  const auto lo = lay_out(doc, page_geometry{}, styles{}, M);
  const page_geometry g;
  for (const auto& p : lo.pages)
    for (const auto& it : p.items)
      if (const auto* t = std::get_if<placed_text>(&it)) {
        if (t->text.rfind("page ", 0) == 0 || t->text.rfind("hstcad design dossier", 0) == 0)
          continue;  // footer
        CHECK(t->y + M.line_height_mm(t->f) <= g.margin_top + g.text_h() + 1e-6);
      }
}

TEST_CASE("figures are kept whole and their legend covers none of their points") {
  figure fig;
  fig.height_mm = 80;
  fig.p.title = "t";
  fig.p.x = {"time", "s", std::nullopt, std::nullopt};
  fig.p.y = {"p", "bar", std::nullopt, std::nullopt};
  series a{"rising", {}, {}, 0, line_style::solid, 1};
  series b{"falling", {}, {}, 1, line_style::dashed, 1};
  for (int i = 0; i <= 100; ++i) {
    a.x.push_back(i / 100.0);
    a.y.push_back(i / 100.0);
    b.x.push_back(i / 100.0);
    b.y.push_back(1 - i / 100.0);
  }
  fig.p.lines = {a, b};
  std::vector<block> blocks{heading{1, "Section"}};
  for (int i = 0; i < 5; ++i) blocks.push_back(fig);
  const document doc = one_section(blocks);  // the layout points into it: it must outlive `lo`
  const auto lo = lay_out(doc, page_geometry{}, styles{}, M);
  int figures = 0;
  for (const auto& p : lo.pages)
    for (const auto& it : p.items)
      if (const auto* f = std::get_if<placed_figure>(&it)) {
        ++figures;
        CHECK(f->frame.h == Approx(80));
        CHECK(f->frame.y + f->frame.h <= page_geometry{}.margin_top + page_geometry{}.text_h() + 1e-6);
        REQUIRE(f->geo.legend.w > 0);
        CHECK(points_inside(f->fig->p, f->geo.map, f->geo.legend) == 0);
      }
  CHECK(figures == 5);
  CHECK(lo.pages.size() >= 2);  // three 80 mm figures do not fit a 259 mm text height with the heading
}

TEST_CASE("the contents list gives each section's first page and every page says page N of M") {
  document d;
  d.meta = {"T", "a", "s", "k", "case", "B", "2026-12-14"};
  d.sections.push_back({"title", "Title page", {heading{0, "Title"}, contents{}}});
  d.sections.push_back(
      {"one", "First", {heading{1, "First"}, paragraph{std::string(9000, 'y'), false, false}}});
  d.sections.push_back({"two", "Second", {heading{1, "Second"}}});
  const auto lo = lay_out(d, page_geometry{}, styles{}, M);
  // "First" is on page 2; its 9000 characters at 9.5 pt need several pages; "Second" follows.
  int second = 0;
  for (const auto& p : lo.pages)
    if (p.section_id == "two" && second == 0) second = p.number;
  REQUIRE(second > 2);
  CHECK(has_text(lo.pages[0], "First"));
  CHECK(has_text(lo.pages[0], "2"));
  CHECK(has_text(lo.pages[0], std::to_string(second)));
  for (const auto& p : lo.pages)
    CHECK(has_text(p, "page " + std::to_string(p.number) + " of " + std::to_string(lo.pages.size())));
  REQUIRE(lo.outline.size() == 3);
  CHECK(lo.outline[1].title == "First");
  CHECK(lo.outline[1].page == 2);
  CHECK(lo.outline[2].page == second);
}

TEST_CASE("a user template changes only what it names") {
  dossier_template t;
  t.sections = known_sections();
  apply_template("[page]\npaper = \"Letter\"\norientation = \"landscape\"\n[output]\npng_dpi = 300\n",
                 "user.toml", t);
  CHECK(t.page.width_mm == Approx(279.4));
  CHECK(t.page.height_mm == Approx(215.9));
  CHECK(t.png_dpi == 300);
  CHECK(t.page.margin_top == Approx(page_geometry{}.margin_top));  // untouched
  CHECK(t.sections == known_sections());
}

TEST_CASE("the default template reads without problems") {
  const auto t = read_template(std::string(HSTCAD_TEMPLATES) + "/default.toml");
  CHECK(t.page.width_mm == Approx(210));
  // title, verdict … dynamics, frequency, transients, speed_control, cycles, prime_mover, thermal,
  // findings, appendix
  CHECK(t.sections.size() == 14);
  CHECK(t.png_dpi == 150);
  CHECK(t.style.body.family == "DejaVu Sans");
}

TEST_CASE("unknown template keys and sections are errors with a suggestion") {
  dossier_template t;
  REQUIRE_THROWS_WITH(
      apply_template("[page]\npapr = \"A4\"\n", "u.toml", t),
      Catch::Matchers::Contains("u.toml:2:1: page.papr: unknown key; did you mean \"paper\"?"));
  REQUIRE_THROWS_WITH(
      apply_template("[sections]\norder = [\"title\", \"lossses\"]\n", "u.toml", t),
      Catch::Matchers::Contains("unknown section") && Catch::Matchers::Contains("did you mean \"losses\"?"));
  REQUIRE_THROWS_WITH(apply_template("[plots]\nheight = 60\n", "u.toml", t),
                      Catch::Matchers::Contains("plots.height: 60: a bare number needs a unit of length"));
  REQUIRE_THROWS_WITH(apply_template("[colours]\nx = 1\n", "u.toml", t),
                      Catch::Matchers::Contains("colours: unknown table"));
  REQUIRE_THROWS_WITH(apply_template("[page]\npaper = \"A3\"\n", "u.toml", t),
                      Catch::Matchers::Contains("accepted: \"A4\" or \"Letter\""));
}

TEST_CASE("a simplified polyline keeps its ends and no dropped point is farther than the tolerance") {
  // Collinear points reduce to their ends.
  std::vector<point> line;
  for (int i = 0; i <= 1000; ++i) line.push_back({i * 0.1, 2 + i * 0.05});
  CHECK(simplify_polyline(line, 0.01) == std::vector<std::size_t>{0, 1000});
  // A sine over 170 mm: every dropped point lies within 0.01 mm of the kept polyline.
  std::vector<point> wave;
  for (int i = 0; i <= 3000; ++i) wave.push_back({i * 170.0 / 3000, 20 + 15 * std::sin(i * 0.01)});
  const auto keep = simplify_polyline(wave, 0.01);
  CHECK(keep.front() == 0);
  CHECK(keep.back() == 3000);
  CHECK(keep.size() < 600);
  const auto dist = [](const point& p, const point& a, const point& b) {
    const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    const double t = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0);
    return std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
  };
  for (std::size_t k = 1; k < keep.size(); ++k)
    for (std::size_t i = keep[k - 1] + 1; i < keep[k]; ++i)
      CHECK(dist(wave[i], wave[keep[k - 1]], wave[keep[k]]) <= 0.01 + 1e-12);
}

TEST_CASE(
    "a relief line is drawn when the pressure reaches a quarter of the margin, else named in the caption") {
  plot p;
  p.lines.push_back({"uncompensated", {0, 1, 2}, {0, -9.9, 3}, 0, line_style::dashed, 1});
  // The largest deviation is |−9.9| bar: under a quarter of a 40 bar margin, at a quarter of 39.6.
  CHECK_FALSE(relief_in_view(p, 40));
  CHECK(relief_in_view(p, 39.6));
  p.lines.push_back({"compensated", {0, 1}, {0, std::nan("")}, 1, line_style::solid, 1});
  CHECK_FALSE(relief_in_view(p, 40));  // a NaN sample does not count as a large one
}

// --- Pages that read well --------------------------------------------------------------------------

namespace {
/// Lowest point of the body's text on a page [mm] (the running header and footer excluded), 0
/// for a page without any.
double text_bottom(const page& p, const text_measurer& m, const page_geometry& g) {
  double b = 0;
  for (const auto* t : texts(p))
    if (t->y >= g.margin_top - 1e-9 && t->y < g.margin_top + g.text_h())
      b = std::max(b, t->y + m.line_height_mm(t->f));
  return b;
}
data_table rows_table(int n, const std::string& title = "t") {
  data_table t;
  t.title = title;
  t.columns = {{"a", "", align::left, 1}, {"b", "", align::decimal, 1}};
  for (int i = 0; i < n; ++i) t.rows.push_back({"row " + std::to_string(i), std::to_string(i) + ".5"});
  return t;
}
}  // namespace

TEST_CASE("a short note that would stand alone on a new page moves there with the table it follows") {
  const page_geometry g;
  const styles s;
  // A filler paragraph, then a table that just fits on the rest of the page, then its note.
  const double lh = M.line_height_mm(s.body);
  for (int filler_lines = 30; filler_lines <= 60; filler_lines += 3) {
    std::string filler;
    for (int i = 0; i < filler_lines; ++i) filler += std::string(80, 'x') + "\n";
    const auto doc = one_section(
        {paragraph{filler, false, false}, rows_table(6), note{"the note that belongs to the table", false}});
    const auto lo = lay_out(doc, g, s, M);
    INFO("filler lines " << filler_lines << ", pages " << lo.pages.size());
    // Wherever the note lands, the table's last row is on the same page, and no page holds
    // nothing but the note.
    std::size_t note_page = 0, last_row_page = 0;
    for (std::size_t i = 0; i < lo.pages.size(); ++i) {
      for (const auto* t : texts(lo.pages[i])) {
        if (t->text == "the note that belongs to the table") note_page = i;
        if (t->text == "row 5") last_row_page = i;
      }
    }
    CHECK(note_page == last_row_page);
    (void)lh;
  }
}

TEST_CASE("a table's continuation page is never nearly empty: rows move over from the page before") {
  const page_geometry g;
  const styles s;
  for (int n = 40; n <= 80; ++n) {
    const auto lo = lay_out(one_section({rows_table(n)}), g, s, M);
    INFO(n << " rows on " << lo.pages.size() << " pages");
    if (lo.pages.size() < 2) continue;
    const page& last = lo.pages.back();
    // The last page holds at least 30 % of the body, or every row of the table fits on it.
    const double fill = (text_bottom(last, M, g) - g.margin_top) / g.text_h();
    CHECK(fill >= 0.29);
    // The page before keeps at least two rows of its own.
    int before = 0;
    for (const auto* t : texts(lo.pages[lo.pages.size() - 2])) before += t->text.rfind("row ", 0) == 0;
    CHECK(before >= 2);
  }
}

TEST_CASE("a short table that would break with a few rows over starts on the next page whole") {
  const page_geometry g;
  const styles s;
  std::string filler;
  for (int i = 0; i < 40; ++i) filler += std::string(80, 'x') + "\n";
  kv_table kv;
  kv.title = "rules";
  for (int i = 0; i < 8; ++i) kv.rows.push_back({"key " + std::to_string(i), "value"});
  for (int extra = 0; extra < 30; ++extra) {
    std::string f = filler;
    for (int i = 0; i < extra; ++i) f += "y\n";
    const auto lo = lay_out(one_section({paragraph{f, false, false}, kv}), g, s, M);
    INFO("extra lines " << extra);
    // The title and all eight rows share one page.
    std::size_t title_page = 99, first = 99, last = 0;
    for (std::size_t i = 0; i < lo.pages.size(); ++i)
      for (const auto* t : texts(lo.pages[i])) {
        if (t->text == "rules") title_page = i;
        if (t->text == "key 0") first = i;
        if (t->text == "key 7") last = i;
      }
    CHECK(title_page == first);
    CHECK(first == last);
  }
}

TEST_CASE("decimal columns are wide enough for the widest integer and the widest fraction together") {
  // "5234" and "77.1234" in one column need "5234.1234" once their points line up; with many
  // such columns on the page, no cell may reach into its neighbour.
  data_table t;
  t.title = "index";
  for (int c = 0; c < 9; ++c) t.columns.push_back({"c" + std::to_string(c), "", align::decimal, 1});
  // Each row alternates the wide integer and the wide fraction, so neighbours differ.
  for (int r = 0; r < 3; ++r) {
    std::vector<std::string> row;
    for (int c = 0; c < 9; ++c) row.push_back((c + r) % 2 ? "5234567" : r == 2 ? "-12.5" : "7.123456");
    t.rows.push_back(row);
  }
  const styles s;
  const auto lo = lay_out(one_section({t}), page_geometry{}, s, M);
  REQUIRE(lo.pages.size() == 1);
  std::map<long, std::vector<const placed_text*>> by_row;
  for (const auto* x : texts(lo.pages[0]))
    if (!x->text.empty() && (std::isdigit(static_cast<unsigned char>(x->text[0])) || x->text[0] == '-'))
      by_row[std::lround(x->y * 100)].push_back(x);
  REQUIRE(by_row.size() == 3);
  for (auto& [y, cells] : by_row) {
    std::sort(cells.begin(), cells.end(), [](auto* a, auto* b) { return a->x < b->x; });
    REQUIRE(cells.size() == 9);
    for (std::size_t i = 0; i + 1 < cells.size(); ++i) {
      INFO(cells[i]->text << " at " << cells[i]->x << " and " << cells[i + 1]->text << " at "
                          << cells[i + 1]->x);
      CHECK(cells[i]->x + M.width_mm(cells[i]->text, cells[i]->f) <= cells[i + 1]->x + 1e-9);
    }
  }
}

TEST_CASE("a column of whole labels sets a too-wide table smaller instead of breaking its labels") {
  // Two columns: the label "LS uncompensated" and a filler word sized so that the table fits
  // the text width with the label broken after "LS" but not with the label whole.
  const styles s;
  const page_geometry g;
  const double W = g.text_w(), pad = s.cell_pad_mm;
  const double c = M.width_mm("x", s.table);
  const double label_word = M.width_mm("uncompensated", s.table) + 2 * pad;
  const auto k = static_cast<std::size_t>(std::floor((W - label_word - 2 * pad) / c)) - 1;
  const std::string filler(k, 'x');
  REQUIRE(label_word + M.width_mm(filler, s.table) + 2 * pad < W);
  REQUIRE(M.width_mm("LS uncompensated", s.table) + 2 * pad + M.width_mm(filler, s.table) + 2 * pad > W);
  const auto placed = [&](bool whole) {
    data_table t;
    t.title = "Metrics";
    t.columns = {{"model", "", align::left, 1.6, whole}, {"f", "", align::left, 1}};
    t.rows = {{"LS uncompensated", filler}, {"compensated", "x"}};
    const auto lo = lay_out(one_section({t}), g, s, M);
    REQUIRE(lo.pages.size() == 1);
    std::vector<placed_text> out;  // copies: the layout goes out of scope here
    for (const auto* x : texts(lo.pages[0])) out.push_back(*x);
    return out;
  };
  const auto whole = placed(true);
  const auto label =
      std::find_if(whole.begin(), whole.end(), [](const auto& x) { return x.text == "LS uncompensated"; });
  REQUIRE(label != whole.end());
  CHECK(label->f.size_pt < s.table.size_pt);  // set smaller, at most to 80 %
  CHECK(label->f.size_pt >= 0.8 * s.table.size_pt - 1e-9);
  for (const auto& x : whole) CHECK(x.x + M.width_mm(x.text, x.f) <= g.width_mm - g.margin_right + 1e-6);
  // The same table without the flag breaks the label and keeps the font.
  const auto broken = placed(false);
  CHECK(
      std::none_of(broken.begin(), broken.end(), [](const auto& x) { return x.text == "LS uncompensated"; }));
  const auto word =
      std::find_if(broken.begin(), broken.end(), [](const auto& x) { return x.text == "uncompensated"; });
  REQUIRE(word != broken.end());
  CHECK(word->f.size_pt == s.table.size_pt);
}

TEST_CASE("a long run of a fast oscillation gets a zoom on four periods, a short one none") {
  using hstcad::dynamics::dynamics_result;
  using hstcad::dynamics::run_result;
  const auto window = [](const std::optional<time_window>& w) {
    return w ? std::pair{w->from, w->to} : std::pair{-1.0, -1.0};
  };
  // A 4.6 Hz pair (period 0.2174 s: four periods 0.870 s, rounded up to 1 s) and a slow real pole.
  const double w_d = 2 * std::numbers::pi * 4.6;
  dynamics_result r;
  r.uncompensated.eigenvalues = {std::complex<double>{-0.2, 0}, {-3, -w_d}, {-3, w_d}};
  r.compensated.eigenvalues = {std::complex<double>{-0.3, 0}, {-20, 0}, {-40, 0}};
  run_result a, b;
  a.duration = 20;
  b.duration = 4.9;  // shorter than five windows of 1 s
  CHECK(window(zoom_window(r, {&a})) == std::pair{0.0, 1.0});
  CHECK_FALSE(zoom_window(r, {&b}));
  CHECK(window(zoom_window(r, {&b, &a})) == std::pair{0.0, 1.0});  // the longest run counts
  // A relief clip holds the oscillation back: the speed's first overshooting peak at 7.3 s. The
  // window starts one period (0.217 s) before it, rounded down to half windows: 7.0 … 8.0 s.
  b.speed.overshoot_pct = 12.0;
  b.speed.peak_time = 7.3;
  CHECK(window(zoom_window(r, {&a, &b})) == std::pair{7.0, 8.0});
  // A monotone approach (no overshoot) peaks at its end: it does not move the window.
  b.speed.overshoot_pct = 0.1;
  b.speed.peak_time = 4.9;
  CHECK(window(zoom_window(r, {&a, &b})) == std::pair{0.0, 1.0});
  // The slower oscillation decides: a 0.5 Hz pair on the compensated model, four periods 8 s → 10 s.
  r.compensated.eigenvalues = {
      std::complex<double>{-0.3, 0}, {-0.5, -std::numbers::pi}, {-0.5, std::numbers::pi}};
  a.duration = 60;
  CHECK(window(zoom_window(r, {&a})) == std::pair{0.0, 10.0});
  a.duration = 40;  // under five windows of 10 s
  CHECK_FALSE(zoom_window(r, {&a}));
  // No complex pole: nothing oscillates, no zoom.
  r.uncompensated.eigenvalues = r.compensated.eigenvalues = {std::complex<double>{-0.1, 0}, {-2, 0}, {-9, 0}};
  a.duration = 1000;
  CHECK_FALSE(zoom_window(r, {&a}));
}

TEST_CASE("a zoom's series holds the samples of its window, every one of them") {
  hstcad::dynamics::trajectory tr;
  tr.T = 0.01;
  for (int i = 0; i <= 100000; ++i) tr.w.push_back(std::sin(0.37 * i));  // 1000 s of samples
  const series whole =
      state_series(tr, hstcad::dynamics::model_state::speed, 1.0, "w", 0, line_style::solid, 1);
  const series zoom = state_series(tr, hstcad::dynamics::model_state::speed, 2.0, "w", 0, line_style::solid,
                                   1, time_window{7.0, 8.0});
  // The whole run through 2000 min/max buckets; the window's 101 samples all kept, scaled by 1/2.
  CHECK(whole.x.size() <= 4002);
  REQUIRE(zoom.x.size() == 101);
  CHECK(zoom.x.front() == Approx(7.0));
  CHECK(zoom.x.back() == Approx(8.0));
  CHECK(zoom.y[50] == Approx(std::sin(0.37 * 750) / 2));
}
