// The dynamics stage on the thesis's two HST designs: Table 5.1's derived parameters, the
// analytic steady states, Appendix B's estimates, K_p tuning, bad input, and the conclusions of
// chapter VI — each against numbers computed by hand or printed in the thesis.
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "catalogue/catalogue.hpp"
#include "core/error.hpp"
#include "dynamics/runs.hpp"
#include "review/dynamics_review.hpp"

using namespace hstcad;
using std::numbers::pi;

namespace {

std::string example_text(const std::string& name) {
  std::ifstream in(std::string(HSTCAD_EXAMPLES) + "/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct sim {
  case_file c;
  design::design d;
  losses::loss_table t;
  dynamics::dynamics_result r;
  explicit sim(const std::string& text, const std::string& name = "case.toml") {
    c = parse_case(text, name);
    d = design::select(c, catalogue::load_library(HSTCAD_CATALOGUES));
    t = losses::tabulate(c, d, c.oil.nu);
    r = dynamics::run_dynamics(c, d, t);
  }
};

/// The example with one line replaced (the line must exist).
std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

double param(const dynamics::dynamics_setup& s, const std::string& key) {
  for (const auto& r : s.table)
    if (r.key == key) return r.si;
  FAIL("no parameter " << key);
  return 0;
}
bool given(const dynamics::dynamics_setup& s, const std::string& key) {
  for (const auto& r : s.table)
    if (r.key == key) return r.given;
  FAIL("no parameter " << key);
  return false;
}

const dynamics::run_result& run(const dynamics::dynamics_result& r, const std::string& name,
                                const std::string& model) {
  for (const auto& x : r.runs)
    if (x.name == name && to_string(x.model) == model) return x;
  FAIL("no run " << name << " / " << model);
  throw;
}

#define CHECK_WITHIN_1PCT(actual, table) CHECK((actual) == Approx(table).epsilon(0.01))

}  // namespace

TEST_CASE("design 1's derived parameters land within 1 percent of Table 5.1") {
  const sim s(example_text("hst-design1.toml"));
  const auto& st = s.r.setup;
  CHECK_WITHIN_1PCT(param(st, "inertia_kg_m2"), 8.0);
  CHECK_WITHIN_1PCT(param(st, "viscous_friction_n_m_s_rad"), 20.0);
  CHECK_WITHIN_1PCT(param(st, "load_torque_n_m"), 36.0);
  CHECK_WITHIN_1PCT(param(st, "displacement_m3_rad"), 4.743e-5);
  CHECK_WITHIN_1PCT(param(st, "mechanical_efficiency"), 0.93);
  CHECK_WITHIN_1PCT(param(st, "volumetric_efficiency"), 0.90);
  CHECK_WITHIN_1PCT(st.beta_p, 27.1e9);
  CHECK_WITHIN_1PCT(st.beta_a, 1.68e7);
  CHECK_WITHIN_1PCT(param(st, "bulk_modulus_pa"), 0.737e9);
  CHECK_WITHIN_1PCT(param(st, "kq_m3_rad_s"), 4.695e-3);
  CHECK_WITHIN_1PCT(param(st, "ks_rad_a"), 0.67);
  CHECK_WITHIN_1PCT(param(st, "tau_p_s"), 0.3);
  CHECK_WITHIN_1PCT(st.U_rated, 0.3684);
  CHECK_WITHIN_1PCT(st.op.Omega_0, 16.0);
  CHECK_WITHIN_1PCT(st.op.P_0, 80.708e5);
  CHECK(st.op.P_0 == Approx(80.708e5).epsilon(1e-4));  // a printed figure: closer still
  // Given in the case (docs/thesis-corrections.md#table-51-the-parameters-of-the-two-hst-designs): V, U_m,
  // K_p and the relief setting.
  for (const char* k : {"volume_m3", "basis_current_a", "kp_rad_pa", "relief_setting_pa"}) {
    INFO(k);
    CHECK(given(st, k));
  }
  for (const char* k : {"inertia_kg_m2", "bulk_modulus_pa", "kq_m3_rad_s", "ks_rad_a", "tau_p_s"}) {
    INFO(k);
    CHECK_FALSE(given(st, k));
  }
}

TEST_CASE("design 2's derived parameters land within 1 percent of Table 5.1") {
  const sim s(example_text("hst-design2.toml"));
  const auto& st = s.r.setup;
  CHECK_WITHIN_1PCT(param(st, "inertia_kg_m2"), 0.332);
  CHECK_WITHIN_1PCT(param(st, "viscous_friction_n_m_s_rad"), 0.566);
  CHECK_WITHIN_1PCT(param(st, "load_torque_n_m"), 6.5);
  CHECK_WITHIN_1PCT(param(st, "mechanical_efficiency"), 0.94);
  CHECK_WITHIN_1PCT(param(st, "volumetric_efficiency"), 0.92);
  CHECK_WITHIN_1PCT(st.beta_p, 34.0e9);
  CHECK_WITHIN_1PCT(st.beta_a,
                    3.36e7);  // print "3.36x10^5" repaired (thesis-corrections.md#bulk-moduli-eq-48410)
  CHECK_WITHIN_1PCT(param(st, "bulk_modulus_pa"), 0.951e9);
  CHECK_WITHIN_1PCT(param(st, "kq_m3_rad_s"), 1.526e-3);
  CHECK_WITHIN_1PCT(param(st, "ks_rad_a"), 1.056);
  CHECK_WITHIN_1PCT(param(st, "tau_p_s"), 0.1);
  CHECK_WITHIN_1PCT(
      st.U_rated,
      0.321);  // fits the CAD's 22.7 cm3/rev motor (thesis-corrections.md#pump-control-appendix-b)
  CHECK_WITHIN_1PCT(st.op.Omega_0, 96.0);
  // D_m: Table 5.1 prints 0.356e-5, the CAD chose 22.7 cm3/rev = 0.3613e-5 m3/rad
  // (thesis-corrections.md#job-3-the-cad-run-of-design-no-2); P_0 follows it: (6.5 +
  // 0.56556·96)/(0.3613e-5·0.94) = 179.01 bar, not the table's 181.795.
  CHECK(param(st, "displacement_m3_rad") == Approx(22.7e-6 / (2 * pi)).epsilon(1e-9));
  CHECK(st.op.P_0 == Approx((6.5 + (20.0 / 36 + 0.01) * 96) / (22.7e-6 / (2 * pi) * 0.94)).epsilon(1e-9));
}

TEST_CASE(
    "the uncompensated steady state is omega = Ks·Kq·eta_v·u/Dm and a torque step leaves it unchanged") {
  const sim s(example_text("hst-design1.toml"));
  const auto& p = s.r.setup.p;
  const double u = 0.02;
  // A 30 s run from the discrete model, no relief valve: the oscillation (ζ ≈ 0.094) has died out.
  const auto tr = dynamics::simulate(s.r.uncompensated.dm, u, 0, 30000, std::nullopt);
  const double w_ss = p.K_s * p.K_q * p.eta_v * u / p.D_m;
  CHECK(tr.w.back() == Approx(w_ss).epsilon(1e-6));
  // eq. 4.19 at rest: p = (B·ω + m)/(D_m·η_m); eq. 4.21: q = K_s·K_q·u.
  CHECK(tr.p.back() == Approx(p.B * w_ss / (p.D_m * p.eta_m)).epsilon(1e-6));
  CHECK(tr.q.back() == Approx(p.K_s * p.K_q * u).epsilon(1e-9));
  // A torque step: the speed returns to its operating value, the pressure carries the torque.
  const double m = 3.6;
  const auto tm = dynamics::simulate(s.r.uncompensated.dm, 0, m, 30000, std::nullopt);
  CHECK(std::abs(tm.w.back()) < 1e-6 * std::abs(*std::min_element(tm.w.begin(), tm.w.end())));
  CHECK(tm.p.back() == Approx(m / (p.D_m * p.eta_m)).epsilon(1e-6));
}

TEST_CASE("pressure compensation lowers the steady speed after a torque step (thesis VI iii)") {
  for (const char* ex : {"hst-design1.toml", "hst-design2.toml"}) {
    INFO(ex);
    const sim s(example_text(ex));
    const auto& p = s.r.setup.p;
    const double m = 0.1 * p.M;
    // At rest: q = D_m·ω/η_v = K_q·(K_s·u − K_p·p), p = (B·ω + m)/(D_m·η_m), u = 0:
    //   ω = −K_q·K_p·m/(D_m·η_m) / (D_m/η_v + K_q·K_p·B/(D_m·η_m)).
    const double w_ss =
        -p.K_q * p.K_p * m / (p.D_m * p.eta_m) / (p.D_m / p.eta_v + p.K_q * p.K_p * p.B / (p.D_m * p.eta_m));
    const auto& comp = run(s.r, "m +10 % M", "compensated");
    const auto& unc = run(s.r, "m +10 % M", "uncompensated");
    CHECK(w_ss < 0);
    CHECK(comp.x_ss[0] == Approx(w_ss).epsilon(1e-9));
    CHECK(unc.x_ss[0] == Approx(0).margin(1e-12));
    CHECK(comp.speed.final < 0);
    CHECK(comp.speed.final == Approx(w_ss).epsilon(0.02));
  }
}

TEST_CASE("the poles are -1/tau_p and the roots of eq. B.9/B.10, for either model") {
  // With q̃ = q + K_p·K_q·p, eq. 4.25 reads dq̃/dt = (−q̃ + K_s·K_q·u)/τ_p: the pump pole −1/τ_p
  // separates from the (ω, p) pair, whose polynomial is s² + 2ζω₀·s + ω₀² with ω₀, ζ of
  // eq. B.9/B.10 — exactly, not only when τ_p is negligible.
  for (const char* ex : {"hst-design1.toml", "hst-design2.toml"}) {
    INFO(ex);
    const sim s(example_text(ex));
    const auto& p = s.r.setup.p;
    for (const auto* m : {&s.r.uncompensated, &s.r.compensated}) {
      INFO(m->model);
      const double Kp = m->model == dynamics::model_kind::compensated ? p.K_p : 0.0;
      const double w2 = p.beta_e / (p.J * p.V) * (p.D_m * p.D_m * p.eta_m / p.eta_v + p.K_q * Kp * p.B);
      const double zw2 = p.B / p.J + p.beta_e / p.V * p.K_q * Kp;
      REQUIRE(m->oscillatory);
      CHECK(*m->omega_n == Approx(std::sqrt(w2)).epsilon(1e-9));
      CHECK(*m->zeta == Approx(zw2 / (2 * std::sqrt(w2))).epsilon(1e-9));
      bool has_pump_pole = false;
      for (const auto& e : m->eigenvalues)
        has_pump_pole =
            has_pump_pole || (std::abs(e.imag()) < 1e-9 && e.real() == Approx(-1 / p.tau_p).epsilon(1e-9));
      CHECK(has_pump_pole);
      CHECK(m->estimate.omega_0 == Approx(std::sqrt(w2)).epsilon(1e-12));
    }
  }
}

TEST_CASE("K_p tuned for a damping ratio of 0.7 gives 0.7 in the compensated model's eigenvalues") {
  // Design 1: bisection on eq. B.9/B.10 by hand (outside hstcad) gives K_p = 6.43306e-9 rad/Pa.
  const std::string text =
      with(example_text("hst-design1.toml"), "kp = \"0.7e-8 rad/Pa\"", "target_damping = 0.7");
  const sim s(text);
  CHECK(s.r.setup.K_p_tuned);
  CHECK(s.r.setup.p.K_p == Approx(6.43306e-9).epsilon(1e-5));
  CHECK(*s.r.compensated.zeta == Approx(0.7).epsilon(1e-9));
  CHECK_FALSE(given(s.r.setup, "kp_rad_pa"));
}

TEST_CASE("current and torque steps together give the sum of each alone when the relief valve stays shut") {
  std::string text =
      with(example_text("hst-design1.toml"), "relief_setting = \"120 bar\"", "relief_setting = \"500 bar\"");
  text += R"(
[[dynamics.scenario]]
name = "u"
current = "0.02 A"
duration = "2 s"

[[dynamics.scenario]]
name = "m"
torque = "5 N*m"
duration = "2 s"

[[dynamics.scenario]]
name = "both"
current = "0.02 A"
torque = "5 N*m"
duration = "2 s"
)";
  const sim s(text);
  for (const char* model : {"uncompensated", "compensated"}) {
    INFO(model);
    const auto& a = run(s.r, "u", model).tr;
    const auto& b = run(s.r, "m", model).tr;
    const auto& ab = run(s.r, "both", model).tr;
    REQUIRE(ab.w.size() == 2001);
    double wmax = 0, pmax = 0, err_w = 0, err_p = 0;
    for (std::size_t k = 0; k < ab.w.size(); ++k) {
      wmax = std::max(wmax, std::abs(ab.w[k]));
      pmax = std::max(pmax, std::abs(ab.p[k]));
      err_w = std::max(err_w, std::abs(ab.w[k] - a.w[k] - b.w[k]));
      err_p = std::max(err_p, std::abs(ab.p[k] - a.p[k] - b.p[k]));
    }
    CHECK(err_w <= 1e-12 * wmax);
    CHECK(err_p <= 1e-12 * pmax);
    CHECK(run(s.r, "both", model).tr.relief_open_time == 0);
  }
}

