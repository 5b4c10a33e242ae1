// The thesis's linear model written out from its twelve parameters, for tests that check the
// program against it: eq. 4.19–4.21 and, for the compensated pump, eq. 4.24, in the states
// [ω, Δp, φ_s]; its transfer function ω/u and that function's value and slope at s = 0.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <complex>

#include "dynamics/parameters.hpp"

namespace hstcad::test {

/// The thesis's linear model (eq. 4.19–4.21, and 4.24 for the compensated pump) in the states
/// [ω, Δp, φ_s], written out from its twelve parameters, and its input vector for u.
struct thesis_linear {
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  thesis_linear(const dynamics::hst_parameters& L, bool compensated) {
    const double beta_V = L.beta_e / L.V;
    const double Kp = compensated ? L.K_p : 0.0;
    // J·ω̇ = D_m·η_m·Δp − B·ω − M;  V/β·Δṗ = K_q·(φ_s − K_p·Δp) − D_m·ω/η_v;  τ_p·φ̇_s = K_s·u − φ_s
    A << -L.B / L.J, L.D_m * L.eta_m / L.J, 0,                            //
        -beta_V * L.D_m / L.eta_v, -beta_V * L.K_q * Kp, beta_V * L.K_q,  //
        0, 0, -1 / L.tau_p;
    b << 0, 0, L.K_s / L.tau_p;
  }
  /// G(0) and G'(0) of ω/u: −c·A⁻¹·b and −c·A⁻²·b with c = [1 0 0].
  double gain() const { return -(A.inverse() * b)(0); }
  double gain_slope() const { return -(A.inverse() * A.inverse() * b)(0); }
  double slowest_rate() const {
    const Eigen::EigenSolver<Eigen::Matrix3d> es(A);
    double r = 1e300;
    for (int k = 0; k < 3; ++k) r = std::min(r, -es.eigenvalues()(k).real());
    return r;
  }
  /// G(jω) = c·(jωI − A)⁻¹·b [rad/(s*A)].
  std::complex<double> at(double omega) const {
    const Eigen::Matrix3cd M =
        std::complex<double>(0, omega) * Eigen::Matrix3cd::Identity() - A.cast<std::complex<double>>();
    return (M.inverse() * b.cast<std::complex<double>>())(0);
  }
};

}  // namespace hstcad::test
