// Step metrics (dynamics/metrics.hpp) on signals whose answers are known in closed form: a
// first-order lag, a second-order system of known ζ and ω_n, a ramp that never settles, a signal
// that returns to zero, round-off, and runs in which the relief valve opened. The expected values
// come from the formulas and from bisection on the analytic signals, never from `measure`.
#include "dynamics/metrics.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

using namespace hstcad;
using dynamics::measure;
using dynamics::reference_kind;

namespace {

std::vector<double> sample(const std::function<double(double)>& y, double T, double duration) {
  std::vector<double> v;
  const auto n = static_cast<std::size_t>(std::llround(duration / T));
  for (std::size_t k = 0; k <= n; ++k) v.push_back(y(static_cast<double>(k) * T));
  return v;
}

/// The root of f in [a, b] (f(a), f(b) of opposite signs) by bisection.
double bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b), fm = f(m);
    if ((fm > 0) == (fa > 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

/// Unit step response of ω_n²/(s² + 2ζω_n s + ω_n²), 0 < ζ < 1.
struct second_order {
  double zeta, wn;
  double wd() const { return wn * std::sqrt(1 - zeta * zeta); }
  double operator()(double t) const {
    const double s = zeta * wn;
    return 1 -
           std::exp(-s * t) * (std::cos(wd() * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd() * t));
  }
};

constexpr double pi = std::numbers::pi;

}  // namespace

TEST_CASE("a first-order lag rises in tau·ln 9, settles in tau·ln 50 and does not overshoot") {
  const double K = 2.0, tau = 0.5, T = 1e-4;
  const auto y = sample([&](double t) { return K * (1 - std::exp(-t / tau)); }, T, 10.0);
  const auto m = measure(y, T, K, false, 1e-12);
  REQUIRE(m.reference);
  CHECK(*m.reference == K);
  CHECK(m.reference_from == reference_kind::linear_steady_state);
  CHECK_FALSE(m.returns);
  REQUIRE(m.overshoot_pct);
  CHECK(*m.overshoot_pct == 0.0);
  REQUIRE(m.rise_time);
  CHECK(*m.rise_time == Approx(tau * std::log(9.0)).margin(2 * T));
  REQUIRE(m.settled);
  REQUIRE(m.settling_time);
  CHECK(*m.settling_time == Approx(tau * std::log(50.0)).margin(2 * T));
  CHECK(m.peak == Approx(K).epsilon(1e-6));
}

TEST_CASE("a falling first-order lag has the same rise and settling as a rising one") {
  const double tau = 0.2, T = 1e-4;
  const auto y = sample([&](double t) { return -3 * (1 - std::exp(-t / tau)); }, T, 5.0);
  const auto m = measure(y, T, -3, false, 1e-12);
  REQUIRE(m.overshoot_pct);
  CHECK(*m.overshoot_pct == 0.0);
  CHECK(*m.rise_time == Approx(tau * std::log(9.0)).margin(2 * T));
  CHECK(*m.settling_time == Approx(tau * std::log(50.0)).margin(2 * T));
  CHECK(m.peak < 0);
}

TEST_CASE(
    "a second-order system overshoots by exp(-pi·zeta/sqrt(1-zeta^2)) and settles where its error last "
    "leaves 2 %") {
  for (const double zeta : {0.1, 0.3, 0.6}) {
    INFO("zeta " << zeta);
    const second_order s{zeta, 10.0};
    const double T = 1e-4;
    const auto y = sample(s, T, 12.0);
    const auto m = measure(y, T, 1.0, false, 1e-12);
    REQUIRE(m.overshoot_pct);
    CHECK(*m.overshoot_pct == Approx(100 * std::exp(-pi * zeta / std::sqrt(1 - zeta * zeta))).margin(1e-3));
    CHECK(m.peak_time == Approx(pi / s.wd()).margin(T));
    // Rise: the 10 % and 90 % crossings, by bisection on the analytic response before the peak.
    const double tp = pi / s.wd();
    const double t10 = bisect([&](double t) { return s(t) - 0.1; }, 0, tp);
    const double t90 = bisect([&](double t) { return s(t) - 0.9; }, 0, tp);
    REQUIRE(m.rise_time);
    CHECK(*m.rise_time == Approx(t90 - t10).margin(2 * T));
    // Settling: the error's extremes are at t_n = nπ/ω_d with |y − 1| = e^{−ζω_n t_n}. The last
    // one above 2 % is n* = floor(ln 50·ω_d/(ζω_n·π)); the error then re-enters the band for good
    // between t_n* and t_n*+1.
    const double sigma = zeta * s.wn;
    const int n_star = static_cast<int>(std::floor(std::log(50.0) * s.wd() / (sigma * pi)));
    const double a = n_star * pi / s.wd(), b = (n_star + 1) * pi / s.wd();
    const double ts = bisect([&](double t) { return std::abs(s(t) - 1) - 0.02; }, a, b - 1e-9);
    REQUIRE(m.settled);
    CHECK(*m.settling_time == Approx(ts).margin(2 * T));
  }
}

TEST_CASE("a ramp that never reaches its reference has not settled") {
  const double T = 1e-3;
  const auto y = sample([](double t) { return 2 * t; }, T, 5.0);
  const auto m = measure(y, T, 100.0, false, 1e-12);
  CHECK_FALSE(m.settled);
  CHECK_FALSE(m.settling_time);
  // 10 % of 100 is reached at t = 5 s, the last sample; 90 % never.
  CHECK_FALSE(m.rise_time);
  CHECK_THAT(m.why, Catch::Contains("not settled"));
}

TEST_CASE("a signal that returns to zero has a peak and a settling time but no overshoot or rise") {
  const double T = 1e-4;
  const auto y = sample([](double t) { return t * std::exp(-t); }, T, 20.0);
  const auto m = measure(y, T, 0.0, false, 1e-12);
  CHECK(m.returns);
  CHECK(m.peak == Approx(std::exp(-1.0)).epsilon(1e-6));
  CHECK(m.peak_time == Approx(1.0).margin(T));
  CHECK_FALSE(m.overshoot_pct);
  CHECK_FALSE(m.rise_time);
  // Within 2 % of the largest excursion about zero after t e^{-t} = 0.02/e, t > 1.
  const double ts = bisect([](double t) { return t * std::exp(-t) - 0.02 * std::exp(-1.0); }, 1.0, 20.0);
  REQUIRE(m.settled);
  CHECK(*m.settling_time == Approx(ts).margin(2 * T));
}

TEST_CASE("a state that is zero but for round-off has no metrics and nothing to settle") {
  const double T = 1e-3;
  const auto y = sample([](double t) { return 1e-19 * std::sin(50 * t); }, T, 3.0);
  const auto m = measure(y, T, 0.0, false, 1e-12);
  CHECK(m.negligible);
  CHECK(m.settled);
  CHECK_FALSE(m.settling_time);
  CHECK_FALSE(m.overshoot_pct);
  CHECK_FALSE(m.rise_time);
  CHECK_FALSE(m.reference);
}

TEST_CASE("after the relief valve opened, a settled run is measured against its final value") {
  // The linear steady state (5) is not where the clipped run goes (2): the final value serves.
  const double tau = 0.3, T = 1e-4;
  const auto y = sample([&](double t) { return 2 * (1 - std::exp(-t / tau)); }, T, 6.0);
  const auto m = measure(y, T, 5.0, true, 1e-12);
  CHECK(m.reference_from == reference_kind::final_value);
  REQUIRE(m.reference);
  CHECK(*m.reference == Approx(2.0).epsilon(1e-6));
  CHECK(*m.overshoot_pct == 0.0);
  CHECK(*m.rise_time == Approx(tau * std::log(9.0)).margin(1e-3));
  CHECK(m.steady_state == 5.0);
}

TEST_CASE("after the relief valve opened, a run that has not settled has no reference, overshoot or rise") {
  const double T = 1e-3;
  const auto y = sample([](double t) { return 1 + 0.5 * std::sin(3 * t); }, T, 4.0);
  const auto m = measure(y, T, 1.0, true, 1e-12);
  CHECK(m.reference_from == reference_kind::none);
  CHECK_FALSE(m.reference);
  CHECK_FALSE(m.overshoot_pct);
  CHECK_FALSE(m.rise_time);
  CHECK_FALSE(m.settled);
  CHECK_THAT(m.why, Catch::Contains("relief valve opened"));
}

TEST_CASE("overshoot is measured in the direction of the reference, not by the largest magnitude") {
  // A negative step that first swings positive (a non-minimum-phase start) and then overshoots
  // its reference −1 by 20 %: overshoot 20 %, peak the largest |y| (−1.2).
  const double T = 1e-3;
  std::vector<double> y;
  for (int k = 0; k <= 4000; ++k) {
    const double t = k * T;
    y.push_back(t < 0.1 ? 5 * t : t < 1 ? 0.5 - 1.7 * (t - 0.1) / 0.9 : -1 - 0.2 * std::exp(-5 * (t - 1)));
  }
  const auto m = measure(y, T, -1.0, false, 1e-12);
  REQUIRE(m.overshoot_pct);
  CHECK(*m.overshoot_pct == Approx(20.0).margin(0.01));
  CHECK(m.peak == Approx(-1.2).margin(1e-3));
}
