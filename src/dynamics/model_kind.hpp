// The two linear models of a design (thesis §4.2): without and with pressure compensation. One
// name table (to_string) for every output that prints them: results.json, the CSV files, the
// dossier, the findings (issue 24: the words were compared as strings in 13 files).
#pragma once

#include <fmt/format.h>

#include <array>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

namespace hstcad::dynamics {

enum class model_kind {
  uncompensated,  ///< eq. 4.22, K_p = 0
  compensated,    ///< eq. 4.27, the pressure compensation at K_p
};

/// Both, in the order every output lists them.
inline constexpr std::array<model_kind, 2> model_kinds{model_kind::uncompensated, model_kind::compensated};

/// "uncompensated" or "compensated": the word of the case file's `models`, results.json and the CSVs.
inline std::string to_string(model_kind m) {
  return m == model_kind::compensated ? "compensated" : "uncompensated";
}

inline std::ostream& operator<<(std::ostream& os, model_kind m) {
  return os << to_string(m);
}

/// The model a word names, or none: what hstcad reads back from results.json.
inline std::optional<model_kind> model_kind_of(std::string_view word) {
  if (word == "uncompensated") return model_kind::uncompensated;
  if (word == "compensated") return model_kind::compensated;
  return std::nullopt;
}

}  // namespace hstcad::dynamics

/// fmt prints a model by its word, with the usual width and alignment.
template <>
struct fmt::formatter<hstcad::dynamics::model_kind> : fmt::formatter<std::string_view> {
  template <class FormatContext>
  auto format(hstcad::dynamics::model_kind m, FormatContext& ctx) const {
    return fmt::formatter<std::string_view>::format(to_string(m), ctx);
  }
};
