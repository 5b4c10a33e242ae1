#include "review/review.hpp"

#include <fmt/format.h>

#include "design/geometry.hpp"
#include "units/display.hpp"

namespace hstcad::review {

std::string to_string(severity s) {
  return s == severity::warning ? "warning" : "info";
}

namespace {
using namespace units::display;
}  // namespace

std::vector<finding> review(const case_file& c, const design::design& d, const losses::loss_table& t,
                            const review_options& o) {
  std::vector<finding> out;
  const auto add = [&](severity s, std::string code, std::string subject, std::string msg) {
    out.push_back({s, std::move(code), std::move(subject), std::move(msg)});
  };
  const auto& R = c.rules;

  // Line velocities against §2.3.4.
  const auto velocity = [&](const char* role, const catalogue::pipe& p, double limit) {
    const double v = design::bore_velocity(d.Q_p, p.ID);
    if (v > o.near_limit * limit)
      add(severity::warning, "velocity-near-limit", fmt::format("{} pipe {}", role, p.id),
          fmt::format("The {} line runs at {:.2f} m/s, {:.0f} % of its {:.1f} m/s limit (§2.3.4).", role, v,
                      100 * v / limit, limit));
  };
  if (d.charge) {
    // The charged loop: both loop lines are delivery lines (§2.3.4); the charge suction line carries
    // the charge flow.
    velocity("loop A", *d.line_a, R.v_delivery_max);
    velocity("loop B", *d.line_b, R.v_delivery_max);
    const double v = design::bore_velocity(d.charge->flow, d.suction.ID);
    if (v > o.near_limit * R.v_suction_max)
      add(severity::warning, "velocity-near-limit", "charge suction pipe " + d.suction.id,
          fmt::format(
              "The charge suction line runs at {:.2f} m/s, {:.0f} % of its {:.1f} m/s limit (§2.3.4).", v,
              100 * v / R.v_suction_max, R.v_suction_max));
  } else {
    velocity("suction", d.suction, R.v_suction_max);
    velocity("delivery", d.delivery, R.v_delivery_max);
    velocity("return", d.ret, R.v_suction_max);
  }

  // Pump ratings at the operating point.
  const auto& p = d.pump;
  if (c.pump.n > o.near_limit * p.n_max)
    add(severity::warning, "pump-speed-near-rating", "pump " + p.id,
        fmt::format("The pump turns at {:.0f} rpm, {:.0f} % of its {:.0f} rpm rating.", c.pump.n / rpm,
                    100 * c.pump.n / p.n_max, p.n_max / rpm));
  if (t.pump_pressure > p.p_max)
    add(severity::warning, "pump-pressure-over-rating", "pump " + p.id,
        fmt::format("The pump pressure {:.2f} bar exceeds the pump's {:.0f} bar rating.",
                    t.pump_pressure / bar, p.p_max / bar));
  else if (t.pump_pressure > o.near_limit * p.p_max)
    add(severity::warning, "pump-pressure-near-rating", "pump " + p.id,
        fmt::format("The pump pressure {:.2f} bar is {:.0f} % of the pump's {:.0f} bar rating.",
                    t.pump_pressure / bar, 100 * t.pump_pressure / p.p_max, p.p_max / bar));
  if (t.pump_pressure > d.p_s)
    add(severity::warning, "pump-pressure-over-system-pressure", "circuit",
        fmt::format("The pump pressure {:.2f} bar exceeds the rated system pressure {:.0f} bar: the load "
                    "pressure {:.2f} bar leaves {:.2f} bar for the losses, which take {:.2f} bar.",
                    t.pump_pressure / bar, d.p_s / bar, d.p_load / bar, (d.p_s - d.p_load) / bar,
                    (t.pump_pressure - d.p_load) / bar));

  // The relief setting against every rating on the delivery side.
  const auto setting_over = [&](const std::string& what, double rating) {
    if (t.relief_setting > rating)
      add(severity::warning, "relief-setting-over-rating", what,
          fmt::format("The relief setting {:.2f} bar exceeds the {:.0f} bar rating of the {}.",
                      t.relief_setting / bar, rating / bar, what));
  };
  setting_over("pump " + p.id, p.p_max);
  if (d.charge) {
    // The charged loop: a cross-port relief valve opens at its setting over the low line, which the
    // charge relief holds at the charge pressure; every part of the loop sees the sum (ISO 4413).
    const auto& ch = *d.charge;
    setting_over("cross-port relief valve " + d.rv.id, d.rv.p_max);
    if (d.mot) setting_over("motor " + d.mot->id, d.mot->p_max);
    const double p_high = t.relief_setting + ch.pressure;
    const auto loop_over = [&](const std::string& what, double rating) {
      if (p_high > rating)
        add(severity::warning, "loop-rating-below-relief", what,
            fmt::format(
                "The {} is rated {:.0f} bar, below the {:.2f} bar a loop line reaches when the "
                "cross-port relief opens: its setting {:.2f} bar over the charge pressure {:.1f} bar.",
                what, rating / bar, p_high / bar, t.relief_setting / bar, ch.pressure / bar));
    };
    loop_over("loop line A " + d.line_a->id, d.line_a->p_max);
    loop_over("loop line B " + d.line_b->id, d.line_b->p_max);
    loop_over("make-up check valve " + ch.check.id, ch.check.p_max);
    if (t.charge_outlet > ch.filter.p_max)
      add(severity::warning, "charge-rating-below-pressure", "charge filter " + ch.filter.id,
          fmt::format(
              "The charge pump's outlet pressure {:.2f} bar exceeds the {:.0f} bar rating of the charge "
              "filter.",
              t.charge_outlet / bar, ch.filter.p_max / bar));
    // Danfoss Series 90 technical information: a case pressure of at most 3 bar in continuous duty.
    for (const auto& it : t.items)
      if (it.id == "case_drain" && it.dp > 3e5)
        add(severity::warning, "case-pressure-high", "case drain pipe " + ch.drain->id,
            fmt::format(
                "The case drain line loses {:.2f} bar at {:.1f} L/min: the units' cases would run above "
                "the 3 bar of continuous duty (Danfoss Series 90); enlarge the drain line.",
                it.dp / bar, it.Q / lpm));
  } else {
    setting_over("relief valve " + d.rv.id, d.rv.p_max);
    setting_over("delivery pipe " + d.delivery.id, d.delivery.p_max);
    if (d.dv) setting_over("directional valve " + d.dv->id, d.dv->p_max);
    if (d.cyl) setting_over("cylinder " + d.cyl->id, d.cyl->p_max);
    if (d.mot) setting_over("motor " + d.mot->id, d.mot->p_max);
    if (d.circuit == circuit_kind::closed) setting_over("return pipe " + d.ret.id, d.ret.p_max);
  }

  // Cavitation at the inlet of the pump that draws from the tank (the charge pump in a charged loop).
  if (t.inlet_pressure < o.p_inlet_min)
    add(severity::warning, "inlet-pressure-low",
        (d.charge ? "charge pump " + d.charge->pump.id : "pump " + p.id),
        fmt::format("The pressure at the pump inlet is {:.3f} bar absolute, below {:.2f} bar: risk of "
                    "cavitation; raise the tank or enlarge the suction line.",
                    t.inlet_pressure / bar, o.p_inlet_min / bar));

  // The retract stroke of a differential cylinder returns Q_p·A_p/A_ann through the return side,
  // which the thesis's method (sized at Q_p) does not check.
  if (d.cyl) {
    const double Q_back = d.Q_p * d.A_p / d.A_ann;
    std::vector<std::string> over;
    if (Q_back > d.filter.Q_max)
      over.push_back(fmt::format("the filter's {:.0f} L/min rating", d.filter.Q_max / lpm));
    if (d.dv && Q_back > d.dv->Q_max)
      over.push_back(fmt::format("the directional valve's {:.0f} L/min rating", d.dv->Q_max / lpm));
    const double v_back = design::bore_velocity(Q_back, d.ret.ID);
    if (v_back > R.v_suction_max)
      over.push_back(fmt::format("the return line's {:.1f} m/s limit ({:.2f} m/s)", R.v_suction_max, v_back));
    if (!over.empty()) {
      std::string list;
      for (std::size_t i = 0; i < over.size(); ++i)
        list += (i == 0 ? "" : (i + 1 == over.size() ? " and " : ", ")) + over[i];
      add(severity::warning, "retract-return-flow", "cylinder " + d.cyl->id,
          fmt::format("Retracting, the piston side returns {:.1f} L/min (Q_p·A_p/A_ann), above {}; the "
                      "thesis sizes the return side at the pump flow only.",
                      Q_back / lpm, list));
    }
  }

  // Turbulent lines: the loss grows with Q^1.75 there, not Q (information for the reviewer).
  for (const auto& it : t.items)
    if (it.pipe && it.flow_regime == losses::regime::turbulent)
      add(severity::info, "turbulent-line", it.label,
          fmt::format(
              "{} is turbulent (Re {:.0f}); its loss was computed with f = 0.332·Re^-0.25 (eq. 2.25).",
              it.label, it.Re));
  return out;
}

}  // namespace hstcad::review
