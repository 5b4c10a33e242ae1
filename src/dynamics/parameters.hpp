// The parameters of the dynamic model, derived from the design and the case (thesis §4.1,
// Appendix B, Table 5.1) or given outright in the case's [dynamics] table:
//
//   J, B, M            eq. 2.3–2.5 (shifted to the motor, with the chosen motor's inertia)
//   D_m, η_m, η_v      the chosen motor
//   β_e                1/β_e = 1/β_o + 1/β_p + s/β_a (eq. 4.8), β_p = t·E/D (eq. 4.10, D the
//                      bore of the delivery pipe), β_a = P or 1.4·P (eq. 4.9, P the rated
//                      pressure unless the case names another)
//   V                  the delivery pipe's volume π/4·d²·L plus the volumes the case adds
//   K_q, K_s           Q_p,max/tan φ_max, tan φ_max/U_max (swash plate, eq. B.2, B.5) or with
//                      sin (bent axis, eq. B.6, B.7); Q_p,max = D_p·n·η_v, U_max = I_max − I_0 (B.1)
//   τ_p                T_swivel/4 (eq. B.8, the smallest time constant it allows)
//   K_p                given, or tuned for a target damping ratio by eq. B.9/B.10
// and the operating point: Ω_0 = N·Ω_l,0, P_0 = (M + B·Ω_0)/(D_m·η_m), and the currents that
// hold it without and with pressure compensation; the speed the drive reaches at full current
// (reachable_speed.hpp) and the components' ratings (ratings.hpp).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "dynamics/model.hpp"
#include "dynamics/ratings.hpp"
#include "dynamics/reachable_speed.hpp"
#include "dynamics/simulate.hpp"
#include "losses/losses.hpp"

namespace hstcad::dynamics {

/// One row of the Table 5.1-style parameter table.
struct parameter_row {
  std::string key;     ///< results.json key, e.g. "inertia_kg_m2"
  std::string symbol;  ///< e.g. "J"
  std::string label;   ///< e.g. "inertia shifted to the motor"
  double si = 0;       ///< value [SI]
  std::string unit;    ///< SI unit, e.g. "kg*m2"
  bool given = false;  ///< given in the case (true) or derived (false)
  std::string source;  ///< equation or origin, e.g. "eq. 2.3"
};

struct operating_point {
  double Omega_0 = 0;  ///< motor speed [rad/s]
  double P_0 = 0;      ///< motor inlet pressure (eq. 2.13 at Ω_0) [Pa]
  double U_0 = 0;      ///< control current that holds Ω_0 without compensation [A]
  double U_0c = 0;     ///< ... with pressure compensation (steady state of eq. 4.24) [A]
  double Q_0 = 0;      ///< pump flow that holds Ω_0, D_m·Ω_0/η_v (eq. 4.20 at rest) [m3/s]
};

struct dynamics_setup {
  hst_parameters p;
  operating_point op;
  double U_rated = 0;  ///< current at the design speed, uncompensated (Table 5.1 "U") [A]
  double U_m = 0;      ///< basis of % current steps (Table 5.1 "U_m") [A]
  bool U_m_given = false;
  double relief_setting = 0;  ///< [Pa], absolute as P_0
  bool relief_given = false;
  double T = 1e-3;  ///< step size [s]
  /// How the linear runs clip at the relief setting (simulate.hpp): exact unless the case asks
  /// for the thesis's per-step clip.
  clip_method clip = clip_method::exact;
  bool K_p_tuned = false;
  double target_damping = 0;  ///< ζ the K_p was tuned for [-]
  std::string K_p_source;     ///< how it was tuned, where not by eq. B.9/B.10 (kp_tuner)
  // Intermediates of the derivation, for the report (0 when the result was given).
  double beta_o = 0, beta_p = 0, beta_a = 0, air_fraction = 0;
  double Q_pmax = 0, phi_max = 0, U_max = 0;
  /// The pump's flow at full swivel, D_p·n·η_v, whatever the control data [m3/s]: the limit
  /// `pump_flow_max` of the runs (equal to Q_pmax where the pump has control data).
  double Q_pump_max = 0;
  /// The loss table's K_t of eq. 3.1, ΔP_t = K_t·Q_p², at the case's viscosity: the lines' loss,
  /// which the dynamic model leaves out; a duty cycle estimates its energy from it [Pa*s2/m6].
  double K_t = 0;
  std::vector<parameter_row> table;
  /// The speed the drive reaches at full control current, beside the design speed (eq. 4.16–4.24
  /// at rest); not known for a pump without control data.
  reachable_speed reach;
  /// The ratings of the selected pipes, pump, motor and relief valve that the large-signal runs
  /// are checked against (ratings.hpp).
  component_ratings ratings;
};

/// A K_p tuned for the target damping on another model than eq. B.9/B.10 (the charged layout's
/// Jacobian, runs.cpp), with what the parameter table says of it.
struct kp_tuning {
  double K_p = 0;      ///< [rad/Pa]
  std::string source;  ///< e.g. "the Jacobian (charged layout) for zeta = 0.7"
};
using kp_tuner = std::function<kp_tuning(const dynamics_setup&)>;

/// Derives every parameter not given. Throws input_error naming the [dynamics] key that is
/// missing or non-physical (V ≤ 0, τ_p ≤ 0, η outside (0, 1], a pump without control data).
/// Where the case tunes K_p (target_damping) and `tuner` is given, K_p is first tuned by
/// eq. B.9/B.10, then by `tuner` on the setup that K_p gives (the operating point does not depend
/// on it), and the currents that depend on K_p (U_0c, U_m) follow the second.
dynamics_setup derive(const case_file& c, const design::design& d, const losses::loss_table& t,
                      const kp_tuner& tuner = {});

/// K_p such that eq. B.9/B.10 (τ_p neglected) give damping ratio ζ; 0 if B/J alone damps more.
double tune_K_p(const hst_parameters& p, double zeta);

/// Appendix B estimates (τ_p neglected): natural frequency [rad/s] and damping ratio [-].
struct appendix_b_estimate {
  double omega_0 = 0;
  double zeta = 0;
};
appendix_b_estimate estimate(const hst_parameters& p);

}  // namespace hstcad::dynamics
