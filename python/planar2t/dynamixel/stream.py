"""Finding Protocol 2.0 frames in a received byte stream, in time linear in the bytes fed.

:class:`StreamParser` takes whatever the port returned (garbage, echoes of our own instruction,
frames split across reads) and hands back the complete, CRC-valid frames. Its rules are those of
a plain rescan of the buffer on every read (kept as the oracle in the tests); what this file adds
is memory, so that the work is the same however the stream is cut:

* every header is judged once, when its frame is complete, and the verdict is kept;
* a header whose claimed frame is still incomplete waits in a list sorted by its end, instead
  of being re-examined on every read;
* the CRCs of overlapping candidate frames come from one running CRC register
  (:mod:`.crc_linear`), so a frame's CRC costs a few look-ups, not a pass over its bytes;
* a read holding many headers (a burst of garbage full of false headers) is judged with NumPy.
"""

from __future__ import annotations

from array import array
from bisect import bisect_left, bisect_right, insort
from itertools import chain

import numpy as np
import numpy.typing as npt

from . import crc_linear
from .protocol import _CRC_TABLE, HEADER, MAX_PACKET, Packet, unstuff

_NONE = 1 << 62  # an offset beyond any stream
_HEAD = np.frombuffer(HEADER, dtype=np.uint8)
#: Headers in one read from which they are judged with NumPy (below, one by one is faster).
BULK_FROM = 64


