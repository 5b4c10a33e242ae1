// The large-signal model against numbers it does not produce: the linear model's matrices
// (eq. 4.22/4.27, built by dynamics::uncompensated/compensated from the same twelve parameters),
// the linear runs for small steps, steady states derived by hand, and the energy balance.
#include "dynamics/large_signal.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"
#include "design/select.hpp"
#include "drive.hpp"
#include "dynamics/discretize.hpp"
#include "dynamics/parameters.hpp"
#include "dynamics/runs.hpp"
#include "losses/losses.hpp"
#include "support.hpp"

using namespace hstcad;
namespace ls = hstcad::dynamics::large_signal;

namespace {

struct drive : test::designed_drive {
  ls::parameters p;
  explicit drive(const std::string& example) : designed_drive(example) {
    const auto& L = *c.rot;
    const auto red = L.red.value_or(reductor{});
    const double M_c = L.M_fl / red.N + red.M_fr;  // eq. 2.5's friction terms
    p = ls::from_design(r.setup, d, M_c, c.rules.p_atm);
  }
};

const char* const examples[] = {"hst-design1.toml", "hst-design2.toml"};

/// The Jacobian of the large-signal model's core states [ω, g_A, g_B, φ_s] by central differences.
Eigen::Matrix4d jacobian(const ls::parameters& p, const ls::effects& e, bool comp,
                         const ls::operating_state& op, Eigen::Vector4d& du, Eigen::Vector4d& dM) {
  const std::vector<double> x0{op.omega, op.g_A, op.g_B, op.phi_s};
  const double scale[4] = {std::max(op.omega, 1.0), std::max(op.g_A, 1e5), std::max(op.g_A, 1e5),
                           std::max(op.phi_s, 0.1)};
  Eigen::Matrix4d J;
  for (int c = 0; c < 4; ++c) {
    const double h = 1e-5 * scale[c];
    auto xp = x0, xm = x0;
    xp[c] += h;
    xm[c] -= h;
    const auto fp = ls::derivative(p, e, comp, op, xp, op.u, op.M_a);
    const auto fm = ls::derivative(p, e, comp, op, xm, op.u, op.M_a);
    for (int r = 0; r < 4; ++r) J(r, c) = (fp[r] - fm[r]) / (2 * h);
  }
  const double hu = 1e-5 * std::max(op.u, 1e-3), hM = 1e-5 * std::max(std::abs(op.M_a), 1.0);
  const auto up = ls::derivative(p, e, comp, op, x0, op.u + hu, op.M_a);
  const auto um = ls::derivative(p, e, comp, op, x0, op.u - hu, op.M_a);
  const auto Mp = ls::derivative(p, e, comp, op, x0, op.u, op.M_a + hM);
  const auto Mm = ls::derivative(p, e, comp, op, x0, op.u, op.M_a - hM);
  for (int r = 0; r < 4; ++r) {
    du(r) = (up[r] - um[r]) / (2 * hu);
    dM(r) = (Mp[r] - Mm[r]) / (2 * hM);
  }
  return J;
}

}  // namespace

