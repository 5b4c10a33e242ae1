#include "report/layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace hstcad::report {

namespace {

/// Byte length of the UTF-8 sequence starting with `c`.
std::size_t utf8_len(unsigned char c) {
  if (c < 0x80) return 1;
  if ((c >> 5) == 0x6) return 2;
  if ((c >> 4) == 0xE) return 3;
  if ((c >> 3) == 0x1E) return 4;
  return 1;
}

/// Breaks one word that is wider than `w` into pieces that fit (at code point boundaries).
void break_word(std::string_view word, const font& f, double w, const text_measurer& m,
                std::vector<std::string>& out) {
  std::string piece;
  for (std::size_t i = 0; i < word.size();) {
    const std::size_t n = std::min(utf8_len(static_cast<unsigned char>(word[i])), word.size() - i);
    std::string next = piece + std::string(word.substr(i, n));
    if (!piece.empty() && m.width_mm(next, f) > w) {
      out.push_back(piece);
      piece = std::string(word.substr(i, n));
    } else {
      piece = std::move(next);
    }
    i += n;
  }
  out.push_back(piece);
}

}  // namespace

std::vector<std::string> wrap(std::string_view text, const font& f, double width_mm, const text_measurer& m) {
  // A column sized to its longest word must hold that word: allow for rounding in the sums.
  width_mm += 1e-6;
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t nl = text.find('\n', start);
    const std::string_view para =
        text.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start);
    if (f.monospace) {
      // Preformatted: never wrapped at spaces, but a line wider than the page is broken where it
      // must be, so that it does not run off the page (a long comment in the case file).
      if (para.empty() || m.width_mm(para, f) <= width_mm) {
        out.emplace_back(para);
      } else {
        std::vector<std::string> pieces;
        break_word(para, f, width_mm, m, pieces);
        for (auto& piece : pieces) out.push_back(std::move(piece));
      }
    } else {
      std::string line;
      std::size_t i = 0;
      bool any = false;
      while (i < para.size()) {
        while (i < para.size() && para[i] == ' ') ++i;
        if (i >= para.size()) break;
        std::size_t j = para.find(' ', i);
        if (j == std::string_view::npos) j = para.size();
        const std::string_view word = para.substr(i, j - i);
        const std::string candidate = line.empty() ? std::string(word) : line + " " + std::string(word);
        if (m.width_mm(candidate, f) <= width_mm) {
          line = candidate;
        } else {
          if (!line.empty()) out.push_back(line);
          line.clear();
          if (m.width_mm(word, f) <= width_mm) {
            line = std::string(word);
          } else {
            std::vector<std::string> pieces;
            break_word(word, f, width_mm, m, pieces);
            for (std::size_t k = 0; k + 1 < pieces.size(); ++k) out.push_back(pieces[k]);
            line = pieces.back();
          }
        }
        any = true;
        i = j;
      }
      if (!line.empty() || !any) out.push_back(line);
    }
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  return out;
}

std::string_view fractional_part(std::string_view t) {
  // A number: optional sign, digits, optional point and digits, optional exponent or unit suffix.
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
  const std::size_t digits = i;
  while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i;
  if (i == digits) return {};
  return t.substr(i);  // ".50", ".5e-3", "" or a suffix such as " %"
}

/// Whether a cell reads as a number for decimal alignment: a digit first, after an optional sign.
bool is_number_cell(std::string_view text) {
  return !text.empty() && (std::isdigit(static_cast<unsigned char>(text[0])) ||
                           ((text[0] == '-' || text[0] == '+') && text.size() > 1 &&
                            std::isdigit(static_cast<unsigned char>(text[1]))));
}

double aligned_x(std::string_view text, align a, double w, double pad, double frac_w, const font& f,
                 const text_measurer& m) {
  switch (a) {
    case align::left:
      return pad;
    case align::right:
      return w - pad - m.width_mm(text, f);
    case align::decimal: {
      const std::string_view frac = fractional_part(text);
      if (!is_number_cell(text)) return w - pad - m.width_mm(text, f);
      const std::string_view int_part = text.substr(0, text.size() - frac.size());
      return w - pad - frac_w - m.width_mm(int_part, f);
    }
  }
  return pad;
}

plot_text_metrics plot_metrics(const plot& p, const styles& s, const text_measurer& m, const box& frame) {
  plot_text_metrics tm;
  tm.text_h = m.line_height_mm(s.small);
  tm.legend_entry_h = tm.text_h * 1.15;
  font bold = s.small;
  bold.bold = true;
  tm.title_h = m.line_height_mm(bold);
  tm.width = [&m, &s](std::string_view text, bool in_bold) {
    font f = s.small;
    f.bold = in_bold;
    return m.width_mm(text, f);
  };
  double w = 0;
  bool any = false;
  for (const auto& sr : p.lines) {
    if (sr.label.empty()) continue;
    any = true;
    w = std::max(w, m.width_mm(sr.label, s.small));
  }
  tm.legend_w = any ? w + legend_swatch_mm + 2 * legend_pad_mm + legend_gap_mm : 0;
  for (const auto& mk : p.markers) tm.marker_label_w.push_back(m.width_mm(mk.label, s.small));
  for (const auto& l : p.limits) tm.limit_label_w.push_back(m.width_mm(l.label, s.small));
  for (const auto& sp : p.spans) tm.span_label_w.push_back(m.width_mm(sp.label, s.small));
  const auto widest = [&](const plot_geometry& g) {
    double r = 0;
    for (const auto& l : g.map.y.labels) r = std::max(r, m.width_mm(l, s.small));
    return r;
  };
  tm.tick_label_w = m.width_mm("-0.000", s.small);
  const double w1 = widest(lay_out_plot(p, frame, tm));
  tm.tick_label_w = w1;
  const double w2 = widest(lay_out_plot(p, frame, tm));
  tm.tick_label_w = std::max(w1, w2);
  return tm;
}

