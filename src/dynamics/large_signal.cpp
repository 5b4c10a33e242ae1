// The large-signal model of the closed PVMF circuit; see large_signal.hpp and docs/dynamics.md §9.
#include "dynamics/large_signal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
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

/// A smooth sign, tanh(x/w), w > 0: continuous through zero, and exactly ±1 in double
/// precision beyond about 19·w, so that a machine far from a quadrant's boundary sees the plain
/// sign (the motoring runs of the examples keep their results).
double smooth_sign(double x, double w) {
  return std::tanh(x / w);
}

/// Everything the right-hand side computes at one state: the derivatives and the flows and
/// powers the energy balance and the outputs need.
struct evaluation {
  double d_omega = 0, d_gA = 0, d_gB = 0, d_phis = 0;  // [rad/s2], [Pa/s], [Pa/s], [rad/s]
  double d_yAB = 0, d_yBA = 0;  ///< the relief valves' lagged flow capacities (relief_time_constant) [m3/s2]
  double phi = 0, q_p = 0, q_relief = 0, q_makeup = 0;
  double q_anticavitation = 0;  ///< the part of q_makeup fed into the high-pressure line [m3/s]
  double g_c = 0;               ///< gauge pressure of the charge gallery [Pa]
  bool at_swivel_limit = false, at_rate_limit = false, charge_short = false;
  // Powers [W].
  double P_pump = 0, P_charge = 0, P_relief = 0, P_leak = 0, P_motor_loss = 0, P_viscous = 0, P_load = 0,
         P_friction = 0, P_pump_leak = 0, P_pump_loss = 0, P_charge_relief = 0, P_check = 0,
         P_charge_pump = 0;
  // The prime mover (with one): ω̇_e [rad/s2], its torque T_e and the pumps' i·(T_p + T_cp) on its
  // shaft [N*m], the anti-stall factor a [-], and their powers [W].
  double d_omega_e = 0, T_e = 0, T_shaft = 0, anti_stall = 1, P_engine = 0, P_engine_load = 0;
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

/// x = p − p_v of effect 10, kept above a millionth of p_atm (the compliance is then so large
/// that no finite flow moves the pressure further) [Pa].
double above_vapour(const parameters& p, double g) {
  return std::max(g + p.p_atm - p.vapour_pressure, 1e-6 * p.p_atm);
}

/// The gas-release compliance of effect 10: c_v·(1/x − 1/x_gas) below p_gas (x = p − p_v,
/// x_gas = p_gas − p_v), zero above; continuous at p_gas and unbounded at the vapour pressure,
/// so that a line's pressure approaches p_v but never reaches it [1/Pa].
double gas_release(const parameters& p, double g) {
  const double x = above_vapour(p, g), x_gas = p.gas_release_pressure - p.vapour_pressure;
  return x < x_gas ? p.gas_release_compliance * (1 / x - 1 / x_gas) : 0.0;
}

/// 1/β at gauge pressure g: eq. 4.8 with the air term of eq. 4.9 at the absolute pressure, and
/// the gas released below p_gas (effect 10).
double inverse_bulk(const parameters& p, const effects& e, double g) {
  return 1 / p.beta_o + 1 / p.beta_p + p.air_fraction / (p.kappa * absolute(p, g)) +
         (e.cavitation ? gas_release(p, g) : 0.0);
}

/// ∫₀^g g'/β(g') dg' [J/m3]: the energy stored per volume of oil compressed to gauge g.
double stored_energy_density(const parameters& p, const effects& e, double g) {
  if (!e.both_lines) return g * g / (2 * p.lin.beta_e);
  double E = (1 / p.beta_o + 1 / p.beta_p) * g * g / 2 +
             p.air_fraction / p.kappa * (g - p.p_atm * std::log(absolute(p, g) / p.p_atm));
  const double x = above_vapour(p, g), x_gas = p.gas_release_pressure - p.vapour_pressure;
  if (e.cavitation && x < x_gas) {
    // ∫ g'·c_v·(1/x' − 1/x_gas) dg' from g_gas down to g, with g' = x' − k, k = p_atm − p_v:
    // F(x) = x − k·ln x − x²/(2·x_gas) + k·x/x_gas (zero above g_gas, which lies below 0 gauge).
    const double k = p.p_atm - p.vapour_pressure;
    const auto F = [&](double y) { return y - k * std::log(y) - y * y / (2 * x_gas) + k * y / x_gas; };
    E += p.gas_release_compliance * (F(x) - F(x_gas));
  }
  return E;
}

/// The charge circuit of effect 9, solved at each state: the gallery pressure g_c at which the
/// charge pump's flow Q_cp leaves through the charge relief (cracking p_c − Δ_cr, passing Q_cp at
/// p_c), the low line's path K_c·(g_c − g_low) and the anti-cavitation check valve into the high
/// line. f(g_c) = Q_r(g_c) + K_c·(g_c − g_low) + K_c·r(g_c − p_crack − g_high) − Q_cp is convex and
/// increasing (slope ≥ K_c), so Newton's method from a point where f ≥ 0 falls monotonically to
/// its root; the gallery has no volume of its own (it is quasi-static beside the lines).
struct charge_flows {
  double g_c = 0, q_relief = 0, q_hold = 0, q_makeup = 0;  // [Pa], [m3/s]
};

/// `Q_cp` is the charge pump's flow at its present speed [m3/s].
charge_flows solve_charge(const parameters& p, double g_low, double g_high, double Q_cp) {
  const double d = p.charge_relief_override, w_r = 0.05 * d, p_cc = p.p_charge - d;
  const double K_r = Q_cp / (d - w_r / 2), K_c = p.check_conductance;
  const double w = 0.05 * std::max(p.check_cracking, 1e4);
  const auto slope = [](double x, double band) { return x <= 0 ? 0.0 : (x < band ? x / band : 1.0); };
  double g = std::max(p.p_charge, g_low + Q_cp / K_c);
  for (int k = 0; k < 60; ++k) {
    const double f = K_r * opening(g - p_cc, w_r) + K_c * (g - g_low) +
                     K_c * opening(g - p.check_cracking - g_high, w) - Q_cp;
    const double df = K_r * slope(g - p_cc, w_r) + K_c + K_c * slope(g - p.check_cracking - g_high, w);
    const double step = f / df;
    g -= step;
    if (std::abs(step) <= 1e-13 * (std::abs(g) + p.p_atm)) break;
  }
  charge_flows c;
  c.g_c = g;
  c.q_relief = K_r * opening(g - p_cc, w_r);
  c.q_hold = K_c * (g - g_low);
  c.q_makeup = K_c * opening(g - p.check_cracking - g_high, w);
  return c;
}

/// The pumps' speed over the design's, ω_p/ω_p,0 = i·ω_e/ω_p,0: 1 at constant speed [-].
double speed_ratio(const parameters& p, double omega_e) {
  const auto& m = p.prime_mover;
  return m.active() ? m.ratio * omega_e / m.pump_speed : 1.0;
}

evaluation evaluate(const parameters& p, const effects& e, bool compensated, const operating_state& op,
                    double omega, double gA, double gB, double phi_s, double u, double M_a, double M_r,
                    double y_AB = 0, double y_BA = 0, double omega_e = 0) {
  const auto& L = p.lin;
  evaluation v;
  const auto& pm = p.prime_mover;
  const double r = speed_ratio(p, omega_e);  // the pumps' flows scale with their speed
  if (pm.active()) {
    v.anti_stall = anti_stall_factor(pm, omega_e);
    u *= v.anti_stall;  // the limiter de-strokes the pump's command
  }
  const double dp = gA - gB;
  const bool fq = e.four_quadrant;
  // The sign of the leakages (effect 7), computed once: both machines' leak from the higher line.
  const double s_p = fq && !e.laminar_leakage ? smooth_sign(dp, p.pressure_smoothing) : 1.0;
  // The pressure compensator (eq. 4.24): the thesis's signed φ_s − K_p·Δp, or (effect 7) a
  // compensator that senses the higher line through a shuttle and takes |Δp| off |φ_s|, never
  // beyond zero: it de-strokes the pump in either direction and cannot stroke it up.
  const auto compensate = [&](double phis, double Kp) {
    if (!compensated) return phis;
    if (fq) return std::copysign(std::max(std::abs(phis) - Kp * std::abs(dp), 0.0), phis);
    return phis - Kp * dp;
  };
  // Pump and control (effect 1): eq. 4.17 and 4.24. The thesis's K_s and K_p act on g(φ) = tan φ
  // or sin φ (eq. B.5/B.7: K_s = g(φ_max)/U_max, the secant over the range); on the swivel angle
  // itself they become K_s·a and K_p·a with a = φ_max/g(φ_max), so that u = U_max gives φ_max.
  double g_phi = 0;        // g(φ): the share of the full displacement [-]
  double shaft_per_r = 0;  // the pump's shaft power at the design's speed, Δp·q_th plus its torque loss [W]
  if (e.pump_limits) {
    const double lo = e.over_centre ? -1.0 : 0.0;  // effect 8: a double-direction pump
    const double u_c = std::clamp(u, lo * p.U_max, p.U_max);
    const double a = angle_per_secant(p);
    v.d_phis = (L.K_s * a * u_c - phi_s) / L.tau_p;
    if (e.servo_rate_limit && p.swivel_rate_max > 0) {
      // Effect 11: the servo cannot swivel faster than the catalogue's φ_max/T_swivel.
      v.at_rate_limit = std::abs(v.d_phis) > p.swivel_rate_max;
      v.d_phis = std::clamp(v.d_phis, -p.swivel_rate_max, p.swivel_rate_max);
    }
    const double raw = compensate(phi_s, L.K_p * a);
    v.at_swivel_limit = raw < lo * p.phi_max || raw > p.phi_max || u != u_c;
    v.phi = std::clamp(raw, lo * p.phi_max, p.phi_max);
    g_phi = p.bent_axis ? std::sin(v.phi) : std::tan(v.phi);  // eq. 4.16 with B.2 / B.6
  } else {
    v.d_phis = (L.K_s * u - phi_s) / L.tau_p;
    v.phi = compensate(phi_s, L.K_p);
    g_phi = v.phi;  // the thesis's model: q_p = K_q·φ (eq. 4.18)
  }
  if (fq) {
    // Effect 7: the pump's leakage flows from the higher line to the lower whichever way the pump
    // turns oil (K_q is net of η_vp at full swivel, eq. B.2): laminar K_lp·Δp, or the thesis's
    // form, a share (1 − η_vp) of the displaced flow. Its torque loss is pressure-proportional
    // friction, (1 − η_mp)·|Δp|·|q_th| of power, whichever way the power flows.
    const double q_th = L.K_q / p.eta_vp * g_phi * r;
    shaft_per_r = dp * L.K_q / p.eta_vp * g_phi * (1 + (1 - p.eta_mp) * (dp * g_phi >= 0 ? 1.0 : -1.0));
    const double q_lp = e.laminar_leakage ? op.K_lp * dp : (1 - p.eta_vp) * std::abs(q_th) * s_p;
    v.q_p = q_th - q_lp;
    v.P_pump_leak = dp * q_lp;
    v.P_pump_loss = (1 - p.eta_mp) * std::abs(q_th) * std::abs(dp);
  } else {
    v.q_p = L.K_q * g_phi * r;
    shaft_per_r = dp * L.K_q * g_phi;
  }

  // Motor flow and leakage (effect 5): laminar K_l·Δp, or the thesis's D_m·ω/η_v (eq. 4.11),
  // which effect 7 turns to flow from the higher line to the lower in every quadrant.
  const double q_motor = L.D_m * omega;
  const double k_v = 1 / L.eta_v - 1;
  const double q_leak = e.laminar_leakage ? (1 - p.case_drain_share) * op.K_l * dp
                        : fq              ? k_v * L.D_m * std::abs(omega) * s_p
                                          : q_motor * k_v;
  // The case drain (a share of the laminar leakage): from each line to the case at 0 gauge.
  const double K_e = e.laminar_leakage ? p.case_drain_share * op.K_l : 0.0;
  const double q_eA = K_e * gA, q_eB = K_e * gB;

  // Cross-port relief valves (effect 3): 0 below P_set, the rated flow at P_set + override.
  double q_rAB = 0, q_rBA = 0;
  if (e.relief_flow) {
    const double k = p.relief_flow / p.relief_override, w = 0.05 * p.relief_override;
    const double static_AB = k * opening(dp - p.P_set, w), static_BA = k * opening(-dp - p.P_set, w);
    if (p.relief_time_constant > 0) {
      // Valve dynamics: each valve's capacity lags its static flow; an open valve passes it the
      // way the pressure drives it (y·tanh(Δp/Δp_s) from A to B), so Δp·q ≥ 0 at every instant.
      const double w_p = p.pressure_smoothing > 0 ? p.pressure_smoothing : 0.01 * p.P_set;
      const double s_dp = smooth_sign(dp, w_p);
      q_rAB = y_AB * s_dp;
      q_rBA = -y_BA * s_dp;
      v.d_yAB = (static_AB - y_AB) / p.relief_time_constant;
      v.d_yBA = (static_BA - y_BA) / p.relief_time_constant;
    } else {
      q_rAB = static_AB;
      q_rBA = static_BA;
    }
  }
  // The charge circuit (effect 4): it holds the low-pressure line at p_c, feeding through its
  // check valve and bleeding through the flushing and charge relief valves (one conductance K_c),
  // and feeds the high-pressure line through the other check valve if that falls below
  // p_c − p_crack (anti-cavitation). With effect 9 the p_c it holds is the gallery's, which falls
  // when the loop takes more than the charge pump gives.
  double q_cA = 0, q_cB = 0;
  v.g_c = e.charge_circuit ? p.p_charge : 0.0;
  if (e.charge_circuit) {
    const bool A_low = gA < gB;
    const double g_low = A_low ? gA : gB, g_high = A_low ? gB : gA;
    double hold = 0, makeup = 0;
    if (e.finite_charge) {
      const charge_flows c = solve_charge(p, g_low, g_high, p.charge_flow * r);
      v.g_c = c.g_c;
      hold = c.q_hold;
      makeup = c.q_makeup;
      v.charge_short = c.g_c < p.p_charge - p.charge_relief_override;
      v.P_charge_pump = c.g_c * p.charge_flow * r;
      v.P_charge_relief = c.g_c * c.q_relief;
      v.P_check = (c.g_c - g_low) * hold + (c.g_c - g_high) * makeup;
    } else {
      const double floor = p.p_charge - p.check_cracking, w = 0.05 * std::max(p.check_cracking, 1e4);
      hold = p.check_conductance * (p.p_charge - g_low);
      makeup = p.check_conductance * opening(floor - g_high, w);
    }
    q_cA = A_low ? hold : makeup;
    q_cB = A_low ? makeup : hold;
    v.q_anticavitation = makeup;
  }
  double net_A = v.q_p - q_motor - q_leak - q_rAB + q_rBA + q_cA - q_eA;
  double net_B = q_motor + q_leak - v.q_p + q_rAB - q_rBA + q_cB - q_eB;
  double q_clip = 0;
  if (!e.relief_flow && dp >= p.P_set && net_A > 0) {
    // The thesis's relief valve: an ideal clip that passes whatever would raise the pressure.
    q_clip = net_A;
    net_A = 0;
    net_B += q_clip;
  }
  // Compressibility (effect 2): each line with its own volume and β at its own pressure.
  if (e.both_lines) {
    v.d_gA = net_A / (p.lin.V * inverse_bulk(p, e, gA));
    v.d_gB = net_B / (p.V_B * inverse_bulk(p, e, gB));
  } else {
    v.d_gA = L.beta_e / L.V * net_A;  // eq. 4.20
    v.d_gB = 0;                       // line B held: what reaches it returns to the charge circuit
  }

  // Motor and load: eq. 4.19, the Coulomb part opposing motion (effect 6). With effect 7 the
  // motor's torque loss (1 − η_m)·D_m·|Δp| opposes the motion: D_m·η_m·Δp when it motors,
  // D_m·(2 − η_m)·Δp of braking torque when the load drives it as a pump.
  const double s_w = smooth_sign(omega, p.omega_smooth);
  const double friction = e.coulomb_friction ? p.M_c * s_w : 0.0;
  const double reactive = M_r * s_w;  // a reactive load opposes the motion and never drives it
  double torque = 0;
  if (fq) {
    const double loss = (1 - L.eta_m) * L.D_m * std::abs(dp) * s_w;
    torque = L.D_m * dp - loss;
    v.P_motor_loss = loss * omega;
  } else {
    torque = L.D_m * L.eta_m * dp;
    v.P_motor_loss = (1 - L.eta_m) * dp * q_motor;
  }
  v.d_omega = (torque - L.B * omega - M_a - reactive - friction) / L.J;

  v.q_relief = q_rAB - q_rBA + q_clip;
  v.q_makeup = q_cA + q_cB;
  v.P_pump = dp * v.q_p;
  v.P_charge = gA * q_cA + gB * q_cB - (e.both_lines ? 0.0 : gB * net_B);
  v.P_relief = dp * v.q_relief;
  v.P_leak = dp * q_leak + gA * q_eA + gB * q_eB;
  v.P_viscous = L.B * omega * omega;
  v.P_load = (M_a + reactive) * omega;
  v.P_friction = friction * omega;
  if (pm.active()) {
    // The pumps' torques per unit of their speed, so that they hold at ω_e = 0: the shaft's power
    // (Δp·q_th and the torque loss, or the thesis's Δp·q_p) and the charge pump's g_c·Q_cp, each
    // proportional to r, over ω_p = r·ω_p,0; on the prime mover's shaft times i.
    const double per_r = shaft_per_r + (e.charge_circuit && e.finite_charge ? v.g_c * p.charge_flow : 0.0);
    v.T_shaft = pm.ratio * per_r / pm.pump_speed;
    v.T_e = prime_mover_torque(pm, omega_e);
    v.d_omega_e = (v.T_e - v.T_shaft) / pm.J;
    v.P_engine = v.T_e * omega_e;
    v.P_engine_load = v.T_shaft * omega_e;
  }
  return v;
}

// The integrated state, scaled so that every component is of order one: [ω, g_A, g_B, φ_s]. The
// energies are not in it: they are quadratures of the powers along the solution, ∫P(y(t))·dt,
// taken step by step on the stepper's dense output (Gauss–Legendre, three nodes a step), so that
// the stiff stepper factorises a 4 × 4 matrix at each step instead of the 12 × 12 of the state
// with the loop's eight energies (issue 21: the ten runs of design 2 took 66 ms with them, and
// the sanitizer builds spent most of a dossier in the LU of the larger matrix). The balance of
// §9.3 then checks the integrator for real: the stored energy at the end against the powers
// integrated along the computed trajectory.
constexpr std::size_t n_core = 4, n_energy = 8;

std::array<double, n_energy> powers(const evaluation& v) {
  return {v.P_pump, v.P_charge, v.P_relief, v.P_leak, v.P_motor_loss, v.P_viscous, v.P_load, v.P_friction};
}

/// The powers outside the loop: pump leakage and torque loss, charge relief, check valves, charge pump.
constexpr std::size_t n_outside = 5;
std::array<double, n_outside> outside(const evaluation& v) {
  return {v.P_pump_leak, v.P_pump_loss, v.P_charge_relief, v.P_check, v.P_charge_pump};
}

struct scales {
  double omega, pressure, angle, flow, omega_e;
};

/// The inputs over one segment of the profile, linear in t from t0: the control current u, the
/// active load torque M_a and the reactive one M_r [A], [N*m] and their rates. A step run has one
/// segment without rates, so that its inputs are the constants they always were.
struct segment {
  double t0 = 0, u0 = 0, du_dt = 0, Ma0 = 0, dMa_dt = 0, Mr0 = 0, dMr_dt = 0;
  bool ramps() const { return du_dt != 0 || dMa_dt != 0 || dMr_dt != 0; }
};

struct system {
  const parameters& p;
  const effects& e;
  bool compensated;
  const operating_state& op;
  scales s;
  const segment* in;  ///< the current segment, moved on by the integration loop between steps
  /// The prime mover's speed is state 4 (with a prime mover), the relief valves' lagged flows
  /// the next two (with their dynamics), τ the last.
  bool engine = false;
  bool lag = false;
  /// Time is the last state, τ̇ = 1: a run whose inputs ramp is made autonomous, so that the
  /// Rosenbrock stepper's Jacobian (by differences, τ's column included) sees the ramps and needs
  /// no ∂f/∂t, and its dense output carries them. A run of constant inputs has no such state.
  bool timed = false;

