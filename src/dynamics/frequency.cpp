#include "dynamics/frequency.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "core/error.hpp"
#include "dynamics/simulate.hpp"

namespace hstcad::dynamics {

namespace {

using cmat3 = Eigen::Matrix3cd;
using cvec3 = Eigen::Vector3cd;

/// eᵀ·(z·I − M)⁻¹·b in the scaled states (M = S·M₀·S⁻¹, b = S·b₀, e = e_k·S⁻¹), where the HST's
/// matrices are well conditioned.
cplx resolvent(const mat3& M0, const vec3& b0, int k, cplx z) {
  const vec3 s = default_scaling();
  const mat3 M = s.asDiagonal() * M0 * s.cwiseInverse().asDiagonal();
  const cmat3 R = z * cmat3::Identity() - M.cast<cplx>();
  const cvec3 x = R.partialPivLu().solve((s.asDiagonal() * b0).cast<cplx>());
  return x(k) / s(k);
}

/// −eᵀ·A⁻¹·b, solved in the scaled states.
double dc_gain(const linear_model& lm, int k, const vec3& b) {
  const vec3 s = default_scaling();
  const mat3 As = s.asDiagonal() * lm.A * s.cwiseInverse().asDiagonal();
  const vec3 x = -As.partialPivLu().solve(s.asDiagonal() * b);
  return x(k) / s(k);
}

/// The root of f in [a, b] by bisection on a log scale (f(a) and f(b) of opposite signs).
template <class F>
double bisect_log(F f, double a, double b) {
  const bool fa = f(a) > 0;
  for (int i = 0; i < 80; ++i) {
    const double m = std::sqrt(a * b);
    if ((f(m) > 0) == fa)
      a = m;
    else
      b = m;
  }
  return std::sqrt(a * b);
}

double phase_deg(cplx z) {
  return std::arg(z) * 180 / std::numbers::pi;
}

}  // namespace

transfer_function analyse_transfer(std::string name, std::string unit, const linear_model& lm,
                                   const discrete_model& dm, int k, bool torque,
                                   const std::vector<double>& omega, double nyquist) {
  transfer_function tf;
  tf.name = std::move(name);
  tf.unit = std::move(unit);
  const vec3& b = torque ? lm.C : lm.B;
  const vec3& h = torque ? dm.Q : dm.H;
  const auto G = [&](double w) { return frequency_response(lm, k, b, w); };
  tf.dc_gain = dc_gain(lm, k, b);
  tf.G.reserve(omega.size());
  for (const double w : omega) {
    tf.G.push_back(G(w));
    if (w <= nyquist * (1 + 1e-12)) tf.G_discrete.push_back(discrete_response(dm, k, h, w));
  }
  double gmax = 0;
  std::size_t imax = 0;
  for (std::size_t i = 0; i < tf.G.size(); ++i)
    if (std::abs(tf.G[i]) > gmax) gmax = std::abs(tf.G[i]), imax = i;
  // Refine the largest |G| between its grid neighbours (golden section on log ω).
  double w_peak = omega.empty() ? 0 : omega[imax];
  if (imax > 0 && imax + 1 < omega.size()) {
    double a = std::log(omega[imax - 1]), c = std::log(omega[imax + 1]);
    const double r = (std::sqrt(5.0) - 1) / 2;
    for (int i = 0; i < 60; ++i) {
      const double x1 = c - r * (c - a), x2 = a + r * (c - a);
      if (std::abs(G(std::exp(x1))) > std::abs(G(std::exp(x2))))
        c = x2;
      else
        a = x1;
    }
    w_peak = std::exp(0.5 * (a + c));
    gmax = std::max(gmax, std::abs(G(w_peak)));
  }
  const double g0 = std::abs(tf.dc_gain);
  if (!(g0 > 1e-12 * gmax)) {
    // G(0) = 0: no resonance relative to it; the frequency of the largest response.
    tf.resonant_frequency = w_peak;
    return tf;
  }
  if (imax > 0 && gmax > g0 * (1 + 1e-9)) {
    tf.resonant_peak_db = 20 * std::log10(gmax / g0);
    tf.resonant_frequency = w_peak;
  }
  // Bandwidth: the first grid interval where |G| falls below |G(0)|/√2, refined. Its phase is
  // continued along the grid from ∠G(0) (0° or 180°), as the Bode plot shows it.
  const double edge = g0 / std::sqrt(2.0);
  double unwrapped = tf.G.empty() ? 0 : phase_deg(tf.G[0]);
  for (std::size_t i = 1; i < omega.size(); ++i) {
    const auto continue_to = [&](double ph) {
      while (ph - unwrapped > 180) ph -= 360;
      while (ph - unwrapped < -180) ph += 360;
      return ph;
    };
    if (std::abs(tf.G[i]) < edge && std::abs(tf.G[i - 1]) >= edge) {
      const double wb = bisect_log([&](double w) { return std::abs(G(w)) - edge; }, omega[i - 1], omega[i]);
      tf.bandwidth = wb;
      tf.phase_at_bandwidth_deg = continue_to(phase_deg(G(wb)));
      break;
    }
    unwrapped = continue_to(phase_deg(tf.G[i]));
  }
  return tf;
}

namespace {

/// L(jω) = K_p·K_q·P(jω) of the header, from the uncompensated model's (ω_m, p_i) block.
cplx loop_gain(const hst_parameters& p, const linear_model& unc, double w) {
  const cplx s(0, w);
  const double a11 = unc.A(0, 0), a12 = unc.A(0, 1), a21 = unc.A(1, 0), a22 = unc.A(1, 1), a23 = unc.A(1, 2);
  const cplx P = a23 * (s - a11) / ((s - a11) * (s - a22) - a12 * a21);
  return p.K_p * p.K_q * P;
}

/// The return ratio of the compensation loop from the two models at the same operating point,
/// for a model whose feedback is not written out (the charged layout's Jacobian): the feedback
/// changes A by a matrix of rank one, b·cᵀ, so det(sI − A_c) = det(sI − A_u)·(1 + L(s)) whatever
/// the coordinates, and L(s) = det(sI − A_c)/det(sI − A_u) − 1 (for eq. 4.22/4.27 it is the
/// K_p·K_q·P(s) of loop_gain, the τ_p pole cancelling).
cplx loop_gain_of(const linear_model& unc, const linear_model& comp, double w) {
  const cplx s(0, w);
  const Eigen::Matrix3cd I = Eigen::Matrix3cd::Identity();
  const Eigen::Matrix3cd Au = unc.A.cast<cplx>(), Ac = comp.A.cast<cplx>();
  return (s * I - Ac).determinant() / (s * I - Au).determinant() - 1.0;
}

loop_margins analyse_loop(double K_p, const std::function<cplx(double)>& loop,
                          const std::vector<double>& omega) {
  loop_margins m;
  for (const double w : omega) m.L.push_back(loop(w));
  if (K_p == 0) return m;
  const auto mag = [&](double w) { return std::abs(loop(w)) - 1; };
  // The phase unwrapped along the grid, so that a crossing of −180° is seen as one.
  std::vector<double> ph(m.L.size());
  for (std::size_t i = 0; i < m.L.size(); ++i) {
    ph[i] = phase_deg(m.L[i]);
    if (i > 0)
      while (ph[i] - ph[i - 1] > 180) ph[i] -= 360;
    if (i > 0)
      while (ph[i] - ph[i - 1] < -180) ph[i] += 360;
  }
  for (std::size_t i = 1; i < omega.size(); ++i) {
    if (!m.gain_crossover && (std::abs(m.L[i - 1]) - 1) * (std::abs(m.L[i]) - 1) <= 0 &&
        std::abs(m.L[i - 1]) != 1) {
      const double wc = bisect_log(mag, omega[i - 1], omega[i]);
      m.gain_crossover = wc;
      // The angular distance of L(jω_c) from −180°, with ∠L wrapped into (−180°, 180°]: a loop
      // whose zero leads the phase (∠L > 0) is as far from −180° as 180° − ∠L.
      m.phase_margin_deg = 180 - std::abs(phase_deg(loop(wc)));
    }
    for (double target = -180; target >= -900; target -= 360)
      if (!m.phase_crossover && (ph[i - 1] - target) * (ph[i] - target) < 0) {
        const double f = (target - ph[i - 1]) / (ph[i] - ph[i - 1]);
        const double wp =
            std::exp(std::log(omega[i - 1]) + f * (std::log(omega[i]) - std::log(omega[i - 1])));
        m.phase_crossover = wp;
        m.gain_margin_db = -20 * std::log10(std::abs(loop(wp)));
      }
  }
  return m;
}

kp_point kp_at(const linear_family& fam, double K_p, double T, double U_m) {
  const linear_model lm = fam.at(K_p);
  kp_point k;
  k.K_p = K_p;
  k.poles = sorted_eigenvalues(lm.A);
  k.zeta = pair_damping(k.poles);
  k.droop = dc_gain(lm, 0, lm.C);
  // The peak of the +10 % U_m step, linear (no relief valve), over six slowest time constants.
  double sigma = std::numeric_limits<double>::infinity();
  for (const auto& e : k.poles) sigma = std::min(sigma, -e.real());
  const double duration = sigma > 0 && std::isfinite(sigma) ? std::min(6 / sigma, 1e5 * T) : 3.0;
  const auto tr = simulate(discretize(lm, T), 0.1 * U_m, 0,
                           static_cast<std::size_t>(std::max(10.0, duration / T)), std::nullopt);
  for (const double x : tr.p) k.peak_pressure = std::max(k.peak_pressure, std::abs(x));
  return k;
}

}  // namespace

double kp_droop(const linear_family& fam, double K_p) {
  const linear_model lm = fam.at(K_p);
  return dc_gain(lm, 0, lm.C);
}

std::array<cplx, 3> sorted_eigenvalues(const mat3& A) {
  const vec3 s = default_scaling();
  const mat3 As = s.asDiagonal() * A * s.cwiseInverse().asDiagonal();
  Eigen::EigenSolver<mat3> es(As, false);
  std::array<cplx, 3> e{es.eigenvalues()[0], es.eigenvalues()[1], es.eigenvalues()[2]};
  std::sort(e.begin(), e.end(),
            [](cplx a, cplx b) { return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag(); });
  return e;
}

cplx frequency_response(const linear_model& lm, int k, const vec3& b, double omega) {
  return resolvent(lm.A, b, k, cplx(0, omega));
}

cplx discrete_response(const discrete_model& dm, int k, const vec3& h, double omega) {
  return resolvent(dm.G, h, k, std::exp(cplx(0, omega * dm.T)));
}

double pair_damping(const std::array<cplx, 3>& poles) {
  for (const auto& e : poles)
    if (e.imag() > 1e-9 * std::abs(e)) return -e.real() / std::abs(e);
  return 1.0;
}

kp_tune_result tune_K_p_on(const linear_family& fam, double zeta, double K_hi) {
  const auto zeta_at = [&](double K) -> std::optional<double> {
    try {
      return pair_damping(sorted_eigenvalues(fam.at(K).A));
    } catch (const std::invalid_argument&) {
      return std::nullopt;
    }
  };
  kp_tune_result best;
  best.zeta = -1;
  const int n = K_hi > 0 ? 120 : 0;
  std::optional<double> prev_K;
  for (int i = 0; i <= n; ++i) {
    const double K = n > 0 ? K_hi * i / n : 0.0;
    const auto z = zeta_at(K);
    if (!z) continue;
    if (*z >= zeta) {
      if (!prev_K) return {K, *z, true};
      double a = *prev_K, b = K;
      while (b - a > 1e-9 * K_hi) {
        const double m = 0.5 * (a + b);
        const auto zm = zeta_at(m);
        (zm && *zm >= zeta ? b : a) = m;
      }
      return {b, zeta_at(b).value_or(*z), true};
    }
    if (*z > best.zeta) best = {K, *z, false};
    prev_K = K;
  }
  if (best.zeta < 0) best.zeta = 0;
  return best;
}

std::vector<double> frequency_grid(const std::vector<const linear_model*>& models, double T) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const auto* m : models)
    for (const auto& e : sorted_eigenvalues(m->A)) {
      const double a = std::abs(e);
      if (a > 0) lo = std::min(lo, a), hi = std::max(hi, a);
    }
  if (!std::isfinite(lo) || !(hi > 0)) lo = 0.1, hi = 10;
  const double w0 = lo / 10, w1 = std::min(hi * 10, std::numbers::pi / T);
  const int n = 400;
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) w[i] = w0 * std::pow(w1 / w0, static_cast<double>(i) / (n - 1));
  return w;
}

