// The large-signal model where the load drives the motor (issue 21): overrunning, braking,
// reversing, holding, a reactive stall, a charge circuit that runs short and cavitation. Each
// steady state is worked out here by hand from the case's and the catalogue's data (the torque
// and flow balances of each machine in its quadrant), not taken from the model; every
// dissipated energy must be at least zero and the loop's energy balance close.
#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "casefile/case_file.hpp"
#include "design/select.hpp"
#include "drive.hpp"
#include "dynamics/large_signal.hpp"
#include "dynamics/runs.hpp"

using namespace hstcad;
namespace ls = hstcad::dynamics::large_signal;

namespace {

const char* const examples[] = {"hst-design1.toml", "hst-design2.toml"};

/// An example designed, with the large-signal parameters the dossier uses.
struct drive : test::designed_drive {
  ls::parameters p;
  explicit drive(const std::string& ex, const std::string& extra = "") : designed_drive(ex, extra) {
    p = r.large_signal.params;
  }
  /// The pump's displaced flow at full swivel D_p·n [m3/s], from the catalogue and the case.
  double Q_th_max() const { return d.pump.D_p * c.pump.n; }
  /// The servo's share of full displacement g(φ) for the current above I_0 that holds Ω_0
  /// uncompensated with the thesis's leakage: q_p0 = D_m·Ω_0/η_v, q_th = q_p0/η_vp.
  double g0() const { return p.lin.D_m * p.Omega_0 / (p.lin.eta_v * p.eta_vp) / Q_th_max(); }
};

/// Every energy the run dissipates is at least zero, and the loop's balance closes.
void check_energies(const ls::run& r, const std::string& what) {
  INFO(what << ": relief " << r.E_relief << ", leak " << r.E_leak << ", motor " << r.E_motor_loss
            << ", viscous " << r.E_viscous << ", friction " << r.E_friction << ", pump leak " << r.E_pump_leak
            << ", pump loss " << r.E_pump_loss << ", charge relief " << r.E_charge_relief << ", checks "
            << r.E_check << ", residual " << r.energy_residual);
  double scale = 0;
  for (const double v : {r.E_pump, r.E_charge, r.E_relief, r.E_leak, r.E_motor_loss, r.E_viscous, r.E_load,
                         r.E_friction, r.dE_kinetic, r.dE_oil})
    scale = std::max(scale, std::abs(v));
  const double tiny = -1e-9 * scale;
  for (const double v : {r.E_relief, r.E_leak, r.E_motor_loss, r.E_viscous, r.E_friction, r.E_pump_leak,
                         r.E_pump_loss, r.E_charge_relief, r.E_check})
    CHECK(v >= tiny);
  CHECK(std::abs(r.energy_residual) <= 1e-6);
}

}  // namespace

TEST_CASE("an overrunning load runs the motor as a pump at the speed and pressure of its own balances") {
  // Uncompensated, the pump's swivel held; a torque step of twice the motor's operating torque
  // M + B·Ω_0 makes the load drive the motor (Δp < 0, line B high). With the losses opposing the power flow,
  // by hand:
  //   motor as a pump: D_m·Δp − (1 − η_m)·D_m·|Δp| = B·ω + M_a + ΔM + M_c → Δp = (…)/(D_m·(2 − η_m));
  //   its leakage flows from B to A: q_p = D_m·ω − (1/η_v − 1)·D_m·ω → ω = q_p/(D_m·(2 − 1/η_v));
  //   the pump passes its leakage from B to A too: q_p = q_th·(2 − η_vp), q_th = D_p·n·g(φ_0).
  for (const char* ex : examples) {
    INFO(ex);
    const drive dr(ex);
    const auto& L = dr.p.lin;
    const ls::effects e = ls::defaults();
    const double dM = -2 * (L.M + L.B * dr.p.Omega_0);
    const auto run = ls::simulate(dr.p, e, false, 0, dM, 1e-3, 30000);
    const double q_p = dr.Q_th_max() * dr.g0() * (2 - dr.p.eta_vp);
    const double w = q_p / (L.D_m * (2 - 1 / L.eta_v));
    const double M_a = L.M - dr.p.M_c;
    const double dp = (L.B * w + M_a + dM + dr.p.M_c) / (L.D_m * (2 - L.eta_m));
    REQUIRE(dp < 0);
    CHECK(run.omega.back() == Approx(w).epsilon(1e-5));
    CHECK(run.g_A.back() - run.g_B.back() == Approx(dp).epsilon(1e-5));
    CHECK(run.q_p.back() == Approx(q_p).epsilon(1e-5));
    CHECK(run.first_line_swap >= 0);
    CHECK(run.first_relief < 0);
    check_energies(run, "overrunning");
    // The thesis's losses, in the motoring sense, would instead give ω = q_p0/(D_m/η_v): slower,
    // with the leakages feeding energy in. The four-quadrant speed is faster than Ω_0.
    CHECK(run.omega.back() > dr.p.Omega_0);
  }
}

