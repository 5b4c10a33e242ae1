// The large-signal model's Jacobian as the linear model; see linearise.hpp and docs/dynamics.md §9.9.
#include "dynamics/linearise.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace hstcad::dynamics::large_signal {

linear_model linearise(const parameters& p0, const effects& e, double K_p) {
  parameters p = p0;
  p.lin.K_p = K_p;
  // A small-signal model does not see the control current's range: the thesis's compensated model
  // holds at an operating point whose current lies beyond I_max (the design speed out of reach
  // with that K_p, which reachable_speed reports), and so does its Jacobian. The swivel range
  // stays: beyond it the pump cannot deliver the operating flow at all.
  p.U_max = std::numeric_limits<double>::max();  // (finite: 0·U_max is the lower bound without over-centre)
  const bool comp = K_p != 0;
  const operating_state op = operating(p, e, comp);
  // The held line: the lower at the operating point (B when the load pressure is ≥ 0).
  const bool B_held = op.g_A >= op.g_B;
  const int f = B_held ? 1 : 2, h = B_held ? 2 : 1;  // indices in y = [ω, g_A, g_B, φ_s]
  const double sigma = B_held ? 1.0 : -1.0;

  // Central differences, each step 1e-6 of its state's scale: far inside every smoothing band of
  // the model (the leakage sign's 1 % of P_set, the friction's 1 % of Ω_0), so that the error is
  // the round-off's, about 1e-10 of each element.
  const std::vector<double> y0{op.omega, op.g_A, op.g_B, op.phi_s};
  const double P_scale = std::max({p.P_set, std::abs(op.g_A), std::abs(op.g_B), p.p_atm});
  const std::array<double, 4> scale{std::max(std::abs(op.omega), 1.0), P_scale, P_scale,
                                    std::max(p.phi_max, 0.1)};
  const auto rates = [&](const std::vector<double>& y, double u, double M_a) {
    return derivative(p, e, comp, op, y, u, M_a);
  };
  Eigen::Matrix4d J;   // ∂ẏ/∂y
  Eigen::Vector4d dq;  // ∂q_p/∂y
  for (int c = 0; c < 4; ++c) {
    const auto kc = static_cast<std::size_t>(c);
    const double step = 1e-6 * scale[kc];
    auto yp = y0, ym = y0;
    yp[kc] += step;
    ym[kc] -= step;
    const auto fp = rates(yp, op.u, op.M_a), fm = rates(ym, op.u, op.M_a);
    for (int r = 0; r < 4; ++r) {
      const auto kr = static_cast<std::size_t>(r);
      J(r, c) = (fp[kr] - fm[kr]) / (2 * step);
    }
    dq(c) = (fp[4] - fm[4]) / (2 * step);
  }
  const double hu = 1e-6 * std::max({p0.U_max, std::abs(op.u), 1e-3});
  const double hM = 1e-6 * std::max(std::abs(p.lin.M), 1.0);
  const auto up = rates(y0, op.u + hu, op.M_a), um = rates(y0, op.u - hu, op.M_a);
  const auto Mp = rates(y0, op.u, op.M_a + hM), Mm = rates(y0, op.u, op.M_a - hM);
  Eigen::Vector4d by, cy;
  for (int r = 0; r < 4; ++r) {
    const auto kr = static_cast<std::size_t>(r);
    by(r) = (up[kr] - um[kr]) / (2 * hu);
    cy(r) = (Mp[kr] - Mm[kr]) / (2 * hM);
  }

  // The held line at the charge circuit's equilibrium for the other states: ġ_h = 0 gives
  // δg_h = G·δz with G = −(∂ġ_h/∂z)/(∂ġ_h/∂g_h) (the line is fast, its check valve passing
  // Q_p,max per bar), so the reduced Jacobian is J_zz + J_zh·G. With the thesis setting line B
  // has no dynamics (∂ġ_h/∂g_h = 0) and is held outright (G = 0). Neither input acts on the held
  // line's rate directly (u drives φ_s, M the speed), so it needs no input term.
  const std::array<int, 3> keep{0, f, 3};
  Eigen::Matrix3d Jz;
  Eigen::Vector3d Jzh, bz, cz, G = Eigen::Vector3d::Zero(), dqz;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Jz(r, c) = J(keep[r], keep[c]);
    Jzh(r) = J(keep[r], h);
    bz(r) = by(keep[r]);
    cz(r) = cy(keep[r]);
    dqz(r) = dq(keep[r]);
  }
  if (J(h, h) < 0)
    for (int c = 0; c < 3; ++c) G(c) = -J(h, keep[c]) / J(h, h);
  Jz += Jzh * G.transpose();
  dqz += dq(h) * G;
  // q_p must follow the servo for it to be a state: ∂q_p/∂φ_s of at least 1e-9 of the flow per
  // radian the pump gives at full swivel.
  const double q_per_rad = p.lin.K_q * std::max(1.0, 1 / std::max(p.phi_max, 1e-3));
  if (!(std::abs(dqz(2)) > 1e-9 * q_per_rad) || !dqz.allFinite())
    throw std::invalid_argument(fmt::format(
        "the pump's flow does not follow its servo at the operating point (swivel angle {:.4g} rad: at "
        "its limit, or de-stroked to zero by the compensator), so the linear model has no pump-flow state",
        op.phi));
  // x = T·z: ω; the load pressure σ·(g_f − g_h) with g_h = G·z; the pump's flow.
  Eigen::Matrix3d T;
  T.row(0) << 1, 0, 0;
  T.row(1) = sigma * (Eigen::RowVector3d(0, 1, 0) - G.transpose());
  T.row(2) = dqz.transpose();
  linear_model lm;
  lm.A = T * Jz * T.inverse();
  lm.B = T * bz;
  lm.C = T * cz;
  return lm;
}

linear_family jacobian_family(const parameters& p, const effects& e) {
  linear_family fam;
  fam.at = [p, e](double K_p) { return linearise(p, e, K_p); };
  fam.thesis = false;
  fam.source =
      "the Jacobian of the large-signal model at the operating point, line B at the charge circuit's "
      "equilibrium";
  return fam;
}

}  // namespace hstcad::dynamics::large_signal
