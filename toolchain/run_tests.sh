#!/usr/bin/env bash
# Quick start, command two (and what CI runs): install what is missing, build, and run the whole
# test suite under ctest; then build the unit tests with AddressSanitizer + UBSan and run them.
set -euo pipefail
cd "$(dirname "$0")/.."
./toolchain/bootstrap.sh
./toolchain/build.sh
ctest --preset default -j"$(nproc)" --timeout 900

# The asan test preset leaves out SimOrbRealism: after OpenCV's ORB has loaded a plugin there,
# LeakSanitizer's tracer crashes (SIGSEGV) scanning the plugin's dynamic TLS at exit, although the
# test passes; without TLS scanning LSan reports libgdal's thread-local caches as leaks instead.
echo "== unit tests under AddressSanitizer + UndefinedBehaviorSanitizer =="
cmake --preset asan >/dev/null
cmake --build --preset asan -j"$(nproc)" --target deckloc_unit_tests deckloc
ctest --preset asan -j"$(nproc)" --timeout 900
