// The speed the drive can reach (issue 21, item 10): the steady motor speed at full control
// current U_max = I_max − I_0 (eq. B.1) and the design load, from the linear model of §4.1 at
// rest, without and with pressure compensation, beside the design speed.
//
// At rest eq. 4.19 gives the load pressure Δp = (M + B·ω)/(D_m·η_m), eq. 4.20 the pump flow
// q_p = D_m·ω/η_v, eq. 4.16 q_p = K_q·φ, and eq. 4.17 with the compensation of eq. 4.24 the
// swivel φ = K_s·u − K_p·Δp. Solved for ω:
//
//   ω = K_q·(K_s·u − K_p·M/(D_m·η_m)) / (D_m/η_v + K_q·K_p·B/(D_m·η_m))
//
// with φ kept within [0, φ_cap], φ_cap = tan φ_max (swash plate) or sin φ_max (bent axis): the
// φ of the linear model is the secant variable of K_s = tan φ_max/U_max (eq. B.5, B.7), so that
// φ_cap is the pump at full swivel, q_p = K_q·φ_cap. Compensation takes K_p·Δp off the swivel, so
// a large K_p (a stiff damping target, eq. B.9/B.10) can leave the design speed out of reach: the
// largest K_p that still reaches it is the K_p at which the compensated ω equals it.
#pragma once

#include <optional>

#include "dynamics/model.hpp"

namespace hstcad::dynamics {

struct reachable_speed {
  bool known = false;               ///< the pump's control range is known (U_max > 0): the rest is set
  double U_max = 0;                 ///< full control current above I_0 (eq. B.1) [A]
  double phi_cap = 0;               ///< the swivel of the linear model at full swivel, tan or sin φ_max [-]
  double design_speed = 0;          ///< Ω_m, the design's updated motor speed [rad/s]
  double design_load_pressure = 0;  ///< Δp at the design speed, (M + B·Ω_m)/(D_m·η_m) (eq. 4.19) [Pa]
  double uncompensated = 0;         ///< steady speed at U_max without compensation [rad/s]
  double compensated = 0;           ///< ... with the chosen K_p [rad/s]
  /// The largest K_p with which the compensated drive still reaches the design speed [rad/Pa];
  /// none when the uncompensated drive does not reach it either, or when no K_p limits it
  /// (a design load pressure ≤ 0).
  std::optional<double> K_p_max;
  double zeta_at_K_p_max = 0;  ///< the damping ratio K_p_max gives, eq. B.9/B.10 [-]
  /// The compensated drive reaches the design speed (to 1e-9 of it).
  bool reaches_design_speed() const { return compensated >= design_speed * (1 - 1e-9); }
};

/// The steady motor speed at control current u [A] above I_0 with p.K_p (0: uncompensated),
/// the swivel kept within [0, φ_cap] (see above) [rad/s].
double steady_speed(const hst_parameters& p, double u, double phi_cap);

/// The reachable speeds at U_max [A] against the design speed Ω_m [rad/s], and the largest K_p
/// that reaches Ω_m with its damping ratio.
reachable_speed reach(const hst_parameters& p, double U_max, double phi_cap, double design_speed);

}  // namespace hstcad::dynamics