namespace {

/// The state of the page being filled.
class pager {
 public:
  pager(const page_geometry& g, const styles& s, const text_measurer& m, laid_out& out)
      : g_(g), s_(s), m_(m), out_(out) {}

  void new_page(const std::string& section) {
    out_.pages.push_back({static_cast<int>(out_.pages.size()) + 1, section, {}});
    y_ = g_.margin_top;
  }
  page& cur() { return out_.pages.back(); }
  double y() const { return y_; }
  double left() const { return g_.margin_left; }
  double width() const { return g_.text_w(); }
  double bottom() const { return g_.margin_top + g_.text_h(); }
  double room() const { return bottom() - y_; }
  double body_h() const { return g_.text_h(); }
  bool at_top() const { return y_ <= g_.margin_top + 1e-9; }
  void advance(double dy) { y_ += dy; }
  /// Starts a new page unless `h` fits (or the page is still empty).
  void need(double h, const std::string& section) {
    if (h > room() && !at_top()) new_page(section);
  }
  void text(double x, double y, double w, std::string t, const font& f) {
    cur().items.push_back(placed_text{x, y, w, std::move(t), f});
  }
  const text_measurer& m() const { return m_; }
  const styles& s() const { return s_; }

  /// Where the layout stands: enough to undo every block laid after it (blocks only append items
  /// to the last page, start new pages and add outline entries).
  struct mark {
    std::size_t pages = 0, items = 0, outline = 0;
    double y = 0;
  };
  mark here() const {
    return {out_.pages.size(), out_.pages.empty() ? 0 : out_.pages.back().items.size(), out_.outline.size(),
            y_};
  }
  void undo_to(const mark& k) {
    out_.pages.resize(k.pages);
    if (!out_.pages.empty()) out_.pages.back().items.resize(k.items);
    out_.outline.resize(k.outline);
    y_ = k.y;
  }
  std::size_t page_count() const { return out_.pages.size(); }
  std::size_t items_on_page(std::size_t page) const { return out_.pages[page].items.size(); }

 private:
  const page_geometry& g_;
  const styles& s_;
  const text_measurer& m_;
  laid_out& out_;
  double y_ = 0;
};

struct contents_slot {
  int page = 0;  ///< 1-based
  double y = 0;
};

void lay_paragraph(pager& P, const std::string& id, const std::string& text, const font& f) {
  const double lh = P.m().line_height_mm(f);
  for (const auto& line : wrap(text, f, P.width(), P.m())) {
    P.need(lh, id);
    P.text(P.left(), P.y(), P.width(), line, f);
    P.advance(lh);
  }
}

void lay_note(pager& P, const std::string& id, const note& n) {
  const font& f = P.s().small;
  const double pad = 1.8, lh = P.m().line_height_mm(f);
  const auto lines = wrap(n.text, f, P.width() - 2 * pad - 1.2, P.m());
  const double h = static_cast<double>(lines.size()) * lh + 2 * pad;
  P.need(std::min(h, P.room() + 1), id);
  const double top = P.y();
  P.cur().items.push_back(placed_rect{P.left(), top, P.width(), h, n.warning ? 0.90 : 0.95, 0.4});
  if (n.warning) P.cur().items.push_back(placed_rect{P.left(), top, 1.2, h, 0.35, 0});
  double y = top + pad;
  for (const auto& l : lines) {
    P.text(P.left() + pad + 1.2, y, P.width() - 2 * pad - 1.2, l, f);
    y += lh;
  }
  P.advance(h);
}

/// The rows before which a table breaks onto a new page, for rows of heights `row_h` [mm] with
/// `room` left on the first page, pages of body height `body_h` and `repeat_h` repeated at the
/// top of each continuation (title and header). A last page that would hold only a few rows
/// (under 30 % of the body) takes more rows from the page before it, as long as that page
/// keeps two, or the whole table moves when it fits on the new page: a continuation is never a
/// near-empty page. A break before row 0 means the table starts on a new page.
std::vector<std::size_t> plan_breaks(const std::vector<double>& row_h, double room, double body_h,
                                     double repeat_h) {
  std::vector<std::size_t> breaks;
  const double page_room = body_h - repeat_h;
  for (std::size_t r = 0; r < row_h.size(); ++r) {
    if (row_h[r] > room && !(r == 0 && breaks.empty() && room >= page_room)) {
      breaks.push_back(r);
      room = page_room;
    }
    room -= row_h[r];
  }
  if (!breaks.empty()) {
    const std::size_t last = breaks.back();
    const std::size_t page_start = breaks.size() > 1 ? breaks[breaks.size() - 2] : 0;
    double rest = 0;
    for (std::size_t r = last; r < row_h.size(); ++r) rest += row_h[r];
    // A table that fits on one page may move whole; otherwise the page before keeps two rows.
    const std::size_t lowest =
        breaks.size() == 1 && rest + (last > 0 ? row_h[0] : 0) <= page_room ? 0 : page_start + 2;
    std::size_t b = last;
    const double want = 0.3 * body_h - repeat_h;
    while (rest < want && b > lowest && rest + row_h[b - 1] <= page_room) rest += row_h[--b];
    breaks.back() = b;
  }
  return breaks;
}

/// The font of a table cell: bold in an emphasised row.
font cell_font(const data_table& t, std::size_t row, const styles& s) {
  font f = s.table;
  f.bold = row < t.emphasised.size() && t.emphasised[row];
  return f;
}

/// Column widths: natural widths, then scaled to the text width by the columns' weights.
/// `min_sum`, when not null, receives the width the columns need without breaking a word.
/// The width the cells of a decimal-aligned column take once their points line up: the widest
/// integer part plus the widest fractional part (a cell "5234" and a cell "77.1" need "5234.1"),
/// or the widest cell that is not a number [mm].
double decimal_column_width(const data_table& t, std::size_t c, const styles& s, const text_measurer& m) {
  double int_w = 0, frac_w = 0, other = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (c >= t.rows[r].size()) continue;
    const std::string_view text = t.rows[r][c];
    const font f = cell_font(t, r, s);
    const std::string_view frac = fractional_part(text);
    if (is_number_cell(text)) {
      int_w = std::max(int_w, m.width_mm(text.substr(0, text.size() - frac.size()), f));
      frac_w = std::max(frac_w, m.width_mm(frac, f));
    } else {
      other = std::max(other, m.width_mm(text, f));
    }
  }
  return std::max(int_w + frac_w, other);
}

