// The step response by eq. 4.36 with the relief valve of §4.3.4.
//
// The loop is the hot path of a K_p or step-size sweep (thousands of runs of thousands of
// steps), so G, H·u + Q·m and the relief limit are hoisted into plain doubles, the outputs are
// written through raw pointers into vectors sized once, and the clip is a branchless min (the
// valve opens and closes unpredictably near the setting). Each state update sums its products
// pairwise so the loop-carried dependency is one multiply and two adds deep. The overload
// taking `out` reuses its storage: a 1e6-step run fills 25 MB, and first touching that much
// fresh memory costs more than the recurrence itself.
#include "dynamics/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace hstcad::dynamics {

void simulate(const discrete_model& dm, double u, double m, std::size_t steps,
              const std::optional<relief_valve>& rv, trajectory& tr) {
  HSTCAD_CHECK(std::isfinite(dm.T) && dm.T > 0, "simulate needs a discrete model with T > 0");
  HSTCAD_CHECK(dm.G.allFinite() && dm.H.allFinite() && dm.Q.allFinite(),
               "simulate needs a finite discrete model");
  HSTCAD_CHECK(std::isfinite(u) && std::isfinite(m), "simulate needs finite u and m");
  if (rv) {
    HSTCAD_CHECK(std::isfinite(rv->P_set) && std::isfinite(rv->P_0) && std::isfinite(rv->D_m_over_eta_v),
                 "simulate needs a finite relief valve");
    // x_0 = 0 is the operating point; a valve already open there has no steady state to
    // start from.
    HSTCAD_CHECK(rv->P_0 <= rv->P_set, "simulate needs P_0 <= P_set");
  }
  HSTCAD_CHECK(steps < std::numeric_limits<std::size_t>::max(), "simulate: too many steps");

  tr.T = dm.T;
  tr.relief_energy = 0;
  tr.relief_open_time = 0;
  const std::size_t n = steps + 1;
  tr.w.resize(n);
  tr.p.resize(n);
  tr.q.resize(n);
  tr.open.resize(n);
  double* const w_out = tr.w.data();
  double* const p_out = tr.p.data();
  double* const q_out = tr.q.data();
  unsigned char* const open_out = tr.open.data();

  const double g00 = dm.G(0, 0), g01 = dm.G(0, 1), g02 = dm.G(0, 2);
  const double g10 = dm.G(1, 0), g11 = dm.G(1, 1), g12 = dm.G(1, 2);
  const double g20 = dm.G(2, 0), g21 = dm.G(2, 1), g22 = dm.G(2, 2);
  // u and m are constant over the run: H·u + Q·m once (eq. 4.36).
  const double f0 = dm.H(0) * u + dm.Q(0) * m;
  const double f1 = dm.H(1) * u + dm.Q(1) * m;
  const double f2 = dm.H(2) * u + dm.Q(2) * m;

  double w = 0, p = 0, q = 0;  // x_0 = 0: the deviations start at the operating point
  w_out[0] = p_out[0] = q_out[0] = 0;
  open_out[0] = 0;

  if (!rv) {
    for (std::size_t k = 1; k < n; ++k) {
      const double w1 = (g00 * w + g01 * p) + (g02 * q + f0);  // eq. 4.36
      const double p1 = (g10 * w + g11 * p) + (g12 * q + f1);
      const double q1 = (g20 * w + g21 * p) + (g22 * q + f2);
      w = w1;
      p = p1;
      q = q1;
      w_out[k] = w;
      p_out[k] = p;
      q_out[k] = q;
      open_out[k] = 0;
    }
    return;
  }

  // §4.3.4: the deviation may not take the absolute pressure above the setting [Pa].
  const double p_max = rv->P_set - rv->P_0;
  const double P_set = rv->P_set;
  const double k_useful = rv->D_m_over_eta_v;
  // Σ ė_k over all samples (ė_0 = 0 since x_0 = 0 and sample 0 is never open) and the count.
  double e_dot_sum = 0, e_dot_last = 0;
  std::size_t n_open = 0;
  for (std::size_t k = 1; k < n; ++k) {
    const double w1 = (g00 * w + g01 * p) + (g02 * q + f0);  // eq. 4.36
    const double p1 = (g10 * w + g11 * p) + (g12 * q + f1);
    const double q1 = (g20 * w + g21 * p) + (g22 * q + f2);
    const bool is_open = p1 > p_max;
    w = w1;
    p = std::min(p1, p_max);
    q = q1;
    w_out[k] = w;
    p_out[k] = p;
    q_out[k] = q;
    open_out[k] = static_cast<unsigned char>(is_open);
    n_open += is_open;
    // eq. 4.39–4.40: the relief flow is the pump flow the motor does not take [W].
    e_dot_last = is_open ? P_set * (q - k_useful * w) : 0.0;
    e_dot_sum += e_dot_last;
  }
  // Trapezoid over consecutive samples: T·Σ_{k=0}^{N-1} (ė_k + ė_{k+1})/2 = T·(Σ ė − ė_0/2 − ė_N/2).
  tr.relief_energy = dm.T * (e_dot_sum - 0.5 * e_dot_last);  // eq. 4.40 [J]
  tr.relief_open_time = static_cast<double>(n_open) * dm.T;
}