TEST_CASE("a percentage step is a share of U_m for the current and of M for the torque") {
  std::string text = example_text("hst-design2.toml");
  text += R"(
[[dynamics.scenario]]
name = "mix"
current = "20 %"
torque = "-10 %"
models = ["compensated"]
)";
  const sim s(text);
  REQUIRE(s.r.runs.size() == 1);
  CHECK(s.r.runs[0].model == hstcad::dynamics::model_kind::compensated);
  CHECK(s.r.runs[0].du == Approx(0.2 * 0.467));
  CHECK(s.r.runs[0].dm == Approx(-0.1 * 6.5));
  // Compensated only: the slowest pole is the pair's −9.833 1/s, 6/9.833 = 0.61 s → 1 s.
  CHECK(s.r.runs[0].duration == Approx(1.0));
}

TEST_CASE("the thesis's conclusions i and ii hold on both designs") {
  for (const char* ex : {"hst-design1.toml", "hst-design2.toml"}) {
    INFO(ex);
    const sim s(example_text(ex));
    // i) compensation damps the oscillation and reduces the overshoots of the speed.
    CHECK(*s.r.compensated.zeta > *s.r.uncompensated.zeta);
    for (const char* name : {"u +10 % U_m", "u +20 % U_m", "u +50 % U_m"}) {
      INFO(name);
      const auto& u = run(s.r, name, "uncompensated");
      const auto& c = run(s.r, name, "compensated");
      CHECK(c.speed.overshoot_pct.value_or(0) <= u.speed.overshoot_pct.value_or(0));
      CHECK(std::abs(c.pressure.peak) <= std::abs(u.pressure.peak));
      // ii) less energy is lost in the relief valve with compensation.
      CHECK(c.tr.relief_energy <= u.tr.relief_energy);
    }
    // The largest current step opens the relief valve without compensation on both designs.
    CHECK(run(s.r, "u +50 % U_m", "uncompensated").tr.relief_open_time > 0);
    CHECK(run(s.r, "u +50 % U_m", "compensated").tr.relief_energy <
          run(s.r, "u +50 % U_m", "uncompensated").tr.relief_energy);
  }
}

