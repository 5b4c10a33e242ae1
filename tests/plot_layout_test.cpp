// Tests of the plot geometry: nice ticks, prefixes, the data area, legend and marker labels.
// Expected values are worked out by hand in the comments next to them.
#include "report/plot_layout.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace hstcad::report;
using Catch::Matchers::Equals;

namespace {

using strings = std::vector<std::string>;

/// Checks the invariants every tick set has: a 1-2-5 step, lo/hi multiples of it covering
/// [min, max], evenly spaced values from lo to hi, one label per value, no "-0".
void check_invariants(const ticks& t, double min, double max, int max_ticks) {
  REQUIRE(t.values.size() >= 2);
  REQUIRE(t.values.size() <= static_cast<std::size_t>(max_ticks));
  REQUIRE(t.labels.size() == t.values.size());
  CHECK(t.values.front() == t.lo);
  CHECK(t.values.back() == t.hi);
  const double slack = 1e-9 * t.step;
  CHECK(t.lo <= min + slack);
  CHECK(t.hi >= max - slack);
  const double e = std::floor(std::log10(t.step) + 1e-9);
  const double mant = t.step / std::pow(10.0, e);
  CHECK((std::abs(mant - 1) < 1e-9 || std::abs(mant - 2) < 1e-9 || std::abs(mant - 5) < 1e-9));
  for (std::size_t i = 1; i < t.values.size(); ++i)
    CHECK(t.values[i] - t.values[i - 1] == Approx(t.step).epsilon(1e-9));
  CHECK(std::abs(std::remainder(t.lo, t.step)) <= 1e-9 * t.step);
  for (const std::string& l : t.labels) {
    CHECK(l != "-0");
    CHECK((l.rfind("-0", 0) != 0 || l.find_first_not_of("-0.") != std::string::npos));
  }
}

/// The 160 mm × 80 mm frame with default metrics: no title, so the area starts half a line
/// (1.6 mm) down; left = 10 + 2 + 3.2 + 1.5 = 16.7; bottom = 80 − (2·3.2 + 3) = 70.6;
/// right = 160 − 3 = 157. Area: x 16.7, y 1.6, w 140.3, h 69.
const box frame160{0, 0, 160, 80};

series line(std::string label, std::vector<double> x, std::vector<double> y) {
  series s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  return s;
}

/// A grid of points from (x0, y0) to (x1, y1) in steps of d, as one series.
series grid(std::string label, double x0, double x1, double y0, double y1, double d) {
  series s;
  s.label = std::move(label);
  for (double y = y0; y <= y1 + 1e-9; y += d)
    for (double x = x0; x <= x1 + 1e-9; x += d) {
      s.x.push_back(x);
      s.y.push_back(y);
    }
  return s;
}

/// A plot over x in [0, 10] with the y axis forced to [0, 10], so that the mapping is known:
/// x ticks at most 140.3/18 = 7 → step 2, [0, 10]; y forced [0, 10], at most 69/12 = 5 ticks →
/// step 5, [0, 10].
plot square_plot() {
  plot p;
  p.x = {"time", "s", {}, {}};
  p.y = {"pressure", "bar", 0.0, 10.0};
  return p;
}

bool within(const box& outer, const box& b) {
  return b.x >= outer.x - 1e-9 && b.y >= outer.y - 1e-9 && b.x + b.w <= outer.x + outer.w + 1e-9 &&
         b.y + b.h <= outer.y + outer.h + 1e-9;
}

}  // namespace

TEST_CASE("Ticks for [0, 1] with at most 6 ticks step by 0.2, the 1-2-5 step that fits") {
  // 0.1 would give 11 ticks; 0.2 gives 0, 0.2, …, 1: six.
  const ticks t = nice_ticks(0, 1, 6, "");
  check_invariants(t, 0, 1, 6);
  CHECK(t.step == Approx(0.2));
  CHECK(t.lo == 0);
  CHECK(t.hi == 1);
  CHECK_THAT(t.labels, Equals(strings{"0", "0.2", "0.4", "0.6", "0.8", "1"}));
}

TEST_CASE("Ticks for [0, 3] s with at most 7 ticks step by 0.5 with no prefix") {
  // 0.2 would give 16 ticks; 0.5 gives 7. Largest tick 3 lies in [1, 1000): no prefix.
  const ticks t = nice_ticks(0, 3, 7, "s");
  check_invariants(t, 0, 3, 7);
  CHECK(t.step == Approx(0.5));
  CHECK(t.scale == 1);
  CHECK(t.prefix.empty());
  CHECK_THAT(t.labels, Equals(strings{"0", "0.5", "1", "1.5", "2", "2.5", "3"}));
}

