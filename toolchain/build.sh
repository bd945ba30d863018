#!/usr/bin/env bash
# Configures and builds deckloc (service, tests, benchmarks) into build/; the service lands at
# build/bin/deckloc.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset default >/dev/null
cmake --build --preset default -j"$(nproc)"
