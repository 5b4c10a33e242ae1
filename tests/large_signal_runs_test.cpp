// The large-signal model as the dossier runs it (run_dynamics → large_signal_runs): the tolerance
// check of issue 10, and three cases of our own — a current step that saturates the pump, a
// torque surge that opens the relief valves, and a negative step that makes the load drive the
// motor — each against steady states and continuity worked out by hand from the case's data.
#include "dynamics/large_signal_runs.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"
#include "design/select.hpp"
#include "drive.hpp"
#include "dynamics/runs.hpp"
#include "losses/losses.hpp"
#include "review/dynamics_review.hpp"
#include "support.hpp"

using namespace hstcad;

namespace {

struct drive : test::designed_drive {
  using designed_drive::designed_drive;
  const dynamics::large_signal_run& big(std::size_t i) const { return r.large_signal.runs.at(i); }
};

bool acted(const dynamics::large_signal_run& run, const std::string& effect) {
  return std::any_of(run.effects.begin(), run.effects.end(),
                     [&](const auto& e) { return e.effect == effect; });
}

bool has_finding(const dynamics::dynamics_result& r, const std::string& code, const std::string& model) {
  for (const auto& f : review::review_dynamics(r))
    if (f.code == code && f.subject.find(model) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("halving the large-signal tolerances changes no reported metric by more than 0.1 %") {
  for (const char* ex : {"hst-design1.toml", "hst-design2.toml"}) {
    INFO(ex);
    const drive dr(ex, "");
    auto fine = dr.r;
    dynamics::large_signal::solver_options o = dr.r.large_signal.solver;
    o.rel_tol /= 2;
    o.abs_tol /= 2;
    dynamics::run_large_signal(fine, &o);
    REQUIRE(fine.large_signal.runs.size() == dr.r.large_signal.runs.size());
    for (std::size_t i = 0; i < fine.large_signal.runs.size(); ++i) {
      const auto &a = dr.big(i), &b = fine.large_signal.runs[i];
      INFO(a.name << " / " << a.model);
      REQUIRE(a.ran());
      REQUIRE(b.ran());
      // Each metric relative to its own size; a value near zero (a speed that returns to Ω_0)
      // relative to the state's peak, the scale it is read on.
      const auto same = [](double x, double y, double scale) {
        return std::abs(x - y) <= 1e-3 * std::max(std::abs(x), scale);
      };
      const std::pair<const dynamics::signal_metrics*, const dynamics::signal_metrics*> states[] = {
          {&a.speed, &b.speed}, {&a.pressure, &b.pressure}, {&a.flow, &b.flow}};
      for (const auto& [m, n] : states) {
        if (m->negligible) continue;
        const double scale = std::abs(m->peak);
        CHECK(same(m->peak, n->peak, scale));
        CHECK(same(m->final, n->final, scale));
        CHECK(m->settled == n->settled);
        if (m->overshoot_pct && n->overshoot_pct) CHECK(same(*m->overshoot_pct, *n->overshoot_pct, 1.0));
        // Times to within 0.1 % of the run or one sample, whichever is larger (they are read off
        // the grid).
        const double dt = std::max(1e-3 * static_cast<double>(a.dev.w.size()) * a.dev.T, a.dev.T);
        if (m->rise_time && n->rise_time) CHECK(std::abs(*m->rise_time - *n->rise_time) <= dt);
        if (m->settling_time && n->settling_time)
          CHECK(std::abs(*m->settling_time - *n->settling_time) <= dt);
      }
      CHECK(same(a.abs.E_relief, b.abs.E_relief, 1e-3 * std::max(a.abs.E_pump, 1.0)));
    }
  }
}

TEST_CASE("the large-signal runs on two threads give exactly what they give on one") {
  // A dossier spreads the runs over its render threads; each run only reads the setup and its
  // linear partner, so every sample must be the same double whichever thread made it.
  const drive dr("hst-design2.toml", "");
  auto two = dr.r;
  two.large_signal.runs.clear();
  dynamics::run_large_signal(two, nullptr, 2);
  REQUIRE(two.large_signal.runs.size() == dr.r.large_signal.runs.size());
  REQUIRE(two.large_signal.runs.size() == 10);
  for (std::size_t i = 0; i < two.large_signal.runs.size(); ++i) {
    const auto &a = dr.big(i), &b = two.large_signal.runs[i];
    INFO(a.name << " / " << a.model);
    CHECK(a.name == b.name);
    CHECK(a.model == b.model);
    CHECK(a.abs.omega == b.abs.omega);
    CHECK(a.abs.g_A == b.abs.g_A);
    CHECK(a.abs.g_B == b.abs.g_B);
    CHECK(a.abs.phi == b.abs.phi);
    CHECK(a.abs.q_relief == b.abs.q_relief);
    CHECK(a.dev.w == b.dev.w);
    CHECK(a.abs.E_relief == b.abs.E_relief);
    CHECK(a.speed.peak == b.speed.peak);
  }
}

TEST_CASE("a current step that saturates the pump: full swivel, then the speed Q_p,max·η_v/D_m") {
  // HST design 2 (Table 5.1), +80 % U_m without compensation: the linear model asks for a pump
  // flow beyond full swivel (U_0 + 0.8·U_m is above I_max − I_0). At rest the relief valve may
  // or may not pass flow at the saturated speed; either way continuity holds.
  const drive dr("hst-design2.toml",
                 "\n[[dynamics.scenario]]\nname = \"saturate\"\ncurrent = \"80 %\"\nduration = \"20 s\"\n"
                 "models = [\"uncompensated\"]\n");
  const auto& s = dr.r.setup;
  const auto& lin = dr.r.runs.at(0);
  const auto& big = dr.big(0);
  REQUIRE(big.ran());
  CHECK(acted(big, "swivel_limit"));
  // The linear run goes beyond the pump's full flow (a limit it cannot see).
  CHECK(std::any_of(lin.limits.begin(), lin.limits.end(), [](const auto& x) {
    return x.limit == dynamics::limit_kind::pump_flow_max ||
           x.limit == dynamics::limit_kind::control_current_range;
  }));
  // The swivel angle never leaves [0, φ_max].
  const auto [lo, hi] = std::minmax_element(big.abs.phi.begin(), big.abs.phi.end());
  CHECK(*lo >= 0);
  CHECK(*hi <= s.phi_max * (1 + 1e-12));
  CHECK(*hi == Approx(s.phi_max).epsilon(1e-9));
  // At rest with the pump at full swivel and no relief flow: D_m·ω/η_v = Q_p,max (eq. 4.11).
  const double relief_end = std::abs(big.abs.q_relief.back());
  if (relief_end < 1e-9 * s.Q_pump_max) {
    const double omega = s.Q_pump_max * s.p.eta_v / s.p.D_m;
    CHECK(big.abs.omega.back() == Approx(omega).epsilon(1e-4));
  } else {
    // With the relief valve passing flow, continuity: Q_p,max = D_m·ω/η_v + Q_relief.
    CHECK(s.Q_pump_max == Approx(s.p.D_m * big.abs.omega.back() / s.p.eta_v + relief_end).epsilon(1e-4));
  }
  CHECK(big.abs.q_p.back() == Approx(s.Q_pump_max).epsilon(1e-9));
  // The linear pump flow goes beyond Q_p,max; the large-signal one stops at it.
  CHECK(s.op.Q_0 + *std::max_element(lin.tr.q.begin(), lin.tr.q.end()) > 1.1 * s.Q_pump_max);
}

TEST_CASE("a torque surge that opens the relief valves: flow through them, energy from the flow") {
  // HST design 1 (Table 5.1): P_0 = 80.7 bar, P_set = 120 bar, D_m·η_m = 4.411e-5 m³/rad. A surge
  // of +600 % M (+216 N·m) asks for (36 + 216 + 20·16)/(D_m·η_m) = 130 bar at Ω_0: beyond the
  // setting, so the relief valve passes part of the pump's flow for good, the motor slows until
  // the torque balance and continuity meet about 1 bar over the setting, within its override.
  const drive dr("hst-design1.toml",
                 "\n[[dynamics.scenario]]\nname = \"surge\"\ntorque = \"600 %\"\nduration = \"20 s\"\n"
                 "models = [\"uncompensated\"]\n");
  const auto& s = dr.r.setup;
  const auto& big = dr.big(0);
  const auto& p = dr.r.large_signal.params;
  REQUIRE(big.ran());
  CHECK(acted(big, "relief_flow"));
  CHECK(big.abs.E_relief > 0);
  CHECK(big.dev.relief_open_time > 0);
  const std::size_t n = big.abs.omega.size() - 1;
  const double dp = big.abs.g_A[n] - big.abs.g_B[n], w = big.abs.omega[n], q_r = big.abs.q_relief[n];
  // Above the setting, within the override (the smoothed opening adds at most 2.5 % of it).
  CHECK(dp > p.P_set);
  CHECK(dp < p.P_set + 1.025 * p.relief_override);
  // Continuity at rest (eq. 4.11 with the relief flow): q_p = D_m·ω/η_v + Q_relief.
  CHECK(big.abs.q_p[n] == Approx(s.p.D_m * w / s.p.eta_v + q_r).epsilon(1e-5));
  // The valve's characteristic: Q_r/Q_rated = (Δp − P_set − w/2)/override above the smoothing.
  CHECK(q_r ==
        Approx(p.relief_flow * (dp - p.P_set - 0.025 * p.relief_override) / p.relief_override).epsilon(1e-6));
  // Torque balance at rest (eq. 4.19): D_m·η_m·Δp = M + ΔM + B·ω (Coulomb part at full slip).
  CHECK(s.p.D_m * s.p.eta_m * dp == Approx(s.p.M + 6 * s.p.M + s.p.B * w).epsilon(1e-5));
  // The relief energy is the integral of Δp·Q_r: bounded by P_max·∫Q_r and by P_set·∫Q_r.
  double flow_volume = 0;
  for (std::size_t k = 1; k <= n; ++k)
    flow_volume += 0.5 * (big.abs.q_relief[k] + big.abs.q_relief[k - 1]) * big.dev.T;
  CHECK(big.abs.E_relief >= p.P_set * flow_volume * (1 - 1e-3));
  CHECK(big.abs.E_relief <= (p.P_set + 1.025 * p.relief_override) * flow_volume * (1 + 1e-3));
  CHECK(std::abs(big.abs.energy_residual) < 0.005);
}

TEST_CASE("a negative torque step that makes the load drive the motor swaps the lines' roles") {
  // HST design 1: M = 36 N·m and B·Ω_0 = 20 × 16 = 320 N·m; a step of −500 N·m leaves
  // 36 − 500 + 320 = −144 N·m at Ω_0: the load drives the motor. Line B becomes the high-pressure
  // line, line A is held at the charge pressure, and the pump's swivel (unchanged without
  // compensation) sets the speed. The losses oppose the power flow (issue 21): the motor runs as
  // a pump and both machines' leakage flows from B back to A, so by hand
  //   ω = q_th·(2 − η_vp)/(D_m·(2 − 1/η_v)), q_th = D_m·Ω_0/(η_v·η_vp), faster than Ω_0;
  //   D_m·(2 − η_m)·Δp = B·ω + M + ΔM (the motor's torque loss adds to the braking torque).
  // (Before issue 21 the speed came back to Ω_0 and Δp was −32.6 bar: the leakage and the torque
  // loss, applied in the motoring sense, fed energy into the loop.)
  const drive dr("hst-design1.toml",
                 "\n[[dynamics.scenario]]\nname = \"overrun\"\ntorque = \"-500 N*m\"\nduration = \"20 s\"\n"
                 "models = [\"uncompensated\"]\n");
  const auto& s = dr.r.setup;
  const auto& lin = dr.r.runs.at(0);
  const auto& big = dr.big(0);
  const auto& p = dr.r.large_signal.params;
  REQUIRE(big.ran());
  CHECK(acted(big, "line_swap"));
  // The linear model sees its inlet pressure fall below zero: beyond it, not physical.
  CHECK(std::any_of(lin.limits.begin(), lin.limits.end(), [](const auto& x) {
    return x.limit == dynamics::limit_kind::inlet_pressure_below_zero;
  }));
  const std::size_t n = big.abs.omega.size() - 1;
  // No line below the charge pressure less the check valve's cracking pressure.
  const double floor = p.p_charge - p.check_cracking;
  CHECK(*std::min_element(big.abs.g_A.begin(), big.abs.g_A.end()) >= floor);
  CHECK(*std::min_element(big.abs.g_B.begin(), big.abs.g_B.end()) >= floor);
  CHECK(big.abs.g_B[n] > big.abs.g_A[n]);
  CHECK(big.abs.g_A[n] == Approx(p.p_charge).epsilon(1e-3));
  // The load pressure here (about 2 bar) lies within the leakage's smoothing band Δp_s = 1 % of
  // P_set, so its sign is σ = tanh(Δp/Δp_s), not −1: the balances are solved with it by
  // fixed-point iteration, ω from the flows and Δp from the torques.
  const double eta_vp = dr.d.pump.eta_v, k_v = 1 / s.p.eta_v - 1;
  const double q_th = s.p.D_m * s.op.Omega_0 / (s.p.eta_v * eta_vp);
  double w = s.op.Omega_0, dp = -1e5;
  for (int k = 0; k < 200; ++k) {
    const double sg = std::tanh(dp / p.pressure_smoothing);
    w = q_th * (1 - (1 - eta_vp) * sg) / (s.p.D_m * (1 + k_v * sg));
    dp = (s.p.M - 500 + s.p.B * w) / (s.p.D_m * (2 - s.p.eta_m));
  }
  CHECK(w > s.op.Omega_0);
  CHECK(big.abs.omega[n] == Approx(w).epsilon(1e-5));
  CHECK(big.abs.g_A[n] - big.abs.g_B[n] == Approx(dp).epsilon(1e-4));
  CHECK(dp < 0);
}

TEST_CASE("[dynamics.large_signal] is read with its units, and refused with file, line, field and rule") {
  const std::string base = test::read_text(test::example("hst-design2.toml"));
  const auto c = parse_case(base +
                                "\n[dynamics.large_signal]\nsetting = \"thesis\"\nrelief_flow = true\n"
                                "charge_pressure = \"25 bar\"\nline_b_volume = \"0.4 L\"\n"
                                "relief_override = \"20 bar\"\nfriction_torque = \"0.2 N*m\"\n",
                            "hst-design2.toml");
  const auto& q = c.dynamics.large_signal;
  CHECK(q.present);
  CHECK(q.setting == "thesis");
  CHECK(q.relief_flow == std::optional<bool>(true));
  CHECK(*q.charge_pressure == Approx(25e5));
  CHECK(*q.line_b_volume == Approx(0.4e-3));
  CHECK(*q.relief_override == Approx(20e5));
  CHECK(*q.friction_torque == Approx(0.2));
  const drive dr(
      "hst-design2.toml",
      "\n[dynamics.large_signal]\nsetting = \"thesis\"\nrelief_flow = true\ncharge_pressure = \"25 bar\"\n");
  const auto& e = dr.r.large_signal.effects;
  CHECK_FALSE(e.pump_limits);
  CHECK(e.relief_flow);
  CHECK(dr.r.large_signal.params.p_charge == Approx(25e5));

  const auto refused = [&](const std::string& extra, const std::string& field, const std::string& rule) {
    INFO(extra);
    try {
      (void)parse_case(base + extra, "hst-design2.toml");
      FAIL("accepted");
    } catch (const input_error& err) {
      const std::string m = err.what();
      INFO(m);
      CHECK_THAT(m, Catch::Matchers::Contains("hst-design2.toml:"));
      CHECK_THAT(m, Catch::Matchers::Contains(field));
      CHECK_THAT(m, Catch::Matchers::Contains(rule));
    }
  };
  refused("\n[dynamics.large_signal]\nsetting = \"thesys\"\n", "dynamics.large_signal.setting",
          "did you mean");
  refused("\n[dynamics.large_signal]\nenabled = \"yes\"\n", "dynamics.large_signal.enabled", "true or false");
  refused("\n[dynamics.large_signal]\ncharge_pressure = \"25\"\n", "dynamics.large_signal.charge_pressure",
          "unit");
  refused("\n[dynamics.large_signal]\ncharge_pressure = \"-2 bar\"\n",
          "dynamics.large_signal.charge_pressure", "must");
  refused("\n[dynamics.large_signal]\nrelief_overide = \"2 bar\"\n", "dynamics.large_signal.relief_overide",
          "did you mean \"relief_override\"");
  // The floors that are numerical traps, not physics (issue 25, docs/case-format.md).
  refused("\n[dynamics.large_signal]\ncheck_full_flow_pressure = \"1e-5 bar\"\n",
          "dynamics.large_signal.check_full_flow_pressure", "must lie in [0.01 bar, 100 bar]");
  refused("\n[dynamics.large_signal]\nrelief_override = \"0.05 bar\"\n",
          "dynamics.large_signal.relief_override", "must lie in [0.1 bar, 1000 bar]");
  refused("\n[dynamics.large_signal]\nfriction_smoothing_speed = \"0.001 rpm\"\n",
          "dynamics.large_signal.friction_smoothing_speed", "must lie in [0.01 rpm, 1000 rpm]");
  refused("\n[dynamics.large_signal]\nrelative_tolerance = 1e-12\n",
          "dynamics.large_signal.relative_tolerance", "must lie in [1e-10, 0.001]");
  refused("\n[dynamics.large_signal]\nabsolute_tolerance = 1e-13\n",
          "dynamics.large_signal.absolute_tolerance", "must lie in [1e-12, 0.001]");
}

TEST_CASE("a case can switch the large-signal model off, and the dossier's results say why") {
  const drive dr("hst-design2.toml", "\n[dynamics.large_signal]\nenabled = false\n");
  CHECK(dr.r.large_signal.runs.empty());
  CHECK_THAT(dr.r.large_signal.not_run, Catch::Matchers::Contains("enabled = false"));
  CHECK(has_finding(dr.r, "large-signal-not-run", "large-signal"));
}
