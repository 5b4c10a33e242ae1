#!/usr/bin/env bash
# A real single-node Slurm on this machine (Debian's slurm-wlm and munge), as CI brings it up:
# munged, slurmctld and slurmd started in the foreground as root, every file of theirs in one
# temporary folder. scripts/slurm-batch then runs a 4-task job array over the examples, 20
# generated cases and the Table 5.1 exploration, and its dependent index job; the outputs must be
# the same files with the same bytes as one run without --shard.
#
#   tests/slurm_test.sh HSTCAD_BINARY SOURCE_DIR
#
# Exit 77 (ctest's SKIP_RETURN_CODE) with the reason where Slurm cannot run here: not root, the
# packages missing, or a daemon that does not come up. Every daemon it started is stopped by the
# pid it recorded, and the temporary folder removed, also on failure.
set -euo pipefail

bin="${1:?usage: slurm_test.sh HSTCAD_BINARY SOURCE_DIR}"
src="${2:?usage: slurm_test.sh HSTCAD_BINARY SOURCE_DIR}"
skip() {
  printf 'SKIP: slurm_test: %s\n' "$*"
  exit 77
}
fail() {
  printf 'FAIL: slurm_test: %s\n' "$*" >&2
  exit 1
}

[ "$(id -u)" -eq 0 ] || skip "not root: munged, slurmctld and slurmd are started as root here"
for tool in munged slurmctld slurmd sbatch squeue sinfo scancel python3; do
  command -v "$tool" >/dev/null ||
    skip "$tool is not installed (Debian packages slurm-wlm and munge; scripts/lib.sh installs them)"
done

