#!/usr/bin/env bash
# Install the Debian packages the fuzz targets need (clang with libFuzzer and the sanitizer
# runtimes), if missing. Called by `make fuzz` / `make fuzz-short` only, so that `make test`
# stays light. Idempotent; needs root (or sudo) to install.
set -euo pipefail
PKGS="clang \
libclang-rt-dev \
llvm"
# clang: the compiler (-fsanitize=fuzzer); libclang-rt-dev: libFuzzer, ASan and UBSan
# runtimes; llvm: llvm-symbolizer, for readable stack traces in findings.
missing=""
for p in $PKGS; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
[ -z "$missing" ] && exit 0
echo "wrsim: installing missing Debian packages for fuzzing:$missing" >&2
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
echo "wrsim: fuzzing packages installed." >&2
