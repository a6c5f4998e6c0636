#!/usr/bin/env bash
# A real one-node SLURM cluster on this machine, for CI and for trying the slurm profile.
#
#   workflow/scripts/local-slurm.sh install install Debian's slurm-wlm and munge if missing (apt-get)
#   workflow/scripts/local-slurm.sh up      install (if missing), configure, start, wait for an idle node
#   workflow/scripts/local-slurm.sh status  daemons and node state; exit 0 only if all run and the node is up
#   workflow/scripts/local-slurm.sh down    cancel leftover jobs, stop each daemon by its pidfile
#   workflow/scripts/local-slurm.sh programs  where each program this script needs is ("NAME<TAB>PATH"
#                                           or "NAME<TAB>missing"); exit 0 only if none is missing
#
# Needs root (it installs Debian's slurm-wlm and munge with apt-get, writes /etc/slurm/slurm.conf
# and starts daemons). It never kills by process name: each daemon is stopped through the PID
# in its own pidfile, and only if /proc says that PID is still that daemon.
#
# Environment (all optional):
#   LOCAL_SLURM_DIR        state, spool, pidfiles and logs (default /tmp/slurm)
#   LOCAL_SLURM_WAIT       seconds to wait for the node to become idle (default 90)
#   LOCAL_SLURM_PARTITION  name of the one partition (default debug)
#   LOCAL_SLURM_CPUS       CPUs of the node (default: nproc)
#   LOCAL_SLURM_SYSTEM_PATH  folders searched after $PATH for the programs
#                          (default /usr/local/sbin:/usr/sbin:/sbin:/usr/local/bin:/usr/bin:/bin)
#
# Every slurm client call is bounded by `timeout`, so a dead controller cannot hang this script.
set -euo pipefail

# runuser, munged, mungekey, slurmctld and slurmd live in sbin, which a stripped PATH (cron,
# sudo's secure_path, CI runners: PATH=/usr/bin:/bin) leaves out, and without them a start
# fails with "runuser: command not found". Appended, so that the caller's own PATH still comes first.
SYSTEM_PATH=${LOCAL_SLURM_SYSTEM_PATH:-/usr/local/sbin:/usr/sbin:/sbin:/usr/local/bin:/usr/bin:/bin}
export PATH="${PATH:+$PATH:}$SYSTEM_PATH"

STATE_DIR=${LOCAL_SLURM_DIR:-/tmp/slurm}
WAIT_SECONDS=${LOCAL_SLURM_WAIT:-90}
PARTITION=${LOCAL_SLURM_PARTITION:-debug}
CONF=/etc/slurm/slurm.conf
MARKER="# Written by workflow/scripts/local-slurm.sh (one-node local cluster)."
MUNGE_PIDFILE=/run/munge/munged.pid
CTLD_PIDFILE=$STATE_DIR/slurmctld.pid
SLURMD_PIDFILE=$STATE_DIR/slurmd.pid
CLIENT_TIMEOUT=10  # seconds for one sinfo/squeue/scancel call
#: What `up`, `status` and `down` run besides coreutils; slurm-wlm and munge install all but
#: runuser (util-linux) and timeout (coreutils). sbatch is what the workflow's jobs go through.
#: (mungekey only where munge's package made no key: checked there.)
PROGRAMS="runuser timeout munged slurmctld slurmd sinfo squeue scontrol scancel sbatch"

log() { printf 'local-slurm: %s\n' "$*" >&2; }
die() { log "error: $*"; exit 1; }

need_root() {
  [ "$(id -u)" -eq 0 ] || die "must run as root (installs packages, writes $CONF, starts daemons)"
}

# The programs of $PROGRAMS that are on neither $PATH nor $SYSTEM_PATH, space-separated.
missing_programs() {
  local name missing=""
  for name in $PROGRAMS; do
    command -v "$name" >/dev/null || missing="$missing $name"
  done
  printf '%s' "${missing# }"
}

cmd_programs() {
  local name
  for name in $PROGRAMS; do
    printf '%s\t%s\n' "$name" "$(command -v "$name" || echo missing)"
  done
  [ -z "$(missing_programs)" ]
}