TEST_CASE("the relief valve holds the absolute pressure at its setting") {
  const sim s(example_text("hst-design1.toml"));
  const auto& r = run(s.r, "u +50 % U_m", "uncompensated");
  const double limit = 120e5 - s.r.setup.op.P_0;
  double pmax = 0;
  for (double p : r.tr.p) pmax = std::max(pmax, p);
  CHECK(pmax == Approx(limit).epsilon(1e-12));
  CHECK(r.tr.relief_open_time > 0);
  CHECK(r.tr.relief_energy > 0);
}

TEST_CASE("non-physical dynamics input is a clear error") {
  const std::string base = example_text("hst-design1.toml");
  const auto fails = [&](const std::string& from, const std::string& to, const std::string& message) {
    INFO(to);
    REQUIRE_THROWS_WITH(sim(with(base, from, to)), Catch::Matchers::Contains(message));
  };
  fails("volume = \"1.209e-3 m3\"", "volume = \"0 m3\"", "dynamics.volume: \"0 m3\": must lie in [1e-06 m3");
  fails("volume = \"1.209e-3 m3\"", "volume = \"-1 L\"", "dynamics.volume");
  fails("step = \"1 ms\"", "tau_p = \"0 s\"", "dynamics.tau_p: \"0 s\": must lie in (0 s");
  fails("step = \"1 ms\"", "mechanical_efficiency = 1.2",
        "dynamics.mechanical_efficiency: 1.2: must lie in (0, 1]");
  fails("step = \"1 ms\"", "volumetric_efficiency = 0",
        "dynamics.volumetric_efficiency: 0: must lie in (0, 1]");
  // Design 1's fastest poles have |λ| = 15.07 1/s (compensated pair): T must stay below 66 ms.
  fails("step = \"1 ms\"", "step = \"0.1 s\"",
        "dynamics.step: 0.1 s: the step size must be below the fastest time constant");
  fails("kp = \"0.7e-8 rad/Pa\"", "", "dynamics.kp: missing key; give kp (rad/Pa) or target_damping");
  fails("oil_bulk_modulus = \"1.38e9 Pa\"", "", "dynamics.oil_bulk_modulus: missing key");
  fails("operating_speed = \"16 rad/s\"", "", "dynamics.operating_speed: missing key");
  fails("relief_setting = \"120 bar\"", "relief_setting = \"50 bar\"",
        "must lie above the operating pressure P_0 = 80.71");
}

