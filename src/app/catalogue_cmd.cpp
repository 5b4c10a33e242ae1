#include "app/catalogue_cmd.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>

#include "catalogue/catalogue.hpp"
#include "catalogue/csv.hpp"
#include "catalogue/kinds.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/strings.hpp"

namespace hstcad::app {

namespace {

namespace fs = std::filesystem;

constexpr const char* operators_help = ">=, <=, >, <, == or !=";

[[noreturn]] void bad_where(const std::string& expr, const std::string& rule) {
  throw_input({"--where", 0, 0}, "", '"' + expr + '"', rule);
}

std::vector<std::string> split_words(std::string_view s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = std::min(s.find('_', start), s.size());
    if (end > start) out.emplace_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

/// Whether `needle` occurs in `hay` as a contiguous run of whole words.
bool contains_words(const std::vector<std::string>& hay, const std::vector<std::string>& needle) {
  if (needle.empty() || needle.size() > hay.size()) return false;
  for (std::size_t i = 0; i + needle.size() <= hay.size(); ++i)
    if (std::equal(needle.begin(), needle.end(), hay.begin() + static_cast<std::ptrdiff_t>(i))) return true;
  return false;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

/// The index of the header `name` designates (see the rules in the header file).
std::size_t resolve_column(const std::string& expr, const std::string& name, const std::string& family,
                           const std::vector<std::string>& header) {
  const std::string q = lower(name);
  std::vector<column_info> cols;
  cols.reserve(header.size());
  for (const auto& h : header) cols.push_back(describe_column(family, h));
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i].header == q) return i;
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i].base == q) return i;
  const auto words = split_words(q);
  std::vector<std::size_t> found;
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (contains_words(split_words(cols[i].base), words)) found.push_back(i);
  if (found.size() == 1) return found.front();
  if (found.size() > 1) {
    std::vector<std::string> names;
    names.reserve(found.size());
    for (const auto i : found) names.push_back(cols[i].header);
    bad_where(expr, fmt::format("column \"{}\" is ambiguous in {}: it matches {}; write one of them", name,
                                family, quoted_list(names)));
  }
  // A hint: the closest header, header without unit, or single word of one.
  std::vector<std::string> candidates;
  std::vector<std::size_t> owner;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    candidates.push_back(cols[i].header);
    owner.push_back(i);
    candidates.push_back(cols[i].base);
    owner.push_back(i);
    for (const auto& w : split_words(cols[i].base)) {
      candidates.push_back(w);
      owner.push_back(i);
    }
  }
  std::string hint = closest_match(q, candidates);
  if (!hint.empty() && edit_distance(q, hint) >= q.size()) hint.clear();  // "ng" is not "id"
  std::string rule = fmt::format("unknown column \"{}\" in {}", name, family);
  if (!hint.empty()) {
    const auto at =
        static_cast<std::size_t>(std::find(candidates.begin(), candidates.end(), hint) - candidates.begin());
    rule += fmt::format("; did you mean \"{}\"?", cols[owner[at]].header);
  }
  std::string all;
  for (const auto& h : header) all += (all.empty() ? "" : ", ") + h;
  rule += " (columns: " + all + ")";
  bad_where(expr, rule);
}

std::optional<double> parse_number(const std::string& s) {
  double v = 0;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  const auto [p, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || p != last || !std::isfinite(v)) return std::nullopt;
  return v;
}

bool nearly_equal(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}

std::string family_path(const std::string& dir, const std::string& family) {
  return (fs::path(dir) / (family + ".csv")).string();
}

void check_directory(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw_input({dir, 0, 0}, "", "", "the catalogue directory does not exist");
}

/// Display width of UTF-8 text: one column per code point.
std::size_t width(std::string_view s) {
  std::size_t n = 0;
  for (const char c : s) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

/// `s` cut to at most `max` code points, the last one an ellipsis when cut.
std::string truncate(const std::string& s, std::size_t max) {
  if (width(s) <= max) return s;
  std::size_t kept = 0;
  std::size_t i = 0;
  for (; i < s.size(); ++i) {
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) {
      if (kept == max - 1) break;
      ++kept;
    }
  }
  return s.substr(0, i) + "\u2026";
}

constexpr std::size_t source_width = 40;

}  // namespace

