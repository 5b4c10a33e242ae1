// The large-signal model of the closed PVMF circuit; see large_signal.hpp and docs/dynamics.md §9.
#include "dynamics/large_signal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <stdexcept>

namespace hstcad::dynamics::large_signal {

namespace {

namespace ublas = boost::numeric::ublas;
using state = ublas::vector<double>;
using matrix = ublas::matrix<double>;

/// A valve's opening beyond its cracking point x [Pa], smoothed over w [Pa]: 0 for x ≤ 0,
/// x²/(2w) up to w, x − w/2 beyond (continuous with its slope, exactly closed below cracking).
double opening(double x, double w) {
  if (x <= 0) return 0;
  if (x < w) return x * x / (2 * w);
  return x - w / 2;
}

/// Everything the right-hand side computes at one state: the derivatives and the flows and
/// powers the energy balance and the outputs need.
struct evaluation {
  double d_omega = 0, d_gA = 0, d_gB = 0, d_phis = 0;  // [rad/s2], [Pa/s], [Pa/s], [rad/s]
  double phi = 0, q_p = 0, q_relief = 0, q_makeup = 0;
  double q_anticavitation = 0;  ///< the part of q_makeup fed into the high-pressure line [m3/s]
  bool at_swivel_limit = false;
  // Powers [W].
  double P_pump = 0, P_charge = 0, P_relief = 0, P_leak = 0, P_motor_loss = 0, P_viscous = 0, P_load = 0,
         P_friction = 0;
};

/// φ_max/g(φ_max): the swivel angle per unit of the thesis's tan φ (or sin φ) [rad].
double angle_per_secant(const parameters& p) {
  const double g = p.bent_axis ? std::sin(p.phi_max) : std::tan(p.phi_max);
  return p.phi_max / g;
}

/// The absolute pressure of gauge g, kept above a thousandth of p_atm so that the air term of
/// eq. 4.9 stays finite in a line drawn towards vacuum [Pa].
double absolute(const parameters& p, double g) {
  return std::max(g + p.p_atm, 1e-3 * p.p_atm);
}

/// 1/β at gauge pressure g: eq. 4.8 with the air term of eq. 4.9 at the absolute pressure.
double inverse_bulk(const parameters& p, double g) {
  return 1 / p.beta_o + 1 / p.beta_p + p.air_fraction / (p.kappa * absolute(p, g));
}

/// ∫₀^g g'/β(g') dg' [J/m3]: the energy stored per volume of oil compressed to gauge g.
double stored_energy_density(const parameters& p, const effects& e, double g) {
  if (!e.both_lines) return g * g / (2 * p.lin.beta_e);
  return (1 / p.beta_o + 1 / p.beta_p) * g * g / 2 +
         p.air_fraction / p.kappa * (g - p.p_atm * std::log(absolute(p, g) / p.p_atm));
}

evaluation evaluate(const parameters& p, const effects& e, bool compensated, const operating_state& op,
                    double omega, double gA, double gB, double phi_s, double u, double M_a) {
  const auto& L = p.lin;
  evaluation v;
  const double dp = gA - gB;
  // Pump and control (effect 1): eq. 4.17 and 4.24. The thesis's K_s and K_p act on g(φ) = tan φ
  // or sin φ (eq. B.5/B.7: K_s = g(φ_max)/U_max, the secant over the range); on the swivel angle
  // itself they become K_s·a and K_p·a with a = φ_max/g(φ_max), so that u = U_max gives φ_max.
  const double u_c = e.pump_limits ? std::clamp(u, 0.0, p.U_max) : u;
  double phi = 0;
  if (e.pump_limits) {
    const double a = angle_per_secant(p);
    v.d_phis = (L.K_s * a * u_c - phi_s) / L.tau_p;
    const double raw = phi_s - (compensated ? L.K_p * a * dp : 0.0);
    v.at_swivel_limit = raw < 0 || raw > p.phi_max || u != u_c;
    phi = std::clamp(raw, 0.0, p.phi_max);
    v.q_p = L.K_q * (p.bent_axis ? std::sin(phi) : std::tan(phi));  // eq. 4.16 with B.2 / B.6
  } else {
    v.d_phis = (L.K_s * u_c - phi_s) / L.tau_p;
    phi = phi_s - (compensated ? L.K_p * dp : 0.0);
    v.q_p = L.K_q * phi;  // the thesis's model: q_p = K_q·φ (eq. 4.18)
  }
  v.phi = phi;

  // Motor flow and leakage (effect 5): laminar K_l·Δp, or the thesis's D_m·ω/η_v (eq. 4.11).
  const double q_motor = L.D_m * omega;
  const double q_leak = e.laminar_leakage ? op.K_l * dp : q_motor * (1 / L.eta_v - 1);

  // Cross-port relief valves (effect 3): 0 below P_set, the rated flow at P_set + override.
  double q_rAB = 0, q_rBA = 0;
  if (e.relief_flow) {
    const double k = p.relief_flow / p.relief_override, w = 0.05 * p.relief_override;
    q_rAB = k * opening(dp - p.P_set, w);
    q_rBA = k * opening(-dp - p.P_set, w);
  }
  // The charge circuit (effect 4): it holds the low-pressure line at p_c, feeding through its
  // check valve and bleeding through the flushing and charge relief valves (one conductance K_c),
  // and feeds the high-pressure line through the other check valve if that falls below
  // p_c − p_crack (anti-cavitation).
  double q_cA = 0, q_cB = 0;
  if (e.charge_circuit) {
    const double floor = p.p_charge - p.check_cracking, w = 0.05 * std::max(p.check_cracking, 1e4);
    const bool A_low = gA < gB;
    const double hold = p.check_conductance * (p.p_charge - (A_low ? gA : gB));
    const double makeup = p.check_conductance * opening(floor - (A_low ? gB : gA), w);
    q_cA = A_low ? hold : makeup;
    q_cB = A_low ? makeup : hold;
    v.q_anticavitation = makeup;
  }
  double net_A = v.q_p - q_motor - q_leak - q_rAB + q_rBA + q_cA;
  double net_B = q_motor + q_leak - v.q_p + q_rAB - q_rBA + q_cB;
  double q_clip = 0;
  if (!e.relief_flow && dp >= p.P_set && net_A > 0) {
    // The thesis's relief valve: an ideal clip that passes whatever would raise the pressure.
    q_clip = net_A;
    net_A = 0;
    net_B += q_clip;
  }
  // Compressibility (effect 2): each line with its own volume and β at its own pressure.
  if (e.both_lines) {
    v.d_gA = net_A / (p.lin.V * inverse_bulk(p, gA));
    v.d_gB = net_B / (p.V_B * inverse_bulk(p, gB));
  } else {
    v.d_gA = L.beta_e / L.V * net_A;  // eq. 4.20
    v.d_gB = 0;                       // line B held: what reaches it returns to the charge circuit
  }

  // Motor and load: eq. 4.19, the Coulomb part opposing motion (effect 6).
  const double friction = e.coulomb_friction ? p.M_c * std::tanh(omega / p.omega_smooth) : 0.0;
  const double torque = L.D_m * L.eta_m * dp;
  v.d_omega = (torque - L.B * omega - M_a - friction) / L.J;

  v.q_relief = q_rAB - q_rBA + q_clip;
  v.q_makeup = q_cA + q_cB;
  v.P_pump = dp * v.q_p;
  v.P_charge = gA * q_cA + gB * q_cB - (e.both_lines ? 0.0 : gB * net_B);
  v.P_relief = dp * v.q_relief;
  v.P_leak = dp * q_leak;
  v.P_motor_loss = (1 - L.eta_m) * dp * q_motor;
  v.P_viscous = L.B * omega * omega;
  v.P_load = M_a * omega;
  v.P_friction = friction * omega;
  return v;
}

/// The sample times t_k = k·T as an iterator (odeint steps back once from the end), so that a run of 10⁶
/// samples does not first allocate its 8 MB of times.
struct grid_iterator {
  using iterator_category = std::bidirectional_iterator_tag;
  using value_type = double;
  using difference_type = std::ptrdiff_t;
  using pointer = const double*;
  using reference = double;
  double T = 0;
  std::size_t k = 0;
  double operator*() const { return T * static_cast<double>(k); }
  grid_iterator& operator++() {
    ++k;
    return *this;
  }
  grid_iterator operator++(int) {
    grid_iterator old = *this;
    ++k;
    return old;
  }
  grid_iterator& operator--() {
    --k;
    return *this;
  }
  bool operator==(const grid_iterator& o) const { return k == o.k; }
  bool operator!=(const grid_iterator& o) const { return k != o.k; }
};

// The integrated state, scaled so that every component is of order one: [ω, g_A, g_B, φ_s] and
// the energies [pump, charge, relief, leak, motor loss, viscous, load, friction].
constexpr std::size_t n_core = 4, n_energy = 8, n_state = n_core + n_energy;

struct scales {
  double omega, pressure, angle, energy;
};

struct system {
  const parameters& p;
  const effects& e;
  bool compensated;
  const operating_state& op;
  scales s;
  double u, M_a;

