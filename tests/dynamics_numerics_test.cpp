// The dynamics stage's numerics: the model elements (eq. 4.19–4.27), the ZOH discretisation
// (eq. 4.33–4.36) against closed forms and an independent long-double reference, and the
// step-response recurrence with the relief valve (§4.3.4) against hand calculations.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <cstddef>
#include <optional>
#include <vector>

#include "core/error.hpp"
#include "dynamics/discretize.hpp"
#include "dynamics/model.hpp"
#include "dynamics/simulate.hpp"

using namespace hstcad;
using namespace hstcad::dynamics;

namespace {

// Table 5.1 (starred rows, as corrected in docs/thesis-corrections.md), SI.
hst_parameters design_1() {
  hst_parameters p;
  p.J = 8.0;
  p.B = 20.0;
  p.M = 36.0;
  p.D_m = 4.743e-5;
  p.eta_m = 0.93;
  p.eta_v = 0.90;
  p.beta_e = 0.737e9;
  p.V = 1.209e-3;
  p.K_q = 4.695e-3;
  p.K_s = 0.67;
  p.tau_p = 0.3;
  p.K_p = 0.7e-8;
  return p;
}

hst_parameters design_2() {
  hst_parameters p;
  p.J = 0.3298;
  p.B = 0.5656;
  p.M = 6.5;
  p.D_m = 0.3613e-5;
  p.eta_m = 0.94;
  p.eta_v = 0.92;
  p.beta_e = 0.951e9;
  p.V = 0.566e-3;
  p.K_q = 1.526e-3;
  p.K_s = 1.056;
  p.tau_p = 0.1;
  p.K_p = 0.7e-8;
  return p;
}

constexpr double T_thesis = 1e-3;  // §5.2: "as small as 0.001 seconds in all executions" [s]

using mat5l = Eigen::Matrix<long double, 5, 5>;

// Reference e^M by a different algorithm than Eigen's Padé: halve until ‖M‖₁ ≤ 1/8, a 40-term
// Taylor series (truncation < (1/8)^41/41! ≪ 1e-19), square back, all in long double.
mat5l expm_taylor(const mat5l& M) {
  int squarings = 0;
  long double norm = M.cwiseAbs().colwise().sum().maxCoeff();
  while (norm > 0.125L) norm /= 2, ++squarings;
  const mat5l X = M / std::ldexp(1.0L, squarings);
  mat5l sum = mat5l::Identity(), term = mat5l::Identity();
  for (int k = 1; k <= 40; ++k) {
    term = term * X / static_cast<long double>(k);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

// G, H, Q in scaled coordinates (x_s = S·x) from the long-double reference.
discrete_model reference_scaled(const linear_model& m, double T, const vec3& s) {
  mat5l M = mat5l::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) M(i, j) = static_cast<long double>(s(i)) * m.A(i, j) / s(j) * T;
    M(i, 3) = static_cast<long double>(s(i)) * m.B(i) * T;
    M(i, 4) = static_cast<long double>(s(i)) * m.C(i) * T;
  }
  const mat5l E = expm_taylor(M);
  discrete_model d;
  d.T = T;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) d.G(i, j) = static_cast<double>(E(i, j));
    d.H(i) = static_cast<double>(E(i, 3));
    d.Q(i) = static_cast<double>(E(i, 4));
  }
  return d;
}

