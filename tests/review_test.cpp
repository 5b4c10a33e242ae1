// The design review's warnings, triggered where hand calculations put them.
#include "review/review.hpp"

#include <catch2/catch.hpp>
#include <string>

#include "catalogue/catalogue.hpp"
#include "design/select.hpp"
#include "losses/losses.hpp"

using namespace hstcad;

namespace {

struct run {
  case_file c;
  design::design d;
  losses::loss_table t;
  explicit run(const std::string& example) {
    c = read_case(std::string(HSTCAD_EXAMPLES) + "/" + example);
    d = design::select(c, catalogue::load_library(HSTCAD_CATALOGUES));
    t = losses::tabulate(c, d, c.oil.nu);
  }
  std::vector<review::finding> findings() const { return review::review(c, d, t); }
};

const review::finding* find(const std::vector<review::finding>& f, const std::string& code,
                            const std::string& subject = "") {
  for (const auto& x : f)
    if (x.code == code && (subject.empty() || x.subject.find(subject) != std::string::npos)) return &x;
  return nullptr;
}

}  // namespace

TEST_CASE("EX1's retract stroke returns more than the filter and the valve are rated for") {
  // Q_back = Q_p·A_p/A_ann = 77.6475/(1 − 0.7²) = 152.25 L/min > 150 (filter) and > 120 (NG10);
  // in the DN32 return line (35.1 mm) it runs at 2.62 m/s > 1.5 m/s.
  const run r("ex1-cylinder.toml");
  const auto f = r.findings();
  const auto* x = find(f, "retract-return-flow");
  REQUIRE(x);
  CHECK(x->level == review::severity::warning);
  CHECK_THAT(x->text(), Catch::Matchers::Contains("152 L/min"));
  CHECK_THAT(x->text(), Catch::Matchers::Contains("filter's 150 L/min"));
  CHECK_THAT(x->text(), Catch::Matchers::Contains("directional valve's 120 L/min"));
  CHECK_THAT(x->text(), Catch::Matchers::Contains("2.62 m/s"));
  // The delivery line runs at 3.772 m/s, 84 % of 4.5 m/s: not near the limit.
  CHECK_FALSE(find(f, "velocity-near-limit"));
  CHECK_FALSE(find(f, "inlet-pressure-low"));
}

TEST_CASE("a velocity above 90 percent of its limit is reported") {
  run r("ex1-cylinder.toml");
  r.c.rules.v_delivery_max = 4.0;  // 3.772 m/s is 94 % of 4.0
  const auto f = r.findings();
  const auto* x = find(f, "velocity-near-limit", "delivery");
  REQUIRE(x);
  CHECK_THAT(x->text(), Catch::Matchers::Contains("3.77 m/s, 94 % of its 4 m/s limit"));
}

TEST_CASE("a pump inlet below 0.8 bar absolute is a cavitation risk") {
  run r("ex1-cylinder.toml");
  r.c.h_tank = -5;  // p = 1 bar − 858.2·9.81·5 Pa − 0.08103 bar = 0.49802 bar
  r.t = losses::tabulate(r.c, r.d, r.c.oil.nu);
  const auto f = r.findings();
  const auto* x = find(f, "inlet-pressure-low");
  REQUIRE(x);
  CHECK_THAT(x->text(), Catch::Matchers::Contains("0.498 bar absolute"));
}

TEST_CASE("design 2's relief setting exceeds the rating of its DN25 return line") {
  // Closed circuit: the return main line is pressurised on reversal (§2.3.4). Relief setting
  // 1.1 × pump pressure ≈ 263.4 bar; the Schedule 40 DN25 line is rated 244 bar.
  const run r("hst-design2.toml");
  const auto f = r.findings();
  const auto* x = find(f, "relief-setting-over-rating", "return pipe");
  REQUIRE(x);
  CHECK_THAT(x->text(), Catch::Matchers::Contains("244 bar"));
  CHECK(r.t.relief_setting > 244e5);
}

TEST_CASE("a pump pressure above the rated system pressure is reported with the loss budget") {
  run r("hst-design2.toml");
  r.d.p_s = 239e5;  // load pressure 238.88 bar leaves 0.12 bar for 0.60 bar of losses
  const auto f = r.findings();
  const auto* x = find(f, "pump-pressure-over-system-pressure");
  REQUIRE(x);
  CHECK_THAT(x->text(), Catch::Matchers::Contains("exceeds the rated system pressure 239 bar"));
}
