#!/usr/bin/env python3
"""Reads hstcad's output files as another tool would, and fails on anything such a tool would trip on.

usage: read_outputs.py [--schema SCHEMA.json] FILE...

- *.json: parsed with Python's json module (NaN and Infinity refused) and validated against SCHEMA
  (JSON Schema, with every error reported).
- *.csv: parsed with Python's csv module in strict mode (RFC 4180: comma, double quotes doubled,
  CRLF or LF). Checked: a header of unique snake_case ASCII names; the columns that the file's
  documentation (docs/results.md) lists, in its order; every row as long as the header; every
  number column a finite number or, where the documentation allows it, empty; no text cell that a
  spreadsheet would run as a formula.

It prints one JSON object to stdout, {file: {"header": [...], "rows": [[cell, ...], ...]}} for
each CSV file, for the caller to check values in (tests/other_tool.hpp reads it): rows as arrays, which
is half the text of objects with the column names in every row. Problems go to stderr; the exit code is 1 if
there are any.
"""
import csv
import json
import math
import re
import sys

# The columns of each CSV file (docs/results.md): name -> "text", "number" (may be empty) or
# "number!" (never empty), "integer!" or "flag!" (0 or 1).
LOSSES = {
    "id": "text", "label": "text", "flow_m3_s": "number!", "length_m": "number", "t_joints": "integer",
    "l_joints": "integer", "inner_diameter_m": "number", "velocity_m_s": "number", "reynolds": "number",
    "regime": "text", "friction_factor": "number", "k_pipe": "number", "k_joints": "number",
    "k_contraction": "number", "k_expansion": "number", "coefficient_pa_s2_m6": "number", "dp_pa": "number",
    "return_side": "flag!",
}
TRANSIENTS = {
    "scenario": "text", "model": "text", "simulation": "text", "t_s": "number!", "speed_rad_s": "number",
    "load_pressure_pa": "number", "flow_m3_s": "number", "speed_deviation_rad_s": "number",
    "load_pressure_deviation_pa": "number", "flow_deviation_m3_s": "number", "relief_open": "flag!",
    "line_a_pressure_gauge_pa": "number", "line_b_pressure_gauge_pa": "number", "swivel_angle_rad": "number",
    "relief_flow_m3_s": "number", "makeup_flow_m3_s": "number", "charge_relief_return_m3_s": "number",
}
INDEX = {
    "case": "text", "status": "text", "circuit": "text", "actuator_id": "text", "pump_id": "text",
    "pump_pressure_pa": "number", "relief_setting_pa": "number", "shaft_power_w": "number",
    "damping_ratio_uncompensated": "number", "damping_ratio_compensated": "number",
    "worst_overshoot_pct": "number", "max_relief_energy_j": "number",
    "relief_energy_excluded_runs": "text", "max_relief_energy_large_signal_j": "number", "runs_beyond_ratings": "number", "errors": "number",
    "warnings": "number", "dossier": "text", "exit_code": "integer!",
    "message": "text",
}
FREQUENCY = {
    "model": "text", "transfer_function": "text", "gain_unit": "text", "omega_rad_s": "number!",
    "magnitude_db_re_gain_unit": "number", "phase_deg": "number", "discrete_magnitude_db_re_gain_unit": "number",
    "discrete_phase_deg": "number",
}
ALTERNATIVES = {
    "rank": "integer", "alternative": "text!", "motor_type": "text", "drive": "text", "reductor_ratio": "number",
    "pump_type": "text", "pump_construction": "text", "system_pressure_pa": "number!", "motor_id": "text",
    "pump_id": "text", "feasible": "flag!", "on_front": "flag!", "dominated_by": "integer",
    "pump_displacement_m3_per_rad": "number", "motor_displacement_m3_per_rad": "number",
    "shaft_power_w": "number", "overall_efficiency": "number", "installed_displacement_m3_per_rad": "number",
    "tightest_rule_margin": "number", "damping_ratio_uncompensated": "number",
    "damping_ratio_compensated": "number", "worst_overshoot_uncompensated_pct": "number",
    "worst_overshoot_compensated_pct": "number", "relief_energy_uncompensated_j": "number",
    "relief_energy_compensated_j": "number", "speed_droop_compensated_rad_per_s_per_n_m": "number",
    "ls_worst_overshoot_uncompensated_pct": "number", "ls_worst_overshoot_compensated_pct": "number",
    "ls_relief_energy_uncompensated_j": "number", "ls_relief_energy_compensated_j": "number",
    "k_p_rad_per_pa": "number", "tightest_rule": "text", "relief_energy_excluded_runs": "text", "reason": "text",
}
CYCLES = {
    "cycle": "text", "model": "text", "t_s": "number!", "current_deviation_a": "number!",
    "torque_deviation_n_m": "number!", "speed_command_rad_s": "number", "speed_rad_s": "number", "line_a_pressure_gauge_pa": "number",
    "line_b_pressure_gauge_pa": "number", "swivel_angle_rad": "number", "pump_flow_m3_s": "number",
    "relief_flow_m3_s": "number", "prime_mover_power_w": "number", "load_power_w": "number",
}
PRIME_MOVER = {
    "source": "text!", "name": "text", "model": "text!", "t_s": "number!", "prime_mover_speed_rad_s": "number!",
    "prime_mover_torque_n_m": "number!", "anti_stall_factor": "number!",
}
LAYOUTS = {"losses.csv": LOSSES, "transients.csv": TRANSIENTS, "index.csv": INDEX,
           "frequency_response.csv": FREQUENCY, "alternatives.csv": ALTERNATIVES, "cycles.csv": CYCLES,
           "prime_mover.csv": PRIME_MOVER}

