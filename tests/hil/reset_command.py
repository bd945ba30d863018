"""The flight computer's DL_Reset (target All) in a HIL run: the frame to send, and the check that
the service applied it: the CAN row says which parts restart, the lidar odometry reports its
restart, fusion restarted at its latest pose, and lo.tum goes on through the restart without a
jump (the odometry keeps its pose and registers the next scan against the last), up to a later
pause of the odometry if there is one.

usage: reset_command.py frame DBC TARGET
         prints the frame for cansend (ID#HEX), encoded with dbc.py (independent of the service)
       reset_command.py check HEALTH_CSV LO_TUM
         exit 1 unless all of the above hold
"""
import csv
import math
import sys

import dbc

EXPECTED_PARTS = ('fusion restarts at its latest pose', 'odometries restart at their latest poses',
                  'calibration restarts from the configured mount')
# A jump: a step between two scans more than this many times the median step, and over 5 cm.
JUMP_FACTOR = 3.0
JUMP_FLOOR_M = 0.05


def frame(dbc_path, target):
    messages = dbc.load(dbc_path)
    m = next(m for m in messages.values() if m.name == 'DL_Reset')
    data = m.encode({'ResetTarget': target, 'Counter': 0})
    print(f'{m.frame_id:03X}#{data.hex().upper()}')


def first_row(health_path, sensor, text):
    with open(health_path, newline='', encoding='utf-8') as f:
        for row in csv.DictReader(f):
            if row['sensor'] == sensor and text in row['reason']:
                return row
    return None


def check(health_path, lo_path):
    failures = []
    ack = first_row(health_path, 'can', 'received DL_Reset target=0')
    if ack is None:
        failures.append('no can row says DL_Reset was received')
    else:
        print(f'reset_command: health.csv at {float(ack["stamp_s"]):.3f} s: {ack["reason"]}')
        failures += [f'the can row does not say "{p}"' for p in EXPECTED_PARTS if p not in ack['reason']]
    restart = first_row(health_path, 'lidar_odometry', 'restarting: a new map')
    if restart is None:
        failures.append('no lidar_odometry row says it restarted')
    if first_row(health_path, 'fusion', 'restarted at its latest pose') is None:
        failures.append('no fusion row says it restarted at its latest pose')
    poses = []
    with open(lo_path, encoding='utf-8') as f:
        for line in f:
            if line.strip() and not line.startswith('#'):
                v = [float(x) for x in line.split()]
                poses.append((v[0], v[1], v[2]))
    # The steps from the start to a pause of the odometry (a later mode request) if there is one:
    # after a pause the odometry starts again from nothing, which mode_command.py checks.
    pause = first_row(health_path, 'lidar_odometry', 'paused (mode')
    end_s = float(pause['stamp_s']) if pause is not None else math.inf
    poses = [p for p in poses if p[0] < end_s]
    steps = [(b[0], math.hypot(b[1] - a[1], b[2] - a[2])) for a, b in zip(poses, poses[1:])]
    if restart is not None and steps:
        restart_s = float(restart['stamp_s'])
        if not any(t > restart_s for t, _ in steps):
            failures.append('lo.tum has no scan after the restart')
        median = sorted(s for _, s in steps)[len(steps) // 2]
        limit = max(JUMP_FACTOR * median, JUMP_FLOOR_M)
        for t, s in steps:
            if s > limit:
                failures.append(f'lo.tum jumps {s:.3f} m into {t:.3f} s (median step {median:.3f} m)')
        print(f'reset_command: lidar odometry restarted at {restart_s:.3f} s; largest lo.tum step '
              f'{max(s for _, s in steps):.3f} m, median {median:.3f} m (before {end_s:.3f} s)')
    for f in failures:
        print(f'reset_command: FAIL: {f}')
    return 1 if failures else 0


def main(argv):
    if len(argv) == 4 and argv[1] == 'frame':
        frame(argv[2], int(argv[3]))
        return 0
    if len(argv) == 4 and argv[1] == 'check':
        return check(argv[2], argv[3])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == '__main__':
    sys.exit(main(sys.argv))