// x(T) of ẋ = A·x + b from x(0) = x0 by classical RK4 with n steps, in long double, SI: a
// reference that shares nothing with discretize (no augmented matrix, no scaling, no Padé).
Eigen::Matrix<long double, 3, 1> rk4(const linear_model& m, const Eigen::Matrix<long double, 3, 1>& x0,
                                     const Eigen::Matrix<long double, 3, 1>& b, double T, int n) {
  const Eigen::Matrix<long double, 3, 3> A = m.A.cast<long double>();
  const long double h = static_cast<long double>(T) / n;
  Eigen::Matrix<long double, 3, 1> x = x0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix<long double, 3, 1> k1 = A * x + b;
    const Eigen::Matrix<long double, 3, 1> k2 = A * (x + h / 2 * k1) + b;
    const Eigen::Matrix<long double, 3, 1> k3 = A * (x + h / 2 * k2) + b;
    const Eigen::Matrix<long double, 3, 1> k4 = A * (x + h * k3) + b;
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

// A discrete model brought into scaled coordinates: G_s = S·G·S⁻¹, H_s = S·H, Q_s = S·Q.
discrete_model to_scaled(const discrete_model& d, const vec3& s) {
  discrete_model r = d;
  r.G = s.asDiagonal() * d.G * s.cwiseInverse().asDiagonal();
  r.H = s.cwiseProduct(d.H);
  r.Q = s.cwiseProduct(d.Q);
  return r;
}

// Largest element-wise error |a − b| / (|b| + floor), floor = 1e-6·max|b|: relative for every
// element that is not (structurally) zero, absolute against the block's size for the rest.
template <class X>
double worst_relative(const X& a, const X& b) {
  const double floor = 1e-6 * b.cwiseAbs().maxCoeff();
  return ((a - b).cwiseAbs().array() / (b.cwiseAbs().array() + floor)).maxCoeff();
}

double worst_relative(const discrete_model& a, const discrete_model& b) {
  return std::max({worst_relative(a.G, b.G), worst_relative(a.H, b.H), worst_relative(a.Q, b.Q)});
}

double max_abs(const std::vector<double>& v) {
  double r = 0;
  for (double x : v) r = std::max(r, std::abs(x));
  return r;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double r = 0;
  for (std::size_t k = 0; k < a.size(); ++k) r = std::max(r, std::abs(a[k] - b[k]));
  return r;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The model (eq. 4.19–4.22, 4.25–4.27 with docs/thesis-corrections.md#eq-426427-the-compensated-model)

TEST_CASE("the uncompensated model of design 1 has the elements of eq. 4.22 by hand") {
  const auto m = uncompensated(design_1());
  // a11 = −B/J = −20/8 = −2.5 1/s
  // a12 = D_m·η_m/J = 4.743e-5·0.93/8 = 5.5137375e-6 rad/(s2·Pa)
  // a21 = −D_m·β_e/(V·η_v) = −4.743e-5·0.737e9/(1.209e-3·0.90) = −34955.91/1.0881e-3
  //     = −3.212564103e7 Pa/rad
  // a23 = β_e/V = 0.737e9/1.209e-3 = 6.095947064e11 Pa/m3
  // a33 = −1/τ_p = −1/0.3 = −3.333333333 1/s
  // b3 = K_s·K_q/τ_p = 0.67·4.695e-3/0.3 = 1.048550e-2 m3/(s2·A); c1 = −1/J = −0.125
  const mat3& A = m.A;
  CHECK(A(0, 0) == Approx(-2.5).epsilon(1e-15));
  CHECK(A(0, 1) == Approx(5.5137375e-6).epsilon(1e-14));
  CHECK(A(1, 0) == Approx(-3.212564103e7).epsilon(1e-9));
  CHECK(A(1, 2) == Approx(6.095947064e11).epsilon(1e-9));
  CHECK(A(2, 2) == Approx(-3.333333333).epsilon(1e-9));
  CHECK(m.B(2) == Approx(1.048550e-2).epsilon(1e-14));
  CHECK(m.C(0) == Approx(-0.125).epsilon(1e-15));
  // Every other element is a structural zero.
  CHECK(A(0, 2) == 0.0);
  CHECK(A(1, 1) == 0.0);
  CHECK(A(2, 0) == 0.0);
  CHECK(A(2, 1) == 0.0);
  CHECK(m.B(0) == 0.0);
  CHECK(m.B(1) == 0.0);
  CHECK(m.C(1) == 0.0);
  CHECK(m.C(2) == 0.0);
}

TEST_CASE("the compensated model of design 1 adds the corrected third row of eq. 4.26/4.27") {
  const auto u = uncompensated(design_1());
  const auto m = compensated(design_1());
  // K_p·K_q = 0.7e-8·4.695e-3 = 3.2865e-11
  // a31 = K_p·K_q·D_m·β_e/(V·η_v) = 3.2865e-11·3.212564103e7 = 1.055809192e-3
  // a32 = −K_p·K_q/τ_p = −3.2865e-11/0.3 = −1.0955e-10
  // a33 = −(1/τ_p + K_p·K_q·β_e/V) = −(3.333333333 + 3.2865e-11·6.095947064e11)
  //     = −(3.333333333 + 20.03433002) = −23.36766336
  CHECK(m.A(2, 0) == Approx(1.055809192e-3).epsilon(1e-9));
  CHECK(m.A(2, 1) == Approx(-1.0955e-10).epsilon(1e-12));
  CHECK(m.A(2, 2) == Approx(-23.36766336).epsilon(1e-9));
  // The first two rows, B and C are those of the uncompensated model.
  CHECK(m.A.topRows<2>() == u.A.topRows<2>());
  CHECK(m.B == u.B);
  CHECK(m.C == u.C);
}

TEST_CASE("the compensated model with K_p = 0 is the uncompensated model") {
  auto p = design_2();
  p.K_p = 0;
  const auto c = compensated(p);
  const auto u = uncompensated(p);
  CHECK(c.A == u.A);
  CHECK(c.B == u.B);
  CHECK(c.C == u.C);
}

TEST_CASE("a model with a zero divisor is a programmer error") {
  auto p = design_1();
  p.J = 0;
  CHECK_THROWS_AS(uncompensated(p), internal_error);
  p = design_1();
  p.tau_p = 0;
  CHECK_THROWS_AS(compensated(p), internal_error);
}

// ---------------------------------------------------------------------------------------------
// The discretisation (eq. 4.33–4.35)

TEST_CASE("a diagonal A discretizes to e^{aT} and (e^{aT} - 1)/a times the input") {
  linear_model m;
  const double a[3] = {-2.0, -50.0, 0.7};
  m.A = vec3(a[0], a[1], a[2]).asDiagonal();
  m.B = vec3(1.0, -2.0, 3.0);
  m.C = vec3(0.5, 4.0, -1.5);
  const double T = 0.01;
  for (const vec3& s : {vec3(1, 1, 1), default_scaling()}) {
    const auto d = discretize(m, T, s);
    CHECK(d.T == T);
    for (int i = 0; i < 3; ++i) {
      const double e = std::exp(a[i] * T);
      const double integral = std::expm1(a[i] * T) / a[i];  // ∫₀ᵀ e^{aτ} dτ
      CHECK(d.G(i, i) == Approx(e).epsilon(1e-14));
      CHECK(d.H(i) == Approx(integral * m.B(i)).epsilon(1e-14));
      CHECK(d.Q(i) == Approx(integral * m.C(i)).epsilon(1e-14));
      for (int j = 0; j < 3; ++j)
        if (j != i) CHECK(std::abs(d.G(i, j)) <= 1e-16);
    }
  }
}

TEST_CASE("a zero eigenvalue integrates the input over the step") {
  linear_model m;
  m.A(0, 0) = -1.0;  // the others are 0: H = T·B there
  m.B = vec3(1.0, 2.0, 3.0);
  m.C = vec3(0.0, -1.0, 0.0);
  const double T = 0.25;
  // ‖M‖₁ = 1.5 here (the B column); the Padé approximant leaves ~1e-14 on elements that are
  // exactly 1 in theory.
  const auto d = discretize(m, T);
  CHECK(d.G(1, 1) == Approx(1.0).epsilon(1e-13));
  CHECK(d.G(2, 2) == Approx(1.0).epsilon(1e-13));
  CHECK(d.H(0) == Approx(-std::expm1(-T)).epsilon(1e-13));
  CHECK(d.H(1) == Approx(2.0 * T).epsilon(1e-13));
  CHECK(d.H(2) == Approx(3.0 * T).epsilon(1e-13));
  CHECK(d.Q(1) == Approx(-T).epsilon(1e-13));
}

TEST_CASE("a damped oscillator discretizes to e^{sigma T} times a rotation") {
  // A = [[σ, ω, 0], [−ω, σ, 0], [0, 0, a]] = σI + ωJ on the first two states, J = [[0, 1], [−1, 0]]:
  //   e^{AT} = e^{σT}(cos ωT·I + sin ωT·J),
  //   ∫₀ᵀ e^{Aτ} dτ = Re(w)·I + Im(w)·J with w = (e^{zT} − 1)/z, z = σ + iω.
  const double sigma = -3.0, omega = 40.0, a = -10.0, T = 0.02;
  linear_model m;
  m.A << sigma, omega, 0, -omega, sigma, 0, 0, 0, a;
  m.B = vec3(0.3, -1.2, 2.0);
  m.C = vec3(-0.125, 0.0, 0.0);
  const std::complex<long double> z(sigma, omega);
  const std::complex<long double> w = (std::exp(z * static_cast<long double>(T)) - 1.0L) / z;
  const double re = static_cast<double>(w.real()), im = static_cast<double>(w.imag());
  const double e = std::exp(sigma * T);
  const double c = std::cos(omega * T), s = std::sin(omega * T);

  // Unequal scales on the rotation block would inflate ‖M‖ (ω·s₀/s₁) and cost accuracy, so
  // the second scaling keeps s₀ = s₁.
  for (const vec3& scale : {vec3(1, 1, 1), vec3(0.5, 0.5, 2)}) {
    const auto d = discretize(m, T, scale);
    CHECK(d.G(0, 0) == Approx(e * c).epsilon(1e-13));
    CHECK(d.G(0, 1) == Approx(e * s).epsilon(1e-13));
    CHECK(d.G(1, 0) == Approx(-e * s).epsilon(1e-13));
    CHECK(d.G(1, 1) == Approx(e * c).epsilon(1e-13));
    CHECK(d.G(2, 2) == Approx(std::exp(a * T)).epsilon(1e-13));
    CHECK(d.H(0) == Approx(re * m.B(0) + im * m.B(1)).epsilon(1e-13));
    CHECK(d.H(1) == Approx(-im * m.B(0) + re * m.B(1)).epsilon(1e-13));
    CHECK(d.H(2) == Approx(std::expm1(a * T) / a * m.B(2)).epsilon(1e-13));
    CHECK(d.Q(0) == Approx(re * m.C(0)).epsilon(1e-13));
    CHECK(d.Q(1) == Approx(-im * m.C(0)).epsilon(1e-13));
    CHECK(std::abs(d.Q(2)) <= 1e-18);
  }
}

TEST_CASE("the HST matrices of designs 1 and 2 match a long-double Taylor reference to 1e-9") {
  const vec3 s = default_scaling();
  for (const auto& p : {design_1(), design_2()}) {
    for (const auto& m : {uncompensated(p), compensated(p)}) {
      for (double T : {1e-4, T_thesis, 1e-2, 0.1, 1.0}) {
        const auto got = to_scaled(discretize(m, T), s);
        const auto ref = reference_scaled(m, T, s);
        INFO("J = " << p.J << ", a33 = " << m.A(2, 2) << ", T = " << T);
        CHECK(worst_relative(got, ref) <= 1e-9);
      }
    }
  }
}

TEST_CASE("the HST matrices of designs 1 and 2 match RK4 integration at 1 us steps") {
  // G's column j is x(T) from x(0) = e_j with no input; H (Q) is x(T) from 0 with b = B (C).
  using vec3l = Eigen::Matrix<long double, 3, 1>;
  const vec3 s = default_scaling();
  for (const auto& p : {design_1(), design_2()}) {
    for (const auto& m : {uncompensated(p), compensated(p)}) {
      discrete_model ref;
      for (int j = 0; j < 3; ++j)
        ref.G.col(j) = rk4(m, vec3l::Unit(j), vec3l::Zero(), T_thesis, 1000).cast<double>();
      ref.H = rk4(m, vec3l::Zero(), m.B.cast<long double>(), T_thesis, 1000).cast<double>();
      ref.Q = rk4(m, vec3l::Zero(), m.C.cast<long double>(), T_thesis, 1000).cast<double>();
      INFO("J = " << p.J << ", a33 = " << m.A(2, 2));
      CHECK(worst_relative(to_scaled(discretize(m, T_thesis), s), to_scaled(ref, s)) <= 1e-9);
    }
  }
}

TEST_CASE("the discrete model does not depend on the state scaling where unscaled is accurate") {
  // Unscaled, ‖M‖₁ ≈ β_e/V·T ≈ 6e11·T dominates the exponential's choice of squarings: at
  // T = 10 µs the SI computation is still good to ~5e-10, at 1 ms only to ~6e-8 (while the
  // scaled one stays at ~1e-15). So unit and default scaling must agree at 10 µs, and two
  // sensible scalings at the thesis's 1 ms.
  const vec3 s = default_scaling();
  for (const auto& p : {design_1(), design_2()}) {
    for (const auto& m : {uncompensated(p), compensated(p)}) {
      const double T_small = 1e-5;
      const auto unit = discretize(m, T_small, vec3(1, 1, 1));
      CHECK(worst_relative(to_scaled(unit, s), to_scaled(discretize(m, T_small), s)) <= 1e-8);
      const auto other = discretize(m, T_thesis, vec3(10, 1e-3, 1e5));
      CHECK(worst_relative(to_scaled(other, s), to_scaled(discretize(m, T_thesis), s)) <= 1e-12);
    }
  }
}

TEST_CASE("two steps of T equal one step of 2T") {
  // e^{A·2T} = (e^{AT})² and ∫₀^{2T} = (G(T) + I)·∫₀ᵀ: the semigroup property.
  const vec3 s = default_scaling();
  for (const auto& p : {design_1(), design_2()}) {
    for (const auto& m : {uncompensated(p), compensated(p)}) {
      const auto one = discretize(m, T_thesis);
      const auto two = discretize(m, 2 * T_thesis);
      discrete_model composed;
      composed.G = one.G * one.G;
      composed.H = one.G * one.H + one.H;
      composed.Q = one.G * one.Q + one.Q;
      CHECK(worst_relative(to_scaled(composed, s), to_scaled(two, s)) <= 1e-12);
    }
  }
}

TEST_CASE("discretize rejects a non-positive or non-finite step and a non-finite model") {
  const auto m = uncompensated(design_1());
  CHECK_THROWS_AS(discretize(m, 0.0), internal_error);
  CHECK_THROWS_AS(discretize(m, -1e-3), internal_error);
  CHECK_THROWS_AS(discretize(m, std::nan("")), internal_error);
  CHECK_THROWS_AS(discretize(m, HUGE_VAL), internal_error);
  auto bad = m;
  bad.A(0, 0) = std::nan("");
  CHECK_THROWS_AS(discretize(bad, T_thesis), internal_error);
  CHECK_THROWS_AS(discretize(m, T_thesis, vec3(1, 0, 1)), internal_error);
}

// ---------------------------------------------------------------------------------------------
// The step response (eq. 4.36, §4.3.4)

TEST_CASE("the response starts at the operating point and has steps + 1 samples") {
  const auto d = discretize(uncompensated(design_1()), T_thesis);
  const auto tr = simulate(d, 0.1, 5.0, 3000, std::nullopt);
  CHECK(tr.T == T_thesis);
  CHECK(tr.w.size() == 3001);
  CHECK(tr.p.size() == 3001);
  CHECK(tr.q.size() == 3001);
  CHECK(tr.open.size() == 3001);
  CHECK(tr.w[0] == 0.0);
  CHECK(tr.p[0] == 0.0);
  CHECK(tr.q[0] == 0.0);
  // The first step is x_1 = H·u + Q·m.
  CHECK(tr.w[1] == Approx(d.H(0) * 0.1 + d.Q(0) * 5.0).epsilon(1e-15));
  CHECK(tr.p[1] == Approx(d.H(1) * 0.1 + d.Q(1) * 5.0).epsilon(1e-15));
  CHECK(tr.q[1] == Approx(d.H(2) * 0.1 + d.Q(2) * 5.0).epsilon(1e-15));
  CHECK(std::count(tr.open.begin(), tr.open.end(), 1) == 0);
  CHECK(tr.relief_energy == 0.0);
  CHECK(tr.relief_open_time == 0.0);

  const auto none = simulate(d, 0.1, 0.0, 0, std::nullopt);
  CHECK(none.w.size() == 1);
  CHECK(none.open.size() == 1);
}

TEST_CASE("a current step settles at the hand-derived steady state of the uncompensated HST") {
  // ẋ = 0 in eq. 4.19–4.21 with m = 0: q = K_s·K_q·u, ω = η_v·q/D_m, p = B·ω/(D_m·η_m).
  const auto p = design_1();
  const double u = 0.1;  // [A]
  const double q_ss = p.K_s * p.K_q * u;
  const double w_ss = p.eta_v * q_ss / p.D_m;
  const double p_ss = p.B * w_ss / (p.D_m * p.eta_m);
  const auto m = uncompensated(p);
  // Slowest mode: the oscillatory pair's −B/(2J) = −1.25 1/s; 40 s is 50 time constants.
  const auto tr = simulate(discretize(m, 0.01), u, 0.0, 4000, std::nullopt);
  CHECK(tr.w.back() == Approx(w_ss).epsilon(1e-10));
  CHECK(tr.p.back() == Approx(p_ss).epsilon(1e-10));
  CHECK(tr.q.back() == Approx(q_ss).epsilon(1e-10));
  // The same as −A⁻¹·B·u.
  const vec3 x_ss = -m.A.partialPivLu().solve(m.B * u);
  CHECK(x_ss(0) == Approx(w_ss).epsilon(1e-10));
  CHECK(x_ss(1) == Approx(p_ss).epsilon(1e-10));
  CHECK(x_ss(2) == Approx(q_ss).epsilon(1e-10));
}

TEST_CASE("a torque step leaves the uncompensated speed unchanged in steady state") {
  // With u = 0, q → 0, so ω = η_v·q/D_m → 0 and the pressure carries the torque:
  // p = m/(D_m·η_m).
  const auto p = design_1();
  const double torque = 50.0;  // [N*m]
  const auto tr = simulate(discretize(uncompensated(p), 0.01), 0.0, torque, 4000, std::nullopt);
  CHECK(std::abs(tr.w.back()) <= 1e-10 * max_abs(tr.w));
  CHECK(tr.p.back() == Approx(torque / (p.D_m * p.eta_m)).epsilon(1e-10));
  CHECK(std::abs(tr.q.back()) <= 1e-18);
  CHECK(max_abs(tr.w) > 0.01);  // the speed does dip on the way
}

TEST_CASE("a torque step lowers the compensated speed by the hand-derived amount") {
  // ẋ = 0 in eq. 4.19, 4.20, 4.25 with u = 0: ω = η_v·q/D_m, p = (B·ω + m)/(D_m·η_m),
  // q = −K_q·K_p·p, hence q·(1 + K_q·K_p·B·η_v/(D_m²·η_m)) = −K_q·K_p·m/(D_m·η_m).
  for (const auto& p : {design_1(), design_2()}) {
    const double torque = 10.0;  // [N*m]
    const double k = p.K_q * p.K_p;
    const double q_ss = -k * torque / (p.D_m * p.eta_m) / (1 + k * p.B * p.eta_v / (p.D_m * p.D_m * p.eta_m));
    const double w_ss = p.eta_v * q_ss / p.D_m;
    const double p_ss = (p.B * w_ss + torque) / (p.D_m * p.eta_m);
    const auto m = compensated(p);
    const auto tr = simulate(discretize(m, 0.01), 0.0, torque, 10000, std::nullopt);
    INFO("J = " << p.J);
    CHECK(w_ss < 0);
    CHECK(tr.w.back() == Approx(w_ss).epsilon(1e-9));
    CHECK(tr.p.back() == Approx(p_ss).epsilon(1e-9));
    CHECK(tr.q.back() == Approx(q_ss).epsilon(1e-9));
    const vec3 x_ss = -m.A.partialPivLu().solve(m.C * torque);
    CHECK(x_ss(0) == Approx(w_ss).epsilon(1e-10));
  }
}

TEST_CASE("the responses to a current and a torque step add up") {
  for (const auto& p : {design_1(), design_2()}) {
    for (const auto& m : {uncompensated(p), compensated(p)}) {
      const auto d = discretize(m, T_thesis);
      const auto both = simulate(d, 0.2, 30.0, 3000, std::nullopt);
      const auto cur = simulate(d, 0.2, 0.0, 3000, std::nullopt);
      const auto tor = simulate(d, 0.0, 30.0, 3000, std::nullopt);
      std::vector<double> w(cur.w.size()), pr(w.size()), q(w.size());
      for (std::size_t k = 0; k < w.size(); ++k) {
        w[k] = cur.w[k] + tor.w[k];
        pr[k] = cur.p[k] + tor.p[k];
        q[k] = cur.q[k] + tor.q[k];
      }
      CHECK(max_abs_diff(both.w, w) <= 1e-12 * max_abs(both.w));
      CHECK(max_abs_diff(both.p, pr) <= 1e-12 * max_abs(both.p));
      CHECK(max_abs_diff(both.q, q) <= 1e-12 * max_abs(both.q));
    }
  }
}

TEST_CASE("the relief valve clips a hand-made model step by step and integrates its energy") {
  // G = [[0.5, 0.0625, 0], [0, 1, 0], [0, 0, 0.5]], H = (1, 10, 2), Q = 0, u = 1, T = 0.125 s,
  // P_0 = 100, P_set = 125 (p_max = 25), D_m/η_v = 0.5. By hand (w, p, q):
  //   k = 0: (0, 0, 0)
  //   k = 1: (1, 10, 2)
  //   k = 2: (0.5 + 0.625 + 1 = 2.125, 20, 3)
  //   k = 3: (1.0625 + 1.25 + 1 = 3.3125, 30 → 25 open, 3.5)
  //   k = 4: (1.65625 + 1.5625 + 1 = 4.21875 (uses the clipped 25), 35 → 25 open, 3.75)
  // ė = P_set·(q − 0.5·w): ė_3 = 125·(3.5 − 1.65625) = 230.46875,
  //                        ė_4 = 125·(3.75 − 2.109375) = 205.078125
  // E = T/2·((ė_2 + ė_3) + (ė_3 + ė_4)) = 0.0625·(2·230.46875 + 205.078125) = 41.6259765625 J
  discrete_model d;
  d.G << 0.5, 0.0625, 0, 0, 1, 0, 0, 0, 0.5;
  d.H = vec3(1, 10, 2);
  d.Q = vec3::Zero();
  d.T = 0.125;
  const relief_valve rv{125.0, 100.0, 0.5};
  const auto tr = simulate(d, 1.0, 0.0, 4, rv);
  const std::vector<double> w{0, 1, 2.125, 3.3125, 4.21875};
  const std::vector<double> p{0, 10, 20, 25, 25};
  const std::vector<double> q{0, 2, 3, 3.5, 3.75};
  const std::vector<unsigned char> open{0, 0, 0, 1, 1};
  // Every number above is a short binary fraction: the recurrence reproduces them exactly.
  CHECK(tr.w == w);
  CHECK(tr.p == p);
  CHECK(tr.q == q);
  CHECK(tr.open == open);
  CHECK(tr.relief_open_time == 0.25);
  CHECK(tr.relief_energy == Approx(41.6259765625).epsilon(1e-15));
}

TEST_CASE("a valve that closes again counts only the open samples and their trapezoids") {
  // p alternates around the limit: G = [[0, 0, 0], [0, −1, 0], [0, 0, 0]], H = (0, 3, 4), u = 1,
  // p_max = 2: p_1 = 3 → 2 open, p_2 = −2 + 3 = 1, p_3 = −1 + 3 = 2 (not above: closed),
  // p_4 = −2 + 3 = 1. q_k = 4, w_k = 0 for k ≥ 1. Only sample 1 is open: ė_1 = P_set·4 = 48
  // (P_set = 12); E = T/2·(ė_0 + ė_1) + T/2·(ė_1 + ė_2) = T·48 = 24 J with T = 0.5 s.
  discrete_model d;
  d.G << 0, 0, 0, 0, -1, 0, 0, 0, 0;
  d.H = vec3(0, 3, 4);
  d.T = 0.5;
  const auto tr = simulate(d, 1.0, 0.0, 4, relief_valve{12.0, 10.0, 1.0});
  CHECK(tr.p == std::vector<double>{0, 2, 1, 2, 1});
  CHECK(tr.open == std::vector<unsigned char>{0, 1, 0, 0, 0});
  CHECK(tr.relief_open_time == 0.5);
  CHECK(tr.relief_energy == 24.0);
}

TEST_CASE("a large current step on design 1 is held at the relief setting") {
  // P_0 = 80.708 bar, P_set = 120 bar (Table 5.1): a step of U_m = 0.473 A without compensation
  // overshoots the 39.292 bar of headroom.
  const auto p = design_1();
  const relief_valve rv{120e5, 80.708e5, p.D_m / p.eta_v};
  const auto d = discretize(uncompensated(p), T_thesis);
  const auto free = simulate(d, 0.473, 0.0, 3000, std::nullopt);
  const auto tr = simulate(d, 0.473, 0.0, 3000, rv);
  const double p_max = rv.P_set - rv.P_0;
  REQUIRE(*std::max_element(free.p.begin(), free.p.end()) > p_max);
  CHECK(*std::max_element(tr.p.begin(), tr.p.end()) == p_max);
  const auto n_open = std::count(tr.open.begin(), tr.open.end(), 1);
  CHECK(n_open > 0);
  CHECK(tr.relief_open_time == Approx(static_cast<double>(n_open) * T_thesis).epsilon(1e-15));
  for (std::size_t k = 0; k < tr.p.size(); ++k)
    if (tr.open[k]) CHECK(tr.p[k] == p_max);
  // The energy by the trapezoid rule, recomputed from the samples.
  double E = 0;
  auto e_dot = [&](std::size_t k) {
    return tr.open[k] ? rv.P_set * (tr.q[k] - rv.D_m_over_eta_v * tr.w[k]) : 0.0;
  };
  for (std::size_t k = 0; k + 1 < tr.p.size(); ++k) E += 0.5 * T_thesis * (e_dot(k) + e_dot(k + 1));
  CHECK(E > 0);
  CHECK(tr.relief_energy == Approx(E).epsilon(1e-12));
  // Until the first clip, the clipped and free runs are the same.
  const auto first = static_cast<std::size_t>(std::find(tr.open.begin(), tr.open.end(), 1) - tr.open.begin());
  for (std::size_t k = 0; k < first; ++k) CHECK(tr.p[k] == free.p[k]);
}

TEST_CASE("a relief setting that is never reached changes nothing") {
  const auto p = design_2();
  const auto d = discretize(compensated(p), T_thesis);
  const auto free = simulate(d, 0.1, 2.0, 3000, std::nullopt);
  const auto tr = simulate(d, 0.1, 2.0, 3000, relief_valve{1e9, 181.795e5, p.D_m / p.eta_v});
  CHECK(tr.w == free.w);
  CHECK(tr.p == free.p);
  CHECK(tr.q == free.q);
  CHECK(std::count(tr.open.begin(), tr.open.end(), 1) == 0);
  CHECK(tr.relief_energy == 0.0);
  CHECK(tr.relief_open_time == 0.0);
}

TEST_CASE("simulating into a used trajectory gives the same result as a fresh one") {
  // The reusing overload must reset everything a previous, longer, clipped run left behind.
  const auto p = design_1();
  const auto d = discretize(uncompensated(p), T_thesis);
  const relief_valve rv{120e5, 80.708e5, p.D_m / p.eta_v};
  trajectory reused;
  simulate(d, 0.473, 0.0, 5000, rv, reused);
  REQUIRE(reused.relief_energy > 0);
  for (const auto& valve : {std::optional<relief_valve>(), std::optional<relief_valve>(rv)}) {
    simulate(d, 0.2, 10.0, 1000, valve, reused);
    const auto fresh = simulate(d, 0.2, 10.0, 1000, valve);
    CHECK(reused.w == fresh.w);
    CHECK(reused.p == fresh.p);
    CHECK(reused.q == fresh.q);
    CHECK(reused.open == fresh.open);
    CHECK(reused.relief_energy == fresh.relief_energy);
    CHECK(reused.relief_open_time == fresh.relief_open_time);
    CHECK(reused.T == fresh.T);
  }
}

TEST_CASE("simulate rejects a non-finite input and a valve already open at the operating point") {
  const auto d = discretize(uncompensated(design_1()), T_thesis);
  CHECK_THROWS_AS(simulate(d, std::nan(""), 0.0, 10, std::nullopt), internal_error);
  CHECK_THROWS_AS(simulate(d, 0.1, HUGE_VAL, 10, std::nullopt), internal_error);
  CHECK_THROWS_AS(simulate(d, 0.1, 0.0, 10, relief_valve{100e5, 120e5, 5e-5}), internal_error);
  CHECK_THROWS_AS(simulate(discrete_model{}, 0.1, 0.0, 10, std::nullopt), internal_error);  // T = 0
}

// The exact clip (issue 22, item 4): the valve's opening and closing located inside the step and
// the clipped system integrated exactly, so that a clipped run converges with the step size.
namespace {

trajectory exact_clip(const linear_model& lm, double T, double u, double m, double duration,
                      const relief_valve& rv) {
  trajectory tr;
  simulate_exact_clip(lm, discretize(lm, T), u, m, static_cast<std::size_t>(std::llround(duration / T)), rv,
                      tr);
  return tr;
}

}  // namespace

TEST_CASE("a torque step beyond the relief torque ends at the analytic clipped speed at any step size") {
  // Design 1 without compensation, P_0 = 80.708 bar, P_set = 120 bar: the motor holds at most
  // D_m·η_m·(P_set − P_0) = 173.3 N·m more, so a 300 N·m step opens the valve for good. With p held
  // at the setting, J·ω̇ = −B·ω + D_m·η_m·Δp_clip − m settles at ω = (D_m·η_m·Δp_clip − m)/B, and
  // the valve passes the pump flow the motor does not take, q_r = q_p − D_m/η_v·ω with q_p = 0.
  const auto p = design_1();
  const relief_valve rv{120e5, 80.708e5, p.D_m / p.eta_v};
  const double dp_clip = rv.P_set - rv.P_0, m = 300.0;
  const double w_ss = (p.D_m * p.eta_m * dp_clip - m) / p.B;  // −6.335 rad/s
  const double q_r = -p.D_m / p.eta_v * w_ss;                 // [m3/s]
  const auto lm = uncompensated(p);
  std::vector<trajectory> runs;
  for (const double T : {1e-3, 1e-4, 1e-5}) runs.push_back(exact_clip(lm, T, 0.0, m, 12.0, rv));
  for (const auto& tr : runs) {
    // 12 s is 30 time constants J/B of the held speed: the final value is the steady state.
    CHECK(tr.w.back() == Approx(w_ss).epsilon(1e-6));
    CHECK(tr.p.back() == dp_clip);
    CHECK(*std::max_element(tr.p.begin(), tr.p.end()) <= dp_clip);
    CHECK(tr.relief_energy == Approx(runs.front().relief_energy).epsilon(1e-6));
    CHECK(tr.relief_open_time == Approx(runs.front().relief_open_time).epsilon(1e-6));
    CHECK(tr.open.back() == 1);
  }
  // The energy's rate at the end is P_set·q_r: the last second against a 13 s run.
  const auto longer = exact_clip(lm, 1e-3, 0.0, m, 13.0, rv);
  CHECK(longer.relief_energy - runs.front().relief_energy == Approx(rv.P_set * q_r * 1.0).epsilon(1e-6));
  // The per-step clip at 1 ms misses the same steady state: the step size shows in its result.
  const auto per_step = simulate(discretize(lm, 1e-3), 0.0, m, 12000, rv);
  CHECK(std::abs(per_step.w.back() - w_ss) > 1e-3 * std::abs(w_ss));
}

TEST_CASE("the exact clip opens where the free response reaches the setting") {
  // A current step that holds the valve open: until it opens the clipped run is the free one, and
  // it opens at the instant the free response crosses the setting, found here from a 1 us run.
  const auto p = design_1();
  const relief_valve rv{120e5, 80.708e5, p.D_m / p.eta_v};
  const double dp_clip = rv.P_set - rv.P_0;
  const auto lm = uncompensated(p);
  const double T_fine = 1e-6;
  const auto fine = simulate(discretize(lm, T_fine), 0.473, 0.0, 500000, std::nullopt);
  std::size_t k = 0;
  while (fine.p[k + 1] <= dp_clip) ++k;
  // Linear interpolation inside the 1 us step: error O(T²·p̈), far below 1 us.
  const double t_open =
      (static_cast<double>(k) + (dp_clip - fine.p[k]) / (fine.p[k + 1] - fine.p[k])) * T_fine;
  for (const double T : {1e-3, 1e-4}) {
    const auto tr = exact_clip(lm, T, 0.473, 0.0, 3.0, rv);
    const auto first =
        static_cast<std::size_t>(std::find(tr.open.begin(), tr.open.end(), 1) - tr.open.begin());
    REQUIRE(first < tr.open.size());
    CHECK(static_cast<double>(first) * T >= t_open);
    CHECK(static_cast<double>(first - 1) * T < t_open);
    const auto step = static_cast<std::size_t>(std::llround(T / T_fine));
    for (std::size_t j = 0; j < first; ++j) CHECK(tr.p[j] == Approx(fine.p[j * step]).margin(1e-6 * dp_clip));
    // The valve stays open from there (the free steady state lies above the setting).
    CHECK(std::count(tr.open.begin() + static_cast<std::ptrdiff_t>(first), tr.open.end(), 1) ==
          static_cast<std::ptrdiff_t>(tr.open.size() - first));
    CHECK(tr.relief_open_time == Approx(3.0 - t_open).margin(1e-9));
  }
}

TEST_CASE("a valve that closes again hands the run back to the free model at any step size") {
  // A current step whose free steady pressure is 80 % of the headroom, with an overshoot above
  // it: the valve opens on the first peak, closes, and the run settles at the free steady state
  // p = B·ω/(D_m·η_m), ω = η_v·K_s·K_q·u/D_m (eq. 4.19–4.21 at rest).
  const auto p = design_1();
  const relief_valve rv{120e5, 80.708e5, p.D_m / p.eta_v};
  const double dp_clip = rv.P_set - rv.P_0;
  const double u = 0.8 * dp_clip * p.D_m * p.eta_m * p.D_m / (p.B * p.eta_v * p.K_s * p.K_q);
  const double w_ss = p.eta_v * p.K_s * p.K_q * u / p.D_m;
  const auto lm = uncompensated(p);
  const auto free = simulate(discretize(lm, 1e-4), u, 0.0, 100000, std::nullopt);
  REQUIRE(*std::max_element(free.p.begin(), free.p.end()) > dp_clip);
  std::vector<trajectory> runs;
  // 16 s: the slowest pole, −1.25 ± 13.25j, has decayed to e⁻²⁰ of its amplitude.
  for (const double T : {1e-3, 1e-4, 1e-5}) runs.push_back(exact_clip(lm, T, u, 0.0, 16.0, rv));
  for (const auto& tr : runs) {
    CHECK(tr.open.back() == 0);
    CHECK(tr.relief_open_time > 0);
    CHECK(tr.w.back() == Approx(w_ss).epsilon(1e-6));
    CHECK(tr.p.back() == Approx(0.8 * dp_clip).epsilon(1e-6));
    CHECK(tr.relief_energy > 0);
    CHECK(tr.relief_energy == Approx(runs.back().relief_energy).epsilon(1e-6));
    CHECK(tr.relief_open_time == Approx(runs.back().relief_open_time).epsilon(1e-6));
    // The speed at 2 s, mid-transient after the valve has closed, is the same at every step size.
    const auto at = static_cast<std::size_t>(std::llround(2.0 / tr.T));
    CHECK(tr.w[at] ==
          Approx(runs.back().w[static_cast<std::size_t>(std::llround(2.0 / 1e-5))]).epsilon(1e-6));
  }
}

TEST_CASE("the exact clip of the compensated model converges with the step size") {
  // Design 2, +50 % U_m with compensation: the clipped pump is de-stroked by the held pressure.
  const auto p = design_2();
  const relief_valve rv{270e5, 181.795e5, p.D_m / p.eta_v};
  const auto lm = compensated(p);
  std::vector<trajectory> runs;
  for (const double T : {1e-3, 1e-4, 1e-5}) runs.push_back(exact_clip(lm, T, 0.2335, 0.0, 3.0, rv));
  REQUIRE(runs.front().relief_open_time > 0);
  for (const auto& tr : runs) {
    CHECK(tr.w.back() == Approx(runs.back().w.back()).epsilon(1e-6));
    CHECK(tr.q.back() == Approx(runs.back().q.back()).epsilon(1e-6));
    CHECK(tr.relief_energy == Approx(runs.back().relief_energy).epsilon(1e-6));
  }
}
