// Every large-signal run ends in bounded time (issue 25): the integrator's step budget, its
// minimum step and its wall-time budget stop a run that crawls, the run is reported as not
// completed and the case goes on; a fuzz of [dynamics.large_signal] within its documented ranges,
// with large random steps, finishes every run within the stated budget. (The ranges' floors are
// checked with the table's other refusals in large_signal_runs_test.)
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <random>
#include <string>

#include "drive.hpp"
#include "dynamics/large_signal.hpp"
#include "dynamics/large_signal_runs.hpp"
#include "review/dynamics_review.hpp"

using namespace hstcad;
using hstcad::test::designed_drive;

namespace {

bool has_finding(const dynamics::dynamics_result& r, const std::string& code) {
  const auto f = review::review_dynamics(r);
  return std::any_of(f.begin(), f.end(), [&](const auto& x) { return x.code == code; });
}

// One current step of +50 % on both models, 1 s: 1001 samples a run.
const std::string one_step =
    "\n[[dynamics.scenario]]\nname = \"u +50\"\ncurrent = \"50 %\"\nduration = \"1 s\"\n";

}  // namespace

TEST_CASE("the default step budget is 10 000 steps and 2 a sample") {
  CHECK(dynamics::large_signal::step_budget(0) == 10000);
  CHECK(dynamics::large_signal::step_budget(1001) == 12002);
  CHECK(dynamics::large_signal::step_budget(2'000'000) == 4'010'000);
}

TEST_CASE("a run that reaches its step budget stops with a failure that says so, and the case goes on") {
  designed_drive dr("hst-design1.toml", one_step);
  auto& r = dr.r;
  REQUIRE(r.large_signal.runs.size() == 2);
  // With the default budget both runs complete, each in far fewer steps than its samples.
  for (const auto& run : r.large_signal.runs) {
    INFO(run.model << ": " << run.failure);
    REQUIRE(run.ran());
    CHECK(run.abs.steps > 0);
    CHECK(run.abs.steps < 1001);
    CHECK(run.abs.shortest_step > 0);
  }
  const std::size_t needed = std::min(r.large_signal.runs[0].abs.steps, r.large_signal.runs[1].abs.steps);
  // A budget below what either run needs: each stops, at the budget, and names it.
  dynamics::large_signal::solver_options tight = r.large_signal.solver;
  tight.max_steps = needed / 2;
  dynamics::run_large_signal(r, &tight, 1);
  for (const auto& run : r.large_signal.runs) {
    INFO(run.failure);
    CHECK_FALSE(run.ran());
    CHECK_THAT(run.failure,
               Catch::Matchers::Contains(fmt::format("step budget of {} steps ran out", needed / 2)));
    CHECK_THAT(run.failure, Catch::Matchers::Contains("of 1 s, after"));
    CHECK_THAT(run.failure, Catch::Matchers::Contains("too stiff"));
  }
  CHECK(has_finding(r, "large-signal-run-failed"));
  // A minimum step above the steps the stepper takes: it stops at its first step.
  dynamics::large_signal::solver_options coarse = r.large_signal.solver;
  coarse.min_step = 10.0;
  dynamics::run_large_signal(r, &coarse, 1);
  for (const auto& run : r.large_signal.runs) {
    INFO(run.failure);
    CHECK_FALSE(run.ran());
    CHECK_THAT(run.failure, Catch::Matchers::Contains("below its minimum 10 s"));
  }
}

TEST_CASE("a run that takes longer than its wall-time budget stops and says so") {
  // Design 2's +50 % step opens the relief valve for most of its 10 s: over 16 steps a run.
  designed_drive dr("hst-design2.toml",
                    "\n[[dynamics.scenario]]\nname = \"u +50\"\ncurrent = \"50 %\"\nduration = \"10 s\"\n"
                    "models = [\"uncompensated\"]\n");
  auto& r = dr.r;
  REQUIRE(r.large_signal.runs.size() == 1);
  REQUIRE(r.large_signal.runs[0].ran());
  REQUIRE(r.large_signal.runs[0].abs.steps > 16);
  dynamics::large_signal::solver_options none = r.large_signal.solver;
  none.max_seconds = 0;
  dynamics::run_large_signal(r, &none, 1);
  const auto& run = r.large_signal.runs[0];
  INFO(run.failure);
  CHECK_FALSE(run.ran());
  CHECK_THAT(run.failure, Catch::Matchers::Contains("wall-time budget of 0 s ran out"));
  CHECK_THAT(run.failure, Catch::Matchers::Contains("after 16 steps"));
}

