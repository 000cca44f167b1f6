#!/usr/bin/env bash
# Debian packages the SLURM test needs (a one-node cluster on localhost): slurm-wlm and munge.
# Needs root; does nothing when they are installed already.
set -euo pipefail
if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null; then
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "tests/slurm/install.sh: installing slurm-wlm and munge needs root (apt-get)" >&2
  exit 1
fi
apt-get update -qq
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
