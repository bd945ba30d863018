#!/usr/bin/env bash
# Installs the Debian 12 packages deckloc needs to build and test, and nothing when they are all
# there already (idempotent). Run as root, or as a user with sudo.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libopencv-dev libceres-dev libccd-dev libyaml-cpp-dev libnanoflann-dev libembree-dev
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  # CAN hardware-in-the-loop tests: a VM with Debian's kernel (vcan), tc, candump
  qemu-system-x86 busybox-static iproute2 can-utils python3
  chromium  # renders report.html headless in the report test (tests/scenario/report_render.cmake)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# The HIL VM's kernel and initramfs (toolchain/vm_prepare.sh fetches Debian's kernel package with
# apt-get download; nothing is installed). A failure here is reported but does not stop the build.
prepare_vm() {
  "$(dirname "$0")/vm_prepare.sh" >/dev/null || echo "bootstrap: the HIL VM could not be prepared" >&2
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "bootstrap: all ${#PACKAGES[@]} packages present"
  prepare_vm
  exit 0
fi

as_root=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
  else
    echo "bootstrap: missing packages (${missing[*]}); run this script as root" >&2
    exit 1
  fi
fi

echo "bootstrap: installing ${missing[*]}"
"${as_root[@]}" apt-get update -q
DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
prepare_vm