TEST_CASE("a run longer than ten million steps is refused before it starts") {
  std::string text = with(example_text("hst-design1.toml"), "step = \"1 ms\"", "step = \"0.1 ms\"");
  text += "\n[[dynamics.scenario]]\nname = \"long\"\ncurrent = \"1 %\"\nduration = \"1200 s\"\n";
  REQUIRE_THROWS_WITH(sim(text),
                      Catch::Matchers::Contains("the run \"long\" would take 1.2e+07 steps of 0.0001 s; "
                                                "at most 10000000 are allowed"));
}

TEST_CASE("runs of twenty million steps in all are refused before any starts, each run being allowed") {
  // Three scenarios of 4e6 steps on both models: 2.4e7 steps, each run under its own 1e7 limit.
  std::string text = with(example_text("hst-design1.toml"), "step = \"1 ms\"", "step = \"0.1 ms\"");
  for (int i = 0; i < 3; ++i)
    text += fmt::format(
        "\n[[dynamics.scenario]]\nname = \"long {}\"\ncurrent = \"1 %\"\nduration = \"400 s\"\n", i);
  REQUIRE_THROWS_WITH(sim(text),
                      Catch::Matchers::Contains("dynamics.scenario: 3 scenarios: the runs would take "
                                                "2.4e+07 steps of 0.0001 s in all; at most 20000000 are "
                                                "allowed"));
}

