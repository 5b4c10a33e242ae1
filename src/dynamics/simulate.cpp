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

trajectory simulate(const discrete_model& dm, double u, double m, std::size_t steps,
                    const std::optional<relief_valve>& rv) {
  trajectory tr;
  simulate(dm, u, m, steps, rv, tr);
  return tr;
}

}  // namespace hstcad::dynamics
