// Small string helpers shared by the parsers: edit distance for "did you mean" hints,
// trimming, and number formatting for messages.
#pragma once

#include <optional>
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

namespace hstcad {

/// The offset of the first byte of `s` that does not start a well-formed UTF-8 sequence
/// (RFC 3629: no overlong forms such as C0 AF, no surrogates such as ED A0 80, nothing above
/// U+10FFFF, no truncated sequence), or npos when `s` is all UTF-8.
std::size_t first_invalid_utf8(std::string_view s);

/// A control character in the one sense every user text is checked by (issue 25): C0 (NUL, ESC,
/// the line breaks, tab), DEL, C1 (U+0080–U+009F: U+009B is a CSI), the line and paragraph
/// separators U+2028/U+2029, and the bidirectional marks, embeddings, overrides and isolates
/// (U+061C, U+200E, U+200F, U+202A–U+202E, U+2066–U+2069) that make text display in another order
/// than it reads ("Pump test \u202Eexe.pdf").
bool is_control(char32_t cp);

/// The first control character (is_control) of the UTF-8 text `s`, tab and line feed counted when
/// `allow_tab_newline` is false; none when there is none. A byte that is not UTF-8 counts as the
/// control character U+FFFD.
std::optional<char32_t> first_control(std::string_view s, bool allow_tab_newline = false);

/// The number of code points of the UTF-8 text `s` (a byte that is not UTF-8 counts as one).
std::size_t code_points(std::string_view s);

/// `s` quoted for a message: every control character (is_control) as \uHHHH, cut after
/// `max_chars` characters ("…").
std::string quoted_for_message(std::string_view s, std::size_t max_chars = 40);

/// `s` for a terminal or a log: control characters (is_control, but tab and line feed) become
/// `\xHH` (C0, DEL) or `\uHHHH` (the others), and bytes that are not UTF-8 `\xHH`, so that text
/// from an input file (an ESC, a CSI, a bidi override) can neither drive the terminal nor reorder
/// what it shows. Printable text, including UTF-8, is kept as it is.
std::string printable(std::string_view s);

/// A spreadsheet-safe cell (OWASP "CSV injection"): a cell starting with `=`, `+`, `-`, `@`,
/// tab or CR would be read as a formula and gets a leading `'`. Numbers written by hstcad
/// ("-1.5") are kept, since a spreadsheet reads them as numbers. The caller still quotes the
/// result for CSV (commas, quotes, line breaks).
std::string spreadsheet_safe(std::string_view cell);

/// Why `name` cannot be the name of a folder hstcad writes under its output root, or "" when it
/// can: it must be a plain file name, non-empty, not starting with "." (hstcad's own temporaries
/// and staging folders, "." and ".."), without "/" or control characters (is_control), valid UTF-8, at most
/// 200 bytes, and not "index.csv" or "index.pdf" (the batch index beside the case folders).
std::string why_not_plain_name(std::string_view name);

}  // namespace hstcad

namespace hstcad {

/// Whether `d` is a real calendar date written YYYY-MM-DD ("2026-02-30" is not).
bool is_iso_date(std::string_view d);

}  // namespace hstcad