TEST_CASE("Ticks for [-0.03, 0.12] take the smallest step that fits the tick budget") {
  // Step 0.02: lo = floor(-1.5)·0.02 = -0.04, hi = 0.12 → 9 ticks.
  const ticks nine = nice_ticks(-0.03, 0.12, 9, "");
  check_invariants(nine, -0.03, 0.12, 9);
  CHECK(nine.step == Approx(0.02));
  CHECK(nine.lo == Approx(-0.04));
  CHECK(nine.hi == Approx(0.12));
  CHECK_THAT(nine.labels,
             Equals(strings{"-0.04", "-0.02", "0", "0.02", "0.04", "0.06", "0.08", "0.1", "0.12"}));
  // With 8 allowed, 0.02 is one too many: step 0.05, [-0.05, 0.15], 5 ticks.
  const ticks eight = nice_ticks(-0.03, 0.12, 8, "");
  check_invariants(eight, -0.03, 0.12, 8);
  CHECK(eight.step == Approx(0.05));
  CHECK(eight.lo == Approx(-0.05));
  CHECK(eight.hi == Approx(0.15));
  CHECK_THAT(eight.labels, Equals(strings{"-0.05", "0", "0.05", "0.1", "0.15"}));
}

TEST_CASE("Ticks for [0, 0.003] s show as 0 to 3 with the prefix m") {
  // At most 4 ticks: 0.0005 gives 7, 0.001 gives 4. Largest 0.003 / 1e-3 = 3 ∈ [1, 1000).
  const ticks t = nice_ticks(0, 0.003, 4, "s");
  check_invariants(t, 0, 0.003, 4);
  CHECK(t.step == Approx(0.001));
  CHECK(t.prefix == "m");
  CHECK(t.scale == Approx(1e-3));
  CHECK_THAT(t.labels, Equals(strings{"0", "1", "2", "3"}));
}

TEST_CASE("Ticks for [0, 2.5e7] Pa show as 0 to 25 with the prefix M") {
  // At most 6 ticks: 2e6 gives 14, 5e6 gives 6. Largest 2.5e7 / 1e6 = 25.
  const ticks t = nice_ticks(0, 2.5e7, 6, "Pa");
  check_invariants(t, 0, 2.5e7, 6);
  CHECK(t.step == Approx(5e6));
  CHECK(t.prefix == "M");
  CHECK(t.scale == Approx(1e6));
  CHECK_THAT(t.labels, Equals(strings{"0", "5", "10", "15", "20", "25"}));
}

TEST_CASE("Ticks of a prefixed unit with negative values use the largest magnitude for the prefix") {
  // [-0.03, 0.12] m, 9 ticks: step 0.02 as above; largest |tick| 0.12 → mm, labels ×1000.
  const ticks t = nice_ticks(-0.03, 0.12, 9, "m");
  CHECK(t.prefix == "m");
  CHECK_THAT(t.labels, Equals(strings{"-40", "-20", "0", "20", "40", "60", "80", "100", "120"}));
}

TEST_CASE("Ticks in bar keep scale 1 whatever the magnitude") {
  // [0, 350] bar, 8 ticks: 20 gives 19, 50 gives 8.
  const ticks big = nice_ticks(0, 350, 8, "bar");
  check_invariants(big, 0, 350, 8);
  CHECK(big.scale == 1);
  CHECK(big.prefix.empty());
  CHECK_THAT(big.labels, Equals(strings{"0", "50", "100", "150", "200", "250", "300", "350"}));
  // [0, 0.003] bar, 4 ticks: step 0.001, no prefix, three decimals.
  const ticks small = nice_ticks(0, 0.003, 4, "bar");
  CHECK(small.scale == 1);
  CHECK(small.prefix.empty());
  CHECK_THAT(small.labels, Equals(strings{"0", "0.001", "0.002", "0.003"}));
}

TEST_CASE("Ticks of an unprefixed unit with huge values use compact labels") {
  // [0, 3e6] rpm, 4 ticks: step 1e6; |value| ≥ 1e6 → %g with one significant digit.
  const ticks t = nice_ticks(0, 3e6, 4, "rpm");
  check_invariants(t, 0, 3e6, 4);
  CHECK(t.scale == 1);
  CHECK_THAT(t.labels, Equals(strings{"0", "1e+06", "2e+06", "3e+06"}));
}

TEST_CASE("A degenerate range is widened around its value") {
  // [5, 5] → [4, 6] (±1, the value's magnitude); 6 ticks: 0.2 gives 11, 0.5 gives 5.
  const ticks five = nice_ticks(5, 5, 6, "bar");
  check_invariants(five, 4, 6, 6);
  CHECK(five.lo == 4);
  CHECK(five.hi == 6);
  CHECK_THAT(five.labels, Equals(strings{"4", "4.5", "5", "5.5", "6"}));
  // [0, 0] → [0, 1], as for [0, 1].
  const ticks zero = nice_ticks(0, 0, 6, "s");
  check_invariants(zero, 0, 1, 6);
  CHECK(zero.lo == 0);
  CHECK(zero.hi == 1);
  // [-0.003, -0.003] → [-0.004, -0.002].
  const ticks neg = nice_ticks(-0.003, -0.003, 6, "");
  CHECK(neg.lo <= -0.004 + 1e-12);
  CHECK(neg.hi >= -0.002 - 1e-12);
}

