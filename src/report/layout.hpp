// Page layout of a document: text wrapped and measured through an abstract measurer, tables
// split across pages with their header repeated, figures kept whole, each section starting on a
// new page, a contents list with page numbers, and the running header and footer ("page N of M").
// Produces positioned primitives in mm; src/render/ only draws them.
#pragma once

#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "report/document.hpp"
#include "report/plot_layout.hpp"

namespace hstcad::report {

/// Measures text as the renderer will draw it. The renderer implements it with Pango; tests use
/// a fixed-advance stand-in.
class text_measurer {
 public:
  virtual ~text_measurer() = default;
  /// Width of `text` on one line [mm].
  virtual double width_mm(std::string_view text, const font& f) const = 0;
  /// Distance between baselines of consecutive lines [mm].
  virtual double line_height_mm(const font& f) const = 0;
};

struct page_geometry {
  double width_mm = 210, height_mm = 297;                                           ///< A4 portrait
  double margin_top = 20, margin_bottom = 18, margin_left = 20, margin_right = 18;  ///< [mm]
  double header_gap = 6;  ///< header line sits this far above the text area [mm]
  double footer_gap = 7;  ///< footer line sits this far below the text area [mm]
  double text_w() const { return width_mm - margin_left - margin_right; }
  double text_h() const { return height_mm - margin_top - margin_bottom; }
};

struct styles {
  font body{"DejaVu Sans", 9.5};
  font small{"DejaVu Sans", 8};
  font h1{"DejaVu Sans", 15, true};
  font h2{"DejaVu Sans", 11.5, true};
  font table{"DejaVu Sans", 8.5};
  font table_header{"DejaVu Sans", 8.5, true};
  font mono{"DejaVu Sans Mono", 7.5, false, false, true};
  font title{"DejaVu Sans", 22, true};
  double block_gap_mm = 3.5;  ///< space between blocks
  double cell_pad_mm = 1.6;   ///< horizontal padding inside table cells
  double row_pad_mm = 0.6;    ///< vertical padding inside table rows
};

/// Text with its top-left corner at (x, y); `width` is the box it was fitted into.
struct placed_text {
  double x = 0, y = 0, width = 0;
  std::string text;
  font f;
};
struct placed_rect {
  double x = 0, y = 0, w = 0, h = 0;
  double grey = 0.93;    ///< fill grey level (1 = white); < 0 for no fill
  double stroke_pt = 0;  ///< outline width; 0 for none
};
struct placed_line {
  double x1 = 0, y1 = 0, x2 = 0, y2 = 0;
  double width_pt = 0.5;
  double grey = 0;
};
/// A figure drawn into `frame` with the precomputed plot geometry.
struct placed_figure {
  box frame;
  const figure* fig = nullptr;  ///< points into the document, which must outlive the layout
  plot_geometry geo;
};
using item = std::variant<placed_text, placed_rect, placed_line, placed_figure>;

struct page {
  int number = 0;  ///< 1-based
  std::string section_id;
  std::vector<item> items;
};

/// One PDF outline (bookmark) entry.
struct outline_entry {
  std::string title;
  int page = 0;
  int level = 1;
  double y_mm = 0;
};

struct laid_out {
  page_geometry geometry;
  std::vector<page> pages;
  std::vector<outline_entry> outline;
};

/// Wraps `text` into lines no wider than `width_mm` (breaking at spaces; a word longer than the
/// width is broken where it must be). Explicit newlines are kept.
std::vector<std::string> wrap(std::string_view text, const font& f, double width_mm, const text_measurer& m);

/// The x offset inside a cell of width `w` at which `text` starts when aligned by `a`. For
/// `decimal`, the decimal points of a column line up, right-aligned: `frac_w` is the widest
/// fractional part (from the point on) in the column; a cell that is not a number is right-aligned.
double aligned_x(std::string_view text, align a, double w, double pad, double frac_w, const font& f,
                 const text_measurer& m);

/// The part of a number from its decimal point on ("12.50" -> ".50", "7" -> "", "n/a" -> "").
std::string_view fractional_part(std::string_view text);

/// The text metrics lay_out_plot needs for plot `p` in `frame`, measured with `m` in the styles'
/// small font: the widest y tick label of a first lay-out (re-checked after a second, as the
/// ticks may change with the area), the legend width (widest series label + swatch + padding;
/// 0 without labelled series), line and legend entry heights, the marker label widths, and a
/// width function over `m` and `s` for the texts placed after the ticks (so `m` and `s` must
/// outlive the metrics).
plot_text_metrics plot_metrics(const plot& p, const styles& s, const text_measurer& m,
                               const box& frame = {0, 0, 160, 70});

/// Lays the document out: each section on a new page, a heading of level 0 as the document's
/// title (large, centred), the `contents` block filled with the other sections and their pages,
/// and on every page a header (case, revision) and a footer ("page N of M", date).
laid_out lay_out(const document& d, const page_geometry& g, const styles& s, const text_measurer& m);

/// The top of the running header's and of the footer's text on every page [mm].
double header_y(const page_geometry& g, const styles& s, const text_measurer& m);
double footer_y(const page_geometry& g, const styles& s, const text_measurer& m);

/// What of a layout is not where it belongs: any text, box, line or figure outside the page, and
/// any text other than the running header and footer outside the text area between the margins
/// ("page 3: \"…\""). Empty for a layout that keeps every box in place.
std::vector<std::string> outside_page(const laid_out& lo, const styles& s, const text_measurer& m);

}  // namespace hstcad::report