TEST_CASE(
    "a fuzz of [dynamics.large_signal] within its ranges, with large steps, ends every run within its "
    "budget") {
  // Seed and count stated (issue 25): 12 cases of design 1, each with every parameter drawn
  // log-uniformly over its documented range (the floors included) and two random large steps on
  // both models, 1 s each. Every run either completes within its step budget or stops at a
  // limit of the budget; no run takes more than its 60 s of wall time.
  std::mt19937_64 rng(20261220);
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const auto log_uniform = [&](double lo, double hi) {
    return std::exp(uniform(std::log(lo), std::log(hi)));
  };
  const auto coin = [&] { return uniform(0, 1) < 0.5 ? "true" : "false"; };
  const std::string base = test::read_text(test::example("hst-design1.toml"));
  int completed = 0, stopped = 0;
  for (int k = 0; k < 12; ++k) {
    std::string extra = "\n[dynamics.large_signal]\n";
    extra += fmt::format("relief_override = \"{:.6g} bar\"\n", log_uniform(0.1, 1000));
    extra += fmt::format("check_full_flow_pressure = \"{:.6g} bar\"\n", log_uniform(0.01, 100));
    extra += fmt::format("friction_smoothing_speed = \"{:.6g} rpm\"\n", log_uniform(0.01, 1000));
    extra += fmt::format("line_b_volume = \"{:.6g} L\"\n", log_uniform(1e-3, 1e4));
    extra += fmt::format("relief_time_constant = \"{:.6g} s\"\n",
                         uniform(0, 1) < 0.5 ? 0.0 : log_uniform(1e-4, 1));
    extra += fmt::format("charge_pressure = \"{:.6g} bar\"\n", uniform(1, 100));
    extra += fmt::format("check_cracking_pressure = \"{:.6g} bar\"\n", uniform(0, 20));
    extra += fmt::format("relative_tolerance = {:.6g}\n", log_uniform(1e-10, 1e-3));
    extra += fmt::format("absolute_tolerance = {:.6g}\n", log_uniform(1e-12, 1e-3));
    extra += fmt::format("coulomb_friction = {}\ncavitation = {}\nservo_rate_limit = {}\n", coin(), coin(),
                         coin());
    for (int s = 0; s < 2; ++s)
      extra += fmt::format(
          "\n[[dynamics.scenario]]\nname = \"s{}\"\ncurrent = \"{:.4g} %\"\ntorque = \"{:.4g} %\"\n"
          "duration = \"1 s\"\n",
          s, uniform(-300, 1000), uniform(-300, 300));
    INFO("case " << k << ":" << extra);
    const auto started = std::chrono::steady_clock::now();
    designed_drive dr(designed_drive::case_text{base + extra, "hst-design1.toml"});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const auto& ls = dr.r.large_signal;
    REQUIRE(ls.not_run.empty());
    REQUIRE(ls.runs.size() == 4);
    for (const auto& run : ls.runs) {
      INFO(run.name << " " << run.model << ": " << run.failure);
      if (run.ran()) {
        ++completed;
        CHECK(run.abs.steps <= dynamics::large_signal::step_budget(1001));
      } else {
        ++stopped;
        // Stopped by the budget, or refused before integrating (an operating point the pump
        // cannot hold): never an exception of the integrator's own.
        const bool budget = run.failure.find("budget") != std::string::npos ||
                            run.failure.find("below its minimum") != std::string::npos;
        CHECK((budget || run.failure.find("operating") != std::string::npos));
      }
    }
    // Four runs, each within its 60 s: the case within four times that, the design included.
    CHECK(seconds < 4 * 60 + 10);
  }
  INFO(completed << " runs completed, " << stopped << " stopped");
  CHECK(completed > 0);
}
