#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for tests and trials of the job-array path
# (docs/cluster.md). Everything lives under DIR: slurm.conf, controller state, slurmd spool, logs,
# and a munged of its own (own key, socket, pid and log), so it collides neither with a system
# munged/slurm nor with another cluster started by this script in another DIR.
#
#   scripts/slurm-local.sh start DIR    start munged, slurmctld, slurmd; wait until the node is idle;
#                                       print `export SLURM_CONF=DIR/slurm.conf` (the only stdout line)
#   scripts/slurm-local.sh stop DIR     cancel the cluster's jobs, then stop exactly the daemons this
#                                       script started in DIR (by pid) and wait until they have exited
#   scripts/slurm-local.sh status DIR   say which daemons run and show sinfo
#
# Needs root and Debian's slurm-wlm + munge (scripts/install-deps.sh). `start` is idempotent (a
# running cluster in DIR is reused) and repairs a stale DIR (dead daemons, old state, stale pid
# files or sockets are cleared; leftover daemons of that DIR are stopped first).
# Exit codes: 0 done, 1 failure (with the log tails), 2 usage, 3 `status`: not running,
# 77 cannot run here (not root, or slurm-wlm/munge missing): ctest's SKIP_RETURN_CODE.
# Environment: SLURM_LOCAL_WAIT (s, default 60) bounds every wait.
set -euo pipefail

prog=slurm-local.sh
wait_s=${SLURM_LOCAL_WAIT:-60}

say() { echo "$prog: $*" >&2; }
die() { say "$*"; exit 1; }
usage() { echo "usage: $prog start DIR | stop DIR | status DIR" >&2; exit 2; }

[ $# -eq 2 ] || usage
cmd=$1
case $cmd in start | stop | status) ;; *) usage ;; esac
[ -n "$2" ] || usage

if [ "$(id -u)" -ne 0 ]; then
  say "cannot run here: needs root (slurmd runs the jobs as root; SlurmUser=root)"
  exit 77
fi
missing=""
for c in munged munge unmunge slurmctld slurmd sinfo squeue scancel sbatch flock hostname; do
  command -v "$c" >/dev/null 2>&1 || missing="$missing $c"
done
if [ -n "$missing" ]; then
  say "cannot run here: missing$missing (apt-get install slurm-wlm munge: scripts/install-deps.sh)"
  exit 77
fi

if [ "$cmd" != start ] && [ ! -d "$2" ]; then
  say "$2: no such folder (no cluster there)"
  [ "$cmd" = status ] && exit 3
  exit 0
fi
mkdir -p "$2"
D=$(cd "$2" && pwd -P)
conf=$D/slurm.conf
sock=$D/munge/munge.socket
# A Unix socket path holds at most 107 bytes.
[ ${#sock} -le 100 ] || die "$D: path too long for munged's socket ($sock, ${#sock} bytes > 100); use a shorter DIR"

# One start/stop/status at a time per DIR.
exec 9>"$D/.lock"
flock -w "$wait_s" 9 || die "$D: another $prog holds $D/.lock for more than ${wait_s}s"

daemons=(slurmd slurmctld munged)  # stop order: the node first, munged last
daemon_pidfile() {
  case $1 in
    munged) echo "$D/munge/munged.pid" ;;
    slurmctld) echo "$D/run/slurmctld.pid" ;;
    slurmd) echo "$D/run/slurmd.pid" ;;
  esac
}
# Every command line this script starts names $D; a pid is "ours" only if its process still
# runs, is not a zombie, and its command line names $D (so a recycled pid is never ours).
alive_ours() {
  local pid=$1 state
  [[ $pid =~ ^[0-9]+$ ]] || return 1
  [ -r "/proc/$pid/cmdline" ] || return 1
  state=$(awk '{print $3}' "/proc/$pid/stat" 2>/dev/null || true)
  [ -n "$state" ] && [ "$state" != Z ] || return 1
  tr '\0' ' ' <"/proc/$pid/cmdline" | grep -qF -- "$D/"
}
# The pid of our running daemon NAME, or nothing. Looks at our own record (started/NAME.pid,
# written at start; the daemons delete their pid files when they exit) and at the daemon's file.
our_pid() {
  local f pid
  for f in "$D/started/$1.pid" "$(daemon_pidfile "$1")"; do
    pid=$(cat "$f" 2>/dev/null || true)
    if alive_ours "$pid"; then echo "$pid"; return 0; fi
  done
  return 1
}
node_state() { SLURM_CONF=$conf sinfo -h -N -o %T 2>/dev/null | head -1; }

