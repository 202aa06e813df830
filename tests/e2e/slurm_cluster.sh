# A real single-node Slurm cluster on this machine, as root: munged, slurmctld and slurmd
# with a generated slurm.conf in a temporary folder, partition "test". Sourced by
# tests/e2e/slurm_farm.sh and tools/bench/farm_chunks.sh:
#   slurm_cluster_up WORK   brings it up in WORK (SLURM_CONF exported) and installs an
#                           EXIT trap that stops the daemons by pid, always
#   slurm_wait_idle [S]     waits until the queue is empty (at most S seconds, default 180)

slurm_cluster_down() {
  local pids=() f i
  for f in "$slurm_dir/slurmd.pid" "$slurm_dir/slurmctld.pid" "$slurm_dir/munged.pid"; do
    [ -f "$f" ] && pids+=("$(cat "$f")")
  done
  [ ${#pids[@]} -eq 0 ] && return 0
  kill "${pids[@]}" 2> /dev/null || true
  for i in $(seq 1 50); do kill -0 "${pids[@]}" 2> /dev/null || return 0; sleep 0.2; done
  kill -9 "${pids[@]}" 2> /dev/null || true
}

slurm_cluster_up() {
  slurm_dir=$1
  rm -rf "$slurm_dir"; mkdir -p "$slurm_dir"/{state,spool,log}; chmod 755 "$slurm_dir"
  trap slurm_cluster_down EXIT
  local d=$slurm_dir host port i
  dd if=/dev/urandom of="$d/munge.key" bs=128 count=1 2> /dev/null; chmod 600 "$d/munge.key"
  munged --force -S "$d/munge.sock" --key-file="$d/munge.key" --pid-file="$d/munged.pid" \
    --log-file="$d/log/munged.log" --seed-file="$d/munge.seed"
  host=$(hostname)
  port=$(( 20000 + RANDOM % 20000 ))
  cat > "$d/slurm.conf" <<CONF
ClusterName=speechface-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$d/munge.sock
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldPort=$port
SlurmdPort=$(( port + 1 ))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$d/slurm.conf
  slurmctld -f "$SLURM_CONF"
  slurmd -f "$SLURM_CONF"
  for i in $(seq 1 30); do sinfo -h -o %T 2> /dev/null | grep -q idle && break; sleep 1; done
  sinfo -h -o %T | grep -q idle || { echo "FAILED: the node never came up"; cat "$d/log/"*.log; exit 1; }
}

slurm_wait_idle() {
  local i
  for i in $(seq 1 "${1:-180}"); do [ -z "$(squeue -h)" ] && return 0; sleep 1; done
  echo "FAILED: jobs still queued after ${1:-180} s"; squeue; exit 1
}