install_packages() {
  local missing
  missing=$(missing_programs)
  [ -n "$missing" ] || return 0
  command -v apt-get >/dev/null \
    || die "missing $missing (searched $PATH), and apt-get is not available to install slurm-wlm/munge"
  log "missing $missing: installing slurm-wlm and munge (apt-get)"
  timeout 300 apt-get update -qq
  DEBIAN_FRONTEND=noninteractive timeout 600 apt-get install -y -qq slurm-wlm munge >/dev/null
  missing=$(missing_programs)
  [ -z "$missing" ] || die "still missing after installing slurm-wlm and munge: $missing (searched $PATH)"
}

# The node name must be the short host name and must resolve, or slurmd will not register.
ensure_host_resolves() {
  local host=$1
  if ! getent hosts "$host" >/dev/null; then
    log "adding '127.0.0.1 $host' to /etc/hosts so the node name resolves"
    printf '127.0.0.1 %s\n' "$host" >>/etc/hosts
  fi
}

write_conf() {
  local host=$1 cpus mem_total real_memory
  cpus=${LOCAL_SLURM_CPUS:-$(nproc)}
  mem_total=$(free -m | awk '/^Mem:/ {print $2}')
  # Leave 1 GiB to the OS and the daemons; slurmd drains a node that reports less than it claims.
  real_memory=$((mem_total - 1024))
  [ "$real_memory" -gt 0 ] || die "free -m reports ${mem_total} MB, too little for a node"
  if [ -e "$CONF" ] && ! grep -qxF "$MARKER" "$CONF"; then
    die "$CONF exists and was not written by this script; refusing to overwrite a real cluster's config"
  fi
  mkdir -p "$(dirname "$CONF")"
  cat >"$CONF" <<EOF
$MARKER
# One node = this host ($host), no accounting daemon. See workflow/profiles/slurm/config.yaml
# for why the profile then uses squeue for job status.
ClusterName=local
SlurmctldHost=$host
SlurmUser=slurm
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$STATE_DIR/ctld
SlurmdSpoolDir=$STATE_DIR/d
SlurmctldPidFile=$CTLD_PIDFILE
SlurmdPidFile=$SLURMD_PIDFILE
SlurmctldLogFile=$STATE_DIR/log/slurmctld.log
SlurmdLogFile=$STATE_DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
# Finished jobs stay visible to squeue for 300 s: the profile's status command needs that
# (at least 3 x slurm-init-seconds-before-status-checks, or the plugin falls back to sacct).
MinJobAge=300
SlurmctldTimeout=30
SlurmdTimeout=30
KillWait=5
NodeName=$host CPUs=$cpus RealMemory=$real_memory State=UNKNOWN
PartitionName=$PARTITION Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

# PID from a pidfile if that process is alive and is the named daemon, else nothing.
live_pid() {
  local pidfile=$1 name=$2 pid
  [ -s "$pidfile" ] || return 0
  pid=$(tr -dc '0-9' <"$pidfile")
  [ -n "$pid" ] && [ -r "/proc/$pid/comm" ] || return 0
  [ "$(cat "/proc/$pid/comm")" = "$name" ] && printf '%s' "$pid"
  return 0
}

# Start a daemon unless its pidfile names a live one; then wait (bounded) for the pidfile.
start_daemon() {
  local name=$1 pidfile=$2; shift 2
  if [ -n "$(live_pid "$pidfile" "$name")" ]; then
    log "$name already running (pid $(live_pid "$pidfile" "$name"))"
    return
  fi
  log "starting $name"
  "$@"
  local i
  for i in $(seq 1 50); do
    [ -n "$(live_pid "$pidfile" "$name")" ] && return
    sleep 0.2
  done
  die "$name did not write a live pidfile $pidfile within 10 s (logs: $STATE_DIR/log)"
}

stop_daemon() {
  local name=$1 pidfile=$2 pid i
  pid=$(live_pid "$pidfile" "$name")
  if [ -z "$pid" ]; then
    log "$name not running"
    rm -f "$pidfile"
    return
  fi
  log "stopping $name (pid $pid)"
  kill -TERM "$pid" 2>/dev/null || true
  for i in $(seq 1 75); do
    [ -d "/proc/$pid" ] || { rm -f "$pidfile"; return; }
    sleep 0.2
  done
  log "$name (pid $pid) ignored SIGTERM for 15 s; sending SIGKILL"
  kill -KILL "$pid" 2>/dev/null || true
  rm -f "$pidfile"
}

node_state() {
  timeout "$CLIENT_TIMEOUT" sinfo -h -n "$1" -o %T 2>/dev/null | head -n 1 || true
}

wait_idle() {
  local host=$1 deadline state
  deadline=$((SECONDS + WAIT_SECONDS))
  while [ "$SECONDS" -lt "$deadline" ]; do
    state=$(node_state "$host")
    case "$state" in
      idle) log "node $host is idle"; return ;;
      down*|drain*|fail*)
        # A node left down by an earlier session (state survives in StateSaveLocation).
        timeout "$CLIENT_TIMEOUT" scontrol update nodename="$host" state=resume 2>/dev/null || true ;;
    esac
    sleep 1
  done
  log "node $host not idle after ${WAIT_SECONDS} s (state: '${state:-no answer}')"
  tail -n 20 "$STATE_DIR/log/slurmctld.log" "$STATE_DIR/log/slurmd.log" >&2 2>/dev/null || true
  exit 1
}

