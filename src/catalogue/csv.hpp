// A strict reader of the catalogue CSV files: RFC 4180 fields (quotes allowed), LF or CRLF line
// endings, an optional UTF-8 byte-order mark. Every row remembers its line so a loader can point
// the user at the cell that broke a rule.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hstcad::catalogue {

struct csv_row {
  int line = 0;                    ///< 1-based line number in the file
  std::vector<std::string> cells;  ///< trimmed cell texts
};

struct csv_table {
  std::string path;
  csv_row header;
  std::vector<csv_row> rows;  ///< data rows; blank lines are skipped
  std::string sha256;         ///< lowercase hex SHA-256 of the bytes parsed (read_csv; "" from parse_csv)
};

/// Parses CSV text. Throws input_error (naming path and line) for an unterminated quote or
/// bytes that are not UTF-8.
csv_table parse_csv(const std::string& text, const std::string& path);

/// A cell as a number: the whole cell, locale-independent (from_chars), an optional leading +,
/// finite; nullopt otherwise.
std::optional<double> parse_number(const std::string& cell);

/// The largest catalogue file read: 32 MiB, some 200 000 rows, far beyond a manufacturer's range
/// (loading them takes seconds) [bytes].
inline constexpr std::uintmax_t max_catalogue_bytes = std::uintmax_t{32} << 20;

/// The most data rows a catalogue file may have: 10 000. A manufacturer's range is a few hundred;
/// more would make the design's candidate lists, results.json and the dossier grow without use.
inline constexpr std::size_t max_catalogue_rows = 10000;

/// Reads and parses a file, and fingerprints the bytes it parsed (csv_table::sha256), so that the
/// fingerprint is of the very text the rows came from. A missing, unreadable or too large file is
/// an input_error.
csv_table read_csv(const std::string& path);

}  // namespace hstcad::catalogue
