#!/usr/bin/env bash
# Install the Debian packages wrsim needs to build, test and plot, if any is missing.
# Idempotent: does nothing when everything is present. Needs root (or sudo) to install.
# With arguments, installs those packages instead (scripts/install-fuzz-deps.sh uses this).
set -euo pipefail
PKGS="build-essential cmake pkg-config libfftw3-dev liblapacke-dev libopenblas-dev \
libcmocka-dev libinih-dev libcjson-dev libgsl-dev gnuplot-nox fonts-dejavu-core python3 \
libcsv-dev zlib1g-dev libopenmpi-dev openmpi-bin \
python3-numpy python3-pytest python3-setuptools python3-wheel python3-pip python3-venv \
python3-matplotlib python3-pandas jupyter-nbconvert python3-ipykernel \
help2man"
# (libcsv .. openmpi-bin: wrsim batch, its case tables, journal CRC and MPI ranks;
#  python3-* and help2man: the Python package in python/ and its tests; man pages;
#  python3-matplotlib, python3-pandas: wrsim.plot and Result.to_frame, optional for users;
#  jupyter-nbconvert, python3-ipykernel: the tour notebook python/examples/tour.ipynb, which
#  make test executes)
[ $# -gt 0 ] && PKGS="$*"
missing=""
for p in $PKGS; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
[ -z "$missing" ] && exit 0
echo "wrsim: installing missing Debian packages:$missing" >&2
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO=sudo; else
    echo "wrsim: error: packages missing ($missing) and not root; run 'sudo $0' or install them yourself." >&2
    exit 1
  fi
else SUDO=""; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing >/dev/null
echo "wrsim: packages installed." >&2
