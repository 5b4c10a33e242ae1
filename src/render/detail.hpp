// Internals of the renderer shared by its translation units: the Pango text engine (measuring
// and drawing with the same font options, so that what the layout measured is what is drawn),
// the page and plot painters, and unit conversions. Not part of the public API.
#pragma once

#include <cairo.h>
#include <pango/pangocairo.h>

#include <map>
#include <set>
#include <string>
#include <string_view>

#include "render/handles.hpp"
#include "report/layout.hpp"

namespace hstcad::render::detail {

constexpr double mm_per_pt = 25.4 / 72.0;
constexpr double pt_per_mm = 72.0 / 25.4;

/// Text through Pango at a fixed resolution of 72 dpi (one Pango device unit = one point), with
/// unhinted metrics and unrounded glyph positions: widths scale exactly with the font size and do
/// not depend on the target surface or its resolution, so PNG, PDF, SVG and the layout agree.
class text_engine {
 public:
  explicit text_engine(std::string mono_family);
  text_engine(const text_engine&) = delete;
  text_engine& operator=(const text_engine&) = delete;

  /// Width of `text` on one line [mm] (the logical extent, unrounded).
  double width_mm(std::string_view text, const report::font& f);
  /// Logical height of one line = distance between baselines [mm].
  double line_height_mm(const report::font& f);
  /// Draws `text` with the top of its line at (x, y) [mm in the current user space of `cr`,
  /// which must be scaled to mm]. The baseline is put at y + the font's ascent, whatever
  /// fallback fonts the text pulls in, so lines of one font share their baselines.
  void draw(cairo_t* cr, double x_mm, double y_mm, std::string_view text, const report::font& f);

  /// Throws std::runtime_error when fontconfig has no family `family`.
  void check_family(const std::string& family);

 private:
  struct metrics {
    double line_h_pt = 0, baseline_pt = 0;
  };
  const PangoFontDescription* description(const report::font& f);
  const metrics& font_metrics(const report::font& f);
  void set(std::string_view text, const report::font& f);

  std::string mono_;
  PangoFontMap* map_ = nullptr;  // not owned (the thread's default PangoCairo font map)
  gobject_ptr<PangoContext> ctx_;
  gobject_ptr<PangoLayout> layout_;
  std::set<std::string> families_;  // lower-case names fontconfig knows
  std::set<std::string> checked_;
  std::map<std::string, font_description_ptr> descs_;
  std::map<std::string, metrics> metrics_;
};

/// Okabe–Ito colour `i` (taken modulo the palette size).
void set_palette_colour(cairo_t* cr, int i);

/// Draws a plot (or, without `p`, only its axes and ticks) with the given geometry; `cr` is
/// scaled to mm. It places nothing itself: every text, tick and legend entry is where `g` put it.
void draw_plot(cairo_t* cr, text_engine& te, const report::plot* p, const report::plot_geometry& g,
               const report::styles& s);

/// `svg` with Cairo's process-wide surface ids renumbered from 1 (see plot.cpp).
std::string canonical_surface_ids(const std::string& svg);

/// cairo_write_func_t appending to the std::string passed as closure.
cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length);

/// Destroys `cr`, finishes and destroys the stream surface `surf`, and throws (naming `what`) if
/// the surface failed: the end of every vector output (PDF, SVG).
void finish_stream(context_ptr cr, surface_ptr surf, const char* what);

/// Throws std::runtime_error if the surface or context is in an error state.
void check(cairo_surface_t* surf, const char* what);
void check(cairo_t* cr, const char* what);

}  // namespace hstcad::render::detail