loop_margins margins_of(const std::function<cplx(double)>& loop, const std::vector<double>& omega) {
  return analyse_loop(1.0, loop, omega);
}

frequency_result analyse_frequency(const hst_parameters& p, const linear_family& fam, double T, double U_m,
                                   std::optional<double> target_zeta) {
  HSTCAD_CHECK(T > 0 && std::isfinite(T), "analyse_frequency needs a positive step size");
  frequency_result r;
  const linear_model unc = fam.thesis ? uncompensated(p) : fam.at(0.0);
  const linear_model comp = fam.thesis ? compensated(p) : fam.at(p.K_p);
  r.omega = frequency_grid({&unc, &comp}, T);
  r.nyquist = std::numbers::pi / T;
  for (auto [lm, out, model] : {std::tuple{&unc, &r.uncompensated, model_kind::uncompensated},
                                std::tuple{&comp, &r.compensated, model_kind::compensated}}) {
    out->model = model;
    const discrete_model dm = discretize(*lm, T);
    out->tfs.push_back(
        analyse_transfer("speed_per_current", "rad/(s*A)", *lm, dm, 0, false, r.omega, r.nyquist));
    out->tfs.push_back(
        analyse_transfer("pressure_per_current", "Pa/A", *lm, dm, 1, false, r.omega, r.nyquist));
    out->tfs.push_back(
        analyse_transfer("speed_per_torque", "rad/(s*N*m)", *lm, dm, 0, true, r.omega, r.nyquist));
  }
  if (fam.thesis)
    r.loop = analyse_loop(
        p.K_p, [&](double w) { return loop_gain(p, unc, w); }, r.omega);
  else
    r.loop = analyse_loop(
        p.K_p, [&](double w) { return loop_gain_of(unc, comp, w); }, r.omega);

  // The K_p chart: 0 to three times the larger of the chosen K_p and the one tuned for the target.
  auto& ch = r.chart;
  ch.chosen = p.K_p;
  ch.target_given = target_zeta.has_value();
  ch.target_damping = target_zeta.value_or(0.7);
  const double tuned = tune_K_p(p, ch.target_damping);
  double ref = std::max(p.K_p, tuned);
  if (!(ref > 0)) ref = tune_K_p(p, 1.0);
  if (ref > 0) {
    const double top = 3 * ref;
    std::vector<double> ks;
    for (int i = 0; i <= 60; ++i) ks.push_back(top * i / 60);
    ks.push_back(p.K_p);
    if (tuned > 0) ks.push_back(tuned);
    std::sort(ks.begin(), ks.end());
    ks.erase(std::unique(ks.begin(), ks.end()), ks.end());
    for (const double K : ks) ch.points.push_back(kp_at(fam, K, T, U_m));
    // The band of ζ ≥ target, its edges refined by bisection on ζ(K_p).
    const auto zeta_minus = [&](double K) {
      return pair_damping(sorted_eigenvalues(fam.at(K).A)) - ch.target_damping;
    };
    for (std::size_t i = 0; i < ch.points.size(); ++i) {
      const bool in = ch.points[i].zeta >= ch.target_damping;
      const bool prev_in = i > 0 && ch.points[i - 1].zeta >= ch.target_damping;
      if (in && !ch.band_from) {
        if (i == 0) {
          ch.band_from = 0.0;
        } else {
          double a = ch.points[i - 1].K_p, b = ch.points[i].K_p;
          for (int it = 0; it < 60; ++it) ((zeta_minus(0.5 * (a + b)) < 0) ? a : b) = 0.5 * (a + b);
          ch.band_from = 0.5 * (a + b);
        }
      }
      if (!in && prev_in && ch.band_from && !ch.band_to) {
        double a = ch.points[i - 1].K_p, b = ch.points[i].K_p;
        for (int it = 0; it < 60; ++it) ((zeta_minus(0.5 * (a + b)) >= 0) ? a : b) = 0.5 * (a + b);
        ch.band_to = 0.5 * (a + b);
      }
    }
  } else {
    ch.points.push_back(kp_at(fam, p.K_p, T, U_m));
  }
  return r;
}

}  // namespace hstcad::dynamics
