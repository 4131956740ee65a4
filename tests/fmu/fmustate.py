"""Reads and writes TubePump's serialized FMU states (the layout in docs/fmu.md),
so that tests can damage or change one field and make the header right again.

Header: b"FMI2STAT", format (u32 LE), guid (u8 length + bytes), state machine
state (u8), last successful time (f64 LE), payload length (u64 LE), FNV-1a-64
(u64 LE) of every byte before it and of the payload; then the payload (postcard).
The payload starts with the settable variables in the XML's order (Real: f64 LE,
Integer: zigzag varint, Boolean: one byte, String: varint length + UTF-8), then
the user-set bits (varint), the start time and the time (f64 LE)."""
import struct

FNV_OFFSET = 0xCBF29CE484222325
FNV_PRIME = 0x100000001B3
MODES = {"instantiated": 0, "initializationMode": 1, "stepComplete": 2, "stepFailed": 3,
         "terminated": 4, "error": 5, "fatal": 6}


def fnv1a64(data):
    h = FNV_OFFSET
    for b in data:
        h = ((h ^ b) * FNV_PRIME) & 0xFFFFFFFFFFFFFFFF
    return h


def varint(n):
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        if n:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def read_varint(data, i):
    n, shift = 0, 0
    while True:
        b = data[i]
        i += 1
        n |= (b & 0x7F) << shift
        shift += 7
        if not b & 0x80:
            return n, i


def zigzag(n):
    return (n << 1) ^ (n >> 31) if n >= 0 else ((-n - 1) << 1) | 1


def unzigzag(z):
    return (z >> 1) ^ -(z & 1)


class SerializedState:
    """A serialized state split into its header and its payload's fields."""

    def __init__(self, data, md):
        data = bytes(data)
        assert data[:8] == b"FMI2STAT"
        self.format = struct.unpack_from("<I", data, 8)[0]
        n = data[12]
        self.guid = data[13:13 + n]
        i = 13 + n
        self.mode = data[i]
        self.last_successful_time = struct.unpack_from("<d", data, i + 1)[0]
        self.length, self.checksum = struct.unpack_from("<QQ", data, i + 9)
        self.payload = data[i + 25:]
        assert self.length == len(self.payload)
        assert self.checksum == fnv1a64(data[:i + 17] + self.payload), "the state's own checksum"
        self.settable = [(v.name, v.type) for v in md.modelVariables if v.causality in ("input", "parameter")]
        self._read_values()

    def _read_values(self):
        p, i = self.payload, 0
        self.values, self.spans = {}, {}
        for name, ty in self.settable:
            start = i
            if ty == "Real":
                value = struct.unpack_from("<d", p, i)[0]
                i += 8
            elif ty == "Integer":
                z, i = read_varint(p, i)
                value = unzigzag(z)
            elif ty == "Boolean":
                value = bool(p[i])
                i += 1
            else:
                n, i = read_varint(p, i)
                value = p[i:i + n].decode()
                i += n
            self.values[name] = value
            self.spans[name] = (start, i)
        self.user_set, i = read_varint(p, i)
        self.spans["user_set"] = (self.spans[self.settable[-1][0]][1], i)
        self.spans["start_time"] = (i, i + 8)
        self.spans["time"] = (i + 8, i + 16)
        self.start_time, self.time = struct.unpack_from("<dd", p, i)

    def with_field(self, name, value):
        """The payload with one field (a settable variable, `start_time` or `time`) changed."""
        a, b = self.spans[name]
        ty = dict(self.settable).get(name, "Real")
        if ty == "Real":
            new = struct.pack("<d", value)
        elif ty == "Integer":
            new = varint(zigzag(value))
        elif ty == "Boolean":
            new = bytes([1 if value else 0])
        else:
            raw = value.encode()
            new = varint(len(raw)) + raw
        return self.payload[:a] + new + self.payload[b:]

    def bytes(self, payload=None, mode=None, last_successful_time=None, length=None, checksum=None):
        """The serialized state again, header made right (unless told otherwise)."""
        payload = self.payload if payload is None else payload
        head = (b"FMI2STAT" + struct.pack("<I", self.format) + bytes([len(self.guid)]) + self.guid
                + bytes([self.mode if mode is None else mode])
                + struct.pack("<d", self.last_successful_time if last_successful_time is None else last_successful_time)
                + struct.pack("<Q", len(payload) if length is None else length))
        sum_ = fnv1a64(head + payload) if checksum is None else checksum
        return head + struct.pack("<Q", sum_) + payload
