// Duty cycles (issue 23) against numbers the program does not compute: the steady following
// error of a ramp from the thesis's linear equations written out here, the energies of a cycle
// held at the operating point from the operating point's powers by hand, the time above a
// pressure from the symmetry of a linear response, a step shifted in time against the step run,
// the energy balance of a cycle with every effect, and the case file's rules for a cycle.
#include "dynamics/cycles.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/batch.hpp"
#include "casefile/case_file.hpp"
#include "drive.hpp"
#include "dynamics/large_signal.hpp"
#include "review/dynamics_review.hpp"
#include "review/review.hpp"
#include "support.hpp"
#include "thesis_linear.hpp"

using namespace hstcad;
namespace ls = hstcad::dynamics::large_signal;

namespace {

struct drive : test::designed_drive {
  ls::parameters p;
  explicit drive(const std::string& example, const std::string& extra = "") : designed_drive(example, extra) {
    const auto& L = *c.rot;
    const auto red = L.red.value_or(reductor{});
    p = ls::from_design(r.setup, d, L.M_fl / red.N + red.M_fr, c.rules.p_atm);
  }
};

}  // namespace

TEST_CASE("a slow ramp of the control current is followed with the lag G'(0)·a of the thesis's equations") {
  for (const char* ex : {"hst-design1.toml", "hst-design2.toml"}) {
    const drive dr(ex);
    for (const bool comp : {false, true}) {
      INFO(ex << (comp ? " compensated" : " uncompensated"));
      const test::thesis_linear lin(dr.p.lin, comp);
      // Long enough for every transient to decay to e^-12, a ramp of 5 % of U_m over it.
      const double t_end = std::ceil(12 / lin.slowest_rate());
      const double a = 0.05 * dr.r.setup.U_m / t_end;  // [A/s]
      ls::input_profile in{{0.0, t_end}, {0.0, a * t_end}, {0.0, 0.0}};
      const double T = 1e-3;
      const auto steps = static_cast<std::size_t>(std::llround(t_end / T));
      const auto run = ls::simulate(dr.p, ls::effects::thesis(), comp, in, T, steps);
      REQUIRE(run.omega.size() == steps + 1);
      CHECK(run.first_relief < 0);
      const double lag = run.omega.back() - run.omega.front() - lin.gain() * a * t_end;
      CHECK(lag == Approx(lin.gain_slope() * a).epsilon(0.01));
      CHECK(lin.gain_slope() < 0);  // a lag: the speed trails the ramp
    }
  }
}

TEST_CASE("a step at 1 s of a cycle gives the step run's response shifted by 1 s") {
  const drive dr("hst-design2.toml");
  const auto e = ls::defaults();
  const double T = 1e-3, du = 0.1 * dr.r.setup.U_m;
  const auto step = ls::simulate(dr.p, e, true, du, 0.0, T, 2000);
  ls::input_profile in{{0.0, 1.0, 1.0, 3.0}, {0.0, 0.0, du, du}, {0.0, 0.0, 0.0, 0.0}};
  const auto cyc = ls::simulate(dr.p, e, true, in, T, 3000);
  REQUIRE(cyc.omega.size() == 3001);
  double range = 0, worst = 0;
  for (std::size_t k = 0; k <= 2000; ++k) {
    range = std::max(range, std::abs(step.omega[k] - step.omega[0]));
    worst = std::max(worst, std::abs(cyc.omega[1000 + k] - step.omega[k]));
  }
  // Before the step the cycle stays at the operating state.
  CHECK(cyc.omega[999] == Approx(step.omega[0]).epsilon(1e-9));
  CHECK(worst < 1e-4 * range);
}