TEST_CASE("NaN and infinite limits give the safe default [0, 1]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [lo, hi] :
       std::vector<std::pair<double, double>>{{nan, 1}, {0, nan}, {-inf, inf}, {nan, nan}}) {
    const ticks t = nice_ticks(lo, hi, 6, "s");
    check_invariants(t, 0, 1, 6);
    CHECK(t.lo == 0);
    CHECK(t.hi == 1);
  }
  // Ranges too wide for a double fall back to [0, 1] as well rather than crash.
  const ticks huge = nice_ticks(-1.7e308, 1.7e308, 6, "Pa");
  CHECK(std::isfinite(huge.lo));
  CHECK(std::isfinite(huge.hi));
  CHECK(huge.labels.size() == huge.values.size());
  // A max_ticks below 2 is taken as 2.
  const ticks two = nice_ticks(0, 3, 0, "");
  check_invariants(two, 0, 3, 2);
}

TEST_CASE("A negative range ticks downwards from zero without -0") {
  // [-7.3, -2.1], 7 ticks: 0.5 → [-7.5, -2] is 12 ticks; 1 → [-8, -2], 7 ticks.
  const ticks t = nice_ticks(-7.3, -2.1, 7, "bar");
  check_invariants(t, -7.3, -2.1, 7);
  CHECK(t.step == 1);
  CHECK_THAT(t.labels, Equals(strings{"-8", "-7", "-6", "-5", "-4", "-3", "-2"}));
  // Reversed limits are the same range.
  const ticks r = nice_ticks(-2.1, -7.3, 7, "bar");
  CHECK_THAT(r.labels, Equals(t.labels));
}

TEST_CASE("Zero stays a tick when the range straddles it, labelled 0 and not -0") {
  // [-0.7, 1.3], 6 ticks: 0.2 gives 12; 0.5 → [-1, 1.5], 6 ticks.
  const ticks t = nice_ticks(-0.7, 1.3, 6, "");
  check_invariants(t, -0.7, 1.3, 6);
  CHECK(t.step == Approx(0.5));
  CHECK_THAT(t.labels, Equals(strings{"-1", "-0.5", "0", "0.5", "1", "1.5"}));
  REQUIRE(t.values.size() == 6);
  CHECK(t.values[2] == 0.0);
  CHECK_FALSE(std::signbit(t.values[2]));
  // The same with a prefix: [-0.0007, 0.0013] s → -1 … 1.5 ms.
  const ticks ms = nice_ticks(-0.0007, 0.0013, 6, "s");
  CHECK(ms.prefix == "m");
  CHECK_THAT(ms.labels, Equals(strings{"-1", "-0.5", "0", "0.5", "1", "1.5"}));
}

TEST_CASE("Labels never read -0, whichever side the range starts") {
  for (double lo : {-1.0, -0.3, -0.02, -1e-5, -250.0})
    for (const char* unit : {"", "s", "bar", "Pa"}) {
      const ticks t = nice_ticks(lo, -lo * 3, 7, unit);
      check_invariants(t, lo, -lo * 3, 7);
      for (const std::string& l : t.labels) CHECK(l != "-0");
    }
}

TEST_CASE("Only SI units take an engineering prefix") {
  for (const char* u : {"s", "m", "Pa", "N", "N*m", "W", "J", "A", "m3/s", "m/s"}) CHECK(takes_prefix(u));
  for (const char* u : {"bar", "rpm", "L/min", "rad/s", "%", "-", "", "deg", "cSt", "furlong"})
    CHECK_FALSE(takes_prefix(u));
}

TEST_CASE("Axis titles carry the prefixed unit in brackets, or no brackets without a unit") {
  const ticks ms = nice_ticks(0, 0.003, 4, "s");
  CHECK(axis_title(axis{"time", "s", {}, {}}, ms) == "time [ms]");
  CHECK(axis_title(axis{"pressure deviation", "bar", {}, {}}, nice_ticks(0, 3, 4, "bar")) ==
        "pressure deviation [bar]");
  CHECK(axis_title(axis{"ratio", "-", {}, {}}, ticks{}) == "ratio");
  CHECK(axis_title(axis{"ratio", "", {}, {}}, ticks{}) == "ratio");
}