  std::size_t i_lag() const { return n_core + (engine ? 1 : 0); }
  evaluation at(const state& y, double t) const {
    const double dt = (timed ? y[y.size() - 1] : t) - in->t0;
    const std::size_t l = i_lag();
    return evaluate(p, e, compensated, op, y[0] * s.omega, y[1] * s.pressure, y[2] * s.pressure,
                    y[3] * s.angle, in->u0 + in->du_dt * dt, in->Ma0 + in->dMa_dt * dt,
                    in->Mr0 + in->dMr_dt * dt, lag ? y[l] * s.flow : 0.0, lag ? y[l + 1] * s.flow : 0.0,
                    engine ? y[n_core] * s.omega_e : op.omega_e);
  }
  void operator()(const state& y, state& dy, double t) const {
    const evaluation v = at(y, t);
    dy[0] = v.d_omega / s.omega;
    dy[1] = v.d_gA / s.pressure;
    dy[2] = v.d_gB / s.pressure;
    dy[3] = v.d_phis / s.angle;
    if (engine) dy[n_core] = v.d_omega_e / s.omega_e;
    if (lag) {
      dy[i_lag()] = v.d_yAB / s.flow;
      dy[i_lag() + 1] = v.d_yBA / s.flow;
    }
    if (timed) dy[y.size() - 1] = 1;
  }
};

/// The Jacobian by forward differences; the system is autonomous (see system::timed).
struct jacobian {
  const system& sys;
  void operator()(const state& y, matrix& J, double t, state& dfdt) const {
    const std::size_t n = y.size();
    state f0(n), f1(n), yh = y;
    sys(y, f0, t);
    for (std::size_t c = 0; c < n; ++c) {
      const double h = 1e-7 * std::max(std::abs(y[c]), 1.0);
      yh[c] = y[c] + h;
      sys(yh, f1, t);
      yh[c] = y[c];
      for (std::size_t r = 0; r < n; ++r) J(r, c) = (f1[r] - f0[r]) / h;
    }
    for (std::size_t r = 0; r < n; ++r) dfdt[r] = 0;
  }
};

}  // namespace

