"""Holds the project's CAN encoder against config/deckloc.dbc, read independently (dbc.py).

usage: dbc_check.py DBC_FILE PROBE_OUTPUT
PROBE_OUTPUT is what can_codec_probe prints. Checks: the DBC and the code list the same messages,
ids, signals and cycle times; every frame decodes to its value (saturated to the signal's limits)
within half the signal's resolution; saturation is flagged exactly when a value was out of range;
checksums verify and counters roll per message.
"""
import sys

import dbc


def main(dbc_path, probe_path):
    messages = dbc.load(dbc_path)
    by_name = {m.name: m for m in messages.values()}
    failures = []
    table = {}
    frames = 0
    counters = {}
    with open(probe_path, encoding='utf-8') as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == 'MSG':
                name, frame_id, direction, cycle = parts[1], int(parts[2], 16), parts[3], int(parts[4])
                table[name] = frame_id
                m = by_name.get(name)
                if m is None:
                    failures.append(f'code has {name} but the DBC does not')
                    continue
                if m.frame_id != frame_id:
                    failures.append(f'{name}: id 0x{frame_id:X} in code, 0x{m.frame_id:X} in the DBC')
                if [s.name for s in m.signals] != parts[5:]:
                    failures.append(f'{name}: signals {parts[5:]} in code, {[s.name for s in m.signals]} in the DBC')
                if m.cycle_ms != cycle:
                    failures.append(f'{name}: cycle {cycle} ms in code, {m.cycle_ms} ms in the DBC')
                sender_is_us = m.sender == 'DECKLOC'
                if sender_is_us != (direction == 'tx'):
                    failures.append(f'{name}: direction {direction} in code, sender {m.sender} in the DBC')
            elif parts[0] == 'FRAME':
                frames += 1
                name, frame_id, data = parts[1], int(parts[2], 16), bytes.fromhex(parts[3])
                saturated, values = int(parts[4]), [float(v) for v in parts[5:]]
                m = messages[frame_id]
                if len(data) != m.length:
                    failures.append(f'{name}: {len(data)} bytes, DBC says {m.length}')
                if not dbc.checksum_ok(frame_id, data):
                    failures.append(f'{name} {parts[3]}: checksum does not verify')
                decoded = m.decode(data)
                expected_saturated = 0
                for s, v in zip(m.signals, values):
                    want = v
                    if v != v or v < s.minimum or v > s.maximum:  # NaN or out of range
                        expected_saturated += 1
                        want = s.minimum if v != v or v < s.minimum else s.maximum
                    if abs(decoded[s.name] - want) > 0.5 * s.factor + 1e-9:
                        failures.append(f'{name}.{s.name}: sent {v}, decoded {decoded[s.name]} (want {want})')
                if expected_saturated != saturated:
                    failures.append(f'{name} {parts[3]}: encoder flagged {saturated} saturated, '
                                    f'{expected_saturated} were out of range')
                counter = decoded['Counter']
                if name in counters and counter != (counters[name] + 1) % 16:
                    failures.append(f'{name}: counter {counters[name]} -> {counter}')
                counters[name] = counter
    for name in by_name:
        if name not in table:
            failures.append(f'the DBC has {name} but the code does not')
    for msg in failures[:40]:
        print('FAIL', msg)
    print(f'dbc_check: {len(messages)} messages in the DBC, {len(table)} in code, {frames} frames decoded, '
          f'{len(failures)} failures')
    return 1 if failures or frames == 0 else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1], sys.argv[2]))