TEST_CASE("the compensator senses the higher line and de-strokes the pump under an overrunning load") {
  // The thesis's signed compensator φ = φ_s − K_p·Δp strokes the pump up when Δp < 0; the
  // shuttle-sensed one takes K_p·a·|Δp| off the servo angle and stays below it.
  for (const char* ex : examples) {
    INFO(ex);
    const drive dr(ex);
    const ls::effects e = ls::defaults();
    const auto op = ls::operating(dr.p, e, true);
    const auto run =
        ls::simulate(dr.p, e, true, 0, -2 * (dr.p.lin.M + dr.p.lin.B * dr.p.Omega_0), 1e-3, 10000);
    const double dp = run.g_A.back() - run.g_B.back();
    REQUIRE(dp < 0);
    const double a = dr.p.phi_max / (dr.p.bent_axis ? std::sin(dr.p.phi_max) : std::tan(dr.p.phi_max));
    CHECK(run.phi.back() == Approx(op.phi_s - dr.p.lin.K_p * a * std::abs(dp)).epsilon(1e-6));
    CHECK(run.phi.back() < op.phi_s);
    check_energies(run, "overrunning, compensated");
  }
}

TEST_CASE("a loaded motor with the pump at zero creeps at the leakage flow over its displacement") {
  // Laminar leakage sized at the catalogue's rated points: the motor's η_v at its maximum speed
  // and pressure, the pump's at full swivel and its maximum pressure. With the control current
  // stepped to zero the pump's swivel goes to zero; line A holds the load and drains through both
  // machines' leakage: D_m·ω = −(K_l + K_lp)·Δp, while D_m·Δp − (1 − η_m)·D_m·|Δp|·tanh(ω/ω_s) −
  // B·ω − M_a − M_c·tanh(ω/ω_s) = 0 (the motor creeping backwards, inside the smoothing band).
  for (const char* ex : examples) {
    INFO(ex);
    const drive dr(ex, "\n[dynamics.large_signal]\nlaminar_leakage = true\n");
    const auto& L = dr.p.lin;
    const auto& m = *dr.d.mot;
    const double K_l = L.D_m * m.n_max * (1 / m.eta_v - 1) / m.p_max;
    const double K_lp = (1 - dr.d.pump.eta_v) * dr.Q_th_max() / dr.d.pump.p_max;
    const ls::effects e = dr.r.large_signal.effects;
    REQUIRE(e.laminar_leakage);
    const auto op = ls::operating(dr.p, e, false);
    CHECK(op.K_l == Approx(K_l).epsilon(1e-12));
    CHECK(op.K_lp == Approx(K_lp).epsilon(1e-12));
    const double M_a = L.M - dr.p.M_c, ws = dr.p.omega_smooth;
    const auto residual = [&](double dp) {
      const double w = -(K_l + K_lp) * dp / L.D_m;
      const double t = std::tanh(w / ws);
      return L.D_m * dp - (1 - L.eta_m) * L.D_m * dp * t - L.B * w - M_a - dr.p.M_c * t;
    };
    double lo = 0, hi = 10 * L.M / L.D_m;
    for (int k = 0; k < 200; ++k) ((residual((lo + hi) / 2) < 0) ? lo : hi) = (lo + hi) / 2;
    const double dp = (lo + hi) / 2, w = -(K_l + K_lp) * dp / L.D_m;
    const auto run = ls::simulate(dr.p, e, false, -op.u, 0, 1e-3, 20000);
    INFO("creep " << w << " rad/s at " << dp / 1e5 << " bar");
    CHECK(w < 0);
    CHECK(run.omega.back() == Approx(w).epsilon(1e-3));
    CHECK(run.g_A.back() - run.g_B.back() == Approx(dp).epsilon(1e-4));
    // Held: reported as stopped where the creep lies within the rest band |ω| < ω_s.
    if (std::abs(w) < dr.p.omega_smooth) CHECK(run.first_stopped >= 0);
    check_energies(run, "held, creeping");
    // The thesis's speed-proportional leakage is a perfect hydraulic lock: no creep at rest.
    const drive th(ex);
    const auto lock = ls::simulate(th.p, ls::defaults(), false, -ls::operating(th.p, ls::defaults(), false).u,
                                   0, 1e-3, 20000);
    CHECK(std::abs(lock.omega.back()) < 1e-6 * th.p.Omega_0);
    check_energies(lock, "held, thesis leakage");
  }
}

