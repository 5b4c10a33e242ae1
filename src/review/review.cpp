#include "review/review.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "design/geometry.hpp"
#include "units/display.hpp"

namespace hstcad::review {

std::string to_string(severity s) {
  return s == severity::error ? "error" : s == severity::warning ? "warning" : "note";
}

namespace {
using namespace units::display;

// A token is \x1E, the kind's letter, the digits' letter, the value (%.17g), \x1F: control
// characters no message text contains.
constexpr char token_open = '\x1E', token_close = '\x1F';

/// x with at most `digits` significant digits (never fewer than its integer part), trailing zeros
/// dropped; − for negatives.
std::string significant(double x, int digits) {
  if (!std::isfinite(x)) return fmt::format("{}", x);
  if (x == 0) return "0";
  const double ax = std::abs(x);
  const int e = static_cast<int>(std::floor(std::log10(ax)));
  int decimals = std::max(0, digits - 1 - e);
  // Rounding may carry into the next decade (9.9996 to 4 digits is 10.00, not 9.9996).
  if (decimals > 0 && std::abs(std::round(ax * std::pow(10.0, decimals))) >= std::pow(10.0, digits))
    --decimals;
  if (ax < 1e-4 || ax >= 1e9) {
    const std::string s = fmt::format("{:.{}e}", ax, std::max(0, digits - 1));
    return (x < 0 ? "−" : "") + s;
  }
  std::string s = fmt::format("{:.{}f}", ax, std::min(decimals, 12));
  // Trailing zeros carry no information a reader uses here: 160 bar, not 160.0 bar.
  if (s.find('.') != std::string::npos) {
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
  }
  return (x < 0 && s.find_first_not_of("0.") != std::string::npos ? "−" : "") + s;
}

std::string with_prefix(double si, int digits, const char* unit) {
  const double a = std::abs(si);
  const auto [scale, prefix] = a >= 1e9   ? std::pair{1e9, "G"}
                               : a >= 1e6 ? std::pair{1e6, "M"}
                               : a >= 1e3 ? std::pair{1e3, "k"}
                                          : std::pair{1.0, ""};
  return significant(si / scale, digits) + " " + prefix + unit;
}
}  // namespace

std::string q(quantity_kind kind, double si, int digits) {
  std::string t(1, token_open);
  t += static_cast<char>('a' + static_cast<int>(kind));
  t += static_cast<char>('0' + std::clamp(digits, 1, 9));
  t += fmt::format("{:.17g}", si);
  t += token_close;
  return t;
}

std::string render(const std::string& message, const unit_set& U) {
  std::string out;
  out.reserve(message.size());
  for (std::size_t i = 0; i < message.size();) {
    const std::size_t open = message.find(token_open, i);
    if (open == std::string::npos || open + 3 >= message.size()) {
      out.append(message, i, std::string::npos);
      break;
    }
    const std::size_t close = message.find(token_close, open);
    if (close == std::string::npos) {
      out.append(message, i, std::string::npos);
      break;
    }
    out.append(message, i, open - i);
    const auto kind = static_cast<quantity_kind>(message[open + 1] - 'a');
    const int digits = message[open + 2] - '0';
    const double x = std::strtod(message.substr(open + 3, close - open - 3).c_str(), nullptr);
    const auto in = [&](const display_unit& u) { return significant(x / u, digits) + " " + u.print; };
    switch (kind) {
      case quantity_kind::pressure:
        out += in(U.pressure);
        break;
      case quantity_kind::flow:
        out += in(U.flow);
        break;
      case quantity_kind::speed:
        out += in(U.speed);
        break;
      case quantity_kind::angular_velocity:
        out += in(U.angular_velocity);
        break;
      case quantity_kind::velocity:
        out += in(U.velocity);
        break;
      case quantity_kind::power:
        out += in(U.power);
        break;
      case quantity_kind::torque:
        out += in(U.torque);
        break;
      case quantity_kind::energy:
        out += with_prefix(x, digits, "J");
        break;
      case quantity_kind::time:
        out += significant(x, digits) + " s";
        break;
      case quantity_kind::current:
        out += significant(x, digits) + " A";
        break;
      case quantity_kind::length:
        out += in(U.length);
        break;
      case quantity_kind::size:
        out += in(U.size);
        break;
      case quantity_kind::filtration:
        out += in(U.filtration);
        break;
      case quantity_kind::plain:
        out += significant(x, digits);
        break;
      case quantity_kind::temperature:
        out += in(U.temperature);
        break;
      case quantity_kind::temperature_step:
        out += in(U.temperature_step);
        break;
      case quantity_kind::conductance:
        out += in(U.conductance);
        break;
      case quantity_kind::viscosity:
        out += in(U.viscosity);
        break;
    }
    i = close + 1;
  }
  return out;
}

std::string title_of(const std::string& code) {
  static const std::pair<const char*, const char*> titles[] = {
      {"velocity-near-limit", "Line velocity near its limit"},
      {"pump-speed-near-rating", "Pump speed near its rating"},
      {"pump-pressure-over-rating", "Pump pressure above the pump's rating"},
      {"pump-pressure-near-rating", "Pump pressure near the pump's rating"},
      {"pump-pressure-over-system-pressure", "Pump pressure above the rated system pressure"},
      {"relief-setting-over-rating", "Relief setting above a component's rating"},
      {"loop-rating-below-relief", "Loop component rated below the relief pressure"},
      {"charge-rating-below-pressure", "Charge component rated below its pressure"},
      {"case-pressure-high", "Case pressure above continuous duty"},
      {"inlet-pressure-low", "Pump inlet pressure low: cavitation risk"},
      {"retract-return-flow", "Retract return flow above the return side's ratings"},
      {"turbulent-line", "Turbulent line"},
      {"design-speed-unreachable", "Design speed out of reach"},
      {"basis-current-out-of-range", "Design control current U_m outside the pump's range"},
      {"operating-current-out-of-range", "Operating current outside the pump's range"},
      {"damping-below-target", "Damping below its target"},
      {"uncompensated-oscillatory", "Uncompensated response oscillatory"},
      {"coarse-step-size", "Step size coarse for the fastest oscillation"},
      {"relief-valve-opened", "Relief valve opened in a linear run"},
      {"per-step-relief-clip", "Relief valve clipped per step (step-size dependent)"},
      {"linear-limit-crossed", "Linear run beyond what the hardware can do"},
      {"run-not-settled", "Run not settled"},
      {"large-signal-not-run", "Large-signal model not run"},
      {"large-signal-run-failed", "Large-signal run failed"},
      {"large-signal-energy-balance", "Large-signal energy balance not closed"},
      {"large-signal-beyond-rating", "Run beyond a component's rating"},
      {"large-signal-departs", "Linear and large-signal models differ"},
      {"cycle-not-run", "Duty cycle not run"},
      {"cycle-beyond-rating", "Duty cycle beyond a component's rating"},
      {"cycle-above-pressure-limit", "Duty cycle above its pressure limit"},
      {"cycle-relief-energy", "Relief valve opened in a duty cycle"},
      {"speed-loop-not-tuned", "Speed loop not tuned"},
      {"speed-loop-unstable", "Speed loop unstable"},
      {"speed-loop-sensitivity", "Speed loop sensitive"},
      {"thermal-not-made", "Heat balance not made"},
      {"cooler-required", "Oil cooler required"},
      {"thermal-no-viscosity-points", "Heat balance without the viscosity's temperature line"},
      {"oil-viscosity-at-working-temperature", "Oil too thin at its working temperature"},
      {"oil-viscosity-at-cold-start", "Oil too thick at a cold start"},
  };
  for (const auto& [c, t] : titles)
    if (code == c) return t;
  return code;
}

namespace {

/// Appends a finding to `out`.
void add(std::vector<finding>& out, severity s, std::string code, std::string subject, std::string msg) {
  out.push_back({s, std::move(code), std::move(subject), std::move(msg)});
}

/// The line velocities against their limits (§2.3.4).
void review_velocities(std::vector<finding>& out, const case_file& c, const design::design& d,
                       const review_options& o) {
  const auto& R = c.rules;
  // Line velocities against §2.3.4.
  const auto velocity = [&](const char* role, const catalogue::pipe& p, double limit) {
    const double v = design::bore_velocity(d.Q_p, p.ID);
    if (v > o.near_limit * limit)
      add(out, severity::warning, "velocity-near-limit", fmt::format("{} pipe {}", role, p.id),
          fmt::format("The {} line runs at {}, {:.0f} % of its {} limit (§2.3.4).", role,
                      q(quantity_kind::velocity, v, 3), 100 * v / limit,
                      q(quantity_kind::velocity, limit, 2)));
  };
  if (d.charge) {
    // The charged loop: both loop lines are delivery lines (§2.3.4); the charge suction line carries
    // the charge flow.
    velocity("loop A", *d.line_a, R.v_delivery_max);
    velocity("loop B", *d.line_b, R.v_delivery_max);
    const double v = design::bore_velocity(d.charge->flow, d.suction.ID);
    if (v > o.near_limit * R.v_suction_max)
      add(out, severity::warning, "velocity-near-limit", "charge suction pipe " + d.suction.id,
          fmt::format("The charge suction line runs at {}, {:.0f} % of its {} limit (§2.3.4).",
                      q(quantity_kind::velocity, v, 3), 100 * v / R.v_suction_max,
                      q(quantity_kind::velocity, R.v_suction_max, 2)));
  } else {
    velocity("suction", d.suction, R.v_suction_max);
    velocity("delivery", d.delivery, R.v_delivery_max);
    velocity("return", d.ret, R.v_suction_max);
  }
}

/// The pump's ratings at the operating point, and the pump pressure against the system pressure.
void review_pump(std::vector<finding>& out, const case_file& c, const design::design& d,
                 const losses::loss_table& t, const review_options& o) {
  // Pump ratings at the operating point.
  const auto& p = d.pump;
  if (c.pump.n > o.near_limit * p.n_max)
    add(out, severity::warning, "pump-speed-near-rating", "pump " + p.id,
        fmt::format("The pump turns at {}, {:.0f} % of its {} rating.", q(quantity_kind::speed, c.pump.n),
                    100 * c.pump.n / p.n_max, q(quantity_kind::speed, p.n_max)));
  if (t.pump_pressure > p.p_max)
    add(out, severity::error, "pump-pressure-over-rating", "pump " + p.id,
        fmt::format("The pump pressure {} exceeds the pump's {} rating.",
                    q(quantity_kind::pressure, t.pump_pressure), q(quantity_kind::pressure, p.p_max)));
  else if (t.pump_pressure > o.near_limit * p.p_max)
    add(out, severity::warning, "pump-pressure-near-rating", "pump " + p.id,
        fmt::format("The pump pressure {} is {:.0f} % of the pump's {} rating.",
                    q(quantity_kind::pressure, t.pump_pressure), 100 * t.pump_pressure / p.p_max,
                    q(quantity_kind::pressure, p.p_max)));
  if (t.pump_pressure > d.p_s)
    add(out, severity::warning, "pump-pressure-over-system-pressure", "circuit",
        fmt::format("The pump pressure {} exceeds the rated system pressure {}: the load "
                    "pressure {} leaves {} for the losses, which take {}.",
                    q(quantity_kind::pressure, t.pump_pressure), q(quantity_kind::pressure, d.p_s),
                    q(quantity_kind::pressure, d.p_load), q(quantity_kind::pressure, d.p_s - d.p_load),
                    q(quantity_kind::pressure, t.pump_pressure - d.p_load)));
}

/// The relief setting against every rating on the delivery side (in a charged loop, with the charge pressure
/// beneath it).
void review_relief(std::vector<finding>& out, const design::design& d, const losses::loss_table& t) {
  const auto& p = d.pump;
  // The relief setting against every rating on the delivery side.
  const auto setting_over = [&](const std::string& what, double rating) {
    if (t.relief_setting > rating)
      add(out, severity::error, "relief-setting-over-rating", what,
          fmt::format("The relief setting {} exceeds the {} rating of the {}.",
                      q(quantity_kind::pressure, t.relief_setting), q(quantity_kind::pressure, rating),
                      what));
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
        add(out, severity::error, "loop-rating-below-relief", what,
            fmt::format("The {} is rated {}, below the {} a loop line reaches when the "
                        "cross-port relief opens: its setting {} over the charge pressure {}.",
                        what, q(quantity_kind::pressure, rating), q(quantity_kind::pressure, p_high),
                        q(quantity_kind::pressure, t.relief_setting),
                        q(quantity_kind::pressure, ch.pressure, 3)));
    };
    loop_over("loop line A " + d.line_a->id, d.line_a->p_max);
    loop_over("loop line B " + d.line_b->id, d.line_b->p_max);
    loop_over("make-up check valve " + ch.check.id, ch.check.p_max);
    if (t.charge_outlet > ch.filter.p_max)
      add(out, severity::error, "charge-rating-below-pressure", "charge filter " + ch.filter.id,
          fmt::format("The charge pump's outlet pressure {} exceeds the {} rating of the charge filter.",
                      q(quantity_kind::pressure, t.charge_outlet),
                      q(quantity_kind::pressure, ch.filter.p_max)));
    // Danfoss Series 90 technical information: a case pressure of at most 3 bar in continuous duty.
    for (const auto& it : t.items)
      if (it.id == "case_drain" && it.dp > 3e5)
        add(out, severity::warning, "case-pressure-high", "case drain pipe " + ch.drain->id,
            fmt::format("The case drain line loses {} at {}: the units' cases would run above "
                        "the {} of continuous duty (Danfoss Series 90); enlarge the drain line.",
                        q(quantity_kind::pressure, it.dp, 3), q(quantity_kind::flow, it.Q, 3),
                        q(quantity_kind::pressure, 3e5, 1)));
  } else {
    setting_over("relief valve " + d.rv.id, d.rv.p_max);
    setting_over("delivery pipe " + d.delivery.id, d.delivery.p_max);
    if (d.dv) setting_over("directional valve " + d.dv->id, d.dv->p_max);
    if (d.cyl) setting_over("cylinder " + d.cyl->id, d.cyl->p_max);
    if (d.mot) setting_over("motor " + d.mot->id, d.mot->p_max);
    if (d.circuit == circuit_kind::closed) setting_over("return pipe " + d.ret.id, d.ret.p_max);
  }
}

/// Cavitation at the inlet of the pump that draws from the tank.
void review_inlet(std::vector<finding>& out, const design::design& d, const losses::loss_table& t,
                  const review_options& o) {
  const auto& p = d.pump;
  // Cavitation at the inlet of the pump that draws from the tank (the charge pump in a charged loop).
  if (t.inlet_pressure < o.p_inlet_min)
    add(out, severity::warning, "inlet-pressure-low",
        (d.charge ? "charge pump " + d.charge->pump.id : "pump " + p.id),
        fmt::format("The pressure at the pump inlet is {} absolute, below {}: risk of "
                    "cavitation; raise the tank or enlarge the suction line.",
                    q(quantity_kind::pressure, t.inlet_pressure, 3),
                    q(quantity_kind::pressure, o.p_inlet_min, 2)));
}

/// The retract stroke of a differential cylinder.
void review_retract(std::vector<finding>& out, const case_file& c, const design::design& d) {
  const auto& R = c.rules;
  // The retract stroke of a differential cylinder returns Q_p·A_p/A_ann through the return side,
  // which the thesis's method (sized at Q_p) does not check.
  if (d.cyl) {
    const double Q_back = d.Q_p * d.A_p / d.A_ann;
    std::vector<std::string> over;
    if (Q_back > d.filter.Q_max)
      over.push_back(fmt::format("the filter's {} rating", q(quantity_kind::flow, d.filter.Q_max, 3)));
    if (d.dv && Q_back > d.dv->Q_max)
      over.push_back(
          fmt::format("the directional valve's {} rating", q(quantity_kind::flow, d.dv->Q_max, 3)));
    const double v_back = design::bore_velocity(Q_back, d.ret.ID);
    if (v_back > R.v_suction_max)
      over.push_back(fmt::format("the return line's {} limit ({})",
                                 q(quantity_kind::velocity, R.v_suction_max, 2),
                                 q(quantity_kind::velocity, v_back, 3)));
    if (!over.empty()) {
      std::string list;
      for (std::size_t i = 0; i < over.size(); ++i)
        list += (i == 0 ? "" : (i + 1 == over.size() ? " and " : ", ")) + over[i];
      add(out, severity::warning, "retract-return-flow", "cylinder " + d.cyl->id,
          fmt::format("Retracting, the piston side returns {} (Q_p·A_p/A_ann), above {}; the "
                      "thesis sizes the return side at the pump flow only.",
                      q(quantity_kind::flow, Q_back, 3), list));
    }
  }
}

/// The turbulent lines.
void review_turbulent(std::vector<finding>& out, const losses::loss_table& t) {
  // Turbulent lines: the loss grows with Q^1.75 there, not Q (information for the reviewer).
  for (const auto& it : t.items)
    if (it.pipe && it.flow_regime == losses::regime::turbulent)
      add(out, severity::note, "turbulent-line", it.label,
          fmt::format(
              "{} is turbulent (Re {:.0f}); its loss was computed with f = 0.332·Re^-0.25 (eq. 2.25).",
              it.label, it.Re));
}

}  // namespace

std::vector<finding> review(const case_file& c, const design::design& d, const losses::loss_table& t,
                            const review_options& o) {
  std::vector<finding> out;
  review_velocities(out, c, d, o);
  review_pump(out, c, d, t, o);
  review_relief(out, d, t);
  review_inlet(out, d, t, o);
  review_retract(out, c, d);
  review_turbulent(out, t);
  return out;
}

}  // namespace hstcad::review
