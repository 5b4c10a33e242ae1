// Pressure losses of the designed circuit (§2.3.5–2.3.8, §3.4): the thesis's subroutine LOSS
// applied to each line in turn, the directional valve paths and the filter, then the totals,
// the pump pressure, the relief setting and the power (§3.2 steps 9–13).
//
// Every item has a loss coefficient K with Δp = K·Q² at its own flow. Pipe lines (eq. 2.23):
//   K = (f·L/d + K_T·n_T + K_L·n_L + K_c + K_e) · ρ/(2A²),
//   f = 64/Re (Re < 2500, eq. 2.24) or 0.332·Re^-0.25 (eq. 2.25), Re = 4Q/(π d ν) (eq. 2.26).
// Directional valve paths: Δp by the cubic fit of eq. 2.20, K = Δp/Q² its parabolic equivalent.
// Filter: Δp = K_f·Q² (eq. 2.22).
#pragma once

#include <string>
#include <vector>

#include "design/select.hpp"

namespace hstcad::losses {

enum class regime { none, laminar, turbulent };
std::string to_string(regime r);

/// One row of the loss table.
struct loss_item {
  std::string id;            ///< suction, delivery, valve_p_a, line_a, line_b, valve_b_t, return, filter
  std::string label;         ///< e.g. "L1 suction line"
  bool pipe = false;         ///< a pipe line (the pipe fields below are set)
  bool return_side = false;  ///< carries the return flow (corrected by eq. 3.2 or η_v)
  double Q = 0;              ///< flow through the item [m3/s]
  // Pipe lines only:
  double L = 0;  ///< length [m]
  int n_T = 0, n_L = 0;
  double d = 0;   ///< inner diameter [m]
  double v = 0;   ///< mean velocity [m/s]
  double Re = 0;  ///< Reynolds number (eq. 2.26) [-]
  regime flow_regime = regime::none;
  double f = 0;              ///< friction factor (eq. 2.24/2.25) [-]
  double K_pipe = 0;         ///< f·L/d [-]
  double K_joints = 0;       ///< K_T·n_T + K_L·n_L [-]
  double K_contraction = 0;  ///< [-]
  double K_expansion = 0;    ///< [-]
  // Every item:
  double coefficient = 0;  ///< K with Δp = K·Q² [Pa*s2/m6]
  double dp = 0;           ///< pressure loss [Pa]
  /// The charged loop only: the direction of travel the row belongs to, 'A' (line A high), 'B'
  /// (line B high), or 'C' (the charge circuit and the case drain); 0 in the thesis layout.
  char direction = 0;
};

struct loss_table {
  double nu = 0;  ///< viscosity the table was computed at [m2/s]
  std::vector<loss_item> items;
  double total = 0;              ///< every loss but the suction line's [Pa]
  double total_coefficient = 0;  ///< K_t of eq. 3.1, ΔP_t = K_t·Q_p² [Pa*s2/m6]
  double return_correction = 0;  ///< factor on return-side coefficients in K_t [-]
  double delivery_side = 0;      ///< Σ losses on the pump side of the actuator [Pa]
  double return_side = 0;        ///< Σ losses on the return side [Pa]
  double inlet_pressure = 0;     ///< absolute pressure at the pump inlet [Pa]
  double pump_pressure = 0;      ///< eq. 2.28, gauge [Pa]
  double relief_setting = 0;     ///< relief_factor × pump pressure [Pa]
  double hydraulic_power = 0;    ///< eq. 2.27, ΔP_p·Q_p [W]
  double shaft_power = 0;        ///< eq. 2.17/2.18, ΔP_p·Q_p/η_t, plus the charge pump's [W]
  // The charged loop only (0 in the thesis layout):
  double pump_pressure_a = 0;  ///< ΔP_p with line A high (eq. 2.28) [Pa]
  double pump_pressure_b = 0;  ///< ΔP_p with line B high (eq. 2.28) [Pa]
  double charge_outlet = 0;    ///< charge pump outlet, gauge: charge pressure + filter loss [Pa]
  double charge_power = 0;     ///< the charge pump's shaft power, in shaft_power (eq. 2.17) [W]
};

/// The loss of one pipe line (thesis subroutine LOSS, eq. 2.23–2.26).
loss_item pipe_loss(std::string id, std::string label, const line_layout& layout, double d, double Q,
                    double nu, double rho, double K_c, double K_e, const design_rules& rules);

/// §3.2 steps 9–13 at viscosity `nu` [m2/s] (the case's oil viscosity, or one of a sweep). In the
/// charged loop: the loop in both directions of travel (A high, then B high; the pump pressure is
/// the larger), the charge circuit, and the charge pump's power in the shaft power.
loss_table tabulate(const case_file& c, const design::design& d, double nu);

/// The table at each viscosity of a sweep (§5.1).
std::vector<loss_table> sweep(const case_file& c, const design::design& d, const viscosity_sweep& s);

}  // namespace hstcad::losses
