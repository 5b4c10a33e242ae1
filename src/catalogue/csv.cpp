#include "catalogue/csv.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/sha256.hpp"
#include "core/strings.hpp"

namespace hstcad::catalogue {

csv_table parse_csv(const std::string& input, const std::string& path) {
  std::string text = input;
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  if (const auto bad = first_invalid_utf8(text); bad != std::string::npos) {
    int line = 1;
    for (std::size_t i = 0; i < bad; ++i) line += text[i] == '\n';
    throw_input({path, line, 0}, "", "",
                fmt::format("the file is not UTF-8 text (byte 0x{:02X}; overlong forms, surrogates and "
                            "truncated sequences are refused)",
                            static_cast<unsigned char>(text[bad])));
  }
  if (text.find('\0') != std::string::npos)
    throw_input({path, 0, 0}, "", "", "the file contains NUL bytes; expected CSV text");

  csv_table table;
  table.path = path;
  std::vector<csv_row> all;
  csv_row row;
  std::string cell;
  bool in_quotes = false, row_has_content = false;
  int line = 1, row_line = 1, quote_line = 0;
  const auto end_cell = [&] {
    row.cells.emplace_back(trim(cell));
    cell.clear();
  };
  const auto end_row = [&] {
    end_cell();
    row.line = row_line;
    bool blank = true;
    for (const auto& c : row.cells) blank = blank && c.empty();
    if (!blank || row_has_content) all.push_back(std::move(row));
    if (all.size() > max_catalogue_rows + 1)  // the header and the rows
      throw_input({path, row_line, 0}, "", "",
                  fmt::format("more than {} rows; a catalogue family is at most {} rows (a manufacturer's "
                              "range is a few hundred)",
                              max_catalogue_rows, max_catalogue_rows));
    row = csv_row{};
    row_has_content = false;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          cell += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        if (c == '\n') ++line;
        cell += c;
      }
      continue;
    }
    switch (c) {
      case '"':
        in_quotes = true;
        quote_line = line;
        row_has_content = true;
        break;
      case ',':
        end_cell();
        row_has_content = true;
        break;
      case '\r':
        break;  // CRLF is accepted
      case '\n':
        end_row();
        ++line;
        row_line = line;
        break;
      default:
        cell += c;
    }
  }
  if (in_quotes) throw_input({path, quote_line, 0}, "", "", "unterminated quoted cell");
  if (!cell.empty() || !row.cells.empty()) end_row();
  if (all.empty()) throw_input({path, 1, 0}, "", "", "the file is empty; expected a header row");
  table.header = std::move(all.front());
  table.rows.assign(std::make_move_iterator(all.begin() + 1), std::make_move_iterator(all.end()));
  return table;
}

csv_table read_csv(const std::string& path) {
  const std::string text = read_input_file(path, "catalogue file", max_catalogue_bytes);
  csv_table table = parse_csv(text, path);
  table.sha256 = sha256_hex(text);
  return table;
}

std::optional<double> parse_number(const std::string& cell) {
  double v = 0;
  const auto* first = cell.data();
  const auto* last = cell.data() + cell.size();
  if (first != last && *first == '+') ++first;
  auto [p, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || p != last || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace hstcad::catalogue
