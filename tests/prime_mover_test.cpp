// The prime mover (issue 23, item 3) against numbers the program does not compute: the steady
// speed of an induction motor and of a diesel's droop governor from the hand power balance of the
// thesis's model (eq. 4.19–4.21 at rest, the pump's speed ω_p scaling its flow) with Kloss's
// equation and the governor line written out here; a diesel whose full-load curve cannot carry a
// load step stalls, and the anti-stall limiter holds it where the hand balance on the curve says;
// the shaft's energy balance on an overrunning cycle; and the case file's rules.
#include "dynamics/prime_mover.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <string>

#include "casefile/case_file.hpp"
#include "core/error.hpp"
#include "drive.hpp"
#include "dynamics/cycles.hpp"
#include "dynamics/large_signal.hpp"
#include "support.hpp"

using namespace hstcad;
namespace ls = hstcad::dynamics::large_signal;

namespace {

constexpr double pi = 3.14159265358979323846, rpm = pi / 30;

/// Kloss's equation from the data-sheet values, by hand: s_b through the rated point.
struct kloss {
  double w_sync, T_b, s_b;
  kloss(double sync, double rated, double T_r, double Tb) : w_sync(sync), T_b(Tb) {
    const double s_r = 1 - rated / sync, k = Tb / T_r;
    s_b = s_r * (k + std::sqrt(k * k - 1));
  }
  double operator()(double w) const {
    const double s = 1 - w / w_sync;
    return 2 * T_b / (s / s_b + s_b / s);
  }
};

/// A root of f on [a, b] (f(a) > 0 > f(b)) by bisection.
double root(const std::function<double(double)>& f, double a, double b) {
  for (int k = 0; k < 200; ++k) {
    const double m = (a + b) / 2;
    (f(m) > 0 ? a : b) = m;
  }
  return (a + b) / 2;
}

const std::string electric = R"(
[prime_mover]
kind = "electric"
inertia = "0.05 kg*m2"
synchronous_speed = "1500 rpm"
rated_speed = "1460 rpm"
rated_torque = "72 N*m"
breakdown_torque = "180 N*m"
)";

/// A 2200 rpm diesel through a 0.66 step-down, its full-load curve peaking at 42 N·m.
std::string diesel(const std::string& extra = "") {
  return R"(
[prime_mover]
kind = "diesel"
inertia = "0.4 kg*m2"
ratio = 0.66
torque_curve = [["1000 rpm", "34 N*m"], ["1500 rpm", "42 N*m"], ["2200 rpm", "40 N*m"]]
rated_speed = "2200 rpm"
droop = 0.08
motoring_torque = "6 N*m"
)" + extra;
}

double diesel_full(double w) {
  const double w1 = 1000 * rpm, w2 = 1500 * rpm, w3 = 2200 * rpm;
  if (w <= w1) return 34 * w / w1;
  if (w <= w2) return 34 + 8 * (w - w1) / (w2 - w1);
  if (w <= w3) return 42 - 2 * (w - w2) / (w3 - w2);
  return 40;
}

double diesel_torque(double w) {
  const double hi = 2200 * rpm * 1.08, r = 2200 * rpm;
  const double fuel = std::clamp((hi - w) / (hi - r), 0.0, 1.0);
  return fuel * (diesel_full(w) + 6) - 6;
}

/// Design 2 on the thesis's model (every effect off) with a prime mover.
struct drive {
  test::designed_drive dd;
  ls::parameters p;
  explicit drive(const std::string& prime_mover) : dd("hst-design2.toml", prime_mover) {
    const auto& L = *dd.c.rot;
    const auto red = L.red.value_or(reductor{});
    p = ls::from_design(dd.r.setup, dd.d, L.M_fl / red.N + red.M_fr, dd.c.rules.p_atm);
    p.prime_mover = dd.r.large_signal.params.prime_mover;
  }
  /// The thesis's model at rest with the motor at Ω and the load torque M + ΔM: the pump's shaft
  /// power Δp·q_p [W], Δp = (M + ΔM + B·Ω)/(D_m·η_m), q_p = D_m·Ω/η_v (eq. 4.19–4.21 at rest).
  double shaft_power(double Omega, double dM) const {
    const auto& L = p.lin;
    const double dp = (L.M + dM + L.B * Omega) / (L.D_m * L.eta_m);
    return dp * L.D_m * Omega / L.eta_v;
  }
  /// The motor's speed with the prime mover at w_e, its operating speed w_0, the pump's command
  /// times a: the pump's swivel is set at the operating point, its flow follows its speed.
  double Omega(double w_e, double w_0, double a = 1) const { return p.Omega_0 * w_e / w_0 * a; }
  /// The diesel's operating speed, by hand (on its governor line).
  double r_e0() const {
    return root([&](double x) { return diesel_torque(x) - shaft_power(p.Omega_0, 0) / x; }, 2200 * rpm,
                2200 * rpm * 1.08);
  }
};

}  // namespace

