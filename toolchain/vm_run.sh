#!/usr/bin/env bash
# Runs a HIL test script against a real Linux CAN stack, and exits with its status.
#   vm_run.sh OUT_DIR SCRIPT [ARG]...
# SCRIPT (a sh script, given the ARGs) runs with OUT_DIR as working directory and DECKLOC_CAN_IF naming a vcan
# interface that is up. Where the host kernel has vcan (and we may create one) it runs here;
# otherwise in a qemu VM booting Debian's kernel (vm_prepare.sh) with the host root read-only over
# 9p and OUT_DIR writable, which takes ~8 s plus the script under TCG. When neither works the test
# is skipped (exit 77) and says so loudly -- unless DECKLOC_HIL_REQUIRED=1, then it fails.
# DECKLOC_HIL_WHERE=host|vm forces one; DECKLOC_VM_CPUS / DECKLOC_VM_MEM_MB size the VM.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="$(mkdir -p "$1" && cd "$1" && pwd)"
script_file="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"
shift 2
# The command line goes into a wrapper in OUT_DIR, so that arguments need no kernel-command-line
# quoting; the VM and the host run the same wrapper.
script="$out/vm_command.sh"
{
  printf 'exec sh %q' "$script_file"
  for a in "$@"; do printf ' %q' "$a"; done
  printf '\n'
} > "$script"
where="${DECKLOC_HIL_WHERE:-auto}"
timeout_s="${DECKLOC_VM_TIMEOUT_S:-600}"

skip() {
  echo "################################################################################" >&2
  echo "HIL TEST SKIPPED: $*" >&2
  echo "################################################################################" >&2
  if [ "${DECKLOC_HIL_REQUIRED:-0}" = 1 ]; then exit 1; fi
  exit 77
}

if [ "$where" != vm ]; then
  ifname="dlhil$$"
  if ip link add dev "$ifname" type vcan 2>/dev/null; then
    trap 'ip link del dev "$ifname" 2>/dev/null || true' EXIT
    ip link set "$ifname" up
    echo "vm_run: host kernel vcan ($ifname)"
    start=$(date +%s%N)
    set +e
    (cd "$out" && DECKLOC_CAN_IF="$ifname" DECKLOC_HIL_WHERE=host sh "$script")
    rc=$?
    set -e
    echo "vm_run: wall $(( ($(date +%s%N) - start) / 1000000 )) ms, exit $rc"
    exit $rc
  fi
  [ "$where" = host ] && skip "DECKLOC_HIL_WHERE=host but the host kernel cannot create a vcan interface"
fi

command -v qemu-system-x86_64 >/dev/null || skip "no host vcan and no qemu-system-x86_64 (toolchain/bootstrap.sh installs it)"
cache="$("$here/vm_prepare.sh")" || skip "the VM kernel/initramfs could not be prepared (see above)"

# TCG by default: a /dev/kvm may exist where nested virtualisation does not work (it hangs).
accel="${DECKLOC_VM_ACCEL:-tcg}"
console="$out/vm_console.log"
start=$(date +%s%N)
set +e
timeout "$timeout_s" qemu-system-x86_64 \
  -machine q35,accel="$accel" -cpu max -smp "${DECKLOC_VM_CPUS:-1}" -m "${DECKLOC_VM_MEM_MB:-1024}" \
  -kernel "$cache/vmlinuz" -initrd "$cache/initramfs.cpio.gz" \
  -append "console=ttyS0 quiet loglevel=3 panic=-1 deckloc.out=$out deckloc.script=$script" \
  -virtfs local,path=/,mount_tag=host,security_model=none,multidevs=remap,readonly=on \
  -virtfs local,path="$out",mount_tag=out,security_model=none,multidevs=remap \
  -display none -serial stdio -monitor none -no-reboot -nodefaults < /dev/null > "$console" 2>&1
qemu_rc=$?
set -e
wall_ms=$(( ($(date +%s%N) - start) / 1000000 ))
tr -d '\r' < "$console" | grep -v '^DECKLOC_VM_EXIT=' || true
rc=$(tr -d '\r' < "$console" | sed -n 's/^DECKLOC_VM_EXIT=\([0-9]*\).*/\1/p' | tail -1)
echo "vm_run: VM ($accel) wall ${wall_ms} ms"
if [ -z "$rc" ]; then
  echo "vm_run: the VM ended without an exit marker (qemu status $qemu_rc; timeout ${timeout_s} s)" >&2
  exit 1
fi
exit "$rc"
