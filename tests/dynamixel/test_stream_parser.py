"""StreamParser and stuffing under arbitrary input (hypothesis) and the cases it exists for.

The parser is checked against the rescanning parser it replaced (rescan_parser.py), read by read,
and for linear work on the garbage that made the latter slow.
"""

from __future__ import annotations

import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from rescan_parser import RescanningParser

from planar2t.dynamixel import protocol as p
from planar2t.dynamixel.stream import StreamParser

ids = st.integers(0, 252)
params = st.binary(max_size=40)
# Bytes rich in header fragments, so that false headers and stuffing sequences are common.
noisy = st.lists(st.sampled_from([b"\xff", b"\xfd", b"\x00", b"\xff\xff\xfd\x00", b"\x55",
                                  b"\x01", b"\x07"]) | st.binary(max_size=3),
                 max_size=30).map(b"".join)


def chunked(data: bytes, cuts: list[int]) -> list[bytes]:
    points = sorted({c % (len(data) + 1) for c in cuts} | {0, len(data)})
    return [data[points[i]:points[i + 1]] for i in range(len(points) - 1)]


def feed_all(data: bytes, cuts: list[int]) -> tuple[StreamParser, list[p.Packet]]:
    parser = StreamParser()
    out = []
    for chunk in chunked(data, cuts):
        out += parser.feed(chunk)
    return parser, out


@given(st.binary(max_size=600) | noisy, st.lists(st.integers(0, 600), max_size=10))
def test_arbitrary_bytes_only_yield_crc_valid_frames(data: bytes, cuts: list[int]) -> None:
    # Returns (never hangs, never raises) and anything it returns is a real, CRC-checked frame.
    _, out = feed_all(data, cuts)
    for pkt in out:
        assert pkt.raw in data
        assert p.parse_packet(pkt.raw) == pkt


@given(noisy, noisy, ids, params, st.lists(st.integers(0, 600), max_size=8))
def test_frame_is_found_amid_garbage_and_split_reads(before: bytes, after: bytes, sid: int,
                                                     data: bytes, cuts: list[int]) -> None:
    frame = p.build_status(sid, 0, data)
    _, out = feed_all(before + frame + after, cuts)
    assert any(pkt.raw == frame for pkt in out)


@given(ids, params, st.integers(0, 10**6), st.integers(1, 255), noisy,
       st.lists(st.integers(0, 600), max_size=8))
def test_corrupted_frame_never_yields_a_value_and_the_next_frame_survives(
        sid: int, data: bytes, where: int, flip: int, junk: bytes, cuts: list[int]) -> None:
    frame = bytearray(p.build_status(sid, 0, data))
    frame[where % len(frame)] ^= flip
    good = p.build_status((sid + 1) % 253, 0, b"\x2a\x00")
    assume(p.HEADER not in junk)  # junk itself must not hold a frame of its own
    _, out = feed_all(bytes(frame) + junk + good, cuts)
    assert [pkt.raw for pkt in out] == [good]


@given(ids, params)
def test_echo_of_our_instruction_is_a_separate_non_status_frame(sid: int, data: bytes) -> None:
    request = p.write(sid, 116, data or b"\x00")
    reply = p.build_status(sid)
    out = StreamParser().feed(request + reply)
    assert [pkt.instruction for pkt in out] == [p.Instruction.WRITE, p.STATUS]


@given(st.binary(max_size=300) | noisy)
def test_stuffing_round_trips_and_leaves_no_bare_header(body: bytes) -> None:
    stuffed = p.stuff(body)
    assert p.unstuff(stuffed) == body
    # After stuffing, every FF FF FD is followed by FD, so no header can appear inside.
    k = stuffed.find(b"\xff\xff\xfd")
    while k >= 0:
        assert stuffed[k + 3:k + 4] == b"\xfd"
        k = stuffed.find(b"\xff\xff\xfd", k + 4)


@given(ids, noisy)
def test_instruction_params_round_trip_through_stuffing(sid: int, data: bytes) -> None:
    frame = p.build_instruction(sid, p.Instruction.WRITE, data)
    assert p.parse_packet(frame).params == data
    assert StreamParser().feed(frame)[0].params == data


def test_false_header_with_huge_length_does_not_swallow_the_reply() -> None:
    # "FF FF FD 00 01 F0 03" claims a 1008-byte frame; the real reply right after it must win.
    reply = p.build_status(1, 0, b"\x10\x00\x00\x00")
    parser = StreamParser()
    assert [pkt.raw for pkt in parser.feed(b"\xff\xff\xfd\x00\x01\xf0\x03" + reply)] == [reply]