TEST_CASE("a cycle held at the operating point draws, gives and loses the operating point's powers") {
  // The thesis's setting: line B at zero, no Coulomb friction or charge circuit, so that the
  // operating point's powers follow from eq. 4.19–4.21 at rest by hand.
  const drive dr("hst-design2.toml");
  const auto& L = dr.p.lin;
  const double W = dr.p.Omega_0, t = 2.0;
  const double dp = (L.M + L.B * W) / (L.D_m * L.eta_m);  // eq. 4.19 at rest
  const double q = L.D_m * W / L.eta_v;                   // eq. 4.20 at rest
  dynamics::cycle_run c;
  c.profile = {{0.0, t}, {0.0, 0.0}, {0.0, 0.0}};
  c.duration = t;
  c.abs = ls::simulate(dr.p, ls::effects::thesis(), false, c.profile, 1e-3, 2000);
  const double K_t = dr.r.setup.K_t;  // the loss table's eq. 3.1
  REQUIRE(K_t > 0);
  dynamics::summarise(c, 0.5 * dp, false, K_t);
  const auto& E = c.energy;
  CHECK(E.lines_estimate == Approx(K_t * q * q * q * t).epsilon(1e-6));  // ΔP_t·Q_p over the cycle
  CHECK(E.prime_mover == Approx(dp * q * t).epsilon(1e-6));
  CHECK(E.supplied == Approx(dp * q * t).epsilon(1e-6));
  CHECK(E.regenerated == Approx(0).margin(1e-9));
  CHECK(E.load == Approx(L.M * W * t).epsilon(1e-6));
  CHECK(E.viscous == Approx(L.B * W * W * t).epsilon(1e-6));
  CHECK(E.motor == Approx(dp * q * t - (L.M + L.B * W) * W * t).epsilon(1e-6));
  CHECK(E.pump == Approx(0).margin(1e-9));
  REQUIRE(c.efficiency);
  CHECK(*c.efficiency == Approx(L.M * W / (dp * q)).epsilon(1e-6));
  CHECK(c.peak_pressure == Approx(dp).epsilon(1e-6));
  CHECK(c.rms_pressure == Approx(dp).epsilon(1e-6));
  CHECK(c.time_above == Approx(t).epsilon(1e-9));  // above the limit throughout
  CHECK(c.peak_power == Approx(dp * q).epsilon(1e-6));
  CHECK(std::abs(E.residual) < 1e-6);
}

TEST_CASE(
    "the time above a pressure of a torque pulse is the pulse's length by the symmetry of a linear drive") {
  // Up by ΔM at 1 s and down again at 3 s: the fall mirrors the rise about the midpoint of the two
  // steady pressures, so the pressure lies above that midpoint for the pulse's 2 s exactly
  // (to a sample), whatever the rise looks like.
  for (const char* ex : {"hst-design1.toml", "hst-design2.toml"}) {
    const drive dr(ex);
    const auto& L = dr.p.lin;
    const double dM = 0.2 * L.M;
    for (const bool comp : {false, true}) {
      INFO(ex << (comp ? " compensated" : " uncompensated"));
      // The pulse and the rest after it each long enough for the transients to decay to e^-12.
      const double len = std::ceil(12 / test::thesis_linear(L, comp).slowest_rate());
      const double T = 1e-3;
      dynamics::cycle_run c;
      c.profile = {{0.0, 1.0, 1.0, 1 + len, 1 + len, 1 + 2 * len}, {0, 0, 0, 0, 0, 0}, {0, 0, dM, dM, 0, 0}};
      c.abs = ls::simulate(dr.p, ls::effects::thesis(), comp, c.profile, T,
                           static_cast<std::size_t>(std::llround((1 + 2 * len) / T)));
      // The steady pressures before and under the pulse: the motor's torque balance (eq. 4.19 at
      // rest) sets them, with or without compensation; the speed follows the flow.
      const double dp0 = (L.M + L.B * c.abs.omega.front()) / (L.D_m * L.eta_m);
      const double dp1 =
          (L.M + dM + L.B * c.abs.omega[static_cast<std::size_t>(std::llround(len / T))]) / (L.D_m * L.eta_m);
      CHECK(c.abs.first_relief < 0);
      dynamics::summarise(c, (dp0 + dp1) / 2, false);
      CHECK(c.time_above == Approx(len).margin(2 * T));
    }
  }
}

