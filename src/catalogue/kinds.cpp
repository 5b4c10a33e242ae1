#include "catalogue/kinds.hpp"

#include <array>
#include <utility>

namespace hstcad {

namespace {

template <class E, std::size_t N>
using table = std::array<std::pair<E, const char*>, N>;

constexpr table<motor_type, 3> motor_types{{{motor_type::gear, "gear"},
                                            {motor_type::radial_piston, "radial_piston"},
                                            {motor_type::axial_piston, "axial_piston"}}};
constexpr table<pump_type, 4> pump_types{{{pump_type::gear, "gear"},
                                          {pump_type::vane, "vane"},
                                          {pump_type::axial_piston, "axial_piston"},
                                          {pump_type::radial_piston, "radial_piston"}}};
constexpr table<pump_control, 2> pump_controls{
    {{pump_control::fixed, "fixed"}, {pump_control::variable, "variable"}}};
constexpr table<pump_construction, 3> pump_constructions{{{pump_construction::none, "none"},
                                                          {pump_construction::swash_plate, "swash_plate"},
                                                          {pump_construction::bent_axis, "bent_axis"}}};
constexpr table<cylinder_type, 3> cylinder_types{
    {{cylinder_type::ab, "AB"}, {cylinder_type::cdf, "CDF"}, {cylinder_type::e, "E"}}};
constexpr table<circuit_kind, 2> circuit_kinds{
    {{circuit_kind::open, "open"}, {circuit_kind::closed, "closed"}}};
constexpr table<actuator_kind, 2> actuator_kinds{
    {{actuator_kind::cylinder, "cylinder"}, {actuator_kind::motor, "motor"}}};

template <class E, std::size_t N>
std::string name(const table<E, N>& t, E v) {
  for (const auto& [e, s] : t)
    if (e == v) return s;
  return "?";
}
template <class E, std::size_t N>
std::optional<E> parse(const table<E, N>& t, std::string_view word) {
  for (const auto& [e, s] : t)
    if (word == s) return e;
  return std::nullopt;
}
template <class E, std::size_t N>
std::vector<std::string> words(const table<E, N>& t) {
  std::vector<std::string> out;
  for (const auto& [e, s] : t) out.emplace_back(s);
  return out;
}

}  // namespace

#define HSTCAD_ENUM_FUNCTIONS(type, tbl)                 \
  std::string to_string(type v) {                        \
    return name(tbl, v);                                 \
  }                                                      \
  std::optional<type> parse_##type(std::string_view s) { \
    return parse(tbl, s);                                \
  }                                                      \
  std::vector<std::string> words_##type() {              \
    return words(tbl);                                   \
  }

HSTCAD_ENUM_FUNCTIONS(motor_type, motor_types)
HSTCAD_ENUM_FUNCTIONS(pump_type, pump_types)
HSTCAD_ENUM_FUNCTIONS(pump_control, pump_controls)
HSTCAD_ENUM_FUNCTIONS(pump_construction, pump_constructions)
HSTCAD_ENUM_FUNCTIONS(cylinder_type, cylinder_types)
HSTCAD_ENUM_FUNCTIONS(circuit_kind, circuit_kinds)
HSTCAD_ENUM_FUNCTIONS(actuator_kind, actuator_kinds)

#undef HSTCAD_ENUM_FUNCTIONS

}  // namespace hstcad
