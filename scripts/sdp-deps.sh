#!/usr/bin/env bash
# Installs, if missing, the system BLAS/LAPACK that satrise-sim's `sdp` feature links
# (Clarabel's PSD cones through openblas-src with its `system` feature): Debian's
# libopenblas-dev and the libgfortran development files of the system's gcc.
# Idempotent and quiet; needs root (or sudo) only when something is missing.
# Usage: bash scripts/sdp-deps.sh
set -euo pipefail
gcc_major=$(gcc -dumpversion 2>/dev/null | cut -d. -f1)
pkgs=(libopenblas-dev "libgfortran-${gcc_major:-12}-dev")
missing=()
for p in "${pkgs[@]}"; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
    exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then
    sudo="sudo"
fi
echo "== installing ${missing[*]} (for the sdp feature)"
$sudo apt-get update -qq >/dev/null
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