TEST_CASE("a cycle on every effect closes its energy balance to 1e-6 and dissipates in every component") {
  const std::string cycle = R"(
[[dynamics.cycle]]
name = "hoist, stop, lower"
points = [["0 s", "0 %", "0 %"], ["1 s", "0 %", "0 %"], ["2 s", "-100 %", "0 %"], ["4 s", "-100 %", "0 %"],
          ["5 s", "-180 %", "0 %"], ["7 s", "-180 %", "0 %"], ["8 s", "-100 %", "0 %"], ["9 s", "-100 %", "0 %"]]
)";
  for (const char* ex : {"hst-design2.toml", "hst-design2-charged.toml"}) {
    INFO(ex);
    const drive dr(ex, cycle);
    REQUIRE(dr.r.cycles.size() == 2);
    for (const auto& c : dr.r.cycles) {
      INFO(to_string(c.model));
      REQUIRE(c.ran());
      const auto& E = c.energy;
      CHECK(std::abs(E.residual) < 1e-6);
      for (const double loss : {E.pump, E.motor, E.relief, E.charge, E.friction, E.viscous, E.supplied,
                                E.regenerated, E.load_out, E.load_in})
        CHECK(loss >= 0);
      // The balance's terms, summed here: what the prime mover gave went to the load, the losses
      // and the store.
      const double sum = E.load + E.pump + E.motor + E.relief + E.charge + E.friction + E.viscous + E.stored;
      CHECK(E.prime_mover == Approx(sum).epsilon(1e-6));
      CHECK(E.prime_mover == Approx(E.supplied - E.regenerated).epsilon(1e-9));
      CHECK(E.load == Approx(E.load_out - E.load_in).epsilon(1e-9).margin(1e-9 * E.load_out));
      // Lowering: the load drives the motor backwards, and its work on the drive is counted.
      CHECK(E.load_in > 0);
      CHECK(*std::min_element(c.abs.omega.begin(), c.abs.omega.end()) < 0);
    }
  }
}

TEST_CASE("a reactive torque larger than the drive holds stops the motor and never turns it back") {
  const std::string cycle = R"(
[[dynamics.cycle]]
name = "stall"
load = "reactive"
models = ["compensated"]
points = [["0 s", "0 %", "0 %"], ["0.5 s", "0 %", "0 %"], ["1.5 s", "0 %", "150 N*m"], ["4 s", "0 %", "150 N*m"]]
)";
  const drive dr("hst-design2.toml", cycle);
  REQUIRE(dr.r.cycles.size() == 1);
  const auto& c = dr.r.cycles.front();
  REQUIRE(c.ran());
  const auto& w = c.abs.omega;
  const double w_s = dr.r.large_signal.params.omega_smooth;
  CHECK(*std::min_element(w.begin(), w.end()) > -w_s);
  CHECK(std::abs(w.back()) < w_s);
  CHECK(c.abs.first_stopped > 0);
  CHECK(c.energy.load_in == Approx(0).margin(1e-9 * c.energy.load_out));  // a reactive load never drives
}

namespace {

std::string case_error(const std::string& extra) {
  return test::case_problems(test::read_text(test::example("hst-design2.toml")) + extra, "cyc.toml");
}

}  // namespace

TEST_CASE("a duty cycle's points are refused where they break a rule, naming the point") {
  const auto cycle = [](const std::string& body) {
    return "\n[[dynamics.cycle]]\nname = \"c\"\n" + body + "\n";
  };
  CHECK_THAT(case_error(cycle(R"(points = [["1 s", "0 %", "0 %"], ["2 s", "0 %", "0 %"]])")),
             Catch::Contains("dynamics.cycle[0].points[0]: 1 s: a duty cycle starts at 0 s"));
  CHECK_THAT(
      case_error(cycle(R"(points = [["0 s", "0 %", "0 %"], ["2 s", "0 %", "0 %"], ["1 s", "0 %", "0 %"]])")),
      Catch::Contains("dynamics.cycle[0].points[2]: 1 s: the times of a duty cycle never go back"));
  CHECK_THAT(
      case_error(cycle(
          R"(points = [["0 s", "0 %", "0 %"], ["1 s", "0 %", "0 %"], ["1 s", "5 %", "0 %"], ["1 s", "9 %", "0 %"]])")),
      Catch::Contains("at most two points share a time"));
  CHECK_THAT(case_error(cycle(R"(points = [["0 s", "0 %", "0 %"], ["2 s", "3 bar", "0 %"]])")),
             Catch::Contains("dynamics.cycle[0].points[1][1]: \"3 bar\": unit \"bar\" is a pressure"));
  CHECK_THAT(case_error(cycle(R"(points = [["0 s", "0 %"], ["2 s", "0 %", "0 %"]])")),
             Catch::Contains("dynamics.cycle[0].points[0]: expected a point [time, current, torque]"));
  CHECK_THAT(case_error(cycle("load = \"reactive\"\n" +
                              std::string(R"(points = [["0 s", "0 %", "0 %"], ["2 s", "0 %", "-5 %"]])"))),
             Catch::Contains("a reactive torque opposes the motion"));
  CHECK_THAT(case_error(cycle("")), Catch::Contains("either inline"));
  CHECK_THAT(case_error(cycle(R"(points = [["0 s", "0 %", "0 %"]])")),
             Catch::Contains("at least two points"));
  CHECK_THAT(case_error(cycle(R"(points = [["0 s", "0 %", "0 %"], ["4000 s", "0 %", "0 %"]])")),
             Catch::Contains("lies in (0, 3600 s]"));
  // Line and column of the offending point.
  CHECK_THAT(case_error(cycle(R"(points = [["1 s", "0 %", "0 %"], ["2 s", "0 %", "0 %"]])")),
             Catch::StartsWith("cyc.toml:"));
}

