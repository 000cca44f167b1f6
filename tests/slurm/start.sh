#!/usr/bin/env bash
# Bring up a one-node SLURM cluster on this host (munged, slurmctld, slurmd), idempotently, and
# wait until the node is idle. Needs root and the Debian packages `slurm-wlm munge` (installs
# nothing itself). Works without systemd. On failure prints the reason and the daemons' logs and
# exits non-zero. Stop it with tests/slurm/stop.sh.
set -euo pipefail

HERE="$(cd "$(dirname "$0")" && pwd)"
CONF=/etc/slurm/slurm.conf # not SLURM_CONF: the plugin's job step clears SLURM_* variables
MARKER="written by tests/slurm/start.sh"
STATE_DIR=/var/lib/slurm-pushinertia
RUN_DIR=/run/slurm-pushinertia
LOG_DIR=/var/log/slurm-pushinertia
TIMEOUT="${SLURM_START_TIMEOUT:-30}"

die() {
  echo "start.sh: $*" >&2
  for log in "$LOG_DIR/slurmctld.log" "$LOG_DIR/slurmd.log" /var/log/munge/munged.log; do
    if [ -f "$log" ]; then
      echo "----- last lines of $log -----" >&2
      tail -n 40 "$log" >&2 || true
    fi
  done
  if command -v sinfo >/dev/null; then
    echo "----- sinfo -N -l -----" >&2
    sinfo -N -l >&2 || true
  fi
  exit 1
}

running() { # pid file -> is its process alive?
  [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null
}

[ "$(id -u)" -eq 0 ] || die "must run as root (it starts munged, slurmctld and slurmd)"
for cmd in munged munge unmunge slurmctld slurmd sinfo scontrol sbatch squeue; do
  command -v "$cmd" >/dev/null || die "'$cmd' not found: install the packages: apt-get install -y slurm-wlm munge"
done

host="$(hostname -s)"
cpus="$(nproc)"
mem_total_mb=$(($(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024))
memory_mb=$((mem_total_mb * 95 / 100)) # a little under MemTotal, else the node drains

# --- munge ---------------------------------------------------------------------------------
if [ ! -s /etc/munge/munge.key ]; then
  mkdir -p /etc/munge
  if command -v mungekey >/dev/null; then
    mungekey --create --keyfile=/etc/munge/munge.key
  else
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
  fi
fi
chown munge:munge /etc/munge /etc/munge/munge.key
chmod 0700 /etc/munge
chmod 0400 /etc/munge/munge.key
mkdir -p /run/munge /var/log/munge /var/lib/munge
chown munge:munge /run/munge /var/log/munge /var/lib/munge
chmod 0755 /run/munge
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  if running /run/munge/munged.pid; then
    die "munged is running but 'munge -n | unmunge' fails"
  fi
  rm -f /run/munge/munge.socket.2 /run/munge/munged.pid
  su -s /bin/sh munge -c "munged --pid-file=/run/munge/munged.pid" || die "munged did not start"
  for _ in $(seq 20); do
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
    sleep 0.25
  done
  munge -n | unmunge >/dev/null || die "munged started but 'munge -n | unmunge' fails"
fi

# --- slurm.conf ----------------------------------------------------------------------------
if [ -f "$CONF" ] && ! grep -q "$MARKER" "$CONF"; then
  die "$CONF exists and was not written by this script; refusing to overwrite it"
fi
mkdir -p /etc/slurm "$STATE_DIR/slurmctld" "$STATE_DIR/slurmd" "$RUN_DIR" "$LOG_DIR"
new_conf="$(sed -e "s|@HOST@|$host|g" -e "s|@CPUS@|$cpus|g" -e "s|@MEMORY_MB@|$memory_mb|g" \
  -e "s|@STATE_DIR@|$STATE_DIR|g" -e "s|@RUN_DIR@|$RUN_DIR|g" -e "s|@LOG_DIR@|$LOG_DIR|g" \
  "$HERE/slurm.conf.in")"
if [ ! -f "$CONF" ] || [ "$new_conf" != "$(cat "$CONF")" ]; then
  if running "$RUN_DIR/slurmctld.pid" || running "$RUN_DIR/slurmd.pid"; then
    "$HERE/stop.sh" --keep-munge # the config changed: restart with the new one
  fi
  printf '%s\n' "$new_conf" >"$CONF"
fi

# --- daemons -------------------------------------------------------------------------------
if ! running "$RUN_DIR/slurmctld.pid"; then
  slurmctld -f "$CONF" || die "slurmctld did not start"
fi
if ! running "$RUN_DIR/slurmd.pid"; then
  slurmd -f "$CONF" || die "slurmd did not start"
fi

# --- wait for the node to be idle ----------------------------------------------------------
deadline=$((SECONDS + TIMEOUT))
state=""
while [ "$SECONDS" -lt "$deadline" ]; do
  state="$(sinfo -h -N -n "$host" -o %T 2>/dev/null | head -n 1 || true)"
  case "$state" in
    idle | mixed | allocated) break ;;
    down* | drain* | fail*) # e.g. left over from an earlier run: ReturnToService=2 covers most
      scontrol update NodeName="$host" State=RESUME >/dev/null 2>&1 || true ;;
  esac
  sleep 1
done
case "$state" in
  idle | mixed | allocated) ;;
  *) die "node '$host' is not idle after ${TIMEOUT}s (state: '${state:-no answer from slurmctld}')" ;;
esac
running "$RUN_DIR/slurmctld.pid" || die "slurmctld died"
running "$RUN_DIR/slurmd.pid" || die "slurmd died"
echo "start.sh: SLURM node '$host' is $state (CPUs=$cpus RealMemory=${memory_mb}MB, config $CONF)"
