// Small string helpers shared by the parsers: edit distance for "did you mean" hints,
// trimming, and number formatting for messages.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace hstcad {

/// Levenshtein distance between two strings.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate closest to `word` if its edit distance is at most max(2, |word|/3), else "".
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

/// `word` with leading and trailing spaces, tabs, CR and LF removed.
std::string_view trim(std::string_view word);

/// "a, b or c" from a list of words, each quoted.
std::string quoted_list(const std::vector<std::string>& words);

/// A number for a message: up to 6 significant digits, no trailing zeros.
std::string short_number(double x);

/// A text cell of a CSV file, safe for parsers and spreadsheets. A cell that starts with `=`,
/// `+`, `-`, `@`, TAB or CR gets a leading `'`, so that a spreadsheet shows it as text instead
/// of running it as a formula (OWASP, "CSV Injection"). A cell that then holds a comma, a
/// double quote, CR or LF, or got the `'`, is put in double quotes with its quotes doubled
/// (RFC 4180).
std::string csv_text(std::string_view cell);

}  // namespace hstcad