TEST_CASE("a duty cycle read from a CSV file is the same cycle as its points written inline") {
  const test::temp_dir tmp;
  const auto& dir = tmp.path;
  const std::string base = test::read_text(test::example("hst-design2.toml"));
  test::write(dir / "cycle.csv",
              "# a hoist cycle\ntime [s], current [mA], torque [%]\n0, 0, 0\n1.5, 0, 0\n2.5, -46.7, 20\n\n4, "
              "-46.7, 20\n");
  const auto from_file = parse_case(base + "\n[[dynamics.cycle]]\nname = \"c\"\nfile = \"cycle.csv\"\n",
                                    (dir / "case.toml").string());
  const auto inline_ = parse_case(base + R"(
[[dynamics.cycle]]
name = "c"
points = [["0 s", "0 A", "0 %"], ["1.5 s", "0 A", "0 %"], ["2.5 s", "-0.0467 A", "20 %"], ["4 s", "-46.7 mA", "20 %"]]
)",
                                  (dir / "case.toml").string());
  REQUIRE(from_file.dynamics.cycles.size() == 1);
  const auto& a = from_file.dynamics.cycles[0].points;
  const auto& b = inline_.dynamics.cycles[0].points;
  REQUIRE(a.size() == 4);
  REQUIRE(b.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(a[i].t == Approx(b[i].t));
    CHECK(a[i].current.percent == b[i].current.percent);
    CHECK(a[i].current.value == Approx(b[i].current.value));
    CHECK(a[i].torque.percent == b[i].torque.percent);
    CHECK(a[i].torque.value == Approx(b[i].torque.value));
  }
  CHECK(from_file.dynamics.cycles[0].file == "cycle.csv");
  // A bad row names the file, its line and the column.
  test::write(dir / "bad.csv", "time [s], current [%], torque [%]\n0, 0, 0\n1, x, 0\n");
  try {
    (void)parse_case(base + "\n[[dynamics.cycle]]\nname = \"c\"\nfile = \"bad.csv\"\n",
                     (dir / "case.toml").string());
    FAIL("a bad row was read");
  } catch (const input_error& e) {
    CHECK_THAT(e.problems().front().message(),
               Catch::Contains("bad.csv:3:1: duty cycle file, column 2: x: expected a number"));
  }
  test::write(dir / "head.csv", "t, current [%], torque [%]\n0, 0, 0\n1, 0, 0\n");
  try {
    (void)parse_case(base + "\n[[dynamics.cycle]]\nname = \"c\"\nfile = \"head.csv\"\n",
                     (dir / "case.toml").string());
    FAIL("a bad header was read");
  } catch (const input_error& e) {
    CHECK_THAT(e.problems().front().message(), Catch::Contains("expected the header \"time [unit]\""));
  }
}

TEST_CASE("a batch hashes a duty cycle's CSV file with the case, so that a changed cycle renders again") {
  const test::temp_dir tmp;
  const auto& dir = tmp.path;
  test::write(dir / "c.toml", test::read_text(test::example("hst-design2.toml")) +
                                  "\n[[dynamics.cycle]]\nname = \"c\"\nfile = \"cycle.csv\"\n");
  test::write(dir / "cycle.csv", "time [s], current [%], torque [%]\n0, 0, 0\n2, 10, 0\n");
  app::dossier_options o;
  o.catalogues = HSTCAD_CATALOGUES;
  o.templates_dir = HSTCAD_TEMPLATES;
  const std::string before = app::inputs_hash((dir / "c.toml").string(), o);
  CHECK(app::inputs_hash((dir / "c.toml").string(), o) == before);
  test::write(dir / "cycle.csv", "time [s], current [%], torque [%]\n0, 0, 0\n2, 20, 0\n");
  CHECK(app::inputs_hash((dir / "c.toml").string(), o) != before);
}