TEST_CASE("with the thesis setting the large-signal model linearises to eq. 4.22 and eq. 4.27") {
  for (const char* ex : examples) {
    const drive dr(ex);
    for (const bool comp : {false, true}) {
      INFO(ex << (comp ? " compensated" : " uncompensated"));
      const auto e = ls::effects::thesis();
      const auto op = ls::operating(dr.p, e, comp);
      Eigen::Vector4d du, dM;
      const Eigen::Matrix4d J = jacobian(dr.p, e, comp, op, du, dM);
      // Line B is held (no dynamics of its own): its row is zero.
      CHECK(J.row(2).norm() == 0);
      // The thesis's states z = [ω, p_i, q_p] = T·[ω, g_A, φ_s]: q_p = K_q·(φ_s − K_p·p_i).
      const auto& L = dr.p.lin;
      const double Kp = comp ? L.K_p : 0.0;
      Eigen::Matrix3d T;
      T << 1, 0, 0, 0, 1, 0, 0, -L.K_q * Kp, L.K_q;
      Eigen::Matrix3d Jx;
      Eigen::Vector3d bx, cx;
      const int keep[3] = {0, 1, 3};
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) Jx(r, c) = J(keep[r], keep[c]);
        bx(r) = du(keep[r]);
        cx(r) = dM(keep[r]);
      }
      const Eigen::Matrix3d A = T * Jx * T.inverse();
      const Eigen::Vector3d B = T * bx, C = T * cx;
      const auto lm = comp ? dynamics::compensated(L) : dynamics::uncompensated(L);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
          INFO("A(" << r << "," << c << ") = " << A(r, c) << " against " << lm.A(r, c));
          if (lm.A(r, c) == 0)
            CHECK(std::abs(A(r, c)) <= 1e-9 * lm.A.cwiseAbs().maxCoeff());
          else
            CHECK(A(r, c) == Approx(lm.A(r, c)).epsilon(1e-6));
        }
        INFO("B(" << r << ") = " << B(r) << " against " << lm.B(r) << "; C = " << C(r) << " against "
                  << lm.C(r));
        if (lm.B(r) == 0)
          CHECK(std::abs(B(r)) <= 1e-9 * lm.B.cwiseAbs().maxCoeff());
        else
          CHECK(B(r) == Approx(lm.B(r)).epsilon(1e-6));
        if (lm.C(r) == 0)
          CHECK(std::abs(C(r)) <= 1e-9 * lm.C.cwiseAbs().maxCoeff());
        else
          CHECK(C(r) == Approx(lm.C(r)).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE(
    "at the operating point the pressure difference holds the load (eq. 4.19 at rest) and nothing moves") {
  for (const char* ex : examples) {
    const drive dr(ex);
    const auto& L = dr.p.lin;
    for (const bool comp : {false, true}) {
      INFO(ex << (comp ? " compensated" : " uncompensated"));
      const ls::effects all;
      const auto op = ls::operating(dr.p, all, comp);
      const double friction = dr.p.M_c * std::tanh(dr.p.Omega_0 / dr.p.omega_smooth);
      CHECK(op.g_A - op.g_B == Approx((L.M - dr.p.M_c + friction + L.B * dr.p.Omega_0) / (L.D_m * L.eta_m)));
      // With the thesis's model the difference is P_0 itself.
      const auto th = ls::operating(dr.p, ls::effects::thesis(), comp);
      CHECK(th.g_A - th.g_B == Approx(dr.r.setup.op.P_0).epsilon(1e-12));
      const auto run = ls::simulate(dr.p, all, comp, 0, 0, 1e-3, 1000);
      CHECK(run.omega.back() == Approx(dr.p.Omega_0).epsilon(1e-9));
      CHECK(run.g_A.back() == Approx(op.g_A).epsilon(1e-9));
      CHECK(run.first_relief < 0);
    }
  }
}

TEST_CASE(
    "with the motor locked the pressure rises to the relief setting and the relief valve passes the pump's "
    "flow") {
  // Locked: Coulomb friction of ten times the stall torque at P_set holds the motor at rest; the
  // pump then delivers K_q·tan(K_s·u) and the relief characteristic must pass it all at
  // Δp = P_set + q/K_r + w/2 (the 5 % smoothing band w of the override; docs/dynamics.md §9).
  drive dr("hst-design1.toml");
  auto p = dr.p;
  const double M_stall = p.lin.D_m * p.lin.eta_m * p.P_set;
  p.Omega_0 = 0;
  p.omega_smooth = 1e-3;
  p.M_c = 10 * M_stall;
  p.lin.M = p.M_c + 0.2 * M_stall;
  ls::effects e;
  e.laminar_leakage = false;  // sized at Ω_0, which is zero here
  const double u = 0.5 * p.U_max;
  const auto run = ls::simulate(p, e, false, u, 0, 1e-3, 10000);
  // The servo angle for u, K_s·a·u with a = φ_max/tan φ_max (the thesis's K_s is per tan φ).
  const double phi = p.lin.K_s * (p.phi_max / std::tan(p.phi_max)) * u;
  const double q_pump = p.lin.K_q * std::tan(phi);
  CHECK(run.q_p.back() == Approx(q_pump).epsilon(1e-9));
  CHECK(std::abs(run.omega.back()) < 1e-3);
  CHECK(run.q_relief.back() == Approx(q_pump).epsilon(1e-3));
  const double K_r = p.relief_flow / p.relief_override;
  const double dp = run.g_A.back() - run.g_B.back();
  CHECK(dp > p.P_set);
  CHECK(dp == Approx(p.P_set + q_pump / K_r + 0.025 * p.relief_override).epsilon(1e-4));
}

TEST_CASE("with the swivel angle saturated the speed is Q_p,max·η_v/D_m at the load's torque balance") {
  for (const char* ex : examples) {
    INFO(ex);
    const drive dr(ex);
    const auto& L = dr.p.lin;
    ls::effects e;
    e.laminar_leakage = false;  // the thesis's leakage, for the formula of the issue
    // A current step far beyond the range: the current is held at U_max, the swivel at φ_max.
    const auto run = ls::simulate(dr.p, e, false, 2 * dr.p.U_max, 0, 1e-3, 20000);
    const double q_max = L.K_q * (dr.p.bent_axis ? std::sin(dr.p.phi_max) : std::tan(dr.p.phi_max));
    CHECK(q_max == Approx(dr.r.setup.Q_pmax).epsilon(1e-12));
    CHECK(run.first_swivel_limit == 0);
    CHECK(run.q_p.back() == Approx(q_max).epsilon(1e-9));
    // The flow balance at rest: the pump's flow goes through the motor (eq. 4.20) and the relief valve.
    const double w = run.omega.back();
    CHECK(run.q_p.back() == Approx(L.D_m * w / L.eta_v + run.q_relief.back()).epsilon(1e-6));
    // The torque balance at that speed (eq. 4.19 at rest, friction in motion).
    const double dp =
        (L.M - dr.p.M_c + dr.p.M_c * std::tanh(w / dr.p.omega_smooth) + L.B * w) / (L.D_m * L.eta_m);
    CHECK(run.g_A.back() - run.g_B.back() == Approx(dp).epsilon(1e-6));
    // Design 1 holds the load at full flow below its relief setting: ω = Q_p,max·η_v/D_m.
    // Design 2's viscous friction at that speed needs more than its 270 bar: the relief valve
    // passes the difference, and the speed is lower.
    if (std::string(ex) == "hst-design1.toml") {
      CHECK(run.q_relief.back() == 0);
      CHECK(w == Approx(q_max * L.eta_v / L.D_m).epsilon(1e-6));
    } else {
      CHECK(run.q_relief.back() > 0);
      CHECK(w < q_max * L.eta_v / L.D_m);
    }
  }
}

TEST_CASE("the large-signal runs keep the energy balance within 1e-6 and their limits") {
  for (const char* ex : examples) {
    const drive dr(ex);
    const double U_m = dr.r.setup.U_m, M = dr.p.lin.M;
    struct step {
      const char* what;
      double du, dM;
    };
    for (const bool finite : {true, false}) {
      for (const step st : {step{"+10 % U_m", 0.1 * U_m, 0}, step{"+50 % U_m", 0.5 * U_m, 0},
                            step{"-90 % U_m", -0.9 * U_m, 0}, step{"+40 % M", 0, 0.4 * M},
                            step{"load surge to the relief", 0, 2 * M}, step{"load reversal", 0, -2 * M}}) {
        for (const bool comp : {false, true}) {
          INFO(ex << ", " << st.what << (comp ? ", compensated" : ", uncompensated")
                  << (finite ? ", finite charge" : ", unlimited charge"));
          ls::effects e;
          e.finite_charge = finite;
          const auto run = ls::simulate(dr.p, e, comp, st.du, st.dM, 1e-3, 5000);
          INFO("residual " << run.energy_residual << ", pump " << run.E_pump << " J, relief " << run.E_relief
                           << " J");
          CHECK(std::abs(run.energy_residual) < 1e-6);
          // Without effect 9 the charge circuit holds p_c whatever it takes: no line below
          // p_c − p_crack, less the check valve's pressure drop at the largest make-up flow of the
          // run (its conductance K_c) and its smoothing band. With it, the charge pressure itself
          // may fall (charge_short), and the floor is the vapour pressure (effect 10).
          double q_max = 0;
          for (const double q : run.q_makeup) q_max = std::max(q_max, q);
          const double floor = finite ? dr.p.vapour_pressure - dr.p.p_atm
                                      : dr.p.p_charge - dr.p.check_cracking - q_max / dr.p.check_conductance -
                                            0.05 * std::max(dr.p.check_cracking, 1e4);
          INFO("floor " << floor << " Pa, largest make-up flow " << q_max << " m3/s");
          CHECK(*std::min_element(run.g_A.begin(), run.g_A.end()) >= floor);
          CHECK(*std::min_element(run.g_B.begin(), run.g_B.end()) >= floor);
          // The over-centre pump (effect 8) swivels within ±φ_max.
          CHECK(*std::min_element(run.phi.begin(), run.phi.end()) >= -dr.p.phi_max);
          CHECK(*std::max_element(run.phi.begin(), run.phi.end()) <= dr.p.phi_max);
        }
      }
    }
  }
}

TEST_CASE("friction alone cannot turn the motor backwards") {
  // No pressure difference and no active load: the Coulomb and viscous torques oppose the
  // motion on either side of rest and vanish at rest, so friction can stop the motor but never
  // reverse it.
  const drive dr("hst-design2.toml");
  const ls::effects e;
  const auto op = ls::operating(dr.p, e, false);
  const auto accel = [&](double w) {
    return ls::derivative(dr.p, e, false, op, {w, op.g_B, op.g_B, op.phi_s}, op.u, 0.0)[0];
  };
  for (const double f : {1e-6, 1e-3, 0.01, 0.1, 1.0}) {
    const double w = f * dr.p.Omega_0;
    INFO("ω = " << w);
    CHECK(accel(w) < 0);
    CHECK(accel(-w) > 0);
    CHECK(accel(w) == Approx(-accel(-w)));
  }
  CHECK(accel(0) == 0);
}

TEST_CASE("small steps on the large-signal model agree with the linear runs") {
  // 1 % of U_m and 1 % of M, 5 s at 1 ms, on both models of both examples: the largest
  // difference in ω_m over the run within 1 % of the linear run's peak deviation.
  // - thesis setting: against the linear model itself;
  // - the default effects: against the linear model with β_e of eq. 4.8 evaluated at the
  //   operating pressure of line A rather than at the rated pressure (Table 5.1's choice), and
  //   the pump's local flow gain: the two small-signal differences of the default model
  //   (docs/dynamics.md §9.5), with line B held as the thesis holds it (effect 9 off: the finite
  //   charge circuit holds line B through the charge relief's slope, the third difference, checked
  //   on its own below).
  for (const char* ex : examples) {
    const drive dr(ex);
    const double U_m = dr.r.setup.U_m, M = dr.p.lin.M;
    for (const bool thesis : {true, false}) {
      auto e = thesis ? ls::effects::thesis() : ls::defaults();
      e.finite_charge = false;
      auto lp = dr.p.lin;
      if (!thesis) {
        const double g = ls::operating(dr.p, e, false).g_A;
        lp.beta_e =
            1 / (1 / dr.p.beta_o + 1 / dr.p.beta_p + dr.p.air_fraction / (dr.p.kappa * (g + dr.p.p_atm)));
        // And the pump's local gain: q_p = K_q·g(φ) about φ_0 instead of the secant over the
        // range, r = g'(φ_0)·φ_max/g(φ_max), on K_s and K_p alike.
        const double phi0 = ls::operating(dr.p, e, false).phi, pm = dr.p.phi_max;
        const double r = dr.p.bent_axis ? std::cos(phi0) * pm / std::sin(pm)
                                        : pm / (std::cos(phi0) * std::cos(phi0) * std::tan(pm));
        lp.K_s *= r;
        lp.K_p *= r;
      }
      for (const bool comp : {false, true}) {
        const auto lm = comp ? dynamics::compensated(lp) : dynamics::uncompensated(lp);
        const auto dm = dynamics::discretize(lm, 1e-3);
        for (const int which : {0, 1}) {
          const double du = which == 0 ? 0.01 * U_m : 0, dM = which == 1 ? 0.01 * M : 0;
          const std::size_t steps = 5000;
          const auto lin = dynamics::simulate(dm, du, dM, steps, std::nullopt);
          const auto op = ls::operating(dr.p, e, comp);
          const auto run = ls::simulate(dr.p, e, comp, du, dM, 1e-3, steps);
          double peak = 0, worst = 0;
          for (std::size_t k = 0; k <= steps; ++k) {
            peak = std::max(peak, std::abs(lin.w[k]));
            worst = std::max(worst, std::abs(run.omega[k] - op.omega - lin.w[k]));
          }
          INFO(ex << (thesis ? " thesis" : " default") << (comp ? " compensated" : " uncompensated")
                  << (which == 0 ? " 1 % U_m" : " 1 % M") << ": worst " << worst << " of peak " << peak);
          CHECK(worst <= 0.01 * peak);
          if (!thesis) {
            // With the finite charge circuit (the default) line B yields to the charge relief's
            // slope Q_cp/Δp_cr: 1.2 % / 5.1 % (design 1, U / M) and 1.2 % / 2.1 % (design 2) when
            // measured, docs/dynamics.md §9.5; bounded here at 6 %.
            auto f = e;
            f.finite_charge = true;
            const auto fr = ls::simulate(dr.p, f, comp, du, dM, 1e-3, steps);
            const auto fo = ls::operating(dr.p, f, comp);
            double fw = 0;
            for (std::size_t k = 0; k <= steps; ++k)
              fw = std::max(fw, std::abs(fr.omega[k] - fo.omega - lin.w[k]));
            INFO("with the finite charge circuit: worst " << fw);
            CHECK(fw <= 0.06 * peak);
          }
        }
      }
    }
  }
}

namespace {

/// The charged example with its K_p line replaced by `k_p_line`, designed and simulated.
test::designed_drive charged_with(const std::string& k_p_line) {
  std::string text = test::read_text(test::example("hst-design2-charged.toml"));
  const std::string from = "kp = \"0.7e-8 rad/Pa\"";
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), k_p_line);
  return test::designed_drive(test::designed_drive::case_text{text, "hst-design2-charged.toml"});
}

