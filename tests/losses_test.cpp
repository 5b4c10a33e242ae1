// Loss formulas (eq. 2.20–2.26, 3.1, 3.2) against hand calculations.
#include "losses/losses.hpp"

#include <catch2/catch.hpp>

using namespace hstcad;

namespace {
// Hand calculation, laminar: d = 20 mm, Q = 30 L/min, ν = 30 cSt, ρ = 870 kg/m3, L = 3 m,
// 1 T joint, 2 L joints, contraction 0.5:
//   A = π·0.02²/4 = 3.14159e-4 m2, v = 1.591549 m/s, Re = v·d/ν = 1061.033,
//   f = 64/Re = 0.0603186, K = (f·L/d + 0.1 + 2·1.3 + 0.5)·ρ/(2A²) = 5.398177e10 Pa·s2/m6,
//   Δp = K·Q² = 13495.44 Pa.
const line_layout laminar_line{true, 3.0, 1, 2};
}  // namespace

TEST_CASE("a laminar line's loss follows Darcy with f = 64/Re and the joint coefficients") {
  const auto it = losses::pipe_loss("x", "x", laminar_line, 0.02, 5e-4, 3e-5, 870, 0.5, 0, design_rules{});
  CHECK(it.v == Approx(1.591549).epsilon(1e-6));
  CHECK(it.Re == Approx(1061.033).epsilon(1e-6));
  CHECK(it.flow_regime == losses::regime::laminar);
  CHECK(it.f == Approx(0.0603186).epsilon(1e-5));
  CHECK(it.K_joints == Approx(2.7));
  CHECK(it.coefficient == Approx(5.398177e10).epsilon(1e-6));
  CHECK(it.dp == Approx(13495.44).epsilon(1e-6));
}

TEST_CASE("a turbulent line uses the Blasius-type factor 0.332·Re^-0.25 and the expansion loss") {
  // d = 10 mm, Q = 40 L/min, ν = 10 cSt, ρ = 870, L = 2 m, one L joint, expansion 1.0:
  //   v = 8.488264 m/s, Re = 8488.26, f = 0.332/8488.26^0.25 = 0.0345886,
  //   K = (f·200 + 1.3 + 1.0)·870/(2·(7.853982e-5)²) = 6.500298e11, Δp = 2.889022e5 Pa.
  const auto it =
      losses::pipe_loss("x", "x", {true, 2.0, 0, 1}, 0.01, 40e-3 / 60, 1e-5, 870, 0, 1.0, design_rules{});
  CHECK(it.flow_regime == losses::regime::turbulent);
  CHECK(it.Re == Approx(8488.26).epsilon(1e-6));
  CHECK(it.f == Approx(0.0345886).epsilon(1e-5));
  CHECK(it.coefficient == Approx(6.500298e11).epsilon(1e-6));
  CHECK(it.dp == Approx(2.889022e5).epsilon(1e-6));
}

TEST_CASE("the regime changes at the transition Reynolds number of the rules") {
  design_rules r;
  // Re = 4Q/(π d ν): with d = 20 mm and ν = 40 cSt, Re = 2500 at Q = 2500·π·0.02·4e-5/4 m3/s.
  const double Q_2500 = 2500 * 3.141592653589793 * 0.02 * 4e-5 / 4;
  CHECK(losses::pipe_loss("x", "x", laminar_line, 0.02, 0.999 * Q_2500, 4e-5, 870, 0, 0, r).flow_regime ==
        losses::regime::laminar);
  CHECK(losses::pipe_loss("x", "x", laminar_line, 0.02, 1.001 * Q_2500, 4e-5, 870, 0, 0, r).flow_regime ==
        losses::regime::turbulent);
  r.Re_transition = 2000;
  CHECK(losses::pipe_loss("x", "x", laminar_line, 0.02, 0.9 * Q_2500, 4e-5, 870, 0, 0, r).flow_regime ==
        losses::regime::turbulent);
}

TEST_CASE("a line without flow has no loss") {
  const auto it = losses::pipe_loss("x", "x", laminar_line, 0.02, 0.0, 3e-5, 870, 0.5, 1.0, design_rules{});
  CHECK(it.dp == 0.0);
  CHECK(it.coefficient == 0.0);
  CHECK(it.flow_regime == losses::regime::none);
}

TEST_CASE("the cubic fit of a valve path gives c1·Q + c2·Q² + c3·Q³") {
  const catalogue::cubic_fit fit{2.0, 3.0, 5.0};
  CHECK(fit(0.5) == Approx(2.0 * 0.5 + 3.0 * 0.25 + 5.0 * 0.125));
  CHECK(fit(0.0) == 0.0);
}
