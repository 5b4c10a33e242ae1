// libFuzzer target: the unit and quantity parser. Any input must either parse or be rejected
// with a parse_error; any other exception, a crash, a hang or a sanitizer report is a finding,
// and so is an accepted value that is not a finite number.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "units/units.hpp"

namespace {

namespace units = hstcad::units;
namespace dim = units::dim;

constexpr units::dimension dimensions[] = {
    dim::none,
    dim::length,
    dim::pressure,
    dim::rotational_speed,
    dim::torque,
    dim::displacement,
    dim::kinematic_viscosity,
    dim::viscous_friction,
    dim::volume_flow,
    dim::loss_coefficient,
    dim::angle_per_pressure,
};

void require(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const auto& d : dimensions) {
    try {
      const units::quantity q = units::parse_quantity(text, d);
      require(q.dims == d && std::isfinite(q.value) && std::isfinite(q.si));
    } catch (const units::parse_error&) {
      // A clean rejection.
    }
  }
  try {
    const units::unit u = units::parse_unit(text);
    require(std::isfinite(u.scale) && u.scale != 0.0);
    (void)units::name_of(u.dims);
    (void)units::si_unit_of(u.dims);
    (void)units::examples_for(u.dims);
    (void)units::to_si(1.0, text, u.dims);
  } catch (const units::parse_error&) {
  }
  return 0;
}
