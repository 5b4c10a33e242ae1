#include "dynamics/reachable_speed.hpp"

#include <algorithm>

#include "dynamics/parameters.hpp"

namespace hstcad::dynamics {

double steady_speed(const hst_parameters& p, double u, double phi_cap) {
  const double Dm_eta_m = p.D_m * p.eta_m;  // [m3/rad]: Δp = (M + B·ω)/(D_m·η_m), eq. 4.19 at rest
  // eq. 4.16, 4.17/4.24 and 4.20 at rest: K_q·(K_s·u − K_p·Δp) = D_m·ω/η_v, solved for ω [rad/s].
  const double omega_free =
      p.K_q * (p.K_s * u - p.K_p * p.M / Dm_eta_m) / (p.D_m / p.eta_v + p.K_q * p.K_p * p.B / Dm_eta_m);
  // The swivel φ = D_m·ω/(η_v·K_q) within [0, φ_cap] (eq. 4.16, 4.20): full swivel gives at most
  // K_q·φ_cap·η_v/D_m; a swivel at zero holds the motor at rest [rad/s].
  const double omega_cap = p.K_q * phi_cap * p.eta_v / p.D_m;
  return std::clamp(omega_free, 0.0, omega_cap);
}

reachable_speed reach(const hst_parameters& p, double U_max, double phi_cap, double design_speed) {
  reachable_speed r;
  r.known = U_max > 0;
  if (!r.known) return r;
  r.U_max = U_max;
  r.phi_cap = phi_cap;
  r.design_speed = design_speed;
  r.design_load_pressure = (p.M + p.B * design_speed) / (p.D_m * p.eta_m);  // eq. 4.19 at rest
  hst_parameters unc = p;
  unc.K_p = 0;
  r.uncompensated = steady_speed(unc, U_max, phi_cap);
  r.compensated = steady_speed(p, U_max, phi_cap);
  if (r.uncompensated >= design_speed * (1 - 1e-9) && r.design_load_pressure > 0) {
    // K_q·(K_s·U_max − K_p·Δp_m) = D_m·Ω_m/η_v (eq. 4.16, 4.17/4.24, 4.20 at Ω_m), solved for K_p.
    const double K_p = (p.K_s * U_max - p.D_m * design_speed / (p.eta_v * p.K_q)) / r.design_load_pressure;
    r.K_p_max = std::max(K_p, 0.0);
    hst_parameters at = p;
    at.K_p = *r.K_p_max;
    r.zeta_at_K_p_max = estimate(at).zeta;  // eq. B.9/B.10, the formula tune_K_p solves
  }
  return r;
}

}  // namespace hstcad::dynamics
