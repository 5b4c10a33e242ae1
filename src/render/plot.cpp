// Painting a plot from its geometry (report::lay_out_plot placed every line end, tick and text),
// and the standalone SVG of a figure.
#include <cairo-svg.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "render/detail.hpp"
#include "render/render.hpp"

namespace hstcad::render {
namespace detail {

namespace {

// Okabe & Ito (2008), colour-blind safe; the order puts the most distinct colours first.
constexpr std::array<unsigned, 8> palette{0x0072B2, 0xD55E00, 0x009E73, 0xCC79A7,
                                          0xE69F00, 0x56B4E9, 0x000000, 0xF0E442};

constexpr double tick_len_mm = 1.0;  // inward tick marks
constexpr double marker_d_mm = 1.1;  // marker circle diameter

void set_dash(cairo_t* cr, report::line_style st) {
  auto pt = [](double v) { return v * mm_per_pt; };
  switch (st) {
    case report::line_style::solid:
      cairo_set_dash(cr, nullptr, 0, 0);
      break;
    case report::line_style::dashed: {
      const double d[] = {pt(4), pt(2)};
      cairo_set_dash(cr, d, 2, 0);
      break;
    }
    case report::line_style::dotted: {
      const double d[] = {pt(1), pt(1.5)};
      cairo_set_dash(cr, d, 2, 0);
      break;
    }
    case report::line_style::dash_dot: {
      const double d[] = {pt(4), pt(1.5), pt(1), pt(1.5)};
      cairo_set_dash(cr, d, 4, 0);
      break;
    }
  }
}

// Liang–Barsky: clips the segment (x0,y0)-(x1,y1) to box b; false if nothing is left.
bool clip_segment(const report::box& b, double& x0, double& y0, double& x1, double& y1) {
  const double dx = x1 - x0, dy = y1 - y0;
  double t0 = 0, t1 = 1;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {x0 - b.x, b.x + b.w - x0, y0 - b.y, b.y + b.h - y0};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
  }
  const double ax = x0 + t0 * dx, ay = y0 + t0 * dy, bx = x0 + t1 * dx, by = y0 + t1 * dy;
  x0 = ax, y0 = ay, x1 = bx, y1 = by;
  return true;
}

bool finite(double v) {
  return std::isfinite(v);
}

// The series as a path, clipped (with a margin) to `clip_box`, broken at non-finite points, each
// finite run simplified to within 0.01 mm (report::simplify_polyline).
void series_path(cairo_t* cr, const report::series& sr, const report::mapping& m,
                 const report::box& clip_box) {
  const std::size_t n = std::min(sr.x.size(), sr.y.size());
  std::vector<report::point> run;
  const auto flush = [&] {
    const auto idx = report::simplify_polyline(run, 0.01);
    bool pen_at_prev = false;
    for (std::size_t k = 1; k < idx.size(); ++k) {
      const auto& p0 = run[idx[k - 1]];
      const auto& p1 = run[idx[k]];
      double x0 = p0.x, y0 = p0.y, x1 = p1.x, y1 = p1.y;
      if (clip_segment(clip_box, x0, y0, x1, y1)) {
        const bool start_moved = x0 != p0.x || y0 != p0.y;
        if (!pen_at_prev || start_moved) cairo_move_to(cr, x0, y0);
        cairo_line_to(cr, x1, y1);
        pen_at_prev = x1 == p1.x && y1 == p1.y;
      } else {
        pen_at_prev = false;
      }
    }
    run.clear();
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double x = finite(sr.x[i]) ? m.px(sr.x[i]) : NAN, y = finite(sr.y[i]) ? m.py(sr.y[i]) : NAN;
    if (!finite(x) || !finite(y)) {
      flush();
      continue;
    }
    run.push_back({x, y});
  }
  flush();
}

void grey(cairo_t* cr, double g) {
  cairo_set_source_rgb(cr, g, g, g);
}

}  // namespace

void set_palette_colour(cairo_t* cr, int i) {
  const int n = static_cast<int>(palette.size());
  const unsigned c = palette[static_cast<std::size_t>(((i % n) + n) % n)];
  cairo_set_source_rgb(cr, ((c >> 16) & 0xFF) / 255.0, ((c >> 8) & 0xFF) / 255.0, (c & 0xFF) / 255.0);
}

/// Strokes the current path in a series' colour, dash and width: its line and its legend swatch.
void stroke_as(cairo_t* cr, const report::series& sr) {
  set_palette_colour(cr, sr.color);
  set_dash(cr, sr.style);
  cairo_set_line_width(cr, std::max(sr.width_pt, 0.1) * mm_per_pt);
  cairo_stroke(cr);
}

/// The data of a plot, clipped to its area: the spans under the data, the series, the limit lines
/// and the markers.
void draw_data(cairo_t* cr, const report::plot& pl, const report::plot_geometry& g) {
  const report::plot* p = &pl;
  const report::box& a = g.area;
  const report::mapping& m = g.map;
  const double right = a.x + a.w;
  // Data, clipped to the area.
  cairo_save(cr);
  cairo_rectangle(cr, a.x, a.y, a.w, a.h);
  cairo_clip(cr);
  const report::box margin{a.x - 2, a.y - 2, a.w + 4, a.h + 4};
  // Spans under the data: a light tint of their colour over the area's height.
  for (const auto& sp : p->spans) {
    const double X0 = std::clamp(m.px(sp.x0), a.x, right), X1 = std::clamp(m.px(sp.x1), a.x, right);
    if (!finite(X0) || !finite(X1) || !(X1 > X0)) continue;
    set_palette_colour(cr, sp.color);
    cairo_pattern_t* src = cairo_get_source(cr);
    double r = 0, gr = 0, b = 0, al = 0;
    cairo_pattern_get_rgba(src, &r, &gr, &b, &al);
    cairo_set_source_rgba(cr, r, gr, b, 0.08);
    cairo_rectangle(cr, X0, a.y, X1 - X0, a.h);
    cairo_fill(cr);
  }
  for (const auto& sr : p->lines) {
    series_path(cr, sr, m, margin);
    stroke_as(cr, sr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  // Limit lines: dashed dark red across the area.
  cairo_set_source_rgb(cr, 0.62, 0.06, 0.06);
  set_dash(cr, report::line_style::dashed);
  cairo_set_line_width(cr, 0.8 * mm_per_pt);
  for (const double Y : g.limit_y) {
    cairo_move_to(cr, a.x, Y);
    cairo_line_to(cr, right, Y);
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);
  // Markers.
  for (const auto& mk : g.markers_at) {
    if (mk.marker >= p->markers.size()) continue;
    cairo_new_sub_path(cr);
    cairo_arc(cr, mk.x, mk.y, marker_d_mm / 2, 0, 2 * std::numbers::pi);
    set_palette_colour(cr, p->markers[mk.marker].color);
    cairo_fill(cr);
  }
  cairo_restore(cr);
}

/// The axis titles, the plot's title, the limit and span labels, the legend and the marker labels.
void draw_plot_labels(cairo_t* cr, text_engine& te, const report::plot& pl, const report::plot_geometry& g,
                      const report::font& small, const report::font& title_font) {
  const report::plot* p = &pl;
  const auto draw_label = [&](const report::plot_geometry::label_at& l, const report::font& f) {
    te.draw(cr, l.x, l.y, l.text, f);
  };
  // Axis titles: y turned a quarter anticlockwise about its anchor.
  draw_label(g.x_title, small);
  if (!g.y_title.text.empty()) {
    cairo_save(cr);
    cairo_translate(cr, g.y_title.x, g.y_title.y);
    cairo_rotate(cr, -std::numbers::pi / 2);
    te.draw(cr, g.y_title.along, 0, g.y_title.text, small);
    cairo_restore(cr);
  }
  draw_label(g.title, title_font);
  cairo_set_source_rgb(cr, 0.62, 0.06, 0.06);
  for (const auto& ll : g.limit_labels) draw_label(ll, small);
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  for (const auto& sl : g.span_labels) draw_label(sl, small);
  // Legend: its box, then each entry's swatch and label.
  if (!g.legend_entries.empty() && g.legend.w > 0 && g.legend.h > 0) {
    const report::box& L = g.legend;
    cairo_rectangle(cr, L.x, L.y, L.w, L.h);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill_preserve(cr);
    grey(cr, 0.6);
    cairo_set_line_width(cr, 0.4 * mm_per_pt);
    cairo_stroke(cr);
    for (const auto& e : g.legend_entries) {
      if (e.series >= p->lines.size()) continue;
      cairo_move_to(cr, e.x0, e.y);
      cairo_line_to(cr, e.x1, e.y);
      stroke_as(cr, p->lines[e.series]);
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_set_source_rgb(cr, 0, 0, 0);
      draw_label(e.label, small);
    }
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  for (const auto& ml : g.marker_labels) draw_label(ml, small);
}

void draw_plot(cairo_t* cr, text_engine& te, const report::plot* p, const report::plot_geometry& g,
               const report::styles& s) {
  const report::font& small = s.small;
  report::font title_font = s.small;
  title_font.bold = true;
  const report::box& a = g.area;
  if (!(a.w > 0) || !(a.h > 0)) return;
  const double right = a.x + a.w, bottom = a.y + a.h;
  const auto draw_label = [&](const report::plot_geometry::label_at& l, const report::font& f) {
    te.draw(cr, l.x, l.y, l.text, f);
  };

  cairo_save(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);

  // Grid.
  grey(cr, 0.86);
  cairo_set_line_width(cr, 0.3 * mm_per_pt);
  for (double X : g.x_tick_at) {
    cairo_move_to(cr, X, a.y);
    cairo_line_to(cr, X, bottom);
  }
  for (double Y : g.y_tick_at) {
    cairo_move_to(cr, a.x, Y);
    cairo_line_to(cr, right, Y);
  }
  cairo_stroke(cr);

  if (p) draw_data(cr, *p, g);

  // Frame and inward tick marks.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.6 * mm_per_pt);
  cairo_rectangle(cr, a.x, a.y, a.w, a.h);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 0.5 * mm_per_pt);
  for (double X : g.x_tick_at) {
    cairo_move_to(cr, X, bottom);
    cairo_line_to(cr, X, bottom - tick_len_mm);
  }
  for (double Y : g.y_tick_at) {
    cairo_move_to(cr, a.x, Y);
    cairo_line_to(cr, a.x + tick_len_mm, Y);
  }
  cairo_stroke(cr);

  // Tick labels.
  for (const auto& l : g.x_tick_labels) draw_label(l, small);
  for (const auto& l : g.y_tick_labels) draw_label(l, small);

  if (p) draw_plot_labels(cr, te, *p, g, small, title_font);
  cairo_restore(cr);
}

std::string canonical_surface_ids(const std::string& svg) {
  // Cairo 1.16 numbers the SVG surfaces ("surface1", "surface6", ...) with a counter that lives
  // across documents, so the same figure drawn twice in one process differs. Renumber them in
  // order of first appearance; only ids and references ("#surfaceN") are touched.
  static constexpr std::string_view word = "surface";
  std::map<std::string, std::string> ids;
  std::string out;
  out.reserve(svg.size());
  std::size_t i = 0;
  while (i < svg.size()) {
    const std::size_t at = svg.find(word, i);
    if (at == std::string::npos) break;
    std::size_t end = at + word.size();
    while (end < svg.size() && std::isdigit(static_cast<unsigned char>(svg[end]))) ++end;
    const bool is_id = at >= 4 && svg.compare(at - 4, 4, "id=\"") == 0;
    const bool is_ref = at >= 1 && svg[at - 1] == '#';
    out.append(svg, i, at - i);
    if (end > at + word.size() && (is_id || is_ref)) {
      const std::string old = svg.substr(at, end - at);
      auto it = ids.find(old);
      if (it == ids.end()) it = ids.emplace(old, std::string(word) + std::to_string(ids.size() + 1)).first;
      out += it->second;
    } else {
      out.append(svg, at, end - at);
    }
    i = end;
  }
  out.append(svg, i, std::string::npos);
  return out;
}

}  // namespace detail

std::string svg(const report::figure& f, double w_mm, double h_mm, const report::styles& s,
                const report::text_measurer& m) {
  if (!(w_mm > 0) || !(h_mm > 0)) throw std::invalid_argument("svg: figure size must be positive");
  const report::box frame{0, 0, w_mm, h_mm};
  const report::plot_geometry g = report::lay_out_plot(f.p, frame, report::plot_metrics(f.p, s, m, frame));
  std::string out;
  detail::surface_ptr surf(cairo_svg_surface_create_for_stream(
      detail::append_to_string, &out, w_mm * detail::pt_per_mm, h_mm * detail::pt_per_mm));
  cairo_svg_surface_restrict_to_version(surf.get(), CAIRO_SVG_VERSION_1_1);
  cairo_svg_surface_set_document_unit(surf.get(), CAIRO_SVG_UNIT_PT);
  detail::context_ptr cr(cairo_create(surf.get()));
  {  // the text engine goes before the context and the surface it drew on
    detail::text_engine te(s.mono.family);
    cairo_scale(cr.get(), detail::pt_per_mm, detail::pt_per_mm);
    detail::draw_plot(cr.get(), te, &f.p, g, s);
    detail::check(cr.get(), "svg");
  }
  detail::finish_stream(std::move(cr), std::move(surf), "svg");
  return detail::canonical_surface_ids(out);
}

}  // namespace hstcad::render