std::vector<double> column_widths(const data_table& t, const styles& s, const text_measurer& m, double total,
                                  double* min_sum_out = nullptr) {
  const std::size_t n = t.columns.size();
  std::vector<double> nat(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) {
    nat[c] =
        std::max(m.width_mm(t.columns[c].header, s.table_header), m.width_mm(t.columns[c].unit, s.small));
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      if (c < t.rows[r].size()) nat[c] = std::max(nat[c], m.width_mm(t.rows[r][c], cell_font(t, r, s)));
    if (t.columns[c].how == align::decimal) nat[c] = std::max(nat[c], decimal_column_width(t, c, s, m));
    nat[c] += 2 * s.cell_pad_mm;
  }
  double sum = 0, wsum = 0;
  for (std::size_t c = 0; c < n; ++c) {
    sum += nat[c];
    wsum += t.columns[c].weight;
  }
  std::vector<double> w = nat;
  if (sum <= total) {
    // Share the spare width by weight.
    for (std::size_t c = 0; c < n; ++c) w[c] += (total - sum) * t.columns[c].weight / wsum;
  } else {
    // Too wide: each column keeps at least its longest word (numbers are never broken), and the
    // rest of the width is shared by what each column would still like to have.
    const auto longest_word = [&](std::string_view text, const font& f) {
      double longest = 0;
      for (std::size_t a = 0; a <= text.size();) {
        std::size_t b = text.find(' ', a);
        if (b == std::string_view::npos) b = text.size();
        longest = std::max(longest, m.width_mm(text.substr(a, b - a), f));
        a = b + 1;
      }
      return longest;
    };
    std::vector<double> min_w(n);
    double min_sum = 0;
    for (std::size_t c = 0; c < n; ++c) {
      double need =
          std::max(longest_word(t.columns[c].header, s.table_header),
                   m.width_mm(t.columns[c].unit.empty() ? "" : "[" + t.columns[c].unit + "]", s.small));
      for (std::size_t r = 0; r < t.rows.size(); ++r) {
        if (c >= t.rows[r].size()) continue;
        const font f = cell_font(t, r, s);
        need = std::max(need, t.columns[c].how == align::left && !t.columns[c].whole
                                  ? longest_word(t.rows[r][c], f)
                                  : m.width_mm(t.rows[r][c], f));
      }
      if (t.columns[c].how == align::decimal) need = std::max(need, decimal_column_width(t, c, s, m));
      min_w[c] = std::min(nat[c], need + 2 * s.cell_pad_mm);
      min_sum += min_w[c];
    }
    if (min_sum_out) *min_sum_out = min_sum;
    if (min_sum >= total) {
      for (std::size_t c = 0; c < n; ++c) w[c] = min_w[c] * total / min_sum;
    } else {
      const double spare = total - min_sum, extra_sum = sum - min_sum;
      for (std::size_t c = 0; c < n; ++c)
        w[c] = min_w[c] + (extra_sum > 0 ? spare * (nat[c] - min_w[c]) / extra_sum : 0);
    }
  }
  return w;
}

/// The font of a data table's title: the header's, half a point larger, bold.
font table_title_font(const styles& s) {
  return font{s.table_header.family, s.table_header.size_pt + 0.5, true};
}

/// The height of a table's title line: at least its own font's, as a small heading2 font would
/// put the header (or the rows) over it.
double table_title_h(const styles& s, const text_measurer& m) {
  return std::max(m.line_height_mm(s.h2) * 0.9, m.line_height_mm(table_title_font(s)));
}

