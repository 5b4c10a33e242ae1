#include "losses/losses.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "design/geometry.hpp"

namespace hstcad::losses {

std::string to_string(regime r) {
  switch (r) {
    case regime::laminar:
      return "laminar";
    case regime::turbulent:
      return "turbulent";
    case regime::none:
      return "-";
  }
  return "?";
}

loss_item pipe_loss(std::string id, std::string label, const line_layout& layout, double d, double Q,
                    double nu, double rho, double K_c, double K_e, const design_rules& rules) {
  loss_item it;
  it.id = std::move(id);
  it.label = std::move(label);
  it.pipe = true;
  it.Q = Q;
  it.L = layout.L;
  it.n_T = layout.n_T;
  it.n_L = layout.n_L;
  it.d = d;
  const double A = design::circle_area(d);
  it.v = Q / A;
  it.Re = it.v * d / nu;  // eq. 2.26
  if (Q <= 0) return it;  // a line without flow has no loss (§3.4)
  if (it.Re < rules.Re_transition) {
    it.flow_regime = regime::laminar;
    it.f = 64 / it.Re;  // eq. 2.24
  } else {
    it.flow_regime = regime::turbulent;
    it.f = 0.332 / std::pow(it.Re, 0.25);  // eq. 2.25
  }
  it.K_pipe = it.f * layout.L / d;
  it.K_joints = rules.K_T * layout.n_T + rules.K_L * layout.n_L;
  it.K_contraction = K_c;
  it.K_expansion = K_e;
  // eq. 2.23: Δp = (K/K_1)·Q² with K_1 = 2A²/ρ
  it.coefficient = (it.K_pipe + it.K_joints + K_c + K_e) * rho / (2 * A * A);
  it.dp = it.coefficient * Q * Q;
  return it;
}

namespace {

/// A directional valve path at flow Q: Δp by its cubic fit (eq. 2.20), and the coefficient of its
/// parabolic equivalent Δp/Q² (§3.4).
loss_item valve_path(std::string id, std::string label, double Q, const catalogue::cubic_fit& dp_of,
                     bool return_side) {
  loss_item it;
  it.id = std::move(id);
  it.label = std::move(label);
  it.return_side = return_side;
  it.Q = Q;
  it.dp = dp_of(Q);                        // eq. 2.20
  it.coefficient = it.dp / (it.Q * it.Q);  // §3.4
  return it;
}

/// The charged loop (issue 20): each loop line carries the pump flow Q_p when it is the high line
/// and the motor's outflow Q_ret = η_v·Q_p when it is the low line (§2.3.4: in the closed circuit
/// the lines interchange); the pump pressure is the larger of the two directions' (eq. 2.28). The
/// charge pump draws Q_c through its suction line and delivers it through the charge filter at the
/// charge pressure; its power adds to the main pump's (eq. 2.17).
loss_table tabulate_charged(const case_file& c, const design::design& d, double nu) {
  loss_table t;
  t.nu = nu;
  const auto& R = c.rules;
  const double rho = c.oil.rho;
  const auto& ch = *d.charge;
  const auto layout = [&](line_id id) { return c.lines[static_cast<int>(id)]; };
  const auto line = [&](const char* id, const char* label, line_id lay, const catalogue::pipe& p, double Q,
                        bool ret, char dir) {
    auto it = pipe_loss(id, label, layout(lay), p.ID, Q, nu, rho, 0, 0, R);
    it.return_side = ret;
    it.direction = dir;
    t.items.push_back(it);
  };
  // [layout.delivery] is line A (pump port A to the motor), [layout.return] line B.
  line("line_a", "line A, A high", line_id::delivery, *d.line_a, d.Q_p, false, 'A');
  line("line_b", "line B, A high", line_id::ret, *d.line_b, d.Q_ret, true, 'A');
  line("line_b_high", "line B, B high", line_id::ret, *d.line_b, d.Q_p, false, 'B');
  line("line_a_low", "line A, B high", line_id::delivery, *d.line_a, d.Q_ret, true, 'B');
  auto suction = pipe_loss("charge_suction", "charge suction line", layout(line_id::suction), ch.suction.ID,
                           ch.flow, nu, rho, R.K_contraction, 0, R);
  suction.direction = 'C';
  t.items.push_back(suction);
  loss_item fi;
  fi.id = "charge_filter";
  fi.label = "charge filter";
  fi.Q = ch.flow;
  fi.coefficient = ch.filter.K_f;
  fi.dp = fi.coefficient * fi.Q * fi.Q;  // eq. 2.22
  fi.direction = 'C';
  t.items.push_back(fi);
  if (ch.drain) {
    auto dr = pipe_loss("case_drain", "case drain line", layout(line_id::drain), ch.drain->ID, ch.Q_drain, nu,
                        rho, 0, R.K_expansion, R);
    dr.direction = 'C';
    t.items.push_back(dr);
  }

  // eq. 3.2 for a motor: the return side scaled by η_v² to the pump flow (as the thesis layout).
  const double ratio = d.mot->eta_v;
  t.return_correction = ratio * ratio;
  const auto direction = [&](char dir, double& total, double& del, double& ret, double& K) {
    double K_d = 0, K_r = 0;
    total = del = ret = 0;
    for (const auto& it : t.items) {
      if (it.direction != dir) continue;
      total += it.dp;
      (it.return_side ? ret : del) += it.dp;
      (it.return_side ? K_r : K_d) += it.coefficient;
    }
    K = K_d + t.return_correction * K_r;  // eq. 3.1/3.2
    return d.p_load + del + ret;          // eq. 2.28, the motor's outlet pressure acting directly
  };
  double tot_a, del_a, ret_a, K_a, tot_b, del_b, ret_b, K_b;
  t.pump_pressure_a = direction('A', tot_a, del_a, ret_a, K_a);
  t.pump_pressure_b = direction('B', tot_b, del_b, ret_b, K_b);
  const bool a = t.pump_pressure_a >= t.pump_pressure_b;
  t.total = a ? tot_a : tot_b;
  t.delivery_side = a ? del_a : del_b;
  t.return_side = a ? ret_a : ret_b;
  t.total_coefficient = a ? K_a : K_b;
  t.pump_pressure = std::max(t.pump_pressure_a, t.pump_pressure_b);
  // The main pump's inlet is the low line at the charge pressure; the pump that draws from the tank
  // is the charge pump: ambient + head of the tank above it − its suction loss.
  t.inlet_pressure = R.p_atm + rho * R.g * c.h_tank - suction.dp;
  // The cross-port relief setting over the low line, as the thesis's factor on the pump pressure.
  t.relief_setting = R.relief_factor * t.pump_pressure;
  t.hydraulic_power = t.pump_pressure * d.Q_p;  // eq. 2.27
  t.charge_outlet = ch.pressure + fi.dp;
  t.charge_power = t.charge_outlet * ch.flow / (ch.pump.eta_v * ch.pump.eta_m);        // eq. 2.17
  t.shaft_power = t.hydraulic_power / (d.pump.eta_v * d.pump.eta_m) + t.charge_power;  // eq. 2.17, 2.18
  return t;
}

}  // namespace

loss_table tabulate(const case_file& c, const design::design& d, double nu) {
  if (d.charge) return tabulate_charged(c, d, nu);
  loss_table t;
  t.nu = nu;
  const auto& R = c.rules;
  const double rho = c.oil.rho;
  const auto layout = [&](line_id id) { return c.lines[static_cast<int>(id)]; };
  // Appendix A: contraction FKC1 = FKC4 = 0.5 (out of tank, out of cylinder), expansion
  // FKE3 = FKE5 = 1.0 (into cylinder, into tank); L1 and L5 have the suction/return bore.
  auto suction = pipe_loss("suction", "L1 suction line", layout(line_id::suction), d.suction.ID, d.Q_p, nu,
                           rho, R.K_contraction, 0, R);
  auto delivery = pipe_loss("delivery", "L2 delivery line", layout(line_id::delivery), d.delivery.ID, d.Q_p,
                            nu, rho, 0, 0, R);
  t.items.push_back(suction);
  t.items.push_back(delivery);
  if (d.dv) {
    t.items.push_back(valve_path("valve_p_a", "directional valve P→A", d.Q_p, d.dv->pa, false));
    t.items.push_back(pipe_loss("line_a", "L3 line A", layout(line_id::line_a), d.delivery.ID, d.Q_p, nu, rho,
                                0, R.K_expansion, R));
    auto lb = pipe_loss("line_b", "L4 line B", layout(line_id::line_b), d.delivery.ID, d.Q_ret, nu, rho,
                        R.K_contraction, 0, R);
    lb.return_side = true;
    t.items.push_back(lb);
    t.items.push_back(valve_path("valve_b_t", "directional valve B→T", d.Q_ret, d.dv->bt, true));
  }
  auto ret = pipe_loss("return", "L5 return line", layout(line_id::ret), d.ret.ID, d.Q_ret, nu, rho, 0,
                       R.K_expansion, R);
  ret.return_side = true;
  t.items.push_back(ret);
  loss_item fi;
  fi.id = "filter";
  fi.label = "return filter";
  fi.return_side = true;
  fi.Q = d.Q_ret;
  fi.coefficient = d.filter.K_f;
  fi.dp = fi.coefficient * fi.Q * fi.Q;  // eq. 2.22
  t.items.push_back(fi);

  // eq. 3.2: return-side coefficients scaled to the pump flow. A cylinder: C = (A_ann/A_p)²
  // = (1 − D_r²/D_p²)². A motor: the thesis says "multiplied by η_v"; Q_ret = η_v·Q_p makes
  // the exact factor η_v², which keeps ΔP_t = K_t·Q_p² (eq. 3.1) equal to the tabulated total.
  const double ratio = d.cyl ? d.A_ann / d.A_p : d.mot->eta_v;
  t.return_correction = ratio * ratio;
  double K_delivery = 0, K_return = 0;
  for (const auto& it : t.items) {
    if (it.id == "suction") continue;  // the suction loss acts before the pump (inlet pressure)
    t.total += it.dp;
    (it.return_side ? t.return_side : t.delivery_side) += it.dp;
    (it.return_side ? K_return : K_delivery) += it.coefficient;
  }
  t.total_coefficient = K_delivery + t.return_correction * K_return;  // eq. 3.1/3.2

  // Pump inlet (absolute): ambient + head of the tank above the pump − suction loss.
  t.inlet_pressure = R.p_atm + rho * R.g * c.h_tank - suction.dp;
  // eq. 2.28: ΔP_p = ΔP_l + ΔP_t, the return-side losses acting through the area ratio of the
  // cylinder (back pressure on the annulus) or directly as the motor's outlet pressure.
  const double back = d.cyl ? d.A_ann / d.A_p : 1.0;
  t.pump_pressure = d.p_load + t.delivery_side + back * t.return_side;
  t.relief_setting = R.relief_factor * t.pump_pressure;
  t.hydraulic_power = t.pump_pressure * d.Q_p;                        // eq. 2.27
  t.shaft_power = t.hydraulic_power / (d.pump.eta_v * d.pump.eta_m);  // eq. 2.17, η_t by eq. 2.18
  return t;
}

std::vector<loss_table> sweep(const case_file& c, const design::design& d, const viscosity_sweep& s) {
  std::vector<loss_table> out;
  for (int i = 0; i < s.n; ++i) {
    const double nu = s.from + (s.to - s.from) * i / (s.n - 1);
    out.push_back(tabulate(c, d, nu));
  }
  return out;
}

}  // namespace hstcad::losses
