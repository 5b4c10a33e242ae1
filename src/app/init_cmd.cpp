#include "app/init_cmd.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <ostream>

#include "app/output.hpp"
#include "core/error.hpp"
#include "core/strings.hpp"

namespace hstcad::app {

namespace {

constexpr const char* cylinder_case =
    R"(# An hstcad case: an open circuit driving a differential cylinder through a 4/3
# directional valve (Fig. 3.1 of the thesis). Every key is described, with its range, in
# docs/case-format.md. These values are job EX1 of the thesis (§5.1); change them to your drive.
#
#   hstcad design THIS.toml      select the components, tabulate the losses
#   hstcad dossier THIS.toml     the same, and a design dossier (PDF, PNG, SVG)
#
# A physical quantity is a string with a unit ("100 bar", "0.15 m/s"); a dimensionless value
# is a plain number. hstcad reports every problem of the file at once, as file:line:column.

[case]
title = "Cylinder drive"      # free text, printed in the summary and the dossier
# job = "J-0001"              # a job number or project reference
# date = "2026-12-14"         # ISO date of the design; dates the dossier
# project = "My project"      # the dossier's title block (over the template's)
# designer = "A. Engineer"
# checker = "B. Checker"
# revision = "A"
circuit = "open"              # open: pump, directional valve, cylinder, tank
system_pressure = "100 bar"   # rated system pressure p_s; every rating must reach it

[actuator]
kind = "cylinder"
type = "AB"                   # mounting family: AB, CDF or E (catalogues/cylinders.csv)

[load]
force = "60000 N"             # the load force
friction_factor = 1.15        # cylinder friction as a factor on the force (>= 1)
velocity = "0.15 m/s"         # the maximum extending velocity
stroke = "1200 mm"

[pump]
type = "vane"                 # gear, vane, axial_piston or radial_piston
control = "fixed"             # fixed or variable displacement
speed = "1450 rpm"            # the prime mover's speed

[oil]
viscosity = "40 cSt"          # kinematic viscosity at the working temperature
density = "858.2 kg/m3"
# viscosity_sweep = "20 cSt:100 cSt:9"   # also tabulate the losses at other viscosities

[layout]
tank_height = "2 m"           # tank above the pump inlet (negative if below)

# The five lines: length, and the number of T and L (elbow) joints of each.
[layout.suction]              # L1: tank to pump
length = "4.8 m"
t_joints = 0
l_joints = 2

[layout.delivery]             # L2: pump to directional valve
length = "5.4 m"
t_joints = 1
l_joints = 2

[layout.line_a]               # L3: valve port A to the cylinder head
length = "8.1 m"
t_joints = 0
l_joints = 3

[layout.line_b]               # L4: cylinder rod end to valve port B
length = "12.5 m"
t_joints = 0
l_joints = 3

[layout.return]               # L5: valve port T through the filter to the tank
length = "9.7 m"
t_joints = 1
l_joints = 4

# [rules]                     # the thesis's design constants, overridden one by one
# relief_factor = 1.1         # relief setting = factor x pump pressure
)";

constexpr const char* hst_case =
    R"(# An hstcad case: a closed-circuit hydrostatic transmission (HST): a variable axial piston
# pump driving a fixed motor, with no directional valve (Fig. 3.2 of the thesis), in the charged
# loop as it is built: a charge pump makes up the leakage through check valves (§2.2), both loop
# lines are delivery lines (§2.3.4), with cross-port relief valves, a charge relief and a charge
# filter. Every key is described, with its range, in docs/case-format.md. These values are
# Table 5.1's design No. 1 (a straight drive, 120 bar); change them to your drive.
#
#   hstcad design THIS.toml      select the components, tabulate the losses
#   hstcad simulate THIS.toml    then simulate the step responses (thesis ch. IV)
#   hstcad dossier THIS.toml     all of it as a design dossier (PDF, PNG, SVG)
#
# A physical quantity is a string with a unit ("120 bar", "210 rpm"); a dimensionless value
# is a plain number. hstcad reports every problem of the file at once, as file:line:column.

[case]
title = "HST drive"           # free text, printed in the summary and the dossier
# job = "J-0002"              # a job number or project reference
# date = "2026-12-14"         # ISO date of the design; dates the dossier
# project = "My project"      # the dossier's title block (over the template's)
# designer = "A. Engineer"
# checker = "B. Checker"
# revision = "A"
circuit = "closed"            # a closed HST: pump, motor, pump
loop = "charged"              # charged: as built; "thesis": the thesis program's layout (job 3)
system_pressure = "120 bar"   # rated system pressure p_s; every rating must reach it

[actuator]
kind = "motor"
type = "radial_piston"        # gear, radial_piston or axial_piston

[load]                        # at the load shaft
torque = "36 N*m"             # load torque M_l
speed = "210 rpm"             # the maximum load speed
inertia = "7.9 kg*m2"         # J_l
viscous_friction = "20 N*m*s/rad"   # B_l
dry_friction = "0 N*m"        # M_fl

# [reductor]                  # a gear between motor and load; all five keys, or none
# ratio = 6                   # N = motor speed / load speed
# inertia_load_side = "0.3 kg*m2"
# inertia_motor_side = "0.1 kg*m2"
# viscous_friction = "0.01 N*m*s/rad"
# dry_friction = "0.5 N*m"

[pump]
type = "axial_piston"
control = "variable"          # the simulation needs a variable axial piston pump
construction = "swash_plate"  # swash_plate or bent_axis
speed = "1450 rpm"            # the prime mover's speed

[oil]
viscosity = "40 cSt"
density = "858.2 kg/m3"

[layout]
tank_height = "0.5 m"         # tank above the pump inlet (negative if below)

# The lines of the charged loop: length, and the number of T and L (elbow) joints.
[layout.suction]              # tank to the charge pump
length = "1.0 m"
t_joints = 0
l_joints = 1

[layout.delivery]             # line A, pump to motor: the line the dynamic model's oil volume is in
length = "2.5 m"
t_joints = 1
l_joints = 2

[layout.return]               # line B, motor back to the pump
length = "2.5 m"
t_joints = 1
l_joints = 2

[layout.drain]                # the case drain line, the units' cases to the tank (optional)
length = "3.0 m"
t_joints = 1
l_joints = 2

[rules]                       # the charged loop's design constants, overridden one by one
charge_flow_fraction = 0.1    # charge pump flow over the main pump's maximum flow (§2.2: 10 or 15 %)
# charge_pressure = "20 bar"  # the charge relief setting
# flushing_flow = "5 L/min"   # a loop flushing valve taking this flow from the low line
# loop_lines = "hoses"        # the loop lines from catalogues/hoses.csv instead of tubes.csv

[dynamics]                    # the linear model of thesis ch. IV (hstcad simulate)
operating_speed = "16 rad/s"  # the load speed the steps start from
oil_bulk_modulus = "1.38e9 Pa"
air_fraction = 0.01           # 1 % entrained air (eq. 4.8)
target_damping = 0.7          # tune the pressure compensation gain K_p for this damping ratio
# kp = "0.7e-8 rad/Pa"        # or give K_p itself (not both)
# relief_setting = "130 bar"  # default: the design's relief setting
# step = "1 ms"               # the step size of the simulation

[[dynamics.scenario]]         # one step run; without any, hstcad runs its default steps
name = "u +10 % U_m"
current = "10 %"              # a step in the pump control current, as a share of U_m
duration = "2 s"
# torque = "-10 %"            # and/or a step in the load torque, as a share of M
# models = ["compensated"]    # default: both models
)";

}  // namespace