/// The column widths of `t` across the text width. A table whose words cannot all stay whole at
/// the template's size is set a little smaller (down to 80 %, in `s`) rather than breaking its
/// words or numbers.
std::vector<double> fit_columns(const pager& P, const data_table& t, styles& s) {
  const auto& m = P.m();
  const std::size_t n = t.columns.size();
  double min_sum = 0;
  auto w = column_widths(t, s, m, P.width(), &min_sum);
  if (min_sum > P.width()) {
    // Only the text shrinks with the font; the cell padding stays.
    const double pads = 2 * s.cell_pad_mm * static_cast<double>(n);
    const double k = std::max(0.8, (P.width() - pads) / (min_sum - pads) * 0.995);
    for (font* f : {&s.table, &s.table_header, &s.small}) f->size_pt *= k;
    w = column_widths(t, s, m, P.width());
  }
  return w;
}

/// The header of a data table: each column's header wrapped into its width, and the units below.
struct table_head {
  std::vector<std::vector<std::string>> lines;  ///< per column
  std::size_t line_count = 1;                   ///< of the tallest header
  double h = 0;                                 ///< with the units' line and the padding [mm]
};

table_head wrap_head(const data_table& t, const styles& s, const text_measurer& m,
                     const std::vector<double>& w) {
  const std::size_t n = t.columns.size();
  table_head hd;
  hd.lines.resize(n);
  bool any_unit = false;
  for (std::size_t c = 0; c < n; ++c) {
    hd.lines[c] = wrap(t.columns[c].header, s.table_header, w[c] - 2 * s.cell_pad_mm, m);
    hd.line_count = std::max(hd.line_count, hd.lines[c].size());
    any_unit = any_unit || !t.columns[c].unit.empty();
  }
  const double lh = m.line_height_mm(s.table), lh_small = m.line_height_mm(s.small);
  hd.h = static_cast<double>(hd.line_count) * lh + (any_unit ? lh_small : 0) + 2 * s.row_pad_mm;
  return hd;
}

/// The table's title (marked "continued" on the pages after the first) and its header row.
void draw_head(pager& P, const data_table& t, const styles& s, const std::vector<double>& w,
               const table_head& hd, bool continued) {
  const auto& m = P.m();
  const double lh = m.line_height_mm(s.table);
  if (!t.title.empty())
    // Wrapped: a title can hold a catalogue id of 64 wide characters (issue 25).
    for (const auto& l :
         wrap(continued ? t.title + " (continued)" : t.title, table_title_font(s), P.width(), m)) {
      P.text(P.left(), P.y(), P.width(), l, table_title_font(s));
      P.advance(table_title_h(s, m));
    }
  const double top = P.y();
  P.cur().items.push_back(placed_rect{P.left(), top, P.width(), hd.h, 0.88, 0});
  double x = P.left();
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    double y = top + s.row_pad_mm;
    for (const auto& l : hd.lines[c]) {
      const double dx = t.columns[c].how == align::left
                            ? s.cell_pad_mm
                            : w[c] - s.cell_pad_mm - m.width_mm(l, s.table_header);
      P.text(x + dx, y, w[c] - 2 * s.cell_pad_mm, l, s.table_header);
      y += lh;
    }
    if (!t.columns[c].unit.empty()) {
      const std::string u = "[" + t.columns[c].unit + "]";
      const double uy = top + s.row_pad_mm + static_cast<double>(hd.line_count) * lh;
      const double dx =
          t.columns[c].how == align::left ? s.cell_pad_mm : w[c] - s.cell_pad_mm - m.width_mm(u, s.small);
      P.text(x + dx, uy, w[c] - 2 * s.cell_pad_mm, u, s.small);
    }
    x += w[c];
  }
  P.advance(hd.h);
  P.cur().items.push_back(placed_line{P.left(), P.y(), P.left() + P.width(), P.y(), 0.6, 0});
}

/// Every row's cells wrapped into their columns, and the row's height.
struct table_rows {
  std::vector<std::vector<std::vector<std::string>>> cells;  ///< [row][column] lines
  std::vector<double> h;                                     ///< [mm]
};

table_rows wrap_rows(const data_table& t, const styles& s, const text_measurer& m,
                     const std::vector<double>& w) {
  const std::size_t n = t.columns.size();
  const double lh = m.line_height_mm(s.table);
  table_rows out;
  out.cells.resize(t.rows.size());
  out.h.resize(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    auto& cells = out.cells[r];
    cells.resize(n);
    std::size_t lines = 1;
    const font rf = cell_font(t, r, s);
    for (std::size_t c = 0; c < n; ++c) {
      // Numbers in right/decimal columns are not wrapped: they were sized to fit.
      const std::string& txt = c < row.size() ? row[c] : std::string();
      cells[c] = t.columns[c].how == align::left ? wrap(txt, rf, w[c] - 2 * s.cell_pad_mm, m)
                                                 : std::vector<std::string>{txt};
      lines = std::max(lines, cells[c].size());
    }
    out.h[r] = static_cast<double>(lines) * lh + 2 * s.row_pad_mm;
  }
  return out;
}

