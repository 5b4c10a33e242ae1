// The design review: the plain-sentence findings a checker looks for once the components are
// chosen and the losses are known — values near a limit, ratings the operating point exceeds,
// cavitation risk at the pump inlet, and what the thesis's static method does not cover (the
// retract stroke of a differential cylinder). The rules themselves were checked in selection;
// these are the warnings about how close the design sits to them.
#pragma once

#include <string>
#include <vector>

#include "losses/losses.hpp"

namespace hstcad::review {

enum class severity { info, warning };
std::string to_string(severity s);

struct finding {
  severity level = severity::info;
  std::string code;     ///< stable identifier, e.g. "velocity-near-limit"
  std::string subject;  ///< what it is about, e.g. "delivery pipe SCH40-DN20"
  std::string message;  ///< one sentence, with the numbers
};

/// Limits of the review, each a fraction of the limit it watches.
struct review_options {
  double near_limit = 0.9;     ///< a value above this share of its limit is "near" it [-]
  double p_inlet_min = 0.8e5;  ///< lowest safe absolute pressure at the pump inlet [Pa]
};

std::vector<finding> review(const case_file& c, const design::design& d, const losses::loss_table& t,
                            const review_options& o = {});

}  // namespace hstcad::review
