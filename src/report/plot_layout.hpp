// The geometry of a plot, without drawing it: "nice" axis ticks in 1-2-5 steps with an
// engineering prefix for the unit, the data range, the mapping from data to the plot box, where
// the legend and the marker labels go so that they do not cover the data, and where every text
// of the plot (tick labels, axis titles, title, legend entries) goes. The renderer only paints
// what this geometry placed, as a matplotlib backend draws what the artists laid out.
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "report/document.hpp"

namespace hstcad::report {

/// A rectangle in mm, y downwards from the top-left corner of the page.
struct box {
  double x = 0, y = 0, w = 0, h = 0;
  bool contains(double px, double py) const { return px >= x && px <= x + w && py >= y && py <= y + h; }
  bool overlaps(const box& o) const { return x < o.x + o.w && o.x < x + w && y < o.y + o.h && o.y < y + h; }
};

/// Ticks of one axis.
struct ticks {
  double lo = 0, hi = 1;            ///< the axis range, a whole number of steps wide
  double step = 1;                  ///< 1, 2 or 5 × 10^k
  std::vector<double> values;       ///< tick positions in data units, lo..hi
  std::vector<std::string> labels;  ///< tick labels, already divided by `scale`
  double scale = 1;                 ///< labels show value/scale
  std::string prefix;               ///< engineering prefix of the unit for `scale` ("m", "k", "M", "" ...)
  bool log = false;                 ///< logarithmic: lo, hi and values are decades, mapped by log10
};

/// Nice ticks covering [min, max] with at most `max_ticks` ticks (at least 2). A degenerate
/// range (min == max) is widened around the value; a range that includes 0 keeps 0 a tick. The
/// prefix is chosen so that tick labels lie within [0.1, 1000) where possible: 0.002 s shows as
/// "2" with prefix "m"; seconds take none above 1 ("ks" reads badly). Units that take no prefix (°, %, bar,
/// rpm, L/min — see takes_prefix) keep scale 1.
ticks nice_ticks(double min, double max, int max_ticks, const std::string& unit);

/// Decade ticks for a logarithmic axis over [min, max] (both > 0; otherwise 1 … 10): lo and hi are
/// min and max where a decade lies between them (the axis is bound to the data), else the decades
/// around them; labelled 0.001 … 1000 in plain figures and 1e-4, 1e4 … beyond.
ticks log_ticks(double min, double max);

/// Ticks at the multiples of `step` (20 dB, 45°) covering [min, max], or of 2, 4, 8 … times it
/// where more than `max_ticks` would not fit; labels in plain figures, no prefix.
ticks stepped_ticks(double min, double max, double step, int max_ticks);

/// Whether an engineering prefix may be put in front of `unit` ("s", "Pa", "m", "N*m", "W", "J"
/// do; "bar", "rpm", "L/min", "rad/s", "%", "-" and "" do not).
bool takes_prefix(const std::string& unit);

/// Axis title text, e.g. "time [ms]" or "pressure deviation [bar]".
std::string axis_title(const axis& a, const ticks& t);

/// Maps data coordinates into a plot box (y upwards in data, downwards on the page).
struct mapping {
  box area;
  ticks x, y;
  double px(double xv) const { return area.x + frac(x, xv) * area.w; }
  double py(double yv) const { return area.y + area.h - frac(y, yv) * area.h; }
  /// Where v lies between t.lo (0) and t.hi (1); on a log axis in log10, NaN for v ≤ 0 there.
  static double frac(const ticks& t, double v) {
    if (t.log) return (std::log10(v) - std::log10(t.lo)) / (std::log10(t.hi) - std::log10(t.lo));
    return (v - t.lo) / (t.hi - t.lo);
  }
};

/// Legend geometry [mm]: the swatch's length, the padding inside the box before it, and the gap
/// between the swatch and the entry's text.
inline constexpr double legend_swatch_mm = 8, legend_pad_mm = 1.0, legend_gap_mm = 1.0;

/// Where each part of a laid-out plot goes, all in mm on the page.
struct plot_geometry {
  box frame;  ///< the whole figure
  box area;   ///< the data area inside the axes
  mapping map;
  box legend;                   ///< the legend box (w = h = 0 when there is no legend)
  bool legend_outside = false;  ///< no inside corner was free: the legend sits below the area, or
                                ///< right of it when below it would take over a quarter of its height
  struct label_at {
    double x = 0, y = 0;  ///< top-left of the label text
    std::string text;
  };
  /// Placed labels, none overlapping another, the legend or the area's edge. A label that
  /// finds no free place is dropped (its marker or line stays), never overprinted.
  std::vector<label_at> marker_labels;
  std::vector<label_at> limit_labels;  ///< one per limit line that has a label and is in view
  std::vector<label_at> span_labels;

