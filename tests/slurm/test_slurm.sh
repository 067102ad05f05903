#!/usr/bin/env bash
# The job-array recipe (scripts/slurm/) against a real Slurm on this machine: munged, slurmctld and slurmd started
# here as root with a minimal slurm.conf (one node, CPUs=2, proctrack/linuxproc, task/none) and everything in a
# temporary folder; an array of 3 shards and the afterok merge submitted with --wait; the merged state must equal
# a local run with the same layout (--split 3) byte for byte, and so must an integrate array's merged CSV data and
# a render array's merged image.
# Only the daemons started here are stopped, by their pid files. If they cannot start, the test fails with their
# logs.
#   tests/slurm/test_slurm.sh STOCHSPEC_BINARY SOURCE_DIR
set -euo pipefail
stochspec=$1 src=$2
tmp=$(mktemp -d /tmp/stochspec-slurm-XXXXXX)
node=$(hostname -s)
# Ports of this run only, so that two checkouts testing at once do not meet.
base=$((20000 + ($$ % 20000)))

logs() {
  for f in "$tmp"/*.log "$tmp"/{shards,merged,ishards,imerged,rshards,rmerged}/slurm-*.out; do
    [ -f "$f" ] && { echo "---- $f"; tail -n 40 "$f"; }
  done
}
stop() {
  for d in slurmd slurmctld munged; do
    [ -f "$tmp/$d.pid" ] || continue
    pid=$(cat "$tmp/$d.pid")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
}
fail() {
  echo "test_slurm: FAILED: $*" >&2
  logs >&2
  exit 1
}
trap 'stop; rm -rf "$tmp"' EXIT

# munge first: its own key, socket and pid file.
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 600 "$tmp/munge.key"
mkdir -m 700 "$tmp/munge"
munged --force --key-file="$tmp/munge.key" --socket="$tmp/munge/munge.sock" --pid-file="$tmp/munged.pid" \
  --log-file="$tmp/munged.log" --seed-file="$tmp/munge/seed" || fail "munged did not start"

mkdir -p "$tmp/state" "$tmp/spool" "$tmp/shards" "$tmp/merged"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=stochspec-test
SlurmctldHost=$node(127.0.0.1)  # the address too: the test must not depend on the host name resolving
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -f "$SLURM_CONF" -i || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 100); do
  sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 0.2
done
sinfo -h -o %t | grep -qE '^(idle|mix|alloc)' || fail "the node did not come up: $(sinfo 2>&1)"

args=(spectrum -s jitter -n 64 -m 10 -r 32 --seed 7)
export STOCHSPEC=$stochspec
"$src/scripts/slurm/submit.sh" 3 "$tmp/shards" "$tmp/merged" --wait -- "${args[@]}" \
  > "$tmp/submit.out" 2> "$tmp/submit.log" || fail "the array or the merge failed: $(cat "$tmp/submit.log")"
# Slurm's merge wrote the outputs (its EXR must be the local run's); the same shards merged here give the fp64
# state to compare.
"$stochspec" "${args[@]}" --split 3 --keep-state --out "$tmp/local" 2> "$tmp/local.log" || fail "the local run failed"
"$stochspec" merge "$tmp"/shards/*.shard-*-of-3.state --keep-state --out "$tmp/remerged" 2>> "$tmp/local.log" ||
  fail "merging the array's shards failed"
ls "$tmp"/shards/*.shard-*-of-3.state | wc -l | grep -qx 3 || fail "the array did not write 3 shards"
cmp "$tmp/merged/jitter.exr" "$tmp/local/jitter.exr" || fail "Slurm's merged EXR differs from the local run's"
python3 - "$tmp/remerged/jitter.state" "$tmp/local/jitter.state" <<'PY' || fail "the merged state differs from the local run's"
import struct, sys
def state(path):
    b = open(path, "rb").read()
    header = 16 + 4 + 4 + 8 + 8
    count, manifest = struct.unpack_from("<QQ", b, 24)
    return count, b[header + manifest:-4]
a, b = state(sys.argv[1]), state(sys.argv[2])
sys.exit(0 if a == b else 1)
PY
# integrate shards (with the task's --resume, as every verb): the merged CSV's data is the local run's.
integrate=(integrate -s jitter --integrand I -n 4 9 16 -m 4 --instances 2)
mkdir -p "$tmp/ishards" "$tmp/imerged"
"$src/scripts/slurm/submit.sh" 3 "$tmp/ishards" "$tmp/imerged" --wait -- "${integrate[@]}" \
  > "$tmp/isubmit.out" 2> "$tmp/isubmit.log" || fail "the integrate array or its merge failed: $(cat "$tmp/isubmit.log")"
"$stochspec" "${integrate[@]}" --split 3 --out "$tmp/ilocal" 2>> "$tmp/local.log" || fail "the local integrate failed"
cmp <(grep -v '^#' "$tmp/imerged/integrate.csv") <(grep -v '^#' "$tmp/ilocal/integrate.csv") ||
  fail "Slurm's merged integrate.csv differs from the local run's"
# render shards (with --resume, as every task) of a 6×4 scene: the merged EXR is the local --split 3 render's.
cat > "$tmp/scene.toml" <<'SCENE'
name = "slurm"
[camera]
position = [0, 1, 4]
target = [0, 0, 0]
fov = 40
resolution = [6, 4]
[[sphere]]
center = [0, 0, 0]
radius = 0.8
albedo = [0.8, 0.8, 0.8]
[[light]]
type = "point"
position = [2, 3, 2]
intensity = [10, 10, 10]
SCENE
render=(render "$tmp/scene.toml" -s sobol.owen --spp 5 --no-reference)
mkdir -p "$tmp/rshards" "$tmp/rmerged"
"$src/scripts/slurm/submit.sh" 3 "$tmp/rshards" "$tmp/rmerged" --wait -- "${render[@]}" \
  > "$tmp/rsubmit.out" 2> "$tmp/rsubmit.log" || fail "the render array or its merge failed: $(cat "$tmp/rsubmit.log")"
"$stochspec" "${render[@]}" --split 3 --out "$tmp/rlocal" 2>> "$tmp/local.log" || fail "the local render failed"
cmp "$tmp/rmerged/slurm-sobol.owen-5spp.exr" "$tmp/rlocal/slurm-sobol.owen-5spp.exr" ||
  fail "Slurm's merged render differs from the local run's"
echo "test_slurm: 3 shards on Slurm $(sinfo -V | cut -d' ' -f2), merged with afterok: bitwise the local --split 3 run" \
  "(spectrum state, integrate CSV, render EXR)"