TEST_CASE("a case without a dynamics table cannot be simulated and says what is missing") {
  std::string text = example_text("hst-design1.toml");
  text = text.substr(0, text.find("[dynamics]"));
  REQUIRE_THROWS_WITH(sim(text), Catch::Matchers::Contains("missing table [dynamics]"));
}

// --- Limits of the linear model, durations, steps -----------------------------------------------

namespace {
const dynamics::limit_crossing* crossing(const dynamics::run_result& r, dynamics::limit_kind k) {
  for (const auto& x : r.limits)
    if (x.limit == k) return &x;
  return nullptr;
}
std::string scenario(const std::string& name, const std::string& body) {
  return fmt::format("\n[[dynamics.scenario]]\nname = \"{}\"\n{}\n", name, body);
}
}  // namespace

TEST_CASE(
    "a +60 % current step on design 1 crosses the pump's flow and current limits at the hand-derived times") {
  // Design 1: U_m = 0.473 A, so Δu = 0.2838 A. Uncompensated, q_p is a first-order lag of the
  // current alone (a31 = a32 = 0, eq. 4.22): q_p(t) = K_s·K_q·Δu·(1 − e^{−t/τ_p}).
  const sim s(example_text("hst-design1.toml") +
              scenario("big", "current = \"60 %\"\nmodels = [\"uncompensated\"]"));
  const auto& st = s.r.setup;
  const auto& r = run(s.r, "big", "uncompensated");
  const double Ks = 0.66987, Kq = 4.6954e-3, tau = 0.3, du = 0.6 * 0.473;
  // Q_0 = D_m·Ω_0/η_v = 4.7428e-5 × 16 / 0.9; Q_p,max = 54.8 cm³/rev × 1450 rpm × 0.95.
  const double Q0 = 4.7428e-5 * 16 / 0.9, Qmax = 54.8e-6 * 1450 / 60 * 0.95;
  CHECK(st.op.Q_0 == Approx(Q0).epsilon(1e-4));
  CHECK(st.Q_pump_max == Approx(Qmax).epsilon(1e-4));
  const double t_star = -tau * std::log(1 - (Qmax - Q0) / (Ks * Kq * du));
  const auto* q = crossing(r, dynamics::limit_kind::pump_flow_max);
  REQUIRE(q);
  CHECK(q->first_time >= t_star - 1e-3);
  CHECK(q->first_time <= t_star + 2e-3);
  // U_0 + Δu = 0.2681 + 0.2838 A against the range I_max − I_0 = 0.4 A: from the start.
  const auto* u = crossing(r, dynamics::limit_kind::control_current_range);
  REQUIRE(u);
  CHECK(u->first_time == 0.0);
  CHECK(u->extreme == Approx(st.op.U_0 + du).epsilon(1e-9));
  CHECK(u->bound == Approx(0.4).epsilon(1e-9));
  CHECK(crossing(r, dynamics::limit_kind::motor_speed_reversed) == nullptr);
  // The findings name the scenario, the limits and the time after which the response is not physical.
  const auto f = review::review_dynamics(s.r);
  bool found = false;
  for (const auto& x : f)
    if (x.code == "linear-limit-crossed" && x.text().find("“big”") != std::string::npos) {
      found = true;
      CHECK_THAT(x.text(), Catch::Contains("pump_flow_max") && Catch::Contains("control_current_range") &&
                               Catch::Contains("not physical"));
    }
  CHECK(found);
}