def test_split_header_across_reads() -> None:
    reply = p.build_status(1, 0, b"\x01")
    parser = StreamParser()
    assert parser.feed(b"\x00\x13" + reply[:2]) == []
    assert parser.feed(reply[2:5]) == []
    assert parser.buffered > 0
    assert [pkt.raw for pkt in parser.feed(reply[5:])] == [reply]


def test_bad_crc_is_counted() -> None:
    frame = bytearray(p.build_status(1))
    frame[-1] ^= 0x40
    parser = StreamParser()
    assert parser.feed(bytes(frame)) == []
    assert parser.crc_errors == 1


@given(st.binary(max_size=80) | noisy)
def test_status_parser_raises_only_our_exceptions(data: bytes) -> None:
    from planar2t.dynamixel import DynamixelError

    try:
        p.parse_status(data)
    except DynamixelError:
        pass


@given(st.binary(max_size=60) | noisy, st.dictionaries(ids, st.integers(1, 8), max_size=3))
def test_fast_status_parser_raises_only_our_exceptions(body: bytes, lengths: dict[int, int]
                                                       ) -> None:
    from planar2t.dynamixel import DynamixelError

    head = p.HEADER + bytes([p.BROADCAST_ID]) + (len(body) + 3).to_bytes(2, "little") + b"\x55"
    frame = head + body
    frame += p.crc16(frame).to_bytes(2, "little")
    try:
        p.parse_fast_status(p.parse_packet(frame), lengths)
    except DynamixelError:
        pass


class ScriptedPort:
    """A pyserial-like port that answers every write with the same scripted bytes.

    Time is virtual (``now``): a read that finds nothing waits out its whole timeout, so the
    bus's deadline ends the wait however slow the machine running the test is.
    """

    def __init__(self, reply: bytes) -> None:
        self.reply, self.pending, self.timeout, self.baudrate = reply, b"", 0.0, 1_000_000
        self.name = "scripted"
        self.now = 0.0

    def monotonic(self) -> float:
        return self.now

    def write(self, data: bytes) -> int:
        self.pending = self.reply
        return len(data)

    def read(self, size: int = 1) -> bytes:
        out, self.pending = self.pending, b""
        if not out:
            self.now += self.timeout
        return out

    @property
    def in_waiting(self) -> int:
        return len(self.pending)

    def reset_input_buffer(self) -> None:
        self.pending = b""

    def close(self) -> None:
        pass


@given(st.binary(max_size=120) | noisy, st.booleans())
def test_bus_returns_only_data_of_a_valid_status_frame(junk: bytes, with_reply: bool) -> None:
    from planar2t.dynamixel import Bus, DynamixelError
    from planar2t.dynamixel import bus as bus_module

    reply = p.build_status(1, 0, b"\x2a\x00\x00\x00")
    stream = junk + reply if with_reply else junk
    port = ScriptedPort(stream)
    bus = Bus(port, 1_000_000, retries=0, latency_s=0.0, return_delay_s=0.0, margin_s=0.0)
    try:
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(bus_module, "time", port)  # the bus's clock is the port's
            value = bus.read(1, 132, 4)
    except DynamixelError:
        assert not with_reply  # garbage, false headers included, never hides the reply
        return
    # A value can only come from a CRC-valid status frame of ID 1 with 4 data bytes.
    valid = [pkt for pkt in StreamParser().feed(stream)
             if pkt.instruction == p.STATUS and pkt.servo_id == 1 and len(pkt.params) == 5]
    assert value in [pkt.params[1:] for pkt in valid]


# -- the linear-time parser against the rescanning one it replaced ----------------------------

def fake_header(claim: int, sid: int = 1) -> bytes:
    """A header that claims a frame of ``claim`` LENGTH bytes: garbage that looks like a start."""
    return p.HEADER + bytes([sid]) + claim.to_bytes(2, "little")


packets = st.builds(lambda sid, data: p.build_status(sid, 0, data), ids, params) | st.builds(
    lambda sid, data: p.write(sid, 116, data), ids, st.binary(min_size=1, max_size=20))
garbage = (noisy | st.binary(max_size=40)
           | st.builds(fake_header, st.integers(0, 1100), st.sampled_from([1, 0xFD, 0xFF]))
           | st.builds(lambda f, k: f[:k % len(f)] + bytes([f[k % len(f)] ^ 1]) + f[k % len(f) + 1:],
                       packets, st.integers(0, 10**6)))
streams = st.lists(st.tuples(garbage, st.none() | packets), max_size=12)
cuts = st.lists(st.integers(0, 3000), max_size=12)


