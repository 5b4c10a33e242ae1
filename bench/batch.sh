#!/usr/bin/env bash
# Batch throughput: 100 generated variants of the examples, -j 1 against -j 2 (hyperfine medians).
#   bench/batch.sh [HSTCAD_BINARY]     (default: build/test/hstcad)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-$root/build/test/hstcad}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/cases"
# Variants: the three examples with the rated pressure and the line lengths scaled.
i=0
for ex in "$root"/examples/*.toml; do
  for k in $(seq 1 34); do
    ((i < 100)) || break
    name="$(basename "$ex" .toml)-v$k"
    sed -e "s/^length = \"\([0-9.]*\) m\"/length = \"\1$k m\"/" "$ex" > "$work/cases/$name.toml"
    i=$((i + 1))
  done
done
echo "cases: $(ls "$work/cases" | wc -l)"
hyperfine -w 0 -r "${RUNS:-3}" -N --export-markdown "$work/batch.md" --export-json "$work/batch.json" \
  "$bin batch $work/cases --out $work/out1 -j 1 --force" \
  "$bin batch $work/cases --out $work/out2 -j 2 --force"
cat "$work/batch.md"
# Medians and their ratio: the machine is shared, the mean is pulled by the slowest run.
grep -o '"median": *[0-9.eE+-]*' "$work/batch.json" | awk -F': *' '
  { m[NR] = $2 }
  END { printf "median -j 1: %.2f s, -j 2: %.2f s, ratio -j 2 / -j 1: %.3f (target <= 0.6)\n", m[1], m[2], m[2] / m[1] }'