column_info describe_column(const std::string& family, const std::string& header) {
  column_info c;
  c.header = header;
  c.base = header;
  const catalogue::column_spec* spec = catalogue::find_column(family, header);
  if (!spec) return c;  // a column the loader does not know: text (the loader reports it)
  c.base = spec->base;
  switch (spec->kind) {
    case catalogue::column_kind::text:
      c.kind = column_kind::text;
      break;
    case catalogue::column_kind::word:
      c.kind = column_kind::word;
      c.words = spec->words;
      break;
    case catalogue::column_kind::number:
    case catalogue::column_kind::optional_number:
      c.kind = column_kind::number;
      c.unit = spec->unit;
      c.dims = spec->dims;
      break;
  }
  return c;
}

where_clause parse_where(const std::string& expr, const std::string& family,
                         const std::vector<std::string>& header) {
  static const std::string op_chars = "<>=!";
  const std::size_t at = expr.find_first_of(op_chars);
  if (at == std::string::npos)
    bad_where(expr, fmt::format("no comparison operator; write COLUMN OP VALUE with OP one of {}, "
                                "e.g. \"pressure>=250 bar\"",
                                operators_help));
  const std::size_t end = std::min(expr.find_first_not_of(op_chars, at), expr.size());
  const std::string op_text = expr.substr(at, end - at);
  static const std::map<std::string, where_op> ops = {{">=", where_op::ge}, {"<=", where_op::le},
                                                      {">", where_op::gt},  {"<", where_op::lt},
                                                      {"==", where_op::eq}, {"!=", where_op::ne}};
  const auto op = ops.find(op_text);
  if (op == ops.end())
    bad_where(expr, fmt::format("unknown operator \"{}\"; use one of {}", op_text, operators_help));
  const std::string name(trim(std::string_view(expr).substr(0, at)));
  const std::string value(trim(std::string_view(expr).substr(end)));
  if (name.empty()) bad_where(expr, "no column before the operator; write COLUMN OP VALUE");
  if (value.empty()) bad_where(expr, "no value after the operator; write COLUMN OP VALUE");

  where_clause w;
  w.expr = expr;
  w.index = resolve_column(expr, name, family, header);
  w.column = describe_column(family, header[w.index]);
  w.op = op->second;
  const std::string col = fmt::format("column \"{}\"", w.column.header);
  switch (w.column.kind) {
    case column_kind::text:
    case column_kind::word:
      if (w.op != where_op::eq && w.op != where_op::ne)
        bad_where(expr, fmt::format("{} holds words: only == and != compare it, not \"{}\"", col, op_text));
      if (w.column.kind == column_kind::word &&
          std::find(w.column.words.begin(), w.column.words.end(), value) == w.column.words.end()) {
        const auto hint = closest_match(value, w.column.words);
        bad_where(expr, fmt::format("{}: unknown word \"{}\"; accepted: {}{}", col, value,
                                    quoted_list(w.column.words),
                                    hint.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", hint)));
      }
      w.word = value;
      break;
    case column_kind::number:
      try {
        w.si = units::parse_quantity(value, w.column.dims).si;
      } catch (const units::parse_error& e) {
        bad_where(expr, fmt::format("{}: {}", col, e.what()));
      }
      break;
  }
  return w;
}

bool matches(const where_clause& w, const std::vector<std::string>& cells) {
  if (w.index >= cells.size()) return false;
  const std::string& cell = cells[w.index];
  if (w.column.kind != column_kind::number) return (cell == w.word) == (w.op == where_op::eq);
  const auto v = parse_number(cell);
  if (!v) return false;  // an empty optional cell satisfies no numeric condition
  const double si = w.column.unit.empty() ? *v : units::to_si(*v, w.column.unit, w.column.dims);
  const bool eq = nearly_equal(si, w.si);
  switch (w.op) {
    case where_op::ge:
      return eq || si > w.si;
    case where_op::le:
      return eq || si < w.si;
    case where_op::gt:
      return !eq && si > w.si;
    case where_op::lt:
      return !eq && si < w.si;
    case where_op::eq:
      return eq;
    case where_op::ne:
      return !eq;
  }
  return false;
}

void run_catalogue_check(const catalogue_check_options& o, std::ostream& out) {
  check_directory(o.dir);
  const auto& families = catalogue::family_names();
  try {
    const catalogue::library lib = catalogue::load_library(o.dir);
    const std::vector<std::size_t> counts = {lib.cylinders.size(),
                                             lib.motors.size(),
                                             lib.pumps.size(),
                                             lib.directional_valves.size(),
                                             lib.relief_valves.size(),
                                             lib.filters.size(),
                                             lib.pipes.size(),
                                             lib.tubes.size(),
                                             lib.hoses.size(),
                                             lib.loop_relief_valves.size(),
                                             lib.charge_relief_valves.size(),
                                             lib.check_valves.size(),
                                             lib.charge_filters.size()};
    for (std::size_t i = 0; i < families.size(); ++i)
      out << fmt::format("{}: {} rows, {}\n", families[i], counts.at(i), lib.files.at(i));
    out << "all catalogues valid\n";
  } catch (const input_error& e) {
    // The same problems, counted per file; the rows are those of the file as read.
    std::size_t bad_files = 0;
    for (const auto& family : families) {
      const std::string path = family_path(o.dir, family);
      const auto n = static_cast<std::size_t>(std::count_if(
          e.problems().begin(), e.problems().end(), [&](const problem& p) { return p.where.file == path; }));
      bad_files += n > 0;
      std::string rows = "not readable";
      try {
        rows = fmt::format("{} rows", catalogue::read_csv(path).rows.size());
      } catch (const input_error&) {
      }
      out << fmt::format("{}: {}, {}", family, rows, path);
      if (n > 0) out << fmt::format(": {} problem{}", n, n == 1 ? "" : "s");
      out << '\n';
    }
    out << fmt::format("{} problem{} in {} of {} files\n", e.problems().size(),
                       e.problems().size() == 1 ? "" : "s", bad_files, families.size());
    out.flush();
    throw;
  }
}

void run_catalogue_list(const catalogue_list_options& o, std::ostream& out) {
  const auto& families = catalogue::family_names();
  if (std::find(families.begin(), families.end(), o.family) == families.end()) {
    const auto hint = closest_match(o.family, families);
    throw_input(
        {"catalogue list", 0, 0}, "", '"' + o.family + '"',
        fmt::format("unknown catalogue family{}; accepted: {}",
                    hint.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", hint), quoted_list(families)));
  }
  check_directory(o.catalogues);
  const std::string path = family_path(o.catalogues, o.family);
  const std::string text = read_input_file(path, "catalogue file", catalogue::max_catalogue_bytes);
  {
    catalogue::library lib;
    catalogue::load_family(o.family, text, path, lib);  // every rule, all problems at once
  }
  const catalogue::csv_table t = catalogue::parse_csv(text, path);
  const auto& header = t.header.cells;

  std::vector<where_clause> where;
  for (const auto& w : o.where) where.push_back(parse_where(w, o.family, header));

  // Columns in file order, `source` last.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] != "source") order.push_back(i);
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == "source") order.push_back(i);

  std::vector<std::vector<std::string>> shown;
  for (const auto& r : t.rows) {
    if (!std::all_of(where.begin(), where.end(), [&](const where_clause& w) { return matches(w, r.cells); }))
      continue;
    std::vector<std::string> line;
    line.reserve(order.size());
    for (const auto i : order)
      line.push_back(header[i] == "source" ? truncate(r.cells.at(i), source_width) : r.cells.at(i));
    shown.push_back(std::move(line));
  }

  std::vector<std::size_t> widths;
  std::vector<bool> right;
  for (const auto i : order) {
    widths.push_back(width(header[i]));
    right.push_back(describe_column(o.family, header[i]).kind == column_kind::number);
  }
  for (const auto& line : shown)
    for (std::size_t c = 0; c < line.size(); ++c) widths[c] = std::max(widths[c], width(line[c]));

  const auto print = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c > 0) s += "  ";
      const std::string pad(widths[c] - width(cells[c]), ' ');
      s += right[c] ? pad + cells[c] : cells[c] + pad;
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    out << s << '\n';
  };
  std::vector<std::string> head;
  std::vector<std::string> rule;
  for (std::size_t c = 0; c < order.size(); ++c) {
    head.push_back(header[order[c]]);
    rule.emplace_back(widths[c], '-');
  }
  print(head);
  print(rule);
  for (const auto& line : shown) print(line);
  out << fmt::format("{} of {} {} shown\n", shown.size(), t.rows.size(), t.rows.size() == 1 ? "row" : "rows");
}

}  // namespace hstcad::app
