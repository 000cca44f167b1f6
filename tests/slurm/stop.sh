#!/usr/bin/env bash
# Stop the test cluster started by tests/slurm/start.sh: slurmd, slurmctld, then munged, each by
# its pid file (never by name). Leaves /etc/slurm/slurm.conf and the state directories in place.
set -uo pipefail

RUN_DIR=/run/slurm-pushinertia

stop() { # pid file, name
  local pidfile="$1" name="$2" pid
  [ -s "$pidfile" ] || return 0
  pid="$(cat "$pidfile")"
  if kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.2
    done
    if kill -0 "$pid" 2>/dev/null; then
      echo "stop.sh: $name ($pid) ignored SIGTERM for 10 s; sending SIGKILL" >&2
      kill -KILL "$pid" 2>/dev/null
    fi
  fi
  rm -f "$pidfile"
  echo "stop.sh: stopped $name"
}

stop "$RUN_DIR/slurmd.pid" slurmd
stop "$RUN_DIR/slurmctld.pid" slurmctld
if [ "${1:-}" != "--keep-munge" ]; then
  stop /run/munge/munged.pid munged
fi
