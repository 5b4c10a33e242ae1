// The large-signal model's parameters from a design's dynamics setup (docs/dynamics.md §9.2).
// Compiled as C++20 with the rest of the module; large_signal.cpp is C++17 (see CMakeLists.txt).
#include <cmath>
#include <limits>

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
  p.kappa = 1.4;  // eq. 4.9, adiabatic, as the linear model's default
  p.p_atm = p_atm;
  p.P_set = s.relief_setting;
  p.relief_override = 0.1 * s.relief_setting;
  p.relief_flow = s.Q_pump_max;
  using units::display::bar;
  p.p_charge = 20 * bar;
  p.check_cracking = 0.5 * bar;
  p.check_conductance = s.Q_pump_max / (1 * bar);
  p.omega_smooth = 0.01 * std::abs(s.op.Omega_0);
  return p;
}

}  // namespace hstcad::dynamics::large_signal