TEST_CASE("a duty cycle's findings name the cycle and its model, each under a title of its own") {
  const std::string cycle = R"(
[[dynamics.cycle]]
name = "pulse"
models = ["uncompensated"]
pressure_limit = "100 bar"
points = [["0 s", "0 %", "0 %"], ["1 s", "0 %", "0 %"], ["1 s", "50 %", "0 %"], ["3 s", "50 %", "0 %"]]
)";
  const drive dr("hst-design2.toml", cycle);
  const auto findings = review::review_dynamics(dr.r);
  std::vector<std::string> codes;
  for (const auto& f : findings)
    if (f.code.rfind("cycle-", 0) == 0) {
      codes.push_back(f.code);
      CHECK(f.subject == "cycle “pulse” (uncompensated)");
      CHECK_THAT(f.message, Catch::Contains("duty cycle “pulse” (uncompensated model)"));
    }
  // Above 100 bar from the start (the operating pressure is 179 bar), and the current's jump of
  // 50 % U_m accelerates the load through the relief valves (270 bar).
  CHECK(std::find(codes.begin(), codes.end(), "cycle-above-pressure-limit") != codes.end());
  CHECK(std::find(codes.begin(), codes.end(), "cycle-relief-energy") != codes.end());
  // Without the large-signal model no cycle runs, and each says so.
  const drive off("hst-design2.toml", cycle + "\n[dynamics.large_signal]\nenabled = false\n");
  REQUIRE(off.r.cycles.size() == 1);
  CHECK_FALSE(off.r.cycles[0].ran());
  bool not_run = false;
  for (const auto& f : review::review_dynamics(off.r)) not_run = not_run || f.code == "cycle-not-run";
  CHECK(not_run);
  for (const char* code :
       {"cycle-not-run", "cycle-beyond-rating", "cycle-above-pressure-limit", "cycle-relief-energy"})
    CHECK(review::title_of(code) != code);
}

TEST_CASE("a speed-commanded cycle follows its command through the PI loop, and needs one") {
  const std::string cycle = R"(
[[dynamics.cycle]]
name = "speed"
command = "speed"
models = ["compensated"]
points = [["0 s", "100 %", "0 %"], ["1 s", "100 %", "0 %"], ["2 s", "50 %", "0 %"], ["4 s", "50 %", "20 %"],
          ["14 s", "50 %", "20 %"]]
)";
  const drive dr("hst-design2.toml", cycle + "\n[dynamics.speed_control]\ncrossover = \"3 rad/s\"\n");
  REQUIRE(dr.r.cycles.size() == 1);
  const auto& c = dr.r.cycles[0];
  REQUIRE(c.ran());
  const double W = dr.r.large_signal.params.Omega_0;
  // From the operating point at 100 % down to half the speed, then the load rising by 20 % of M:
  // the integral holds the speed at the command, 10 s after the load's ramp, to 1e-4. (During the
  // ramp it trails by a constant error: a ramp of the load is to the PI loop what a step is to a
  // proportional one.)
  CHECK(c.abs.omega.back() == Approx(0.5 * W).epsilon(1e-4));
  CHECK(c.abs.omega.front() == Approx(W));
  CHECK(std::abs(c.energy.residual) < 1e-6);
  // Without a loop to follow it, the cycle says why it did not run.
  const drive none("hst-design2.toml", cycle);
  REQUIRE(none.r.cycles.size() == 1);
  CHECK_THAT(none.r.cycles[0].failure, Catch::Contains("needs [dynamics.speed_control]"));
}

TEST_CASE("a ramp of the load torque into an overrunning load closes its energy balance to 1e-6") {
  // The torque ramps from the design load to −300 % of M over 1 s: the load drives the motor
  // backwards. (Integrated with a differenced ∂f/∂t this closed only to 8.6e-6.)
  const std::string cycle = R"(
[[dynamics.cycle]]
name = "ramp"
points = [["0 s", "0 %", "0 %"], ["0.5 s", "0 %", "0 %"], ["1.5 s", "0 %", "-300 %"], ["5 s", "0 %", "-300 %"]]
)";
  for (const char* ex : {"hst-design1.toml", "hst-design2-charged.toml"}) {
    const drive dr(ex, cycle);
    for (const auto& c : dr.r.cycles) {
      INFO(ex << " " << to_string(c.model));
      REQUIRE(c.ran());
      CHECK(std::abs(c.energy.residual) < 1e-6);
      CHECK(c.energy.load_in > 0);
      for (const double loss : {c.energy.pump, c.energy.motor, c.energy.relief, c.energy.charge,
                                c.energy.friction, c.energy.viscous})
        CHECK(loss >= 0);
    }
  }
}

