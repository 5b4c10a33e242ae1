// The large-signal model's parameters from a design's dynamics setup (docs/dynamics.md §9.2).
// Compiled as C++20 with the rest of the module; large_signal.cpp is C++17 (see CMakeLists.txt).
#include <cmath>
#include <limits>

#include "design/select.hpp"
#include "dynamics/large_signal.hpp"
#include "dynamics/parameters.hpp"
#include "units/display.hpp"

namespace hstcad::dynamics::large_signal {

parameters from_setup(const dynamics_setup& s, double M_c, bool bent_axis, double p_atm) {
  parameters p;
  p.lin = s.p;
  p.Omega_0 = s.op.Omega_0;
  p.M_c = M_c;
  p.bent_axis = bent_axis;
  p.phi_max = s.phi_max;
  p.U_max = s.U_max;
  p.V_B = s.p.V;  // a symmetric loop: line B as line A
  if (s.beta_o > 0) {
    p.beta_o = s.beta_o;
    p.beta_p = s.beta_p;
    p.air_fraction = s.air_fraction;
  } else {
    // β_e given outright: no air term to evaluate at the line's pressure.
    p.beta_o = s.p.beta_e;
    p.beta_p = std::numeric_limits<double>::infinity();
    p.air_fraction = 0;
  }
  p.kappa = adiabatic_exponent_air;  // eq. 4.9, adiabatic, as the linear model's default
  p.p_atm = p_atm;
  p.P_set = s.relief_setting;
  p.relief_override = 0.1 * s.relief_setting;
  p.relief_flow = s.Q_pump_max;
  p.Q_pump_max = s.Q_pump_max;
  using units::display::bar;
  set_charge_pressure(p, design_rules{}.p_charge);  // the charged loop's default charge relief setting
  p.check_cracking = 0.5 * bar;
  p.check_conductance = s.Q_pump_max / (1 * bar);
  // 1 % of Ω_0; a drive at rest (Ω_0 = 0) takes 1e-3 rad/s, the order of a creeping load.
  p.omega_smooth = s.op.Omega_0 != 0 ? 0.01 * std::abs(s.op.Omega_0) : 1e-3;
  // Issue 21. The sign of a leakage flow turns within 1 % of the relief setting.
  p.pressure_smoothing = 0.01 * s.relief_setting;
  // Thesis §2.2: the boost (charge) pump is normally selected as 10 or 15 % of the largest
  // system flow; the larger share, as issue 20's [rules] default.
  p.charge_flow = 0.15 * s.Q_pump_max;
  // Effect 10: gas comes out of solution below 0.3 bar absolute and the line cannot fall to the
  // 1 kPa taken as the oil's vapour pressure (the released gas's pressure bounds it above the
  // mineral oil's own vapour pressure, which is lower); c_v = 1 %: at 1 % of p_gas above p_v the
  // released gas is about 4.6 % of the line's volume.
  p.vapour_pressure = 0.01 * p_atm;
  p.gas_release_pressure = 0.3 * p_atm;
  p.gas_release_compliance = 0.01;
  return p;
}

void set_charge_pressure(parameters& p, double p_charge) {
  p.p_charge = p_charge;
  p.charge_relief_override = 0.1 * p_charge;
}

parameters from_design(const dynamics_setup& s, const design::design& d, double M_c, double p_atm) {
  parameters p = from_setup(s, M_c, d.pump.construction == pump_construction::bent_axis, p_atm);
  if (d.rv.Q_max > 0) p.relief_flow = d.rv.Q_max;  // the selected valve's rated flow (catalogue)
  p.eta_vp = d.pump.eta_v > 0 ? d.pump.eta_v : 1.0;
  p.eta_mp = d.pump.eta_m > 0 ? d.pump.eta_m : 1.0;
  p.pump_rated_pressure = d.pump.p_max;
  if (d.mot) {
    p.motor_rated_speed = d.mot->n_max;
    p.motor_rated_pressure = d.mot->p_max;
  }
  if (d.charge) {
    // The charged loop (issue 20): the selected charge pump's flow and its relief's setting.
    p.charge_flow = d.charge->flow;
    set_charge_pressure(p, d.charge->pressure);
  }
  if (d.pump.ctrl && d.pump.ctrl->T_swivel > 0 && p.phi_max > 0)
    p.swivel_rate_max = p.phi_max / d.pump.ctrl->T_swivel;
  return p;
}

}  // namespace hstcad::dynamics::large_signal