TEST_CASE(
    "a current step through zero reverses an over-centre pump and the motor, and a step to zero brakes it") {
  // Uncompensated: u_0 → −u_0 turns the swivel to −φ_0, q_th = −D_p·n·g(φ_0). The steady state by
  // hand, for the signs s = sgn ω, σ = sgn Δp that are consistent:
  //   q_p = q_th − (1 − η_vp)·|q_th|·σ;  D_m·ω·(1 + (1/η_v − 1)·s·σ) = q_p;
  //   D_m·Δp·(1 − (1 − η_m)·σ·s) = B·ω + M_a + M_c·s.
  for (const char* ex : examples) {
    INFO(ex);
    const drive dr(ex);
    const auto& L = dr.p.lin;
    const ls::effects e = ls::defaults();
    const auto op = ls::operating(dr.p, e, false);
    const auto run = ls::simulate(dr.p, e, false, -2 * op.u, 0, 1e-3, 15000);
    const double q_th = -dr.Q_th_max() * dr.g0(), M_a = L.M - dr.p.M_c;
    int found = 0;
    double w = 0, dp = 0;
    for (const double s : {-1.0, 1.0})
      for (const double sg : {-1.0, 1.0}) {
        const double q_p = q_th - (1 - dr.p.eta_vp) * std::abs(q_th) * sg;
        const double ww = q_p / (L.D_m * (1 + (1 / L.eta_v - 1) * s * sg));
        const double pp = (L.B * ww + M_a + dr.p.M_c * s) / (L.D_m * (1 - (1 - L.eta_m) * sg * s));
        if (ww * s > 0 && pp * sg > 0) {
          ++found;
          w = ww;
          dp = pp;
        }
      }
    REQUIRE(found == 1);
    INFO("reversed at " << w << " rad/s, Δp " << dp / 1e5 << " bar");
    CHECK(w < 0);
    CHECK(run.omega.back() == Approx(w).epsilon(1e-5));
    CHECK(run.g_A.back() - run.g_B.back() == Approx(dp).epsilon(1e-5));
    CHECK(run.first_reversed > 0);
    CHECK(*std::min_element(run.phi.begin(), run.phi.end()) >= -dr.p.phi_max);
    check_energies(run, "reversed");
    // A step to zero current: the pump brakes the motor to rest and the load is held (the
    // thesis's leakage: a lock). The hydraulic spring may swing it back through zero on the way.
    const auto brake = ls::simulate(dr.p, e, false, -op.u, 0, 1e-3, 15000);
    CHECK(std::abs(brake.omega.back()) < 1e-6 * dr.p.Omega_0);
    CHECK(brake.first_stopped > 0);
    CHECK(brake.stopped_for >= ls::stop_dwell);
    check_energies(brake, "braked");
  }
}

