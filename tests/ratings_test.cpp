// Issue 21, items 9 and 10: the large-signal runs against the ratings of the selected components
// (dynamics/ratings.hpp), and the speed the drive reaches at full control current against the
// design speed (dynamics/reachable_speed.hpp). Every expected value is worked out here by hand
// from the catalogue rows and the case, not taken from the program.
#include "dynamics/ratings.hpp"

#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>

#include "app/results.hpp"
#include "core/strings.hpp"
#include "drive.hpp"
#include "dynamics/large_signal.hpp"
#include "dynamics/reachable_speed.hpp"
#include "review/dynamics_review.hpp"
#include "support.hpp"

using namespace hstcad;

namespace {

/// A message's quantity tokens printed in the SI display units (bar, L/min, rpm).
std::string render_si(const std::string& message) {
  return review::render(message, units::display::si_units);
}

const review::finding* find(const std::vector<review::finding>& f, const std::string& code,
                            const std::string& subject = "") {
  for (const auto& x : f)
    if (x.code == code && (subject.empty() || x.subject.find(subject) != std::string::npos)) return &x;
  return nullptr;
}
/// The pointer points into the findings: a temporary list would leave it dangling.
const review::finding* find(std::vector<review::finding>&& f, const std::string& code,
                            const std::string& subject = "") = delete;

/// The reachable speeds of an example worked out by hand from its catalogue rows and case: the
/// pump's full flow Q_p,max = D_p·n·η_v, K_q = Q_p,max/g(φ_max) (eq. B.2/B.6), K_s·U_max = g(φ_max)
/// (eq. B.5/B.7), so that at full current the uncompensated pump delivers Q_p,max.
struct by_hand {
  double Q_pmax = 0, K_q = 0, g_max = 0, P_m = 0, uncompensated = 0, compensated = 0, K_p_max = 0, zeta = 0;
  by_hand(const test::designed_drive& dr, double K_p) {
    const auto& d = dr.d;
    const auto& pc = *d.pump.ctrl;
    const auto& sh = *d.shifted;
    const double D_m = d.mot->D_m, eta_m = d.mot->eta_m, eta_v = d.mot->eta_v;
    const bool bent = d.pump.construction == pump_construction::bent_axis;
    g_max = bent ? std::sin(pc.phi_max) : std::tan(pc.phi_max);
    Q_pmax = d.pump.D_p * dr.c.pump.n * d.pump.eta_v;
    K_q = Q_pmax / g_max;
    // Uncompensated: the pump at full swivel, all of Q_p,max through the motor (eq. 4.20).
    uncompensated = Q_pmax * eta_v / D_m;
    // Compensated: K_q·(g_max − K_p·(M + B·ω)/(D_m·η_m)) = D_m·ω/η_v, linear in ω.
    compensated =
        (Q_pmax - K_q * K_p * sh.M / (D_m * eta_m)) / (D_m / eta_v + K_q * K_p * sh.B / (D_m * eta_m));
    // The largest K_p: the same balance at the design speed, solved for K_p.
    const double W = d.Omega_m;
    P_m = (sh.M + sh.B * W) / (D_m * eta_m);
    K_p_max = (g_max - D_m * W / (eta_v * K_q)) / P_m;
    // ζ of eq. B.9/B.10 at K_p_max, with β_e and V as the model uses them.
    const auto& p = dr.r.setup.p;
    const double w0 = std::sqrt(p.beta_e / (sh.J * p.V) * (D_m * D_m * eta_m / eta_v + K_q * K_p_max * sh.B));
    zeta = (sh.B / sh.J + p.beta_e / p.V * K_q * K_p_max) / (2 * w0);
  }
};

/// The motor torque at the relief setting, D_m·η_m·P_set [N*m].
double D_m_eta_m_P_set(const test::designed_drive& dr) {
  return dr.d.mot->D_m * dr.d.mot->eta_m * dr.r.setup.relief_setting;
}

}  // namespace

