#!/usr/bin/env bash
# slurm_cluster.sh — graspd-slurm on a real Slurm cluster. Starts a single-machine cluster from
# Debian's munge and slurm-wlm packages (munged, slurmctld, slurmd) with a generated
# configuration in a temporary folder (its own munge key and socket, free ports, no system-wide
# file touched), then:
#   - a 4-shard sweep through graspd-slurm --wait: the merged records equal the unsharded run's
#     byte for byte;
#   - shard 2 deleted and resubmitted alone: the same records again;
#   - the paper's experiment as 2 data shards, merged, its learning stage as 2 grid shards,
#     combined on the cluster: the same results.json as the unsharded experiment; grid shard 1
#     deleted and resubmitted alone: the same again.
# Stops the daemons and removes the folder at the end, whatever happened.
#
#   tests/slurm/slurm_cluster.sh GRASPD_BINARY SOURCE_DIR
#
# Exit 77 (ctest: skipped) with the reason when Slurm or munge is not installed, the test does
# not run as root (the cluster's daemons and jobs run as root), or the cluster does not come up.
set -euo pipefail
graspd="$1"
source_dir="$2"
skip() { echo "SKIP: $*"; exit 77; }
for tool in munged mungekey slurmctld slurmd sbatch sinfo scancel; do
  command -v "$tool" >/dev/null ||
    skip "$tool is not installed (setup.sh installs slurmctld slurmd slurm-client munge)"
done
[ "$(id -u)" = 0 ] || skip "the test cluster runs slurmd and its jobs as root; run as root"

tmp="$(mktemp -d /tmp/graspd_slurm.XXXXXX)"
chmod 700 "$tmp"
cleanup() {
  set +e
  [ -f "$tmp/slurm.conf" ] && SLURM_CONF="$tmp/slurm.conf" scancel --quiet --user root 2>/dev/null
  for pid_file in "$tmp/slurmd.pid" "$tmp/slurmctld.pid"; do
    [ -f "$pid_file" ] && kill "$(cat "$pid_file")" 2>/dev/null
  done
  [ -S "$tmp/munge/munge.sock" ] && munged --stop --socket="$tmp/munge/munge.sock" >/dev/null 2>&1
  sleep 1
  rm -rf "$tmp"
}
trap cleanup EXIT
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/log"
chmod 700 "$tmp/munge"
mungekey --create --keyfile="$tmp/munge/munge.key" --force
chmod 600 "$tmp/munge/munge.key"
munged --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.sock" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/seed"

free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
host="$(hostname -s)"
cat >"$tmp/slurm.conf" <<CONF
ClusterName=graspdtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# Dependent jobs start within a second or two, not at the next of the minute-long scheduling passes.
SchedulerParameters=sched_interval=1
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=graspd Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -c -f "$SLURM_CONF" || skip "slurmctld did not start (see its log above)"
slurmd -f "$SLURM_CONF" || skip "slurmd did not start"
for _ in $(seq 60); do
  [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && break
  sleep 1
done
if [ "$(sinfo -h -o %T 2>/dev/null)" != idle ]; then
  tail -20 "$tmp/log/slurmctld.log" "$tmp/log/slurmd.log" || true
  skip "the single-machine cluster did not come up within 60 s"
fi
echo "cluster up (${SECONDS} s): $(sinfo -h -o '%P %D %T %c CPUs')"

submit="$source_dir/clients/slurm/graspd-slurm"
sweep=(sweep --object can --object hammer --points 3 --angle-set 4 --cache-dir "$tmp/hulls")
"$graspd" "${sweep[@]}" --out "$tmp/whole.jsonl" 2>/dev/null >/dev/null
"$submit" --shards 4 --cpus-per-task 1 --dir "$tmp/sweep" --graspd "$graspd" --wait -- "${sweep[@]}"
cmp "$tmp/whole.jsonl" "$tmp/sweep/records.jsonl"
echo "ok (${SECONDS} s): 4 shards on Slurm merged into the unsharded records ($(wc -l <"$tmp/whole.jsonl") attempts)"

rm "$tmp/sweep/shards/shard-2.jsonl"
"$submit" --resubmit 2 --dir "$tmp/sweep" --wait
cmp "$tmp/whole.jsonl" "$tmp/sweep/records.jsonl"
echo "ok (${SECONDS} s): shard 2 resubmitted alone, the same records"

# shellcheck disable=SC2054  # "dch,roll" is one argument
experiment=(experiment --paper --rows dch,roll --bootstrap 200 --cache-dir "$tmp/hulls")
"$graspd" "${experiment[@]}" --out "$tmp/whole_report" >/dev/null 2>&1
"$submit" --shards 2 --grid-shards 2 --cpus-per-task 1 --merge-cpus-per-task 2 \
  --dir "$tmp/experiment" \
  --graspd "$graspd" --wait -- "${experiment[@]}"
cmp "$tmp/whole_report/results.json" "$tmp/experiment/report/results.json"
echo "ok (${SECONDS} s): the experiment as 2 data shards and 2 grid shards on the cluster: the same results.json"

rm -r "$tmp/experiment/grid/grid-1.grid.json" "$tmp/experiment/report"
"$submit" --resubmit-grid 1 --dir "$tmp/experiment" --wait
cmp "$tmp/whole_report/results.json" "$tmp/experiment/report/results.json"
echo "ok (${SECONDS} s): grid shard 1 resubmitted alone, the same results.json"