void lay_data_table(pager& P, const std::string& id, const data_table& t) {
  styles s = P.s();
  const auto& m = P.m();
  const std::size_t n = t.columns.size();
  if (n == 0) return;
  const std::vector<double> w = fit_columns(P, t, s);
  std::vector<double> frac(n, 0.0);
  for (std::size_t c = 0; c < n; ++c)
    if (t.columns[c].how == align::decimal)
      for (std::size_t r = 0; r < t.rows.size(); ++r)
        if (c < t.rows[r].size())
          frac[c] = std::max(frac[c], m.width_mm(fractional_part(t.rows[r][c]), cell_font(t, r, s)));
  const double lh = m.line_height_mm(s.table);
  const table_head hd = wrap_head(t, s, m, w);
  const double head_h = hd.h;
  // The taller of the title's two forms (the pages after the first add "(continued)").
  const double title_h =
      t.title.empty() ? 0
                      : table_title_h(s, m) *
                            static_cast<double>(std::max(
                                wrap(t.title, table_title_font(s), P.width(), m).size(),
                                wrap(t.title + " (continued)", table_title_font(s), P.width(), m).size()));

  // Keep the header with at least the first row.
  std::vector<std::vector<std::string>> first_cells(n);
  std::size_t first_lines = 1;
  if (!t.rows.empty())
    for (std::size_t c = 0; c < n && c < t.rows[0].size(); ++c) {
      first_cells[c] = wrap(t.rows[0][c], s.table, w[c] - 2 * s.cell_pad_mm, m);
      first_lines = std::max(first_lines, first_cells[c].size());
    }
  P.need(title_h + head_h + static_cast<double>(first_lines) * lh + 2 * s.row_pad_mm, id);
  const table_rows rows = wrap_rows(t, s, m, w);
  const std::vector<double>& row_h = rows.h;
  std::vector<std::size_t> breaks =
      plan_breaks(row_h, P.room() - title_h - head_h, P.body_h(), title_h + head_h);
  if (!breaks.empty() && breaks.front() == 0) {
    if (!P.at_top()) P.new_page(id);
    breaks = plan_breaks(row_h, P.room() - title_h - head_h, P.body_h(), title_h + head_h);
  }
  draw_head(P, t, s, w, hd, false);
  std::size_t next_break = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& cells = rows.cells[r];
    const font rf = cell_font(t, r, s);
    const double h = row_h[r];
    const bool planned = next_break < breaks.size() && breaks[next_break] == r;
    if (planned) ++next_break;
    if (planned || h > P.room()) {
      P.new_page(id);
      draw_head(P, t, s, w, hd, true);
    }
    const double top = P.y();
    const bool emph = r < t.emphasised.size() && t.emphasised[r];
    if (emph) P.cur().items.push_back(placed_rect{P.left(), top, P.width(), h, 0.92, 0});
    double x = P.left();
    for (std::size_t c = 0; c < n; ++c) {
      double y = top + s.row_pad_mm;
      const font& f = rf;
      for (const auto& l : cells[c]) {
        const double dx = aligned_x(l, t.columns[c].how, w[c], s.cell_pad_mm, frac[c], f, m);
        P.text(x + dx, y, w[c] - 2 * s.cell_pad_mm, l, f);
        y += lh;
      }
      x += w[c];
    }
    P.advance(h);
    P.cur().items.push_back(placed_line{P.left(), P.y(), P.left() + P.width(), P.y(), 0.2, 0.75});
  }
}

void lay_kv_table(pager& P, const std::string& id, const kv_table& t) {
  // A key–value table has no header row: names in bold on the left, values wrapped on the right.
  const auto& s = P.s();
  const auto& m = P.m();
  double kw = 0;
  for (const auto& [k, v] : t.rows) kw = std::max(kw, m.width_mm(k, s.table_header));
  kw = std::min(kw + 2 * s.cell_pad_mm, 0.45 * P.width());
  const double vw = P.width() - kw;
  const double lh = m.line_height_mm(s.table);
  const font& vf = t.mono_values ? s.mono : s.table;
  std::vector<std::vector<std::string>> keys, values;
  std::vector<double> row_h;
  for (const auto& [k, v] : t.rows) {
    keys.push_back(wrap(k, s.table_header, kw - 2 * s.cell_pad_mm, m));
    values.push_back(wrap(v, vf, vw - 2 * s.cell_pad_mm, m));
    row_h.push_back(static_cast<double>(std::max(keys.back().size(), values.back().size())) * lh +
                    2 * s.row_pad_mm);
  }
  // The title's line is at least its own font's: a small heading2 font would put the rows over it.
  const font tf{s.table_header.family, s.table_header.size_pt + 0.5, true};
  // Wrapped: a component's title holds its catalogue id, up to 64 wide characters (issue 25).
  const std::vector<std::string> title_lines =
      t.title.empty() ? std::vector<std::string>{} : wrap(t.title, tf, P.width(), m);
  const double title_line_h = std::max(m.line_height_mm(s.h2) * 0.9, m.line_height_mm(tf));
  const double title_h = title_line_h * static_cast<double>(title_lines.size());
  if (!t.title.empty()) P.need(title_h + m.line_height_mm(s.h2) - title_line_h + 2 * lh, id);
  std::vector<std::size_t> breaks = plan_breaks(row_h, P.room() - title_h, P.body_h(), 0);
  if (!breaks.empty() && breaks.front() == 0) {
    if (!P.at_top()) P.new_page(id);
    breaks = plan_breaks(row_h, P.room() - title_h, P.body_h(), 0);
  }
  for (const auto& l : title_lines) {
    P.text(P.left(), P.y(), P.width(), l, tf);
    P.advance(title_line_h);
  }
  std::size_t next_break = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double h = row_h[r];
    const bool planned = next_break < breaks.size() && breaks[next_break] == r;
    if (planned) ++next_break;
    if (planned) {
      if (!P.at_top()) P.new_page(id);
    } else {
      P.need(h, id);
    }
    const double top = P.y();
    double y = top + s.row_pad_mm;
    for (const auto& l : keys[r]) {
      P.text(P.left() + s.cell_pad_mm, y, kw - 2 * s.cell_pad_mm, l, s.table_header);
      y += lh;
    }
    y = top + s.row_pad_mm;
    for (const auto& l : values[r]) {
      P.text(P.left() + kw + s.cell_pad_mm, y, vw - 2 * s.cell_pad_mm, l, vf);
      y += lh;
    }
    P.advance(h);
    P.cur().items.push_back(placed_line{P.left(), P.y(), P.left() + P.width(), P.y(), 0.2, 0.8});
  }
}

