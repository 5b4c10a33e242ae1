// Plot geometry: nice ticks, engineering prefixes, the data area and where the legend and the
// marker labels go. Pure geometry: no drawing, no I/O.
#include "report/plot_layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

namespace hstcad::report {

namespace {

/// Relative slack when deciding whether min/step is a whole number.
constexpr double whole_eps = 1e-9;
/// Distance between samples along a line (limit lines, long series segments) [mm].
constexpr double sample_mm = 2.0;
/// At most this many samples along one series segment.
constexpr int max_segment_samples = 500;
/// Between the axis and its tick labels [mm].
constexpr double tick_gap_mm = 1.0;
/// Between the tick labels and the axis title, and between the title and the area [mm].
constexpr double title_gap_mm = 0.8;

double pow10i(int k) {
  return std::pow(10.0, static_cast<double>(k));
}

/// idx × mant × 10^k as exactly as doubles allow (an integer divided by an exact power of ten
/// rounds once, where idx × 0.1 would round twice); never -0.
double tick_value(double idx, int mant, int k) {
  const double n = idx * mant;
  const double v = k >= 0 ? n * pow10i(k) : n / pow10i(-k);
  return v == 0 ? 0.0 : v;
}

/// Ticks without labels, and the exponent k of step = mant × 10^k.
struct raw_ticks {
  ticks t;
  int k = 0;
};

std::optional<raw_ticks> try_ticks(double min, double max, int max_ticks) {
  const double range = max - min;
  if (!(range > 0) || !std::isfinite(range)) return std::nullopt;
  const double target = range / (max_ticks - 1);
  if (!(target > 0) || !std::isfinite(target)) return std::nullopt;
  const double lg = std::floor(std::log10(target));
  if (!std::isfinite(lg)) return std::nullopt;
  // One decade below the average spacing: the first candidate always gives too many ticks.
  int k = static_cast<int>(std::clamp(lg, -330.0, 310.0)) - 1;
  constexpr std::array<int, 3> mants{1, 2, 5};
  for (int decade = 0; decade < 40; ++decade, ++k) {
    for (int mant : mants) {
      const double step = k >= 0 ? mant * pow10i(k) : mant / pow10i(-k);
      if (!(step > 0) || !std::isfinite(step)) continue;
      const double lo_i = std::floor(min / step + whole_eps);
      double hi_i = std::ceil(max / step - whole_eps);
      if (!std::isfinite(lo_i) || !std::isfinite(hi_i)) continue;
      if (hi_i < lo_i + 1) hi_i = lo_i + 1;
      const double n = hi_i - lo_i + 1;
      if (n > max_ticks) continue;
      raw_ticks r;
      r.k = k;
      r.t.step = step;
      const int count = static_cast<int>(n);
      r.t.values.reserve(static_cast<std::size_t>(count));
      for (int i = 0; i < count; ++i) {
        const double v = tick_value(lo_i + i, mant, k);
        if (!std::isfinite(v)) return std::nullopt;
        r.t.values.push_back(v);
      }
      r.t.lo = r.t.values.front();
      r.t.hi = r.t.values.back();
      if (!(r.t.hi > r.t.lo)) return std::nullopt;
      return r;
    }
  }
  return std::nullopt;
}

/// "1.500" → "1.5", "2.0" → "2", "-0" → "0".
std::string tidy_number(std::string s) {
  if (s.find('.') != std::string::npos && s.find_first_of("eE") == std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s.size() > 1 && s.front() == '-' && s.find_first_not_of("0.", 1) == std::string::npos) s.erase(0, 1);
  return s;
}

std::string_view prefix_name(int e3) {
  switch (e3) {
    case -4:
      return "p";
    case -3:
      return "n";
    case -2:
      return "\u00b5";
    case -1:
      return "m";
    case 1:
      return "k";
    case 2:
      return "M";
    case 3:
      return "G";
    default:
      return "";
  }
}

/// Chooses the prefix and writes the labels.
void label(raw_ticks& r, const std::string& unit) {
  ticks& t = r.t;
  int e3 = 0;
  const double largest = std::max(std::abs(t.lo), std::abs(t.hi));
  if (takes_prefix(unit) && largest > 0 && std::isfinite(largest)) {
    e3 = static_cast<int>(std::clamp(std::floor(std::log10(largest) / 3), -4.0, 3.0));
    // log10 of a value like 0.001 may land just beside the integer: settle on [1, 1000).
    while (e3 < 3 && largest / pow10i(3 * e3) >= 1000 * (1 - 1e-12)) ++e3;
    while (e3 > -4 && largest / pow10i(3 * e3) < 1 - 1e-12) --e3;
    // Times read in seconds up to hours: no "ks" (a 1000 s run shows 0 … 1000 s).
    if (unit == "s") e3 = std::min(e3, 0);
  }
  t.scale = pow10i(3 * e3);
  t.prefix = std::string(prefix_name(e3));

  std::vector<double> shown;
  shown.reserve(t.values.size());
  bool long_labels = false;
  double shown_max = 0;
  for (double v : t.values) {
    double s = e3 >= 0 ? v / t.scale : v * pow10i(-3 * e3);
    if (s == 0) s = 0.0;
    const double a = std::abs(s);
    if (a != 0 && (a >= 1e6 || a < 1e-3)) long_labels = true;
    shown_max = std::max(shown_max, a);
    shown.push_back(s);
  }

  t.labels.clear();
  t.labels.reserve(shown.size());
  const int step_exp = r.k - 3 * e3;  // the shown step is mant × 10^step_exp
  if (long_labels) {
    const int msd = shown_max > 0 ? static_cast<int>(std::floor(std::log10(shown_max))) : 0;
    const int precision = std::clamp(msd - step_exp + 1, 1, 17);
    for (double s : shown) t.labels.push_back(tidy_number(fmt::format("{:.{}g}", s, precision)));
  } else {
    const int decimals = std::clamp(-step_exp, 0, 20);
    for (double s : shown) t.labels.push_back(tidy_number(fmt::format("{:.{}f}", s, decimals)));
  }
}

/// The data extent along one axis, finite values only.
struct extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

std::optional<double> finite_or_none(const std::optional<double>& v) {
  if (v && std::isfinite(*v)) return v;
  return std::nullopt;
}

/// The range to tick on one axis: the data extent, overridden by the forced ends, padded by
/// `pad` of its width on the ends that are not forced (padding does not cross zero).
std::pair<double, double> axis_range(const extent& e, const axis& a, double pad) {
  double lo = e.empty() ? 0.0 : e.lo;
  double hi = e.empty() ? 1.0 : e.hi;
  const auto fmin = finite_or_none(a.min);
  const auto fmax = finite_or_none(a.max);
  if (fmin) lo = *fmin;
  if (fmax) hi = *fmax;
  if (lo > hi) {
    if (fmin && !fmax)
      hi = lo;
    else if (fmax && !fmin)
      lo = hi;
    else
      std::swap(lo, hi);
  }
  const double width = hi - lo;
  if (pad > 0 && width > 0 && std::isfinite(width)) {
    if (!fmin) lo = (lo >= 0 && lo - pad * width < 0) ? 0.0 : lo - pad * width;
    if (!fmax) hi = (hi <= 0 && hi + pad * width > 0) ? 0.0 : hi + pad * width;
  }
  return {lo, hi};
}

int max_ticks_for(double length_mm, double spacing_mm) {
  const double n = length_mm / spacing_mm;
  if (!(n >= 3)) return 3;
  return static_cast<int>(std::min(n, 1000.0));
}

bool finite_point(double x, double y) {
  return std::isfinite(x) && std::isfinite(y);
}

/// Walks every series of the plot on the page [mm]: `start(x, y)` at the first point of each run of
/// finite points, `segment(x0, y0, x1, y1)` for each segment after it.
template <class Start, class Segment>
void walk_series(const plot& p, const mapping& m, Start&& start, Segment&& segment) {
  for (const series& s : p.lines) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    bool have_prev = false;
    double px0 = 0, py0 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double px = finite_point(s.x[i], s.y[i]) ? m.px(s.x[i]) : NAN;
      const double py = finite_point(s.x[i], s.y[i]) ? m.py(s.y[i]) : NAN;
      if (!finite_point(px, py)) {
        have_prev = false;
        continue;
      }
      if (have_prev)
        segment(px0, py0, px, py);
      else
        start(px, py);
      px0 = px;
      py0 = py;
      have_prev = true;
    }
  }
}

