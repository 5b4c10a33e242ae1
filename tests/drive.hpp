// An example case designed and simulated in process, for the tests of the dynamics: the case
// file (with `extra` TOML appended: scenarios, a [dynamics.large_signal] table), its design from
// the bundled catalogues, the loss table and run_dynamics' result.
#pragma once

#include <string>

#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"
#include "design/select.hpp"
#include "dynamics/runs.hpp"
#include "losses/losses.hpp"
#include "support.hpp"

namespace hstcad::test {

struct designed_drive {
  case_file c;
  design::design d;
  losses::loss_table t;
  dynamics::dynamics_result r;
  explicit designed_drive(const std::string& example_name, const std::string& extra = "")
      : designed_drive(case_text{read_text(example(example_name)) + extra, example_name}) {}
  /// A case's whole text, named as its file.
  struct case_text {
    std::string text, name;
  };
  explicit designed_drive(const case_text& k) {
    c = parse_case(k.text, k.name);
    d = design::select(c, catalogue::load_library(HSTCAD_CATALOGUES));
    t = losses::tabulate(c, d, c.oil.nu);
    r = dynamics::run_dynamics(c, d, t);
  }
};

/// The problems parse_case finds in a case's text named `name`, one message a line; empty when it
/// reads.
inline std::string case_problems(const std::string& text, const std::string& name) {
  try {
    (void)parse_case(text, name);
  } catch (const input_error& e) {
    std::string all;
    for (const auto& p : e.problems()) all += p.message() + "\n";
    return all;
  }
  return "";
}

}  // namespace hstcad::test
