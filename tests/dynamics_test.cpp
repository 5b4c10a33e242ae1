// The dynamics stage on the thesis's two HST designs: Table 5.1's derived parameters, the
// analytic steady states, Appendix B's estimates, K_p tuning, bad input, and the conclusions of
// chapter VI — each against numbers computed by hand or printed in the thesis.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "catalogue/catalogue.hpp"
#include "core/error.hpp"
#include "dynamics/runs.hpp"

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
    if (x.name == name && x.model == model) return x;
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
  // Given in the case, as ERRATA.md prescribes: V, U_m, K_p and the relief setting.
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
  CHECK_WITHIN_1PCT(st.beta_a, 3.36e7);  // print "3.36x10^5" repaired (ERRATA.md)
  CHECK_WITHIN_1PCT(param(st, "bulk_modulus_pa"), 0.951e9);
  CHECK_WITHIN_1PCT(param(st, "kq_m3_rad_s"), 1.526e-3);
  CHECK_WITHIN_1PCT(param(st, "ks_rad_a"), 1.056);
  CHECK_WITHIN_1PCT(param(st, "tau_p_s"), 0.1);
  CHECK_WITHIN_1PCT(st.U_rated, 0.321);  // fits the CAD's 22.7 cm3/rev motor (ERRATA.md)
  CHECK_WITHIN_1PCT(st.op.Omega_0, 96.0);
  // D_m: Table 5.1 prints 0.356e-5, the CAD chose 22.7 cm3/rev = 0.3613e-5 m3/rad (ERRATA.md);
  // P_0 follows it: (6.5 + 0.56556·96)/(0.3613e-5·0.94) = 179.01 bar, not the table's 181.795.
  CHECK(param(st, "displacement_m3_rad") == Approx(22.7e-6 / (2 * pi)).epsilon(1e-9));
  CHECK(st.op.P_0 == Approx((6.5 + (20.0 / 36 + 0.01) * 96) / (22.7e-6 / (2 * pi) * 0.94)).epsilon(1e-9));
}

TEST_CASE("the uncompensated steady state is omega = Ks·Kq·eta_v·u/Dm and a torque step leaves it unchanged") {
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
    const double w_ss = -p.K_q * p.K_p * m / (p.D_m * p.eta_m) / (p.D_m / p.eta_v + p.K_q * p.K_p * p.B / (p.D_m * p.eta_m));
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
      INFO(m->name);
      const double Kp = m->name == "compensated" ? p.K_p : 0.0;
      const double w2 = p.beta_e / (p.J * p.V) * (p.D_m * p.D_m * p.eta_m / p.eta_v + p.K_q * Kp * p.B);
      const double zw2 = p.B / p.J + p.beta_e / p.V * p.K_q * Kp;
      REQUIRE(m->oscillatory);
      CHECK(*m->omega_n == Approx(std::sqrt(w2)).epsilon(1e-9));
      CHECK(*m->zeta == Approx(zw2 / (2 * std::sqrt(w2))).epsilon(1e-9));
      bool has_pump_pole = false;
      for (const auto& e : m->eigenvalues)
        has_pump_pole = has_pump_pole || (std::abs(e.imag()) < 1e-9 && e.real() == Approx(-1 / p.tau_p).epsilon(1e-9));
      CHECK(has_pump_pole);
      CHECK(m->estimate.omega_0 == Approx(std::sqrt(w2)).epsilon(1e-12));
    }
  }
}

TEST_CASE("K_p tuned for a damping ratio of 0.7 gives 0.7 in the compensated model's eigenvalues") {
  // Design 1: bisection on eq. B.9/B.10 by hand (outside hstcad) gives K_p = 6.43306e-9 rad/Pa.
  const std::string text = with(example_text("hst-design1.toml"), "kp = \"0.7e-8 rad/Pa\"", "target_damping = 0.7");
  const sim s(text);
  CHECK(s.r.setup.K_p_tuned);
  CHECK(s.r.setup.p.K_p == Approx(6.43306e-9).epsilon(1e-5));
  CHECK(*s.r.compensated.zeta == Approx(0.7).epsilon(1e-9));
  CHECK_FALSE(given(s.r.setup, "kp_rad_pa"));
}

TEST_CASE("current and torque steps together give the sum of each alone when the relief valve stays shut") {
  std::string text = with(example_text("hst-design1.toml"), "relief_setting = \"120 bar\"", "relief_setting = \"500 bar\"");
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
  CHECK(s.r.runs[0].model == "compensated");
  CHECK(s.r.runs[0].du == Approx(0.2 * 0.467));
  CHECK(s.r.runs[0].dm == Approx(-0.1 * 6.5));
  CHECK(s.r.runs[0].duration == Approx(1.0));  // τ_p = 0.1 s < 0.2 s: 1 s by default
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
  fails("step = \"1 ms\"", "mechanical_efficiency = 1.2", "dynamics.mechanical_efficiency: 1.2: must lie in (0, 1]");
  fails("step = \"1 ms\"", "volumetric_efficiency = 0", "dynamics.volumetric_efficiency: 0: must lie in (0, 1]");
  // Design 1's fastest poles have |λ| = 15.07 1/s (compensated pair): T must stay below 66 ms.
  fails("step = \"1 ms\"", "step = \"0.1 s\"", "dynamics.step: 0.1 s: the step size must be below the fastest time constant");
  fails("kp = \"0.7e-8 rad/Pa\"", "", "dynamics.kp: missing key; give kp (rad/Pa) or target_damping");
  fails("oil_bulk_modulus = \"1.38e9 Pa\"", "", "dynamics.oil_bulk_modulus: missing key");
  fails("operating_speed = \"16 rad/s\"", "", "dynamics.operating_speed: missing key");
  fails("relief_setting = \"120 bar\"", "relief_setting = \"50 bar\"", "must lie above the operating pressure P_0 = 80.71");
}

TEST_CASE("a run longer than ten million steps is refused before it starts") {
  std::string text = with(example_text("hst-design1.toml"), "step = \"1 ms\"", "step = \"0.1 ms\"");
  text += "\n[[dynamics.scenario]]\nname = \"long\"\ncurrent = \"1 %\"\nduration = \"1200 s\"\n";
  REQUIRE_THROWS_WITH(sim(text), Catch::Matchers::Contains("the run \"long\" would take 1.2e+07 steps of 0.0001 s; "
                                                           "at most 10000000 are allowed"));
}

TEST_CASE("runs of twenty million steps in all are refused before any starts, each run being allowed") {
  // Three scenarios of 4e6 steps on both models: 2.4e7 steps, each run under its own 1e7 limit.
  std::string text = with(example_text("hst-design1.toml"), "step = \"1 ms\"", "step = \"0.1 ms\"");
  for (int i = 0; i < 3; ++i)
    text += fmt::format("\n[[dynamics.scenario]]\nname = \"long {}\"\ncurrent = \"1 %\"\nduration = \"400 s\"\n", i);
  REQUIRE_THROWS_WITH(sim(text), Catch::Matchers::Contains("dynamics.scenario: 3 scenarios: the runs would take "
                                                           "2.4e+07 steps of 0.0001 s in all; at most 20000000 are "
                                                           "allowed"));
}

TEST_CASE("a case without a dynamics table cannot be simulated and says what is missing") {
  std::string text = example_text("hst-design1.toml");
  text = text.substr(0, text.find("[dynamics]"));
  REQUIRE_THROWS_WITH(sim(text), Catch::Matchers::Contains("missing table [dynamics]"));
}