TEST_CASE("the speed at full control current of Table 5.1's designs, without and with compensation") {
  for (const char* ex : {"hst-design1.toml", "hst-design2.toml"}) {
    INFO(ex);
    const test::designed_drive dr(ex);
    const auto& R = dr.r.setup.reach;
    const by_hand h(dr, 0.7e-8);  // the examples' K_p
    REQUIRE(R.known);
    CHECK(R.U_max == Approx(dr.d.pump.ctrl->I_max - dr.d.pump.ctrl->I_0).epsilon(1e-12));
    CHECK(R.design_speed == Approx(dr.d.Omega_m).epsilon(1e-12));
    CHECK(R.uncompensated == Approx(h.uncompensated).epsilon(1e-9));
    CHECK(R.compensated == Approx(h.compensated).epsilon(1e-9));
    // The compensated speed balances the pump's flow against the motor's at the pressure the load
    // needs there (eq. 4.16, 4.19, 4.20, 4.24 at rest).
    const auto& sh = *dr.d.shifted;
    const double D_m = dr.d.mot->D_m;
    const double dp = (sh.M + sh.B * R.compensated) / (D_m * dr.d.mot->eta_m);
    CHECK(h.K_q * (h.g_max - 0.7e-8 * dp) == Approx(D_m * R.compensated / dr.d.mot->eta_v).epsilon(1e-9));
    // Both designs' U_m (the compensated current at the design speed) lies above the pump's
    // 0.4 A: with K_p = 0.7e-8 rad/Pa the design speed is out of reach; without it is not.
    CHECK(R.uncompensated > R.design_speed);
    CHECK(R.compensated < R.design_speed);
    CHECK_FALSE(R.reaches_design_speed());
  }
}

TEST_CASE("the reachable speeds docs/dynamics.md §2.3 prints for Table 5.1's designs") {
  struct row {
    const char* example;
    double design, uncompensated, compensated, K_p_max, zeta;  // [rad/s] ×3, [rad/Pa], [-]
  };
  for (const auto& x : {row{"hst-design1.toml", 21.99, 23.87, 18.21, 1.959e-9, 0.293},
                        row{"hst-design2.toml", 131.9, 164.3, 109.5, 3.482e-9, 0.583}}) {
    INFO(x.example);
    const test::designed_drive dr(x.example);
    const by_hand h(dr, 0.7e-8);
    // Ω_m = N·n_l: 210 rpm for both loads.
    CHECK(dr.d.Omega_m == Approx(dr.d.shifted->N * 210 * 2 * std::numbers::pi / 60).epsilon(1e-9));
    CHECK(dr.d.Omega_m == Approx(x.design).epsilon(5e-4));
    CHECK(h.uncompensated == Approx(x.uncompensated).epsilon(5e-4));
    CHECK(h.compensated == Approx(x.compensated).epsilon(5e-4));
    CHECK(h.K_p_max == Approx(x.K_p_max).epsilon(5e-4));
    CHECK(h.zeta == Approx(x.zeta).epsilon(2e-3));
  }
}

TEST_CASE("the largest K_p that still reaches the design speed, and the damping ratio it gives") {
  for (const char* ex : {"hst-design1.toml", "hst-design2.toml"}) {
    INFO(ex);
    const test::designed_drive dr(ex);
    const auto& R = dr.r.setup.reach;
    const by_hand h(dr, 0.7e-8);
    REQUIRE(R.K_p_max);
    CHECK(*R.K_p_max == Approx(h.K_p_max).epsilon(1e-9));
    CHECK(*R.K_p_max < 0.7e-8);
    CHECK(R.zeta_at_K_p_max == Approx(h.zeta).epsilon(1e-9));
    // At that K_p the compensated drive runs exactly at the design speed, and tuning K_p for that
    // ζ (eq. B.9/B.10) gives that K_p back.
    auto p = dr.r.setup.p;
    p.K_p = *R.K_p_max;
    CHECK(dynamics::steady_speed(p, R.U_max, R.phi_cap) == Approx(R.design_speed).epsilon(1e-9));
    CHECK(dynamics::tune_K_p(p, R.zeta_at_K_p_max) == Approx(*R.K_p_max).epsilon(1e-6));
    // The finding names both speeds, the largest K_p and its ζ.
    const auto f = review::review_dynamics(dr.r);
    const auto* x = find(f, "design-speed-unreachable");
    REQUIRE(x);
    CHECK(x->level == review::severity::error);
    CHECK_THAT(x->text(),
               Catch::Matchers::Contains(fmt::format("{:.4g} rpm", R.compensated / units::display::rpm)));
    CHECK_THAT(x->text(),
               Catch::Matchers::Contains(fmt::format("{:.4g} rpm", R.design_speed / units::display::rpm)));
    CHECK_THAT(x->text(), Catch::Matchers::Contains(short_number(h.K_p_max) + " rad/Pa"));
    CHECK_THAT(x->text(), Catch::Matchers::Contains(fmt::format("ζ = {:.3f}", h.zeta)));
  }
}

