"""Emulated Dynamixel bus: virtual servos behind a pseudo-terminal or an in-process port.

:class:`Emulator` turns instruction bytes into status bytes (with optional wire timing and
fault injection); :class:`PtyServer` serves it on a real pty so any serial client (the official
SDK included) can talk to it; :meth:`Emulator.open_port` gives a pyserial-like object for tests
that need no pty. ``python -m planar2t.dynamixel.emulator`` starts a pty server and prints its
device path.
"""

from __future__ import annotations

import argparse
import heapq
import itertools
import os
import select
import struct
import sys
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, NamedTuple

if TYPE_CHECKING:
    from typing import Self

import serial

from .control_table import BAUD_RATES, MX64_2, ControlTable, known_models, table_for
from .faults import Fault, FaultInjector, as_injector
from .protocol import (
    BROADCAST_ID,
    STATUS,
    Instruction,
    Packet,
    build_fast_status,
    build_status,
)
from .stream import StreamParser
from .virtual_servo import INSTRUCTION_ERROR, VirtualServo


class Reply(NamedTuple):
    """Bytes to send ``delay_s`` seconds after the request was received."""

    delay_s: float
    data: bytes


class ManualClock:
    """A clock for tests: time stands still until :meth:`advance` (seconds).

    Examples
    --------
    >>> from planar2t.dynamixel import ManualClock
    >>> clock = ManualClock()
    >>> clock.advance(0.25)
    >>> clock()
    0.25
    """

    def __init__(self, start: float = 0.0) -> None:
        self.now = start

    def __call__(self) -> float:
        return self.now

    def advance(self, dt: float) -> None:
        """Moves time forward by ``dt`` s (>= 0; ValueError otherwise)."""
        if dt < 0:
            raise ValueError(f"dt must be >= 0, got {dt}")
        self.now += dt