double prime_mover_torque(const prime_mover& m, double omega) {
  switch (m.type) {
    case prime_mover::kind::constant_speed:
      return 0;
    case prime_mover::kind::electric: {
      // Kloss's equation, motoring below ω_sync and generating above it.
      const double s = 1 - omega / m.synchronous_speed, sb = m.breakdown_slip;
      return 2 * m.breakdown_torque * s * sb / (s * s + sb * sb);
    }
    case prime_mover::kind::diesel: {
      const auto& w = m.curve_speed;
      const auto& T = m.curve_torque;
      double full = 0;  // the full-load torque at ω: the table, linear between its points
      if (omega <= w.front()) {
        full = omega > 0 ? T.front() * omega / w.front() : 0.0;  // stalling: down to nothing at rest
      } else if (omega >= w.back()) {
        full = T.back();
      } else {
        const auto it = std::upper_bound(w.begin(), w.end(), omega);
        const auto i = static_cast<std::size_t>(it - w.begin());
        full = T[i - 1] + (T[i] - T[i - 1]) * (omega - w[i - 1]) / (w[i] - w[i - 1]);
      }
      const double fuel = std::clamp((m.high_idle - omega) / (m.high_idle - m.rated_speed), 0.0, 1.0);
      return fuel * (full + m.motoring_torque) - m.motoring_torque;
    }
  }
  return 0;
}

