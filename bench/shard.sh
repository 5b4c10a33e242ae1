#!/usr/bin/env bash
# Sharding overhead: a 100-case batch (the variants of bench/batch.sh) at -j 2, once without
# --shard and once as 4 shards run one after another and the index step (hyperfine medians, of
# the wall time and of the CPU time, user + system, which another load on the machine changes
# less). PNG pages at PNG_DPI (default 30): the cheaper a case, the larger the shards' share.
#   bench/shard.sh [HSTCAD_BINARY]     (default: build/test/hstcad)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-$root/build/test/hstcad}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/cases"
i=0
for ex in "$root"/examples/ex1-cylinder.toml "$root"/examples/hst-design1.toml "$root"/examples/hst-design2.toml; do
  for k in $(seq 1 34); do
    ((i < 100)) || break
    sed -e "s/^length = \"\([0-9.]*\) m\"/length = \"\1$k m\"/" "$ex" >"$work/cases/$(basename "$ex" .toml)-v$k.toml"
    i=$((i + 1))
  done
done
echo "cases: $(ls "$work/cases" | wc -l)"
dpi="--png-dpi ${PNG_DPI:-30}"
shards="for k in 0 1 2 3; do $bin batch $work/cases --out $work/sharded -j 2 $dpi --force --shard \$k/4 >/dev/null || exit; done; $bin index $work/sharded >/dev/null"
hyperfine -w "${WARMUP:-1}" -r "${RUNS:-5}" --export-json "$work/shard.json" \
  -n unsharded "$bin batch $work/cases --out $work/one -j 2 $dpi --force" \
  -n "4 shards + index" "$shards"
diff -r "$work/one" "$work/sharded" >/dev/null && echo "the same files and bytes"
python3 - "$work/shard.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["results"]
wall = [x["median"] for x in r]
# hyperfine keeps the mean CPU time of the runs (user, system), not each run's.
cpu = [x["user"] + x["system"] for x in r]
print(f"median wall: unsharded {wall[0]:.2f} s, 4 shards + index {wall[1]:.2f} s, ratio {wall[1] / wall[0]:.3f} (target <= 1.1)")
print(f"mean CPU:    unsharded {cpu[0]:.2f} s, 4 shards + index {cpu[1]:.2f} s, ratio {cpu[1] / cpu[0]:.3f}")
PY
