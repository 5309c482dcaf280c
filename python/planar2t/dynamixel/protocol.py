"""Dynamixel Protocol 2.0 on the byte level: CRC, byte stuffing, packet builders, parsers.

Frames in a stream of received bytes are found by :mod:`.stream`.

Pure functions (bytes in, bytes out, no I/O). Builders validate their arguments and raise
``ValueError`` naming the parameter; parsers raise only :mod:`.errors` exceptions.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from .errors import CRCError, DynamixelError

HEADER = b"\xff\xff\xfd\x00"
_STUFF_PATTERN = b"\xff\xff\xfd"
BROADCAST_ID = 0xFE
MAX_ID = 252
STATUS = 0x55
#: The official SDK's cap on any packet, which we share so that both sides agree.
MAX_PACKET = 1024
#: CLEAR option 1 ("reset multi-turn") followed by the fixed bytes "DXL\"" (e-manual).
CLEAR_MULTI_TURN = b"\x01\x44\x58\x4c\x22"


class Instruction(enum.IntEnum):
    """Instruction codes of Protocol 2.0.

    Examples
    --------
    >>> from planar2t.dynamixel import Instruction
    >>> Instruction.PING.value, Instruction.SYNC_WRITE.value
    (1, 131)
    """

    PING = 0x01
    READ = 0x02
    WRITE = 0x03
    REG_WRITE = 0x04
    ACTION = 0x05
    FACTORY_RESET = 0x06
    REBOOT = 0x08
    CLEAR = 0x10
    CONTROL_TABLE_BACKUP = 0x20
    STATUS = 0x55
    SYNC_READ = 0x82
    SYNC_WRITE = 0x83
    FAST_SYNC_READ = 0x8A
    BULK_READ = 0x92
    BULK_WRITE = 0x93
    FAST_BULK_READ = 0x9A


def _crc_table() -> tuple[int, ...]:
    # CRC-16/UMTS: poly 0x8005, init 0, not reflected, no final XOR.
    table = []
    for byte in range(256):
        crc = byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x8005) if crc & 0x8000 else (crc << 1)
        table.append(crc & 0xFFFF)
    return tuple(table)


_CRC_TABLE = _crc_table()


def crc16(data: bytes | bytearray | memoryview, crc: int = 0) -> int:
    """CRC-16 of Protocol 2.0 (poly 0x8005, init 0); pass ``crc`` to continue a running CRC.

    Parameters
    ----------
    data : bytes-like
        The bytes to add.
    crc : int, optional
        The CRC of the bytes before ``data``.

    Returns
    -------
    int
        The CRC (0–0xFFFF), sent low byte first at the end of a packet.

    Examples
    --------
    The Ping of ID 1 of the protocol's manual ends in 19 4E:

    >>> from planar2t.dynamixel import crc16
    >>> hex(crc16(bytes.fromhex("FFFFFD0001030001")))
    '0x4e19'
    >>> hex(crc16(bytes.fromhex("0001030001"), crc16(bytes.fromhex("FFFFFD"))))
    '0x4e19'
    """
    table = _CRC_TABLE
    for b in data:
        crc = ((crc << 8) & 0xFFFF) ^ table[((crc >> 8) ^ b) & 0xFF]
    return crc


def stuff(body: bytes) -> bytes:
    """Insert ``FD`` after every ``FF FF FD`` (the region from instruction to last parameter).

    ``FF FF FD`` cannot overlap itself, so a non-overlapping replace finds every occurrence.
    """
    return body.replace(_STUFF_PATTERN, b"\xff\xff\xfd\xfd")


def unstuff(body: bytes) -> bytes:
    """Undo :func:`stuff`: turn every ``FF FF FD FD`` back into ``FF FF FD``."""
    return body.replace(b"\xff\xff\xfd\xfd", _STUFF_PATTERN)


def _check_id(servo_id: int, *, broadcast: bool = True, name: str = "servo_id") -> None:
    if not isinstance(servo_id, int) or isinstance(servo_id, bool):
        raise TypeError(f"{name} must be an int, got {servo_id!r}")
    if not (0 <= servo_id <= MAX_ID or (broadcast and servo_id == BROADCAST_ID)):
        allowed = "0..252 or 254 (broadcast)" if broadcast else "0..252"
        raise ValueError(f"{name} must be in {allowed}, got {servo_id}")


def _check_u16(value: int, name: str, low: int = 0) -> None:
    if not isinstance(value, int) or isinstance(value, bool) or not low <= value <= 0xFFFF:
        raise ValueError(f"{name} must be an int in {low}..65535, got {value!r}")


def _frame(servo_id: int, first: int, body: bytes, *, do_stuff: bool = True) -> bytes:
    region = stuff(bytes([first]) + body) if do_stuff else bytes([first]) + body
    length = len(region) + 2
    if length + 7 > MAX_PACKET:
        raise ValueError(f"packet of {length + 7} bytes exceeds the {MAX_PACKET}-byte limit")
    head = HEADER + bytes([servo_id, length & 0xFF, length >> 8]) + region
    return head + crc16(head).to_bytes(2, "little")


def build_instruction(servo_id: int, instruction: int, params: bytes = b"") -> bytes:
    """Instruction packet: header, ID, LENGTH, instruction, stuffed params, CRC (low byte first)."""
    _check_id(servo_id)
    return _frame(servo_id, int(instruction), bytes(params))


def build_status(servo_id: int, error: int = 0, params: bytes = b"", *, alert: bool = False
                 ) -> bytes:
    """Status packet (servo side, used by the emulator and tests). ``error`` is 0–127."""
    _check_id(servo_id)
    if not 0 <= error <= 0x7F:
        raise ValueError(f"error must be in 0..127, got {error}")
    return _frame(servo_id, STATUS, bytes([error | (0x80 if alert else 0)]) + bytes(params))


def _u16(value: int) -> bytes:
    return value.to_bytes(2, "little")


def _addr_len(address: int, length: int) -> bytes:
    _check_u16(address, "address")
    _check_u16(length, "length", low=1)
    return _u16(address) + _u16(length)


def ping(servo_id: int) -> bytes:
    """Ping (0x01); ``servo_id`` may be 254 to ping every servo."""
    return build_instruction(servo_id, Instruction.PING)


def read(servo_id: int, address: int, length: int) -> bytes:
    """Read (0x02) ``length`` bytes at ``address``."""
    _check_id(servo_id, broadcast=False)
    return build_instruction(servo_id, Instruction.READ, _addr_len(address, length))


def write(servo_id: int, address: int, data: bytes) -> bytes:
    """Write (0x03) ``data`` at ``address``."""
    if not data:
        raise ValueError("data must not be empty")
    _check_u16(address, "address")
    return build_instruction(servo_id, Instruction.WRITE, _u16(address) + bytes(data))


def reg_write(servo_id: int, address: int, data: bytes) -> bytes:
    """Reg Write (0x04): like Write, executed later by Action."""
    if not data:
        raise ValueError("data must not be empty")
    _check_u16(address, "address")
    return build_instruction(servo_id, Instruction.REG_WRITE, _u16(address) + bytes(data))


def action(servo_id: int = BROADCAST_ID) -> bytes:
    """Action (0x05): run the registered write."""
    return build_instruction(servo_id, Instruction.ACTION)


FACTORY_RESET_OPTIONS = {0xFF: "everything", 0x01: "all but ID", 0x02: "all but ID and baud"}


def factory_reset(servo_id: int, option: int = 0x02) -> bytes:
    """Factory Reset (0x06); option 0xFF everything, 0x01 all but ID, 0x02 all but ID and baud."""
    if option not in FACTORY_RESET_OPTIONS:
        raise ValueError(f"option must be 0xFF, 0x01 or 0x02, got {option!r}")
    return build_instruction(servo_id, Instruction.FACTORY_RESET, bytes([option]))


def reboot(servo_id: int) -> bytes:
    """Reboot (0x08)."""
    return build_instruction(servo_id, Instruction.REBOOT)


def clear(servo_id: int) -> bytes:
    """Clear (0x10) option 1: reset the multi-turn count (accepted only while stopped)."""
    return build_instruction(servo_id, Instruction.CLEAR, CLEAR_MULTI_TURN)


def _ids(ids: Iterable[int], name: str = "ids") -> bytes:
    out = list(ids)
    if not out:
        raise ValueError(f"{name} must not be empty")
    for i in out:
        _check_id(i, broadcast=False, name=f"{name} element")
    if len(set(out)) != len(out):
        raise ValueError(f"{name} must not repeat an ID, got {out}")
    return bytes(out)


def sync_read(ids: Sequence[int], address: int, length: int) -> bytes:
    """Sync Read (0x82): one status per ID, in the listed order."""
    return build_instruction(BROADCAST_ID, Instruction.SYNC_READ,
                             _addr_len(address, length) + _ids(ids))


def fast_sync_read(ids: Sequence[int], address: int, length: int) -> bytes:
    """Fast Sync Read (0x8A): one combined status (X/P series; not listed for MX(2.0))."""
    return build_instruction(BROADCAST_ID, Instruction.FAST_SYNC_READ,
                             _addr_len(address, length) + _ids(ids))


def sync_write(address: int, length: int, data: Mapping[int, bytes]) -> bytes:
    """Sync Write (0x83): the same ``length`` bytes at ``address`` of every servo in ``data``."""
    body = bytearray(_addr_len(address, length))
    _ids(data.keys(), "data")
    for servo_id, chunk in data.items():
        if len(chunk) != length:
            raise ValueError(f"data for ID {servo_id} has {len(chunk)} bytes, length is {length}")
        body.append(servo_id)
        body += chunk
    return build_instruction(BROADCAST_ID, Instruction.SYNC_WRITE, bytes(body))


def _bulk_read_params(requests: Sequence[tuple[int, int, int]]) -> bytes:
    body = bytearray()
    _ids([r[0] for r in requests], "requests")
    for servo_id, address, length in requests:
        body.append(servo_id)
        body += _addr_len(address, length)
    return bytes(body)


def bulk_read(requests: Sequence[tuple[int, int, int]]) -> bytes:
    """Bulk Read (0x92) of ``(id, address, length)`` triples, each ID at most once."""
    return build_instruction(BROADCAST_ID, Instruction.BULK_READ, _bulk_read_params(requests))


def fast_bulk_read(requests: Sequence[tuple[int, int, int]]) -> bytes:
    """Fast Bulk Read (0x9A): one combined status (X/P series; not listed for MX(2.0))."""
    return build_instruction(BROADCAST_ID, Instruction.FAST_BULK_READ,
                             _bulk_read_params(requests))


def bulk_write(requests: Sequence[tuple[int, int, bytes]]) -> bytes:
    """Bulk Write (0x93) of ``(id, address, data)`` triples, each ID at most once."""
    body = bytearray()
    _ids([r[0] for r in requests], "requests")
    for servo_id, address, data in requests:
        if not data:
            raise ValueError(f"data for ID {servo_id} must not be empty")
        body.append(servo_id)
        body += _addr_len(address, len(data)) + bytes(data)
    return build_instruction(BROADCAST_ID, Instruction.BULK_WRITE, bytes(body))


@dataclass(frozen=True)
class Packet:
    """A CRC-checked frame. ``params`` are unstuffed; ``raw`` is the frame as received.

    Examples
    --------
    >>> from planar2t.dynamixel import protocol
    >>> protocol.parse_packet(protocol.ping(1))
    Packet(servo_id=1, instruction=1, params=b'', raw=b'\\xff\\xff\\xfd\\x00\\x01\\x03\\x00\\x01\\x19N')
    """

    servo_id: int
    instruction: int
    params: bytes
    raw: bytes


@dataclass(frozen=True)
class Status:
    """A decoded status packet: ``error`` is the error number (bits 0–6), ``alert`` bit 7.

    Examples
    --------
    >>> from planar2t.dynamixel import protocol
    >>> protocol.parse_status(protocol.build_status(1, 0, bytes([55, 1, 42])))
    Status(servo_id=1, error=0, alert=False, params=b'7\\x01*')
    """

    servo_id: int
    error: int
    alert: bool
    params: bytes


def status_from_packet(packet: Packet) -> Status:
    """Decode a status :class:`Packet`; raises :class:`DynamixelError` if it is not one."""
    if packet.instruction != STATUS or not packet.params:
        raise DynamixelError(f"not a status packet: {packet.raw.hex(' ')}")
    err = packet.params[0]
    return Status(packet.servo_id, err & 0x7F, bool(err & 0x80), packet.params[1:])


def parse_packet(frame: bytes) -> Packet:
    """Parse exactly one frame; raises :class:`CRCError` or :class:`DynamixelError`."""
    frame = bytes(frame)
    if len(frame) < 10 or not frame.startswith(HEADER):
        raise DynamixelError(f"not a Protocol 2.0 frame: {frame.hex(' ')}")
    length = frame[5] | frame[6] << 8
    if length < 3 or len(frame) != 7 + length:
        raise DynamixelError(f"LENGTH {length} does not match a frame of {len(frame)} bytes")
    if crc16(frame[:-2]) != int.from_bytes(frame[-2:], "little"):
        raise CRCError(frame[4], "parse")
    return Packet(frame[4], frame[7], unstuff(frame[8:-2]), frame)


def parse_status(frame: bytes) -> Status:
    """Parse one status frame into a :class:`Status` (error number and alert bit decoded)."""
    return status_from_packet(parse_packet(frame))


def parse_fast_status(packet: Packet, lengths: Mapping[int, int]) -> dict[int, Status]:
    """Split the combined status of Fast Sync/Bulk Read; ``lengths`` maps ID to data size.

    The combined packet is never stuffed, so it is read from ``packet.raw``. Layout after the
    0x55 byte, per servo: error, ID, data, CRC, where each inner CRC is the running CRC from the
    header up to it (the last one is the packet CRC, already checked). Blocks are found by their
    ID, so a servo missing from the packet is simply absent from the result.
    """
    raw = packet.raw
    if packet.instruction != STATUS or packet.servo_id != BROADCAST_ID:
        raise DynamixelError("not a fast read status packet")
    pos = 8
    out: dict[int, Status] = {}
    while pos < len(raw):
        if pos + 2 > len(raw):
            raise DynamixelError("fast status packet ends inside a block")
        servo_id = raw[pos + 1]
        n = lengths.get(servo_id)
        if n is None or servo_id in out:
            raise DynamixelError(f"fast status packet has an unexpected block for ID {servo_id}")
        end = pos + 2 + n
        if end + 2 > len(raw):
            raise DynamixelError("fast status packet is shorter than the requested data")
        if crc16(raw[:end]) != int.from_bytes(raw[end:end + 2], "little"):
            raise CRCError(servo_id, "fast read")
        err = raw[pos]
        out[servo_id] = Status(servo_id, err & 0x7F, bool(err & 0x80), raw[pos + 2:end])
        pos = end + 2
    if pos != len(raw):
        raise DynamixelError("fast status packet has trailing bytes")
    return out


def build_fast_status(blocks: Sequence[tuple[int, int, bytes]], *, alert_ids: Iterable[int] = ()
                      ) -> bytes:
    """Combined Fast Sync/Bulk Read status from ``(id, error, data)`` blocks (emulator side)."""
    if not blocks:
        raise ValueError("blocks must not be empty")
    alerts = set(alert_ids)
    total = sum(4 + len(d) for _, _, d in blocks)  # error, ID, data, CRC per servo
    length = 1 + total  # plus the instruction byte
    out = bytearray(HEADER + bytes([BROADCAST_ID, length & 0xFF, length >> 8, STATUS]))
    for servo_id, error, data in blocks:
        out.append(error | (0x80 if servo_id in alerts else 0))
        out.append(servo_id)
        out += data
        out += crc16(out).to_bytes(2, "little")
    return bytes(out)
