// `hstcad init cylinder|hst [FILE]`: a commented case file to start from, valid as written.
//
// `cylinder` is an open circuit with a differential cylinder (job EX1 of the thesis, §5.1);
// `hst` a closed-circuit hydrostatic transmission with a [dynamics] table and one step
// scenario (Table 5.1 design No. 1). Every key the kind of case needs is present with a
// working value and a comment; optional keys are shown commented out. Without FILE the text
// goes to stdout; an existing FILE is not overwritten unless --force.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace hstcad::app {

struct init_options {
  std::string kind;  ///< "cylinder" or "hst"
  std::string file;  ///< empty: stdout
  bool force = false;
};

/// The kinds `init` writes, in the order of the help text.
const std::vector<std::string>& init_kinds();

/// The starter case file of `kind`. Throws input_error naming the kind for an unknown one.
std::string starter_case(const std::string& kind);

/// `hstcad init`: writes starter_case(o.kind) to o.file (atomically), or to `out` without a
/// file. Throws input_error for an unknown kind or an existing file without --force, and
/// output_error if the file cannot be written.
void run_init(const init_options& o, std::ostream& out);

}  // namespace hstcad::app