/// Calls `visit(x, y)` for every point a legend would cover [mm]: the series' points, with samples
/// every sample_mm along long segments, samples along the limit lines, and the markers. A visitor,
/// not a vector: a dossier lays out some hundred plots of 4000-point series, and the points were
/// a quarter of its page faults.
template <class Visit>
void visit_obstacles(const plot& p, const mapping& m, Visit&& visit) {
  walk_series(p, m, visit, [&](double px0, double py0, double px, double py) {
    // Page millimetres of finite points: no overflow for hypot to guard against, and the square
    // root only for segments long enough to sample.
    const double d2 = (px - px0) * (px - px0) + (py - py0) * (py - py0);
    if (d2 > sample_mm * sample_mm && std::isfinite(d2)) {
      const double d = std::sqrt(d2);
      const int steps = std::min(max_segment_samples, static_cast<int>(std::ceil(d / sample_mm)));
      for (int j = 1; j < steps; ++j) {
        const double f = static_cast<double>(j) / steps;
        visit(px0 + f * (px - px0), py0 + f * (py - py0));
      }
    }
    visit(px, py);
  });
  const box& a = m.area;
  for (const limit_line& l : p.limits) {
    if (!std::isfinite(l.y)) continue;
    const double py = m.py(l.y);
    if (py < a.y || py > a.y + a.h) continue;
    const int n = std::max(2, static_cast<int>(std::ceil(a.w / sample_mm)) + 1);
    for (int j = 0; j < n; ++j) visit(a.x + a.w * j / (n - 1), py);
  }
  for (const marker& mk : p.markers)
    if (finite_point(mk.x, mk.y)) visit(m.px(mk.x), m.py(mk.y));
}