/// The charged example with K_p = 0.3e-8 rad/Pa instead of 0.7e-8: with the case's K_p the
/// compensated operating point needs 0.4024 A of the pump's 0.4 A (the design speed out of reach,
/// ratings_test), so its large-signal runs start at the current limit; below it they do not.
test::designed_drive charged_drive() {
  return charged_with("kp = \"0.3e-8 rad/Pa\"");
}

}  // namespace

TEST_CASE("in the charged layout the linear model is the large-signal model's Jacobian, line B held") {
  // Hand-derived partial derivatives of docs/dynamics.md §9 at the motoring operating point
  // (Δp > 0, ω ≫ ω_s, φ > 0; laminar leakage of both machines, the default of this layout), line B
  // at the charge circuit's equilibrium, mapped to [ω_m, p_i, q_p] as docs/dynamics.md §9.9 says;
  // against the models run_dynamics built, per element of the matrices scaled by the operating
  // point (ω by Ω_0, p by P_0, q by Q_0), to 1e-6 of the largest scaled element.
  const auto dr = charged_drive();
  const auto& ls_r = dr.r.large_signal;
  const auto& p = ls_r.params;
  const auto& e = ls_r.effects;
  REQUIRE(e.laminar_leakage);  // the charged layout's default
  REQUIRE(e.four_quadrant);
  REQUIRE(e.finite_charge);
  REQUIRE(p.case_drain_share == 0);
  REQUIRE(dr.r.linear.thesis == false);
  const auto& L = p.lin;
  for (const bool comp : {false, true}) {
    INFO((comp ? "compensated" : "uncompensated"));
    const auto op = ls::operating(p, e, comp);
    const double dp = op.g_A - op.g_B;
    REQUIRE(dp > 0);
    const double gmax = p.bent_axis ? std::sin(p.phi_max) : std::tan(p.phi_max);
    const double a = p.phi_max / gmax;  // the angle per secant unit
    const double K_pa = comp ? L.K_p * a : 0.0;
    const double gp = p.bent_axis ? std::cos(op.phi) : 1 / (std::cos(op.phi) * std::cos(op.phi));
    const double kq = L.K_q / p.eta_vp * gp;                                       // ∂q_th/∂φ
    const double q_A = -kq * K_pa - op.K_lp, q_B = kq * K_pa + op.K_lp, q_s = kq;  // ∂q_p/∂(g_A, g_B, φ_s)
    const double bA = ls::bulk_modulus(p, op.g_A) / L.V, bB = ls::bulk_modulus(p, op.g_B) / p.V_B;
    // The charge gallery: the check valve's conductance K_c in series with the charge relief's
    // slope (Q_cp over its override less half the smoothing band, on the band's ramp if inside it).
    const double d_cr = p.charge_relief_override, w_r = 0.05 * d_cr;
    const double x = op.g_c - (p.p_charge - d_cr);
    const double K_r = p.charge_flow / (d_cr - w_r / 2) * (x >= w_r ? 1.0 : x / w_r);
    const double K_eff = p.check_conductance * K_r / (K_r + p.check_conductance);
    Eigen::Matrix4d J;
    J << -L.B / L.J, L.D_m * L.eta_m / L.J, -L.D_m * L.eta_m / L.J, 0,             //
        bA * -L.D_m, bA * (q_A - op.K_l), bA * (q_B + op.K_l), bA * q_s,           //
        bB * L.D_m, bB * (op.K_l - q_A), bB * (-op.K_l - q_B - K_eff), -bB * q_s,  //
        0, 0, 0, -1 / L.tau_p;
    const Eigen::Vector4d dq(0, q_A, q_B, q_s);
    const Eigen::Vector4d bu(0, 0, 0, L.K_s * a / L.tau_p), cM(-1 / L.J, 0, 0, 0);
    // Reduce to z = [ω, g_A, φ_s] with g_B = G·z (ġ_B = 0), and map to x = T·z.
    const int z[3] = {0, 1, 3};
    Eigen::Matrix3d Jz;
    Eigen::Vector3d G, bz, cz, dqz;
    for (int r = 0; r < 3; ++r) {
      G(r) = -J(2, z[r]) / J(2, 2);
      bz(r) = bu(z[r]);
      cz(r) = cM(z[r]);
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) Jz(r, c) = J(z[r], z[c]) + J(z[r], 2) * G(c);
      dqz(r) = dq(z[r]) + dq(2) * G(r);
    }
    Eigen::Matrix3d T;
    T << 1, 0, 0, -G(0), 1 - G(1), -G(2), dqz(0), dqz(1), dqz(2);
    const Eigen::Matrix3d A = T * Jz * T.inverse();
    const Eigen::Vector3d B = T * bz, C = T * cz;

    const auto& lm = comp ? dr.r.compensated.lm : dr.r.uncompensated.lm;
    const Eigen::Vector3d s(1 / op.omega, 1 / dp, 1 / (L.D_m * op.omega));
    const Eigen::Matrix3d As = s.asDiagonal() * A * s.cwiseInverse().asDiagonal();
    const Eigen::Matrix3d Ls = s.asDiagonal() * lm.A * s.cwiseInverse().asDiagonal();
    const double top = As.cwiseAbs().maxCoeff();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        INFO("A(" << r << "," << c << ") = " << lm.A(r, c) << " against " << A(r, c) << " by hand");
        CHECK(std::abs(Ls(r, c) - As(r, c)) <= 1e-6 * top);
      }
    const Eigen::Vector3d Bs = s.asDiagonal() * B, Cs = s.asDiagonal() * C;
    const Eigen::Vector3d Bl = s.asDiagonal() * lm.B, Cl = s.asDiagonal() * lm.C;
    CHECK((Bl - Bs).cwiseAbs().maxCoeff() <= 1e-6 * Bs.cwiseAbs().maxCoeff());
    CHECK((Cl - Cs).cwiseAbs().maxCoeff() <= 1e-6 * Cs.cwiseAbs().maxCoeff());
    // Not eq. 4.22/4.27: the leakage damps the pressure (a22 < 0, which eq. 4.22 has as 0).
    CHECK(lm.A(1, 1) < -1.0);
  }
}