class Emulator:
    """A bus of :class:`VirtualServo`.

    ``wire_timing``: delay replies as a real bus would (10 bits per byte at the servo's baud
    rate, each servo's Return Delay Time, replies one after another) plus ``latency_s`` (the
    USB adapter's latency timer). ``faults``: a :class:`FaultInjector` or a list of
    :class:`Fault` (random faults drawn with ``seed``). ``baud_check``: servos whose Baud Rate
    differs from the client's port setting do not hear it (lets a baud scan be tested); it
    fails closed: a client baud that cannot be read (``None``) is heard by no servo.
    ``echo``: send every instruction back before its replies, as adapters without automatic
    direction control do. ``keep_requests``: how many received instruction packets
    :attr:`requests` keeps (the newest), so that a long-running server does not grow forever.

    Examples
    --------
    >>> from planar2t.dynamixel import Bus, Emulator, Fault, InProcessPort
    >>> emu = Emulator.with_servos([1], faults=[Fault("drop", at=[0])])  # lose the first reply
    >>> with Bus(InProcessPort(emu), 57600, retries=2) as bus:
    ...     bus.ping(1).model_number
    311
    >>> emu.faults.log  # (reply number, servo ID, fault)
    [(0, 1, 'drop')]
    """

    def __init__(self, servos: Iterable[VirtualServo] = (), *, wire_timing: bool = False,
                 latency_s: float = 0.0, faults: FaultInjector | Iterable[Fault] | None = None,
                 seed: int = 0, baud_check: bool = True, echo: bool = False,
                 keep_requests: int = 10_000) -> None:
        if latency_s < 0:
            raise ValueError(f"latency_s must be >= 0, got {latency_s}")
        self.servos: list[VirtualServo] = list(servos)
        self.wire_timing = wire_timing
        self.latency_s = latency_s
        self.faults = as_injector(faults, seed)
        self.baud_check = baud_check
        self.echo = echo
        self.connected = True
        #: The instruction packets received, oldest first (the newest ``keep_requests``).
        self.requests: deque[Packet] = deque(maxlen=keep_requests)
        self.lock = threading.RLock()

    @classmethod
    def with_servos(cls, ids: Iterable[int] = (1, 2), *, mode: int = 3,
                    clock: Callable[[], float] = time.monotonic, table: ControlTable = MX64_2,
                    **kwargs: object) -> Emulator:
        """An emulator with one servo of model ``table`` (default MX-64(2.0)) per ID, all in
        Operating Mode ``mode``."""
        servos = []
        for i in ids:
            s = VirtualServo(i, clock=clock, table=table)
            s.mem[11] = mode
            servos.append(s)
        return cls(servos, **kwargs)  # type: ignore[arg-type]

    def add(self, servo: VirtualServo) -> VirtualServo:
        """Puts another servo on the bus and returns it."""
        with self.lock:
            self.servos.append(servo)
        return servo

    def servo(self, servo_id: int) -> VirtualServo:
        """The servo that currently has ``servo_id``; ``KeyError`` if none."""
        for s in self.servos:
            if s.servo_id == servo_id:
                return s
        raise KeyError(f"no virtual servo with ID {servo_id}")

    def disconnect(self) -> None:
        """Make the port dead (as if the adapter were unplugged)."""
        self.connected = False

    def reconnect(self) -> None:
        """Undo :meth:`disconnect` (in-process ports only; a pty server has closed)."""
        self.connected = True

    def open_port(self, baudrate: int = 57600) -> InProcessPort:
        """A pyserial-like port wired to this emulator in the same process."""
        return InProcessPort(self, baudrate)

    def serve_pty(self) -> PtyServer:
        """Start serving on a new pseudo-terminal; the device path is ``.path``."""
        return PtyServer(self).start()

    # ------------------------------------------------------------------ dispatch
    def receive(self, parser: StreamParser, data: bytes, baud: int | None) -> list[Reply]:
        """Feed client bytes; return the replies due for every complete instruction."""
        out: list[Reply] = []
        with self.lock:
            for packet in parser.feed(data):
                if packet.instruction == STATUS:
                    continue
                self.requests.append(packet)
                for s in self._hearing(baud):
                    s.hear()  # every instruction restarts the servos' Bus Watchdog interval
                if self.echo:
                    out.append(Reply(0.0, packet.raw))
                out.extend(self._answer(packet, baud))
        return out

    def _hearing(self, baud: int | None) -> list[VirtualServo]:
        if not self.baud_check:
            return list(self.servos)
        return [s for s in self.servos if s.baud == baud]  # None: unknown rate, nobody hears

    def _answer(self, packet: Packet, baud: int | None) -> list[Reply]:
        servos = self._hearing(baud)
        ins, p, pid = packet.instruction, packet.params, packet.servo_id
        broadcast = pid == BROADCAST_ID
        by_id = {s.servo_id: s for s in servos}
        if broadcast:
            targets = [by_id[i] for i in sorted(by_id)]
        else:
            targets = [s for s in servos if s.servo_id == pid]
        replies: list[tuple[VirtualServo, Callable[[], bytes]]] = []

        def status(s: VirtualServo, error: int, data: bytes = b"") -> Callable[[], bytes]:
            # The ID the packet reached the servo under (a write to ID (7) answers from the old
            # one); built lazily so that an injected alert shows in the reply that carries it.
            sid = arrival_ids.get(id(s), s.servo_id) if arrival_ids else s.servo_id
            return lambda: build_status(sid, error, data, alert=bool(s.hardware_error))

        # Status Return Level and ID as they were when the packet arrived (a write may change
        # them).
        answers = set() if broadcast else {id(s) for s in targets if s.replies_to(ins)}
        arrival_ids = {} if broadcast else {id(s): s.servo_id for s in targets}

        def unicast_reply(s: VirtualServo, error: int) -> None:
            if not broadcast and id(s) in answers:
                replies.append((s, status(s, error)))

        after: list[Callable[[], None]] = []
        if ins == _PING:
            for s in targets:
                replies.append((s, status(s, 0, s.ping_data())))
        elif ins == _READ:
            if not broadcast:
                for s in targets:
                    if len(p) != 4:
                        error, data = INSTRUCTION_ERROR, b""
                    else:
                        error, data = s.read(_u16(p, 0), _u16(p, 2))
                    if s.replies_to(ins):
                        replies.append((s, status(s, error, data)))
        elif ins in (_WRITE, _REG_WRITE):
            for s in targets:
                if len(p) < 3:
                    error = INSTRUCTION_ERROR
                elif ins == _WRITE:
                    error = s.write(_u16(p, 0), p[2:])
                else:
                    error = s.reg_write(_u16(p, 0), p[2:])
                unicast_reply(s, error)
        elif ins == _ACTION:
            for s in targets:
                unicast_reply(s, s.action())
        elif ins == _REBOOT:
            for s in targets:
                unicast_reply(s, 0)
                after.append(s.reboot)
        elif ins == _FACTORY_RESET:
            option = p[0] if len(p) == 1 else -1
            if not (broadcast and option == 0xFF):  # FW42+ ignores a broadcast full reset
                for s in targets:
                    if option in (0xFF, 0x01, 0x02):
                        unicast_reply(s, 0)
                        after.append(lambda s=s: s.factory_reset(option))  # type: ignore[misc]
                    else:
                        unicast_reply(s, INSTRUCTION_ERROR)
        elif ins == _CLEAR:
            for s in targets:
                unicast_reply(s, s.clear(p))
        elif ins == _SYNC_READ and broadcast and len(p) > 4:
            address, length = _u16(p, 0), _u16(p, 2)
            for i in p[4:]:
                reader = by_id.get(i)
                if reader is not None and reader.replies_to(ins):
                    error, data = reader.read(address, length)
                    replies.append((reader, status(reader, error, data)))
        elif ins == _SYNC_WRITE and broadcast and len(p) > 4:
            address, length = _u16(p, 0), _u16(p, 2)
            for k in range(4, len(p) - length, 1 + length):
                writer = by_id.get(p[k])
                if writer is not None:
                    writer.write(address, p[k + 1:k + 1 + length])
        elif ins == _BULK_READ and broadcast:
            for k in range(0, len(p) - 4, 5):
                reader = by_id.get(p[k])
                if reader is not None and reader.replies_to(ins):
                    error, data = reader.read(_u16(p, k + 1), _u16(p, k + 3))
                    replies.append((reader, status(reader, error, data)))
        elif ins == _BULK_WRITE and broadcast:
            k = 0
            while k + 5 <= len(p):
                length = _u16(p, k + 3)
                writer = by_id.get(p[k])
                if writer is not None:
                    writer.write(_u16(p, k + 1), p[k + 5:k + 5 + length])
                k += 5 + length
        elif ins in (_FAST_SYNC_READ, _FAST_BULK_READ) and broadcast:
            return self._fast_read(packet, by_id)
        elif not broadcast:
            for s in targets:
                replies.append((s, status(s, INSTRUCTION_ERROR)))
        out = self._deliver(len(packet.raw), replies)
        for f in after:
            f()
        return out

    def _fast_read(self, packet: Packet, by_id: dict[int, VirtualServo]) -> list[Reply]:
        p = packet.params
        if packet.instruction == _FAST_SYNC_READ:
            address, length = _u16(p, 0), _u16(p, 2)
            requests = [(i, address, length) for i in p[4:]]
        else:
            requests = [(p[k], _u16(p, k + 1), _u16(p, k + 3)) for k in range(0, len(p) - 4, 5)]
        present = [(by_id[i], a, n) for i, a, n in requests if i in by_id]
        # Servos without the instruction ignore it, as MX(2.0) firmware does.
        if not present or not all(s.fast_read for s, _, _ in present):
            return []
        first = present[0][0]

        def combined() -> bytes:
            blocks = []
            for s, a, n in present:
                error, data = s.read(a, n)
                blocks.append((s.servo_id, error, data if not error else bytes(n)))
            return build_fast_status(blocks, alert_ids=[s.servo_id for s, _, _ in present
                                                        if s.hardware_error])
        return self._deliver(len(packet.raw), [(first, combined)])

    def _deliver(self, request_len: int, replies: list[tuple[VirtualServo, Callable[[], bytes]]]
                 ) -> list[Reply]:
        out: list[Reply] = []
        t = 0.0
        faults = self.faults
        for s, make in replies:
            if faults.faults:
                fired = faults.decide(s.servo_id)
                kinds = {f.kind for f in fired}
            else:  # nothing to inject: only keep the reply count the schedules refer to
                faults.count += 1
                fired, kinds = [], set()
            if "alert" in kinds:
                s.trip()
            data = make()
            if self.wire_timing:
                bit = 10.0 / s.baud
                if not out:
                    t += request_len * bit
                t += s.return_delay_s + len(data) * bit
            if "disconnect" in kinds:
                self.disconnect()
                return out
            if "drop" in kinds:
                continue
            if "corrupt" in kinds:
                data = self.faults.corrupt(data)
            for f in fired:
                if f.kind == "garbage":
                    data = (self.faults.garbage() if f.garbage is None else f.garbage) + data
            delay = t + (self.latency_s if self.wire_timing else 0.0)
            delay += sum(f.delay_s for f in fired if f.kind == "delay")
            out.append(Reply(delay, data))
        return out