TEST_CASE("The data area leaves room for the title, the tick labels and the axis titles") {
  plot p = square_plot();
  p.lines.push_back(line("", {0, 10}, {0, 10}));
  const plot_geometry g = lay_out_plot(p, frame160, {});
  CHECK(g.area.x == Approx(16.7));
  CHECK(g.area.y == Approx(1.6));
  CHECK(g.area.w == Approx(140.3));
  CHECK(g.area.h == Approx(69.0));
  CHECK(g.legend.w == 0);  // no labelled series, no legend
  CHECK_FALSE(g.legend_outside);
  // With a title the top strip is 3.2 + 1.5 = 4.7 mm.
  p.title = "Pressure";
  const plot_geometry t = lay_out_plot(p, frame160, {});
  CHECK(t.area.y == Approx(4.7));
  CHECK(t.area.h == Approx(65.9));
}

TEST_CASE("The mapping takes the data range to the area, x unpadded and y padded by 5 %") {
  plot p;
  p.x = {"time", "s", {}, {}};
  p.y = {"pressure", "bar", {}, {}};
  // x [0, 10], 7 ticks → step 2, [0, 10]. y [20, 40] padded by 1 → [19, 41]; at most 5 ticks:
  // 5 → [15, 45] is 7, 10 → [10, 50] is 5.
  p.lines.push_back(line("", {0, 10}, {20, 40}));
  const plot_geometry g = lay_out_plot(p, frame160, {});
  CHECK(g.map.x.lo == 0);
  CHECK(g.map.x.hi == 10);
  CHECK(g.map.y.lo == 10);
  CHECK(g.map.y.hi == 50);
  CHECK(g.map.px(0) == Approx(16.7));
  CHECK(g.map.px(10) == Approx(157.0));
  CHECK(g.map.py(10) == Approx(70.6));
  CHECK(g.map.py(50) == Approx(1.6));
  // Padding does not push a non-negative range below zero: [0, 10] → [0, 10.5] → [0, 15].
  plot q;
  q.lines.push_back(line("", {0, 10}, {0, 10}));
  const plot_geometry h = lay_out_plot(q, frame160, {});
  CHECK(h.map.y.lo == 0);
  CHECK(h.map.y.hi == 15);
  // Limit lines and markers widen the range: a limit at 60 → [19, 61+…] covers 60.
  p.limits.push_back({60, "relief"});
  p.markers.push_back({12, 30, "peak", 0});
  const plot_geometry k = lay_out_plot(p, frame160, {});
  CHECK(k.map.y.hi >= 60);
  CHECK(k.map.x.hi >= 12);
}

TEST_CASE("points_inside counts every mapped series point in the box, thousands included") {
  plot p = square_plot();
  series s;
  for (int i = 0; i <= 3000; ++i) {  // x = 0 … 10 in 1/300 steps, y = 5
    s.x.push_back(i / 300.0);
    s.y.push_back(5);
  }
  p.lines.push_back(s);
  const plot_geometry g = lay_out_plot(p, frame160, {});
  CHECK(points_inside(p, g.map, g.area) == 3001);
  // The left half of the area holds x ≤ 5: i = 0 … 1500.
  const box left_half{g.area.x, g.area.y, g.area.w / 2, g.area.h};
  CHECK(points_inside(p, g.map, left_half) == 1501);
  // The box above y = 5 holds none.
  CHECK(points_inside(p, g.map, box{g.area.x, g.area.y, g.area.w, 10}) == 0);
}

TEST_CASE("A free top-right corner gets the legend") {
  plot p = square_plot();
  p.lines.push_back(line("flow", {0, 10}, {5, 5}));  // a horizontal line through the middle
  const plot_geometry g = lay_out_plot(p, frame160, {});
  // Top-right: x = 16.7 + 140.3 − 2 − 30 = 125, y = 1.6 + 2 = 3.6; h = 1·3.6 + 2 = 5.6.
  CHECK(g.legend.x == Approx(125.0));
  CHECK(g.legend.y == Approx(3.6));
  CHECK(g.legend.w == Approx(30));
  CHECK(g.legend.h == Approx(5.6));
  CHECK_FALSE(g.legend_outside);
}

TEST_CASE("A series filling the top-right corner sends the legend to the free top-left corner") {
  plot p = square_plot();
  p.lines.push_back(grid("pressure", 6, 10, 6, 10, 0.1));
  p.lines.push_back(line("", {0}, {0}));  // pins the x range to [0, 10]
  const plot_geometry g = lay_out_plot(p, frame160, {});
  // The top-right box spans x 7.7 … 9.9, y 8.9 … 9.7 in data: inside the grid. Top-left
  // (x 0.1 … 2.3) is empty, so the legend sits at 16.7 + 2, 1.6 + 2.
  CHECK_FALSE(g.legend_outside);
  CHECK(g.legend.x == Approx(18.7));
  CHECK(g.legend.y == Approx(3.6));
  const box top_right{125.0, 3.6, 30, 5.6};
  CHECK(points_inside(p, g.map, top_right) > 0);
  CHECK(points_inside(p, g.map, g.legend) == 0);
}

