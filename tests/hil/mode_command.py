"""The flight computer's DL_ModeRequest in a HIL run: Standby, Maintenance, then Localize. The
frame to send, and the check that the service applied the three: the can rows say so, the
heartbeat's Mode follows (1, then 0, 3 and 1 again), no pose group goes out while the heartbeat
says Standby or Maintenance, the lidar odometry reports its pause and its resumption and writes no
lo.tum row between them, and fusion starts a new window after the pause.

usage: mode_command.py frame DBC MODE COUNTER
         prints the frame for cansend (ID#HEX), encoded with dbc.py (independent of the service)
       mode_command.py check DBC CANDUMP_LOG HEALTH_CSV LO_TUM
         exit 1 unless all of the above hold
"""
import csv
import sys

import dbc
from can_capture_check import read_candump, read_tum

STANDBY, LOCALIZE, MAINTENANCE = 0, 1, 3


def frame(dbc_path, mode, counter):
    messages = dbc.load(dbc_path)
    m = next(m for m in messages.values() if m.name == 'DL_ModeRequest')
    data = m.encode({'Mode': mode, 'Counter': counter})
    print(f'{m.frame_id:03X}#{data.hex().upper()}')


def rows(health_path, sensor, text):
    with open(health_path, newline='', encoding='utf-8') as f:
        return [r for r in csv.DictReader(f) if r['sensor'] == sensor and text in r['reason']]


def check(dbc_path, candump_path, health_path, lo_path):
    failures = []
    for mode, name in ((STANDBY, 'standby'), (MAINTENANCE, 'maintenance'), (LOCALIZE, 'localize')):
        ack = rows(health_path, 'can', f'received DL_ModeRequest mode={mode}')
        if not ack:
            failures.append(f'no can row says DL_ModeRequest mode={mode} was received')
        elif f'now {name}' not in ack[0]['reason']:
            failures.append(f'the can row does not say "now {name}": {ack[0]["reason"]}')
        else:
            print(f'mode_command: health.csv at {float(ack[0]["stamp_s"]):.3f} s: {ack[0]["reason"]}')

    # The heartbeat's Mode over the capture, and the pose groups while it said Standby or Maintenance.
    messages = dbc.load(dbc_path)
    by_name = {m.name: m for m in messages.values()}
    heartbeat, pose_time = by_name['DL_Heartbeat'], by_name['DL_PoseTime']
    modes = []  # (bus time, mode) at each change
    poses_in_standby = 0
    for t, frame_id, data in read_candump(candump_path):
        if frame_id == heartbeat.frame_id:
            mode = int(heartbeat.decode(data)['Mode'])
            if not modes or modes[-1][1] != mode:
                modes.append((t, mode))
        elif frame_id == pose_time.frame_id and modes and modes[-1][1] in (STANDBY, MAINTENANCE):
            poses_in_standby += 1
    sequence = [m for _, m in modes]
    if sequence != [LOCALIZE, STANDBY, MAINTENANCE, LOCALIZE]:
        failures.append(f'the heartbeat\'s Mode went {sequence}, not [1, 0, 3, 1]')
    else:
        print(f'mode_command: heartbeat Mode 0 for {modes[2][0] - modes[1][0]:.3f} s and Mode 3 for '
              f'{modes[3][0] - modes[2][0]:.3f} s of bus time')
    if poses_in_standby:
        failures.append(f'{poses_in_standby} pose groups on the bus while the heartbeat said Standby or Maintenance')

    paused = rows(health_path, 'lidar_odometry', 'paused (mode standby)')
    resumed = rows(health_path, 'lidar_odometry', 'resuming (mode localize)')
    if not paused or not resumed:
        failures.append('the lidar odometry has no paused and resuming rows')
    else:
        t0, t1 = float(paused[0]['stamp_s']), float(resumed[0]['stamp_s'])
        stamps = [r[0] for r in read_tum(lo_path)]
        inside = [t for t in stamps if t0 <= t < t1]
        after = [t for t in stamps if t >= t1]
        print(f'mode_command: lidar odometry paused at {t0:.3f} s, resumed at {t1:.3f} s; '
              f'{len(inside)} lo.tum rows between, {len(after)} after')
        if inside:
            failures.append(f'{len(inside)} lo.tum rows while the lidar odometry was paused')
        if not after:
            failures.append('no lo.tum row after the resumption')
    if not rows(health_path, 'fusion', 'resuming (mode localize): a new window'):
        failures.append('no fusion row says it started a new window after the pause')
    for f in failures:
        print(f'mode_command: FAIL: {f}')
    return 1 if failures else 0


def main(argv):
    if len(argv) == 5 and argv[1] == 'frame':
        frame(argv[2], int(argv[3]), int(argv[4]))
        return 0
    if len(argv) == 6 and argv[1] == 'check':
        return check(argv[2], argv[3], argv[4], argv[5])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == '__main__':
    sys.exit(main(sys.argv))