/// How many of the plot's obstacle points (visit_obstacles) fall in each of the boxes.
template <std::size_t N>
std::array<std::size_t, N> count_inside(const plot& p, const mapping& m, const std::array<box, N>& boxes) {
  std::array<std::size_t, N> n{};
  visit_obstacles(p, m, [&](double x, double y) {
    for (std::size_t k = 0; k < N; ++k)
      if (boxes[k].contains(x, y)) ++n[k];
  });
  return n;
}

bool within(const box& outer, const box& b) {
  constexpr double tol = 1e-9;
  return b.x >= outer.x - tol && b.y >= outer.y - tol && b.x + b.w <= outer.x + outer.w + tol &&
         b.y + b.h <= outer.y + outer.h + tol;
}

box clamp_into(const box& outer, box b) {
  b.x = b.w >= outer.w ? outer.x : std::clamp(b.x, outer.x, outer.x + outer.w - b.w);
  b.y = b.h >= outer.h ? outer.y : std::clamp(b.y, outer.y, outer.y + outer.h - b.h);
  return b;
}

/// Rough width of a label when the renderer did not measure it.
double estimated_width(const std::string& text, double text_h) {
  std::size_t code_points = 0;
  for (unsigned char c : text)
    if ((c & 0xC0) != 0x80) ++code_points;
  return 0.55 * text_h * static_cast<double>(code_points);
}

double label_width(const std::vector<double>& measured, std::size_t i, const std::string& text, double h) {
  return i < measured.size() && std::isfinite(measured[i]) ? std::max(0.0, measured[i])
                                                           : estimated_width(text, h);
}

/// Which cells of the plot area the traces, the limit lines and the markers pass through: every
/// segment is walked in steps shorter than a cell, so that no line slips between two samples. The
/// labels are placed off the traces with it (issue 22: "peak" labels sat on the curves).
class occupancy {
 public:
  static constexpr double cell_mm = 0.5;

