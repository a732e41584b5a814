#!/usr/bin/env bash
# A one-node Slurm cluster on this machine (Debian's slurm-wlm and munge), for trying and testing
# scripts/sweep.sh --slurm. Everything (munge key and socket, slurm.conf, state, logs, pid files)
# lives under STATE_DIR; nothing under /etc is touched and no system service is used.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: scripts/slurm-local.sh start|stop|status STATE_DIR

  start   creates STATE_DIR (munge key, slurm.conf), starts munged, slurmctld and slurmd, waits
          until the node is idle and prints the line for the caller to eval (nothing else goes
          to stdout):
            eval "$(scripts/slurm-local.sh start /tmp/slurm)"   # export SLURM_CONF=...
          Starts only what is not running yet, so running it again is harmless. STATE_DIR must
          be new, empty or one that 'start' set up (it marks it with STATE_DIR/.slurm-local).
  stop    cancels the cluster's jobs, stops the daemons 'start' started (those of its pid files)
          and the job processes they left (slurmstepd logging into STATE_DIR, and children)
  status  the daemons and the node; exit 0 when all three daemons run
  stop and status refuse a STATE_DIR that 'start' did not set up (exit 2).

Needs root and the packages slurm-wlm and munge (scripts/install-deps.sh --slurm). The daemons
listen on the ports $SLURM_LOCAL_CTLD_PORT (default 6817) and $SLURM_LOCAL_SLURMD_PORT (6818).
A requeued job may start again after $SLURM_LOCAL_REQUEUE_DELAY seconds (default 5; Slurm's own
default, its cred_expire, is 120).
EOF
}

note() { echo "slurm-local: $*" >&2; }

die() {
  note "$*"
  exit 1
}

[[ "${1:-}" == -h || "${1:-}" == --help ]] && { usage; exit 0; }
(($# == 2)) || { usage >&2; exit 2; }
action="$1"
case "$action" in
  start | stop | status) ;;
  *) usage >&2; exit 2 ;;
esac

# Only a directory that 'start' set up is ever used, so that 'stop' cannot hit processes that
# merely have files open under some other directory (STATE_DIR=/var would name the system's).
marker_name=.slurm-local
if [[ -e "$2" && ! -d "$2" ]]; then
  note "$2: not a directory"
  exit 2
elif [[ -d "$2" && ! -f "$2/$marker_name" ]]; then
  if [[ "$action" != start ]]; then
    note "$2 was not set up by 'slurm-local.sh start' (no $2/$marker_name): not touching it"
    exit 2
  fi
  if [[ -n "$(ls -A "$2")" ]]; then
    note "$2 is not empty and was not set up by 'slurm-local.sh start': give a new or empty directory"
    exit 2
  fi
elif [[ ! -e "$2" && "$action" != start ]]; then
  die "$2: no such directory"
fi
requeue_delay="${SLURM_LOCAL_REQUEUE_DELAY:-5}"
[[ "$requeue_delay" =~ ^[1-9][0-9]{0,4}$ ]] || {
  note "SLURM_LOCAL_REQUEUE_DELAY: expected seconds (1 or more), got '$requeue_delay'"
  exit 2
}

[[ "$(id -u)" -eq 0 ]] || die "must run as root (slurmd runs every job as its user)"
for tool in munged mungekey munge unmunge slurmctld slurmd sinfo squeue scancel; do
  command -v "$tool" >/dev/null ||
    die "$tool not found: run scripts/install-deps.sh --slurm (or apt-get install slurm-wlm munge)"
done

if [[ "$action" == start && ! -f "$2/$marker_name" ]]; then
  mkdir -p "$2"
  echo "A one-node Slurm cluster of scripts/slurm-local.sh; stop it with: slurm-local.sh stop DIR" \
    >"$2/$marker_name"
fi
state="$(cd "$2" && pwd)"
conf="$state/slurm.conf"
munge_dir="$state/munge"
munge_socket="$munge_dir/munge.socket"
node="$(hostname -s)"
ctld_port="${SLURM_LOCAL_CTLD_PORT:-6817}"
slurmd_port="${SLURM_LOCAL_SLURMD_PORT:-6818}"
export SLURM_CONF="$conf"

