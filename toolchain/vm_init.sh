#!/bin/sh
# /init of the HIL VM's initramfs (built by vm_prepare.sh): loads the virtio, 9p and CAN modules,
# mounts the host's root read-only over 9p and the run's output directory writable, creates vcan0,
# and runs the command script inside the host root (chroot). The result comes back on the console
# as DECKLOC_VM_EXIT=<status>; then the VM powers off. The host's /tmp stays visible (read-only),
# so a scratch TMPDIR is made inside the output directory.
/bin/busybox mkdir -p /bin /proc /sys /dev /host
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev

# Load in dependency order; a second pass picks up any module whose dependency came late.
for pass in 1 2 3; do
  for m in $(cat /modules/order); do
    grep -q "^$(echo "$m" | tr - _) " /proc/modules || insmod "/modules/$m.ko" 2>/dev/null
  done
done
for m in $(cat /modules/order); do
  grep -q "^$(echo "$m" | tr - _) " /proc/modules || echo "deckloc-vm: module $m did not load"
done

arg() { tr ' ' '\n' < /proc/cmdline | sed -n "s/^deckloc\.$1=//p"; }
OUT=$(arg out)
SCRIPT=$(arg script)

status=1
if ! mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144,cache=loose,ro host /host; then
  echo "deckloc-vm: cannot mount the host root over 9p"
elif ! mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 out "/host$OUT"; then
  echo "deckloc-vm: cannot mount the output directory $OUT"
else
  mount -t proc proc /host/proc
  mount -t sysfs sys /host/sys
  mount -t devtmpfs dev /host/dev
  chroot /host /usr/bin/env PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root /bin/sh -c "ip link set lo up; ip link add dev vcan0 type vcan && ip link set vcan0 up && \
    mkdir -p '$OUT/tmp' && cd '$OUT' && TMPDIR='$OUT/tmp' DECKLOC_CAN_IF=vcan0 DECKLOC_HIL_WHERE=vm /bin/sh '$SCRIPT'"
  status=$?
  sync
fi
echo "DECKLOC_VM_EXIT=$status"
poweroff -f