TEST_CASE("an induction motor settles at the slip where Kloss's torque carries the pump's hand power") {
  const drive dr(electric);
  const kloss T(1500 * rpm, 1460 * rpm, 72, 180);
  const auto e = ls::effects::thesis();
  const double lo = T.w_sync * (1 - T.s_b);
  // The operating point: the pump swivelled to give Ω_0 at the motor's speed.
  const double w0 = root([&](double x) { return T(x) - dr.shaft_power(dr.p.Omega_0, 0) / x; }, lo, T.w_sync);
  // At rest, and after a torque step of +50 % M (the slower pump gives the motor less speed).
  for (const double dM : {0.0, 0.5 * dr.p.lin.M}) {
    INFO("ΔM = " << dM);
    const double w =
        root([&](double x) { return T(x) - dr.shaft_power(dr.Omega(x, w0), dM) / x; }, lo, T.w_sync);
    const auto run = ls::simulate(dr.p, e, false, 0.0, dM, 1e-3, 20000);
    REQUIRE(run.omega_e.size() == 20001);
    if (dM == 0) CHECK(run.omega_e.front() == Approx(w).epsilon(1e-9));
    CHECK(run.omega_e.back() == Approx(w).epsilon(1e-6));
    // The motor's speed follows the pump's: Ω = Ω_0·r.
    CHECK(run.omega.back() == Approx(dr.Omega(w, w0)).epsilon(1e-6));
    CHECK(run.first_stall < 0);
    CHECK(std::abs(run.engine_residual) < 1e-6);
  }
}

TEST_CASE("a diesel's droop governor settles on its governor line, as the hand balance says") {
  const drive dr(diesel());
  const auto e = ls::effects::thesis();
  const auto run = ls::simulate(dr.p, e, false, 0.0, 0.5 * dr.p.lin.M, 1e-3, 20000);
  const double lo = 2200 * rpm, hi = 2200 * rpm * 1.08;
  // The pumps' torque on the engine: the pump's shaft power over the engine's speed (the ratio
  // passes the power unchanged).
  const double w0 =
      root([&](double x) { return diesel_torque(x) - dr.shaft_power(dr.p.Omega_0, 0) / x; }, lo, hi);
  CHECK(run.omega_e.front() == Approx(w0).epsilon(1e-9));
  const double w =
      root([&](double x) { return diesel_torque(x) - dr.shaft_power(dr.Omega(x, w0), 0.5 * dr.p.lin.M) / x; },
           lo, hi);
  CHECK(run.omega_e.back() == Approx(w).epsilon(1e-6));
  CHECK(run.omega_e.back() < run.omega_e.front());  // it droops under the larger load
}

TEST_CASE("a diesel whose full-load curve cannot carry the load stalls; the anti-stall limiter holds it") {
  // A reactive torque of 16 M, more than the motor gives at P_set, holds the motor at rest: the pump's whole
  // flow passes the relief at P_set, and the pumps' torque on the engine is P_set·q_0·a/ω_0 at every speed
  // (the flow in proportion to the speed, q_0 = D_m·Ω_0/η_v at the operating point): more than the curve's
  // peak.
  const drive plain(diesel());
  const auto& L = plain.p.lin;
  const double dM = 16 * L.M, w0 = plain.r_e0();
  REQUIRE(L.M + dM > L.D_m * L.eta_m * plain.p.P_set);
  const double held_torque = plain.p.P_set * L.D_m * plain.p.Omega_0 / L.eta_v / w0;
  REQUIRE(held_torque > 42);
  const auto e = ls::effects::thesis();
  // (Slowly at first: 1.7 N·m short at 2200 rpm, on 0.4 kg·m2.)
  const auto stalled = ls::simulate(plain.p, e, false, 0.0, dM, 1e-3, 40000, {}, true);
  CHECK(stalled.first_stall > 0);
  CHECK(stalled.omega_e.back() < 1000 * rpm);

  // A limiter from 1700 rpm, the pump fully de-stroked at 1400 rpm: the engine settles on its
  // full-load curve where a·(the held torque) meets it, a = (ω − 1400 rpm)/300 rpm.
  const drive held(diesel("anti_stall_speed = \"1700 rpm\"\nanti_stall_band = \"300 rpm\"\n"));
  const auto run = ls::simulate(held.p, e, false, 0.0, dM, 1e-3, 20000, {}, true);
  CHECK(run.first_stall < 0);
  CHECK(run.first_anti_stall > 0);
  const auto a = [](double x) { return std::clamp((x - 1400 * rpm) / (300 * rpm), 0.0, 1.0); };
  const double w =
      root([&](double x) { return diesel_full(x) - held_torque * a(x); }, 1400 * rpm + 1e-9, 1700 * rpm);
  CHECK(run.omega_e.back() == Approx(w).epsilon(1e-5));
  CHECK(std::abs(run.engine_residual) < 1e-6);
}

