// Zero-order-hold discretisation of ẋ = A·x + B·u + C·m (thesis §4.2, Appendix C):
//
//   x((k+1)T) = G·x(kT) + H·u(kT) + Q·m(kT)                          (eq. 4.36)
//   G = e^{AT} (eq. 4.33),  H = ∫₀ᵀ e^{Aτ} dτ·B (eq. 4.34),  Q = ∫₀ᵀ e^{Aτ} dτ·C (eq. 4.35)
//
// computed exactly, all three at once, as the exponential of the augmented matrix
//   M = [[A, B, C], [0, 0, 0], [0, 0, 0]]·T,   e^M = [[G, H, Q], [0, I, 0], [0, 0, I]]
// (Van Loan 1978). The HST's A mixes entries of 1e-9 and 1e12 in SI, so the states are first
// scaled by S = diag(s) (default: rad/s, bar, L/s), the exponential is taken of the scaled
// matrix, and the result is scaled back: G = S⁻¹·G_s·S, H = S⁻¹·H_s, Q = S⁻¹·Q_s.
#pragma once

#include "dynamics/model.hpp"

namespace hstcad::dynamics {

struct discrete_model {
  mat3 G = mat3::Identity();
  vec3 H = vec3::Zero();
  vec3 Q = vec3::Zero();
  double T = 0;  ///< step size [s]
};

/// The default state scaling: ω in rad/s, p in bar, q in L/s.
inline vec3 default_scaling() {
  return vec3(1.0, 1e-5, 1e3);
}

/// eq. 4.33–4.36 for step size T [s] > 0.
discrete_model discretize(const linear_model& m, double T, const vec3& scale = default_scaling());

}  // namespace hstcad::dynamics