TEST_CASE("a -90 % current step reverses the pump flow and the motor, and a small step crosses nothing") {
  const sim s(example_text("hst-design1.toml") + scenario("down", "current = \"-90 %\"") +
              scenario("small", "current = \"1 %\""));
  const double Ks = 0.66987, Kq = 4.6954e-3, tau = 0.3, du = -0.9 * 0.473;
  const double Q0 = 4.7428e-5 * 16 / 0.9;
  const auto& r = run(s.r, "down", "uncompensated");
  // Q_0 + K_s·K_q·Δu·(1 − e^{−t/τ_p}) = 0 at t = −τ_p·ln(1 − Q_0/(K_s·K_q·|Δu|)).
  const double t_rev = -tau * std::log(1 - Q0 / (Ks * Kq * -du));
  const auto* q = crossing(r, dynamics::limit_kind::pump_flow_reversed);
  REQUIRE(q);
  CHECK(q->first_time == Approx(t_rev).margin(2e-3));
  // Steady state ω = K_s·K_q·η_v·Δu/D_m = −25.0 rad/s below Ω_0 = 16 rad/s: the motor reverses.
  CHECK(Ks * Kq * 0.9 * du / 4.7428e-5 < -16);
  CHECK(crossing(r, dynamics::limit_kind::motor_speed_reversed) != nullptr);
  CHECK(crossing(r, dynamics::limit_kind::inlet_pressure_below_zero) != nullptr);
  // U_0 − 0.4257 A < 0: below the control range from the start.
  const auto* u = crossing(r, dynamics::limit_kind::control_current_range);
  REQUIRE(u);
  CHECK(u->extreme < 0);
  for (const char* model : {"uncompensated", "compensated"}) CHECK(run(s.r, "small", model).limits.empty());
}

TEST_CASE(
    "a scenario without a duration runs until both models have settled, from six time constants of the "
    "slowest pole") {
  // Design 1: the slowest pole is the uncompensated pair's real part −1.25 1/s: 6/1.25 = 4.8 s,
  // rounded up to 5 s, settles every default run.
  const sim s(example_text("hst-design1.toml"));
  for (const auto& r : s.r.runs) {
    INFO(r.name << " " << r.model);
    CHECK(r.duration == Approx(5.0));
    CHECK_FALSE(r.duration_given);
    CHECK(r.settled());
  }
  CHECK(dynamics::round_up_125(4.8) == 5.0);
  CHECK(dynamics::round_up_125(0.61) == 1.0);
  CHECK(dynamics::round_up_125(12.0) == 20.0);
  CHECK(dynamics::round_up_125(2.0) == 2.0);
}

TEST_CASE("a slow, lightly damped drive gets runs long enough to settle") {
  // 100 times the inertia: the pair's σ = B/(2J) drops to about 0.0125 1/s (B/J dominates the
  // uncompensated damping of design 1): 6/0.0125 = 480 s → 500 s, within the 1000 s cap at 1 ms.
  const std::string text =
      with(example_text("hst-design1.toml"), "step = \"1 ms\"", "step = \"1 ms\"\ninertia = \"800 kg*m2\"");
  const sim s(text);
  double sigma = 1e9;
  for (const auto* m : {&s.r.uncompensated, &s.r.compensated})
    for (const auto& e : m->eigenvalues) sigma = std::min(sigma, -e.real());
  CHECK(sigma < 0.05);
  for (const auto& r : s.r.runs) {
    INFO(r.name << " " << r.model << " " << r.duration);
    CHECK(r.settled());
    CHECK(r.duration >= dynamics::round_up_125(6 / sigma) - 1e-9);
    CHECK(r.duration <= s.r.duration_cap);
  }
}

TEST_CASE("a given duration that ends unsettled is kept, and the finding names a duration that settles it") {
  const sim s(example_text("hst-design1.toml") +
              scenario("short", "current = \"10 %\"\nduration = \"0.5 s\""));
  const auto& r = run(s.r, "short", "uncompensated");
  CHECK(r.duration == Approx(0.5));
  CHECK(r.duration_given);
  CHECK_FALSE(r.settled());
  REQUIRE(r.settles_within);
  // Doublings of 0.5 s: the uncompensated speed settles after 2.03 s (5 s run), so 4 s is the first.
  CHECK(*r.settles_within == Approx(4.0));
  bool found = false;
  for (const auto& f : review::review_dynamics(s.r))
    if (f.code == "run-not-settled" && f.text().find("“short” (uncompensated") != std::string::npos) {
      found = true;
      CHECK_THAT(f.text(), Catch::Contains("given duration of 0.5 s") && Catch::Contains("4 s settles it"));
    }
  CHECK(found);
}