  evaluation at(const state& y) const {
    return evaluate(p, e, compensated, op, y[0] * s.omega, y[1] * s.pressure, y[2] * s.pressure,
                    y[3] * s.angle, u, M_a);
  }
  void operator()(const state& y, state& dy, double /*t*/) const {
    const evaluation v = at(y);
    dy[0] = v.d_omega / s.omega;
    dy[1] = v.d_gA / s.pressure;
    dy[2] = v.d_gB / s.pressure;
    dy[3] = v.d_phis / s.angle;
    const double P[n_energy] = {v.P_pump,       v.P_charge,  v.P_relief, v.P_leak,
                                v.P_motor_loss, v.P_viscous, v.P_load,   v.P_friction};
    for (std::size_t k = 0; k < n_energy; ++k) dy[n_core + k] = P[k] / s.energy;
  }
};

/// The Jacobian by forward differences in the core states (the energies enter no derivative).
struct jacobian {
  const system& sys;
  void operator()(const state& y, matrix& J, double t, state& dfdt) const {
    state f0(n_state), f1(n_state), yh = y;
    sys(y, f0, t);
    J.clear();
    for (std::size_t c = 0; c < n_core; ++c) {
      const double h = 1e-7 * std::max(std::abs(y[c]), 1.0);
      yh[c] = y[c] + h;
      sys(yh, f1, t);
      yh[c] = y[c];
      for (std::size_t r = 0; r < n_state; ++r) J(r, c) = (f1[r] - f0[r]) / h;
    }
    for (std::size_t r = 0; r < n_state; ++r) dfdt[r] = 0;  // autonomous
  }
};

}  // namespace

double bulk_modulus(const parameters& p, double g) {
  return 1 / inverse_bulk(p, g);
}

operating_state operating(const parameters& p, const effects& e, bool compensated) {
  const auto& L = p.lin;
  operating_state op;
  op.omega = p.Omega_0;
  op.M_a = e.coulomb_friction ? L.M - p.M_c : L.M;
  const double friction = e.coulomb_friction ? p.M_c * std::tanh(p.Omega_0 / p.omega_smooth) : 0.0;
  const double dp = (op.M_a + friction + L.B * p.Omega_0) / (L.D_m * L.eta_m);  // eq. 4.19 at rest
  op.g_B = e.charge_circuit ? p.p_charge : 0.0;
  op.g_A = op.g_B + dp;
  if (e.laminar_leakage) {
    if (!(dp > 0))
      throw std::invalid_argument(
          "the laminar leakage is sized at the operating pressure, which must be above zero (a load torque "
          "is needed)");
    op.K_l = L.D_m * p.Omega_0 * (1 / L.eta_v - 1) / dp;
  }
  const double q = L.D_m * p.Omega_0 / L.eta_v;  // eq. 4.20 at rest; the same with K_l by its sizing
  const double g = q / L.K_q;
  if (e.pump_limits) {
    if (p.bent_axis && g > 1)
      throw std::invalid_argument("the operating flow is beyond the pump's full swivel");
    op.phi = p.bent_axis ? std::asin(g) : std::atan(g);
    if (op.phi > p.phi_max)
      throw std::invalid_argument(
          fmt::format("the operating flow needs a swivel angle of {:.4g} rad, beyond φ_max = {:.4g} rad",
                      op.phi, p.phi_max));
  } else {
    op.phi = g;
  }
  // eq. 4.24 at rest, on the angle (effect 1) or on the thesis's g(φ).
  const double a = e.pump_limits ? angle_per_secant(p) : 1.0;
  op.phi_s = op.phi + (compensated ? L.K_p * a * dp : 0.0);
  op.u = op.phi_s / (L.K_s * a);
  if (e.pump_limits && op.u > p.U_max)
    throw std::invalid_argument(
        fmt::format("the operating point needs a control current of {:.4g} A above I_0, beyond "
                    "the pump's range of {:.4g} A",
                    op.u, p.U_max));
  return op;
}

std::vector<double> derivative(const parameters& p, const effects& e, bool compensated,
                               const operating_state& op, const std::vector<double>& x, double u,
                               double M_a) {
  const evaluation v = evaluate(p, e, compensated, op, x.at(0), x.at(1), x.at(2), x.at(3), u, M_a);
  return {v.d_omega, v.d_gA, v.d_gB, v.d_phis};
}

run simulate(const parameters& p, const effects& e, bool compensated, double du, double dM, double T,
             std::size_t steps, const solver_options& o) {
  namespace odeint = boost::numeric::odeint;
  const operating_state op = operating(p, e, compensated);
  const double q_ref = std::max({p.relief_flow, p.lin.D_m * std::abs(p.Omega_0) / p.lin.eta_v, 1e-9});
  const double P_ref = std::max({p.P_set, op.g_A, p.p_atm});  // at least the ambient pressure
  const double duration = T * static_cast<double>(steps);
  const scales s{std::max(std::abs(p.Omega_0), 1.0), P_ref, std::max(p.phi_max, 0.1),
                 P_ref * q_ref * std::max(duration, 1e-3)};
  const system sys{p, e, compensated, op, s, op.u + du, op.M_a + dM};
  const jacobian jac{sys};

  state y(n_state, 0.0);
  y[0] = op.omega / s.omega;
  y[1] = op.g_A / s.pressure;
  y[2] = op.g_B / s.pressure;
  y[3] = op.phi_s / s.angle;

  run r;
  r.T = T;
  for (auto* v : {&r.omega, &r.g_A, &r.g_B, &r.phi, &r.q_p, &r.q_relief, &r.q_makeup}) v->reserve(steps + 1);
  const double tiny_flow = 1e-9 * q_ref;
  state last = y;
  const auto observe = [&](const state& x, double t) {
    const evaluation v = sys.at(x);
    r.omega.push_back(x[0] * s.omega);
    r.g_A.push_back(x[1] * s.pressure);
    r.g_B.push_back(x[2] * s.pressure);
    r.phi.push_back(v.phi);
    r.q_p.push_back(v.q_p);
    r.q_relief.push_back(v.q_relief);
    r.q_makeup.push_back(v.q_makeup);
    const auto first = [t](double& at, bool now) {
      if (now && at < 0) at = t;
    };
    first(r.first_swivel_limit, v.at_swivel_limit);
    first(r.first_relief, std::abs(v.q_relief) > tiny_flow);
    first(r.first_makeup, v.q_anticavitation > tiny_flow);
    first(r.first_line_swap, (x[1] - x[2]) * (op.g_A - op.g_B) < 0);
    first(r.first_stuck, e.coulomb_friction && p.M_c > 0 && std::abs(x[0] * s.omega) < p.omega_smooth);
    last = x;
  };
  auto stepper = odeint::make_dense_output(o.abs_tol, o.rel_tol, odeint::rosenbrock4<double>());
  odeint::integrate_times(stepper, std::make_pair(sys, jac), y, grid_iterator{T, 0},
                          grid_iterator{T, steps + 1}, std::min(T, 1e-4), observe);

  // The energy balance: what the pump and the charge circuit put in, against what the valves,
  // leakage, motor, friction and load take out and what is stored as kinetic and oil energy.
  double E[n_energy];
  for (std::size_t k = 0; k < n_energy; ++k) E[k] = last[n_core + k] * s.energy;
  r.E_pump = E[0], r.E_charge = E[1], r.E_relief = E[2], r.E_leak = E[3], r.E_motor_loss = E[4],
  r.E_viscous = E[5], r.E_load = E[6], r.E_friction = E[7];
  const double w1 = r.omega.back(), gA1 = r.g_A.back(), gB1 = r.g_B.back();
  r.dE_kinetic = p.lin.J * (w1 * w1 - op.omega * op.omega) / 2;
  r.dE_oil = p.lin.V * (stored_energy_density(p, e, gA1) - stored_energy_density(p, e, op.g_A));
  if (e.both_lines)
    r.dE_oil += p.V_B * (stored_energy_density(p, e, gB1) - stored_energy_density(p, e, op.g_B));
  const double in = r.E_pump + r.E_charge;
  const double out = r.E_relief + r.E_leak + r.E_motor_loss + r.E_viscous + r.E_load + r.E_friction;
  double scale = 0;
  for (const double v : {r.E_pump, r.E_charge, r.E_relief, r.E_leak, r.E_motor_loss, r.E_viscous, r.E_load,
                         r.E_friction, r.dE_kinetic, r.dE_oil})
    scale = std::max(scale, std::abs(v));
  r.energy_residual = scale > 0 ? (in - out - r.dE_kinetic - r.dE_oil) / scale : 0.0;
  return r;
}

}  // namespace hstcad::dynamics::large_signal
