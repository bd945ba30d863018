"""Decodes a candump capture of deckloc's CAN output with the DBC (dbc.py, independent of the
project's encoder) and holds it against the run's trajectory file.

usage: can_capture_check.py DBC CANDUMP_LOG TUM HEALTH_CSV SUMMARY_JSON [--pose-rate HZ]
                            [--uncertainty CSV] [--metrics METRICS_JSON]

Checks (exit 1 when one fails): every frame's checksum; every message's rolling counter without a
gap (frames lost); every pose of the TUM file on the bus once, as a complete pose group, equal to
the file to the signals' resolution; with --uncertainty (fused_uncertainty.csv), each pose's
DL_PoseQuality (the frame after its group) equal to the file's standard deviations to their
resolution (larger ones one step below "not available") and its CameraUsed / LidarUsed to the
file's. A pose that reached the output after a DL_ModeRequest Standby or Maintenance is rightly
withheld: with --metrics (the run's metrics.json) as many poses may be missing as its
can.poses_withheld_by_mode counts, and no more. Measures: cycle-time jitter of DL_PoseTime, latency from a
pose's stamp to its frame on the bus (when the run was paced in real time: the service reports
the pacing in health.csv), and bus load at 500 kbit/s and 1 Mbit/s.
"""
import argparse
import json
import math
import re
import statistics
import sys

import dbc

# Bits of a classic base-format data frame with n data bytes, without stuffing: SOF 1, id 11,
# RTR 1, IDE 1, r0 1, DLC 4, data 8n, CRC 15, delimiters and ACK 3, EOF 7, intermission 3.
def frame_bits(n, worst_case_stuffing=False):
    bits = 47 + 8 * n
    if worst_case_stuffing:
        bits += (34 + 8 * n - 1) // 4  # the stuffed span is SOF..CRC
    return bits


def percentile(values, q):
    if not values:
        return None
    s = sorted(values)
    k = min(len(s) - 1, max(0, int(math.ceil(q * len(s))) - 1))
    return s[k]


def ypr_deg(qx, qy, qz, qw):
    yaw = math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (qw * qy - qz * qx))))
    roll = math.atan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy))
    return [math.degrees(a) for a in (yaw, pitch, roll)]


def read_candump(path):
    frames = []
    line_re = re.compile(r'^\((\d+\.\d+)\)\s+(\S+)\s+([0-9A-Fa-f]+)#([0-9A-Fa-f]*)\s*$')
    with open(path, encoding='utf-8') as f:
        for line in f:
            m = line_re.match(line)
            if m:
                frames.append((float(m.group(1)), int(m.group(3), 16), bytes.fromhex(m.group(4))))
    return frames


def read_tum(path):
    rows = []
    with open(path, encoding='utf-8') as f:
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            rows.append([float(v) for v in line.split()])
    return rows