def valid_frames(data: bytes, max_packet: int = p.MAX_PACKET) -> list[tuple[int, int]]:
    """(start, end) of every plausible, complete, CRC-valid frame in ``data``, by brute force."""
    out = []
    k = data.find(p.HEADER)
    while k >= 0:
        if k + 7 <= len(data) and data[k + 4] not in (0xFD, 0xFF):
            end = k + 7 + (data[k + 5] | data[k + 6] << 8)
            if 10 <= end - k <= max_packet and end <= len(data) and p.crc16(
                    data[k:end - 2]) == int.from_bytes(data[end - 2:end], "little"):
                out.append((k, end))
        k = data.find(p.HEADER, k + 1)
    return out


@given(streams, cuts, st.sampled_from([p.MAX_PACKET, 40, 12]), st.sampled_from([1, 3, 10**9]))
def test_every_read_gives_what_the_rescanning_parser_gave(
        stream: list[tuple[bytes, bytes | None]], cut: list[int], max_packet: int, bulk_from: int
        ) -> None:
    # Read by read: the same frames, the same CRC error count and the same bytes held back, on
    # both paths (NumPy from 1 or 3 headers in a read, or never).
    data = b"".join(g + (f or b"") for g, f in stream)
    new = StreamParser(max_packet, bulk_from=bulk_from)
    old = RescanningParser(max_packet)
    for chunk in chunked(data, cut):
        assert new.feed(chunk) == old.feed(chunk)
        assert (new.crc_errors, new.buffered) == (old.crc_errors, old.buffered)


@given(streams, cuts, st.sampled_from([1, 10**9]))
def test_any_chunking_gives_the_frames_of_one_read(stream: list[tuple[bytes, bytes | None]],
                                                   cut: list[int], bulk_from: int) -> None:
    # However the stream is cut, the frames are those of one read, and every frame sent is
    # among them in order: garbage (false headers included) hides none. Two valid frames can
    # only overlap by a CRC coincidence in garbage; then the cuts may pick either, so skip it.
    data = b"".join(g + (f or b"") for g, f in stream)
    frames = valid_frames(data)
    assume(all(a[1] <= b[0] for a, b in zip(frames, frames[1:])))
    whole = [pkt.raw for pkt in StreamParser(bulk_from=bulk_from).feed(data)]
    parser = StreamParser(bulk_from=bulk_from)
    pieces = [pkt.raw for chunk in chunked(data, cut) for pkt in parser.feed(chunk)]
    assert pieces == whole == [data[a:b] for a, b in frames]
    sent = iter(whole)
    assert all(any(f == w for w in sent) for _, f in stream if f is not None)


@pytest.mark.parametrize("piece", [1, 7, 64, 4096, 70_000])
def test_long_claims_cost_work_proportional_to_the_bytes_fed(piece: int) -> None:
    # The case that took 10 s per MB: every header claims a frame of 1000 bytes. Each header
    # is judged once, each byte runs once through the CRC register, and the scan for headers
    # moves on by the bytes fed (a rescan from the start would make any of these grow as
    # bytes fed × headers held back).
    data = fake_header(1000) * 10_000
    parser = StreamParser()
    fed = 0
    for k in range(0, len(data), piece):
        assert parser.feed(data[k:k + piece]) == []
        fed += len(data[k:k + piece])
        assert fed - 3 <= parser.scanned <= fed
    complete = sum(1 for k in range(0, len(data), 7) if k + 1007 <= len(data))
    assert parser.judged == complete == parser.crc_errors
    assert parser.crc_bytes <= len(data)


@pytest.mark.parametrize(("name", "value"), [("max_packet", 9), ("max_packet", 70_000),
                                             ("max_packet", 1024.0), ("bulk_from", 0),
                                             ("bulk_from", True)])
def test_bad_parser_settings_are_refused_by_name(name: str, value: object) -> None:
    with pytest.raises(ValueError, match=f"{name} must be an int in .*, got {value!r}"):
        StreamParser(**{name: value})  # type: ignore[arg-type]


@given(st.binary(max_size=70_000), st.integers(0, 10**6), st.integers(0, 10**6),
       st.integers(0, 0xFFFF))
def test_block_sums_give_the_crc_of_any_slice_and_the_running_register(
        data: bytes, i: int, j: int, start: int) -> None:
    # The two identities of crc_linear, checked against the plain byte-by-byte CRC.
    import numpy as np

    from planar2t.dynamixel import crc_linear

    i, j = sorted((i % (len(data) + 1), j % (len(data) + 1)))
    sums = crc_linear.block_sums(np.frombuffer(data, dtype=np.uint8))
    assert crc_linear.times_x8(int(sums[j] ^ sums[i]), j) == p.crc16(data[i:j])
    assert crc_linear.times_x8(start ^ int(sums[j]), j) == p.crc16(data[:j], start)
    assert crc_linear.times_x8(p.crc16(data[:i], start), j - i) ^ p.crc16(data[i:j]) == p.crc16(
        data[:j], start)