# The daemons in start order (stopped in the reverse one) and their pid files.
daemons=(munged slurmctld slurmd)
declare -A pid_file=(
  [munged]="$munge_dir/munged.pid"
  [slurmctld]="$state/run/slurmctld.pid"
  [slurmd]="$state/run/slurmd.pid"
)

# alive PID: the process exists and is not a zombie.
alive() {
  local stat
  stat="$(cat "/proc/$1/stat" 2>/dev/null)" || return 1
  stat="${stat##*) }"
  [[ "${stat%% *}" != Z ]]
}

# running NAME: prints the daemon's pid if its pid file names a live process of that program.
running() {
  local pid
  [[ -f "${pid_file[$1]}" ]] && pid="$(<"${pid_file[$1]}")" && [[ "$pid" =~ ^[0-9]+$ ]] &&
    alive "$pid" && [[ "$(readlink "/proc/$pid/exe" 2>/dev/null)" == */"$1"* ]] && echo "$pid"
}

log_tails() {
  local log
  for log in "$munge_dir/munged.log" "$state/log/slurmctld.log" "$state/log/slurmd.log"; do
    [[ -f "$log" ]] || continue
    echo "--- tail of $log" >&2
    tail -n 15 "$log" >&2
  done
}

# The usable cores (nproc alone would follow OMP_NUM_THREADS, which test scripts set to 1).
cpus() { env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc; }

port_free() {
  ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
}

start_failed() {
  log_tails
  die "$1 did not start; '$0 stop $state' stops the rest"
}

start_munged() {
  local key="$munge_dir/munge.key"
  mkdir -p "$munge_dir"
  chmod 700 "$munge_dir"
  [[ -f "$key" ]] || mungekey --create --keyfile="$key"
  rm -f "$munge_socket" "$munge_socket.lock"
  # --force: munged wants every directory above its socket searchable by all users; only root
  # talks to this one, so a private STATE_DIR (mktemp -d) is fine.
  munged --force --socket="$munge_socket" --key-file="$key" --pid-file="${pid_file[munged]}" \
    --log-file="$munge_dir/munged.log" --seed-file="$munge_dir/munged.seed" || start_failed munged
  munge -n -S "$munge_socket" | unmunge -S "$munge_socket" >/dev/null ||
    start_failed "munged (no answer on $munge_socket)"
}

write_conf() {
  local mem_mb
  # RealMemory above what slurmd finds would make the node invalid: leave 10%.
  mem_mb="$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)"
  mkdir -p "$state/run" "$state/log" "$state/ctld" "$state/spool"
  cat >"$conf.tmp" <<EOF
# Written by scripts/slurm-local.sh: a one-node cluster on $node, everything under $state.
ClusterName=fullcycle-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# cred_expire: also how long a requeued job waits before it may start again.
AuthInfo=socket=$munge_socket,cred_expire=$requeue_delay
MpiDefault=none
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
# Cores only: with memory a consumable resource, a job without --mem takes the whole node.
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
ReturnToService=2
# Start a job as soon as it can run: by default batch jobs wait up to 3 s for the scheduler, and
# a requeued job, once its delay is over, for the next pass of the main scheduling loop (60 s).
SchedulerParameters=batch_sched_delay=0,sched_interval=1
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=${pid_file[slurmctld]}
SlurmdPidFile=${pid_file[slurmd]}
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(cpus) RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$conf.tmp" "$conf"
}

wait_idle() {
  local deadline=$((SECONDS + 60)) node_state=""
  while ((SECONDS < deadline)); do
    node_state="$(sinfo -h -N -n "$node" -o %t 2>/dev/null || true)"
    [[ "$node_state" =~ ^(idle|mix|alloc)$ ]] && return
    sleep 1
  done
  sinfo -N -l >&2 || true
  log_tails
  die "node $node not idle after 60 s (state: '${node_state:-no answer from slurmctld}')"
}