  /// Page positions of the ticks that lie on the area (x of the x ticks, y of the y ticks): the
  /// grid lines and tick marks go there.
  std::vector<double> x_tick_at, y_tick_at;
  /// Page y of each limit line in view, in the order of plot::limits; each is drawn across the area.
  std::vector<double> limit_y;
  /// A marker in view: its index into plot::markers and its centre on the page.
  struct marker_at {
    std::size_t marker = 0;
    double x = 0, y = 0;
  };
  std::vector<marker_at> markers_at;
  /// Tick labels in the small font: x centred under their tick, y right-aligned left of it.
  std::vector<label_at> x_tick_labels, y_tick_labels;
  label_at x_title;  ///< centred under the x tick labels; empty text when there is none
  /// The y axis title, turned a quarter turn anticlockwise (it reads upwards) about (x, y); the
  /// top-left corner of its line lies `along` mm from there along its baseline.
  struct turned_label {
    double x = 0, y = 0, along = 0;
    std::string text;
  };
  turned_label y_title;
  label_at title;  ///< the plot's title in the bold small font, centred above the area
  /// One legend entry: a swatch of series `series` (an index into plot::lines) from (x0, y) to
  /// (x1, y), and its label.
  struct legend_entry {
    std::size_t series = 0;
    double x0 = 0, x1 = 0, y = 0;
    label_at label;
  };
  std::vector<legend_entry> legend_entries;  ///< column by column, empty without a legend box
};

/// Sizes the renderer's text needs, so that the layout can reserve room for it.
struct plot_text_metrics {
  double tick_label_w = 10;     ///< widest y tick label [mm]
  double text_h = 3.2;          ///< height of one line of small text [mm]
  double legend_w = 30;         ///< width of the legend box (widest entry + swatch) [mm]
  double legend_entry_h = 3.6;  ///< height of one legend entry [mm]
  /// Width of a marker label; the renderer fills this in from its measurer.
  std::vector<double> marker_label_w;
  std::vector<double> limit_label_w;  ///< likewise for the limit lines' labels
  std::vector<double> span_label_w;   ///< and the spans' labels
  double title_h = 3.2;  ///< height of one line of the title's font (the small font in bold) [mm]
  /// Width of one line of `text` in the small font, or with `bold` in the title's [mm]: tick
  /// labels, axis titles and the title are placed with it. Empty: widths are estimated from the
  /// text height. report::plot_metrics sets it to its measurer, which must outlive these metrics.
  std::function<double(std::string_view text, bool bold)> width;
};

/// Lays out a plot in `frame`: axes, data area, ticks, and a legend placed in the inside corner
/// that covers the fewest data points (none, if any corner is free), else below the area.
plot_geometry lay_out_plot(const plot& p, const box& frame, const plot_text_metrics& tm);

/// Number of series points (after mapping) that fall inside `b`; used by lay_out_plot and tests.
std::size_t points_inside(const plot& p, const mapping& m, const box& b);

/// A point on the page [mm].
struct point {
  double x = 0, y = 0;
};

/// The indices of the samples of y to plot when there are more than 2·buckets + 2: the first and
/// the last, and in each of `buckets` equal stretches of the index range its smallest and its
/// largest sample, in index order. The envelope of the signal and every extreme survive; a
/// 1e6-sample run over a 170 mm plot keeps 4002 points (one bucket per 0.085 mm), which no printer
/// tells from the original. Fewer samples are all kept.
std::vector<std::size_t> decimate_minmax(const std::vector<double>& y, std::size_t buckets);

/// Ramer–Douglas–Peucker: the indices of the points of `pts` to keep so that no dropped point
/// lies farther than `tol` [mm] from the kept polyline. The first and last points are kept. A
/// 3000-sample transient over a 170 mm plot keeps a few hundred points at 0.01 mm, which no
/// printer or screen can tell from the original, and the PDF and SVG files shrink accordingly.
std::vector<std::size_t> simplify_polyline(const std::vector<point>& pts, double tol);

}  // namespace hstcad::report
