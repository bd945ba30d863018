"""A small DBC reader and decoder, written for deckloc's tests independently of the C++ encoder.

It understands what config/deckloc.dbc uses: BO_ / SG_ lines (Intel and Motorola order, signed
and unsigned), GenMsgCycleTime attributes and VAL_ tables.
"""
import re

_BO = re.compile(r'^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)')
_SG = re.compile(r'^\s*SG_\s+(\w+)\s*(M|m\d+)?\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*'
                 r'\[([^|]+)\|([^\]]+)\]\s*"([^"]*)"\s*(.*)$')
_CYCLE = re.compile(r'^BA_\s+"GenMsgCycleTime"\s+BO_\s+(\d+)\s+(\d+)\s*;')
_VAL = re.compile(r'^VAL_\s+(\d+)\s+(\w+)\s+(.*);')


class Signal:
    def __init__(self, name, start, length, little_endian, signed, factor, offset, minimum, maximum, unit):
        self.name, self.start, self.length = name, start, length
        self.little_endian, self.signed = little_endian, signed
        self.factor, self.offset, self.minimum, self.maximum, self.unit = factor, offset, minimum, maximum, unit
        self.values = {}

    def raw(self, data):
        if self.little_endian:
            word = int.from_bytes(data, 'little')
            bits = (word >> self.start) & ((1 << self.length) - 1)
        else:  # Motorola: start is the MSB in the DBC's sawtooth numbering
            word = int.from_bytes(data, 'big')
            msb = (7 - self.start // 8) * 8 + (7 - self.start % 8)  # position counted from the MSB
            shift = len(data) * 8 - (msb + self.length)
            bits = (word >> shift) & ((1 << self.length) - 1)
        if self.signed and bits >> (self.length - 1):
            bits -= 1 << self.length
        return bits

    def decode(self, data):
        return self.raw(data) * self.factor + self.offset


class Message:
    def __init__(self, frame_id, name, length, sender):
        self.frame_id, self.name, self.length, self.sender = frame_id, name, length, sender
        self.signals = []
        self.cycle_ms = 0

    def signal(self, name):
        for s in self.signals:
            if s.name == name:
                return s
        raise KeyError(f'{self.name} has no signal {name}')

    def decode(self, data):
        return {s.name: s.decode(data) for s in self.signals}

    def encode(self, values):
        """Bytes 0-6 from physical values (Intel signals only; unnamed signals are 0), and the
        checksum in byte 7."""
        word = 0
        for name, value in values.items():
            s = self.signal(name)
            if not s.little_endian:
                raise ValueError(f'{self.name}.{name}: only Intel byte order is encoded')
            bits = round((value - s.offset) / s.factor) & ((1 << s.length) - 1)
            word |= bits << s.start
        data = bytearray(word.to_bytes(self.length, 'little'))
        data[7] = crc8_sae_j1850(bytes([self.frame_id & 0xFF, (self.frame_id >> 8) & 0xFF]) + bytes(data[:7]))
        return bytes(data)


def load(path):
    messages = {}
    current = None
    with open(path, encoding='utf-8') as f:
        for line in f:
            m = _BO.match(line)
            if m:
                current = Message(int(m.group(1)), m.group(2), int(m.group(3)), m.group(4))
                messages[current.frame_id] = current
                continue
            m = _SG.match(line)
            if m and current is not None:
                current.signals.append(Signal(
                    m.group(1), int(m.group(3)), int(m.group(4)), m.group(5) == '1', m.group(6) == '-',
                    float(m.group(7)), float(m.group(8)), float(m.group(9)), float(m.group(10)), m.group(11)))
                continue
            if not line.strip():
                current = None
            m = _CYCLE.match(line)
            if m:
                messages[int(m.group(1))].cycle_ms = int(m.group(2))
                continue
            m = _VAL.match(line)
            if m:
                pairs = re.findall(r'(-?\d+)\s+"([^"]*)"', m.group(3))
                messages[int(m.group(1))].signal(m.group(2)).values = {int(k): v for k, v in pairs}
    return messages


def crc8_sae_j1850(data):
    crc = 0xFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def checksum_ok(frame_id, data):
    """The DBC's comment defines the checksum: CRC-8 SAE J1850 over id (low, high) + bytes 0-6."""
    return crc8_sae_j1850(bytes([frame_id & 0xFF, (frame_id >> 8) & 0xFF]) + bytes(data[:7])) == data[7]