TEST_CASE("in the charged layout 1 % steps on the linear model agree with the large-signal runs within 1 %") {
  // 1 % of U_m and 1 % of M, 5 s at 1 ms, on both models: the largest difference in ω_m and in the
  // load pressure over the run within 1 % of the linear run's peak deviation. The linear models
  // are run_dynamics' own (the Jacobian); the large-signal runs have every effect of the layout,
  // the finite charge circuit included (line B then yields to the charge relief's slope, which
  // the reduction of §9.9 keeps).
  const auto dr = charged_drive();
  const auto& p = dr.r.large_signal.params;
  const auto& e = dr.r.large_signal.effects;
  const double U_m = dr.r.setup.U_m, M = p.lin.M;
  for (const bool comp : {false, true}) {
    const auto& lm = comp ? dr.r.compensated.lm : dr.r.uncompensated.lm;
    const auto dm = dynamics::discretize(lm, 1e-3);
    const auto op = ls::operating(p, e, comp);
    for (const int which : {0, 1}) {
      const double du = which == 0 ? 0.01 * U_m : 0, dM = which == 1 ? 0.01 * M : 0;
      const std::size_t steps = 5000;
      const auto lin = dynamics::simulate(dm, du, dM, steps, std::nullopt);
      const auto run = ls::simulate(p, e, comp, du, dM, 1e-3, steps);
      double peak_w = 0, worst_w = 0, peak_p = 0, worst_p = 0;
      for (std::size_t k = 0; k <= steps; ++k) {
        peak_w = std::max(peak_w, std::abs(lin.w[k]));
        worst_w = std::max(worst_w, std::abs(run.omega[k] - op.omega - lin.w[k]));
        peak_p = std::max(peak_p, std::abs(lin.p[k]));
        worst_p = std::max(worst_p, std::abs(run.g_A[k] - run.g_B[k] - (op.g_A - op.g_B) - lin.p[k]));
      }
      INFO((comp ? "compensated" : "uncompensated")
           << (which == 0 ? " 1 % U_m" : " 1 % M") << ": speed worst " << worst_w << " of peak " << peak_w
           << ", pressure worst " << worst_p << " of peak " << peak_p);
      CHECK(worst_w <= 0.01 * peak_w);
      CHECK(worst_p <= 0.01 * peak_p);
    }
  }
}

