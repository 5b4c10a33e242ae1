#include "dynamics/ratings.hpp"

#include <cmath>
#include <cstddef>
#include <tuple>

#include "design/select.hpp"
#include "dynamics/large_signal.hpp"

namespace hstcad::dynamics {

line_pipes main_line_pipes(const design::design& d) {
  // Today's closed layout: the thesis's delivery line is line A, the return line is line B.
  return {d.delivery, d.ret};
}

component_ratings ratings_of(const design::design& d) {
  const line_pipes lines = main_line_pipes(d);
  component_ratings r;
  r.line_a_pipe = {"pipe " + lines.a.id, lines.a.p_max};
  r.line_b_pipe = {"pipe " + lines.b.id, lines.b.p_max};
  r.pump = {"pump " + d.pump.id, d.pump.p_max};
  if (d.mot) {
    r.motor = {"motor " + d.mot->id, d.mot->p_max};
    r.motor_speed = {"motor " + d.mot->id, d.mot->n_max};
  }
  r.relief_flow = {"relief valve " + d.rv.id, d.rv.Q_max};
  return r;
}

namespace {

/// Appends the crossing of `y` (|y| when `magnitude`) beyond `rt`, if there is one: the largest
/// value over the run and the time of the first sample beyond the rating.
/// With `floor`, the crossing is a fall below the rating and the value the lowest.
void check(std::vector<rating_crossing>& out, const char* quantity, const std::vector<double>& y,
           bool magnitude, const rating& rt, double T, bool floor = false) {
  if (!(rt.limit > 0)) return;  // not known: not checked
  const double sign = floor ? -1.0 : 1.0;
  double largest = 0;
  std::ptrdiff_t first = -1;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double v = magnitude ? std::abs(y[k]) : y[k];
    if (k == 0 || sign * v > sign * largest) largest = v;
    if (first < 0 && sign * v > sign * rt.limit) first = static_cast<std::ptrdiff_t>(k);
  }
  if (first >= 0) out.push_back({quantity, rt.component, largest, rt.limit, static_cast<double>(first) * T});
}

}  // namespace

std::vector<rating_crossing> check_ratings(const large_signal::run& a, const component_ratings& r) {
  std::vector<rating_crossing> out;
  for (const auto& [quantity, g, pipe] : {std::tuple{"line_a_pressure", &a.g_A, &r.line_a_pipe},
                                          std::tuple{"line_b_pressure", &a.g_B, &r.line_b_pipe}})
    for (const rating* rt : {pipe, &r.pump, &r.motor}) check(out, quantity, *g, false, *rt, a.T);
  check(out, "motor_speed", a.omega, true, r.motor_speed, a.T);
  check(out, "relief_flow", a.q_relief, true, r.relief_flow, a.T);
  check(out, "charge_pressure", a.g_c, false, r.charge_pressure, a.T, true);
  return out;
}

const char* si_unit(const rating_crossing& x) {
  if (x.quantity == "motor_speed") return "rad/s";
  if (x.quantity == "relief_flow") return "m3/s";
  return "Pa";
}

}  // namespace hstcad::dynamics
