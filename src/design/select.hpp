// Component selection: the thesis's design algorithm, §3.2 steps 1–8, with the models of §2.3.
//
// Each family's choice is the smallest catalogue entry (cylinder by piston area, motor and pump
// by displacement, pipe by bore, valves by nominal size, filter by rated flow) that satisfies
// every rule; every entry of the requested kind is kept as a candidate with the margin by which
// it meets or misses each rule (the thesis's "see all possible solutions together", §VI iii).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"
#include "units/display.hpp"

namespace hstcad::design {

/// One design rule applied to one catalogue entry: actual >= limit (at_least) or <= limit.
struct rule_check {
  std::string rule;      ///< what the rule says, with its thesis reference
  double actual = 0;     ///< the entry's value [SI]
  double limit = 0;      ///< the requirement [SI]
  bool at_least = true;  ///< true: actual must be >= limit; false: <= limit
  /// The unit the check is printed in, e.g. L/min; the values stay SI, in the SI unit of its
  /// dimension (m3/s).
  units::display::display_unit unit = units::display::one;

  bool ok() const { return at_least ? actual >= limit : actual <= limit; }
  /// Relative margin: (actual − limit)/limit for ">=", (limit − actual)/limit for "<=".
  double margin() const { return at_least ? (actual - limit) / limit : (limit - actual) / limit; }
};

/// A catalogue entry considered for one role, with every rule checked.
struct candidate {
  std::string id;
  bool chosen = false;
  std::vector<rule_check> checks;
  bool feasible() const {
    for (const auto& c : checks)
      if (!c.ok()) return false;
    return true;
  }
};

/// The candidates of one role ("pump", "delivery_pipe", ...), in size order.
struct family_candidates {
  std::string role;
  std::vector<candidate> entries;
  std::string family;  ///< the catalogue family they come from ("pipes", "tubes", ...)
};

/// The charge circuit of the charged loop (case.loop = "charged", issue 20): a fixed pump on the
/// main pump's shaft that makes up the loop's leakage through the make-up check valves and holds
/// the low line at the charge pressure (§2.2, Fig. 2.3–2.4), with its suction line, its filter,
/// its relief valve, and the loop's flushing valve and case drain line when the case has them.
struct charge_design {
  catalogue::pump pump;            ///< from the pumps catalogue: fixed gear pumps
  double flow = 0;                 ///< delivered charge flow D_c·n·η_v (eq. 2.16) [m3/s]
  double pressure = 0;             ///< charge relief setting, gauge [Pa]
  double power = 0;                ///< shaft power (p_c + Δp_filter)·Q_c/(η_v·η_m) (eq. 2.17, 2.22) [W]
  double Q_max = 0;                ///< the main pump's maximum flow D_p·n (eq. 2.15) [m3/s]
  double fraction = 0;             ///< the share of Q_max the charge pump must deliver (§2.2) [-]
  double Q_leak = 0;               ///< leakage of the loop: (1−η_v,p)·D_p·n + (1−η_v,m)·Q_p [m3/s]
  double Q_flushing = 0;           ///< flow the loop flushing valve takes from the low line; 0: none [m3/s]
  double Q_required = 0;           ///< max(fraction·Q_max, Q_leak + Q_flushing) [m3/s]
  catalogue::pipe suction;         ///< tank to the charge pump (§2.3.4 i)
  catalogue::filter filter;        ///< charge filter, on the charge pump's outlet
  catalogue::relief_valve relief;  ///< charge relief valve
  catalogue::relief_valve check;   ///< each of the two make-up check valves
  std::optional<catalogue::pipe> drain;  ///< case drain line, when the case has [layout.drain]
  double Q_drain = 0;                    ///< flow of the case drain line [m3/s]
};

/// A rotational load shifted to the motor shaft (eq. 2.3–2.8). J includes the chosen motor.
struct shifted_load {
  double N = 1;        ///< gear ratio [-]
  double J = 0;        ///< eq. 2.3 [kg*m2]
  double B = 0;        ///< eq. 2.4 [N*m*s/rad]
  double M = 0;        ///< eq. 2.5 [N*m]
  double Omega_m = 0;  ///< eq. 2.7 motor speed [rad/s]
  double M_m = 0;      ///< eq. 2.8 torque the motor must give, M + B·Ω_m [N*m]
};

struct design {
  circuit_kind circuit = circuit_kind::open;
  actuator_kind actuator = actuator_kind::cylinder;
  double p_s = 0;  ///< rated system pressure [Pa]

  std::optional<catalogue::cylinder> cyl;
  double A_p = 0;    ///< piston area [m2]
  double A_ann = 0;  ///< annulus (rod side) area [m2]
  std::optional<catalogue::motor> mot;
  std::optional<shifted_load> shifted;

  double p_load = 0;  ///< pressure the load needs at the actuator (eq. 2.10 / 2.13) [Pa]
  double Q_req = 0;   ///< flow the actuator needs at full speed (eq. 2.11 / 2.14) [m3/s]

  catalogue::pump pump;
  double Q_th = 0;        ///< theoretical pump flow D_p·Ω_p (eq. 2.15) [m3/s]
  double Q_p = 0;         ///< actual pump flow: D_p·Ω_p·η_v (eq. 2.16, fixed) or Q_req (variable) [m3/s]
  double Q_ret = 0;       ///< return flow: Q_p·A_ann/A_p (cylinder) or Q_p·η_v (motor) [m3/s]
  double v_forward = 0;   ///< updated cylinder speed, extending [m/s]
  double v_backward = 0;  ///< updated cylinder speed, retracting [m/s]
  double Omega_m = 0;     ///< updated motor speed [rad/s]

  /// The thesis layout: L1, L2, L5. The charged loop: `suction` is the charge pump's, `delivery` and
  /// `ret` are copies of line_a and line_b (the dynamic model's delivery line is line A).
  catalogue::pipe suction, delivery, ret;
  loop_layout loop = loop_layout::thesis;
  /// The charged loop's lines: pump port A to the motor and back from it to port B, both sized and
  /// rated as delivery lines (§2.3.4); nullopt in the thesis layout.
  std::optional<catalogue::pipe> line_a, line_b;
  std::optional<charge_design> charge;  ///< the charge circuit; nullopt in the thesis layout
  /// The highest pressure a loop line sees, gauge: relief_factor·p_s, the highest relief setting,
  /// over the charge pressure in the low line the cross-port relief valve opens into [Pa]; 0 in the
  /// thesis layout.
  double p_loop_max = 0;
  std::optional<catalogue::directional_valve> dv;
  catalogue::relief_valve rv;  ///< the relief valve; in the charged loop each cross-port relief valve
  catalogue::filter filter;    ///< the return filter; in the charged loop the charge filter

  std::vector<family_candidates> candidates;
};

/// Shifted load parameters (eq. 2.3–2.8) for a motor of inertia J_m.
shifted_load shift_load(const rotational_load& load, double J_m);

/// Runs §3.2 steps 1–8. Throws infeasible_error naming the family, the requirement and the
/// closest entry when no catalogue entry satisfies every rule.
design select(const case_file& c, const catalogue::library& lib);

}  // namespace hstcad::design
