"""The stream parser as it was before it was made linear-time: it rescans its buffer on every read.

Kept verbatim (but for this docstring and the renamed class) as the oracle of
test_stream_parser: :class:`planar2t.dynamixel.stream.StreamParser` must return the same frames,
count the same CRC errors and hold back the same bytes, read by read.
"""

from __future__ import annotations

from planar2t.dynamixel.protocol import HEADER, MAX_PACKET, Packet, crc16, unstuff


class RescanningParser:
    """Incremental parser that finds frames amid garbage, echoes and split reads.

    Feed it whatever the port returned; :meth:`feed` returns the complete CRC-valid frames
    found so far (instruction echoes included: the caller filters by instruction and ID).
    Frames with a bad CRC are counted in :attr:`crc_errors` and skipped. A header whose
    claimed LENGTH is implausible is treated as garbage; one whose frame is still incomplete
    is abandoned if a later, complete, CRC-valid frame is already in the buffer (so a false
    header in garbage cannot swallow the real reply).
    """

    def __init__(self, max_packet: int = MAX_PACKET) -> None:
        self._buf = bytearray()
        self.max_packet = max_packet
        self.crc_errors = 0

    def reset(self) -> None:
        """Forget buffered bytes and counters (before a new transaction)."""
        self._buf.clear()
        self.crc_errors = 0

    @property
    def buffered(self) -> int:
        """Bytes held back waiting for the rest of a frame."""
        return len(self._buf)

    def _complete_at(self, i: int) -> int:
        """End of a plausible frame starting at ``i``: -1 incomplete, -2 not a frame."""
        buf = self._buf
        if len(buf) - i < 7:
            return -1
        length = buf[i + 5] | buf[i + 6] << 8
        if length < 3 or length + 7 > self.max_packet or buf[i + 4] in (0xFD, 0xFF):
            return -2
        end = i + 7 + length
        return end if end <= len(buf) else -1

    def _crc_ok(self, i: int, end: int) -> bool:
        buf = self._buf
        return crc16(memoryview(buf)[i:end - 2]) == (buf[end - 2] | buf[end - 1] << 8)

    def feed(self, data: bytes) -> list[Packet]:
        """Add received bytes; return every complete, CRC-valid frame now available."""
        buf = self._buf
        buf += data
        out: list[Packet] = []
        start = 0
        while True:
            i = buf.find(HEADER, start)
            if i < 0:
                # Keep a tail that may be the start of a header split across reads.
                keep = 0
                for k in (3, 2, 1):
                    if len(buf) - start >= k and buf.endswith(HEADER[:k]):
                        keep = k
                        break
                del buf[:len(buf) - keep]
                return out
            end = self._complete_at(i)
            if end == -2:
                start = i + 1
                continue
            if end == -1:
                later = self._later_frame(i + 1)
                if later < 0:
                    del buf[:i]
                    return out
                start = later
                continue
            if not self._crc_ok(i, end):
                self.crc_errors += 1
                start = i + 1
                continue
            frame = bytes(buf[i:end])
            out.append(Packet(frame[4], frame[7], unstuff(frame[8:-2]), frame))
            start = end

    def _later_frame(self, start: int) -> int:
        buf = self._buf
        while True:
            j = buf.find(HEADER, start)
            if j < 0:
                return -1
            end = self._complete_at(j)
            if end >= 0 and self._crc_ok(j, end):
                return j
            start = j + 1
