#!/usr/bin/env bash
# Prepares the HIL VM (see vm_run.sh): Debian's own amd64 kernel, unpacked from its package
# (fetched with apt-get download, never installed), and a tiny busybox initramfs with the virtio,
# 9p and CAN modules of that kernel. Idempotent; prints the cache directory on success.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
cache="${DECKLOC_VM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/deckloc-vm}"
mkdir -p "$cache"
cd "$cache"
exec 9> "$cache/.lock"
flock 9  # tests run in parallel: one prepares, the others wait

modules=(virtio virtio_ring virtio_pci_legacy_dev virtio_pci_modern_dev virtio_pci netfs fscache 9pnet
         9pnet_virtio 9p can can-raw can-dev vcan sch_tbf)

deb=$(ls linux-image-*-amd64_*.deb 2>/dev/null | head -1 || true)
if [ -z "$deb" ]; then
  pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
  [ -n "$pkg" ] || { echo "vm_prepare: apt knows no linux-image-amd64 kernel package" >&2; exit 1; }
  echo "vm_prepare: fetching $pkg" >&2
  apt-get download -q "$pkg" >&2
  deb=$(ls linux-image-*-amd64_*.deb | head -1)
fi

stamp="$deb $(sha256sum "$here/vm_init.sh" | cut -c1-16) ${modules[*]}"
if [ -f ready ] && [ "$(cat ready)" = "$stamp" ]; then
  echo "$cache"
  exit 0
fi

rm -rf kernel initramfs initramfs.cpio.gz ready
dpkg -x "$deb" kernel
vmlinuz=$(ls kernel/boot/vmlinuz-* | head -1)
kver=${vmlinuz##*/vmlinuz-}
busybox=$(command -v busybox || true)
[ -n "$busybox" ] || { echo "vm_prepare: busybox (busybox-static) is missing" >&2; exit 1; }
if ldd "$busybox" 2>&1 | grep -q '=>'; then
  echo "vm_prepare: $busybox is dynamically linked; install busybox-static" >&2
  exit 1
fi
mkdir -p initramfs/bin initramfs/modules
cp "$busybox" initramfs/bin/busybox
ln -s busybox initramfs/bin/sh
cp "$here/vm_init.sh" initramfs/init
chmod +x initramfs/init
: > initramfs/modules/order
for m in "${modules[@]}"; do
  ko=$(find "kernel/lib/modules/$kver" -name "$m.ko" -o -name "$m.ko.xz" | head -1)
  [ -n "$ko" ] || { echo "vm_prepare: kernel $kver has no module $m" >&2; exit 1; }
  case "$ko" in
    *.xz) xz -dc "$ko" > "initramfs/modules/$m.ko" ;;
    *) cp "$ko" "initramfs/modules/$m.ko" ;;
  esac
  echo "$m" >> initramfs/modules/order
done
cp "$vmlinuz" vmlinuz
(cd initramfs && find . | busybox cpio -o -H newc 2>/dev/null) | gzip -1 > initramfs.cpio.gz
rm -rf kernel
echo "$stamp" > ready
echo "$cache"