void lay_figure(pager& P, const std::string& id, const figure& f) {
  const auto& s = P.s();
  const auto& m = P.m();
  const auto caption = wrap(f.caption, s.small, P.width(), m);
  const double ch = static_cast<double>(caption.size()) * m.line_height_mm(s.small);
  const double h = f.height_mm;
  P.need(h + ch + 1.5, id);
  const box frame{P.left(), P.y(), P.width(), std::min(h, P.room() - ch - 1.5)};
  P.cur().items.push_back(placed_figure{frame, &f, lay_out_plot(f.p, frame, plot_metrics(f.p, s, m, frame))});
  P.advance(frame.h + 1.5);
  for (const auto& l : caption) {
    P.text(P.left(), P.y(), P.width(), l, s.small);
    P.advance(m.line_height_mm(s.small));
  }
}

}  // namespace

double header_y(const page_geometry& g, const styles& s, const text_measurer& m) {
  return g.margin_top - g.header_gap - m.line_height_mm(s.small);
}

double footer_y(const page_geometry& g, const styles& s, const text_measurer& m) {
  // Below the text area whatever the size of the small font: a large one would otherwise pull the
  // footer up into the body.
  const double bottom = g.margin_top + g.text_h();
  return std::max(bottom + g.footer_gap - m.line_height_mm(s.small), bottom + 2.0);
}

std::vector<std::string> outside_page(const laid_out& lo, const styles& s, const text_measurer& m) {
  const auto& g = lo.geometry;
  constexpr double eps = 0.05;  // [mm]
  const double hy = header_y(g, s, m), fy = footer_y(g, s, m);
  const double top = g.margin_top, bottom = g.margin_top + g.text_h();
  std::vector<std::string> out;
  const auto outside = [&](double x0, double y0, double x1, double y1) {
    return x0 < -eps || y0 < -eps || x1 > g.width_mm + eps || y1 > g.height_mm + eps;
  };
  for (const auto& pg : lo.pages) {
    std::vector<std::pair<box, const placed_text*>> texts;  // the page's text boxes, for overlaps
    for (const auto& it : pg.items) {
      if (const auto* t = std::get_if<placed_text>(&it)) {
        const double w = std::max(0.0, m.width_mm(t->text, t->f)), h = m.line_height_mm(t->f);
        if (w > 0) texts.push_back({box{t->x, t->y, w, h}, t});
        const bool running = t->y == hy || t->y == fy;  // the header and footer lines, in the margins
        const bool in_body = running || (t->y >= top - eps && t->y + h <= bottom + eps);
        if (outside(t->x, t->y, t->x + w, t->y + h) || !in_body)
          out.push_back(fmt::format(
              "page {}: \"{}\" at x {:.1f} mm, y {:.1f} to {:.1f} mm (text area {:.1f} to {:.1f} mm)",
              pg.number, t->text.substr(0, 40), t->x, t->y, t->y + h, top, bottom));
      } else if (const auto* r = std::get_if<placed_rect>(&it)) {
        if (outside(r->x, r->y, r->x + r->w, r->y + r->h))
          out.push_back(fmt::format("page {}: a box", pg.number));
      } else if (const auto* l = std::get_if<placed_line>(&it)) {
        if (outside(std::min(l->x1, l->x2), std::min(l->y1, l->y2), std::max(l->x1, l->x2),
                    std::max(l->y1, l->y2)))
          out.push_back(fmt::format("page {}: a line", pg.number));
      } else if (const auto* f = std::get_if<placed_figure>(&it)) {
        if (outside(f->frame.x, f->frame.y, f->frame.x + f->frame.w, f->frame.y + f->frame.h) ||
            f->frame.y < top - eps || f->frame.y + f->frame.h > bottom + eps)
          out.push_back(fmt::format("page {}: a figure", pg.number));
      }
    }
    // Text printed over text: two boxes that overlap by more than half the smaller one's width
    // and a fifth of its height (a unit over its neighbour's in a narrow column, the body over the
    // footer, rows over a title).
    for (std::size_t i = 0; i < texts.size(); ++i)
      for (std::size_t j = i + 1; j < texts.size(); ++j) {
        const box& a = texts[i].first;
        const box& b = texts[j].first;
        const double ox = std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x);
        const double oy = std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y);
        if (ox > 0.5 * std::min(a.w, b.w) && oy > 0.2 * std::min(a.h, b.h))
          out.push_back(fmt::format("page {}: \"{}\" over \"{}\"", pg.number,
                                    texts[i].second->text.substr(0, 40),
                                    texts[j].second->text.substr(0, 40)));
      }
  }
  return out;
}

