// Drawing of a laid-out dossier with Cairo and Pango: the whole document as PDF (vector text and
// plots, metadata, outline), one page as PNG, one figure as standalone SVG, and the Pango-backed
// text measurer the layout uses, so that the layout measures text exactly as it is drawn.
// Output is reproducible: the same input gives the same bytes (no clock, no addresses).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>

#include "report/document.hpp"
#include "report/layout.hpp"
#include "report/plot_layout.hpp"

namespace hstcad::render {

namespace detail {
class text_engine;
}

/// The layout's text measurer, backed by Pango on Cairo at a fixed 72 dpi with unhinted metrics
/// (widths scale linearly with the size and match what pdf(), png() and svg() draw). fontconfig
/// finds the families the fonts name; `font::monospace` selects the styles' mono family.
/// Throws std::runtime_error naming a font family fontconfig does not know (checked on first use
/// of each family; the constructor checks the families of `s`).
class pango_measurer : public report::text_measurer {
 public:
  explicit pango_measurer(const report::styles& s = {});
  ~pango_measurer() override;
  pango_measurer(const pango_measurer&) = delete;
  pango_measurer& operator=(const pango_measurer&) = delete;

  double width_mm(std::string_view text, const report::font& f) const override;
  double line_height_mm(const report::font& f) const override;

 private:
  std::unique_ptr<detail::text_engine> engine_;
  mutable std::unordered_map<std::string, double> cache_;  ///< not thread-safe: one measurer per thread
};

/// The document as PDF bytes: vector text and plots, one PDF page per page, the info dictionary
/// from `meta` (title, author, subject, keywords; creation and modification date = meta.date at
/// 00:00:00Z, or 1970-01-01 if meta.date is not an ISO date), Creator "hstcad <creator>" (a
/// `creator` already starting with "hstcad" is taken as is), and one outline entry per
/// `l.outline` item (nested by level, pointing at its page and y).
std::string pdf(const report::laid_out& l, const report::metadata& meta, const report::styles& s,
                const std::string& creator);

/// Page `page_index` (0-based) as PNG bytes at `dpi`: white background, antialiased, RGB.
/// Throws std::out_of_range for a page that does not exist, std::invalid_argument for dpi <= 0.
std::string png(const report::laid_out& l, std::size_t page_index, double dpi, const report::styles& s);

/// One figure's plot (without its caption) as a standalone SVG of w_mm × h_mm, laid out with
/// report::lay_out_plot in the frame {0, 0, w_mm, h_mm} and text metrics measured with `m`.
std::string svg(const report::figure& f, double w_mm, double h_mm, const report::styles& s,
                const report::text_measurer& m);

}  // namespace hstcad::render
