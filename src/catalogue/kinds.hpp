// The kinds of components that appear as words in case files and catalogues, each with a
// parse_/to_string pair. An unknown word is an error that lists the accepted ones.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hstcad {

enum class motor_type { gear, radial_piston, axial_piston };
enum class pump_type { gear, vane, axial_piston, radial_piston };
enum class pump_control { fixed, variable };
/// How an axial piston pump sets its displacement: Q = K_q·tan φ (swash plate, eq. 4.14) or
/// Q = K_q·sin φ (bent axis, eq. 4.15); `none` for pumps that are not axial piston.
enum class pump_construction { none, swash_plate, bent_axis };
/// The thesis's three cylinder data blocks (Appendix D): types "A,B", "C,D,F" and "E".
enum class cylinder_type { ab, cdf, e };
/// Open circuit with a directional valve (Fig. 3.1) or closed HST circuit (Fig. 3.2).
enum class circuit_kind { open, closed };
enum class actuator_kind { cylinder, motor };

std::string to_string(motor_type v);
std::string to_string(pump_type v);
std::string to_string(pump_control v);
std::string to_string(pump_construction v);
std::string to_string(cylinder_type v);
std::string to_string(circuit_kind v);
std::string to_string(actuator_kind v);

std::optional<motor_type> parse_motor_type(std::string_view s);
std::optional<pump_type> parse_pump_type(std::string_view s);
std::optional<pump_control> parse_pump_control(std::string_view s);
std::optional<pump_construction> parse_pump_construction(std::string_view s);
std::optional<cylinder_type> parse_cylinder_type(std::string_view s);
std::optional<circuit_kind> parse_circuit_kind(std::string_view s);
std::optional<actuator_kind> parse_actuator_kind(std::string_view s);

/// The accepted words of each enum, for messages and "did you mean" hints.
std::vector<std::string> words_motor_type();
std::vector<std::string> words_pump_type();
std::vector<std::string> words_pump_control();
std::vector<std::string> words_pump_construction();
std::vector<std::string> words_cylinder_type();
std::vector<std::string> words_circuit_kind();
std::vector<std::string> words_actuator_kind();

}  // namespace hstcad