TEST_CASE("in the charged layout target_damping tunes K_p on the Jacobian, not by eq. B.9/B.10") {
  const test::designed_drive dr = charged_with("target_damping = 0.8");
  const auto& st = dr.r.setup;
  REQUIRE(st.K_p_tuned);
  CHECK(st.K_p_source.find("Jacobian") != std::string::npos);
  // The compensated model that runs has the damping asked for.
  REQUIRE(dr.r.compensated.zeta.has_value());
  CHECK(*dr.r.compensated.zeta == Approx(0.8).epsilon(1e-6));
  // Eq. B.9/B.10 leave out the laminar leakage's damping: their K_p gives another ζ on this model
  // (the uncompensated pair alone has ζ = 0.674 here, against eq. B.10's 0.104).
  const double K_b9 = dynamics::tune_K_p(st.p, 0.8);
  const auto poles = dynamics::sorted_eigenvalues(dr.r.linear.at(K_b9).A);
  CHECK(std::abs(dynamics::pair_damping(poles) - 0.8) > 0.05);
  CHECK(*dr.r.uncompensated.zeta == Approx(0.674).margin(0.001));
  CHECK(dynamics::estimate([&] {
          auto q = st.p;
          q.K_p = 0;
          return q;
        }())
            .zeta == Approx(0.104).margin(0.001));
}