  occupancy(const plot& p, const mapping& m) : a_(m.area) {
    nx_ = std::max(1, static_cast<int>(std::ceil(a_.w / cell_mm)));
    ny_ = std::max(1, static_cast<int>(std::ceil(a_.h / cell_mm)));
    cells_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), 0);
    walk_series(
        p, m, [&](double x, double y) { mark(x, y); },
        [&](double x0, double y0, double x1, double y1) { segment(x0, y0, x1, y1); });
    for (const limit_line& l : p.limits)
      if (std::isfinite(l.y)) segment(a_.x, m.py(l.y), a_.x + a_.w, m.py(l.y));
    for (const marker& mk : p.markers)
      if (finite_point(mk.x, mk.y)) mark(m.px(mk.x), m.py(mk.y));
  }

  /// How many occupied cells the box covers.
  std::size_t count(const box& b) const {
    const int i0 = std::max(0, col(b.x)), i1 = std::min(nx_ - 1, col(b.x + b.w));
    const int j0 = std::max(0, row(b.y)), j1 = std::min(ny_ - 1, row(b.y + b.h));
    std::size_t n = 0;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) n += cells_[index(i, j)];
    return n;
  }

 private:
  int col(double x) const { return static_cast<int>(std::floor((x - a_.x) / cell_mm)); }
  int row(double y) const { return static_cast<int>(std::floor((y - a_.y) / cell_mm)); }
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i);
  }
  void mark(double x, double y) {
    const int i = col(x), j = row(y);
    if (i >= 0 && i < nx_ && j >= 0 && j < ny_) cells_[index(i, j)] = 1;
  }
  void segment(double x0, double y0, double x1, double y1) {
    // Clipped to the area first, so that a line far off the scale costs nothing.
    const double d = std::hypot(x1 - x0, y1 - y0);
    if (!std::isfinite(d)) return;
    const double lo_x = a_.x - cell_mm, hi_x = a_.x + a_.w + cell_mm;
    const double lo_y = a_.y - cell_mm, hi_y = a_.y + a_.h + cell_mm;
    if ((x0 < lo_x && x1 < lo_x) || (x0 > hi_x && x1 > hi_x) || (y0 < lo_y && y1 < lo_y) ||
        (y0 > hi_y && y1 > hi_y)) {
      mark(x1, y1);
      return;
    }
    const int steps = std::min(20000, static_cast<int>(std::ceil(d / (0.5 * cell_mm))));
    for (int k = 1; k <= steps; ++k) {
      const double f = static_cast<double>(k) / steps;
      mark(x0 + f * (x1 - x0), y0 + f * (y1 - y0));
    }
    mark(x0, y0);
  }

  box a_;
  int nx_ = 1, ny_ = 1;
  std::vector<unsigned char> cells_;
};

/// Places every annotation of the plot with one collision check: limit labels first (they name
/// what a dashed line is), then span labels, then marker labels. Each takes, of its candidate
/// boxes that lie inside the area and overlap neither the legend nor a label placed before it,
/// the first that no trace, limit line or marker passes through, else the one that covers the
/// fewest of them; one that finds no candidate is dropped.
void place_labels(const plot& p, const plot_text_metrics& tm, plot_geometry& g) {
  const box& area = g.area;
  const bool has_legend = g.legend.w > 0 && g.legend.h > 0;
  const double h = tm.text_h;
  const double gap = 1.2;
  const occupancy traces(p, g.map);
  std::vector<box> placed;
  const auto fits = [&](const box& b) {
    if (!within(area, b)) return false;
    if (has_legend && b.overlaps(g.legend)) return false;
    for (const box& o : placed)
      if (b.overlaps(o)) return false;
    return true;
  };
  const auto take = [&](const std::vector<box>& cands, const std::string& text,
                        std::vector<plot_geometry::label_at>& to) {
    const box* best = nullptr;
    std::size_t best_n = std::numeric_limits<std::size_t>::max();
    for (const box& b : cands) {
      if (!fits(b)) continue;
      const std::size_t n = traces.count(b);
      if (n < best_n) {
        best = &b;
        best_n = n;
      }
      if (n == 0) break;
    }
    if (!best) return;
    placed.push_back(*best);
    to.push_back({best->x, best->y, text});
  };
  g.marker_labels.clear();
  g.limit_labels.clear();
  g.span_labels.clear();

  // Limit labels: just above the line at the right end, else below it, else at the left end, then
  // along the line; the first clear of the traces.
  for (std::size_t i = 0; i < p.limits.size(); ++i) {
    const limit_line& l = p.limits[i];
    if (l.label.empty() || !std::isfinite(l.y)) continue;
    const double Y = g.map.py(l.y);
    if (!std::isfinite(Y) || Y < area.y - 1e-9 || Y > area.y + area.h + 1e-9) continue;
    const double w = label_width(tm.limit_label_w, i, l.label, h);
    const double rx = area.x + area.w - 1.0 - w, lx = area.x + 9.0;
    std::vector<box> cands{box{rx, Y - 0.3 - h, w, h}, box{rx, Y + 0.3, w, h}, box{lx, Y - 0.3 - h, w, h},
                           box{lx, Y + 0.3, w, h}};
    for (const double f : {0.75, 0.5, 0.25}) {
      const double x = lx + f * (rx - lx);
      cands.push_back(box{x, Y - 0.3 - h, w, h});
      cands.push_back(box{x, Y + 0.3, w, h});
    }
    take(cands, l.label, g.limit_labels);
  }
  // Span labels: at the top or the bottom of the area, just right of where the span starts.
  for (std::size_t i = 0; i < p.spans.size(); ++i) {
    const span& sp = p.spans[i];
    if (sp.label.empty() || !std::isfinite(sp.x0)) continue;
    const double w = label_width(tm.span_label_w, i, sp.label, h);
    const double X = std::clamp(g.map.px(sp.x0), area.x, area.x + area.w);
    take({box{X + 0.8, area.y + 0.8, w, h}, box{X + 0.8, area.y + area.h - 0.8 - h, w, h},
          box{X - 0.8 - w, area.y + 0.8, w, h}, box{X - 0.8 - w, area.y + area.h - 0.8 - h, w, h}},
         sp.label, g.span_labels);
  }
  // Marker labels: right-above, left-above, right-below, left-below, each also one line further
  // off (a steep trace through the marker covers the near boxes); then the same pushed into the
  // area; then those moved clear of the legend.
  for (std::size_t i = 0; i < p.markers.size(); ++i) {
    const marker& mk = p.markers[i];
    if (mk.label.empty() || !finite_point(mk.x, mk.y)) continue;
    const double w = label_width(tm.marker_label_w, i, mk.label, h);
    const double mx = g.map.px(mk.x), my = g.map.py(mk.y);
    if (!std::isfinite(mx) || !std::isfinite(my)) continue;
    const double far = gap + h;
    const std::array<box, 8> raw{box{mx + gap, my - gap - h, w, h}, box{mx - gap - w, my - gap - h, w, h},
                                 box{mx + gap, my + gap, w, h},     box{mx - gap - w, my + gap, w, h},
                                 box{mx + gap, my - far - h, w, h}, box{mx - gap - w, my - far - h, w, h},
                                 box{mx + gap, my + far, w, h},     box{mx - gap - w, my + far, w, h}};
    std::vector<box> cands(raw.begin(), raw.end());
    for (const box& b : raw) cands.push_back(clamp_into(area, b));
    if (has_legend) {
      const box& L = g.legend;
      for (const box& b : raw) {
        box c = clamp_into(area, b);
        for (box v : {box{c.x, L.y + L.h + 0.5, w, h}, box{c.x, L.y - h - 0.5, w, h},
                      box{L.x - w - 0.5, c.y, w, h}, box{L.x + L.w + 0.5, c.y, w, h}})
          cands.push_back(clamp_into(area, v));
      }
    }
    take(cands, mk.label, g.marker_labels);
  }
}