TEST_CASE("a step size that gives fewer than 20 samples per period is a finding") {
  // The uncompensated pair's ω_d = 13.25 rad/s: period 0.474 s; at 30 ms that is 15.8 samples.
  const sim s(with(example_text("hst-design1.toml"), "step = \"1 ms\"", "step = \"30 ms\""));
  REQUIRE(s.r.samples_per_period);
  CHECK(*s.r.samples_per_period == Approx(2 * std::numbers::pi / (13.25 * 0.03)).epsilon(1e-3));
  bool found = false;
  for (const auto& f : review::review_dynamics(s.r)) found = found || f.code == "coarse-step-size";
  CHECK(found);
  const sim fine(example_text("hst-design1.toml"));
  for (const auto& f : review::review_dynamics(fine.r)) CHECK(f.code != "coarse-step-size");
}

TEST_CASE(
    "absolute steps beyond ten times their basis or below round-off are refused naming the scenario key") {
  const std::string base = example_text("hst-design1.toml");
  REQUIRE_THROWS_WITH(
      sim(base + scenario("huge", "current = \"1e307 A\"")),
      Catch::Contains("dynamics.scenario[0].current: 1e+307 A: a step may be at most 10 times U_m"));
  REQUIRE_THROWS_WITH(
      sim(base + scenario("tiny", "current = \"1e-320 A\"")),
      Catch::Contains("dynamics.scenario[0].current") && Catch::Contains("must be at least 1e-06"));
  REQUIRE_THROWS_WITH(
      sim(base + scenario("t", "torque = \"1e9 N*m\"")),
      Catch::Contains("dynamics.scenario[0].torque: 1e+09 N*m: a step may be at most 10 times"));
  // Within the bounds: 10 × U_m is allowed.
  CHECK_NOTHROW(sim(base + scenario("ok", "current = \"4.7 A\"\nduration = \"1 s\"")));
}

TEST_CASE("an operating speed the pump cannot deliver is an error naming the key") {
  // Design 1's pump gives 75.49 L/min at full swivel; 30 rad/s needs 4.7428e-5 × 30/0.9 = 94.9 L/min.
  REQUIRE_THROWS_WITH(
      sim(with(example_text("hst-design1.toml"), "operating_speed = \"16 rad/s\"",
               "operating_speed = \"30 rad/s\"")),
      Catch::Contains("dynamics.operating_speed") && Catch::Contains("above the flow of pump"));
}

TEST_CASE("the thesis's U_m of design 1 lies above the pump's control range, which the review says") {
  // U_m = 0.473 A (Table 5.1) against I_max − I_0 = 0.4 A of the pump's control data.
  const sim s(example_text("hst-design1.toml"));
  bool found = false;
  for (const auto& f : review::review_dynamics(s.r)) found = found || f.code == "basis-current-out-of-range";
  CHECK(found);
}

// --- An independent check of the reported metrics on both examples -------------------------------

namespace {
/// The continuous step response x(t) = A⁻¹(e^{At} − I)·(B·u + C·m), with e^{At} from the
/// eigendecomposition of A: independent of the ZOH discretisation and of the recurrence.
struct analytic_response {
  Eigen::Matrix3cd V, Vinv;
  Eigen::Vector3cd lambda, w;  ///< w = V⁻¹·A⁻¹·(B·u + C·m)
  analytic_response(const dynamics::linear_model& lm, double u, double m) {
    Eigen::EigenSolver<Eigen::Matrix3d> es(lm.A);
    V = es.eigenvectors();
    lambda = es.eigenvalues();
    Vinv = V.inverse();
    const Eigen::Vector3d f = lm.B * u + lm.C * m;
    w = Vinv * (lm.A.inverse() * f).cast<std::complex<double>>();
  }
  double state(int k, double t) const {
    std::complex<double> x = 0;
    for (int i = 0; i < 3; ++i) x += V(k, i) * (std::exp(lambda(i) * t) - 1.0) * w(i);
    return x.real();
  }
};

/// Overshoot [%] and 2 % settling time [s] of the analytic state k against its steady state,
/// from a 10 µs scan refined by bisection: a different sampling and algorithm than measure's.
std::pair<double, double> analytic_metrics(const analytic_response& a, int k, double ss, double duration) {
  const double dt = 1e-5;
  const double s = ss > 0 ? 1 : -1;
  double extreme = 0, last_out = -1;
  for (double t = 0; t <= duration; t += dt) {
    const double y = a.state(k, t);
    extreme = std::max(extreme, s * y);
    if (std::abs(y - ss) > 0.02 * std::abs(ss)) last_out = t;
  }
  double lo = last_out, hi = last_out + dt;  // |y − ss| crosses the band edge in (lo, hi)
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::abs(a.state(k, mid) - ss) > 0.02 * std::abs(ss) ? lo : hi) = mid;
  }
  return {100 * std::max(0.0, (extreme - std::abs(ss)) / std::abs(ss)), hi};
}
}  // namespace