double stall_speed(const prime_mover& m) {
  if (m.type == prime_mover::kind::electric) return m.synchronous_speed * (1 - m.breakdown_slip);
  if (m.type == prime_mover::kind::diesel) return m.curve_speed.front();
  return 0;
}

double anti_stall_factor(const prime_mover& m, double omega) {
  if (!(m.anti_stall_speed > 0)) return 1;
  return std::clamp((omega - m.anti_stall_speed + m.anti_stall_band) / m.anti_stall_band, 0.0, 1.0);
}

double bulk_modulus(const parameters& p, double g) {
  return 1 / (1 / p.beta_o + 1 / p.beta_p + p.air_fraction / (p.kappa * absolute(p, g)));
}

namespace {

/// The operating state with the pumps at r times the design's speed (the prime mover's speed
/// ratio, 1 at constant speed).
operating_state operating_at(const parameters& p, const effects& e, bool compensated, double r) {
  const auto& L = p.lin;
  operating_state op;
  op.omega = p.Omega_0;
  op.M_a = e.coulomb_friction ? L.M - p.M_c : L.M;
  const bool fq = e.four_quadrant;
  const double s_w = smooth_sign(p.Omega_0, p.omega_smooth);
  const double friction = e.coulomb_friction ? p.M_c * s_w : 0.0;
  // eq. 4.19 at rest; with effect 7 the torque loss (1 − η_m)·D_m·|Δp|·s(ω) opposes the motion.
  const double rhs = op.M_a + friction + L.B * p.Omega_0;
  const double dp = !fq        ? rhs / (L.D_m * L.eta_m)
                    : rhs >= 0 ? rhs / (L.D_m * (1 - (1 - L.eta_m) * s_w))
                               : rhs / (L.D_m * (1 + (1 - L.eta_m) * s_w));
  if (e.laminar_leakage) {
    if (p.motor_rated_speed > 0 && p.motor_rated_pressure > 0) {
      // Sized at the catalogue's rated point: the η_v of the data sheet at the motor's maximum
      // speed and pressure, the leakage then independent of the speed.
      op.K_l = L.D_m * p.motor_rated_speed * (1 / L.eta_v - 1) / p.motor_rated_pressure;
    } else {
      if (!(dp > 0))
        throw std::invalid_argument(
            "the laminar leakage is sized at the operating pressure, which must be above zero (a load "
            "torque is needed)");
      op.K_l = L.D_m * p.Omega_0 * (1 / L.eta_v - 1) / dp;
    }
    if (fq && p.pump_rated_pressure > 0 && e.pump_limits) {
      const double g_max = p.bent_axis ? std::sin(p.phi_max) : std::tan(p.phi_max);
      op.K_lp = (1 - p.eta_vp) * L.K_q / p.eta_vp * g_max / p.pump_rated_pressure;
    }
  }
  // The charge circuit holds the low line at p_c; the other carries the load pressure. With a
  // case drain the charge circuit makes up its flow at rest, K_e·(g_low + g_high), through the
  // low line's path, which then lies below p_c: found by bisection (the supply falls and the
  // drain rises with g_low).
  const double K_e = e.laminar_leakage ? p.case_drain_share * op.K_l : 0.0;
  double low = e.charge_circuit ? p.p_charge : 0.0;
  if (e.charge_circuit && K_e > 0) {
    const auto surplus = [&](double g) {
      const double supply = e.finite_charge ? solve_charge(p, g, g + std::abs(dp), p.charge_flow * r).q_hold
                                            : p.check_conductance * (p.p_charge - g);
      return supply - K_e * (2 * g + std::abs(dp));
    };
    double lo = p.vapour_pressure - p.p_atm, hi = p.p_charge;
    if (surplus(lo) <= 0)
      throw std::invalid_argument(fmt::format(
          "the case drain takes more than the charge circuit can make up at rest, even with the low line at "
          "its vapour pressure ({:.4g} L/min at the operating pressure)",
          K_e * (2 * lo + std::abs(dp)) * 6e4));
    for (int k = 0; k < 200 && hi - lo > 1e-12 * p.p_atm; ++k) {
      const double mid = (lo + hi) / 2;
      (surplus(mid) > 0 ? lo : hi) = mid;
    }
    low = (lo + hi) / 2;
  }
  op.g_B = dp >= 0 || !e.charge_circuit ? low : low - dp;
  op.g_A = op.g_B + dp;
  op.g_c = e.charge_circuit && e.finite_charge
               ? solve_charge(p, low, low + std::abs(dp), p.charge_flow * r).g_c
               : p.p_charge;
  // The flow the motor takes at Ω_0 (eq. 4.20 at rest) with the high line's case drain, and the
  // pump's displaced flow that delivers it net of the pump's own leakage (effect 7).
  const double k_v = 1 / L.eta_v - 1;
  // (The thesis's form as eq. 4.20 writes it, D_m·Ω_0/η_v: the same rounding as the linear model.)
  const double q =
      e.laminar_leakage
          ? L.D_m * p.Omega_0 + K_e * (dp >= 0 ? op.g_A : -op.g_B) + (1 - p.case_drain_share) * op.K_l * dp
      : fq ? L.D_m * p.Omega_0 + k_v * L.D_m * std::abs(p.Omega_0) * smooth_sign(dp, p.pressure_smoothing)
           : L.D_m * p.Omega_0 / L.eta_v;
  double q_th = q;  // the thesis's K_q is net of η_vp
  if (fq) {
    if (e.laminar_leakage)
      q_th = q + op.K_lp * dp;
    else
      q_th = q / (1 - (1 - p.eta_vp) * smooth_sign(dp, p.pressure_smoothing) * (q >= 0 ? 1 : -1));
    q_th *= p.eta_vp;  // in units of K_q, which is net of η_vp at full swivel
  }
  const double g = q_th / (L.K_q * r);
  if (e.pump_limits) {
    if (p.bent_axis && std::abs(g) > 1)
      throw std::invalid_argument("the operating flow is beyond the pump's full swivel");
    op.phi = p.bent_axis ? std::asin(g) : std::atan(g);
    if (std::abs(op.phi) > p.phi_max || (op.phi < 0 && !e.over_centre))
      throw std::invalid_argument(
          fmt::format("the operating flow needs a swivel angle of {:.4g} rad, beyond the pump's range of "
                      "{}{:.4g} rad",
                      op.phi, e.over_centre ? "±" : "0 to ", p.phi_max));
  } else {
    op.phi = g;
  }
  // eq. 4.24 at rest, on the angle (effect 1) or on the thesis's g(φ); with effect 7 the
  // compensator takes K_p·|Δp| off |φ_s|.
  const double a = e.pump_limits ? angle_per_secant(p) : 1.0;
  const double Kp = compensated ? L.K_p * a : 0.0;
  op.phi_s = fq ? (op.phi == 0 ? 0.0 : std::copysign(std::abs(op.phi) + Kp * std::abs(dp), op.phi))
                : op.phi + Kp * dp;
  op.u = op.phi_s / (L.K_s * a);
  if (e.pump_limits && (op.u > p.U_max || op.u < (e.over_centre ? -p.U_max : 0.0)))
    throw std::invalid_argument(
        fmt::format("the operating point needs a control current of {:.4g} A above I_0, beyond "
                    "the pump's range of {}{:.4g} A",
                    op.u, e.over_centre ? "±" : "0 to ", p.U_max));
  const auto& m = p.prime_mover;
  op.omega_e = m.active() ? r * m.pump_speed / m.ratio : 0.0;
  return op;
}

/// The speed of the prime mover's largest torque, the lower end of its stable branch: the
/// electric motor's pull-out speed, the diesel's peak of the full-load curve at or below ω_r [rad/s].
double peak_torque_speed(const prime_mover& m) {
  if (m.type != prime_mover::kind::diesel) return stall_speed(m);
  double best = m.curve_speed.front();
  for (std::size_t i = 0; i < m.curve_speed.size() && m.curve_speed[i] <= m.rated_speed; ++i)
    if (m.curve_torque[i] > prime_mover_torque(m, best)) best = m.curve_speed[i];
  return best;
}

}  // namespace

