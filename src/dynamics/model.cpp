// The linear HST model (thesis §4.1.4–4.1.5); see model.hpp for the element list.
#include "dynamics/model.hpp"

#include <cmath>

#include "core/error.hpp"

namespace hstcad::dynamics {

namespace {

// Callers validate user input; these only catch a parameter set that was never filled in or
// that would divide by zero and silently put inf/NaN into A.
void check_parameters(const hst_parameters& p) {
  const double all[] = {p.J, p.B, p.M, p.D_m, p.eta_m, p.eta_v, p.beta_e, p.V, p.K_q, p.K_s, p.tau_p, p.K_p};
  for (double v : all) HSTCAD_CHECK(std::isfinite(v), "HST model parameter is not finite");
  HSTCAD_CHECK(p.J > 0, "HST model needs J > 0");
  HSTCAD_CHECK(p.V > 0, "HST model needs V > 0");
  HSTCAD_CHECK(p.eta_v > 0, "HST model needs eta_v > 0");
  HSTCAD_CHECK(p.tau_p > 0, "HST model needs tau_p > 0");
}

}  // namespace

linear_model uncompensated(const hst_parameters& p) {
  check_parameters(p);
  linear_model m;
  auto& A = m.A;
  A(0, 0) = -p.B / p.J;                           // eq. 4.19: viscous friction [1/s]
  A(0, 1) = p.D_m * p.eta_m / p.J;                // eq. 4.19: torque from pressure [rad/(s2*Pa)]
  A(1, 0) = -p.D_m * p.beta_e / (p.V * p.eta_v);  // eq. 4.20: motor flow compresses [Pa/rad]
  A(1, 2) = p.beta_e / p.V;                       // eq. 4.20: pump flow compresses [Pa/m3]
  A(2, 2) = -1.0 / p.tau_p;                       // eq. 4.21: pump control lag [1/s]
  m.B(2) = p.K_s * p.K_q / p.tau_p;               // eq. 4.21 [m3/(s2*A)]
  m.C(0) = -1.0 / p.J;                            // eq. 4.19: load torque brakes [1/(kg*m2)]
  return m;
}

linear_model compensated(const hst_parameters& p) {
  linear_model m = uncompensated(p);
  // eq. 4.25 with ṗ_i of eq. 4.20 substituted (eq. 4.26/4.27 as corrected in docs/thesis-corrections.md): the
  // pressure feedback K_p·p_i acts on the swivel angle, so ṗ_i's terms reappear in q̇_p.
  const double kpkq = p.K_p * p.K_q;
  m.A(2, 0) = kpkq * p.D_m * p.beta_e / (p.V * p.eta_v);
  m.A(2, 1) = -kpkq / p.tau_p;
  m.A(2, 2) = -(1.0 / p.tau_p + kpkq * p.beta_e / p.V);
  return m;
}

linear_family thesis_family(const hst_parameters& p) {
  linear_family f;
  f.at = [p](double K_p) {
    hst_parameters q = p;
    q.K_p = K_p;
    return compensated(q);  // at K_p = 0 the elements of eq. 4.22 (the feedback terms vanish)
  };
  f.thesis = true;
  f.source = "eq. 4.22 / 4.27";
  return f;
}

}  // namespace hstcad::dynamics
