#!/usr/bin/env bash
# Quick start, command two (and what CI runs): install what is missing; build the service and
# every check but the unit tests, and run the checks under ctest (scenarios, CAN, HIL, report);
# then build the unit tests with AddressSanitizer + UBSan and run them there.
#
# The unit tests run in the sanitizer build only: compiling them in both builds was ~40% of the
# optimised build's compile time, and the sanitizer build compiles them anyway. For the unit
# tests one by one in the optimised build: ./toolchain/build.sh && ctest --preset default -L unit
set -euo pipefail
cd "$(dirname "$0")/.."
./toolchain/bootstrap.sh
cmake --preset checks >/dev/null
cmake --build --preset checks -j"$(nproc)"
# Two checks per core; their runs leave their threads unpinned (tests/scenario/
# unpinned_threads.cmake). Measured on two cores: 16 checks in 925 s, where one per core with the
# configured pinning took 1551 s with the unit tests among them.
ctest --preset checks -j"$((2 * $(nproc)))" --timeout 900

echo "== unit tests under AddressSanitizer + UndefinedBehaviorSanitizer =="
cmake --preset asan >/dev/null
cmake --build --preset asan -j"$(nproc)" --target deckloc_unit_tests deckloc
ctest --preset asan -j"$(nproc)" --timeout 900