# Instruction codes as plain ints: the dispatcher compares them for every packet.
(_PING, _READ, _WRITE, _REG_WRITE, _ACTION, _REBOOT, _FACTORY_RESET, _CLEAR, _SYNC_READ,
 _SYNC_WRITE, _BULK_READ, _BULK_WRITE, _FAST_SYNC_READ, _FAST_BULK_READ) = (
    int(getattr(Instruction, n)) for n in (
        "PING", "READ", "WRITE", "REG_WRITE", "ACTION", "REBOOT", "FACTORY_RESET", "CLEAR",
        "SYNC_READ", "SYNC_WRITE", "BULK_READ", "BULK_WRITE", "FAST_SYNC_READ",
        "FAST_BULK_READ"))


def _u16(p: bytes, i: int) -> int:
    return p[i] | p[i + 1] << 8


class InProcessPort:
    """A pyserial-like port (``write``, ``read``, ``timeout``, ``in_waiting``…) on an emulator.

    Replies become readable after their delay (real time). Reads block on a condition variable
    until enough bytes are due or the timeout passes; nothing spins.

    Examples
    --------
    >>> from planar2t.dynamixel import Bus, Emulator, InProcessPort
    >>> with Bus(InProcessPort(Emulator.with_servos([1, 2])), 57600) as bus:
    ...     [info.servo_id for info in bus.scan(0.5, expected=2)]
    [1, 2]
    """

    def __init__(self, emulator: Emulator, baudrate: int = 57600) -> None:
        self.emulator = emulator
        self.baudrate = baudrate
        self.timeout: float | None = None
        self.name = "emulator://"
        self.is_open = True
        self._parser = StreamParser()
        self._pending: list[tuple[float, int, bytes]] = []
        self._seq = itertools.count()
        self._ready = bytearray()
        self._cond = threading.Condition()

    def _check(self) -> None:
        if not self.is_open:
            raise serial.PortNotOpenError()
        if not self.emulator.connected:
            raise serial.SerialException("emulator disconnected")

    def write(self, data: bytes) -> int:
        """Sends bytes to the emulator; its replies become readable after their delays."""
        self._check()
        replies = self.emulator.receive(self._parser, bytes(data), self.baudrate)
        now = time.monotonic()
        with self._cond:
            for r in replies:
                heapq.heappush(self._pending, (now + r.delay_s, next(self._seq), r.data))
            self._cond.notify_all()
        return len(data)

    def _collect(self, now: float) -> None:
        while self._pending and self._pending[0][0] <= now:
            self._ready += heapq.heappop(self._pending)[2]

    def read(self, size: int = 1) -> bytes:
        """Up to ``size`` bytes: waits until that many are due or :attr:`timeout` (s) passes."""
        self._check()
        start = time.monotonic()
        deadline = None if self.timeout is None else start + self.timeout
        with self._cond:
            while True:
                now = time.monotonic()
                self._collect(now)
                if len(self._ready) >= size or (deadline is not None and now >= deadline):
                    out = bytes(self._ready[:size])
                    del self._ready[:size]
                    return out
                wake = self._pending[0][0] if self._pending else None
                if deadline is not None:
                    wake = deadline if wake is None else min(wake, deadline)
                self._cond.wait(None if wake is None else max(0.0, wake - now))
                self._check()

    @property
    def in_waiting(self) -> int:
        """Bytes readable now."""
        with self._cond:
            self._collect(time.monotonic())
            return len(self._ready)

    def reset_input_buffer(self) -> None:
        """Discards the bytes readable now (replies still delayed arrive later)."""
        with self._cond:
            self._collect(time.monotonic())
            self._ready.clear()

    def reset_output_buffer(self) -> None:
        """Nothing is buffered on output: writes are handled at once."""

    def flush(self) -> None:
        """Nothing is buffered on output: writes are handled at once."""

    def close(self) -> None:
        """Closes the port; reads and writes then fail as on a closed serial port."""
        self.is_open = False