operating_state operating(const parameters& p, const effects& e, bool compensated) {
  const auto& m = p.prime_mover;
  if (!m.active()) return operating_at(p, e, compensated, 1.0);
  // The prime mover's steady speed: T_e(ω_e) = i·(T_p + T_cp) with the pumps at the operating
  // flows (a slower pump swivels further), on the stable branch from the peak torque up to where
  // the engine can no longer hold an overrunning pump: bisection on the torque surplus. The
  // anti-stall limiter is left out: at rest it must not act (checked below).
  parameters free = p;
  free.prime_mover.anti_stall_speed = 0;
  double needed = 0;  // the pumps' torque at the last speed tried [N*m]
  const auto surplus = [&](double w) {
    operating_state op;
    try {
      op = operating_at(free, e, compensated, speed_ratio(free, w));
    } catch (const std::invalid_argument&) {
      needed = std::numeric_limits<double>::infinity();
      return 1.0;  // the pump cannot deliver the flow this slowly: the speed lies higher
    }
    const evaluation v = evaluate(free, e, compensated, op, op.omega, op.g_A, op.g_B, op.phi_s, op.u, op.M_a,
                                  0.0, 0.0, 0.0, w);
    needed = v.T_shaft;
    return v.T_e - v.T_shaft;
  };
  const double lo = peak_torque_speed(m);
  const double hi =
      m.type == prime_mover::kind::electric ? m.synchronous_speed * (1 + m.breakdown_slip) : 2 * m.high_idle;
  (void)operating_at(p, e, compensated, speed_ratio(p, hi));  // what no speed mends is thrown as it is
  const auto rpm = [](double w) { return w * 30 / 3.14159265358979323846; };
  if (surplus(hi) >= 0)
    throw std::invalid_argument(fmt::format(
        "the load drives the prime mover beyond {:.4g} rpm at the operating point: it cannot brake "
        "the pumps",
        rpm(hi)));
  // The highest speed of a grid down the stable branch where the prime mover carries the pumps
  // (the pumps' torque grows as the speed falls: a slower pump swivels further for the same flow).
  constexpr int n_grid = 400;
  double a = lo, b = hi, worst = -std::numeric_limits<double>::infinity(), at = lo, need_at = 0;
  bool found = false;
  for (int k = n_grid - 1; k >= 0 && !found; --k) {
    const double w = lo + (hi - lo) * k / n_grid, f = surplus(w);
    if (f > 0) {
      a = w;
      b = lo + (hi - lo) * (k + 1) / n_grid;
      found = true;
    } else if (f > worst) {
      worst = f;
      at = w;
      need_at = needed;
    }
  }
  if (!found)
    throw std::invalid_argument(fmt::format(
        "the prime mover cannot carry the operating point at any speed from {:.4g} to {:.4g} rpm: nearest at "
        "{:.4g} rpm, where it gives {:.4g} N·m and the pumps need {:.4g} N·m",
        rpm(lo), rpm(hi), rpm(at), prime_mover_torque(m, at), need_at));
  for (int k = 0; k < 200 && b - a > 1e-12 * hi; ++k) {
    const double mid = (a + b) / 2;
    (surplus(mid) > 0 ? a : b) = mid;
  }
  const double w = (a + b) / 2;
  operating_state op = operating_at(p, e, compensated, speed_ratio(p, w));
  op.omega_e = w;
  if (anti_stall_factor(m, w) < 1)
    throw std::invalid_argument(
        fmt::format("the anti-stall limiter would de-stroke the pump at the operating point: the prime mover "
                    "runs at {:.4g} rpm there, below the limiter's {:.4g} rpm",
                    rpm(w), rpm(m.anti_stall_speed)));
  return op;
}

