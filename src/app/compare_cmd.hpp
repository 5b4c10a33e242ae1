// `hstcad compare CASE_A CASE_B`: one dossier that sets two designs of the same task side by side
// (report/compare.hpp), written to OUT/<a>-vs-<b>/ as a whole, like a case's dossier.
#pragma once

#include <iosfwd>
#include <string>

#include "app/commands.hpp"

namespace hstcad::app {

struct compare_options {
  dossier_options common;  ///< catalogues, out, template, png_dpi, date_today, case_threads
  std::string case_a, case_b;
  std::string name;  ///< the folder under OUT; empty: "<a>-vs-<b>"
};

/// Computes both cases and renders the comparison: dossier.pdf, page-NN.png, figures/*.svg and
/// comparison.json. Nothing written.
dossier_files compute_comparison(const compare_options& o);

/// Computes and replaces OUT/<name>/ as a whole.
void run_compare(const compare_options& o, std::ostream& out);

}  // namespace hstcad::app
