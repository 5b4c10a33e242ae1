// Dossier templates (templates/*.toml): paper, margins, fonts, title-block values, the sections
// and their order, plot sizes, PNG resolution and the unit system. The default template is read first; a user
// template only gives what it changes. Unknown keys and sections are errors, as in case files.
#pragma once

#include <string>
#include <vector>

#include "report/layout.hpp"
#include "units/display.hpp"

namespace hstcad::report {

struct title_block {
  std::string project, designer, checker, revision, date;
};

struct dossier_template {
  page_geometry page;
  styles style;
  title_block title;
  std::vector<std::string> sections;  ///< section ids in order
  double plot_height_mm = 62;
  double svg_w_mm = 170, svg_h_mm = 80;
  double png_dpi = 150;
  /// The units of the dossier's text, tables and plot axes ([units] system). The results files are
  /// SI whatever this is.
  units::display::unit_system units = units::display::unit_system::si;
  std::vector<std::string> files;        ///< the template files read, default first
  std::vector<std::string> file_sha256;  ///< lowercase hex SHA-256 of the text parsed of each of `files`
};

/// The section ids a template may name.
const std::vector<std::string>& known_sections();

/// Reads `default_path`, then `user_path` over it if not empty. Throws input_error listing every
/// problem (unknown key or section, a size without a unit, a paper that is not A4 or Letter).
dossier_template read_template(const std::string& default_path, const std::string& user_path = "");

/// Applies one template text over `t` (for tests).
void apply_template(const std::string& text, const std::string& path, dossier_template& t);

}  // namespace hstcad::report