TEST_CASE("relief valves with a time constant: the same stall pressure, a higher peak, none without it") {
  // A reactive snag of 3·D_m·η_m·P_set stalls design 1's motor (four_quadrant_test); the pump's
  // flow then leaves through the relief valve, so the load pressure settles where the valve passes
  // it. With the valve's flow lagging by τ_r the pressure overshoots that level first (line A
  // compresses while the valve opens); with τ_r → 0 the run is the static valve's.
  const drive dr("hst-design1.toml");
  const auto e = ls::defaults();
  const double dM = 3 * dr.p.lin.D_m * dr.p.lin.eta_m * dr.p.P_set;
  const std::size_t steps = 2000;
  const auto op = ls::operating(dr.p, e, false);
  const auto run_with = [&](double tau) {
    auto p = dr.p;
    p.relief_time_constant = tau;
    return ls::simulate(p, e, false, 0.0, dM, 1e-3, steps, {}, true);
  };
  const auto fixed = run_with(0), fast = run_with(1e-5), slow = run_with(0.02);
  const auto peak = [](const ls::run& r) {
    double m = 0;
    for (std::size_t k = 0; k < r.g_A.size(); ++k) m = std::max(m, r.g_A[k] - r.g_B[k]);
    return m;
  };
  const double dp_range = peak(fixed) - (op.g_A - op.g_B);
  for (const auto* r : {&fixed, &fast, &slow}) {
    // Stalled (the snag holds the motor within ω_s, where it creeps at the speed at which
    // ΔM·tanh(ω/ω_s) balances the motor's torque), the pump's flow leaves through the valve but
    // for the creeping motor's D_m·ω (its leakage, (1/η_v − 1)·D_m·|ω|, is below the tolerance).
    CHECK(std::abs(r->omega.back()) < dr.p.omega_smooth);
    CHECK(r->q_relief.back() == Approx(r->q_p.back() - dr.p.lin.D_m * r->omega.back()).epsilon(1e-3));
    CHECK(r->E_relief >= 0);
    CHECK(std::abs(r->energy_residual) <= 1e-6);
  }
  // The same final pressure: the lag does not move the valve's characteristic.
  CHECK(slow.g_A.back() - slow.g_B.back() == Approx(fixed.g_A.back() - fixed.g_B.back()).epsilon(1e-4));
  // τ_r = 10 µs, a hundredth of the step: the static valve's run to 1e-3 of the pressure's rise.
  double worst = 0;
  for (std::size_t k = 0; k <= steps; ++k)
    worst = std::max(worst, std::abs((fast.g_A[k] - fast.g_B[k]) - (fixed.g_A[k] - fixed.g_B[k])));
  CHECK(worst <= 1e-3 * dp_range);
  // τ_r = 20 ms: the pressure overshoots the static valve's peak.
  CHECK(peak(slow) > peak(fixed) + 0.01 * dp_range);
}