work="$(mktemp -d /tmp/hstcad-slurm-test.XXXXXX)"
daemons=()  # "name pid"
cleanup() {
  local rc=$?
  set +e
  if [ -n "${SLURM_CONF:-}" ] && ((${#daemons[@]} > 1)); then
    scancel --user=root >/dev/null 2>&1
    for _ in $(seq 1 30); do
      [ -z "$(squeue -h 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  # In reverse order of starting: slurmd, slurmctld, munged.
  local i name pid
  for ((i = ${#daemons[@]} - 1; i >= 0; i--)); do
    read -r name pid <<<"${daemons[i]}"
    kill -TERM "$pid" 2>/dev/null
    for _ in $(seq 1 40); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.25
    done
    if kill -0 "$pid" 2>/dev/null; then
      echo "slurm_test: $name ($pid) did not stop on TERM: killed" >&2
      kill -KILL "$pid" 2>/dev/null
    fi
    wait "$pid" 2>/dev/null
  done
  if ((rc != 0 && rc != 77)); then
    for f in "$work"/log/*.log "$work"/run/slurm-logs/*.out; do
      [ -f "$f" ] && { echo "== $f"; tail -n 30 "$f"; }
    done >&2
  fi
  rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

started() {  # started NAME PID LOG: record the daemon, and check it is still running a moment later
  daemons+=("$1 $2")
  sleep 0.5
  kill -0 "$2" 2>/dev/null || { tail -n 20 "$3" >&2; skip "$1 exited at once (log above)"; }
}

# munge: its own key, socket, pid, seed and log in the temporary folder.
mkdir -p "$work/munge" "$work/log" "$work/state" "$work/spool" "$work/run"
chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --foreground --force --socket="$work/munge/socket" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/munged.seed" \
  --log-file="$work/log/munged.log" >>"$work/log/munged.log" 2>&1 &
started munged $! "$work/log/munged.log"

# Two free ports on the loopback interface for slurmctld and slurmd.
read -r ctld_port d_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
node="$(hostname -s)"
cat >"$work/slurm.conf" <<EOF
ClusterName=hstcadtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1,sched_min_interval=100000
ReturnToService=2
MpiDefault=none
KillWait=5
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=30 State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -i >>"$work/log/slurmctld.log" 2>&1 &
started slurmctld $! "$work/log/slurmctld.log"
slurmd -D -N "$node" >>"$work/log/slurmd.log" 2>&1 &
started slurmd $! "$work/log/slurmd.log"
for _ in $(seq 1 60); do
  [ "$(sinfo -h -N -o '%t' 2>/dev/null)" = idle ] && break
  sleep 0.5
done
[ "$(sinfo -h -N -o '%t' 2>/dev/null)" = idle ] ||
  { tail -n 20 "$work/log/slurmctld.log" "$work/log/slurmd.log" >&2; skip "the node did not come up idle in 30 s"; }
echo "slurm_test: a one-node cluster is up ($node, $(nproc) CPUs, ports $ctld_port and $d_port)"

# The cases: the examples and 9 variants of them (other line lengths), 16 cases over 4 shards of
# 4 (round robin puts each example's variants in different shards), and an exploration. It was
# 20 variants, 27 cases, which took 34 s of CI's Release suite for no other path through the code.
cd "$work/run"
mkdir cases
cp "$src"/examples/*.toml cases/
i=0
for ex in "$src"/examples/hst-design1.toml "$src"/examples/hst-design2.toml "$src"/examples/ex1-cylinder.toml; do
  for k in $(seq 1 3); do
    ((i < 9)) || break
    sed -e "s/^length = \"\([0-9.]*\) m\"/length = \"\1$k m\"/" "$ex" >"cases/$(basename "$ex" .toml)-v$k.toml"
    i=$((i + 1))
  done
done
ncases="$(ls cases | wc -l)"
export SOURCE_DATE_EPOCH=1700000000
opts=(--png-dpi 40)

# One run without --shard.
"$bin" batch cases --out ref -j 2 "${opts[@]}" >/dev/null
"$bin" explore cases/table51-explore.toml --out ref -j 2 --dossiers 1 "${opts[@]}" >/dev/null

# The same as a 4-task array and its index job.
ids="$("$src/scripts/slurm-batch" -n 4 --out sharded --hstcad "$bin" --time 10 --logs slurm-logs \
  -- batch cases "${opts[@]}" -- explore cases/table51-explore.toml --dossiers 1 "${opts[@]}" | tail -n 1)"
read -r array_id index_id <<<"$ids"
echo "slurm_test: submitted array $array_id and index job $index_id over $ncases cases"
for _ in $(seq 1 600); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  if squeue -h -o '%r' 2>/dev/null | grep -q DependencyNeverSatisfied; then
    fail "a shard failed, so the index job can never run"
  fi
  sleep 0.5
done
[ -z "$(squeue -h)" ] || fail "the jobs did not finish in 300 s: $(squeue -h)"
# Each of the 4 tasks ran as a shard of 4, and the index job after them.
for k in 0 1 2 3; do
  grep -q "^hstcad shard $k/4 on " "slurm-logs/shard-${array_id}_$k.out" || fail "task $k did not run as shard $k/4"
done
grep -q "^$ncases cases, 0 failed; index:" "slurm-logs/index-$index_id.out" || fail "the index job did not index $ncases cases"
grep -q "^wrote sharded/table51-explore-explore/ from its shards" "slurm-logs/index-$index_id.out" ||
  fail "the index job did not assemble the exploration"

# Byte for byte: the same files, each with the same bytes.
(cd ref && find . -type f | sort) >ref.files
(cd sharded && find . -type f | sort) >sharded.files
diff ref.files sharded.files >&2 || fail "the sharded run wrote other files than the unsharded one (diff above)"
n=0
while IFS= read -r f; do
  cmp "ref/$f" "sharded/$f" || fail "$f differs"
  n=$((n + 1))
done <ref.files
[ "$(grep -c '/dossier.pdf$' ref.files)" -ge "$((ncases + 2))" ] || fail "fewer dossiers than cases"
echo "slurm_test: $n files, the same bytes with 4 Slurm shards and the index job as without --shard"
