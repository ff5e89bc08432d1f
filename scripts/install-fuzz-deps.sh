#!/usr/bin/env bash
# Install the Debian packages the fuzz targets need (clang with libFuzzer and the sanitizer
# runtimes), if missing. Called by `make fuzz` / `make fuzz-short` only, so that `make test`
# stays light. Idempotent; needs root (or sudo) to install.
#   clang: the compiler (-fsanitize=fuzzer); libclang-rt-dev: libFuzzer, ASan and UBSan
#   runtimes; llvm: llvm-symbolizer, for readable stack traces in findings.
set -euo pipefail
exec bash "$(dirname "$0")/install-deps.sh" clang libclang-rt-dev llvm