/// Width of `text` from the renderer's measurer, else estimated.
double text_width(const plot_text_metrics& tm, std::string_view text, bool bold) {
  return tm.width ? tm.width(text, bold) : estimated_width(std::string(text), bold ? tm.title_h : tm.text_h);
}

/// Places the ticks, the limit lines and markers in view, the tick labels, the axis titles, the
/// title and the legend entries: everything of the plot but the data and the annotations
/// place_labels puts.
void place_axis_text(const plot& p, const plot_text_metrics& tm, plot_geometry& g) {
  const box& a = g.area;
  const mapping& m = g.map;
  const double th = tm.text_h;
  const double right = a.x + a.w, bottom = a.y + a.h;
  const double eps = 1e-6 * std::max(a.w, a.h);
  const auto in_x = [&](double X) { return X >= a.x - eps && X <= right + eps; };
  const auto in_y = [&](double Y) { return Y >= a.y - eps && Y <= bottom + eps; };

  for (double v : m.x.values)
    if (const double X = m.px(v); in_x(X)) g.x_tick_at.push_back(X);
  for (double v : m.y.values)
    if (const double Y = m.py(v); in_y(Y)) g.y_tick_at.push_back(Y);
  for (const limit_line& l : p.limits)
    if (const double Y = m.py(l.y); std::isfinite(Y) && in_y(Y)) g.limit_y.push_back(Y);
  for (std::size_t i = 0; i < p.markers.size(); ++i) {
    const double X = m.px(p.markers[i].x), Y = m.py(p.markers[i].y);
    if (std::isfinite(X) && std::isfinite(Y) && in_x(X) && in_y(Y)) g.markers_at.push_back({i, X, Y});
  }

  for (std::size_t i = 0; i < m.x.values.size() && i < m.x.labels.size(); ++i) {
    const double X = m.px(m.x.values[i]);
    if (!in_x(X)) continue;
    const double w = text_width(tm, m.x.labels[i], false);
    g.x_tick_labels.push_back({X - w / 2, bottom + tick_gap_mm, m.x.labels[i]});
  }
  double widest_y = 0;
  for (std::size_t i = 0; i < m.y.values.size() && i < m.y.labels.size(); ++i) {
    const double Y = m.py(m.y.values[i]);
    if (!in_y(Y)) continue;
    const double w = text_width(tm, m.y.labels[i], false);
    widest_y = std::max(widest_y, w);
    g.y_tick_labels.push_back({a.x - tick_gap_mm - w, Y - th / 2, m.y.labels[i]});
  }

  // Axis titles: x centred under its tick labels, y turned, left of its tick labels.
  if (std::string xt = axis_title(p.x, m.x); !xt.empty()) {
    const double w = text_width(tm, xt, false);
    g.x_title = {a.x + (a.w - w) / 2, bottom + tick_gap_mm + th + title_gap_mm, std::move(xt)};
  }
  if (std::string yt = axis_title(p.y, m.y); !yt.empty()) {
    const double w = text_width(tm, yt, false);
    const double left = std::max(g.frame.x, a.x - tick_gap_mm - widest_y - title_gap_mm - th);
    g.y_title = {left, a.y + a.h / 2, -w / 2, std::move(yt)};
  }
  // Title above the area.
  if (!p.title.empty()) {
    const double w = text_width(tm, p.title, true);
    const double top = std::max(g.frame.y, a.y - title_gap_mm - tm.title_h);
    g.title = {a.x + (a.w - w) / 2, top, p.title};
  }

  // Legend entries in a grid of as many rows as the box holds, filled column by column.
  const box& L = g.legend;
  if (!(L.w > 0) || !(L.h > 0)) return;
  std::vector<std::size_t> entries;
  for (std::size_t i = 0; i < p.lines.size(); ++i)
    if (!p.lines[i].label.empty()) entries.push_back(i);
  if (entries.empty()) return;
  const double entry_h = tm.legend_entry_h;
  const std::size_t n = entries.size();
  const std::size_t rows = std::clamp<std::size_t>(static_cast<std::size_t>((L.h + 1e-6) / entry_h), 1, n);
  const std::size_t cols = (n + rows - 1) / rows;
  const double col_w = L.w / static_cast<double>(cols);
  const double top = L.y + (L.h - static_cast<double>(rows) * entry_h) / 2;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t column = i / rows;  // entries fill the columns top to bottom
    const double x0 = L.x + static_cast<double>(column) * col_w + legend_pad_mm;
    const double yc = top + (static_cast<double>(i % rows) + 0.5) * entry_h;
    g.legend_entries.push_back(
        {entries[i],
         x0,
         x0 + legend_swatch_mm,
         yc,
         {x0 + legend_swatch_mm + legend_gap_mm, yc - th / 2, p.lines[entries[i]].label}});
  }
}

}  // namespace

