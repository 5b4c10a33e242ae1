#include "core/strings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace hstcad {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  // Case is ignored: "NG" is meant as "ng".
  const auto lower = [](std::string_view s) {
    std::string out(s);
    for (auto& ch : out) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return out;
  };
  const std::string w = lower(word);
  std::string best;
  std::size_t best_d = limit + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(w, lower(c));
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string_view trim(std::string_view word) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!word.empty() && is_space(word.front())) word.remove_prefix(1);
  while (!word.empty() && is_space(word.back())) word.remove_suffix(1);
  return word;
}

std::string quoted_list(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += (i + 1 == words.size()) ? " or " : ", ";
    out += '"' + words[i] + '"';
  }
  return out;
}

std::string short_number(double x) {
  return fmt::format("{:.6g}", x);
}

std::string csv_text(std::string_view cell) {
  const bool formula =
      !cell.empty() && std::string_view("=+-@\t\r").find(cell.front()) != std::string_view::npos;
  if (!formula && cell.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(cell);
  std::string out = formula ? "\"'" : "\"";
  for (const char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

}  // namespace hstcad

namespace hstcad {

std::size_t first_invalid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF)
      n = 1;
    else if (c == 0xE0)
      n = 2, lo = 0xA0;  // no overlong 3-byte forms
    else if (c == 0xED)
      n = 2, hi = 0x9F;  // no surrogates U+D800..U+DFFF
    else if (c >= 0xE1 && c <= 0xEF)
      n = 2;
    else if (c == 0xF0)
      n = 3, lo = 0x90;  // no overlong 4-byte forms
    else if (c >= 0xF1 && c <= 0xF3)
      n = 3;
    else if (c == 0xF4)
      n = 3, hi = 0x8F;  // nothing above U+10FFFF
    else
      return i;  // 80..C1, F5..FF
    if (i + n >= s.size()) return i;
    const auto b1 = static_cast<unsigned char>(s[i + 1]);
    if (b1 < lo || b1 > hi) return i;
    for (std::size_t k = 2; k <= n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return i;
    i += n + 1;
  }
  return std::string_view::npos;
}

namespace {

/// The code point of the well-formed UTF-8 sequence at s[i] (first_invalid_utf8 said so) and its length.
std::pair<char32_t, std::size_t> code_point_at(std::string_view s, std::size_t i) {
  const auto b = static_cast<unsigned char>(s[i]);
  const std::size_t n = b < 0x80 ? 1 : b < 0xE0 ? 2 : b < 0xF0 ? 3 : 4;
  char32_t cp = n == 1 ? b : n == 2 ? b & 0x1F : n == 3 ? b & 0x0F : b & 0x07;
  for (std::size_t k = 1; k < n && i + k < s.size(); ++k)
    cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
  return {cp, n};
}

}  // namespace

bool is_control(char32_t cp) {
  return cp < 0x20 || (cp >= 0x7F && cp <= 0x9F) || cp == 0x061C || cp == 0x200E || cp == 0x200F ||
         cp == 0x2028 || cp == 0x2029 || (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069);
}

std::optional<char32_t> first_control(std::string_view s, bool allow_tab_newline) {
  std::size_t i = 0;
  while (i < s.size()) {
    if (static_cast<unsigned char>(s[i]) >= 0x80 && first_invalid_utf8(s.substr(i, 4)) == 0) return U'\uFFFD';
    const auto [cp, n] = code_point_at(s, i);
    if (is_control(cp) && !(allow_tab_newline && (cp == '\t' || cp == '\n'))) return cp;
    i += n;
  }
  return std::nullopt;
}

std::size_t code_points(std::string_view s) {
  std::size_t n = 0, i = 0;
  while (i < s.size()) {
    const bool bad = static_cast<unsigned char>(s[i]) >= 0x80 && first_invalid_utf8(s.substr(i, 4)) == 0;
    i += bad ? 1 : code_point_at(s, i).second;
    ++n;
  }
  return n;
}

std::string quoted_for_message(std::string_view s, std::size_t max_chars) {
  std::string out = "\"";
  std::size_t chars = 0, i = 0;
  while (i < s.size()) {
    if (++chars > max_chars) {
      out += "…";
      break;
    }
    const bool bad = static_cast<unsigned char>(s[i]) >= 0x80 && first_invalid_utf8(s.substr(i, 4)) == 0;
    const auto [cp, n] = bad ? std::pair<char32_t, std::size_t>{U'\uFFFD', 1} : code_point_at(s, i);
    out += is_control(cp) || bad ? fmt::format("\\u{:04X}", static_cast<unsigned>(cp))
                                 : std::string(s.substr(i, n));
    i += n;
  }
  return out + "\"";
}

std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80 && first_invalid_utf8(s.substr(i, 4)) == 0) {
      out += fmt::format("\\x{:02X}", c);
      ++i;
      continue;
    }
    const auto [cp, n] = code_point_at(s, i);
    if (cp == '\t' || cp == '\n' || !is_control(cp))
      out.append(s.substr(i, n));
    else if (cp < 0x80)
      out += fmt::format("\\x{:02X}", static_cast<unsigned>(cp));
    else
      out += fmt::format("\\u{:04X}", static_cast<unsigned>(cp));
    i += n;
  }
  return out;
}

std::string spreadsheet_safe(std::string_view cell) {
  if (cell.empty()) return std::string(cell);
  const char c = cell.front();
  if (c != '=' && c != '+' && c != '-' && c != '@' && c != '\t' && c != '\r') return std::string(cell);
  if (c == '-' || c == '+') {
    // A plain number ("-1.5", "+2e5") is data, not a formula.
    std::string s(cell);
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    if (end != s.c_str() + 1 && *end == '\0' && s.find_first_not_of("+-0123456789.eE") == std::string::npos)
      return s;
  }
  std::string quoted(1, '\'');
  quoted += cell;
  return quoted;
}

std::string why_not_plain_name(std::string_view name) {
  if (name.empty()) return "the name is empty";
  if (name.front() == '.') return "the name starts with \".\" (\".\", \"..\" and hidden names are refused)";
  if (name.find('/') != std::string_view::npos) return "the name contains \"/\"";
  if (first_invalid_utf8(name) != std::string_view::npos) return "the name is not valid UTF-8";
  if (const auto cp = first_control(name))
    return fmt::format("the name contains the control character U+{:04X}", static_cast<unsigned>(*cp));
  if (name.size() > 200) return "the name is longer than 200 bytes";
  if (name == "index.csv" || name == "index.pdf")
    return "the name is that of the batch index (index.csv, index.pdf) beside the case folders";
  return "";
}

}  // namespace hstcad

namespace hstcad {

bool is_iso_date(std::string_view d) {
  if (d.size() != 10) return false;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (i == 4 || i == 7 ? d[i] != '-' : !std::isdigit(static_cast<unsigned char>(d[i]))) return false;
  const auto num = [&](std::size_t at, std::size_t n) {
    int v = 0;
    for (std::size_t i = at; i < at + n; ++i) v = v * 10 + (d[i] - '0');
    return v;
  };
  const int y = num(0, 4), mo = num(5, 2), da = num(8, 2);
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  const int days[12] = {31, leap ? 29 : 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return mo >= 1 && mo <= 12 && da >= 1 && da <= days[mo - 1];
}

}  // namespace hstcad
