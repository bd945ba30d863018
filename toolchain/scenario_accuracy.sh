#!/usr/bin/env bash
# The scenario accuracy benchmark (issue 7): runs every scenario of config/scenarios/ at full
# length and writes OUT/scenario_accuracy.md, the markdown table the README shows.
#   toolchain/scenario_accuracy.sh [--camera-scale S] [--out DIR] [SCENARIO ...]
# Defaults: camera at full resolution, out/scenario_accuracy. Builds first if needed.
set -euo pipefail
cd "$(dirname "$0")/.."
scale=1
out=out/scenario_accuracy
scenarios=()
while [ $# -gt 0 ]; do
  case "$1" in
    --camera-scale) scale="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    -h|--help) sed -n 2,5p "$0"; exit 0 ;;
    -*) echo "scenario_accuracy.sh: unknown option $1" >&2; exit 2 ;;
    *) scenarios+=("$1"); shift ;;
  esac
done
[ -x build/bin/deckloc ] || ./toolchain/build.sh
mkdir -p "$out"
list=$(IFS=';'; echo "${scenarios[*]:-}")
cmake -DDECKLOC="$PWD/build/bin/deckloc" -DSOURCE_DIR="$PWD" -DOUT_DIR="$(cd "$out" && pwd)" \
      -DCAMERA_SCALE="$scale" -DSCENARIOS="$list" -P tests/scenario/fusion_accuracy_table.cmake
cat "$out/scenario_accuracy.md"