ticks stepped_ticks(double min, double max, double step, int max_ticks) {
  if (!(step > 0) || !std::isfinite(step) || !std::isfinite(min) || !std::isfinite(max) || !(max > min))
    return nice_ticks(min, max, max_ticks, "");
  // The smallest multiple 1, 2, 4, 8, … of the step that fits.
  double s = step;
  for (int i = 0;
       i < 40 && (std::floor(max / s + whole_eps) - std::ceil(min / s - whole_eps) + 1) > max_ticks; ++i)
    s *= 2;
  ticks t;
  t.step = s;
  const double lo_i = std::floor(min / s + whole_eps),
               hi_i = std::max(std::ceil(max / s - whole_eps), lo_i + 1);
  for (double i = lo_i; i <= hi_i; ++i) {
    const double v = i * s == 0 ? 0.0 : i * s;
    t.values.push_back(v);
    t.labels.push_back(tidy_number(fmt::format("{:.6g}", v)));
  }
  t.lo = t.values.front();
  t.hi = t.values.back();
  return t;
}

ticks log_ticks(double min, double max) {
  ticks t;
  t.log = true;
  if (!(min > 0) || !(max > 0) || !std::isfinite(min) || !std::isfinite(max)) min = 1, max = 10;
  if (min > max) std::swap(min, max);
  int k0 = static_cast<int>(std::floor(std::log10(min) + 1e-9)),
      k1 = static_cast<int>(std::ceil(std::log10(max) - 1e-9));
  k0 = std::clamp(k0, -300, 300);
  k1 = std::clamp(k1, -300, 300);
  if (k1 <= k0) k1 = k0 + 1;
  t.lo = pow10i(k0);
  t.hi = pow10i(k1);
  // The axis ends where the data end, not at the next decade, when at least one decade lies
  // inside them to tick: a response computed to 296 rad/s is not drawn to 1000.
  const int in0 = static_cast<int>(std::ceil(std::log10(min) - 1e-9)),
            in1 = static_cast<int>(std::floor(std::log10(max) + 1e-9));
  if (in1 >= in0 && std::clamp(in0, -300, 300) == in0 && std::clamp(in1, -300, 300) == in1 && max > min) {
    t.lo = min;
    t.hi = max;
    k0 = in0;
    k1 = in1;
  }
  t.step = 10;
  const int every = (k1 - k0 + 11) / 12;  // at most about 12 labelled decades
  for (int k = k0; k <= k1; k += std::max(1, every)) {
    t.values.push_back(pow10i(k));
    t.labels.push_back(k >= -3 && k <= 3 ? tidy_number(fmt::format("{:.{}f}", pow10i(k), std::max(0, -k)))
                                         : fmt::format("1e{}", k));
  }
  return t;
}