const std::vector<std::string>& init_kinds() {
  static const std::vector<std::string> k = {"cylinder", "hst"};
  return k;
}

std::string starter_case(const std::string& kind) {
  if (kind == "cylinder") return cylinder_case;
  if (kind == "hst") return hst_case;
  const auto hint = closest_match(kind, init_kinds());
  throw_input({"command line", 0, 0}, "init", '"' + kind + '"',
              fmt::format("unknown kind of case; accepted: {}{}", quoted_list(init_kinds()),
                          hint.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", hint)));
}

void run_init(const init_options& o, std::ostream& out) {
  const std::string text = starter_case(o.kind);
  if (o.file.empty()) {
    out << text;
    return;
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path path(o.file);
  // A folder, or a path ending in "/" (init newdir/ created newdir, then failed with exit 3).
  if (fs::is_directory(path, ec) || !path.has_filename())
    throw_input(
        {printable(o.file), 0, 0}, "", "",
        "is a directory; name the case file to write, e.g. " + printable((path / "case.toml").string()));
  if (fs::exists(fs::symlink_status(path, ec)) && !o.force)
    throw_input({o.file, 0, 0}, "", "",
                "the file exists; hstcad init does not overwrite it (use --force to replace it)");
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  write_atomically(dir.string(), "", {{path.filename().string(), text}});
  out << "wrote " << printable(o.file) << " (" << o.kind << " case); next: hstcad design " << o.file << "\n";
}

}  // namespace hstcad::app