std::vector<double> derivative(const parameters& p, const effects& e, bool compensated,
                               const operating_state& op, const std::vector<double>& x, double u,
                               double M_a) {
  // The prime mover (if any) held at its operating speed: the linear model's pump runs at a constant speed.
  const evaluation v =
      evaluate(p, e, compensated, op, x.at(0), x.at(1), x.at(2), x.at(3), u, M_a, 0.0, 0.0, 0.0, op.omega_e);
  return {v.d_omega, v.d_gA, v.d_gB, v.d_phis, v.q_p};
}

std::size_t step_budget(std::size_t samples) {
  return 10000 + 2 * samples;
}

std::pair<double, double> input_profile::at(double time) const {
  if (t.empty()) return {0.0, 0.0};
  // The last breakpoint at or before `time` (at a jump, the later of the two).
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  const std::size_t i = it == t.begin() ? 0 : static_cast<std::size_t>(it - t.begin()) - 1;
  if (i + 1 >= t.size() || t[i + 1] <= t[i]) return {du[i], dM[i]};
  const double f = (time - t[i]) / (t[i + 1] - t[i]);
  return {du[i] + f * (du[i + 1] - du[i]), dM[i] + f * (dM[i + 1] - dM[i])};
}

run simulate(const parameters& p, const effects& e, bool compensated, double du, double dM, double T,
             std::size_t steps, const solver_options& o, bool reactive) {
  if (reactive && dM < 0)
    throw std::invalid_argument(fmt::format(
        "a reactive torque step opposes the motion and is given as its size, at least zero (got {:.6g} N·m)",
        dM));
  return simulate(p, e, compensated, input_profile::step(du, dM), T, steps, o, reactive);
}

namespace {

/// The segments of a profile from the operating state: one per breakpoint interval of positive
/// length inside the run, each with its start time; the last holds the last value.
std::vector<std::pair<double, segment>> segments_of(const input_profile& in, const operating_state& op,
                                                    bool reactive, double t_last) {
  std::vector<std::pair<double, segment>> out;  // (end time, segment)
  const std::size_t n = in.t.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double t0 = in.t[i];
    if (t0 >= t_last && !out.empty()) break;
    const bool has_next = i + 1 < n;
    const double t1 = has_next ? in.t[i + 1] : t_last;
    if (has_next && t1 <= t0) continue;  // a jump: the later breakpoint starts the segment
    const double len = has_next ? t1 - t0 : 0.0;
    segment g;
    g.t0 = t0;
    g.u0 = op.u + in.du[i];
    const double ramp_u = len > 0 ? (in.du[i + 1] - in.du[i]) / len : 0.0;
    const double ramp_M = len > 0 ? (in.dM[i + 1] - in.dM[i]) / len : 0.0;
    g.du_dt = ramp_u;
    g.Ma0 = op.M_a + (reactive ? 0.0 : in.dM[i]);
    g.dMa_dt = reactive ? 0.0 : ramp_M;
    g.Mr0 = reactive ? in.dM[i] : 0.0;
    g.dMr_dt = reactive ? ramp_M : 0.0;
    out.emplace_back(std::min(t1, t_last), g);
  }
  return out;
}

}  // namespace

