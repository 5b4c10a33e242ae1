#include "report/template.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/files.hpp"
#include "core/sha256.hpp"
#include "core/strings.hpp"
#include "toml/reader.hpp"

namespace hstcad::report {

using namespace toml_reading;
namespace dim = units::dim;

namespace {

/// [page]: the paper, its orientation and the margins.
void read_page(const toml::table& tb, const std::string& path, problem_list& p, dossier_template& t) {
  const auto mm = [](double si) { return si * 1e3; };
  reader r(tb, "page", path, p);
  const auto paper = r.text("paper", {"A4", "Letter"}, false);
  const auto orient = r.text("orientation", {"portrait", "landscape"}, false);
  if (paper) {
    t.page.width_mm = *paper == "A4" ? 210 : 215.9;
    t.page.height_mm = *paper == "A4" ? 297 : 279.4;
  }
  if (orient) {
    const double a = std::min(t.page.width_mm, t.page.height_mm),
                 b = std::max(t.page.width_mm, t.page.height_mm);
    t.page.width_mm = *orient == "portrait" ? a : b;
    t.page.height_mm = *orient == "portrait" ? b : a;
  }
  const range margin = closed(5e-3, 60e-3, "mm", 1e-3);
  if (auto v = r.quantity("margin_top", dim::length, margin, false)) t.page.margin_top = mm(*v);
  if (auto v = r.quantity("margin_bottom", dim::length, margin, false)) t.page.margin_bottom = mm(*v);
  if (auto v = r.quantity("margin_left", dim::length, margin, false)) t.page.margin_left = mm(*v);
  if (auto v = r.quantity("margin_right", dim::length, margin, false)) t.page.margin_right = mm(*v);
  r.finish();
}

/// [fonts]: the families and the sizes.
void read_fonts(const toml::table& tb, const std::string& path, problem_list& p, dossier_template& t) {
  reader r(tb, "fonts", path, p);
  auto& s = t.style;
  if (auto v = r.text("family", {}, false))
    for (font* f : {&s.body, &s.small, &s.h1, &s.h2, &s.table, &s.table_header, &s.title}) f->family = *v;
  if (auto v = r.text("monospace", {}, false)) s.mono.family = *v;
  const range pt = closed(4, 40, "pt");
  if (auto v = r.number("body", pt, false)) s.body.size_pt = *v;
  if (auto v = r.number("small", pt, false)) s.small.size_pt = *v;
  if (auto v = r.number("table", pt, false)) s.table.size_pt = s.table_header.size_pt = *v;
  if (auto v = r.number("heading1", pt, false)) s.h1.size_pt = *v;
  if (auto v = r.number("heading2", pt, false)) s.h2.size_pt = *v;
  if (auto v = r.number("title", pt, false)) s.title.size_pt = *v;
  r.finish();
}

/// [title_block]: the title block's texts and date.
void read_title_block(const toml::table& tb, const std::string& path, problem_list& p, dossier_template& t) {
  reader r(tb, "title_block", path, p);
  if (auto v = r.text("project", {}, false)) t.title.project = *v;
  if (auto v = r.text("designer", {}, false)) t.title.designer = *v;
  if (auto v = r.text("checker", {}, false)) t.title.checker = *v;
  if (auto v = r.text("revision", {}, false)) t.title.revision = *v;
  if (auto v = r.text("date", {}, false)) {
    // Empty: dated by the case, SOURCE_DATE_EPOCH or the clock. Else a date as the case's is.
    if (!v->empty() && !is_iso_date(*v))
      p.add(r.where("date"), "title_block.date", "\"" + *v + "\"",
            "expected an ISO date such as \"2026-12-14\", or \"\"");
    else
      t.title.date = *v;
  }
  r.finish();
}

/// [sections]: the order of the sections.
void read_sections(const toml::table& tb, const std::string& path, problem_list& p, dossier_template& t) {
  reader r(tb, "sections", path, p);
  r.has("order");
  if (const toml::node* n = tb.get("order")) {
    const toml::array* a = n->as_array();
    if (!a || a->empty()) {
      p.add(r.where("order"), "sections.order", "", "expected a non-empty array of section names");
    } else {
      std::vector<std::string> order;
      for (const auto& e : *a) {
        const auto w = e.value<std::string>();
        bool ok = false;
        for (const auto& k : known_sections()) ok = ok || (w && *w == k);
        if (!ok) {
          const auto hint = w ? closest_match(*w, known_sections()) : std::string();
          p.add(loc(path, e.source()), "sections.order", w ? "\"" + *w + "\"" : "?",
                "unknown section; accepted: " + quoted_list(known_sections()) +
                    (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
        } else if (std::find(order.begin(), order.end(), *w) != order.end()) {
          p.add(loc(path, e.source()), "sections.order", "\"" + *w + "\"", "section listed twice");
        } else {
          order.push_back(*w);
        }
      }
      t.sections = order;
    }
  }
  r.finish();
}

/// [plots]: the plot heights and the SVG figures' size.
void read_plots(const toml::table& tb, const std::string& path, problem_list& p, dossier_template& t) {
  const auto mm = [](double si) { return si * 1e3; };
  reader r(tb, "plots", path, p);
  if (auto v = r.quantity("height", dim::length, closed(20e-3, 200e-3, "mm", 1e-3), false))
    t.plot_height_mm = mm(*v);
  if (auto v = r.quantity("svg_width", dim::length, closed(40e-3, 500e-3, "mm", 1e-3), false))
    t.svg_w_mm = mm(*v);
  if (auto v = r.quantity("svg_height", dim::length, closed(30e-3, 500e-3, "mm", 1e-3), false))
    t.svg_h_mm = mm(*v);
  r.finish();
}

/// [units]: the unit system.
void read_units(const toml::table& tb, const std::string& path, problem_list& p, dossier_template& t) {
  reader r(tb, "units", path, p);
  if (auto v = r.text("system", {"si", "us"}, false))
    t.units = *v == "us" ? units::display::unit_system::us : units::display::unit_system::si;
  r.finish();
}

/// [output]: the PNG resolution.
void read_output(const toml::table& tb, const std::string& path, problem_list& p, dossier_template& t) {
  reader r(tb, "output", path, p);
  if (auto v = r.number("png_dpi", closed(30, 600), false)) t.png_dpi = *v;
  r.finish();
}

}  // namespace

void apply_template(const std::string& text, const std::string& path, dossier_template& t) {
  const toml::table doc = parse_toml(text, path, "a TOML template");
  problem_list p;
  reader top(doc, "", path, p);
  if (const auto* tb = top.table("page", false)) read_page(*tb, path, p, t);
  if (const auto* tb = top.table("fonts", false)) read_fonts(*tb, path, p, t);
  if (const auto* tb = top.table("title_block", false)) read_title_block(*tb, path, p, t);
  if (const auto* tb = top.table("sections", false)) read_sections(*tb, path, p, t);
  if (const auto* tb = top.table("plots", false)) read_plots(*tb, path, p, t);
  if (const auto* tb = top.table("units", false)) read_units(*tb, path, p, t);
  if (const auto* tb = top.table("output", false)) read_output(*tb, path, p, t);
  top.finish();
  p.throw_if_any();
  t.files.push_back(path);
  t.file_sha256.push_back(sha256_hex(text));
}

namespace {
/// A template is a page of settings; 1 MiB, as for a case file.
std::string slurp(const std::string& path) {
  return read_input_file(path, "template file", 1 << 20);
}
}  // namespace

dossier_template read_template(const std::string& default_path, const std::string& user_path) {
  dossier_template t;
  t.sections = known_sections();
  apply_template(slurp(default_path), default_path, t);
  if (!user_path.empty()) apply_template(slurp(user_path), user_path, t);
  return t;
}

}  // namespace hstcad::report