cmd_up() {
  need_root
  install_packages
  local host
  host=$(hostname -s)
  ensure_host_resolves "$host"
  write_conf "$host"
  mkdir -p "$STATE_DIR/ctld" "$STATE_DIR/d" "$STATE_DIR/log"
  chown -R slurm:slurm "$STATE_DIR"
  if [ ! -s /etc/munge/munge.key ]; then
    log "creating /etc/munge/munge.key"
    command -v mungekey >/dev/null || die "no /etc/munge/munge.key and no mungekey to create it (searched $PATH)"
    mungekey --create
  fi
  chown munge:munge /etc/munge/munge.key
  chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge
  chown munge:munge /run/munge
  start_daemon munged "$MUNGE_PIDFILE" runuser -u munge -- "$(command -v munged)"
  start_daemon slurmctld "$CTLD_PIDFILE" "$(command -v slurmctld)"
  start_daemon slurmd "$SLURMD_PIDFILE" "$(command -v slurmd)"
  wait_idle "$host"
  log "up: partition '$PARTITION' on node $host; try: sbatch --wrap hostname"
}

cmd_down() {
  need_root
  # Cancel what is left so that no job step outlives its slurmd (bounded; the controller may be gone).
  if [ -n "$(live_pid "$CTLD_PIDFILE" slurmctld)" ]; then
    local jobs
    jobs=$(timeout "$CLIENT_TIMEOUT" squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ' || true)
    if [ -n "${jobs// /}" ]; then
      log "cancelling jobs: $jobs"
      # shellcheck disable=SC2086
      timeout "$CLIENT_TIMEOUT" scancel $jobs 2>/dev/null || true
      sleep 2
    fi
  fi
  stop_daemon slurmd "$SLURMD_PIDFILE"
  stop_daemon slurmctld "$CTLD_PIDFILE"
  stop_daemon munged "$MUNGE_PIDFILE"
}

cmd_status() {
  local rc=0 name pidfile pid state host
  for entry in "munged:$MUNGE_PIDFILE" "slurmctld:$CTLD_PIDFILE" "slurmd:$SLURMD_PIDFILE"; do
    name=${entry%%:*}; pidfile=${entry#*:}
    pid=$(live_pid "$pidfile" "$name")
    if [ -n "$pid" ]; then
      printf '%-10s running (pid %s)\n' "$name" "$pid"
    else
      printf '%-10s stopped\n' "$name"
      rc=3
    fi
  done
  if [ "$rc" -eq 0 ]; then
    host=$(hostname -s)
    state=$(node_state "$host")
    printf '%-10s %s\n' "node" "$host ${state:-(no answer from slurmctld)}"
    case "$state" in idle|mixed|allocated|completing) ;; *) rc=3 ;; esac
  fi
  return "$rc"
}

case "${1:-}" in
  install) need_root; install_packages ;;
  up) cmd_up ;;
  down) cmd_down ;;
  status) cmd_status ;;
  programs) cmd_programs || exit 4 ;;
  *) printf 'usage: %s install|up|down|status|programs\n' "$0" >&2; exit 2 ;;
esac