TEST_CASE(
    "a reactive torque step stalls the motor and never drives it, and an active one of the same size does") {
  for (const char* ex : examples) {
    INFO(ex);
    const drive dr(ex);
    const auto& L = dr.p.lin;
    const ls::effects e = ls::defaults();
    // Three times the torque the relief setting allows: beyond what the drive can hold.
    const double dM = 3 * L.D_m * L.eta_m * dr.p.P_set;
    const auto stall = ls::simulate(dr.p, e, false, 0, dM, 1e-3, 5000, {}, true);
    CHECK(*std::min_element(stall.omega.begin(), stall.omega.end()) > -dr.p.omega_smooth);
    CHECK(stall.first_reversed < 0);
    CHECK(stall.first_stopped > 0);
    CHECK(stall.first_relief >= 0);
    check_energies(stall, "reactive stall");
    const auto snag = ls::simulate(dr.p, e, false, 0, dM, 1e-3, 5000);
    CHECK(snag.first_reversed > 0);
    CHECK(snag.omega.back() < -dr.p.omega_smooth);
    check_energies(snag, "active snag");
    CHECK_THROWS_WITH(ls::simulate(dr.p, e, false, 0, -dM, 1e-3, 10, {}, true),
                      Catch::Contains("reactive torque step opposes the motion"));
  }
}

TEST_CASE("when the case drain takes more than the charge pump gives, the low line falls to the balance") {
  // Laminar leakage with half of it to the case drain (K_e = K_l/2 from each line), a charge
  // pump 5 % above the drain at rest; a torque step of half the motor's operating torque raises
  // the loop's pressures and the drain beyond it. Then the charge relief is closed, the whole Q_cp flows into
  // the low line (g_c = g_low + Q_cp/K_c) and, by hand (motoring, uncompensated, swivel held at φ_0):
  //   D_m·η_m·Δp − B·ω = M_a + ΔM + M_c
  //   D_m·ω + (K_l/2 + K_lp + K_e)·Δp + K_e·g_low = q_th − K_e·g_low … (line A: q_p = D_m·ω + Q_int +
  //   K_e·g_A) K_e·(2·g_low + Δp) = Q_cp
  const char* ex = "hst-design1.toml";
  const drive base(ex, "\n[dynamics.large_signal]\nlaminar_leakage = true\ncase_drain_share = 0.5\n");
  const auto& L = base.p.lin;
  const double K_l = L.D_m * base.d.mot->n_max * (1 / base.d.mot->eta_v - 1) / base.d.mot->p_max;
  const double K_lp = (1 - base.d.pump.eta_v) * base.Q_th_max() / base.d.pump.p_max;
  const double K_e = 0.5 * K_l, K_int = 0.5 * K_l;
  const double M_a = L.M - base.p.M_c;
  const double dp0 = (M_a + base.p.M_c + L.B * base.p.Omega_0) / (L.D_m * L.eta_m);
  const double Q_cp = 1.05 * K_e * (2 * base.p.p_charge + dp0);
  auto p = base.p;
  p.charge_flow = Q_cp;
  const ls::effects e = base.r.large_signal.effects;
  const auto op = ls::operating(p, e, false);
  // At rest the low line lies below p_c: the charge relief passes only 5 % of Q_cp (so the
  // gallery lies just above its cracking p_c − Δ_cr) and the drain's make-up crosses K_c.
  CHECK(op.g_B < p.p_charge);
  CHECK(op.g_B > p.p_charge - p.charge_relief_override - Q_cp / p.check_conductance);
  // The displaced flow of the pump at the operating swivel: line A's balance at rest.
  const double q_th = L.D_m * p.Omega_0 + (K_int + K_lp) * dp0 + K_e * op.g_A;
  const double dM = 0.5 * (L.M + L.B * p.Omega_0);
  const auto run = ls::simulate(p, e, false, 0, dM, 1e-3, 20000);
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  // Unknowns [ω, Δp, g_low].
  A << -L.B, L.D_m * L.eta_m, 0, L.D_m, K_int + K_lp + K_e, K_e, 0, K_e, 2 * K_e;
  b << M_a + dM + p.M_c, q_th, Q_cp;
  const Eigen::Vector3d x = A.fullPivLu().solve(b);
  INFO("ω " << x(0) << " rad/s, Δp " << x(1) / 1e5 << " bar, g_low " << x(2) / 1e5 << " bar");
  REQUIRE(x(2) < p.p_charge - p.charge_relief_override);
  CHECK(run.omega.back() == Approx(x(0)).epsilon(1e-4));
  CHECK(run.g_A.back() - run.g_B.back() == Approx(x(1)).epsilon(1e-4));
  CHECK(run.g_B.back() == Approx(x(2)).epsilon(1e-3));
  CHECK(run.g_c.back() == Approx(x(2) + Q_cp / p.check_conductance).epsilon(1e-3));
  CHECK(run.first_charge_short > 0);
  check_energies(run, "charge short");
  // A charge pump 10 % smaller and a step four times as large, up to the relief valve: the drain
  // would draw the low line to (0.9·1.05·(2·p_c + Δp_0) − P_set)/2, below vacuum; it is held
  // above the vapour pressure by the released gas, and cavitation is reported.
  p.charge_flow = 0.9 * Q_cp;
  const auto cav = ls::simulate(p, e, false, 0, 4 * dM, 1e-3, 5000);
  const double lowest = std::min(*std::min_element(cav.g_A.begin(), cav.g_A.end()),
                                 *std::min_element(cav.g_B.begin(), cav.g_B.end()));
  INFO("lowest " << lowest / 1e5 << " bar gauge, P_set " << p.P_set / 1e5 << " bar, final Δp "
                 << (cav.g_A.back() - cav.g_B.back()) / 1e5);
  CHECK(lowest + p.p_atm > p.vapour_pressure);
  CHECK(cav.first_cavitation > 0);
  check_energies(cav, "cavitation");
}