tail_logs() {
  local f
  for f in "$D/log/slurmctld.log" "$D/log/slurmd.log" "$D/munge/munged.log"; do
    [ -f "$f" ] || continue
    echo "---- last lines of $f" >&2
    tail -n 15 "$f" >&2
  done
}

# Waits until process PID has exited (or is a zombie); returns 1 after SECS.
wait_exit() {
  local pid=$1 secs=$2 end
  end=$((SECONDS + secs))
  while alive_ours "$pid"; do
    [ $SECONDS -lt $end ] || return 1
    sleep 0.1
  done
}

stop_all() {
  local name pid ids end stopped=0
  if pid=$(our_pid slurmctld); then
    ids=$(SLURM_CONF=$conf squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ' || true)
    if [ -n "${ids// /}" ]; then
      say "cancelling jobs $ids"
      # shellcheck disable=SC2086  # a list of job ids
      SLURM_CONF=$conf scancel $ids 2>/dev/null || true
      end=$((SECONDS + wait_s))
      while [ -n "$(SLURM_CONF=$conf squeue -h -o %A 2>/dev/null || true)" ] && [ $SECONDS -lt $end ]; do sleep 0.2; done
      [ -z "$(SLURM_CONF=$conf squeue -h -o %A 2>/dev/null || true)" ] || say "jobs still listed after ${wait_s}s; stopping anyway"
    fi
  fi
  for name in "${daemons[@]}"; do
    if pid=$(our_pid "$name"); then
      kill -TERM "$pid" 2>/dev/null || true
      if ! wait_exit "$pid" "$wait_s"; then
        say "$name (pid $pid) still running ${wait_s}s after SIGTERM: SIGKILL"
        kill -KILL "$pid" 2>/dev/null || true
        wait_exit "$pid" 10 || die "$name (pid $pid) survived SIGKILL"
      fi
      say "stopped $name (pid $pid)"
      stopped=$((stopped + 1))
    fi
    rm -f "$D/started/$name.pid" "$(daemon_pidfile "$name")"
  done
  rm -f "$sock" "$sock.lock"
  [ $stopped -gt 0 ] || say "nothing was running in $D"
}

# A free TCP port below the kernel's ephemeral range, not the one in $1. Ports in use (any
# state) come from /proc/net/tcp*, in hex.
free_port() {
  local lo=20000 hi port used
  hi=$(awk '{print $1 - 1}' /proc/sys/net/ipv4/ip_local_port_range 2>/dev/null || echo 32767)
  [ "$hi" -gt $((lo + 1000)) ] || { lo=10000; hi=19999; }
  used=$(awk 'FNR > 1 {split($2, a, ":"); print a[2]}' /proc/net/tcp /proc/net/tcp6 2>/dev/null | sort -u)
  for _ in $(seq 200); do
    port=$((lo + (RANDOM * 32768 + RANDOM) % (hi - lo + 1)))
    [ "$port" != "${1:-}" ] || continue
    grep -qx "$(printf '%04X' "$port")" <<<"$used" || { echo "$port"; return 0; }
  done
  die "no free TCP port found in $lo-$hi"
}

write_conf() {
  local node=$1 ctld_port=$2 d_port=$3 cpus mem
  cpus=$(nproc)
  mem=$(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo)
  cat >"$conf" <<EOF
# Written by scripts/slurm-local.sh: a single-node cluster for tests (docs/cluster.md).
ClusterName=tanglelocal
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool
SlurmctldPidFile=$D/run/slurmctld.pid
SlurmdPidFile=$D/run/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
# No cgroups (containers, CI): track processes through /proc, no task binding.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
# Stock Slurm may hold a batch job up to 3 s before scheduling it (batch_sched_delay), on every
# wave of an array: 26 s instead of 11 s for 20 trivial tasks two at a time here (docs/cluster.md).
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
# CPUs and memory below come from nproc and /proc/meminfo; trust them over slurmd's own probe.
SlurmdParameters=config_overrides
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
# For tests only: up to 4 jobs share a core, so a job array's %M cap (not the CPU count) is what
# limits how many of its tasks run at once on a small machine. Never time anything here.
PartitionName=oversubscribed Nodes=$node Default=NO MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
EOF
}

# Starts daemon NAME (command line in the remaining arguments) and records its pid.
start_daemon() {
  local name=$1 pidfile pid end
  shift
  pidfile=$(daemon_pidfile "$name")
  rm -f "$pidfile"
  "$@" 9>&- >>"$D/log/$name.start.log" 2>&1 || { tail_logs; tail -n 5 "$D/log/$name.start.log" >&2; stop_all; die "$name did not start: $*"; }
  end=$((SECONDS + wait_s))
  until pid=$(cat "$pidfile" 2>/dev/null) && alive_ours "$pid"; do
    if [ $SECONDS -ge $end ]; then
      tail_logs
      stop_all
      die "$name wrote no live pid to $pidfile within ${wait_s}s"
    fi
    sleep 0.05
  done
  echo "$pid" >"$D/started/$name.pid"
}

start() {
  local all=1 name node ctld_port d_port end state=""
  for name in "${daemons[@]}"; do our_pid "$name" >/dev/null || all=0; done
  if [ $all -eq 1 ] && [ -f "$conf" ]; then
    state=$(node_state)
    case $state in
      idle | mixed | allocated | completing)
        say "already running in $D (node $state)"
        echo "export SLURM_CONF=$conf"
        return 0
        ;;
    esac
  fi
  # Stale or partial: stop what is left of ours, start afresh.
  if [ -f "$conf" ] || [ -d "$D/started" ]; then
    say "$D holds a stale or partial cluster: clearing it"
    stop_all
  fi
  rm -rf "$D/state" "$D/spool" "$D/run" "$D/munge" "$D/log"
  mkdir -p "$D/state" "$D/spool" "$D/run" "$D/munge" "$D/log" "$D/started"
  # munged wants its socket folder and every parent executable by all; key readable by root only.
  chmod 0755 "$D" "$D/munge"
  mungekey --create --keyfile="$D/munge/munge.key" 2>/dev/null ||
    dd if=/dev/urandom of="$D/munge/munge.key" bs=1024 count=1 status=none
  chmod 0600 "$D/munge/munge.key"
  start_daemon munged munged --socket="$sock" --key-file="$D/munge/munge.key" --pid-file="$D/munge/munged.pid" \
    --log-file="$D/munge/munged.log" --seed-file="$D/munge/munged.seed"
  munge -S "$sock" -n | unmunge -S "$sock" >/dev/null 2>&1 || { tail_logs; stop_all; die "munged at $sock does not answer"; }

  node=$(hostname -s)
  ctld_port=$(free_port)
  d_port=$(free_port "$ctld_port")
  write_conf "$node" "$ctld_port" "$d_port"
  start_daemon slurmctld slurmctld -c -f "$conf"
  start_daemon slurmd slurmd -c -f "$conf"

  end=$((SECONDS + wait_s))
  while state=$(node_state); [ "$state" != idle ]; do
    if [ $SECONDS -ge $end ]; then
      say "node $node not idle after ${wait_s}s (sinfo state: ${state:-no answer})"
      tail_logs
      stop_all
      exit 1
    fi
    sleep 0.1
  done
  say "cluster up in $D: node $node idle ($(nproc) CPUs), slurmctld port $ctld_port, slurmd port $d_port"
  echo "export SLURM_CONF=$conf" | tee "$D/env"
}

status() {
  local name pid n=0
  for name in munged slurmctld slurmd; do
    if pid=$(our_pid "$name"); then
      echo "$name: running (pid $pid)"
      n=$((n + 1))
    else
      echo "$name: not running"
    fi
  done
  if [ $n -gt 0 ] && our_pid slurmctld >/dev/null; then
    SLURM_CONF=$conf sinfo || true
    SLURM_CONF=$conf squeue || true
  fi
  [ $n -eq 3 ] && return 0
  [ $n -eq 0 ] && return 3
  return 1
}

case $cmd in
  start) start ;;
  stop) stop_all ;;
  status) status ;;
esac