namespace {

/// A heading: level 0 as the document's title (large, centred), level 1 underlined, level 2 and
/// deeper in the outline under their section.
void lay_heading(pager& P, const std::string& id, const heading& h, laid_out& out) {
  const styles& s = P.s();
  const text_measurer& m = P.m();
  const font& f = h.level == 0 ? s.title : h.level == 1 ? s.h1 : s.h2;
  const double lh = m.line_height_mm(f);
  // Keep a heading with some of what follows it.
  P.need(lh * 1.3 + 18, id);
  if (h.level >= 2) out.outline.push_back({h.text, static_cast<int>(out.pages.size()), 2, P.y()});
  for (const auto& l : wrap(h.text, f, P.width(), m)) {
    const double x = h.level == 0 ? P.left() + (P.width() - m.width_mm(l, f)) / 2 : P.left();
    P.text(x, P.y(), P.width(), l, f);
    P.advance(lh);
  }
  if (h.level == 1) {
    P.cur().items.push_back(placed_line{P.left(), P.y() + 0.6, P.left() + P.width(), P.y() + 0.6, 0.8, 0.3});
    P.advance(1.5);
  }
}

/// The contents lines in their slots, now that every section's first page is known.
void fill_contents(laid_out& out, const std::vector<contents_slot>& slots,
                   const std::vector<std::pair<std::string, int>>& section_pages, const styles& s,
                   const text_measurer& m) {
  const page_geometry& g = out.geometry;
  for (const auto& slot : slots) {
    auto& pg = out.pages[static_cast<std::size_t>(slot.page - 1)];
    const double lh = m.line_height_mm(s.body);
    double y = slot.y;
    for (std::size_t i = 1; i < section_pages.size(); ++i) {
      const std::string num = std::to_string(section_pages[i].second);
      const double nw = m.width_mm(num, s.body);
      pg.items.push_back(placed_text{g.margin_left, y, g.text_w() - nw - 4, section_pages[i].first, s.body});
      pg.items.push_back(placed_text{g.margin_left + g.text_w() - nw, y, nw, num, s.body});
      const double tw = m.width_mm(section_pages[i].first, s.body);
      pg.items.push_back(placed_line{g.margin_left + tw + 2, y + lh * 0.75,
                                     g.margin_left + g.text_w() - nw - 2, y + lh * 0.75, 0.3, 0.6});
      y += lh;
    }
  }
}

/// Every page reference ⟦anchor⟧ in the text, replaced by the page the anchor is on: a section's
/// id (its first page) or a figure's svg_name. An anchor the document does not have prints "?".
void resolve_page_refs(laid_out& out, const document& d,
                       const std::vector<std::pair<std::string, int>>& section_pages) {
  std::map<std::string, int> at;
  for (const auto& pg : out.pages)
    for (const auto& it : pg.items)
      if (const auto* f = std::get_if<placed_figure>(&it); f && f->fig && !f->fig->svg_name.empty())
        at.emplace(f->fig->svg_name, pg.number);
  for (std::size_t i = 0; i < section_pages.size() && i < d.sections.size(); ++i)
    at.emplace(d.sections[i].id, section_pages[i].second);
  for (auto& pg : out.pages)
    for (auto& it : pg.items) {
      auto* t = std::get_if<placed_text>(&it);
      if (!t) continue;
      for (std::size_t open; (open = t->text.find(page_ref_open)) != std::string::npos;) {
        const std::size_t from = open + page_ref_open.size();
        const std::size_t close = t->text.find(page_ref_close, from);
        if (close == std::string::npos) break;
        const auto hit = at.find(t->text.substr(from, close - from));
        t->text.replace(open, close + page_ref_close.size() - open,
                        hit == at.end() ? std::string("?") : std::to_string(hit->second));
      }
    }
}

/// The running header (case, title, revision) and footer (kind, date, "page N of M") of every page.
void add_running_lines(laid_out& out, const metadata& meta, const styles& s, const text_measurer& m) {
  const page_geometry& g = out.geometry;
  const int total = static_cast<int>(out.pages.size());
  const double hy = header_y(g, s, m);
  const double fy = footer_y(g, s, m);
  for (auto& pg : out.pages) {
    const std::string left = meta.case_name + (meta.title.empty() ? "" : " — " + meta.title);
    const std::string right = "revision " + meta.revision;
    const double rw = m.width_mm(right, s.small);
    std::string shown = left;
    const double lw_max = g.text_w() - rw - 6;
    if (m.width_mm(shown, s.small) > lw_max) {
      const auto parts = wrap(shown, s.small, lw_max - m.width_mm("…", s.small), m);
      shown = parts.empty() ? "" : parts.front() + "…";
    }
    pg.items.push_back(placed_text{g.margin_left, hy, lw_max, shown, s.small});
    pg.items.push_back(placed_text{g.margin_left + g.text_w() - rw, hy, rw, right, s.small});
    pg.items.push_back(placed_line{g.margin_left, hy + m.line_height_mm(s.small) + 0.8,
                                   g.margin_left + g.text_w(), hy + m.line_height_mm(s.small) + 0.8, 0.4,
                                   0.4});
    const std::string num = fmt::format("page {} of {}", pg.number, total);
    const double nw = m.width_mm(num, s.small);
    pg.items.push_back(placed_line{g.margin_left, fy - 1.2, g.margin_left + g.text_w(), fy - 1.2, 0.4, 0.4});
    pg.items.push_back(placed_text{g.margin_left + g.text_w() - nw, fy, nw, num, s.small});
    pg.items.push_back(placed_text{g.margin_left, fy, g.text_w() - nw - 6,
                                   "hstcad " + meta.kind + " · " + meta.date, s.small});
  }
}

}  // namespace