TEST_CASE(
    "a cycle from the operating point runs on the linear model too: the thesis's model's own response, its "
    "limits found") {
  // With the thesis's setting the large-signal model is eq. 4.19–4.21 itself: the linear run of a
  // cycle within the relief setting is the same response, to the integrator's tolerance and the
  // midpoint inputs' O(T²).
  const std::string cycle = R"(
[dynamics.large_signal]
setting = "thesis"

[[dynamics.cycle]]
name = "ramps"
points = [["0 s", "0 %", "0 %"], ["1 s", "10 %", "0 %"], ["3 s", "10 %", "0 %"], ["3 s", "10 %", "20 %"],
          ["5 s", "0 %", "0 %"], ["6 s", "0 %", "0 %"]]

[[dynamics.cycle]]
name = "beyond the range"
models = ["uncompensated"]
points = [["0 s", "0 %", "0 %"], ["4 s", "400 %", "0 %"]]

[[dynamics.cycle]]
name = "from rest"
start = "rest"
models = ["uncompensated"]
points = [["0 s", "0 %", "0 %"], ["1 s", "0 %", "0 %"]]
)";
  const drive dr("hst-design2.toml", cycle);
  const auto& s = dr.r.setup;
  for (const auto& c : dr.r.cycles) {
    INFO(c.name << " " << to_string(c.model));
    REQUIRE(c.ran());
    if (c.name == "from rest") {
      CHECK(!c.linear.ran());
      CHECK_THAT(c.linear.not_run, Catch::Contains("at rest"));
      continue;
    }
    REQUIRE(c.linear.ran());
    REQUIRE(c.linear.tr.w.size() == c.abs.omega.size());
    if (c.name == "ramps") {
      double range = 0;
      for (const double w : c.abs.omega) range = std::max(range, std::abs(w - c.abs.omega.front()));
      CHECK(c.linear.peak_speed_difference < 1e-4 * range);
      CHECK(c.linear.limits.empty());
      continue;
    }
    // 400 % of U_m over 4 s from U_0: the current leaves the pump's range where U_0 + Δu = U_max,
    // at t = 4 s·(U_max − U_0)/(4·U_m) by hand (to the sample).
    bool found = false;
    for (const auto& x : c.linear.limits)
      if (x.limit == dynamics::limit_kind::control_current_range) {
        found = true;
        CHECK(x.first_time == Approx(4 * (s.U_max - s.op.U_0) / (4 * s.U_m)).margin(s.T));
        CHECK(x.bound == s.U_max);
      }
    CHECK(found);
    const auto findings = review::review_dynamics(dr.r);
    CHECK(std::any_of(findings.begin(), findings.end(), [](const review::finding& f) {
      return f.code == "cycle-linear-limit-crossed" && f.subject.rfind("cycle “beyond the range”", 0) == 0;
    }));
  }
}

TEST_CASE("a speed-commanded cycle from the operating point runs on the linear model with the same PI loop") {
  const std::string cycle = R"(
[dynamics.speed_control]
crossover = "3 rad/s"

[[dynamics.cycle]]
name = "speed ramp"
command = "speed"
models = ["compensated"]        # design 2's uncompensated loop is not tuned at 3 rad/s
points = [["0 s", "100 %", "0 %"], ["1 s", "110 %", "0 %"], ["6 s", "110 %", "0 %"]]
)";
  const drive dr("hst-design2.toml", cycle);
  const double W = dr.r.setup.op.Omega_0;
  REQUIRE(dr.r.cycles.size() == 1);
  for (const auto& c : dr.r.cycles) {
    INFO(to_string(c.model));
    REQUIRE(c.ran());
    REQUIRE(c.linear.ran());
    // The integral action: both follow the command to +10 % of Ω_0, the linear loop exactly.
    CHECK(c.linear.tr.w.back() == Approx(0.1 * W).epsilon(1e-6));
    CHECK(c.abs.omega.back() - c.abs.omega.front() == Approx(0.1 * W).epsilon(1e-4));
    CHECK(std::abs(c.linear.peak_speed_difference) < 0.02 * 0.1 * W);
  }
}