TEST_CASE("the servo swivels no faster than the catalogue's φ_max over its minimum swivel time") {
  for (const char* ex : examples) {
    INFO(ex);
    const drive dr(ex);
    REQUIRE(dr.d.pump.ctrl);
    const double rate = dr.d.pump.ctrl->phi_max / dr.d.pump.ctrl->T_swivel;
    CHECK(dr.p.swivel_rate_max == Approx(rate).epsilon(1e-12));
    const auto run = ls::simulate(dr.p, ls::defaults(), false, 2 * dr.p.U_max, 0, 1e-3, 3000);
    double fastest = 0;
    for (std::size_t k = 1; k < run.phi.size(); ++k)
      fastest = std::max(fastest, std::abs(run.phi[k] - run.phi[k - 1]) / 1e-3);
    CHECK(fastest <= rate * (1 + 1e-3));  // the integrator's error at the limit's kink
    CHECK(fastest >= 0.99 * rate);        // a full-range step is rate-limited
    CHECK(run.first_rate_limit == 0);
    check_energies(run, "saturating step");
  }
}

TEST_CASE("every dissipated energy is at least zero in every quadrant, on both models and leakage forms") {
  for (const char* ex : examples) {
    for (const char* extra :
         {"", "\n[dynamics.large_signal]\nlaminar_leakage = true\ncase_drain_share = 0.3\n"}) {
      const drive dr(ex, extra);
      const double U_m = dr.r.setup.U_m, M = dr.p.lin.M;
      const auto e = dr.r.large_signal.effects;
      for (const bool comp : {false, true}) {
        const auto op = ls::operating(dr.p, e, comp);
        struct step {
          const char* what;
          double du, dM;
          bool reactive;
        };
        for (const step st :
             {step{"+50 % U_m", 0.5 * U_m, 0, false}, step{"to zero current", -op.u, 0, false},
              step{"through zero", -2 * op.u, 0, false}, step{"+300 % M", 0, 3 * M, false},
              step{"-150 % M (overrunning)", 0, -1.5 * M, false},
              step{"-400 % M (overrunning to the relief)", 0, -4 * M, false},
              step{"+300 % M reactive", 0, 3 * M, true}, step{"+200 % U_m", 2 * U_m, 0, false}}) {
          // A budget above the default (10 000 + 2 a sample): design 1's uncompensated step to zero
          // current with laminar leakage and a case drain takes 954 709 steps for its 4001 samples
          // (the other 63 runs at most 941), which the default stops as too stiff (issue 25,
          // work_budget_test). Its energies are checked all the same.
          ls::solver_options o;
          o.max_steps = 2'000'000;
          const auto run = ls::simulate(dr.p, e, comp, st.du, st.dM, 1e-3, 4000, o, st.reactive);
          check_energies(run,
                         std::string(ex) + extra + (comp ? " compensated " : " uncompensated ") + st.what);
        }
      }
    }
  }
}