TEST_CASE("the overshoot and settling time of one run per example agree with the continuous response") {
  struct which {
    const char* example;
    const char* scenario;
    const char* model;
    int state;  ///< 0 speed, 1 pressure
  };
  for (const which w : {which{"hst-design1.toml", "u +10 % U_m", "uncompensated", 0},
                        which{"hst-design2.toml", "u +10 % U_m", "compensated", 1}}) {
    INFO(w.example << " " << w.scenario << " " << w.model);
    const sim s(example_text(w.example));
    const auto& r = run(s.r, w.scenario, w.model);
    REQUIRE(r.tr.relief_open_time == 0);  // the linear response is the whole story
    const auto& lm = std::string(w.model) == "compensated" ? s.r.compensated.lm : s.r.uncompensated.lm;
    const analytic_response a(lm, r.du, r.dm);
    const double ss = r.x_ss[w.state];
    CHECK(a.state(w.state, 1e4) == Approx(ss).epsilon(1e-9));  // the response goes to −A⁻¹(B·u)
    const auto [overshoot, settling] = analytic_metrics(a, w.state, ss, r.duration);
    const auto& m = w.state == 0 ? r.speed : r.pressure;
    REQUIRE(m.overshoot_pct);
    REQUIRE(m.settling_time);
    // Sampled at 1 ms, the peak may fall up to half a step beside the continuous one.
    CHECK(*m.overshoot_pct == Approx(overshoot).margin(0.05));
    CHECK(*m.settling_time == Approx(settling).margin(2e-3));
  }
}

TEST_CASE(
    "the worst overshoot counts the current steps that settled within the model's limits, once for every "
    "reader") {
  // Design 1 with 100 times the inertia, a −90 % step (beyond the limits: reversed flow and
  // speed; its swing opens the relief valve, so it overshoots its settled value by far more than
  // the +10 % step) and a torque step: neither counts; the +10 % current step does.
  const sim s(
      with(example_text("hst-design1.toml"), "step = \"1 ms\"", "step = \"1 ms\"\ninertia = \"800 kg*m2\"") +
      scenario("up", "current = \"10 %\"") + scenario("down", "current = \"-90 %\"") +
      scenario("load", "torque = \"50 %\""));
  double expected = 0;
  for (const auto& r : s.r.runs)
    if (r.dm == 0 && r.du != 0 && r.limits.empty() && r.speed.settled && r.speed.overshoot_pct)
      expected = std::max(expected, *r.speed.overshoot_pct);
  REQUIRE(s.r.worst_overshoot);
  CHECK(*s.r.worst_overshoot == expected);
  CHECK_FALSE(run(s.r, "down", "uncompensated").limits.empty());
  CHECK(run(s.r, "down", "uncompensated").speed.overshoot_pct.value_or(0) > expected);  // excluded
  CHECK(*s.r.worst_overshoot == *run(s.r, "up", "uncompensated").speed.overshoot_pct);
  CHECK(*s.r.worst_overshoot_compensated == Approx(0.0).margin(1e-6));
  // Every run without a duration has settled, and every crossed limit is a finding of its run.
  const auto findings = review::review_dynamics(s.r);
  for (const auto& r : s.r.runs) {
    INFO(r.name << " " << r.model);
    CHECK(r.settled());
    for (const auto& x : r.limits) {
      bool named = false;
      for (const auto& f : findings)
        named = named || (f.code == "linear-limit-crossed" &&
                          f.subject == "scenario “" + r.name + "” (" + to_string(r.model) + ")" &&
                          f.text().find(dynamics::to_string(x.limit)) != std::string::npos);
      CHECK(named);
    }
  }
}