TEST_CASE("a K_p tuned for a damping ratio that leaves the design speed out of reach is kept, and said so") {
  // Design 1 with K_p tuned for ζ = 0.7 (6.43306e-9 rad/Pa, docs/dynamics.md §2.1) in place of
  // the given 0.7e-8 rad/Pa; the design does not depend on [dynamics].
  const std::string text = test::edit(test::read_text(test::example("hst-design1.toml")),
                                      "kp = \"0.7e-8 rad/Pa\"", "target_damping = 0.7");
  test::designed_drive tuned("hst-design1.toml");
  tuned.c = parse_case(text, "hst-design1.toml");
  tuned.r = dynamics::run_dynamics(tuned.c, tuned.d, tuned.t);
  const auto& s = tuned.r.setup;
  REQUIRE(s.K_p_tuned);
  const double K_p = dynamics::tune_K_p(s.p, 0.7);
  CHECK(s.p.K_p == K_p);  // kept as tuned
  const by_hand h(tuned, K_p);
  CHECK(s.reach.compensated == Approx(h.compensated).epsilon(1e-9));
  REQUIRE(h.compensated < tuned.d.Omega_m);  // ζ = 0.7 needs more K_p than the design speed allows
  REQUIRE(s.reach.K_p_max);
  CHECK(*s.reach.K_p_max == Approx(h.K_p_max).epsilon(1e-9));
  CHECK(h.zeta < 0.7);
  const auto findings = review::review_dynamics(tuned.r);
  const auto* x = find(findings, "design-speed-unreachable");
  REQUIRE(x);
  CHECK_THAT(x->text(), Catch::Matchers::Contains("tuned for ζ = 0.7 is kept"));
  CHECK_THAT(x->text(), Catch::Matchers::Contains(short_number(h.K_p_max) + " rad/Pa"));
}

TEST_CASE("the issue's winch: K_s·U_max = 0.268 less K_p·P_m = 0.154 reaches 43.9 of 80 rad/s") {
  // Without viscous friction the load pressure does not depend on the speed, so the compensated
  // swivel is K_s·U_max − K_p·M/(D_m·η_m) = 0.268 − 0.154 = 0.114, and ω = K_q·0.114·η_v/D_m.
  dynamics::hst_parameters p;
  p.D_m = 1e-5;
  p.eta_m = 0.9;
  p.eta_v = 0.95;
  p.B = 0;
  p.M = 0.154 / 1e-8 * (p.D_m * p.eta_m);  // K_p·M/(D_m·η_m) = 0.154 with K_p = 1e-8 rad/Pa
  p.K_p = 1e-8;
  p.K_q = 43.9 * p.D_m / (p.eta_v * 0.114);  // so that the hand result is 43.9 rad/s
  p.K_s = 0.268 / 0.4;
  CHECK(dynamics::steady_speed(p, 0.4, 0.268) == Approx(43.9).epsilon(1e-12));
  const auto R = dynamics::reach(p, 0.4, 0.268, 80);
  CHECK(R.compensated == Approx(43.9).epsilon(1e-12));
  CHECK(R.uncompensated == Approx(43.9 * 0.268 / 0.114).epsilon(1e-12));  // 103.2 rad/s
  CHECK_FALSE(R.reaches_design_speed());
  // The largest K_p leaves the swivel D_m·80/(η_v·K_q) = 0.114·80/43.9: K_p·P_m = 0.268 − that.
  REQUIRE(R.K_p_max);
  CHECK(*R.K_p_max * (p.M / (p.D_m * p.eta_m)) == Approx(0.268 - 0.114 * 80 / 43.9).epsilon(1e-12));
  // The swivel stays within [0, φ_cap]: a K_p that takes the whole swivel holds the motor at rest.
  p.K_p = 1e-7;
  CHECK(dynamics::steady_speed(p, 0.4, 0.268) == 0);
}