def _termios_bauds() -> dict[int, int]:
    """termios speed code → bit/s, for every ``termios.B<rate>`` constant."""
    import termios

    out = {}
    for name in dir(termios):
        if name.startswith("B") and name[1:].isdigit():
            out[getattr(termios, name)] = int(name[1:])
    return out


#: Linux: ``BOTHER`` in c_cflag means "the rate is in c_ospeed of struct termios2", read with
#: ``TCGETS2`` = _IOR('T', 0x2A, struct termios2) (44 bytes: 4 flags, c_line, 19 c_cc,
#: c_ispeed, c_ospeed) — how pyserial sets rates without a constant (4.5 Mbit/s).
_BOTHER = 0o010000
_TCGETS2 = 0x802C542A
_TERMIOS2 = struct.Struct("<IIIIB19sII")


def _custom_baud(fd: int) -> int | None:
    """The output speed of a tty set through termios2 (Linux), or None where unreadable."""
    if not sys.platform.startswith("linux"):
        return None
    import fcntl

    try:
        raw = fcntl.ioctl(fd, _TCGETS2, bytes(_TERMIOS2.size))
    except OSError:
        return None
    return int(_TERMIOS2.unpack(raw)[-1]) or None




class PtyServer:
    """Serves an :class:`Emulator` on a pseudo-terminal; clients open :attr:`path`.

    The slave side is put in raw mode at once and kept open here, so that clients may close and
    reopen it (the official SDK does so in ``setBaudRate``) without the master seeing EIO. The
    client's baud setting is read back from the terminal so that baud mismatches can be emulated.

    Examples
    --------
    >>> from planar2t.dynamixel import Bus, Emulator
    >>> with Emulator.with_servos([1, 2]).serve_pty() as server, Bus(server.path, 57600) as bus:
    ...     server.path.startswith("/dev/"), bus.ping(2).servo_id
    (True, 2)
    """

    def __init__(self, emulator: Emulator) -> None:
        import tty  # POSIX only, like pseudo-terminals

        self.emulator = emulator
        self._bauds = _termios_bauds()
        self._master, self._slave = os.openpty()
        tty.setraw(self._slave)
        self.path = os.ttyname(self._slave)
        self._stop_r, self._stop_w = os.pipe()
        self._thread = threading.Thread(target=self._run, name=f"dxl-emulator {self.path}",
                                        daemon=True)
        self._closed = False

    def start(self) -> PtyServer:
        """Starts serving in a background thread; returns the server."""
        self._thread.start()
        return self

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def _client_baud(self) -> int | None:
        """The client's rate in bit/s, or None when it cannot be read (then no servo hears)."""
        import termios

        try:
            attrs = termios.tcgetattr(self._slave)
        except termios.error:
            return None
        if attrs[2] & _BOTHER == _BOTHER and attrs[5] not in self._bauds:
            return _custom_baud(self._slave)
        return self._bauds.get(attrs[5])

    def _run(self) -> None:
        parser = StreamParser()
        pending: list[tuple[float, int, bytes]] = []
        seq = itertools.count()
        master = self._master
        while self.emulator.connected:
            wait = max(0.0, pending[0][0] - time.monotonic()) if pending else None
            ready, _, _ = select.select([master, self._stop_r], [], [], wait)
            if self._stop_r in ready:
                break
            if master in ready:
                try:
                    data = os.read(master, 4096)
                except OSError:
                    break
                now = time.monotonic()
                for r in self.emulator.receive(parser, data, self._client_baud()):
                    heapq.heappush(pending, (now + r.delay_s, next(seq), r.data))
            now = time.monotonic()
            due = []
            while pending and pending[0][0] <= now:
                due.append(heapq.heappop(pending)[2])
            if due:  # one write for replies due together: the client wakes up once
                _write_all(master, b"".join(due))
        if not self.emulator.connected:
            self._close_fds()  # the client now sees a dead device

    def stop(self) -> None:
        """Stop serving and close the pty."""
        if self._closed:
            return
        os.write(self._stop_w, b"x")
        self._thread.join(timeout=5)
        self._close_fds()
        os.close(self._stop_r)
        os.close(self._stop_w)

    def _close_fds(self) -> None:
        if not self._closed:
            self._closed = True
            for fd in (self._master, self._slave):
                try:
                    os.close(fd)
                except OSError:
                    pass


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        try:
            n = os.write(fd, view)
        except BlockingIOError:
            select.select([], [fd], [])
            continue
        view = view[n:]


