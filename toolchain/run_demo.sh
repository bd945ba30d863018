#!/usr/bin/env bash
# Quick start, command one: install what is missing, build, and run the service on its embedded
# default, printing the run summary and where the outputs are.
set -euo pipefail
cd "$(dirname "$0")/.."
./toolchain/bootstrap.sh
./toolchain/build.sh deckloc  # the service only; ./toolchain/build.sh alone builds the tests too
./build/bin/deckloc run --out out/demo
