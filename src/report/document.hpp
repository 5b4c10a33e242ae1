// The dossier as data: a document of sections, each a list of blocks (headings, paragraphs,
// key–value tables, data tables, figures, notes), with the metadata a PDF carries. Nothing here
// knows about Cairo: the document is assembled from a case's results (assemble.hpp), laid out
// into pages by layout.hpp with an abstract text measurer, and drawn by src/render/.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hstcad::report {

/// A font as the template names it: a fontconfig family and a size in points.
struct font {
  std::string family = "DejaVu Sans";
  double size_pt = 9.5;
  bool bold = false;
  bool italic = false;
  bool monospace = false;  ///< use the template's monospace family instead of `family`
};

/// A heading; level 1 starts a section (and a new page), level 2 a subsection.
struct heading {
  int level = 1;
  std::string text;
};

/// Running text; may wrap over several lines. Plain UTF-8, no markup.
struct paragraph {
  std::string text;
  bool small = false;      ///< the template's small size (notes, captions)
  bool monospace = false;  ///< preformatted text (the case file in the appendix): no wrapping
};

/// A highlighted remark: a warning or an explanation, drawn boxed.
struct note {
  std::string text;
  bool warning = false;
};

/// Two columns: name and value (value may carry its unit, e.g. "96.84 bar").
struct kv_table {
  std::string title;
  std::vector<std::pair<std::string, std::string>> rows;
  bool mono_values = false;  ///< values in the monospace font (hashes, identifiers)
};

enum class align { left, right, decimal };

struct column {
  std::string header;  ///< e.g. "Δp"
  std::string unit;    ///< e.g. "bar"; shown under the header
  align how = align::left;
  double weight = 1;  ///< share of the table width, relative to the other columns
  /// The cells are labels that read badly broken ("LS uncompensated"): a table too wide for
  /// the page sets its font smaller (to 80 %, as for a word) before it breaks them.
  bool whole = false;
};

/// A table with a header row that is repeated when the table continues on the next page.
struct data_table {
  std::string title;
  std::vector<column> columns;
  std::vector<std::vector<std::string>> rows;
  std::vector<bool> emphasised;  ///< per row (e.g. the chosen candidate); empty means none
};

enum class line_style { solid, dashed, dotted, dash_dot };

/// One series of a plot, in the plot's display units (e.g. s and bar).
struct series {
  std::string label;
  std::vector<double> x, y;
  int color = 0;  ///< index into the renderer's palette
  line_style style = line_style::solid;
  double width_pt = 1.2;
};

/// A horizontal limit line (the relief setting), dashed, labelled.
struct limit_line {
  double y = 0;
  std::string label;
};

/// A marked point (a peak, a settling time), drawn as a small symbol with a short label.
struct marker {
  double x = 0, y = 0;
  std::string label;
  int color = 0;
};

/// A shaded stretch of the x axis (where a run has left the linear model's validity), drawn as a
/// light tint of `color` over the area's full height, with an optional short label.
struct span {
  double x0 = 0, x1 = 0;
  std::string label;
  int color = 0;
};

struct axis {
  std::string label;               ///< e.g. "time"
  std::string unit;                ///< e.g. "s"; ticks may add an engineering prefix to it
  std::optional<double> min, max;  ///< forced range; otherwise from the data
  bool log = false;  ///< logarithmic, ticked at decades (positive values only; others are dropped)
  /// A tick spacing of the quantity's own (20 dB, 45°) instead of the 1-2-5 choice; linear axes
  /// only. Where it would give more ticks than the axis has room for, a multiple of it is used.
  std::optional<double> step = std::nullopt;
};

struct plot {
  std::string title;
  axis x, y;
  std::vector<series> lines;
  std::vector<limit_line> limits;
  std::vector<marker> markers;
  std::vector<span> spans;
};

/// A figure: a plot with a caption, of a given height on the page (its width is the text width).
struct figure {
  plot p;
  std::string caption;
  double height_mm = 70;
  std::string svg_name;  ///< file stem for figures/<svg_name>.svg, unique in the document
};

/// Forces the next block onto a new page.
struct page_break {};

/// The list of sections with their page numbers, filled in by the layout.
struct contents {};

/// A page reference in a text block: page_ref("transients") or page_ref("scenario-2-speed")
/// prints the page of that section (by id) or figure (by svg_name), resolved by the layout.
inline constexpr std::string_view page_ref_open = "⟦", page_ref_close = "⟧";
inline std::string page_ref(const std::string& anchor) {
  return std::string(page_ref_open) + anchor + std::string(page_ref_close);
}

using block = std::variant<heading, paragraph, note, kv_table, data_table, figure, page_break, contents>;

struct section {
  std::string id;     ///< template section name, e.g. "losses"
  std::string title;  ///< shown in the contents and the PDF outline
  std::vector<block> blocks;
};

/// What the PDF's info dictionary and the page header/footer carry.
struct metadata {
  std::string title, author, subject, keywords;
  std::string case_name, revision;
  std::string date;  ///< ISO date, reproducible: from the case, SOURCE_DATE_EPOCH or the inputs
  std::string kind = "design dossier";  ///< named in every page's footer: "hstcad <kind> · <date>"
};

struct document {
  metadata meta;
  std::vector<section> sections;
};

}  // namespace hstcad::report