TEST_CASE(
    "an overrunning load drives the induction motor above its synchronous speed; the shaft's energy "
    "balances") {
  const drive dr(electric);
  const auto e = ls::defaults();
  // Torque down to −1500 % M over 2 s (M is small beside the viscous B·Ω): the load drives the motor, the
  // pump motors its shaft.
  ls::input_profile in{{0.0, 2.0, 6.0}, {0.0, 0.0, 0.0}, {0.0, -15 * dr.p.lin.M, -15 * dr.p.lin.M}};
  const auto run = ls::simulate(dr.p, e, false, in, 1e-3, 6000);
  REQUIRE(run.T_e.size() == 6001);
  CHECK(run.omega_e.back() > 1500 * rpm);  // generating
  CHECK(run.T_e.back() < 0);
  CHECK(run.E_engine < run.E_engine_load + 1e-9 * std::abs(run.E_engine_load) + run.dE_engine_kinetic + 1);
  CHECK(std::abs(run.engine_residual) < 1e-6);
  CHECK(std::abs(run.energy_residual) < 1e-6);
  const auto s = dynamics::summarise_prime_mover(dr.p.prime_mover, run, true, 0.01);
  CHECK(s.omega_max >= run.omega_e.back());
  CHECK(s.omega_min <= run.omega_e.front());
  CHECK(s.droop_exceeded == (1 - s.omega_min / s.omega_0 > 0.01));
}

TEST_CASE("the case file's [prime_mover] rules are refused with the key, the value and the rule") {
  const std::string base = test::read_text(test::example("hst-design2.toml"));
  const auto refused = [&](const std::string& extra, const std::string& field, const std::string& rule) {
    INFO(extra);
    try {
      (void)parse_case(base + extra, "pm.toml");
      FAIL("accepted");
    } catch (const input_error& e) {
      const std::string what = e.what();
      CHECK_THAT(what, Catch::Contains(field));
      CHECK_THAT(what, Catch::Contains(rule));
    }
  };
  refused("[prime_mover]\nkind = \"electric\"\ninertia = \"0.1 kg*m2\"\n", "prime_mover.synchronous_speed",
          "needs it");
  refused(electric + "ratio = 0\n", "prime_mover.ratio", "");
  std::string fast = electric;
  fast.replace(fast.find("1460 rpm"), 8, "1500 rpm");
  refused(fast, "prime_mover.rated_speed", "below its synchronous speed");
  refused(electric + "droop = 0.05\n", "prime_mover.droop", "a key of the diesel engine");
  std::string slow = electric;  // a slip of 1/3 with T_b/T_r = 2.5: s_b = (2.5 + √5.25)/3 = 1.597
  slow.replace(slow.find("1460 rpm"), 8, "1000 rpm");
  refused(slow, "prime_mover.rated_speed", "breakdown slip is 1.597");
  std::string falling = diesel();
  falling.replace(falling.find("1500 rpm"), 8, "900 rpm");
  refused(falling, "prime_mover.torque_curve[1][0]", "rise from point to point");
  refused(diesel("anti_stall_speed = \"1700 rpm\"\n"), "prime_mover.anti_stall_band", "needs both");
  refused(diesel("anti_stall_speed = \"1700 rpm\"\nanti_stall_band = \"1800 rpm\"\n"),
          "prime_mover.anti_stall_band", "below the limiter's speed");
  refused("[prime_mover]\nkind = \"steam\"\ninertia = \"1 kg*m2\"\n", "prime_mover.kind", "steam");
}
