#!/usr/bin/env bash
# Exploring 1008 alternatives: Table 5.1's task with 3 motor types x 4 drives (direct and
# reductors of N = 2, 4, 6) x 3 pumps x 28 system pressures (100 to 235 bar), -j 2: every one
# designed and, when feasible, simulated on the linear models (the large-signal model is switched
# off: this is the design + linear-runs figure of issue 12); no --dossiers (hyperfine medians).
#   bench/explore.sh [HSTCAD_BINARY]     (default: build/test/hstcad)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-$root/build/test/hstcad}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
pressures="$(seq 100 5 235 | sed 's/.*/"& bar"/' | paste -sd, -)"
{
  sed -n '1,/^\[explore\]/{/^\[explore\]/!p}' "$root/examples/table51-explore.toml"
  cat <<TOML
[dynamics.large_signal]
enabled = false

[explore]
motor_types = ["radial_piston", "axial_piston", "gear"]
direct_drive = true
pump_types = ["axial_piston", "radial_piston"]
pump_constructions = ["swash_plate", "bent_axis"]
system_pressures = [$pressures]
TOML
  for n in 2 4 6; do
    printf '\n[[explore.reductor]]\nratio = %s\ninertia_load_side = "0.3 kg*m2"\ninertia_motor_side = "0.1 kg*m2"\n' "$n"
    printf 'viscous_friction = "0.01 N*m*s/rad"\ndry_friction = "0.5 N*m"\n'
  done
} >"$work/explore1008.toml"
"$bin" explore "$work/explore1008.toml" --out "$work/check" -j 2 | head -n 1
hyperfine -w 1 -r "${RUNS:-5}" -N --export-json "$work/explore.json" \
  "$bin explore $work/explore1008.toml --out $work/out -j 2"
grep -o '"median": *[0-9.eE+-]*' "$work/explore.json" | awk -F': *' '
  { printf "median, 1008 alternatives at -j 2: %.2f s (target < 10 s)\n", $2 }'
