// ZOH discretisation by one exponential of the augmented matrix (eq. 4.33–4.36, Van Loan 1978).
//
// The exponential is Eigen's MatrixFunctions `.exp()`: scaling and squaring with a Padé
// approximant of degree 3..13 chosen from the 1-norm (Higham 2005), backward stable for the
// matrix it is given. That is what the thesis's DISCR3 did by hand (Padé plus doubling), with
// a better degree/squaring choice, so there is no reason to write our own. Its choice depends
// on ‖M‖₁, which in SI is dominated by β_e/V ≈ 6e11 Pa/m3 — a coupling, not a time scale. In
// the scaled states (rad/s, bar, L/s) the entries reflect the real dynamics, ‖M_s‖₁ is a few
// units at T = 1 ms, and the exponential needs few squarings (each squaring can amplify
// rounding by up to ‖e^{M/2^s}‖²).
#include "dynamics/discretize.hpp"

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/error.hpp"

namespace hstcad::dynamics {

discrete_model discretize(const linear_model& m, double T, const vec3& scale) {
  HSTCAD_CHECK(std::isfinite(T) && T > 0, "discretize needs a finite step size T > 0");
  HSTCAD_CHECK(m.A.allFinite() && m.B.allFinite() && m.C.allFinite(), "discretize needs a finite model");
  HSTCAD_CHECK(scale.allFinite() && (scale.array() > 0).all(),
               "discretize needs finite positive state scales");

  // x_s = S·x: A_s = S·A·S⁻¹, B_s = S·B, C_s = S·C.
  using mat5 = Eigen::Matrix<double, 5, 5>;
  mat5 M = mat5::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) M(i, j) = scale(i) * m.A(i, j) / scale(j) * T;
    M(i, 3) = scale(i) * m.B(i) * T;
    M(i, 4) = scale(i) * m.C(i) * T;
  }
  const mat5 E = M.exp();  // [[G_s, H_s, Q_s], [0, I, 0], [0, 0, I]]

  discrete_model d;
  d.T = T;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) d.G(i, j) = E(i, j) * scale(j) / scale(i);  // eq. 4.33
    d.H(i) = E(i, 3) / scale(i);                                            // eq. 4.34
    d.Q(i) = E(i, 4) / scale(i);                                            // eq. 4.35
  }
  // A finite stable model gives a finite exponential; overflow means a model that should not
  // have reached here (an unstable A with a long step).
  HSTCAD_CHECK(d.G.allFinite() && d.H.allFinite() && d.Q.allFinite(),
               "discretize produced a non-finite G, H or Q");
  return d;
}

}  // namespace hstcad::dynamics