bool takes_prefix(const std::string& unit) {
  static constexpr std::array<std::string_view, 10> prefixable{"s", "m", "Pa", "N",    "N*m",
                                                               "W", "J", "A",  "m3/s", "m/s"};
  return std::find(prefixable.begin(), prefixable.end(), unit) != prefixable.end();
}

ticks nice_ticks(double min, double max, int max_ticks, const std::string& unit) {
  // At least 2; at most a number a renderer could use (and memory could hold).
  max_ticks = std::clamp(max_ticks, 2, 10000);
  if (!std::isfinite(min) || !std::isfinite(max)) {
    min = 0;
    max = 1;
  }
  if (min > max) std::swap(min, max);
  // A range too narrow for doubles to tick (or empty) is widened around its centre.
  if (max - min <= 1e-12 * std::max(std::abs(min), std::abs(max))) {
    const double c = min / 2 + max / 2;
    if (c == 0) {
      min = 0;
      max = 1;
    } else {
      const double mag = pow10i(static_cast<int>(std::floor(std::log10(std::abs(c)))));
      min = c - mag;
      max = c + mag;
    }
  }
  std::optional<raw_ticks> r = try_ticks(min, max, max_ticks);
  if (!r) r = try_ticks(0, 1, max_ticks);
  label(*r, unit);
  return r->t;
}

std::string axis_title(const axis& a, const ticks& t) {
  if (a.unit.empty() || a.unit == "-") return a.label;
  const std::string u = "[" + t.prefix + a.unit + "]";
  return a.label.empty() ? u : a.label + " " + u;
}

std::size_t points_inside(const plot& p, const mapping& m, const box& b) {
  std::size_t n = 0;
  for (const series& s : p.lines) {
    const std::size_t k = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < k; ++i)
      if (finite_point(s.x[i], s.y[i]) && b.contains(m.px(s.x[i]), m.py(s.y[i]))) ++n;
  }
  return n;
}