run simulate(const parameters& p, const effects& e, bool compensated, const input_profile& in, double T,
             std::size_t steps, const solver_options& o, bool reactive, const speed_controller* pi) {
  namespace odeint = boost::numeric::odeint;
  if (pi && !(pi->K_P >= 0 && pi->T_i > 0 && std::isfinite(pi->K_P) && std::isfinite(pi->T_i) &&
              !pi->reference.t.empty() && pi->reference.t.front() == 0))
    throw std::invalid_argument("a speed controller needs K_P ≥ 0, T_i > 0 and a reference from t = 0");
  if (in.t.empty() || in.t.size() != in.du.size() || in.t.size() != in.dM.size() || in.t.front() != 0)
    throw std::invalid_argument("an input profile needs breakpoints from t = 0, each with Δu and ΔM");
  for (std::size_t i = 0; i < in.t.size(); ++i) {
    if (!std::isfinite(in.t[i]) || !std::isfinite(in.du[i]) || !std::isfinite(in.dM[i]) ||
        (i > 0 && in.t[i] < in.t[i - 1]))
      throw std::invalid_argument(fmt::format(
          "the input profile's breakpoint {} (t = {:.6g} s) is not finite or goes back in time", i, in.t[i]));
    if (reactive && in.dM[i] < 0)
      throw std::invalid_argument(fmt::format(
          "a reactive torque opposes the motion and is given as its size, at least zero (got {:.6g} N·m at "
          "t = {:.6g} s)",
          in.dM[i], in.t[i]));
  }
  const operating_state op = operating(p, e, compensated);
  // The flow scale of what counts as no flow: the pump's full flow (a flow of the drive, not of a
  // valve, so that a relief valve of another size does not change it).
  const double q_ref = std::max(
      {p.Q_pump_max > 0 ? p.Q_pump_max : p.relief_flow, p.lin.D_m * std::abs(p.Omega_0) / p.lin.eta_v, 1e-9});
  const double P_ref = std::max({p.P_set, std::abs(op.g_A), std::abs(op.g_B), p.p_atm});
  const bool engine = p.prime_mover.active();
  const scales s{std::max(p.speed_scale > 0 ? p.speed_scale : std::abs(p.Omega_0), 1.0), P_ref,
                 std::max(p.phi_max, 0.1), q_ref, std::max(op.omega_e, 1.0)};
  // The relief valves' dynamics add their two lagged flows to the state (both closed at rest).
  const bool lag = e.relief_flow && p.relief_time_constant > 0;
  const double t_last = T * static_cast<double>(steps);
  const auto segments = segments_of(in, op, reactive, t_last);
  segment current = segments.front().second;
  // The speed controller (issue 23): the current it sets for the step from t_k, held over it.
  const double u_lo = e.pump_limits ? (e.over_centre ? -p.U_max : 0.0) : -1e300;
  const double u_hi = e.pump_limits ? p.U_max : 1e300;
  double integral = 0;  // I_k [A]
  const auto control = [&](double t, double omega, const segment& from) {
    segment g = from;
    const double err = p.Omega_0 + pi->reference.at(t).first - omega;
    const double raw = op.u + pi->K_P * err + integral;
    const double held = std::clamp(raw, u_lo, u_hi);
    // Anti-windup: no integration while the clamp holds u and the error pushes it further out.
    const bool winding = (raw > u_hi && err > 0) || (raw < u_lo && err < 0);
    if (!pi->anti_windup || !winding) integral += pi->K_P * T / pi->T_i * err;
    // The segment restarts at t: the torques carried to t on their ramps, the current held.
    g.Ma0 = from.Ma0 + from.dMa_dt * (t - from.t0);
    g.Mr0 = from.Mr0 + from.dMr_dt * (t - from.t0);
    g.t0 = t;
    g.u0 = held;
    g.du_dt = 0;
    return g;
  };
  segment profile_now = current;  // the profile's own segment, which the controller's output overrides
  if (pi) current = control(0.0, op.omega, profile_now);
  bool ramps = false;
  for (const auto& [end, g] : segments) ramps = ramps || g.ramps();
  const system sys{p, e, compensated, op, s, &current, engine, lag, ramps};
  const jacobian jac{sys};

  state y(n_core + (engine ? 1 : 0) + (lag ? 2 : 0) + (ramps ? 1 : 0), 0.0);  // τ = 0 last, when timed
  y[0] = op.omega / s.omega;
  y[1] = op.g_A / s.pressure;
  y[2] = op.g_B / s.pressure;
  y[3] = op.phi_s / s.angle;
  if (engine) y[n_core] = op.omega_e / s.omega_e;

  run r;
  r.T = T;
  for (auto* v : {&r.omega, &r.g_A, &r.g_B, &r.phi, &r.q_p, &r.q_relief, &r.q_makeup, &r.g_c, &r.P_input,
                  &r.P_load, &r.u})
    v->reserve(steps + 1);
  if (engine)
    for (auto* v : {&r.omega_e, &r.T_e, &r.anti_stall}) v->reserve(steps + 1);
  const double w_stall = stall_speed(p.prime_mover);
  // The prime mover's power: the pump's shaft and the charge pump (effect 9), or, without a
  // charge pump of its own, the charge flow's power into the loop [W].
  const auto input_power = [&e](const evaluation& v) {
    return v.P_pump + v.P_pump_leak + v.P_pump_loss +
           (e.finite_charge && e.charge_circuit ? v.P_charge_pump : v.P_charge);
  };
  const double tiny_flow = 1e-9 * q_ref;
  const double w_s = p.omega_smooth, direction = p.Omega_0 > 0 ? 1.0 : p.Omega_0 < 0 ? -1.0 : 0.0;
  const double dwell = std::max(stop_dwell, 10 * T);
  double rest_since = -1;  // the start of the current rest, or negative while the motor moves
  const auto observe = [&](const state& x, double t) {
    const evaluation v = sys.at(x, t);
    const double w = x[0] * s.omega, gA = x[1] * s.pressure, gB = x[2] * s.pressure;
    r.omega.push_back(w);
    r.g_A.push_back(gA);
    r.g_B.push_back(gB);
    r.phi.push_back(v.phi);
    r.q_p.push_back(v.q_p);
    r.q_relief.push_back(v.q_relief);
    r.q_makeup.push_back(v.q_makeup);
    r.g_c.push_back(v.g_c);
    r.P_input.push_back(input_power(v));
    r.P_load.push_back(v.P_load);
    r.u.push_back(current.u0 + current.du_dt * (t - current.t0));
    const auto first = [t](double& at, bool now) {
      if (now && at < 0) at = t;
    };
    if (engine) {
      const double w_e = x[n_core] * s.omega_e;
      r.omega_e.push_back(w_e);
      r.T_e.push_back(v.T_e);
      r.anti_stall.push_back(v.anti_stall);
      first(r.first_stall, w_e < w_stall);
      first(r.first_anti_stall, v.anti_stall < 1);
    }
    first(r.first_swivel_limit, v.at_swivel_limit);
    first(r.first_relief, std::abs(v.q_relief) > tiny_flow);
    first(r.first_makeup, v.q_anticavitation > tiny_flow);
    first(r.first_line_swap, (gA - gB) * (op.g_A - op.g_B) < 0);
    first(r.first_reversed, w_s > 0 && direction * w < -w_s);
    first(r.first_cavitation,
          e.both_lines && e.cavitation && std::min(gA, gB) + p.p_atm < p.gas_release_pressure);
    first(r.first_charge_short, v.charge_short);
    first(r.first_rate_limit, v.at_rate_limit);
    // Stopped and held: at rest (|ω| < ω_s) for the dwell at least, not a passage through zero.
    if (w_s > 0 && std::abs(w) < w_s) {
      if (rest_since < 0) rest_since = t;
      if (t - rest_since >= dwell - 1e-9 * T) {
        if (r.first_stopped < 0) r.first_stopped = rest_since;
        if (r.first_stopped == rest_since) r.stopped_for = t - rest_since;
      }
    } else {
      rest_since = -1;
    }
  };

  // The stepper's own steps, as odeint's integrate_times takes them (the last one shortened to end
  // on the last sample), each sample interpolated on the dense output, and each step's energies
  // by three-node Gauss–Legendre on it (exact for a power of degree 5 in t; every weight is
  // positive, so an energy whose power is ≥ 0 at every node is ≥ 0).
  auto stepper = odeint::make_dense_output(o.abs_tol, o.rel_tol, odeint::rosenbrock4<double>());
  const auto rhs = std::make_pair(sys, jac);
  std::array<double, n_energy> E{};
  std::array<double, n_outside> E_out{};
  std::array<double, 4> E_split{};   // ∫max(P_input, 0), ∫min(P_input, 0), the same of P_load [J]
  std::array<double, 2> E_engine{};  // ∫T_e·ω_e, ∫i·(T_p + T_cp)·ω_e [J]
  state x(y.size());
  const auto integrate_powers = [&](double a, double b) {
    const double c = (a + b) / 2, h = (b - a) / 2, d = h * std::sqrt(0.6);
    for (const auto& [t, w] : {std::pair{c - d, 5.0 / 9}, std::pair{c, 8.0 / 9}, std::pair{c + d, 5.0 / 9}}) {
      stepper.calc_state(t, x);
      const evaluation v = sys.at(x, t);
      const auto P = powers(v);
      const auto Q = outside(v);
      for (std::size_t k = 0; k < n_energy; ++k) E[k] += w * h * P[k];
      for (std::size_t k = 0; k < n_outside; ++k) E_out[k] += w * h * Q[k];
      const double P_in = input_power(v);
      E_split[0] += w * h * std::max(P_in, 0.0);
      E_split[1] += w * h * std::min(P_in, 0.0);
      E_split[2] += w * h * std::max(v.P_load, 0.0);
      E_split[3] += w * h * std::min(v.P_load, 0.0);
      E_engine[0] += w * h * v.P_engine;
      E_engine[1] += w * h * v.P_engine_load;
    }
  };
  stepper.initialize(y, 0.0, std::min(T, 1e-4));
  observe(y, 0.0);
  // The work budget (issue 25): steps, the shortest step, wall time; checked after every step.
  // (Each segment of a duty cycle's profile restarts the stepper: one step more each.)
  const std::size_t max_steps = o.max_steps > 0 ? o.max_steps : step_budget(steps + 1) + segments.size() - 1;
  const double min_step = o.min_step > 0 ? o.min_step : 1e-9 * T;
  const auto started = std::chrono::steady_clock::now();
  const auto stop = [&](const std::string& what, const std::string& why) {
    const double per_sample = static_cast<double>(r.steps) / std::max(1.0, stepper.current_time() / T);
    throw budget_exceeded(fmt::format("{} at t = {:.4g} s of {:.4g} s, after {} steps ({:.3g} a sample); {}",
                                      what, stepper.current_time(), t_last, r.steps, per_sample, why));
  };
  const std::string stiff =
      "the model is too stiff to integrate: a parameter of [dynamics.large_signal] makes a valve or the "
      "friction "
      "nearly a switch (check_full_flow_pressure, relief_override, friction_smoothing_speed, line_b_volume), "
      "or the "
      "tolerances are too tight";
  r.shortest_step = t_last;
  // The segment the stepper is in; each segment's last step is shortened to end on its end, and
  // the next segment starts there with the step the stepper had reached.
  std::size_t seg = 0, k_control = 0;
  for (std::size_t k = 1; k <= steps;) {
    // With a controller every sample ends a step: the current changes there.
    const double t_sample = T * static_cast<double>(k_control + 1);
    // (A sample within a billionth of a step of the profile's breakpoint is that breakpoint.)
    const bool at_sample = pi && t_sample < segments[seg].first - 1e-9 * T;
    const double t_end = at_sample ? t_sample : segments[seg].first;
    const bool last = stepper.current_time() + stepper.current_time_step() > t_end;
    const double dt_reached = stepper.current_time_step();
    if (last)
      stepper.initialize(stepper.current_state(), stepper.current_time(), t_end - stepper.current_time());
    const auto [t0, t1] = stepper.do_step(rhs);
    ++r.steps;
    if (!last && t1 < t_last) {
      r.shortest_step = std::min(r.shortest_step, t1 - t0);
      if (t1 - t0 < min_step)
        stop(fmt::format("the integrator's step fell to {:.3g} s, below its minimum {:.3g} s", t1 - t0,
                         min_step),
             stiff);
    }
    if (r.steps >= max_steps && t1 < t_last)
      stop(fmt::format("the integrator's step budget of {} steps ran out", max_steps), stiff);
    if (r.steps % 16 == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() > o.max_seconds)
      stop(fmt::format("the run's wall-time budget of {:.4g} s ran out", o.max_seconds), stiff);
    integrate_powers(t0, std::min(t1, t_last));
    for (; k <= steps && T * static_cast<double>(k) <= t1; ++k) {
      stepper.calc_state(T * static_cast<double>(k), x);
      observe(x, T * static_cast<double>(k));
    }
    // A step may end on the breakpoint without being shortened to it: that ends the segment too.
    const bool on_break = last || t1 >= t_end - 1e-9 * T;
    if (on_break && (at_sample || seg + 1 < segments.size())) {
      // The next segment of the inputs, from exactly its start; with a controller, its output for
      // the step from this sample.
      const bool profile_end = !at_sample;
      if (profile_end) {
        ++seg;
        profile_now = segments[seg].second;
      }
      if (pi && (at_sample || std::abs(t_end - T * static_cast<double>(k_control + 1)) <= 1e-9 * T))
        ++k_control;
      current = pi ? control(t_end, stepper.current_state()[0] * s.omega, profile_now) : profile_now;
      const double next_end =
          pi ? std::min(segments[seg].first, T * static_cast<double>(k_control + 1)) : segments[seg].first;
      state from = stepper.current_state();
      if (ramps) from[from.size() - 1] = t_end;  // τ exactly at the breakpoint
      stepper.initialize(from, t_end, std::min(dt_reached, next_end - t_end));
    }
  }

  // The energy balance of the loop: what the pump and the charge circuit put in, against what the
  // valves, leakage, motor, friction and load take out and what is stored as kinetic and oil
  // energy. The pump's own losses and the charge circuit's lie outside the loop and are reported
  // beside it.
  r.E_pump = E[0], r.E_charge = E[1], r.E_relief = E[2], r.E_leak = E[3], r.E_motor_loss = E[4],
  r.E_viscous = E[5], r.E_load = E[6], r.E_friction = E[7];
  r.E_input_positive = E_split[0], r.E_input_negative = E_split[1], r.E_load_positive = E_split[2],
  r.E_load_negative = E_split[3];
  r.E_pump_leak = E_out[0], r.E_pump_loss = E_out[1], r.E_charge_relief = E_out[2], r.E_check = E_out[3],
  r.E_charge_pump = E_out[4];
  const double w1 = r.omega.back(), gA1 = r.g_A.back(), gB1 = r.g_B.back();
  r.dE_kinetic = p.lin.J * (w1 * w1 - op.omega * op.omega) / 2;
  r.dE_oil = p.lin.V * (stored_energy_density(p, e, gA1) - stored_energy_density(p, e, op.g_A));
  if (e.both_lines)
    r.dE_oil += p.V_B * (stored_energy_density(p, e, gB1) - stored_energy_density(p, e, op.g_B));
  const double into = r.E_pump + r.E_charge;
  const double out = r.E_relief + r.E_leak + r.E_motor_loss + r.E_viscous + r.E_load + r.E_friction;
  double scale = 0;
  for (const double v : {r.E_pump, r.E_charge, r.E_relief, r.E_leak, r.E_motor_loss, r.E_viscous, r.E_load,
                         r.E_friction, r.dE_kinetic, r.dE_oil})
    scale = std::max(scale, std::abs(v));
  r.energy_residual = scale > 0 ? (into - out - r.dE_kinetic - r.dE_oil) / scale : 0.0;
  if (engine) {
    // The prime mover's shaft: what it gave against what the pumps took and its rotor stored.
    const double w1e = r.omega_e.back();
    r.E_engine = E_engine[0];
    r.E_engine_load = E_engine[1];
    r.dE_engine_kinetic = p.prime_mover.J * (w1e * w1e - op.omega_e * op.omega_e) / 2;
    const double big =
        std::max({std::abs(r.E_engine), std::abs(r.E_engine_load), std::abs(r.dE_engine_kinetic)});
    r.engine_residual = big > 0 ? (r.E_engine - r.E_engine_load - r.dE_engine_kinetic) / big : 0.0;
  }
  return r;
}

}  // namespace hstcad::dynamics::large_signal