laid_out lay_out(const document& d, const page_geometry& g, const styles& s, const text_measurer& m) {
  laid_out out;
  out.geometry = g;
  pager P(g, s, m, out);
  std::vector<contents_slot> slots;
  std::vector<std::pair<std::string, int>> section_pages;  // (title, first page) of every section

  for (std::size_t si = 0; si < d.sections.size(); ++si) {
    const auto& sec = d.sections[si];
    P.new_page(sec.id);
    section_pages.emplace_back(sec.title, static_cast<int>(out.pages.size()));
    out.outline.push_back({sec.title, static_cast<int>(out.pages.size()), 1, P.y()});
    // Lays block i (after the gap to the block before it).
    const auto lay_block = [&](std::size_t i) {
      const block& b = sec.blocks[i];
      if (i > 0 && !std::holds_alternative<page_break>(b)) P.advance(s.block_gap_mm);
      if (const auto* h = std::get_if<heading>(&b)) {
        lay_heading(P, sec.id, *h, out);
      } else if (const auto* p = std::get_if<paragraph>(&b)) {
        font f = p->monospace ? s.mono : p->small ? s.small : s.body;
        lay_paragraph(P, sec.id, p->text, f);
      } else if (const auto* n = std::get_if<note>(&b)) {
        lay_note(P, sec.id, *n);
      } else if (const auto* kv = std::get_if<kv_table>(&b)) {
        lay_kv_table(P, sec.id, *kv);
      } else if (const auto* t = std::get_if<data_table>(&b)) {
        lay_data_table(P, sec.id, *t);
      } else if (const auto* f = std::get_if<figure>(&b)) {
        lay_figure(P, sec.id, *f);
      } else if (std::holds_alternative<page_break>(b)) {
        if (!P.at_top()) P.new_page(sec.id);
      } else if (std::holds_alternative<contents>(b)) {
        const double lh = m.line_height_mm(s.body);
        const std::size_t entries = d.sections.size() - 1;
        P.need(lh * static_cast<double>(entries + 1), sec.id);
        P.text(P.left(), P.y(), P.width(), "Contents", s.h2);
        P.advance(m.line_height_mm(s.h2));
        slots.push_back({static_cast<int>(out.pages.size()), P.y()});
        P.advance(lh * static_cast<double>(entries));
      }
    };
    // A short trailing block — a note or a small paragraph after a table, a figure or a
    // paragraph — belongs to the block before it. Where the trailing blocks would stand alone at
    // the top of a new page, that block (with its heading) moves to the new page with them; a
    // block that spans pages is not moved.
    const auto is_tail = [&](std::size_t i) {
      const block& b = sec.blocks[i];
      if (const auto* p = std::get_if<paragraph>(&b)) return p->small && !p->monospace;
      return std::holds_alternative<note>(b);
    };
    const auto leads = [&](std::size_t i) {
      const block& b = sec.blocks[i];
      return std::holds_alternative<data_table>(b) || std::holds_alternative<figure>(b) ||
             std::holds_alternative<kv_table>(b) || std::holds_alternative<paragraph>(b);
    };
    pager::mark heading_mark = P.here();
    for (std::size_t i = 0; i < sec.blocks.size();) {
      if (std::holds_alternative<heading>(sec.blocks[i])) heading_mark = P.here();
      std::size_t tails_end = i + 1;
      while (tails_end < sec.blocks.size() && is_tail(tails_end)) ++tails_end;
      if (tails_end == i + 1 || !leads(i) || is_tail(i)) {
        lay_block(i);
        ++i;
        continue;
      }
      const std::size_t start = i > 0 && std::holds_alternative<heading>(sec.blocks[i - 1]) ? i - 1 : i;
      // The mark before the heading was taken when it was laid: redo it from there if needed.
      const auto before_lead = start < i ? heading_mark : P.here();
      const auto lead_mark = P.here();
      lay_block(i);
      const auto after_lead = P.here();
      for (std::size_t j = i + 1; j < tails_end; ++j) lay_block(j);
      // The trailing blocks ran onto a new page and fill little of it: move the lead there too,
      // if that keeps them on one page; otherwise leave the first layout.
      const bool lead_spans = after_lead.pages != lead_mark.pages;
      const bool spilled = P.page_count() > after_lead.pages;
      const double last_fill = P.y() - g.margin_top;
      if (spilled && !lead_spans && last_fill < g.text_h() / 3 && !(before_lead.y <= g.margin_top + 1e-9)) {
        P.undo_to(before_lead);
        P.new_page(sec.id);
        const std::size_t page = P.page_count();
        for (std::size_t j = start; j < tails_end; ++j) lay_block(j);
        if (P.page_count() != page) {  // still spills: the first layout was as good
          P.undo_to(before_lead);
          for (std::size_t j = start; j < tails_end; ++j) lay_block(j);
        }
      }
      i = tails_end;
    }
  }

  fill_contents(out, slots, section_pages, s, m);
  resolve_page_refs(out, d, section_pages);
  add_running_lines(out, d.meta, s, m);
  return out;
}

}  // namespace hstcad::report
