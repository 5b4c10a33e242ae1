// The linear model of the variable-pump / fixed-motor HST about an operating point (thesis
// §4.1.4, §4.1.5): state x = [ω_m, p_i, q_p] (motor speed [rad/s], motor inlet pressure [Pa],
// pump flow [m3/s], all deviations), input u (pump control current [A]), disturbance m (load
// torque [N*m]):
//
//   ẋ = A·x + B·u + C·m                                              (eq. 4.23 / 4.28)
//
// Uncompensated (eq. 4.19–4.22):
//   a11 = −B/J, a12 = D_m·η_m/J, a21 = −D_m·β_e/(V·η_v), a23 = β_e/V, a33 = −1/τ_p,
//   b3 = K_s·K_q/τ_p, c1 = −1/J.
// Pressure compensated (eq. 4.25 with eq. 4.20 substituted; eq. 4.26/4.27 as corrected in
// docs/thesis-corrections.md#eq-426427-the-compensated-model): the same plus
//   a31 = K_p·K_q·D_m·β_e/(V·η_v), a32 = −K_p·K_q/τ_p, a33 = −(1/τ_p + K_p·K_q·β_e/V).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>

namespace hstcad::dynamics {

using mat3 = Eigen::Matrix3d;
using vec3 = Eigen::Vector3d;

/// The parameters of the linear model (the starred rows of Table 5.1), SI.
struct hst_parameters {
  double J = 0;       ///< inertia shifted to the motor (eq. 2.3) [kg*m2]
  double B = 0;       ///< viscous friction shifted to the motor (eq. 2.4) [N*m*s/rad]
  double M = 0;       ///< load torque shifted to the motor (eq. 2.5) [N*m]
  double D_m = 0;     ///< motor displacement [m3/rad]
  double eta_m = 0;   ///< motor mechanical efficiency [-]
  double eta_v = 0;   ///< motor volumetric efficiency [-]
  double beta_e = 0;  ///< equivalent bulk modulus (eq. 4.8) [Pa]
  double V = 0;       ///< oil volume of the delivery line [m3]
  double K_q = 0;     ///< pump flow gain (eq. B.2/B.6) [m3/(rad*s)]
  double K_s = 0;     ///< pump control gain (eq. B.5/B.7) [rad/A]
  double tau_p = 0;   ///< pump control time constant (eq. B.8) [s]
  double K_p = 0;     ///< pressure compensation gain (§4.1.5, Appendix B.3) [rad/Pa]
};

/// ẋ = A·x + B·u + C·m.
struct linear_model {
  mat3 A = mat3::Zero();
  vec3 B = vec3::Zero();  ///< input column (u in A)
  vec3 C = vec3::Zero();  ///< disturbance column (m in N*m)
};

/// eq. 4.22.
linear_model uncompensated(const hst_parameters& p);

/// eq. 4.27 with the corrected elements of docs/thesis-corrections.md#eq-426427-the-compensated-model.
linear_model compensated(const hst_parameters& p);

/// The linear model as a function of the compensation gain K_p [rad/Pa] (K_p = 0: the
/// uncompensated model), for the poles, the Bode responses, the K_p chart and the linear runs.
/// The thesis layout's is eq. 4.22 / 4.27 from the twelve parameters; the charged layout's is the
/// Jacobian of its large-signal model (linearise.hpp, docs/dynamics.md §9.9).
struct linear_family {
  std::function<linear_model(double K_p)> at;
  bool thesis = true;  ///< eq. 4.22 / 4.27 (else the Jacobian)
  std::string source;  ///< what the models are, for the outputs
};

/// eq. 4.22 / 4.27 with the parameters of `p` and the K_p given.
linear_family thesis_family(const hst_parameters& p);

}  // namespace hstcad::dynamics
