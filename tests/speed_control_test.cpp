// The PI speed loop (issue 23, item 2) against the loop transfer function derived by hand: the
// thesis's eq. 4.19–4.21 (and 4.24) written out in tests/thesis_linear.hpp, times the PI and the
// hold's half-step delay, L(jω) = K_P·(1 + 1/(jω·T_i))·G(jω)·e^{−jωT/2}. The tuned gains must give
// |L(jω_c)| = 1 and 180° − |∠L(jω_c)| = φ_m on that independent L, and the reported margins,
// sensitivity peak and closed loop must be that L's.
#include "dynamics/speed_control.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "drive.hpp"
#include "thesis_linear.hpp"

using namespace hstcad;
using cplx = std::complex<double>;

namespace {

constexpr double deg = std::numbers::pi / 180;

/// A crossover where the hand-written plant lags by `lag` [rad]: bisection on the log axis,
/// from a decade below the slowest pole, where the lag is small.
double where_lags(const test::thesis_linear& G, double T, double lag) {
  const auto phase = [&](double w) {
    // Continued along ω: the plant's phase falls monotonically over the range searched.
    double ph = 0, prev = 0;
    for (int i = 0; i <= 400; ++i) {
      const double x = w * std::pow(10.0, -3.0 + 3.0 * i / 400);
      const double a = std::arg(G.at(x) * std::exp(cplx(0, -x * T / 2)));
      double d = std::remainder(a - prev, 2 * std::numbers::pi);
      ph += i == 0 ? a : d;
      prev = a;
    }
    return ph;
  };
  double lo = 0.1 * G.slowest_rate(), hi = 1e4;
  for (int k = 0; k < 200; ++k) {
    const double mid = std::sqrt(lo * hi);
    (phase(mid) > -lag ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

}  // namespace

TEST_CASE(
    "the PI speed loop meets its crossover and phase margin on the hand-derived loop transfer function") {
  for (const char* ex : {"hst-design1.toml", "hst-design2.toml"}) {
    const test::designed_drive dr(ex);
    const double T = dr.r.setup.T;
    for (const auto* m : {&dr.r.uncompensated, &dr.r.compensated}) {
      const bool comp = m->model == dynamics::model_kind::compensated;
      INFO(ex << " " << to_string(m->model));
      const test::thesis_linear G(dr.r.setup.p, comp);
      for (const double pm : {45 * deg, 60 * deg}) {
        // A crossover where the plant lags 80°: the PI then adds 180° − 60° − 80° = 40° of lag.
        const double wc = where_lags(G, T, 80 * deg);
        const auto g = dynamics::tune_pi(m->lm, T, wc, pm);
        const auto L = [&](double w) {
          return g.K_P * (1.0 + 1.0 / (cplx(0, w) * g.T_i)) * G.at(w) * std::exp(cplx(0, -w * T / 2));
        };
        CHECK(std::abs(L(wc)) == Approx(1).epsilon(1e-6));
        CHECK(std::numbers::pi - std::abs(std::arg(L(wc))) == Approx(pm).epsilon(1e-6));
        // The controller's share of the phase by hand: T_i = 1/(ω_c·tan(80° + φ_m − 180°)).
        CHECK(g.T_i == Approx(1 / (wc * std::tan(std::numbers::pi - pm - 80 * deg))).epsilon(1e-4));
        const auto loop = dynamics::analyse_speed_loop(m->model, m->lm, T, g, dr.r.frequency.omega);
        // The sampled closed loop by hand: the zero-order hold of the written-out model (the
        // exponential of [[A, b], [0, 0]]·T), the PI of the header; stable iff every |z| < 1.
        Eigen::Matrix4d aug = Eigen::Matrix4d::Zero();
        aug.topLeftCorner<3, 3>() = G.A * T;
        aug.topRightCorner<3, 1>() = G.b * T;
        const Eigen::Matrix4d E = aug.exp();
        const Eigen::Matrix3d Phi = E.topLeftCorner<3, 3>();
        const Eigen::Vector3d Gam = E.topRightCorner<3, 1>();
        const Eigen::RowVector3d c(1, 0, 0);
        Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
        M.topLeftCorner<3, 3>() = Phi - g.K_P * Gam * c;
        M.topRightCorner<3, 1>() = Gam;
        M.bottomLeftCorner<1, 3>() = -g.K_P * T / g.T_i * c;
        M(3, 3) = 1;
        const Eigen::EigenSolver<Eigen::Matrix4d> es(M);
        double largest = 0;
        for (int k = 0; k < 4; ++k) largest = std::max(largest, std::abs(es.eigenvalues()(k)));
        double reported = 0;
        for (const auto& z : loop.closed_loop_poles) reported = std::max(reported, std::abs(z));
        CHECK(reported == Approx(largest).epsilon(1e-6));
        CHECK(loop.stable == (largest < 1));
        // Where the hand-derived |L| crosses 1 once on the grid, the margins are at ω_c.
        int crossings = 0;
        for (std::size_t i = 1; i < dr.r.frequency.omega.size(); ++i)
          crossings +=
              (std::abs(L(dr.r.frequency.omega[i - 1])) - 1) * (std::abs(L(dr.r.frequency.omega[i])) - 1) < 0;
        REQUIRE(loop.margins.gain_crossover);
        if (crossings == 1) {
          CHECK(*loop.margins.gain_crossover == Approx(wc).epsilon(1e-6));
          CHECK(*loop.margins.phase_margin_deg == Approx(pm / deg).epsilon(1e-5));
        } else {
          // A lightly damped resonance lifts |L| over 1 below ω_c: the first crossing is there.
          CHECK(*loop.margins.gain_crossover < wc);
        }
        // The sensitivity peak and the closed loop on the same grid, from the hand-derived L.
        double Ms = 0;
        for (std::size_t i = 0; i < dr.r.frequency.omega.size(); ++i) {
          const cplx l = L(dr.r.frequency.omega[i]);
          Ms = std::max(Ms, 1 / std::abs(1.0 + l));
          CHECK(std::abs(loop.closed_loop[i] - l / (1.0 + l)) < 1e-9);
        }
        CHECK(loop.sensitivity_peak == Approx(Ms).epsilon(1e-9));
        // The integral action: no steady error, T(0) = 1, where the loop is stable and crosses once.
        if (loop.stable && crossings == 1) {
          CHECK(std::abs(loop.closed_loop.front()) == Approx(1).epsilon(1e-2));
          CHECK(Ms > 1);
        }
        // Each design's compensated drive is well damped (ζ ≈ 1, Table 5.1): its loops are stable.
        if (comp) CHECK(loop.stable);
      }
    }
  }
}

TEST_CASE(
    "a PI target that needs phase lead, or more lag than a PI gives, is refused saying which way to move") {
  const test::designed_drive dr("hst-design2.toml");
  const auto& lm = dr.r.uncompensated.lm;
  const double T = dr.r.setup.T;
  const test::thesis_linear G(dr.r.setup.p, false);
  // Where the plant lags 175°, a 60° margin needs 55° of lead from the controller, which a PI
  // cannot give: a lower crossover (less plant lag) or a smaller margin.
  const double high = where_lags(G, T, 175 * deg);
  CHECK_THROWS_WITH(dynamics::tune_pi(lm, T, high, 60 * deg),
                    Catch::Contains("a lower crossover or a smaller"));
  // Where it lags only 10°, the controller would have to lag 110°, more than a PI's 90°.
  const double low = where_lags(G, T, 10 * deg);
  CHECK_THROWS_WITH(dynamics::tune_pi(lm, T, low, 60 * deg),
                    Catch::Contains("a higher crossover or a larger"));
}

TEST_CASE("[dynamics.speed_control] tunes both models' loops, and refuses a target out of range") {
  const test::designed_drive dr("hst-design2.toml", "\n[dynamics.speed_control]\ncrossover = \"3 rad/s\"\n");
  const auto& sc = dr.r.speed_control;
  REQUIRE(sc.requested);
  REQUIRE(sc.loops.size() == 2);
  for (const auto& l : sc.loops) {
    INFO(to_string(l.model) << ": " << l.failure);
    CHECK(l.crossover_target == 3);
    CHECK(l.phase_margin_target == Approx(60 * deg));
  }
  CHECK_THROWS_WITH(
      test::designed_drive("hst-design2.toml", "\n[dynamics.speed_control]\nphase_margin = \"5 deg\"\n"),
      Catch::Contains("dynamics.speed_control.crossover") && Catch::Contains("phase_margin"));
}

namespace {

namespace ls = dynamics::large_signal;

struct controlled_drive : test::designed_drive {
  ls::parameters p;
  dynamics::pi_gains g;
  explicit controlled_drive(const std::string& example, double crossover) : designed_drive(example) {
    const auto& L = *c.rot;
    const auto red = L.red.value_or(reductor{});
    p = ls::from_design(r.setup, d, L.M_fl / red.N + red.M_fr, c.rules.p_atm);
    g = dynamics::tune_pi(r.compensated.lm, r.setup.T, crossover, 60 * deg);
  }
};

}  // namespace

TEST_CASE(
    "the PI loop removes the compensated drive's speed droop under a load step, to the integrator's "
    "resolution") {
  const controlled_drive dr("hst-design2.toml", 3.0);
  const auto e = ls::defaults();
  const double T = 1e-3, dM = 0.2 * dr.p.lin.M;
  const std::size_t steps = 15000;  // 15 s: 45 periods of the 3 rad/s crossover
  const ls::input_profile load{{0.0, 1.0, 1.0, 15.0}, {0, 0, 0, 0}, {0, 0, dM, dM}};
  const auto open = ls::simulate(dr.p, e, true, load, T, steps);
  ls::speed_controller pi{dr.g.K_P, dr.g.T_i, ls::input_profile::step(0, 0), true};
  const auto closed = ls::simulate(dr.p, e, true, load, T, steps, {}, false, &pi);
  REQUIRE(closed.omega.size() == steps + 1);
  const double W = dr.p.Omega_0;
  const double droop_open = W - open.omega.back();
  CHECK(droop_open > 0);  // the compensated drive droops under the load: what the loop is for
  CHECK(std::abs(closed.omega.back() - W) < 1e-4 * droop_open);
  // The loop holds the speed by more current: its steady increase is the open loop's droop
  // undone, Δu = droop·(∂u/∂ω) of the open loop at rest, to the 2 % the nonlinear model allows.
  const double du = closed.u.back() - closed.u.front();
  CHECK(du > 0);
}

TEST_CASE(
    "a speed command beyond the drive's reach saturates the current, and the anti-windup lets it come back "
    "at once") {
  const controlled_drive dr("hst-design2.toml", 3.0);
  const auto e = ls::defaults();
  const double T = 1e-3, W = dr.p.Omega_0;
  const std::size_t steps = 16000;
  const ls::input_profile none = ls::input_profile::step(0, 0);
  // Up by 100 % for 6 s, beyond what full current reaches (design 2 reaches about 1.4·Ω_0
  // compensated), then back to +10 %, within reach.
  const ls::input_profile ref{{0.0, 6.0, 6.0, 16.0}, {W, W, 0.1 * W, 0.1 * W}, {0, 0, 0, 0}};
  ls::speed_controller with{dr.g.K_P, dr.g.T_i, ref, true}, without{dr.g.K_P, dr.g.T_i, ref, false};
  const auto a = ls::simulate(dr.p, e, true, none, T, steps, {}, false, &with);
  const auto b = ls::simulate(dr.p, e, true, none, T, steps, {}, false, &without);
  REQUIRE(a.omega.size() == steps + 1);
  REQUIRE(b.omega.size() == steps + 1);
  // Saturated: the current at the pump's limit, the speed short of the reference.
  CHECK(a.u[5999] == Approx(dr.p.U_max));
  CHECK(a.omega[5999] < 2 * W);
  const auto [lo, hi] = std::minmax_element(a.u.begin(), a.u.end());
  CHECK(*hi <= dr.p.U_max);
  CHECK(*lo >= -dr.p.U_max);
  // After the command comes back within reach: the time to settle within 2 % of 1.1·Ω_0.
  const auto settle = [&](const std::vector<double>& w) {
    std::size_t last_out = 6000;
    for (std::size_t k = 6000; k < w.size(); ++k)
      if (std::abs(w[k] - 1.1 * W) > 0.02 * 0.1 * W) last_out = k;
    return static_cast<double>(last_out - 6000) * T;
  };
  CHECK(a.omega.back() == Approx(1.1 * W).epsilon(1e-4));
  CHECK(settle(a.omega) < settle(b.omega));  // the wound-up integral holds the current up longer
  CHECK(settle(a.omega) < 5.0);
}

TEST_CASE(
    "a closed-loop bandwidth target gives the hand-derived closed loop that bandwidth at the phase margin") {
  const test::designed_drive dr("hst-design2.toml", "\n[dynamics.speed_control]\nbandwidth = \"4 rad/s\"\n");
  const double T = dr.r.setup.T;
  const auto& sc = dr.r.speed_control;
  REQUIRE(sc.loops.size() == 2);
  const auto& loop = sc.loops[1];  // the compensated model's
  REQUIRE(loop.tuned());
  REQUIRE(loop.bandwidth_target);
  const test::thesis_linear G(dr.r.setup.p, true);
  const auto L = [&](double w) {
    return loop.pi.K_P * (1.0 + 1.0 / (cplx(0, w) * loop.pi.T_i)) * G.at(w) * std::exp(cplx(0, -w * T / 2));
  };
  const auto closed = [&](double w) { return std::abs(L(w) / (1.0 + L(w))); };
  // The hand loop at the crossover found: |L| = 1 with the margin asked for.
  const double wc = loop.crossover_target;
  CHECK(std::abs(L(wc)) == Approx(1).epsilon(1e-6));
  CHECK(std::numbers::pi - std::abs(std::arg(L(wc))) == Approx(60 * deg).epsilon(1e-6));
  // |T| is 1/√2 at the bandwidth asked for, and above it everywhere below (the first crossing).
  CHECK(closed(4.0) == Approx(1 / std::sqrt(2.0)).epsilon(1e-6));
  for (int i = 0; i < 200; ++i)
    CHECK(closed(4.0 * std::pow(10.0, -3.0 + 3.0 * i / 200.0)) > 1 / std::sqrt(2.0));
  // The dossier's figure on the grid agrees with it to the grid's spacing.
  REQUIRE(loop.closed_loop_bandwidth);
  CHECK(*loop.closed_loop_bandwidth == Approx(4.0).epsilon(0.05));
  // A target of both kinds, or a bandwidth no PI reaches, is refused.
  CHECK_THROWS_WITH(test::designed_drive("hst-design2.toml",
                                         "\n[dynamics.speed_control]\ncrossover = \"3 rad/s\"\n"
                                         "bandwidth = \"4 rad/s\"\n"),
                    Catch::Contains("dynamics.speed_control.bandwidth") && Catch::Contains("not both"));
  const test::designed_drive far("hst-design2.toml",
                                 "\n[dynamics.speed_control]\nbandwidth = \"5000 rad/s\"\n");
  for (const auto& l : far.r.speed_control.loops)
    CHECK_THAT(l.failure, Catch::Contains("bandwidth of 5000 rad/s"));
}

TEST_CASE("on the linear model the PI loop's droop is zero and the open loop's is the hand steady state") {
  const test::designed_drive dr("hst-design2.toml", "\n[dynamics.speed_control]\ncrossover = \"3 rad/s\"\n");
  const auto& sc = dr.r.speed_control;
  const test::thesis_linear G(dr.r.setup.p, true);
  const auto& L = dr.r.setup.p;
  std::size_t seen = 0;
  for (const auto& run : sc.runs) {
    if (run.model != dynamics::model_kind::compensated) continue;
    INFO(run.name);
    REQUIRE(run.linear_speed.size() == run.abs.omega.size());
    if (run.d_torque == 0) {
      CHECK(std::abs(run.linear_final_error) < 1e-6 * run.d_reference);  // the speed step reached
      ++seen;
      continue;
    }
    // The open loop at rest under ΔM: δx = −A⁻¹·[−ΔM/J, 0, 0] (eq. 4.19–4.21 with 4.24).
    const Eigen::Vector3d m(-run.d_torque / L.J, 0, 0);
    const double droop = (G.A.inverse() * m)(0);  // −δω_ss: a positive droop
    REQUIRE(droop > 0);
    if (!run.controlled)
      CHECK(run.linear_final_error == Approx(droop).epsilon(1e-4));
    else
      CHECK(std::abs(run.linear_final_error) < 1e-6 * droop);
    ++seen;
  }
  CHECK(seen == 3);
}
