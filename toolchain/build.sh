#!/usr/bin/env bash
# Configures and builds deckloc into build/: everything (service, tests, benchmarks), or only the
# targets named, e.g. ./toolchain/build.sh deckloc. The service lands at build/bin/deckloc.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset default >/dev/null
if [[ $# -gt 0 ]]; then
  cmake --build --preset default -j"$(nproc)" --target "$@"
else
  cmake --build --preset default -j"$(nproc)"
fi