def read_uncertainty(path):
    """fused_uncertainty.csv: {stamp in ms: row as a dict of floats}."""
    rows = {}
    with open(path, encoding='utf-8') as f:
        header = f.readline().strip().split(',')
        for line in f:
            if line.strip():
                row = dict(zip(header, (float(v) for v in line.strip().split(','))))
                rows[int(round(row['stamp_s'] * 1e9)) // 1000000 % (1 << 32)] = row
    return rows


def quality_mismatches(sig, got, row):
    """What of a decoded DL_PoseQuality differs from its row of the uncertainty file, and the
    largest difference of a standard deviation (m or deg)."""
    bad, worst = [], 0.0
    for name, want in (('StdX', row['std_x_m']), ('StdY', row['std_y_m']),
                       ('StdYaw', math.degrees(row['std_yaw_rad']))):
        s = sig[name]
        largest = s.maximum - s.factor  # the top raw value means "not available"
        expect = min(want, largest)
        err = abs(got[name] - expect)
        worst = max(worst, err)
        if err > 0.5 * s.factor + 1e-5 * max(1.0, want):  # + the file's six significant digits
            bad.append(f'{name} {got[name]} for {want:.6g}')
    for name, column in (('CameraUsed', 'camera_used'), ('LidarUsed', 'lidar_used')):
        if int(got[name]) != int(row[column]):
            bad.append(f'{name} {int(got[name])} for {int(row[column])}')
    return bad, worst


def read_pacing(path):
    with open(path, encoding='utf-8') as f:
        for line in f:
            m = re.search(r'data time ([0-9.]+) s played at CLOCK_MONOTONIC [0-9.]+ s = CLOCK_REALTIME ([0-9.]+) s', line)
            if m:
                return float(m.group(1)), float(m.group(2))
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('dbc_file')
    ap.add_argument('candump_log')
    ap.add_argument('tum')
    ap.add_argument('health_csv')
    ap.add_argument('summary_json')
    ap.add_argument('--pose-rate', type=float, default=10.0)
    ap.add_argument('--uncertainty', help="the stream's uncertainty file (fused_uncertainty.csv)")
    ap.add_argument('--metrics', help="the run's metrics.json: the poses its CAN output withheld by the mode")
    ap.add_argument('--playback-speed', type=float, default=1.0,
                    help='replay.playback_speed of a real-time run: data time runs this much faster than wall time')
    args = ap.parse_args()

    messages = dbc.load(args.dbc_file)
    by_name = {m.name: m for m in messages.values()}
    frames = read_candump(args.candump_log)
    failures = []
    if not frames:
        failures.append('no frames captured')

    bad_checksum = 0
    counter_gaps = 0
    last_counter = {}
    per_id = {}
    pose_groups = []
    current = {}
    awaiting_quality = None  # the last complete pose group, until its DL_PoseQuality
    for t, frame_id, data in frames:
        m = messages.get(frame_id)
        if m is None:
            failures.append(f'frame 0x{frame_id:X} not in the DBC')
            continue
        per_id[m.name] = per_id.get(m.name, 0) + 1
        if len(data) != m.length or not dbc.checksum_ok(frame_id, data):
            bad_checksum += 1
            continue
        v = m.decode(data)
        c = int(v['Counter'])
        if m.name in last_counter and c != (last_counter[m.name] + 1) % 16:
            counter_gaps += (c - last_counter[m.name] - 1) % 16
        last_counter[m.name] = c
        if m.name == 'DL_PoseTime':
            current = {'t_bus': t, 'counter': c, 'time': v}
            awaiting_quality = None
        elif m.name == 'DL_PoseQuality' and awaiting_quality is not None:
            awaiting_quality['DL_PoseQuality'] = v
            awaiting_quality = None
        elif m.name in ('DL_PosePosition', 'DL_PoseAttitude') and current.get('counter') == c:
            current[m.name] = v
            if 'DL_PosePosition' in current and 'DL_PoseAttitude' in current:
                pose_groups.append(current)
                awaiting_quality = current
                current = {}
    if bad_checksum:
        failures.append(f'{bad_checksum} frames with a bad checksum')
    if counter_gaps:
        failures.append(f'{counter_gaps} frames lost (rolling counter gaps)')

    # Poses: each TUM row once on the bus, equal to the resolution.
    tum = read_tum(args.tum)
    by_stamp = {}
    for g in pose_groups:
        by_stamp.setdefault(int(round(g['time']['PoseStamp'])), []).append(g)
    pos_sig = [by_name['DL_PosePosition'].signal(n) for n in ('PosX', 'PosY', 'PosZ')]
    att_sig = [by_name['DL_PoseAttitude'].signal(n) for n in ('Yaw', 'Pitch', 'Roll')]
    missing, duplicated, mismatched = 0, 0, 0
    max_pos_err, max_ang_err = 0.0, 0.0
    matched = []
    for row in tum:
        stamp_ms = int(round(row[0] * 1e9)) // 1000000 % (1 << 32)
        got = by_stamp.get(stamp_ms, [])
        if not got:
            missing += 1
            continue
        if len(got) > 1:
            duplicated += 1
        g = got[0]
        matched.append((row, g))
        for s, want in zip(pos_sig, row[1:4]):
            err = abs(g['DL_PosePosition'][s.name] - want)
            max_pos_err = max(max_pos_err, err)
            if err > 0.5 * s.factor + 1e-6:  # + the TUM file's own 1e-6 m rounding
                mismatched += 1
        for s, want in zip(att_sig, ypr_deg(*row[4:8])):
            err = abs((g['DL_PoseAttitude'][s.name] - want + 180) % 360 - 180)
            max_ang_err = max(max_ang_err, err)
            if err > 0.5 * s.factor + 1e-4:  # + the quaternion's 1e-9 rounding, in degrees
                mismatched += 1
    withheld = 0
    if args.metrics:
        with open(args.metrics, encoding='utf-8') as f:
            can = json.load(f).get('can') or {}
        withheld = int(can.get('poses_withheld_by_mode', 0))
        if can.get('poses_rate_limited'):
            failures.append(f"{can['poses_rate_limited']} poses held back by the rate limit")
    if missing != withheld:
        failures.append(f'{missing} of {len(tum)} poses of {args.tum} never on the bus '
                        f'({withheld} withheld by the mode)')
    if duplicated:
        failures.append(f'{duplicated} poses sent more than once')
    if mismatched:
        failures.append(f'{mismatched} pose signals differ from the file beyond their resolution')
    if len(pose_groups) + withheld != len(tum):
        failures.append(f'{len(pose_groups)} pose groups on the bus for {len(tum)} poses in the file')

    # Each pose's quality against the uncertainty file.
    quality = None
    if args.uncertainty:
        rows = read_uncertainty(args.uncertainty)
        qsig = {n: by_name['DL_PoseQuality'].signal(n) for n in ('StdX', 'StdY', 'StdYaw')}
        no_quality, no_row, differ, worst_std = 0, 0, [], 0.0
        for row, g in matched:
            stamp_ms = int(round(row[0] * 1e9)) // 1000000 % (1 << 32)
            if 'DL_PoseQuality' not in g:
                no_quality += 1
            elif stamp_ms not in rows:
                no_row += 1
            else:
                bad, worst = quality_mismatches(qsig, g['DL_PoseQuality'], rows[stamp_ms])
                worst_std = max(worst_std, worst)
                if bad:
                    differ.append(f'{row[0]:.3f} s: ' + ', '.join(bad))
        if no_quality:
            failures.append(f'{no_quality} pose groups without their DL_PoseQuality')
        if no_row:
            failures.append(f'{no_row} poses without a row in {args.uncertainty}')
        if differ:
            failures.append(f'{len(differ)} DL_PoseQuality differ from {args.uncertainty}, first {differ[0]}')
        std_x = [g['DL_PoseQuality']['StdX'] for _, g in matched if 'DL_PoseQuality' in g]
        quality = {'checked': len(matched) - no_quality - no_row, 'max_std_difference': worst_std,
                   'std_x_m_first_last': [std_x[0], std_x[-1]] if std_x else None}

    # Cycle time of the pose message (bus time between successive DL_PoseTime frames).
    bus_times = [g['t_bus'] for g in pose_groups]
    intervals = [b - a for a, b in zip(bus_times, bus_times[1:])]
    nominal = 1.0 / args.pose_rate / args.playback_speed
    jitter = [abs(i - nominal) for i in intervals]

    # Latency from the pose's stamp to the bus, in real-time runs.
    pacing = read_pacing(args.health_csv)
    latency_ms = []
    if pacing is not None:
        data_origin, realtime_origin = pacing
        for row, g in matched:
            latency_ms.append(1e3 * (g['t_bus'] - (realtime_origin + (row[0] - data_origin) / args.playback_speed)))

    duration = frames[-1][0] - frames[0][0] if len(frames) > 1 else 0.0
    bits_nominal = sum(frame_bits(len(d)) for _, _, d in frames)
    bits_worst = sum(frame_bits(len(d), True) for _, _, d in frames)
    load = {}
    for rate in (500000, 1000000):
        load[f'{rate // 1000}k'] = {
            'nominal_percent': 100.0 * bits_nominal / duration / rate if duration else None,
            'worst_case_stuffing_percent': 100.0 * bits_worst / duration / rate if duration else None,
        }

    # The same at the DBC's cycle times (the defaults of the can: config section), independent of
    # how fast the run went: a lock-step capture in a VM is not paced like the aircraft's bus.
    cyclic_bits = sum(frame_bits(m.length) * 1000.0 / m.cycle_ms for m in messages.values() if m.cycle_ms > 0
                      and m.sender == 'DECKLOC')
    cyclic_worst = sum(frame_bits(m.length, True) * 1000.0 / m.cycle_ms for m in messages.values() if m.cycle_ms > 0
                       and m.sender == 'DECKLOC')
    cyclic_frames = sum(1000.0 / m.cycle_ms for m in messages.values() if m.cycle_ms > 0 and m.sender == 'DECKLOC')
    load_at_cycle_times = {'frames_per_s': cyclic_frames}
    for rate in (500000, 1000000):
        load_at_cycle_times[f'{rate // 1000}k'] = {'nominal_percent': 100.0 * cyclic_bits / rate,
                                                   'worst_case_stuffing_percent': 100.0 * cyclic_worst / rate}

    def ms(x):
        return None if x is None else round(1e3 * x, 3)

    summary = {
        'frames': len(frames),
        'frames_per_message': per_id,
        'capture_s': round(duration, 3),
        'frames_lost_counter_gaps': counter_gaps,
        'bad_checksums': bad_checksum,
        'poses_in_file': len(tum),
        'pose_groups_on_bus': len(pose_groups),
        'poses_missing': missing,
        'poses_withheld_by_mode': withheld,
        'max_position_error_m': max_pos_err,
        'max_angle_error_deg': max_ang_err,
        'pose_quality': quality,
        'pose_cycle_ms': {
            'nominal': ms(nominal),
            'mean': ms(statistics.mean(intervals)) if intervals else None,
            'stdev': ms(statistics.pstdev(intervals)) if intervals else None,
            'min': ms(min(intervals)) if intervals else None,
            'max': ms(max(intervals)) if intervals else None,
            'abs_deviation_p50': ms(percentile(jitter, 0.5)),
            'abs_deviation_p99': ms(percentile(jitter, 0.99)),
        },
        'latency_stamp_to_bus_ms': None if not latency_ms else {
            'p50': round(percentile(latency_ms, 0.5), 3),
            'p99': round(percentile(latency_ms, 0.99), 3),
            'min': round(min(latency_ms), 3),
            'max': round(max(latency_ms), 3),
        },
        'bus_load_capture': load,
        'bus_load_at_dbc_cycle_times': load_at_cycle_times,
        'failures': failures,
    }
    with open(args.summary_json, 'w', encoding='utf-8') as f:
        json.dump(summary, f, indent=2)
    print(json.dumps(summary, indent=2))
    for msg in failures:
        print('FAIL', msg)
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main())