TEST_CASE("Data in every corner puts the legend below the area, where it covers no point") {
  plot p = square_plot();
  p.lines.push_back(grid("pressure", 0, 10, 0, 10, 0.25));
  p.lines.push_back(line("flow", {0, 10}, {10, 0}));
  const plot_geometry g = lay_out_plot(p, frame160, {});
  REQUIRE(g.legend_outside);
  // Two entries: h = 2·3.6 + 2 = 9.2; the area shrinks by 11.2 to 57.8 and the legend sits
  // 2 mm below the x title strip: 1.6 + 57.8 + 9.4 + 2 = 70.8, ending at the frame's bottom (80).
  CHECK(g.area.h == Approx(57.8));
  CHECK(g.map.area.h == Approx(57.8));
  CHECK(g.legend.h == Approx(9.2));
  CHECK(g.legend.y == Approx(70.8));
  CHECK(g.legend.y + g.legend.h == Approx(80.0));
  CHECK(g.legend.x == Approx(16.7 + (140.3 - 30) / 2));
  CHECK(g.legend.y > g.area.y + g.area.h);
  CHECK(points_inside(p, g.map, g.legend) == 0);
  // The mapping follows the smaller area.
  CHECK(g.map.py(0) == Approx(1.6 + 57.8));
  CHECK(g.map.py(10) == Approx(1.6));
}

TEST_CASE("A tall legend on a short plot goes beside the area, which keeps its height") {
  plot p = square_plot();
  p.lines.push_back(grid("A uncompensated", 0, 10, 0, 10, 0.25));
  p.lines.push_back(line("A compensated", {0, 10}, {10, 0}));
  p.lines.push_back(line("B uncompensated", {0, 10}, {0, 10}));
  p.lines.push_back(line("B compensated", {0, 10}, {5, 5}));
  const box short_frame{0, 0, 160, 40};
  const plot_geometry g = lay_out_plot(p, short_frame, {});
  REQUIRE(g.legend_outside);
  // Four entries: h = 4·3.6 + 2 = 16.4 mm, more than a quarter of the 29 mm area (1.6 mm on top,
  // 9.4 mm of x ticks and title below): the legend sits right of the area, 3 mm from it, at its
  // top, and the area is 30 + 3 mm narrower than it would be.
  CHECK(g.legend.h == Approx(16.4));
  CHECK(g.area.h == Approx(40 - 1.6 - 9.4));
  CHECK(g.legend.x == Approx(g.area.x + g.area.w + 3));
  CHECK(g.legend.y == Approx(g.area.y));
  CHECK(g.legend.x + g.legend.w <= short_frame.x + short_frame.w);
  CHECK(g.map.px(10) == Approx(g.area.x + g.area.w));
  CHECK(points_inside(p, g.map, g.legend) == 0);
}

TEST_CASE("A limit line through the top corners sends the legend to the bottom-right") {
  plot p = square_plot();
  p.lines.push_back(line("flow", {0, 10}, {5, 5}));
  // y = 9.5 maps to 1.6 + 69·0.05 = 5.05 mm: inside the top boxes (3.6 … 9.2).
  p.limits.push_back({9.5, "relief"});
  const plot_geometry g = lay_out_plot(p, frame160, {});
  CHECK_FALSE(g.legend_outside);
  // Bottom-right: x 125, y = 1.6 + 69 − 2 − 5.6 = 63.
  CHECK(g.legend.x == Approx(125.0));
  CHECK(g.legend.y == Approx(63.0));
  const double ly = g.map.py(9.5);
  CHECK_FALSE((ly >= g.legend.y && ly <= g.legend.y + g.legend.h));
}

TEST_CASE("A marker label sits right-above its marker when there is room") {
  plot p = square_plot();
  p.lines.push_back(line("flow", {0, 10}, {2, 2}));
  p.markers.push_back({5, 5, "peak", 0});
  plot_text_metrics tm;
  tm.marker_label_w = {12};
  const plot_geometry g = lay_out_plot(p, frame160, tm);
  REQUIRE(g.marker_labels.size() == 1);
  // Marker at (16.7 + 70.15, 1.6 + 34.5) = (86.85, 36.1): label at (88.05, 36.1 − 1.2 − 3.2).
  CHECK(g.marker_labels[0].x == Approx(88.05));
  CHECK(g.marker_labels[0].y == Approx(31.7));
  CHECK(g.marker_labels[0].text == "peak");
}