start() {
  local name
  # Ports first, so that nothing starts when the cluster cannot.
  [[ -n "$(running slurmctld)" ]] || port_free "$ctld_port" ||
    die "port $ctld_port is taken (another slurmctld?); set SLURM_LOCAL_CTLD_PORT"
  [[ -n "$(running slurmd)" ]] || port_free "$slurmd_port" ||
    die "port $slurmd_port is taken (another slurmd?); set SLURM_LOCAL_SLURMD_PORT"
  for name in "${daemons[@]}"; do
    [[ -n "$(running "$name")" ]] && continue
    case "$name" in
      munged) start_munged ;;
      slurmctld) write_conf; slurmctld -f "$conf" || start_failed slurmctld ;;
      slurmd) slurmd -f "$conf" || start_failed slurmd ;;
    esac
  done
  wait_idle
  note "cluster up: node $node, $(cpus) CPUs, state in $state"
  echo "export SLURM_CONF=$(printf '%q' "$conf")"
}

# stop_pids NAME PID...: TERM, then KILL what is left after 10 s.
stop_pids() {
  local name="$1" i pid left
  shift
  kill "$@" 2>/dev/null || true
  for ((i = 0; i < 100; ++i)); do
    left=()
    for pid in "$@"; do alive "$pid" && left+=("$pid"); done
    ((${#left[@]})) || return 0
    sleep 0.1
  done
  note "$name (${left[*]}) ignored SIGTERM; killing"
  kill -9 "${left[@]}" 2>/dev/null || true
}

# Leftovers: the Slurm and munge processes with a file open under STATE_DIR (a slurmstepd whose
# slurmd is gone keeps slurmd's log open) and all their descendants (the jobs' processes). The
# caller's own processes are left alone.
leftover_pids() {
  local pid roots=()
  for pid in $(find /proc/[0-9]*/fd -maxdepth 1 -lname "$state/*" 2>/dev/null | cut -d/ -f3 | sort -u); do
    case "$(readlink "/proc/$pid/exe" 2>/dev/null)" in
      */munged | */slurm*) alive "$pid" && roots+=("$pid") ;;
    esac
  done
  ((${#roots[@]})) || return 0
  ps -eo pid=,ppid= | awk -v roots="${roots[*]}" '
    BEGIN { n = split(roots, r, " "); for (i = 1; i <= n; ++i) keep[r[i]] = 1 }
    { parent[$1] = $2 }
    END {
      do {
        grown = 0
        for (p in parent) if (!(p in keep) && (parent[p] in keep)) { keep[p] = 1; grown = 1 }
      } while (grown)
      for (p in keep) print p
    }'
}

stop() {
  local i name pid jobs stopped=0 left
  if [[ -n "$(running slurmctld)" ]]; then
    jobs="$(squeue -h -o %A 2>/dev/null | tr '\n' ' ')"
    if [[ -n "${jobs// /}" ]]; then
      note "cancelling jobs $jobs"
      # shellcheck disable=SC2086
      scancel $jobs 2>/dev/null || true
      # Give slurmd 10 s to end them (without slurmd they stay COMPLETING: no use waiting).
      for ((i = 0; i < 100; ++i)); do
        [[ -n "$(running slurmd)" && -n "$(squeue -h -o %A 2>/dev/null)" ]] || break
        sleep 0.1
      done
    fi
  fi
  for ((i = ${#daemons[@]} - 1; i >= 0; --i)); do
    name="${daemons[i]}"
    if pid="$(running "$name")"; then
      stop_pids "$name" "$pid"
      stopped=$((stopped + 1))
    fi
    rm -f "${pid_file[$name]}"
  done
  left="$(leftover_pids | tr '\n' ' ')"
  if [[ -n "$left" ]]; then
    note "stopping leftover processes $left"
    # shellcheck disable=SC2086
    stop_pids leftovers $left
  fi
  left="$(leftover_pids | tr '\n' ' ')"
  [[ -z "$left" ]] || die "processes still use $state: $left"
  note "stopped $stopped daemon(s) of $state"
}

status() {
  local name pid all=0
  for name in "${daemons[@]}"; do
    if pid="$(running "$name")"; then
      echo "$name: running (pid $pid)"
    else
      echo "$name: not running"
      all=1
    fi
  done
  if [[ -n "$(running slurmctld)" ]]; then
    sinfo -N -o '%N %t %c %m' 2>/dev/null || true
    echo "export SLURM_CONF=$(printf '%q' "$conf")"
  fi
  return "$all"
}

"$action"
