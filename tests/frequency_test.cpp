// Frequency response and the K_p chart (dynamics/frequency.hpp) against hand-derived numbers: a
// second-order system's Bode magnitude, phase, resonance and bandwidth; the HST's DC gains
// against its analytic steady states; the root locus against the roots of eq. B.9/B.10; the
// tuned K_p on the chart; and the compensation loop's return ratio.
#include "dynamics/frequency.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "catalogue/catalogue.hpp"
#include "design/select.hpp"
#include "dynamics/runs.hpp"
#include "losses/losses.hpp"

using namespace hstcad;
using namespace hstcad::dynamics;
constexpr double pi = std::numbers::pi;

namespace {

/// ω_m = x₁ of ẍ + 2ζω_n·ẋ + ω_n²·x = ω_n²·u, padded with a decoupled third state: G = ω_n²/(s² + 2ζω_n s +
/// ω_n²).
linear_model second_order(double zeta, double wn) {
  linear_model lm;
  lm.A << 0, 1e5, 0,  // state 2 is scaled by 1e-5 in the default scaling: keep it O(1) in the solver
      -wn * wn * 1e-5, -2 * zeta * wn, 0,  //
      0, 0, -1;
  lm.B << 0, wn * wn * 1e-5, 0;
  return lm;
}

dynamics_result example(const std::string& name) {
  std::ifstream in(std::string(HSTCAD_EXAMPLES) + "/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  const case_file c = parse_case(ss.str(), name);
  const auto d = design::select(c, catalogue::load_library(HSTCAD_CATALOGUES));
  const auto t = losses::tabulate(c, d, c.oil.nu);
  return run_dynamics(c, d, t);
}

}  // namespace

TEST_CASE("a second-order system's Bode magnitude, phase, resonant peak and bandwidth match the formulas") {
  for (const double zeta : {0.1, 0.3, 0.5}) {
    INFO("zeta " << zeta);
    const double wn = 10;
    const linear_model lm = second_order(zeta, wn);
    // |G(jω_n)| = 1/(2ζ), ∠G(jω_n) = −90°; ∠G(jω) = −atan2(2ζω/ω_n, 1 − (ω/ω_n)²).
    const cplx at_wn = frequency_response(lm, 0, lm.B, wn);
    CHECK(std::abs(at_wn) == Approx(1 / (2 * zeta)).epsilon(1e-9));
    CHECK(std::arg(at_wn) * 180 / pi == Approx(-90).margin(1e-7));
    const double w = 3.7;
    const cplx g = frequency_response(lm, 0, lm.B, w);
    const double r = w / wn;
    CHECK(std::abs(g) == Approx(1 / std::hypot(1 - r * r, 2 * zeta * r)).epsilon(1e-9));
    CHECK(std::arg(g) == Approx(-std::atan2(2 * zeta * r, 1 - r * r)).epsilon(1e-9));
    std::vector<double> grid;
    for (int i = 0; i < 400; ++i) grid.push_back(0.1 * std::pow(1e4, i / 399.0));
    const auto tf =
        analyse_transfer("speed_per_current", "-", lm, discretize(lm, 1e-3), 0, false, grid, pi / 1e-3);
    CHECK(tf.dc_gain == Approx(1).epsilon(1e-9));
    // M_r = 1/(2ζ√(1−ζ²)) at ω_r = ω_n√(1−2ζ²), for ζ < 1/√2.
    REQUIRE(tf.resonant_peak_db);
    CHECK(*tf.resonant_peak_db ==
          Approx(20 * std::log10(1 / (2 * zeta * std::sqrt(1 - zeta * zeta)))).epsilon(1e-6));
    CHECK(*tf.resonant_frequency == Approx(wn * std::sqrt(1 - 2 * zeta * zeta)).epsilon(1e-4));
    // ω_b = ω_n·√(1 − 2ζ² + √(4ζ⁴ − 4ζ² + 2)).
    REQUIRE(tf.bandwidth);
    CHECK(*tf.bandwidth ==
          Approx(wn * std::sqrt(1 - 2 * zeta * zeta + std::sqrt(4 * std::pow(zeta, 4) - 4 * zeta * zeta + 2)))
              .epsilon(1e-9));
  }
}

TEST_CASE("an overdamped response has a bandwidth but no resonance") {
  const linear_model lm = second_order(1.5, 10);
  std::vector<double> grid;
  for (int i = 0; i < 400; ++i) grid.push_back(0.1 * std::pow(1e4, i / 399.0));
  const auto tf = analyse_transfer("x", "-", lm, discretize(lm, 1e-3), 0, false, grid, pi / 1e-3);
  CHECK_FALSE(tf.resonant_peak_db);
  CHECK(tf.bandwidth);
}

TEST_CASE(
    "the ZOH response agrees with the continuous one well below the Nyquist frequency and is cut there") {
  const linear_model lm = second_order(0.3, 10);
  const double T = 1e-3;
  const discrete_model dm = discretize(lm, T);
  // ZOH: G_d(e^{jωT}) ≈ G(jω)·e^{−jωT/2} for ωT ≪ 1.
  const double w = 5;
  const cplx gd = discrete_response(dm, 0, dm.H, w),
             g = frequency_response(lm, 0, lm.B, w) * std::exp(cplx(0, -w * T / 2));
  CHECK(std::abs(gd - g) < 1e-4 * std::abs(g));
  const auto grid = frequency_grid({&lm}, T);
  CHECK(grid.back() <= pi / T * (1 + 1e-12));
  CHECK(grid.front() ==
        Approx(std::min(1.0, 10.0) / 10).epsilon(1e-9));  // a decade below the slowest |λ| = 1
}

TEST_CASE("the DC gains of both HST examples are the analytic steady states") {
  for (const char* ex : {"hst-design1.toml", "hst-design2.toml"}) {
    INFO(ex);
    const auto r = example(ex);
    const auto& p = r.setup.p;
    const auto f = analyse_frequency(p, thesis_family(p), r.setup.T, r.setup.U_m, std::nullopt);
    // Uncompensated: ω = K_s·K_q·η_v·u/D_m, p_i = B·ω/(D_m·η_m); a torque step leaves ω unchanged.
    CHECK(f.uncompensated.tfs[0].dc_gain == Approx(p.K_s * p.K_q * p.eta_v / p.D_m).epsilon(1e-9));
    CHECK(f.uncompensated.tfs[1].dc_gain ==
          Approx(p.B * p.K_s * p.K_q * p.eta_v / p.D_m / (p.D_m * p.eta_m)).epsilon(1e-9));
    CHECK(std::abs(f.uncompensated.tfs[2].dc_gain) < 1e-12);
    CHECK_FALSE(f.uncompensated.tfs[2].resonant_peak_db);  // G(0) = 0: no M_r, but a frequency
    CHECK(f.uncompensated.tfs[2].resonant_frequency);
    // Compensated droop: −K_q·K_p/(D_m·η_m) / (D_m/η_v + K_q·K_p·B/(D_m·η_m)) per N·m.
    const double droop =
        -p.K_q * p.K_p / (p.D_m * p.eta_m) / (p.D_m / p.eta_v + p.K_q * p.K_p * p.B / (p.D_m * p.eta_m));
    CHECK(f.compensated.tfs[2].dc_gain == Approx(droop).epsilon(1e-9));
    // The steady states of the step runs are the DC gains times the steps.
    for (const auto& run : r.runs) {
      if (run.tr.relief_open_time > 0 || run.model != hstcad::dynamics::model_kind::uncompensated ||
          run.dm != 0)
        continue;
      CHECK(run.x_ss[0] == Approx(f.uncompensated.tfs[0].dc_gain * run.du).epsilon(1e-9));
    }
  }
}

TEST_CASE("the root locus follows eq. B.9/B.10 and -1/tau_p, and the tuned K_p gives the target damping") {
  for (const char* ex : {"hst-design1.toml", "hst-design2.toml"}) {
    INFO(ex);
    const auto r = example(ex);
    const auto& p = r.setup.p;
    const auto f = analyse_frequency(p, thesis_family(p), r.setup.T, r.setup.U_m, 0.7);
    REQUIRE(f.chart.points.size() > 50);
    CHECK(f.chart.points.front().K_p == 0);
    CHECK(f.chart.points.back().K_p >= 3 * p.K_p * (1 - 1e-12));
    for (const auto& k : f.chart.points) {
      INFO("K_p " << k.K_p);
      hst_parameters q = p;
      q.K_p = k.K_p;
      const auto est = estimate(q);  // s² + 2ζω₀s + ω₀² = 0, eq. B.9/B.10
      const cplx disc = std::sqrt(cplx(est.zeta * est.zeta - 1, 0));
      const cplx s1 = est.omega_0 * (-est.zeta + disc), s2 = est.omega_0 * (-est.zeta - disc);
      std::vector<cplx> expected{s1, s2, cplx(-1 / p.tau_p, 0)};
      for (const auto& e : expected) {
        double best = 1e300;
        for (const auto& x : k.poles) best = std::min(best, std::abs(x - e));
        CHECK(best < 1e-6 * std::abs(e));
      }
      CHECK(k.zeta == Approx(std::min(1.0, est.zeta)).epsilon(1e-9));
    }
    // The tuning of eq. B.9/B.10 for ζ = 0.7 is a point of the chart, with ζ = 0.7 there.
    const double tuned = tune_K_p(p, 0.7);
    bool found = false;
    for (const auto& k : f.chart.points)
      if (k.K_p == tuned) {
        found = true;
        CHECK(k.zeta == Approx(0.7).epsilon(1e-9));
      }
    CHECK(found);
    REQUIRE(f.chart.band_from);
    CHECK(*f.chart.band_from == Approx(tuned).epsilon(1e-6));
  }
}

TEST_CASE(
    "the compensation loop's return ratio closes on the compensated poles, with its margins where |L| = 1") {
  const auto r = example("hst-design1.toml");
  const auto& p = r.setup.p;
  const auto f = analyse_frequency(p, thesis_family(p), r.setup.T, r.setup.U_m, std::nullopt);
  // L(s) = K_p·K_q·(β_e/V)·(s + B/J)/(s² + (B/J)·s + D_m²·η_m·β_e/(J·V·η_v)), derived by hand.
  const auto L = [&](cplx s) {
    return p.K_p * p.K_q * (p.beta_e / p.V) * (s + p.B / p.J) /
           (s * s + (p.B / p.J) * s + p.D_m * p.D_m * p.eta_m * p.beta_e / (p.J * p.V * p.eta_v));
  };
  // 1 + L = 0 at the compensated pair.
  for (const auto& e : r.compensated.eigenvalues)
    if (std::abs(e.imag()) > 0) CHECK(std::abs(1.0 + L(e)) < 1e-6);
  for (std::size_t i = 0; i < f.omega.size(); i += 37)
    CHECK(std::abs(f.loop.L[i] - L(cplx(0, f.omega[i]))) < 1e-9 * std::abs(L(cplx(0, f.omega[i]))));
  REQUIRE(f.loop.gain_crossover);
  CHECK(std::abs(L(cplx(0, *f.loop.gain_crossover))) == Approx(1).epsilon(1e-9));
  // The angular distance from −180°: 180° − |∠L| with ∠L in (−180°, 180°].
  CHECK(*f.loop.phase_margin_deg ==
        Approx(180 - std::abs(std::arg(L(cplx(0, *f.loop.gain_crossover)))) * 180 / pi).epsilon(1e-9));
  CHECK(*f.loop.phase_margin_deg > 0);
  CHECK(*f.loop.phase_margin_deg <= 180);
  // A zero over a second-order denominator: the phase stays above −180°, no gain margin.
  CHECK_FALSE(f.loop.gain_margin_db);
}

TEST_CASE("the phase at the bandwidth is continued from the phase at zero frequency") {
  // A chain of three lags 10/(s + 10) (the off-diagonal 1e5 and 1e-8 undo the states' default
  // scaling): |G| = 1/√2 where (1 + (ω/10)²)³ = 2, i.e. ω_b = 10·√(2^{1/3} − 1), and there
  // ∠G = −3·atan(ω_b/10).
  linear_model lm;
  lm.A << -10, 1e5 * 10, 0,  //
      0, -10, 1e-8 * 10,     //
      0, 0, -10;
  lm.B << 0, 0, 10 * 1e3;
  std::vector<double> grid;
  for (int i = 0; i < 400; ++i) grid.push_back(0.01 * std::pow(1e5, i / 399.0));
  const auto tf = analyse_transfer("x", "-", lm, discretize(lm, 1e-4), 0, false, grid, pi / 1e-4);
  const double wb = 10 * std::sqrt(std::cbrt(2.0) - 1);
  REQUIRE(tf.bandwidth);
  CHECK(*tf.bandwidth == Approx(wb).epsilon(1e-9));
  CHECK(*tf.phase_at_bandwidth_deg == Approx(-3 * std::atan(wb / 10) * 180 / pi).epsilon(1e-9));
  // And a lag whose phase passes −180° before the bandwidth keeps going: the uncompensated
  // speed of design 2 reads −210.8°, not +149.2°.
  const auto r = example("hst-design2.toml");
  const auto f = analyse_frequency(r.setup.p, thesis_family(r.setup.p), r.setup.T, r.setup.U_m, std::nullopt);
  REQUIRE(f.uncompensated.tfs[0].phase_at_bandwidth_deg);
  CHECK(*f.uncompensated.tfs[0].phase_at_bandwidth_deg < -180);
}