/// Whether the segment (x0, y0)–(x1, y1) passes through the box (Liang–Barsky clipping): the
/// test's own geometry, not the layout's occupancy grid.
bool segment_hits(const box& b, double x0, double y0, double x1, double y1) {
  double t0 = 0, t1 = 1;
  const double dx = x1 - x0, dy = y1 - y0;
  const double pq[4][2] = {{-dx, x0 - b.x}, {dx, b.x + b.w - x0}, {-dy, y0 - b.y}, {dy, b.y + b.h - y0}};
  for (const auto& e : pq) {
    if (e[0] == 0) {
      if (e[1] < 0) return false;
      continue;
    }
    const double t = e[1] / e[0];
    if (e[0] < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  return true;
}

/// Whether any segment of the plot's series, mapped onto the page, passes through the box.
bool trace_hits(const plot& p, const plot_geometry& g, const box& b) {
  for (const series& s : p.lines)
    for (std::size_t i = 1; i < s.x.size(); ++i)
      if (segment_hits(b, g.map.px(s.x[i - 1]), g.map.py(s.y[i - 1]), g.map.px(s.x[i]), g.map.py(s.y[i])))
        return true;
  return false;
}

TEST_CASE("A marker label moves off a trace that runs through its first place") {
  plot p = square_plot();
  // A steep line up through the marker at (5, 5): right-above of the marker lies on it (the line
  // rises 6.9 mm a millimetre of x), and so does left-below.
  p.lines.push_back(line("rise", {4.5, 5.5}, {0, 10}));
  p.markers.push_back({5, 5, "peak", 0});
  plot_text_metrics tm;
  tm.marker_label_w = {12};
  const plot_geometry g = lay_out_plot(p, frame160, tm);
  REQUIRE(g.marker_labels.size() == 1);
  const box b{g.marker_labels[0].x, g.marker_labels[0].y, 12, tm.text_h};
  CHECK_FALSE(trace_hits(p, g, b));
  CHECK(within(g.area, b));
  // Still beside its marker (86.85, 36.1): within a label's width and two lines of it.
  CHECK(std::abs(b.x + b.w / 2 - 86.85) < 12 + 1.2);
  CHECK(std::abs(b.y + b.h / 2 - 36.1) < 2 * tm.text_h + 1.2);
}

TEST_CASE("A limit label moves along its line off a trace that lies on its first places") {
  plot p = square_plot();
  // The limit at y = 5 (page 36.1); a flat trace just above it, over x 6 … 10, and one just below
  // it over x 0 … 4: the right and left ends are taken above and below, the middle is free.
  p.lines.push_back(line("above", {6, 10}, {5.3, 5.3}));
  p.lines.push_back(line("below", {6, 10}, {4.7, 4.7}));
  p.lines.push_back(line("left above", {0, 2}, {5.3, 5.3}));
  p.lines.push_back(line("left below", {0, 2}, {4.7, 4.7}));
  p.limits.push_back({5, "rated pressure"});
  plot_text_metrics tm;
  tm.limit_label_w = {24};
  const plot_geometry g = lay_out_plot(p, frame160, tm);
  REQUIRE(g.limit_labels.size() == 1);
  const box b{g.limit_labels[0].x, g.limit_labels[0].y, 24, tm.text_h};
  CHECK_FALSE(trace_hits(p, g, b));
  // Beside its own line: the box's edge within 0.5 mm of page y 36.1.
  CHECK(std::min(std::abs(b.y + b.h - 36.1), std::abs(b.y - 36.1)) < 0.5);
}

TEST_CASE("A marker label that would cover the legend moves to the left of its marker") {
  plot p = square_plot();
  p.lines.push_back(line("flow", {0, 10}, {2, 2}));  // legend top-right: 125 … 155, 3.6 … 9.2
  // Marker (7.5, 9) → (121.925, 8.5). Right-above is x 123.125 … 135.125, y 4.1 … 7.3: on the
  // legend. Left-above, x 108.725 … 120.725, is clear.
  p.markers.push_back({7.5, 9, "max", 0});
  plot_text_metrics tm;
  tm.marker_label_w = {12};
  const plot_geometry g = lay_out_plot(p, frame160, tm);
  CHECK(g.legend.x == Approx(125.0));
  REQUIRE(g.marker_labels.size() == 1);
  CHECK(g.marker_labels[0].x == Approx(108.725));
  CHECK(g.marker_labels[0].y == Approx(4.1));
}

TEST_CASE("Marker labels stay inside the area and off the legend, even at the area's corners") {
  plot p = square_plot();
  p.lines.push_back(line("flow", {0, 10}, {2, 2}));
  // Corners and edges: every right/left/above/below choice leaves the area for some of them,
  // and the top-right one's only in-area spot (left-below) lies on the legend.
  p.markers = {{10, 10, "a", 0}, {0, 10, "b", 0}, {0, 0, "c", 0},
               {10, 0, "d", 0},  {5, 10, "e", 0}, {10, 5, "f", 0}};
  plot_text_metrics tm;
  tm.marker_label_w.assign(p.markers.size(), 12);
  const plot_geometry g = lay_out_plot(p, frame160, tm);
  REQUIRE(g.marker_labels.size() == p.markers.size());
  REQUIRE(g.legend.w > 0);
  REQUIRE_FALSE(g.legend_outside);
  for (std::size_t i = 0; i < g.marker_labels.size(); ++i) {
    const box b{g.marker_labels[i].x, g.marker_labels[i].y, 12, tm.text_h};
    INFO("marker " << g.marker_labels[i].text);
    CHECK(within(g.area, b));
    CHECK_FALSE(b.overlaps(g.legend));
    CHECK(g.marker_labels[i].text == p.markers[i].label);
  }
}

TEST_CASE("A plot without data or with NaNs still lays out a finite geometry") {
  plot p;
  p.title = "empty";
  p.lines.push_back(line("nothing", {}, {}));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.lines.push_back(line("bad", {nan, 1, 2}, {3, nan, 4}));
  p.markers.push_back({nan, 1, "lost", 0});
  p.limits.push_back({nan, "none"});
  const plot_geometry g = lay_out_plot(p, frame160, {});
  CHECK(std::isfinite(g.map.x.lo));
  CHECK(std::isfinite(g.map.y.hi));
  CHECK(g.map.x.hi > g.map.x.lo);
  CHECK(g.map.y.hi > g.map.y.lo);
  // A marker at NaN has no place on the plot: its label is dropped, not put in a corner.
  CHECK(g.marker_labels.empty());
  CHECK(g.limit_labels.empty());
  // A frame too small for the margins still gives a positive area.
  const plot_geometry tiny = lay_out_plot(p, box{0, 0, 5, 5}, {});
  CHECK(tiny.area.w > 0);
  CHECK(tiny.area.h > 0);
}

TEST_CASE("annotations never overlap each other or the legend; one that finds no place is dropped") {
  // Many markers crowded at one point, a limit line through them and a span label: every label
  // that is placed is clear of every other and of the legend; the rest are dropped.
  plot p;
  p.lines.push_back(line("uncompensated", {0, 1, 2, 3, 4}, {0, 5, 4, 4.2, 4.1}));
  p.lines.push_back(line("compensated", {0, 1, 2, 3, 4}, {0, 3, 3.5, 3.6, 3.6}));
  for (int i = 0; i < 40; ++i) p.markers.push_back({1.0 + 0.01 * i, 4.0, i % 2 ? "peak" : "t_s", i % 2});
  p.limits.push_back({4.0, "relief setting"});
  p.spans.push_back({2.0, 4.0, "limits crossed", 0});
  const plot_geometry g = lay_out_plot(p, frame160, {});
  std::vector<box> boxes;
  plot_text_metrics tm;
  const auto add = [&](const std::vector<plot_geometry::label_at>& v) {
    for (const auto& l : v)
      boxes.push_back({l.x, l.y, 0.55 * tm.text_h * static_cast<double>(l.text.size()), tm.text_h});
  };
  add(g.limit_labels);
  add(g.span_labels);
  add(g.marker_labels);
  REQUIRE(g.limit_labels.size() == 1);  // limit labels are placed first
  CHECK(g.marker_labels.size() < p.markers.size());
  CHECK_FALSE(g.marker_labels.empty());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    CHECK(g.area.contains(boxes[i].x, boxes[i].y));
    if (g.legend.w > 0) CHECK_FALSE(boxes[i].overlaps(g.legend));
    for (std::size_t j = i + 1; j < boxes.size(); ++j) CHECK_FALSE(boxes[i].overlaps(boxes[j]));
  }
}

TEST_CASE(
    "min/max decimation keeps both ends and every bucket's extremes, and nothing is lost below its size") {
  std::vector<double> y;
  for (int i = 0; i < 100001; ++i)
    y.push_back(std::sin(0.001 * i) + (i == 54321 ? 7.0 : 0.0) - (i == 777 ? 9.0 : 0.0));
  const auto keep = decimate_minmax(y, 1000);
  REQUIRE(keep.size() <= 2002);
  CHECK(keep.front() == 0);
  CHECK(keep.back() == y.size() - 1);
  CHECK(std::is_sorted(keep.begin(), keep.end()));
  CHECK(std::find(keep.begin(), keep.end(), 54321u) != keep.end());  // the spike up
  CHECK(std::find(keep.begin(), keep.end(), 777u) != keep.end());    // the spike down
  // The kept samples' extremes are the signal's.
  double lo = 1e9, hi = -1e9;
  for (auto i : keep) {
    lo = std::min(lo, y[i]);
    hi = std::max(hi, y[i]);
  }
  CHECK(lo == *std::min_element(y.begin(), y.end()));
  CHECK(hi == *std::max_element(y.begin(), y.end()));
  const std::vector<double> few(300, 1.0);
  CHECK(decimate_minmax(few, 1000).size() == 300);
}

TEST_CASE("The layout places every text of the plot, so that the renderer only draws it") {
  plot p = square_plot();
  p.title = "Pressure";
  p.lines.push_back(line("high", {0, 10}, {0, 10}));
  p.lines.push_back(line("", {0, 10}, {10, 0}));
  p.lines.push_back(line("low", {0, 10}, {5, 5}));
  plot_text_metrics tm;
  // Every character 1 mm wide (2 mm in bold): the expected positions follow by hand.
  tm.width = [](std::string_view t, bool bold) { return static_cast<double>(t.size()) * (bold ? 2 : 1); };
  const plot_geometry g = lay_out_plot(p, frame160, tm);
  const box& a = g.area;
  const double bottom = a.y + a.h, mid_x = a.x + a.w / 2;

  REQUIRE(g.x_tick_at.size() == g.map.x.values.size());
  REQUIRE(g.x_tick_labels.size() == g.map.x.labels.size());
  for (std::size_t i = 0; i < g.x_tick_labels.size(); ++i) {
    const auto& l = g.x_tick_labels[i];
    CHECK(l.text == g.map.x.labels[i]);
    CHECK(l.x + static_cast<double>(l.text.size()) / 2 == Approx(g.map.px(g.map.x.values[i])));  // centred
    CHECK(l.y == Approx(bottom + 1.0));  // 1 mm below the axis
  }
  REQUIRE(g.y_tick_labels.size() == g.map.y.labels.size());
  double widest = 0;
  for (std::size_t i = 0; i < g.y_tick_labels.size(); ++i) {
    const auto& l = g.y_tick_labels[i];
    const double w = static_cast<double>(l.text.size());
    widest = std::max(widest, w);
    CHECK(l.x + w == Approx(a.x - 1.0));                          // right-aligned, 1 mm left
    CHECK(l.y + 3.2 / 2 == Approx(g.map.py(g.map.y.values[i])));  // centred on its tick
  }
  // "time [s]", 8 mm: centred, below the tick labels (1 + 3.2 + 0.8 mm under the axis).
  CHECK(g.x_title.text == "time [s]");
  CHECK(g.x_title.x == Approx(mid_x - 4));
  CHECK(g.x_title.y == Approx(bottom + 5.0));
  // "pressure [bar]", 14 mm, turned about a point left of the widest tick label.
  CHECK(g.y_title.text == "pressure [bar]");
  CHECK(g.y_title.x == Approx(std::max(0.0, a.x - 1 - widest - 0.8 - 3.2)));
  CHECK(g.y_title.y == Approx(a.y + a.h / 2));
  CHECK(g.y_title.along == Approx(-7));
  // "Pressure" in bold, 16 mm, centred 0.8 mm above the area.
  CHECK(g.title.text == "Pressure");
  CHECK(g.title.x == Approx(mid_x - 8));
  CHECK(g.title.y == Approx(std::max(0.0, a.y - 0.8 - 3.2)));

  // Two entries (the unlabelled series has none), in the legend box, each a swatch of 8 mm and
  // its label 1 mm right of it, centred on the swatch's line.
  REQUIRE(g.legend.w > 0);
  REQUIRE(g.legend_entries.size() == 2);
  CHECK(g.legend_entries[0].series == 0);
  CHECK(g.legend_entries[1].series == 2);
  CHECK(g.legend_entries[1].label.text == "low");
  for (const auto& e : g.legend_entries) {
    CHECK(e.x0 == Approx(g.legend.x + 1.0));
    CHECK(e.x1 - e.x0 == Approx(8.0));
    CHECK(e.label.x == Approx(e.x1 + 1.0));
    CHECK(e.label.y + 3.2 / 2 == Approx(e.y));
    CHECK(g.legend.contains(e.x0, e.y));
  }
  CHECK(g.legend_entries[1].y - g.legend_entries[0].y == Approx(3.6));  // one entry height apart
}

TEST_CASE("The layout puts the limit lines and markers in view, and only those, on the page") {
  plot p = square_plot();  // y forced to [0, 10]
  p.lines.push_back(line("", {0, 10}, {0, 10}));
  p.limits.push_back({5, ""});
  p.limits.push_back({20, ""});  // above the forced range: not drawn
  p.markers.push_back({5, 20, "", 0});
  p.markers.push_back({4, 2, "", 1});
  const plot_geometry g = lay_out_plot(p, frame160, {});
  REQUIRE(g.limit_y.size() == 1);
  CHECK(g.limit_y[0] == Approx(g.area.y + g.area.h / 2));  // y = 5 halfway up [0, 10]
  REQUIRE(g.markers_at.size() == 1);
  CHECK(g.markers_at[0].marker == 1);
  CHECK(g.markers_at[0].x == Approx(g.map.px(4)));
  CHECK(g.markers_at[0].y == Approx(g.area.y + g.area.h * 0.8));  // y = 2 of [0, 10]
}
