// The assembly of a case's results into the dossier's document, section by section, in the
// order the template names: title page with title block and contents, requirements, selected
// components and alternatives, pressure losses, the dynamic model, the transients, the findings
// and the appendix. A cylinder case has no dynamics or transients sections.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dynamics/model_state.hpp"
#include "dynamics/runs.hpp"
#include "report/document.hpp"
#include "report/template.hpp"
#include "review/review.hpp"

namespace hstcad::report {

/// The findings as the dossier lists them: one note a kind (code), errors first, then warnings,
/// then notes; the first finding of a kind in full, in the units of `U`, and the other subjects it
/// concerns. `where` (optional) adds a page reference to each.
std::vector<block> findings_blocks(const std::vector<review::finding>& findings,
                                   const units::display::unit_set& U,
                                   const std::function<std::string(const review::finding&)>& where = {});

/// Everything the dossier shows, computed by the stages before it.
struct dossier_input {
  const case_file* input = nullptr;
  const catalogue::library* lib = nullptr;
  const design::design* d = nullptr;
  const losses::loss_table* losses = nullptr;
  const std::vector<losses::loss_table>* sweep = nullptr;  ///< may be empty
  const std::vector<review::finding>* findings = nullptr;
  const dynamics::dynamics_result* dyn = nullptr;  ///< null for a case without dynamics
  std::string tool_version;
  std::string date;  ///< ISO date for the title block
  std::string case_sha256;
  std::vector<std::pair<std::string, std::string>> catalogue_sha256;  ///< (file, hash)
  std::string template_sha256;
};

document assemble(const dossier_input& in, const dossier_template& t);

/// A section whose first block is its title as a level-1 heading: the contents entry and the
/// heading of one title.
section titled_section(std::string id, const std::string& title);

/// A selected component as the dossier's tables, the comparison and the console summary all
/// describe it: rows of {label, value with its unit}, in display units.
struct component_description {
  std::string role;   ///< the selection role, as in design::candidates: "suction_pipe"
  std::string title;  ///< "Suction pipe"
  std::string id;     ///< the catalogue id
  std::vector<std::pair<std::string, std::string>> ratings;  ///< the catalogue entry's data
  std::vector<std::pair<std::string, std::string>> duty;     ///< what the design asks of it (§3.2)
};

/// The selected components in the order of §3.2 steps 1–8: the actuator, the pump, the pipes,
/// the valves and the filter, in the display units `U` (the comparison and the console: SI).
std::vector<component_description> component_descriptions(
    const design::design& d, const units::display::unit_set& U = units::display::si_units);

/// Whether a pressure plot draws its relief-setting lines: when its largest deviation reaches a
/// quarter of the smallest relief margin (P_set − P_0, in the plot's unit). Below that, the lines
/// would squeeze the traces into the bottom of the axes, and the caption gives the margin instead.
bool relief_in_view(const plot& p, double smallest_margin);

// Pieces the comparison (compare.hpp) assembles from too.

/// The display unit of a state: the speed in rad/s as the thesis plots it, the others in the
/// template's units.
units::display::display_unit state_unit(dynamics::model_state x, const units::display::unit_set& U);

/// The scenario names of a dynamics result, in the order of their first run.
std::vector<std::string> scenario_names(const dynamics::dynamics_result& r);

/// A stretch of a run's time axis [s]: the whole run by default, or a zoom on some of its periods.
struct time_window {
  double from = 0;                                      ///< [s]
  double to = std::numeric_limits<double>::infinity();  ///< [s]
  bool whole() const { return from <= 0 && !std::isfinite(to); }
};

/// State x of a trajectory as a series over time [s], each sample divided by `scale` (SI to display),
/// over the samples of `w` (from the last at or before w.from to the first at or after w.to),
/// through its min/max envelope.
series state_series(const dynamics::trajectory& tr, dynamics::model_state x, double scale, std::string label,
                    int colour, line_style style, double width_pt, time_window w = {});

/// Run `run`'s state k as a series of `p`, over `w`; beyond the run's first limit crossing (the
/// linear model no longer physical) it goes on thin and dotted, as a series of its own labelled
/// "…, beyond its limits", so that the plot's other curves keep their look.
void add_run_series(plot& p, const dynamics::run_result& run, dynamics::model_state x, double scale,
                    const std::string& label, int colour, line_style style, double width_pt,
                    time_window w = {});

/// The zoom on a scenario's runs where they last much longer than their oscillation (a slow pole
/// sets their length): a window of four periods 2π/|Im λ| of the slowest oscillating mode of the
/// two models, rounded up to 1, 2 or 5 × 10ᵏ s. It starts at 0, or, where the speed's first
/// overshooting peak comes later (a relief clip holds the oscillation back), one period before
/// that peak, rounded down to half windows. None where no mode oscillates or the longest of `runs`
/// is shorter than five windows (the whole run shows the periods).
std::optional<time_window> zoom_window(const dynamics::dynamics_result& r,
                                       const std::vector<const dynamics::run_result*>& runs);

/// The title page's "Input fingerprints (SHA-256)": the `cases` rows (name, hash), then every
/// catalogue and the --template of `in`.
kv_table fingerprints(std::vector<std::pair<std::string, std::string>> cases, const dossier_input& in);

/// One transfer function's Bode view: its title, the unit of its dB reference, the SI per display
/// unit of the gain, and the state it measures (0 speed, 1 pressure).
struct bode_view {
  const char* title;
  std::string gain_unit;
  double scale;
  int state;
};
/// ω_m/u, p_i/u and ω_m/m, in the order of dynamics::model_frequency::tfs, with the pressure and
/// the torque in the display units `U`.
std::array<bode_view, 3> bode_views(const units::display::unit_set& U = units::display::si_units);

/// One design's frequency response in a Bode plot: label prefix of its series ("" for a single
/// design, "A " in a comparison), palette colours, the divisor of its speeds (N to compare at the
/// load), and whether the ZOH response is drawn too (dotted).
struct bode_source {
  const dynamics::frequency_result* f = nullptr;
  std::string label;
  int colour_uncompensated = 0, colour_compensated = 1;
  double speed_scale = 1;
  bool discrete = true;
};

/// Magnitude and phase plots of every transfer function, the sources' curves in the same axes.
std::vector<figure> bode_figures(const std::vector<bode_source>& sources, const dossier_template& tpl,
                                 const std::string& svg_prefix,
                                 const units::display::unit_set& U = units::display::si_units);

/// The sign-off line under a title page's contents.
paragraph sign_off();

}  // namespace hstcad::report