std::string to_string(clip_method c) {
  return c == clip_method::exact ? "exact" : "per_step";
}

namespace {

/// The first τ in (0, L] at which g(τ) > 0, where g is continuous on [0, L] and g(0) <= 0; nullopt
/// if none is found. `end_positive`: g(L) > 0 is known. g is sampled at 16 points; an interior
/// maximum between samples is found by golden section about the largest sample; the crossing is
/// then bisected to 1e-13 of L (round-off of the event time, not of the states).
template <class F>
std::optional<double> first_positive(const F& g, double L, bool end_positive) {
  constexpr int samples = 16;
  double lo = 0, hi = 0;
  bool found = false;
  double best = -std::numeric_limits<double>::infinity();
  int best_j = 0;
  for (int j = 1; j <= samples; ++j) {
    const double tau = L * j / samples;
    const double v = (j == samples && end_positive) ? 1.0 : g(tau);
    if (v > 0) {
      lo = L * (j - 1) / samples;
      hi = tau;
      found = true;
      break;
    }
    if (v > best) {
      best = v;
      best_j = j;
    }
  }
  if (!found) {
    // Golden section for the maximum on the samples about the largest one.
    double a = L * (best_j - 1) / samples, b = std::min(L, L * (best_j + 1) / samples);
    const double r = (std::sqrt(5.0) - 1) / 2;
    double c = b - r * (b - a), d = a + r * (b - a);
    double gc = g(c), gd = g(d);
    for (int i = 0; i < 60 && b - a > 1e-13 * L; ++i) {
      if (gc > 0 || gd > 0) break;
      if (gc > gd) {
        b = d;
        d = c;
        gd = gc;
        c = b - r * (b - a);
        gc = g(c);
      } else {
        a = c;
        c = d;
        gc = gd;
        d = a + r * (b - a);
        gd = g(d);
      }
    }
    if (!(gc > 0 || gd > 0)) return std::nullopt;
    // The crossing lies before the first point found above zero.
    hi = gc > 0 ? c : d;
    lo = std::max(0.0, L * (best_j - 1) / samples);
    // lo must be at or below zero: the last sample before the maximum's bracket was.
  }
  for (int i = 0; i < 200 && hi - lo > 1e-13 * L; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

void simulate_exact_clip(const linear_model& lm, const discrete_model& dm, double u, double m,
                         std::size_t steps, const relief_valve& rv, trajectory& tr) {
  HSTCAD_CHECK(std::isfinite(dm.T) && dm.T > 0, "simulate needs a discrete model with T > 0");
  HSTCAD_CHECK(lm.A.allFinite() && lm.B.allFinite() && lm.C.allFinite(), "simulate needs a finite model");
  HSTCAD_CHECK(std::isfinite(u) && std::isfinite(m), "simulate needs finite u and m");
  HSTCAD_CHECK(std::isfinite(rv.P_set) && std::isfinite(rv.P_0) && rv.P_0 <= rv.P_set,
               "simulate needs a finite relief valve with P_0 <= P_set");
  HSTCAD_CHECK(steps < std::numeric_limits<std::size_t>::max(), "simulate: too many steps");
  const mat3& A = lm.A;
  const double a_pq = A(1, 2);  // β_e/V: the pressure's gain from the pump flow [Pa/m3]
  HSTCAD_CHECK(std::isfinite(a_pq) && a_pq > 0, "the exact clip needs a pressure raised by the pump flow");

  const double T = dm.T;
  const vec3 b = lm.B * u + lm.C * m;      // constant over the run [state/s]
  const double p_max = rv.P_set - rv.P_0;  // §4.3.4 [Pa]
  // The open valve holds p = p_max: z = [ω_m, q_p, E] with the relief energy as a third state,
  // ż = A_o·z + c_o, and the relief flow q_r = ṗ/a_pq (the unclipped rate at p_max) [m3/s].
  linear_model lo;
  lo.A << A(0, 0), A(0, 2), 0, A(2, 0), A(2, 2), 0, rv.P_set * A(1, 0) / a_pq, rv.P_set, 0;
  lo.B << A(0, 1) * p_max + b(0), A(2, 1) * p_max + b(2), rv.P_set * (A(1, 1) * p_max + b(1)) / a_pq;
  lo.C.setZero();
  // Scaled as the closed model (rad/s, L/s) and E in units of P_set·(1 L/s)·(1 s).
  const vec3 zs(1.0, 1e3, 1e3 / std::max(rv.P_set, 1.0));
  const discrete_model dmo = discretize(lo, T, zs);
  const auto relief_flow = [&](double w, double q) {  // q_r [m3/s]
    return (A(1, 0) * w + A(1, 1) * p_max + A(1, 2) * q + b(1)) / a_pq;
  };
  // Dead bands against round-off at the switching instants: 1e-12 of the setting [Pa] and
  // 1e-12 m3/s of relief flow.
  const double eps_p = 1e-12 * std::max(std::abs(p_max), 1e5), eps_q = 1e-12;

  const auto closed_at = [&](double tau, const vec3& x) -> vec3 {
    const discrete_model d = discretize(lm, tau);
    return d.G * x + d.H * u + d.Q * m;  // eq. 4.36 over τ
  };
  const auto open_at = [&](double tau, const vec3& z) -> vec3 {
    const discrete_model d = discretize(lo, tau, zs);
    return d.G * z + d.H;
  };

  tr.T = T;
  const std::size_t n = steps + 1;
  tr.w.assign(n, 0.0);
  tr.p.assign(n, 0.0);
  tr.q.assign(n, 0.0);
  tr.open.assign(n, 0);
  double energy = 0, open_time = 0;
  vec3 x = vec3::Zero();  // [ω_m, p_i, q_p]; p_i = p_max while open
  bool open = false;
  for (std::size_t k = 1; k < n; ++k) {
    double left = T;
    bool whole = true;  // `left` is the whole step: the precomputed maps serve
    for (int events = 0;; ++events) {
      // More than a few switchings in one step is chattering at the setting: the rest of the
      // step is finished in the current state (measure zero of the run).
      const bool locate = events < 8;
      if (!open) {
        const vec3 x1 = whole ? vec3(dm.G * x + dm.H * u + dm.Q * m) : closed_at(left, x);
        std::optional<double> tau;
        if (locate) {
          const auto g = [&](double s) { return closed_at(s, x)(1) - p_max - eps_p; };
          if (x1(1) - p_max - eps_p > 0) {
            tau = first_positive(g, left, true);
          } else {
            // An interior maximum above the setting between two samples below it.
            const double r0 = A.row(1).dot(x) + b(1), r1 = A.row(1).dot(x1) + b(1);
            if (r0 > 0 && r1 < 0 && std::max(x(1), x1(1)) + 0.5 * left * std::max(r0, -r1) > p_max + eps_p)
              tau = first_positive(g, left, false);
          }
        }
        if (!tau) {
          x = x1;
          break;
        }
        x = closed_at(*tau, x);
        x(1) = p_max;
        open = true;
        left -= *tau;
      } else {
        const vec3 z0(x(0), x(2), energy);
        const vec3 z1 = whole ? vec3(dmo.G * z0 + dmo.H) : open_at(left, z0);
        std::optional<double> tau;
        if (locate) {
          const auto g = [&](double s) {
            const vec3 z = open_at(s, z0);
            return -relief_flow(z(0), z(1)) - eps_q;
          };
          if (-relief_flow(z1(0), z1(1)) - eps_q > 0) {
            tau = first_positive(g, left, true);
          } else {
            // An interior minimum of the relief flow below zero: its rate at both ends.
            const auto rate = [&](const vec3& z) {
              const double wd = lo.A.row(0).dot(z) + lo.B(0), qd = lo.A.row(1).dot(z) + lo.B(1);
              return (A(1, 0) * wd + A(1, 2) * qd) / a_pq;
            };
            const double r0 = rate(z0), r1 = rate(z1);
            const double q0 = relief_flow(z0(0), z0(1)), q1 = relief_flow(z1(0), z1(1));
            if (r0 < 0 && r1 > 0 && std::min(q0, q1) - 0.5 * left * std::max(-r0, r1) < -eps_q)
              tau = first_positive(g, left, false);
          }
        }
        if (!tau) {
          x = vec3(z1(0), p_max, z1(1));
          energy = z1(2);
          open_time += left;
          break;
        }
        const vec3 z = open_at(*tau, z0);
        x = vec3(z(0), p_max, z(1));
        energy = z(2);
        open_time += *tau;
        open = false;
        left -= *tau;
      }
      whole = false;
      if (!(left > 1e-13 * T)) break;
    }
    tr.w[k] = x(0);
    tr.p[k] = x(1);
    tr.q[k] = x(2);
    tr.open[k] = static_cast<unsigned char>(open);
  }
  tr.relief_energy = energy;  // eq. 4.40, exactly over the open intervals [J]
  tr.relief_open_time = open_time;
}

trajectory simulate(const discrete_model& dm, double u, double m, std::size_t steps,
                    const std::optional<relief_valve>& rv) {
  trajectory tr;
  simulate(dm, u, m, steps, rv, tr);
  return tr;
}

}  // namespace hstcad::dynamics
