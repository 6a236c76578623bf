#!/usr/bin/env bash
# A private single-node Slurm cluster on this machine, and a suite run through it:
#   bash scripts/slurm_test.sh [VSPLAN_BINARY] [SUITE]
# Starts munged, slurmctld and slurmd (state, sockets, logs and config in a temporary folder, on free ports,
# as root, without systemd), runs `vsplan bench SUITE --out M --slurm 4` (a 4-task array and a merge job that
# depends on it), waits for the merge, compares M/runs.csv with an unsharded `--jobs 2` run (timing columns
# aside), then resubmits (nothing to rerun: the merge only). Everything it started is stopped by pid at the end,
# also on failure; it never touches a service it did not start.
# Without slurm-wlm it tries `apt-get install -y slurm-wlm munge` (root only); if that fails it prints why and
# exits 0 (skipped). Called by scripts/test.sh (the README test command).
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$(pwd)
VS=$(realpath "${1:-build/vsplan}")
SUITE=$(realpath "${2:-bench/suites/random.yaml}")
TASKS=4

skip() { echo "slurm_test: SKIPPED: $*"; exit 0; }
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  [ "$(id -u)" -eq 0 ] || skip "slurm-wlm is not installed and this is not root"
  echo "slurm_test: installing slurm-wlm munge"
  if ! DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends slurm-wlm munge \
      > /tmp/slurm_test_apt.log 2>&1; then
    skip "apt-get install slurm-wlm munge failed: $(tail -n 1 /tmp/slurm_test_apt.log)"
  fi
fi
[ "$(id -u)" -eq 0 ] || skip "the private cluster runs its daemons as root (SlurmUser=root)"

T=$(mktemp -d /tmp/vsplan-slurm.XXXXXX)
cleanup() {
  local rc=$?
  set +e
  if [ -n "${SLURM_CONF:-}" ] && command -v scancel >/dev/null; then scancel --quiet --user=root >/dev/null 2>&1; fi
  # Stop what we started, by the pids our daemons wrote, and nothing else.
  for d in slurmd slurmctld munged; do
    if [ -s "$T/$d.pid" ]; then
      pid=$(cat "$T/$d.pid")
      kill "$pid" 2>/dev/null
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null
    fi
  done
  if [ $rc -ne 0 ]; then
    echo "slurm_test: FAILED (exit $rc); daemon logs:"
    for f in "$T"/*.log "$T"/work/*.slurm/logs/*.log; do [ -f "$f" ] && { echo "== $f"; tail -n 20 "$f"; }; done
  fi
  rm -rf "$T"
  exit $rc
}
trap cleanup EXIT

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
CTLD_PORT=$(free_port)
SLURMD_PORT=$(free_port)
while [ "$SLURMD_PORT" = "$CTLD_PORT" ]; do SLURMD_PORT=$(free_port); done
HOST=$(hostname)
MEM=$(awk '/MemTotal/ { m = int($2 / 1024) - 1024; print (m > 1024 ? m : 1024) }' /proc/meminfo)
CPUS=$(nproc)

dd if=/dev/urandom of="$T/munge.key" bs=1024 count=1 2>/dev/null
chmod 400 "$T/munge.key"
munged --socket="$T/munge.sock" --key-file="$T/munge.key" --pid-file="$T/munged.pid" \
  --log-file="$T/munged.log" --seed-file="$T/munged.seed" --force
mkdir -p "$T/state" "$T/spool" "$T/work"
cat > "$T/slurm.conf" <<EOF
ClusterName=vsplantest
SlurmctldHost=$HOST
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/munge
AuthInfo=socket=$T/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName=$HOST CPUs=$CPUS RealMemory=$MEM State=UNKNOWN
PartitionName=vsplan Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do
  sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed)' && break
  sleep 0.2
done
sinfo -h -o '%T' | grep -qE '^(idle|mixed)' || { echo "slurm_test: the node did not come up"; exit 1; }
echo "slurm_test: private cluster up on $HOST (ports $CTLD_PORT, $SLURMD_PORT; $CPUS cpus; state in $T)"

# The reference: the same suite unsharded on this machine.
t0=$(date +%s.%N)
"$VS" bench "$SUITE" --out "$T/work/whole" --jobs 2 > "$T/whole.log" 2>&1
t1=$(date +%s.%N)

# The suite as a Slurm array of 4 shards (one cpu each, so that 2 tasks run at a time on 2 cores) + a merge.
cd "$T/work"
t2=$(date +%s.%N)
"$VS" bench "$SUITE" --out merged --slurm $TASKS --slurm-cpus 1 --slurm-mem 500M --slurm-time 00:20:00 | tee "$T/submit.log"
ARRAY=$(sed -n 's/^slurm: array job \([0-9]*\).*/\1/p' "$T/submit.log")
MERGE=$(sed -n 's/^slurm: merge job \([0-9]*\).*/\1/p' "$T/submit.log")
[ -n "$ARRAY" ] && [ -n "$MERGE" ] || { echo "slurm_test: no job ids printed"; exit 1; }
for _ in $(seq 1200); do
  [ -z "$(squeue -h -j "$ARRAY,$MERGE" 2>/dev/null)" ] && break
  sleep 0.5
done
t3=$(date +%s.%N)
[ -z "$(squeue -h -j "$ARRAY,$MERGE" 2>/dev/null)" ] || { echo "slurm_test: jobs still queued after 10 min"; exit 1; }
[ -f merged/manifest.json ] || { echo "slurm_test: the merge job wrote no merged/manifest.json"; cat merged.slurm/logs/merge.log; exit 1; }
for i in $(seq $TASKS); do
  n=$(($(wc -l < "merged.slurm/shards/s$i/runs.csv") - 1))
  echo "slurm_test: shard $i/$TASKS: $n rows (log merged.slurm/logs/task-$i.log: $(tail -n 1 "merged.slurm/logs/task-$i.log"))"
done
python3 "$REPO/scripts/compare_runs.py" "$T/work/whole/runs.csv" merged/runs.csv
python3 -c "import sys; print('slurm_test: wall time: array of %s tasks + merge %.1f s (submit to merged), '
  '--jobs 2 on this machine %.1f s' % (sys.argv[1], float(sys.argv[3]) - float(sys.argv[2]),
  float(sys.argv[5]) - float(sys.argv[4])))" $TASKS "$t2" "$t3" "$t0" "$t1"

# Resubmitting: every shard complete, so only the merge runs again.
"$VS" bench "$SUITE" --out merged --slurm $TASKS --slurm-cpus 1 --slurm-mem 500M | tee "$T/resubmit.log"
grep -q "0 of $TASKS shards to run" "$T/resubmit.log" || { echo "slurm_test: resubmission reran shards"; exit 1; }
MERGE2=$(sed -n 's/^slurm: merge job \([0-9]*\).*/\1/p' "$T/resubmit.log")
for _ in $(seq 600); do [ -z "$(squeue -h -j "$MERGE2" 2>/dev/null)" ] && break; sleep 0.5; done
python3 "$REPO/scripts/compare_runs.py" "$T/work/whole/runs.csv" merged/runs.csv
echo "slurm_test: PASSED (array job $ARRAY, merge job $MERGE, re-merge job $MERGE2)"