problems = []


def problem(where, text):
    problems.append(f"{where}: {text}")


def check_csv(path):
    name = path.rsplit("/", 1)[-1]
    layout = LAYOUTS.get(name)
    if layout is None:
        problem(path, f"no known layout for {name}")
        return None
    with open(path, "rb") as f:
        raw = f.read()
    if raw.startswith(b"\xef\xbb\xbf"):
        problem(path, "starts with a byte-order mark")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        problem(path, f"not UTF-8: {e}")
        return None
    rows = []
    try:
        reader = csv.reader(text.splitlines(keepends=True), strict=True)
        header = next(reader)
        for row in reader:
            rows.append(row)
    except (csv.Error, StopIteration) as e:
        problem(path, f"not RFC 4180 CSV: {e}")
        return None
    if not text.endswith("\n"):
        problem(path, "the last row has no line end")
    for h in header:
        if not h.isascii() or not re.fullmatch(r"[a-z][a-z0-9_]*", h):
            problem(path, f"header {h!r} is not a snake_case ASCII name")
    if len(set(header)) != len(header):
        problem(path, "a header name appears twice")
    if header != list(layout):
        problem(path, f"header {header} is not the documented {list(layout)}")
        return None
    out = []
    for n, row in enumerate(rows, start=2):
        where = f"{path}: row {n}"
        if len(row) != len(header):
            problem(where, f"{len(row)} cells, the header has {len(header)}")
            continue
        for column, cell in zip(header, row):
            kind = layout[column]
            required = kind.endswith("!")
            kind = kind.rstrip("!")
            if kind == "text":
                if cell[:1] in ("=", "+", "-", "@", "\t", "\r"):
                    problem(where, f"{column}: {cell!r} would run as a spreadsheet formula")
                continue
            if cell == "":
                if required:
                    problem(where, f"{column}: empty")
                continue
            if kind == "flag" and cell not in ("0", "1"):
                problem(where, f"{column}: {cell!r} is not 0 or 1")
            elif kind == "integer" and not re.fullmatch(r"-?[0-9]+", cell):
                problem(where, f"{column}: {cell!r} is not an integer")
            else:
                try:
                    x = float(cell)
                except ValueError:
                    problem(where, f"{column}: {cell!r} is not a number")
                    continue
                if not math.isfinite(x):
                    problem(where, f"{column}: {cell!r} is not finite")
        out.append(row)
    return {"header": header, "rows": out}


def check_json(path, schema_path):
    def refuse(token):
        raise ValueError(f"{token} is not JSON")

    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f, parse_constant=refuse)
    except (ValueError, OSError) as e:
        problem(path, f"not JSON: {e}")
        return
    if schema_path is None:
        problem(path, "no --schema given")
        return
    try:
        import jsonschema
    except ImportError:
        problem(path, "cannot check the schema: the Python module jsonschema is missing "
                "(Debian: python3-jsonschema, which scripts/lib.sh installs)")
        return

    with open(schema_path, encoding="utf-8") as f:
        schema = json.load(f)
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    for e in sorted(cls(schema).iter_errors(doc), key=lambda e: list(e.absolute_path)):
        pointer = "/" + "/".join(str(p) for p in e.absolute_path)
        problem(path, f"{pointer}: {e.message}")


def main(argv):
    schema = None
    files = []
    it = iter(argv)
    for a in it:
        if a == "--schema":
            schema = next(it)
        else:
            files.append(a)
    result = {}
    for path in files:
        if path.endswith(".json"):
            check_json(path, schema)
        elif path.endswith(".csv"):
            parsed = check_csv(path)
            if parsed is not None:
                result[path] = parsed
        else:
            problem(path, "neither .json nor .csv")
    # json.dumps encodes in C in one go; json.dump streams through the pure-Python encoder, 20 times
    # slower on a transients.csv of 700 000 rows.
    sys.stdout.write(json.dumps(result))
    for p in problems:
        print(p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
