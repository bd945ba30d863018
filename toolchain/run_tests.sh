#!/usr/bin/env bash
# Quick start, command two (and what CI runs): install what is missing, build, and run the whole
# test suite under ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./toolchain/bootstrap.sh
./toolchain/build.sh
ctest --preset default -j"$(nproc)" --timeout 900