def main(argv: list[str] | None = None) -> int:
    """Command line: serve virtual servos (MX-64(2.0) or X series) on a pty until Ctrl-C."""
    ap = argparse.ArgumentParser(prog="python -m planar2t.dynamixel.emulator",
                                 description="Emulated Dynamixel servos on a pty.")
    ap.add_argument("--model", type=int, default=311, choices=sorted(known_models()),
                    help="model number: " + ", ".join(f"{k} {v}" for k, v in
                                                      sorted(known_models().items())))
    ap.add_argument("--ids", type=int, nargs="+", default=[1, 2], help="servo IDs (default 1 2)")
    ap.add_argument("--baud", type=int, default=57600, choices=sorted(BAUD_RATES.values()),
                    help="servo baud rate in bit/s (default 57600)")
    ap.add_argument("--mode", type=int, default=3, choices=[3, 4],
                    help="Operating Mode: 3 position, 4 extended position (default 3)")
    ap.add_argument("--return-delay", type=int, default=250,
                    help="Return Delay Time in 2 µs units (default 250 = 500 µs)")
    ap.add_argument("--wire-timing", action="store_true",
                    help="delay replies by wire time, return delay and latency")
    ap.add_argument("--latency-ms", type=float, default=0.0,
                    help="USB latency added to each reply with --wire-timing (ms)")
    args = ap.parse_args(argv)
    baud_code = {v: k for k, v in BAUD_RATES.items()}[args.baud]
    table = table_for(args.model)
    emulator = Emulator.with_servos(args.ids, mode=args.mode, wire_timing=args.wire_timing,
                                    latency_s=args.latency_ms / 1e3, table=table)
    for s in emulator.servos:
        s.goal_log_max = 100_000  # a server may run for hours
        s.mem[8] = baud_code
        s.mem[9] = args.return_delay
    server = emulator.serve_pty()
    print(server.path, flush=True)
    print(f"serving {table.model_name} IDs {args.ids} at {args.baud} bit/s; Ctrl-C to stop",
          file=sys.stderr, flush=True)
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