plot_geometry lay_out_plot(const plot& p, const box& frame, const plot_text_metrics& tm) {
  plot_geometry g;
  g.frame = frame;
  const double th = tm.text_h;

  // Without a title, half a line on top keeps the topmost y tick label inside the frame.
  const double top = frame.y + (p.title.empty() ? th / 2 : th + 1.5);
  const double left = frame.x + tm.tick_label_w + 2 + th + 1.5;
  const double bottom = frame.y + frame.h - (2 * th + 3);
  const double right = frame.x + frame.w - 3;
  g.area = box{left, top, std::max(1.0, right - left), std::max(1.0, bottom - top)};

  extent ex, ey;
  // A log axis takes only positive values.
  const auto usable = [&](double x, double y) {
    return finite_point(x, y) && (!p.x.log || x > 0) && (!p.y.log || y > 0);
  };
  for (const series& s : p.lines) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!usable(s.x[i], s.y[i])) continue;
      ex.add(s.x[i]);
      ey.add(s.y[i]);
    }
  }
  for (const limit_line& l : p.limits)
    if (!p.y.log || l.y > 0) ey.add(l.y);
  for (const marker& mk : p.markers) {
    if (!usable(mk.x, mk.y)) continue;
    ex.add(mk.x);
    ey.add(mk.y);
  }
  // Plain names, not structured bindings: the lambda below captures them (clang 14 cannot).
  const auto xr = axis_range(ex, p.x, 0.0), yr = axis_range(ey, p.y, p.y.log ? 0.0 : 0.05);
  const double xlo = xr.first, xhi = xr.second, ylo = yr.first, yhi = yr.second;

  auto remap = [&] {
    g.map.area = g.area;
    g.map.x = p.x.log ? log_ticks(xlo, xhi) : nice_ticks(xlo, xhi, max_ticks_for(g.area.w, 18), p.x.unit);
    g.map.y = p.y.log    ? log_ticks(ylo, yhi)
              : p.y.step ? stepped_ticks(ylo, yhi, *p.y.step, max_ticks_for(g.area.h, 12))
                         : nice_ticks(ylo, yhi, max_ticks_for(g.area.h, 12), p.y.unit);
  };
  remap();

  const auto entries =
      std::count_if(p.lines.begin(), p.lines.end(), [](const series& s) { return !s.label.empty(); });
  if (entries > 0) {
    const double lw = tm.legend_w;
    const double lh = static_cast<double>(entries) * tm.legend_entry_h + 2;
    const box& a = g.area;
    const double inset = 2;
    const double lx = a.x + inset, rx = a.x + a.w - inset - lw, cx = a.x + (a.w - lw) / 2;
    const double ty = a.y + inset, by = a.y + a.h - inset - lh;
    const std::array<box, 6> cands{box{rx, ty, lw, lh}, box{lx, ty, lw, lh}, box{rx, by, lw, lh},
                                   box{lx, by, lw, lh}, box{cx, ty, lw, lh}, box{cx, by, lw, lh}};
    const auto counts = count_inside(p, g.map, cands);
    std::size_t best_n = std::numeric_limits<std::size_t>::max();
    for (std::size_t k = 0; k < cands.size(); ++k)
      if (counts[k] < best_n) {
        best_n = counts[k];
        g.legend = cands[k];
      }
    if (best_n > 0) {
      g.legend_outside = true;
      if (lh + 2 > 0.25 * g.area.h) {
        // A tall legend below a short plot would take most of its height: beside it, the area
        // gives up width instead.
        g.area.w = std::max(1.0, g.area.w - (lw + 3));
        remap();
        g.legend = box{g.area.x + g.area.w + 3, g.area.y, lw, lh};
      } else {
        g.area.h = std::max(1.0, g.area.h - (lh + 2));
        remap();
        const double legend_x = std::max(frame.x, g.area.x + (g.area.w - lw) / 2);
        g.legend = box{legend_x, g.area.y + g.area.h + 2 * th + 3 + 2, lw, lh};
      }
    }
  }

  place_labels(p, tm, g);
  place_axis_text(p, tm, g);
  return g;
}

std::vector<std::size_t> decimate_minmax(const std::vector<double>& y, std::size_t buckets) {
  const std::size_t n = y.size();
  std::vector<std::size_t> out;
  if (buckets == 0 || n <= 2 * buckets + 2) {
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = i;
    return out;
  }
  out.reserve(2 * buckets + 2);
  out.push_back(0);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = 1 + b * (n - 2) / buckets, hi = 1 + (b + 1) * (n - 2) / buckets;  // [lo, hi)
    if (lo >= hi) continue;
    std::size_t imin = lo, imax = lo;
    for (std::size_t i = lo; i < hi; ++i) {
      if (y[i] < y[imin]) imin = i;
      if (y[i] > y[imax]) imax = i;
    }
    out.push_back(std::min(imin, imax));
    if (imin != imax) out.push_back(std::max(imin, imax));
  }
  out.push_back(n - 1);
  return out;
}

std::vector<std::size_t> simplify_polyline(const std::vector<point>& pts, double tol) {
  const std::size_t n = pts.size();
  if (n <= 2) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  std::vector<char> keep(n, 0);
  keep[0] = keep[n - 1] = 1;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
  const double tol2 = tol * tol;
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    const double dx = pts[b].x - pts[a].x, dy = pts[b].y - pts[a].y, len2 = dx * dx + dy * dy;
    double worst = -1;
    std::size_t at = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const double ex = pts[i].x - pts[a].x, ey = pts[i].y - pts[a].y;
      // Squared distance to the segment a–b (to the end point where the foot falls outside).
      double d2;
      if (len2 == 0) {
        d2 = ex * ex + ey * ey;
      } else {
        const double t = std::clamp((ex * dx + ey * dy) / len2, 0.0, 1.0);
        const double fx = ex - t * dx, fy = ey - t * dy;
        d2 = fx * fx + fy * fy;
      }
      if (d2 > worst) {
        worst = d2;
        at = i;
      }
    }
    if (worst > tol2) {
      keep[at] = 1;
      stack.emplace_back(a, at);
      stack.emplace_back(at, b);
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(i);
  return out;
}

}  // namespace hstcad::report
