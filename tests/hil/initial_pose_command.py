"""The deck handler's DL_SetInitialPose in a HIL run: the frame to send, and the check that the
service applied it (health.csv says fusion restarted there; fused.tum continues from it).

usage: initial_pose_command.py frame DBC X Y YAW_DEG SPOT
         prints the frame for cansend (ID#HEX), encoded with dbc.py (independent of the service)
       initial_pose_command.py check FUSED_TUM HEALTH_CSV X Y YAW_DEG START_X START_Y
         exit 1 unless fusion reported the restart and every fused pose after it lies within
         MAX_DISTANCE_M of the commanded spot and MAX_YAW_DEG of its heading, and every pose
         before it near the configured start (the run is short: the aircraft moves < 2 m)
"""
import csv
import math
import sys

import dbc

MAX_DISTANCE_M = 3.0
MAX_YAW_DEG = 5.0
# The health row carries the stamp of the message before which fusion took the command; the nodes
# solved while that message was processed, up to this long before it, may be on either side.
AMBIGUOUS_S = 0.25


def yaw_deg(qx, qy, qz, qw):
    return math.degrees(math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz)))


def frame(dbc_path, x, y, yaw, spot):
    messages = dbc.load(dbc_path)
    m = next(m for m in messages.values() if m.name == 'DL_SetInitialPose')
    data = m.encode({'InitX': x, 'InitY': y, 'InitYaw': yaw, 'ParkingSpot': spot, 'Counter': 0})
    print(f'{m.frame_id:03X}#{data.hex().upper()}')


def check(fused_path, health_path, x, y, yaw, start_x, start_y):
    restart_s = None
    with open(health_path, newline='', encoding='utf-8') as f:
        for row in csv.DictReader(f):
            if row['sensor'] == 'fusion' and "restarted at the deck handler's pose" in row['reason']:
                restart_s = float(row['stamp_s'])
                print(f'initial_pose_command: health.csv at {restart_s:.3f} s: {row["reason"]}')
                break
    if restart_s is None:
        print("initial_pose_command: FAIL: no fusion row says it restarted at the deck handler's pose")
        return 1
    failures = after = 0
    with open(fused_path, encoding='utf-8') as f:
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            t, px, py, _, qx, qy, qz, qw = (float(v) for v in line.split())
            d = math.hypot(px - x, py - y)
            dyaw = (yaw_deg(qx, qy, qz, qw) - yaw + 180) % 360 - 180
            at_spot = d <= MAX_DISTANCE_M and abs(dyaw) <= MAX_YAW_DEG
            at_start = math.hypot(px - start_x, py - start_y) <= MAX_DISTANCE_M
            if restart_s - AMBIGUOUS_S < t <= restart_s:
                if not (at_spot or at_start):
                    failures += 1
                    print(f'initial_pose_command: FAIL: fused pose at {t:.3f} s is neither at the start nor at the spot')
            elif t > restart_s:
                after += 1
                if not at_spot:
                    failures += 1
                    print(f'initial_pose_command: FAIL: fused pose at {t:.3f} s is {d:.2f} m and {dyaw:.1f} deg '
                          f'from the commanded spot')
            elif not at_start:
                failures += 1
                print(f'initial_pose_command: FAIL: fused pose at {t:.3f} s, before the command, is not at the start')
    if after == 0:
        print('initial_pose_command: FAIL: no fused pose after the restart')
        return 1
    print(f'initial_pose_command: {after} fused poses after the restart, {failures} off the commanded spot')
    return 1 if failures else 0


def main(argv):
    if len(argv) == 7 and argv[1] == 'frame':
        frame(argv[2], float(argv[3]), float(argv[4]), float(argv[5]), int(argv[6]))
        return 0
    if len(argv) == 9 and argv[1] == 'check':
        return check(argv[2], argv[3], *(float(v) for v in argv[4:9]))
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == '__main__':
    sys.exit(main(sys.argv))
