#!/usr/bin/env bash
# bench.sh --slurm --submit on a real Slurm: a single-node cluster on this machine (munged,
# slurmctld and slurmd as root, with their own key, configuration, ports and folders under the
# work folder, started here and stopped on exit) runs a small sweep as a job array plus the
# dependent collect job; its summary.csv must match a local run of the same jobs (GNU parallel):
# the same jobs, statuses and tree sizes, and the same trajectories (h5py, every /trajectory
# dataset equal; one planner thread, so the runs are deterministic).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" "$@"
need_python
need_parallel
need_info_csv
[[ $(id -u) -eq 0 ]] || skip "starting slurmctld and slurmd needs root"
for daemon in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$daemon" >/dev/null 2>&1 || skip "$daemon is not installed (Debian packages slurm-wlm and munge)"
done

cluster=$WORK/cluster
mkdir -p "$cluster"/{state,spool,log,munge}
chmod 700 "$cluster/munge"
# A key of our own: the machine's /etc/munge/munge.key is left alone.
head -c 1024 /dev/urandom >"$cluster/munge/munge.key"
chmod 400 "$cluster/munge/munge.key"
node=$(hostname -s)
port=$((20000 + RANDOM % 20000))
export SLURM_CONF=$cluster/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=dcgplan-test
SlurmctldHost=$node
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$cluster/munge/munge.socket
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=$cluster/state
SlurmdSpoolDir=$cluster/spool
SlurmctldPidFile=$cluster/slurmctld.pid
SlurmdPidFile=$cluster/slurmd.pid
SlurmctldLogFile=$cluster/log/slurmctld.log
SlurmdLogFile=$cluster/log/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
NodeName=$node CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

stop_cluster() {
  local pidfile
  for pidfile in "$cluster/slurmd.pid" "$cluster/slurmctld.pid" "$cluster/munge/munged.pid"; do
    [[ -s $pidfile ]] && kill "$(cat "$pidfile")" 2>/dev/null || true
  done
}
trap stop_cluster EXIT

why_not() {  # what the daemons said, when the cluster does not come up
  echo "--- slurmctld.log" >&2; tail -n 20 "$cluster/log/slurmctld.log" >&2 2>/dev/null || true
  echo "--- slurmd.log" >&2; tail -n 20 "$cluster/log/slurmd.log" >&2 2>/dev/null || true
  fail "$*"
}

munged --socket="$cluster/munge/munge.socket" --pid-file="$cluster/munge/munged.pid" \
  --log-file="$cluster/munge/munged.log" --seed-file="$cluster/munge/seed" \
  --key-file="$cluster/munge/munge.key" --force || fail "munged did not start"
slurmctld -f "$SLURM_CONF" || why_not "slurmctld did not start"
slurmd -f "$SLURM_CONF" || why_not "slurmd did not start"
for _ in $(seq 60); do
  sinfo -h -N -o '%T' 2>/dev/null | grep -qx idle && break
  sleep 1
done
sinfo -h -N -o '%T' | grep -qx idle || why_not "the node did not become idle within 60 s"

# The sweep: two scenarios, two seeds, one thread each.
scenarios="$SRC/tests/data/scenarios/one_arm.yaml $SRC/scenarios/benchmark1.yaml"
sweep=(--scenarios "$scenarios" --seeds 1-2 --threads 1 --time-limit 60)
on_slurm=$WORK/on-slurm
expect_rc 0 "$BENCH" "${sweep[@]}" --slurm --submit --out "$on_slurm"
grep -q "submitted job array" "$WORK/last.out" || fail "bench.sh did not say it submitted the array"
# Wait for the array and the collect job to leave the queue.
for _ in $(seq 300); do
  [[ -z $(squeue -h -o '%i') ]] && break
  sleep 1
done
[[ -z $(squeue -h -o '%i') ]] || why_not "jobs still queued after 300 s: $(squeue -h)"
[[ -s $on_slurm/summary.csv ]] || why_not "the collect job wrote no summary.csv (slurm-collect-*.out: $(cat "$on_slurm"/slurm-collect-*.out 2>/dev/null))"

local_run=$WORK/local
expect_rc 0 "$BENCH" "${sweep[@]}" --jobs 2 --out "$local_run"

compare=$(cat <<'PYEOF'
import csv, sys, h5py, numpy as np
slurm_dir, local_dir = sys.argv[1:3]
def rows(d):
    with open(d + "/summary.csv") as f:
        return {r["job"]: r for r in csv.DictReader(f)}
a, b = rows(slurm_dir), rows(local_dir)
if sorted(a) != sorted(b) or len(a) != 4:
    print("jobs differ:", sorted(a), sorted(b)); sys.exit(1)
for job in sorted(a):
    for column in ("status", "tree_nodes", "exit_code"):
        if a[job][column] != b[job][column]:
            print(job, column, a[job][column], "!=", b[job][column]); sys.exit(1)
    if a[job]["status"] != "solved":
        print(job, "not solved:", a[job]["status"]); sys.exit(1)
    with h5py.File(f"{slurm_dir}/{job}.h5", "r") as fa, h5py.File(f"{local_dir}/{job}.h5", "r") as fb:
        for name in fa["trajectory"]:
            x, y = fa["trajectory"][name][()], fb["trajectory"][name][()]
            if x.shape != y.shape or not np.array_equal(x, y):
                print(job, "/trajectory/" + name, "differs"); sys.exit(1)
print(len(a), "jobs: the same status, tree size and trajectory on Slurm and locally")
PYEOF
)
expect_rc 0 "$PY" -c "$compare" "$on_slurm" "$local_run"
cat "$WORK/last.out"
