#!/usr/bin/env bash
# A one-node SLURM cluster on this machine, for tests: munged, slurmctld and
# slurmd on localhost, everything private, so it touches no system service and
# several can coexist: the configuration and logs under DIR; the key, sockets,
# spool, state and pid files under a short temporary folder (mktemp -d
# /tmp/brc.XXXXXX, named in DIR/short), because a Unix socket's path must fit
# in 108 bytes and DIR may lie deep in a checkout.
#
#   tests/slurm_cluster.sh start DIR   start it; prints `export SLURM_CONF=...`
#   tests/slurm_cluster.sh stop DIR    stop the daemons started by `start DIR`
#   tests/slurm_cluster.sh check       exit 0 if the tools are installed
#
# Exit 77 from start: the cluster cannot run here (the reason is printed and
# written to DIR/why); the calling test reports it as skipped.
set -euo pipefail
cmd=${1:-}
dir=${2:-}
SKIP=77

need() {
  for t in munged slurmctld slurmd sbatch squeue scontrol sinfo; do
    command -v "$t" >/dev/null 2>&1 || [ -x "/usr/sbin/$t" ] || { echo "slurm_cluster: $t is not installed (scripts/bootstrap installs slurm-wlm and munge)"; return 1; }
  done
}
PATH=$PATH:/usr/sbin

skip() {
  echo "slurm_cluster: cannot run a SLURM cluster here: $*" | tee "$dir/why" >&2
  stop_daemons
  exit $SKIP
}

stop_daemons() {
  # Only the daemons this script started, by the pid files it wrote, then
  # their short folder (only one of ours: /tmp/brc.*).
  local short
  short=$(cat "$dir/short" 2>/dev/null) || return 0
  for p in slurmd slurmctld munged; do
    f="$short/run/$p.pid"
    [ -f "$f" ] || continue
    pid=$(cat "$f")
    if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
    rm -f "$f"
  done
  case "$short" in /tmp/brc.*) rm -rf "$short" ;; esac
  rm -f "$dir/short"
}

# Two free TCP ports on the loopback interface for slurmctld and slurmd.
free_ports() {
  /usr/bin/python3 - <<'EOF'
import socket
ss = []
for _ in range(2):
    s = socket.socket(); s.bind(("127.0.0.1", 0)); ss.append(s)
print(" ".join(str(s.getsockname()[1]) for s in ss))
EOF
}

case "$cmd" in
check) need ;;
start)
  [ -n "$dir" ] || { echo "usage: $0 start DIR" >&2; exit 2; }
  need || exit $SKIP
  dir=$(mkdir -p "$dir" && cd "$dir" && pwd)
  # Daemons left by a run that was killed before its stop (a ctest timeout).
  stop_daemons
  rm -rf "$dir/log"
  mkdir -p "$dir/log"
  short=$(mktemp -d /tmp/brc.XXXXXX)
  echo "$short" >"$dir/short"
  mkdir -p "$short/run" "$short/state" "$short/spool" "$short/munge"
  chmod 700 "$short/munge"
  # munge: a fresh key, its own socket.
  dd if=/dev/urandom of="$short/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$short/munge/munge.key"
  sock="$short/munge/munge.socket"
  munged --force --key-file="$short/munge/munge.key" --socket="$sock" \
         --pid-file="$short/run/munged.pid" --log-file="$dir/log/munged.log" \
         --seed-file="$short/munge/munge.seed" >"$dir/log/munged.out" 2>&1 ||
    skip "munged did not start: $(tail -n 3 "$dir/log/munged.out" "$dir/log/munged.log" 2>/dev/null | tr '\n' ' ')"
  for _ in $(seq 50); do [ -S "$sock" ] && break; sleep 0.1; done
  [ -S "$sock" ] || skip "munged made no socket ($(tail -n 3 "$dir/log/munged.log" 2>/dev/null | tr '\n' ' '))"
  read -r ctl_port d_port < <(free_ports)
  cpus=$(nproc)
  mem=$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)
  cat >"$dir/slurm.conf" <<EOF
# Written by tests/slurm_cluster.sh: a one-node test cluster on localhost.
ClusterName=breccia-test
SlurmctldHost=localhost
SlurmctldPort=$ctl_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
StateSaveLocation=$short/state
SlurmdSpoolDir=$short/spool
SlurmctldPidFile=$short/run/slurmctld.pid
SlurmdPidFile=$short/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MaxArraySize=10001
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=600
KillWait=5
Waittime=0
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -c -f "$SLURM_CONF" >"$dir/log/slurmctld.out" 2>&1 ||
    skip "slurmctld did not start: $(tail -n 5 "$dir/log/slurmctld.out" "$dir/log/slurmctld.log" 2>/dev/null | tr '\n' ' ')"
  slurmd -f "$SLURM_CONF" -N localhost >"$dir/log/slurmd.out" 2>&1 ||
    skip "slurmd did not start: $(tail -n 5 "$dir/log/slurmd.out" "$dir/log/slurmd.log" 2>/dev/null | tr '\n' ' ')"
  # The node must register and become idle.
  for _ in $(seq 150); do
    st=$(sinfo -h -n localhost -o %T 2>/dev/null || true)
    case "$st" in idle*|mix*|alloc*) break ;; esac
    for p in slurmctld slurmd; do
      f="$short/run/$p.pid"
      if [ -f "$f" ] && ! kill -0 "$(cat "$f")" 2>/dev/null; then
        skip "$p exited: $(grep -iE 'error|fatal' "$dir/log/$p.log" 2>/dev/null | tail -n 3 | tr '\n' ' ')"
      fi
    done
    sleep 0.2
  done
  case "$st" in idle*|mix*|alloc*) ;; *)
    skip "the node did not become idle within 30 s (state '$st'): $(grep -iE 'error|fatal' "$dir/log/slurmd.log" "$dir/log/slurmctld.log" 2>/dev/null | tail -n 4 | tr '\n' ' ')" ;;
  esac
  echo "export SLURM_CONF=$SLURM_CONF"
  ;;
stop)
  [ -n "$dir" ] || { echo "usage: $0 stop DIR" >&2; exit 2; }
  dir=$(cd "$dir" 2>/dev/null && pwd) || exit 0
  stop_daemons
  ;;
*) echo "usage: $0 start DIR | stop DIR | check" >&2; exit 2 ;;
esac