TEST_CASE("a synthetic large-signal run beyond its ratings: each crossing with its value, rating and time") {
  dynamics::large_signal::run a;
  a.T = 0.01;
  // Line A passes the pipe's 200 bar at sample 3 (t = 0.03 s) and the pump's 250 bar at sample 4;
  // it peaks at 260 bar, below the motor's 300 bar. Line B stays low. The motor turns backwards
  // to −50 rad/s, beyond its 40 rad/s from sample 5; the relief flow −3 L/s passes 2 L/s at
  // sample 2.
  a.g_A = {100e5, 150e5, 199e5, 201e5, 260e5, 230e5, 100e5};
  a.g_B = {20e5, 20e5, 20e5, 20e5, 20e5, 20e5, 20e5};
  a.omega = {10, 5, 0, -20, -39, -41, -50};
  a.q_relief = {0, -1e-3, -2.5e-3, -3e-3, 0, 0, 0};
  dynamics::component_ratings r;
  r.line_a_pipe = {"pipe P-A", 200e5};
  r.line_b_pipe = {"pipe P-B", 15e5};  // line B's 20 bar from the first sample
  r.pump = {"pump PU", 250e5};
  r.motor = {"motor MO", 300e5};
  r.motor_speed = {"motor MO", 40};
  r.relief_flow = {"relief valve RV", 2e-3};
  const auto x = dynamics::check_ratings(a, r);
  REQUIRE(x.size() == 5);
  const auto is = [](const dynamics::rating_crossing& c, const char* q, const char* comp, double value,
                     double limit, double t) {
    INFO(q << " / " << comp);
    CHECK(c.quantity == q);
    CHECK(c.component == comp);
    CHECK(c.value == Approx(value).epsilon(1e-12));
    CHECK(c.limit == limit);
    CHECK(c.first_time == Approx(t).epsilon(1e-12));
  };
  is(x[0], "line_a_pressure", "pipe P-A", 260e5, 200e5, 0.03);
  is(x[1], "line_a_pressure", "pump PU", 260e5, 250e5, 0.04);
  is(x[2], "line_b_pressure", "pipe P-B", 20e5, 15e5, 0.0);
  is(x[3], "motor_speed", "motor MO", 50, 40, 0.05);
  is(x[4], "relief_flow", "relief valve RV", 3e-3, 2e-3, 0.02);
  CHECK(std::string(dynamics::si_unit(x[0])) == "Pa");
  CHECK(std::string(dynamics::si_unit(x[3])) == "rad/s");
  CHECK(std::string(dynamics::si_unit(x[4])) == "m3/s");
  // In words, in display units: bar, rpm, L/min.
  CHECK(render_si(review::describe(x[0])) ==
        "the line A pressure reaches 260 bar, above the 200 bar of pipe P-A, from t = 0.03 s");
  CHECK_THAT(render_si(review::describe(x[3])),
             Catch::Matchers::Contains(fmt::format("{:.4g}", 50 * 60 / (2 * std::numbers::pi)) + " rpm"));
  CHECK_THAT(
      render_si(review::describe(x[4])),
      Catch::Matchers::Contains("|Q_relief| reaches 180 L/min, above the 120 L/min of relief valve RV"));
  // A rating that is not known (0) is not checked.
  r.line_b_pipe.limit = 0;
  CHECK(dynamics::check_ratings(a, r).size() == 4);
  // The charge pressure is a floor: the lowest value and the first sample below it.
  a.g_c = {20e5, 19e5, 17.5e5, 16e5, 17e5, 19e5, 20e5};
  r.charge_pressure = {"charge pump CP", 18e5};
  const auto y = dynamics::check_ratings(a, r);
  REQUIRE(y.size() == 5);
  is(y[4], "charge_pressure", "charge pump CP", 16e5, 18e5, 0.02);
  CHECK(render_si(review::describe(y[4])) ==
        "the charge pressure falls to 16 bar, below the 18 bar at which the charge pump CP runs short (the "
        "loop takes its whole flow), from t = 0.02 s");
}