class StreamParser:
    """Incremental parser that finds frames amid garbage, echoes and split reads.

    Feed it whatever the port returned; :meth:`feed` returns the complete CRC-valid frames
    found so far (instruction echoes included: the caller filters by instruction and ID).
    Frames with a bad CRC are counted in :attr:`crc_errors` and skipped. A header whose
    claimed LENGTH is implausible is treated as garbage; one whose frame is still incomplete
    is abandoned if a later, complete, CRC-valid frame is already in the buffer (so a false
    header in garbage cannot swallow the real reply).

    The work done is proportional to the bytes fed, however they are split: a header claiming a
    long frame is judged once, when its last byte arrives, not on every read before that.
    ``bulk_from`` (headers in one read from which NumPy judges them) changes only the speed.

    Examples
    --------
    A status packet split over two reads, after two bytes of noise:

    >>> from planar2t.dynamixel import StreamParser, protocol
    >>> frame = protocol.build_status(1, 0, bytes([3]))
    >>> parser = StreamParser()
    >>> parser.feed(b"\\x00\\x13" + frame[:5]), len(parser.feed(frame[5:]))
    ([], 1)
    """

    def __init__(self, max_packet: int = MAX_PACKET, *, bulk_from: int = BULK_FROM) -> None:
        for name, value, low, high in (("max_packet", max_packet, 10, 7 + 0xFFFF),
                                       ("bulk_from", bulk_from, 1, _NONE)):
            if not isinstance(value, int) or isinstance(value, bool) or not low <= value <= high:
                raise ValueError(f"{name} must be an int in {low}..{high}, got {value!r}")
        self._max_packet = max_packet
        self._bulk_from = bulk_from
        self._buf = bytearray()
        self.crc_errors = 0
        #: Work done so far: frames whose CRC was checked (each header at most once), and
        #: bytes run through the running CRC register (each byte once, but for the three
        #: bytes at most of a header split across two reads).
        self.judged = 0
        self.crc_bytes = 0
        self._forget(0)

    @property
    def max_packet(self) -> int:
        """Longest frame accepted, in bytes (fixed: the verdicts kept depend on it)."""
        return self._max_packet

    def reset(self) -> None:
        """Forget buffered bytes and counters (before a new transaction)."""
        self._buf.clear()
        self.crc_errors = self.judged = self.crc_bytes = 0
        self._forget(0)

    @property
    def buffered(self) -> int:
        """Bytes held back waiting for the rest of a frame."""
        return len(self._buf)

    @property
    def scanned(self) -> int:
        """Stream offset up to which every header has been found and judged (or queued).

        It only grows, by the bytes fed: the measure that the parser never rescans.
        """
        return self._scan

    def _forget(self, base: int) -> None:
        """Drop every kept verdict; ``base`` is the stream offset of ``_buf[0]`` from now on.

        Offsets are stream offsets (bytes fed since the last reset), so that trimming the
        buffer renumbers nothing.
        """
        self._base = base
        self._open: dict[int, int] = {}  # incomplete frame: offset → end (-1: LENGTH not in)
        self._open_at: list[int] = []  # their offsets, sorted
        self._valid: dict[int, int] = {}  # complete CRC-valid frame: offset → end
        self._valid_at: list[int] = []
        self._bad: list[int] = []  # offsets of complete frames with a bad CRC, sorted
        self._ends: list[tuple[int, int]] = []  # (end, offset) of open frames, sorted
        self._short: int | None = None  # open frame whose ID and LENGTH bytes are missing
        self._scan = base  # every header before this offset is known
        # The running CRC register before each byte from _regs_at on (any start value will do:
        # a frame's CRC is a difference of two of them, see crc_linear).
        self._regs = array("H")
        self._regs_at = base
        # Or, after a NumPy pass, the same as (origin, R(origin), first offset, block sums):
        # R(k) = (R(origin) ^ V(k))·x^(8(k − origin)), turned into _regs only when needed.
        self._sums: tuple[int, int, int, npt.NDArray[np.uint16]] | None = None

    def feed(self, data: bytes) -> list[Packet]:
        """Add received bytes; return every complete, CRC-valid frame now available."""
        self._buf += data
        frm = self._scan - self._base
        if not self._open and self._buf.find(HEADER, frm) < 0:
            # Nothing pending (so nothing else known) and no new header: keep only a tail
            # that may be the start of one.
            self._keep_tail(self._base)
            return []
        due = bisect_right(self._ends, (self._base + len(self._buf), _NONE))
        if self._buf.count(HEADER, frm) + due >= self._bulk_from:
            self._judge_bulk(frm, due)
        else:
            self._judge_one_by_one(frm, due)
        return self._collect()

    # -- judging, one header at a time -------------------------------------------------------

    def _judge_one_by_one(self, frm: int, due: int) -> None:
        buf, base = self._buf, self._base
        limit = base + len(buf)
        ends = self._ends
        done, ends[:due] = ends[:due], []
        for end, offset in done:
            if offset >= base:  # else trimmed away with the bytes before the buffer
                self._close(offset, end)
        if self._short is not None and self._short + 7 <= limit:
            offset, self._short = self._short, None
            self._close(offset, self._claimed_end(offset))
        i = buf.find(HEADER, frm)
        while i >= 0:
            offset = base + i
            frm = i + len(HEADER)  # FF FF FD 00 cannot overlap itself
            if i + 7 > len(buf):
                self._add_open(offset, -1)
                self._short = offset
                break
            end = self._claimed_end(offset)
            if end > limit:
                self._add_open(offset, end)
            elif end > 0:
                if self._crc_ok(offset, end):
                    self._valid[offset] = end
                    self._valid_at.append(offset)
                else:
                    self._bad.append(offset)
            i = buf.find(HEADER, frm)
        # The last three bytes may be the start of a header still arriving.
        self._scan = base + max(frm, len(buf) - len(HEADER) + 1)

    def _claimed_end(self, offset: int) -> int:
        """End of the frame the header at ``offset`` claims, or -2 if it is garbage."""
        buf, i = self._buf, offset - self._base
        length = buf[i + 5] | buf[i + 6] << 8
        if length < 3 or length + 7 > self._max_packet or buf[i + 4] in (0xFD, 0xFF):
            return -2
        return offset + 7 + length

    def _add_open(self, offset: int, end: int) -> None:
        self._open[offset] = end
        open_at = self._open_at
        if open_at and open_at[-1] > offset:  # the short header's second look
            insort(open_at, offset)
        else:
            open_at.append(offset)
        if end >= 0:
            insort(self._ends, (end, offset))

    def _close(self, offset: int, end: int) -> None:
        """An open header is now complete (or turned out garbage, ``end`` -2): judge it."""
        del self._open[offset]
        del self._open_at[bisect_left(self._open_at, offset)]
        if end > self._base + len(self._buf):  # the short header's frame is still incomplete
            self._add_open(offset, end)
        elif end > 0:
            if self._crc_ok(offset, end):
                self._valid[offset] = end
                insort(self._valid_at, offset)
            else:
                insort(self._bad, offset)

    def _crc_ok(self, offset: int, end: int) -> bool:
        """Check the CRC of the complete frame ``offset:end`` with the running register."""
        self.judged += 1
        stop = end - 2
        if self._sums is not None:
            self._regs_from_sums(*self._sums)
        regs, buf, base = self._regs, self._buf, self._base
        at = self._regs_at
        have = at + len(regs) - 1
        if stop > have:
            open_at = self._open_at
            need = open_at[0] if open_at and open_at[0] < offset else offset
            if need > have:
                # Nothing still open needs the register before ``need``: start afresh there,
                # so that garbage between two headers is never run through it.
                del regs[:]
                regs.append(0)
                self._regs_at = at = have = need
            # On to the end of the buffer: the next frames judged in this read need it too.
            crc, r = _CRC_TABLE, regs[-1]
            regs.extend([r := ((r << 8) & 0xFFFF) ^ crc[(r >> 8) ^ b]
                         for b in buf[have - base:]])
            self.crc_bytes += len(buf) + base - have
        value = regs[stop - at] ^ crc_linear.times_x8(regs[offset - at], stop - offset)
        return value == buf[stop - base] | buf[stop - base + 1] << 8

    def _regs_from_sums(self, origin: int, start: int, first: int, sums: npt.NDArray[np.uint16]
                        ) -> None:
        self._sums = None
        k = np.arange(first - origin, first - origin + len(sums))
        self._regs[:] = array("H", crc_linear.times_x8_array(sums ^ np.uint16(start), k).tobytes())
        self._regs_at = first

    # -- judging a read full of headers, with NumPy ------------------------------------------

    def _sums_from(self, lo: int) -> tuple[int, int, npt.NDArray[np.uint16]]:
        """(origin, R(origin), block sums from ``lo`` on) of the register known so far.

        A fresh start at ``lo`` if the register is not known there (nothing before it is still
        needed, as in _crc_ok).
        """
        if self._sums is not None:
            origin, start, first, sums = self._sums
            if first <= lo < first + len(sums):
                return origin, start, sums[lo - first:]
        elif self._regs_at <= lo < self._regs_at + len(self._regs):
            regs = np.frombuffer(self._regs[lo - self._regs_at:], dtype=np.uint16)
            # V(k) = R(lo) ^ R(k)·x^(−8(k − lo)), the inverse of R(k) = (R(lo) ^ V(k))·x^(8(k − lo)).
            start = int(regs[0])
            back = crc_linear.times_x8_array(regs, -np.arange(len(regs)))
            return lo, start, back ^ np.uint16(start)
        return lo, 0, np.zeros(1, dtype=np.uint16)

    def _judge_bulk(self, frm: int, due: int) -> None:
        buf, base = self._buf, self._base
        limit = base + len(buf)
        i = buf.find(HEADER, frm)
        # Positions below are relative to ``lo``, the first header that may still be judged.
        lo = base + i if i >= 0 else limit
        if self._open_at:
            lo = min(lo, self._open_at[0])
        origin, start, known = self._sums_from(lo)
        data = np.frombuffer(bytes(buf[lo - base:]), dtype=np.uint8)  # a copy: buf may resize
        more = crc_linear.block_sums(data[len(known) - 1:], lo + len(known) - 1 - origin,
                                     int(known[-1]))
        self.crc_bytes += len(more) - 1
        # The CRC from zero of buf[a:b] is (sums[b] ^ sums[a])·x^(8(b − origin)).
        sums = np.concatenate([known[:-1], more])

        # The open frames now complete, and the headers in the new bytes.
        done = [(end, offset) for end, offset in self._ends[:due] if offset >= base]
        del self._ends[:due]
        if self._short is not None and self._short + 7 <= limit:
            offset, self._short = self._short, None
            end = self._claimed_end(offset)
            if end > limit or end < 0:
                self._close(offset, end)  # no CRC to check
            else:
                done.append((end, offset))
        old = np.fromiter(chain.from_iterable(done), dtype=np.int64, count=2 * len(done))
        old = old.reshape(-1, 2) - lo
        frame_at, frame_end = old[:, 1], old[:, 0]
        if i >= 0:
            seg = data[base + i - lo:]
            hit = seg[:-3] == _HEAD[0]
            for k in (1, 2, 3):
                hit &= seg[k:len(seg) - 3 + k] == _HEAD[k]
            pos = np.flatnonzero(hit) + (base + i - lo)
            last = int(pos[-1]) + lo - base  # in buf
            short = last + 7 > len(buf)
            if short:
                pos = pos[:-1]
            length = data[pos + 5].astype(np.int64) | data[pos + 6].astype(np.int64) << 8
            ids = data[pos + 4]
            framed = ((length >= 3) & (length + 7 <= self._max_packet) & (ids != 0xFD)
                      & (ids != 0xFF))
            pos, claimed = pos[framed], pos[framed] + 7 + length[framed]
            complete = claimed <= len(data)
            waiting = (pos[~complete] + lo).tolist()
            waiting_end = (claimed[~complete] + lo).tolist()
            self._open.update(zip(waiting, waiting_end))
            self._open_at += waiting  # all after the open ones before
            self._ends += zip(waiting_end, waiting)
            self._ends.sort()
            if short:
                self._add_open(base + last, -1)
                self._short = base + last
            frame_at = np.concatenate([frame_at, pos[complete]])
            frame_end = np.concatenate([frame_end, claimed[complete]])
            frm = last + len(HEADER)
        self._scan = base + max(frm, len(buf) - len(HEADER) + 1)

        if done:
            gone = {offset for _, offset in done}
            for offset in gone:
                del self._open[offset]
            self._open_at = [o for o in self._open_at if o not in gone]
        self.judged += len(frame_at)
        stop = frame_end - 2
        stored = data[stop].astype(np.uint16) | data[stop + 1].astype(np.uint16) << 8
        ok = crc_linear.times_x8_array(sums[stop] ^ sums[frame_at], stop + lo - origin) == stored
        valid_at = (frame_at[ok] + lo).tolist()
        self._valid.update(zip(valid_at, (frame_end[ok] + lo).tolist()))
        self._valid_at += valid_at
        self._valid_at.sort()
        self._bad += (frame_at[~ok] + lo).tolist()
        self._bad.sort()

        # Keep the register for the bytes that a frame still open can start in.
        first = max(lo, limit - self._max_packet + 1)
        self._sums = (origin, start, first, sums[first - lo:].copy())
        del self._regs[:]

    # -- reading the verdicts ----------------------------------------------------------------

    def _collect(self) -> list[Packet]:
        """Walk the buffer from its start with the kept verdicts; keep what may still grow."""
        buf, base = self._buf, self._base
        open_at, valid_at, bad = self._open_at, self._valid_at, self._bad
        out: list[Packet] = []
        start = base
        while True:
            j = bisect_left(open_at, start)
            first_open = open_at[j] if j < len(open_at) else _NONE
            j = bisect_left(valid_at, start)
            first_valid = valid_at[j] if j < len(valid_at) else _NONE
            stop = min(first_open, first_valid)
            # Headers with a bad CRC before the next frame are counted as the walk passes them.
            self.crc_errors += bisect_left(bad, stop) - bisect_left(bad, start)
            if stop == _NONE:
                self._keep_tail(start)
                return out
            if first_valid < first_open:
                end = self._valid[first_valid]
                frame = bytes(buf[first_valid - base:end - base])
                out.append(Packet(frame[4], frame[7], unstuff(frame[8:-2]), frame))
                start = end
            elif first_valid == _NONE:
                self._trim(first_open)
                return out
            else:
                start = first_valid  # a complete reply after an open frame: abandon the latter

    def _keep_tail(self, start: int) -> None:
        """No header at or after ``start``: keep only a tail that may begin a header."""
        buf = self._buf
        keep = 0
        for n in (3, 2, 1):
            if self._base + len(buf) - start >= n and buf.endswith(HEADER[:n]):
                keep = n
                break
        base = self._base + len(buf) - keep
        del buf[:len(buf) - keep]
        if (self._open_at or self._valid_at or self._bad or self._ends or self._regs
                or self._sums is not None):
            self._forget(base)
        else:
            self._base = self._scan = self._regs_at = base

    def _trim(self, offset: int) -> None:
        """Drop the bytes before the open frame at ``offset``, and what is known of them."""
        del self._buf[:offset - self._base]
        self._base = offset
        for kept, ends in ((self._open_at, self._open), (self._valid_at, self._valid)):
            k = bisect_left(kept, offset)
            for gone in kept[:k]:
                del ends[gone]
            del kept[:k]
        del self._bad[:bisect_left(self._bad, offset)]
        if offset > self._regs_at:
            del self._regs[:offset - self._regs_at]
            self._regs_at = offset