TEST_CASE("design 1's line pipes, pump, motor and relief valve are the ratings of its runs") {
  const test::designed_drive dr("hst-design1.toml");
  const auto& R = dr.r.setup.ratings;
  CHECK(R.line_a_pipe.component == "pipe " + dr.d.delivery.id);
  CHECK(R.line_a_pipe.limit == dr.d.delivery.p_max);
  CHECK(R.line_b_pipe.component == "pipe " + dr.d.ret.id);
  CHECK(R.line_b_pipe.limit == dr.d.ret.p_max);
  CHECK(R.pump.limit == dr.d.pump.p_max);
  CHECK(R.motor.component == "motor " + dr.d.mot->id);
  CHECK(R.motor.limit == dr.d.mot->p_max);
  CHECK(R.motor_speed.limit == dr.d.mot->n_max);
  CHECK(R.relief_flow.component == "relief valve " + dr.d.rv.id);
  CHECK(R.relief_flow.limit == dr.d.rv.Q_max);
}

TEST_CASE(
    "a torque snag beyond the relief torque on design 1 goes beyond its motor's and relief valve's ratings") {
  // 2500 N*m against D_m·η_m·P_set = 4.743e-5 m3/rad × 0.93 × 120 bar = 529 N*m: the relief valve
  // opens, line A rises above the motor's 160 bar, the load drives the motor backwards beyond its
  // 400 rpm, the relief valve passes more than its catalogue's 120 L/min (its rated flow, which
  // sets its characteristic: the pressure rises beyond P_set + override with more), and the loop
  // takes more than the charge pump's 15 % of Q_p,max as line A compresses, so that the charge
  // pressure falls below the charge relief's cracking p_c − Δp_cr = 18 bar.
  const test::designed_drive dr("hst-design1.toml",
                                "\n[[dynamics.scenario]]\nname = \"snag\"\ntorque = \"2500 N*m\"\n"
                                "duration = \"2 s\"\nmodels = [\"uncompensated\"]\n");
  const auto& big = dr.r.large_signal.runs.at(0);
  REQUIRE(big.ran());
  const auto& a = big.abs;
  const auto& d = dr.d;
  CHECK(D_m_eta_m_P_set(dr) < 2500);
  // Each crossing by hand from the run's own series: the largest value and the first sample beyond.
  const auto first_beyond = [&](const std::vector<double>& y, double limit, bool magnitude) {
    for (std::size_t k = 0; k < y.size(); ++k)
      if ((magnitude ? std::abs(y[k]) : y[k]) > limit) return static_cast<double>(k) * a.T;
    return -1.0;
  };
  const auto largest = [](const std::vector<double>& y, bool magnitude) {
    double m = magnitude ? 0 : y.front();
    for (const double v : y) m = std::max(m, magnitude ? std::abs(v) : v);
    return m;
  };
  const double t_p = first_beyond(a.g_A, d.mot->p_max, false);
  const double t_w = first_beyond(a.omega, d.mot->n_max, true);
  const double t_q = first_beyond(a.q_relief, d.rv.Q_max, true);
  REQUIRE(t_p > 0);
  REQUIRE(t_w > 0);
  REQUIRE(t_q > 0);
  CHECK(largest(a.g_A, false) < d.delivery.p_max);  // the pipe and the pump are rated higher
  CHECK(largest(a.g_A, false) < d.pump.p_max);
  const auto x = dynamics::check_ratings(a, dr.r.setup.ratings);
  REQUIRE(x.size() == 4);
  const auto& ls = dr.r.large_signal.params;
  double lowest = a.g_c.front(), t_c = -1;
  for (std::size_t k = 0; k < a.g_c.size(); ++k) {
    lowest = std::min(lowest, a.g_c[k]);
    if (t_c < 0 && a.g_c[k] < 18e5) t_c = static_cast<double>(k) * a.T;
  }
  CHECK(ls.p_charge - ls.charge_relief_override == Approx(18e5));
  CHECK(x[3].quantity == "charge_pressure");
  CHECK(x[3].limit == Approx(18e5));
  CHECK(x[3].value == lowest);
  CHECK(x[3].first_time == t_c);
  CHECK(x[0].quantity == "line_a_pressure");
  CHECK(x[0].component == "motor " + d.mot->id);
  CHECK(x[0].limit == d.mot->p_max);
  CHECK(x[0].value == largest(a.g_A, false));
  CHECK(x[0].first_time == t_p);
  CHECK(x[1].quantity == "motor_speed");
  CHECK(x[1].limit == d.mot->n_max);
  CHECK(x[1].value == largest(a.omega, true));
  CHECK(x[1].first_time == t_w);
  CHECK(x[2].quantity == "relief_flow");
  CHECK(x[2].component == "relief valve " + d.rv.id);
  CHECK(x[2].limit == d.rv.Q_max);
  CHECK(x[2].value == largest(a.q_relief, true));
  CHECK(x[2].first_time == t_q);
  // The finding names the run, each value, rating and time, and comes before the departure, which
  // becomes information.
  const auto f = review::review_dynamics(dr.r);
  const review::finding* beyond = nullptr;
  std::size_t at_beyond = 0, at_departs = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f[i].code == "large-signal-beyond-rating") beyond = &f[at_beyond = i];
    if (f[i].code == "large-signal-departs") at_departs = i;
  }
  REQUIRE(beyond);
  CHECK(beyond->level == review::severity::error);
  CHECK(beyond->subject == "scenario “snag” (uncompensated)");
  for (const auto& c : x)
    CHECK_THAT(beyond->text(), Catch::Matchers::Contains(render_si(review::describe(c))));
  const std::string text = beyond->text();
  CHECK_THAT(text, Catch::Matchers::Contains("above the 160 bar of motor " + d.mot->id));
  CHECK_THAT(text, Catch::Matchers::Contains("above the 400 rpm of motor " + d.mot->id));
  CHECK_THAT(text, Catch::Matchers::Contains("above the 120 L/min of relief valve " + d.rv.id));
  CHECK_THAT(text, Catch::Matchers::Contains("from t = " + fmt::format("{:.3g}", t_w) + " s"));
  REQUIRE(at_departs > at_beyond);
  CHECK(f[at_departs].level == review::severity::note);
  // results.json: /dynamics/large_signal/runs/0/ratings, SI.
  const auto j = app::dynamics_json(dr.r);
  const auto& rj = j["large_signal"]["runs"][0]["ratings"];
  REQUIRE(rj.size() == 4);
  CHECK(rj[1]["quantity"] == "motor_speed");
  CHECK(rj[1]["unit"] == "rad/s");
  CHECK(rj[1]["value_si"].get<double>() == x[1].value);
  CHECK(rj[1]["rating_si"].get<double>() == d.mot->n_max);
  CHECK(rj[1]["component"] == "motor " + d.mot->id);
  CHECK(rj[1]["first_time_s"].get<double>() == t_w);
  const auto& rs = j["reachable_speed"];
  CHECK(rs["design_speed_rad_s"].get<double>() == d.Omega_m);
  CHECK(rs["compensated_rad_s"].get<double>() == dr.r.setup.reach.compensated);
  CHECK(rs["reaches_design_speed"] == false);
}
