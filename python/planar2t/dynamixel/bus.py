"""A Protocol 2.0 bus over pyserial: transactions, timeouts, retries, group reads.

One :class:`Bus` owns one port (a U2D2 ``/dev/ttyUSB0``, ``socket://host:port``,
``rfc2217://…``, a pty, or an already open pyserial-like object such as
:meth:`Emulator.open_port`). Every transaction holds a lock, discards stale input first, waits
with a timeout computed from the baud rate, the packet lengths, the servos' Return Delay Time and
the adapter's latency (select/serial timeouts, never a busy loop), and retries timeouts and CRC
errors only where repeating the instruction is harmless.
"""

from __future__ import annotations

import logging
import os
import re
import select
import threading
import time
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from typing import Self

import serial

try:
    import termios
except ImportError:  # Windows: no fd fast path, pyserial's own calls are used
    termios = None  # type: ignore[assignment]

from . import protocol as proto
from .control_table import BAUD_RATES
from .errors import (
    CRCError,
    DynamixelError,
    HardwareAlert,
    NoStatusError,
    PortError,
    StatusError,
)
from .protocol import BROADCAST_ID, STATUS, Status
from .stream import StreamParser

log = logging.getLogger(__name__)

HARDWARE_ERROR_STATUS = 70  # address of Hardware Error Status on MX(2.0) and X series
_STATUS_RETURN_LEVEL = 68

_TERMIOS_ERRORS: tuple[type[Exception], ...] = (termios.error,) if termios is not None else ()
_STATUS_OVERHEAD = 11  # header 4, ID, LENGTH 2, 0x55, error, CRC 2
_FTDI_DEFAULT_LATENCY_S = 0.016
_LATENCY_ADVICE = (
    "Round trips take about {ms:.0f} ms more than the wire needs: the USB adapter's latency "
    "timer is probably at its default of 16 ms. Set it to 1 ms: "
    "`echo 1 | sudo tee /sys/bus/usb-serial/devices/{dev}/latency_timer` (lost on replug), or "
    "a udev rule `ACTION==\"add\", SUBSYSTEM==\"usb-serial\", DRIVER==\"ftdi_sio\", "
    "ATTR{{latency_timer}}=\"1\"`; on Windows: Device Manager → Port → Advanced → Latency Timer."
)


class LatencyWarning(UserWarning):
    """Round trips show the 16 ms FTDI latency timer; the message says how to lower it."""


@dataclass(frozen=True)
class PingInfo:
    """A servo's answer to Ping: ID, model number (311 = MX-64(2.0)) and firmware version.

    Examples
    --------
    >>> from planar2t.dynamixel import Bus, Emulator, InProcessPort
    >>> with Bus(InProcessPort(Emulator.with_servos([7])), 57600) as bus:
    ...     bus.ping(7)
    PingInfo(servo_id=7, model_number=311, firmware=42)
    """

    servo_id: int
    model_number: int
    firmware: int


@dataclass(frozen=True)
class GroupRead:
    """Result of a sync/bulk/fast read.

    ``data``: ID → bytes for every servo that answered without error (with the Alert bit too:
    its data is valid, and its ID is in ``alerts``). ``missing``: servos that never answered.
    ``errors``: servos that answered with an error number (:class:`StatusError`).
    ``attempts``: packets sent (1 when every servo answered the first one).

    Examples
    --------
    >>> from planar2t.dynamixel import Bus, Emulator, InProcessPort
    >>> with Bus(InProcessPort(Emulator.with_servos([1, 2])), 57600) as bus:
    ...     r = bus.sync_read([1, 2], 132, 4)  # Present Position (132), 4 bytes
    >>> {i: int.from_bytes(b, "little") for i, b in r.data.items()}, r.missing, r.attempts
    ({1: 0, 2: 0}, (), 1)
    """

    data: dict[int, bytes]
    missing: tuple[int, ...] = ()
    errors: dict[int, DynamixelError] = field(default_factory=dict)
    alerts: frozenset[int] = frozenset()
    attempts: int = 1

    @property
    def ok(self) -> bool:
        """True when every servo answered without error."""
        return not self.missing and not self.errors

    def ints(self, signed: bool = True) -> dict[int, int]:
        """Each servo's data as one little-endian integer (signed by default)."""
        return {i: int.from_bytes(d, "little", signed=signed) for i, d in self.data.items()}

    def raise_for_missing(self) -> GroupRead:
        """Raise the first error or :class:`NoStatusError` unless :attr:`ok`; else return self."""
        if self.errors:
            raise next(iter(self.errors.values()))
        if self.missing:
            raise NoStatusError(self.missing[0], "group read", 0.0,
                                note=f"Missing IDs: {list(self.missing)}.")
        return self


def _open(url: str, baud: int, exclusive: bool) -> Any:
    kwargs: dict[str, Any] = {"baudrate": baud, "timeout": 0, "write_timeout": 1.0}
    try:
        port = serial.serial_for_url(url, do_not_open=True, **kwargs)
        if exclusive:
            try:
                port.exclusive = True
            except (ValueError, AttributeError):
                pass  # exclusive access is a POSIX flock; elsewhere the OS decides
        port.open()
        return port
    except serial.SerialException as exc:
        # pyserial repeats the path and the errno in its text; the errno says it all.
        reason = os.strerror(exc.errno) if isinstance(exc.errno, int) else str(exc)
        hint = ""
        if "ermission" in reason:
            hint = " (add your user to the 'dialout' group, then log in again)"
        elif "Resource temporarily unavailable" in reason or "lock" in reason.lower():
            hint = " (another process has it open)"
        raise PortError(f"cannot open serial port {url}: {reason}{hint}") from exc


def _ftdi_latency_s(name: str) -> float | None:
    """The latency timer of ``/dev/ttyUSBn`` from sysfs, in seconds (None if unknown)."""
    m = re.fullmatch(r"/dev/(ttyUSB\d+)", os.path.realpath(name))
    if not m:
        return None
    try:
        with open(f"/sys/bus/usb-serial/devices/{m.group(1)}/latency_timer") as f:
            return int(f.read().strip()) / 1e3
    except (OSError, ValueError):
        return None


class Bus:
    """Protocol 2.0 master on one serial port.

    ``port``: a pyserial URL or device path, or an open pyserial-like object. ``baud``: bit/s.
    ``retries``: extra attempts after a timeout or CRC error (idempotent instructions only).
    ``latency_s``: the adapter's latency timer in seconds (``None``: read it from sysfs for an
    FTDI device, else assume 1 ms after a successful low-latency request, 16 ms for other serial
    devices and 0 for in-process ports). ``return_delay_s``: the servos' Return Delay Time
    (default 500 µs, the factory setting). ``margin_s``: slack added to every timeout.
    ``raise_on_alert``: raise :class:`HardwareAlert` when a single-servo reply has the Alert bit.
    ``warn_latency``: warn (:class:`LatencyWarning`) when the first round trips show a 16 ms
    latency timer; by default only for local serial devices that are not ptys.
    ``settle_s``: after a timeout, how long to drain late replies before the next packet
    (default: the timeout that expired). Protocol 2.0 has no sequence numbers, so a reply later
    than that could be taken for the answer to a later request of the same length.

    :attr:`status_return_levels` (ID → Status Return Level (68)) says which instructions a servo
    answers: :class:`Servo` fills it in when it connects, writes to address 68 keep it up to
    date, and an ID not in it is taken to be at the factory level 2. Under level 1 no status is
    awaited for writes (and nothing is repeated: there is no reply to tell a loss); under level
    0 reads are refused at once instead of timing out.

    Examples
    --------
    On the emulator, in process (on hardware: ``Bus("/dev/ttyUSB0", 57600)``):

    >>> from planar2t.dynamixel import Bus, Emulator, InProcessPort
    >>> emu = Emulator.with_servos([1, 2])
    >>> with Bus(InProcessPort(emu), 57600) as bus:
    ...     bus.ping(1), bus.read(1, 11, 1)[0]  # Operating Mode (11): 3, position control
    (PingInfo(servo_id=1, model_number=311, firmware=42), 3)
    """

    def __init__(self, port: str | Any, baud: int = 57600, *, retries: int = 2,
                 latency_s: float | None = None, return_delay_s: float = 0.0005,
                 margin_s: float = 0.005, raise_on_alert: bool = True, exclusive: bool = True,
                 low_latency: bool = True, settle_s: float | None = None,
                 warn_latency: bool | None = None) -> None:
        if not isinstance(baud, int) or baud <= 0:
            raise ValueError(f"baud must be a positive int, got {baud!r}")
        if not isinstance(retries, int) or retries < 0:
            raise ValueError(f"retries must be an int >= 0, got {retries!r}")
        for name, value in (("return_delay_s", return_delay_s), ("margin_s", margin_s),
                            ("latency_s", latency_s), ("settle_s", settle_s)):
            if value is not None and not value >= 0:
                raise ValueError(f"{name} must be >= 0, got {value!r}")
        self.retries = retries
        self.return_delay_s = return_delay_s
        self.margin_s = margin_s
        self.raise_on_alert = raise_on_alert
        self.settle_s = settle_s
        self.low_latency = False
        self._lock = threading.RLock()
        self._parser = StreamParser()
        self._late_until = 0.0
        self._latency_samples: list[float] = []
        self.status_return_levels: dict[int, int] = {}
        if isinstance(port, str):
            self._port = _open(port, baud, exclusive)
            self.url = port
            if low_latency:
                self.low_latency = self._try_low_latency()
            guessed = _ftdi_latency_s(port)
            if guessed is None:
                guessed = 0.001 if self.low_latency else _FTDI_DEFAULT_LATENCY_S
        else:
            self._port = port
            self.url = getattr(port, "name", repr(port))
            guessed = 0.0
            if getattr(port, "baudrate", baud) != baud:
                port.baudrate = baud
        self.latency_s = guessed if latency_s is None else latency_s
        if warn_latency is None:
            warn_latency = (isinstance(port, str) and "://" not in port
                            and not os.path.realpath(port).startswith("/dev/pts/"))
        self._latency_checked = not warn_latency
        self._baud = baud
        # A real tty gets select() and os.read() directly: fewer syscalls than pyserial's read
        # and no per-read termios reconfiguration to change the timeout.
        self._fd: int | None = None
        if termios is not None and isinstance(self._port, serial.Serial) and hasattr(
                self._port, "fd"):
            self._fd = self._port.fd

    def _try_low_latency(self) -> bool:
        try:
            self._port.set_low_latency_mode(True)
            return True
        except (ValueError, OSError, AttributeError, NotImplementedError, serial.SerialException):
            return False  # ENOTTY on a pty, unsupported on sockets and on Windows

    # ------------------------------------------------------------------ port management
    @property
    def baud(self) -> int:
        """Port speed in bit/s; setting it reconfigures the port."""
        return self._baud

    @baud.setter
    def baud(self, value: int) -> None:
        if not isinstance(value, int) or value <= 0:
            raise ValueError(f"baud must be a positive int, got {value!r}")
        with self._lock:
            try:
                self._port.baudrate = value
            except (serial.SerialException, ValueError, OSError) as exc:
                raise PortError(f"cannot set {self.url} to {value} bit/s: {exc}") from exc
            self._baud = value

    def close(self) -> None:
        """Close the port."""
        with self._lock:
            try:
                self._port.close()
            except (serial.SerialException, OSError):
                pass

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ wire level
    def timeout_for(self, tx_bytes: int, rx_bytes: int, replies: int) -> float:
        """Seconds to wait for ``replies`` status packets totalling ``rx_bytes`` after sending
        ``tx_bytes``: wire time at 10 bits per byte, Return Delay Time per reply, the latency
        timer (once each way) and the margin."""
        wire = (tx_bytes + rx_bytes) * 10.0 / self._baud
        return wire + replies * self.return_delay_s + 2 * self.latency_s + self.margin_s

    def _settle(self) -> None:
        # After a timeout or an interrupt, a late reply may still be on its way; let it arrive
        # and throw it away so it cannot be taken for the next transaction's answer.
        while (wait := self._late_until - time.monotonic()) > 0:
            self._read_chunk(wait)
        self._late_until = 0.0

    def _settle_for(self, timeout: float) -> float:
        return timeout if self.settle_s is None else self.settle_s

    def _send(self, packet: bytes) -> None:
        self._settle()
        try:
            if self._fd is not None and termios is not None:
                termios.tcflush(self._fd, termios.TCIFLUSH)
            else:
                self._port.reset_input_buffer()
            self._parser.reset()
            if self._fd is not None:
                view = memoryview(packet)
                while view:
                    try:
                        view = view[os.write(self._fd, view):]
                    except BlockingIOError:
                        select.select([], [self._fd], [], 1.0)
            else:
                self._port.write(packet)  # one write(): the servo drops a packet after a 1.5 ms gap
        except (serial.SerialException, OSError, *_TERMIOS_ERRORS) as exc:
            raise PortError(f"write to {self.url} failed: {exc}") from exc

    def _read_chunk(self, timeout: float) -> bytes:
        """Whatever has arrived, waiting up to ``timeout`` seconds for the first byte.

        Never "read exactly n bytes": a false header in garbage can claim any length, and
        waiting for it would hold back a complete reply that is already here.
        """
        try:
            if self._fd is not None:
                ready, _, _ = select.select([self._fd], [], [], max(0.0, timeout))
                if not ready:
                    return b""
                data = os.read(self._fd, 4096)
                if not data:
                    raise PortError(f"{self.url} reports data but returned none (disconnected?)")
                return data
            self._port.timeout = max(0.0, timeout)
            data = bytes(self._port.read(1))
            waiting = self._port.in_waiting
            return data + bytes(self._port.read(waiting)) if waiting else data
        except (serial.SerialException, OSError) as exc:
            raise PortError(f"read from {self.url} failed: {exc}") from exc

    def _receive(self, wanted: Mapping[int, int | None], timeout: float, *, fast: bool = False
                 ) -> tuple[dict[int, proto.Packet], int]:
        """Status frames from the IDs in ``wanted`` (ID → expected data length, or None).

        Frames that are not status (an echo of our instruction), come from another ID, repeat
        an ID, or carry the wrong amount of data for an error-free status (a stale reply) are
        ignored. Returns the frames found before the deadline and the number of CRC failures.
        """
        deadline = time.monotonic() + timeout
        found: dict[int, proto.Packet] = {}
        parser = self._parser
        while len(found) < len(wanted):
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                break
            for pkt in parser.feed(self._read_chunk(remaining)):
                if pkt.instruction != STATUS or not pkt.params:
                    continue
                if fast:
                    if pkt.servo_id == BROADCAST_ID:
                        found[BROADCAST_ID] = pkt
                        return found, parser.crc_errors
                    continue
                sid = pkt.servo_id
                if sid not in wanted or sid in found:
                    continue
                n = wanted[sid]
                if pkt.params[0] & 0x7F == 0 and n is not None and len(pkt.params) != n + 1:
                    continue
                found[sid] = pkt
        return found, parser.crc_errors

    def _check_latency(self, elapsed: float, tx: int, rx: int) -> None:
        # The best of the first few round trips, so one slow start does not raise a false alarm.
        self._latency_samples.append(elapsed - (tx + rx) * 10.0 / self._baud - self.return_delay_s)
        if len(self._latency_samples) < 3:
            return
        self._latency_checked = True
        extra = min(self._latency_samples)
        if extra >= 0.012:
            m = re.search(r"(ttyUSB\d+)", os.path.realpath(self.url))
            advice = _LATENCY_ADVICE.format(ms=extra * 1e3, dev=m.group(1) if m else "ttyUSB0")
            warnings.warn(LatencyWarning(advice), stacklevel=4)

    def _alert(self, status: Status) -> HardwareAlert:
        value: int | None = None
        try:
            data = self._txrx(proto.read(status.servo_id, HARDWARE_ERROR_STATUS, 1),
                              status.servo_id, 1, "Read", idempotent=True, check_alert=False)
            value = data.params[0]
        except DynamixelError:
            pass
        return HardwareAlert(status.servo_id, value, status)

    def _txrx(self, packet: bytes, servo_id: int, data_len: int | None, name: str, *,
              idempotent: bool, check_alert: bool = True) -> Status:
        """Send one instruction to one servo and return its status (raising on errors)."""
        with self._lock:
            attempts = 0
            timeout = self.timeout_for(len(packet), _STATUS_OVERHEAD + (data_len or 0), 1)
            while True:
                attempts += 1
                start = time.monotonic()
                try:
                    self._send(packet)
                    found, crc_errors = self._receive({servo_id: data_len}, timeout)
                except BaseException:
                    self._late_until = time.monotonic() + self._settle_for(timeout)
                    raise
                pkt = found.get(servo_id)
                retry_ok = idempotent and attempts <= self.retries
                if pkt is None:
                    self._late_until = time.monotonic() + self._settle_for(timeout)
                    if retry_ok:
                        log.info("%s to ID %d: %s (attempt %d); retrying", name, servo_id,
                                 "bad CRC" if crc_errors else "no reply", attempts)
                        continue
                    log.warning("%s to ID %d: %s after %d attempts", name, servo_id,
                                "bad CRC" if crc_errors else "no reply", attempts)
                    if crc_errors:
                        raise CRCError(servo_id, name, attempts)
                    note = "" if idempotent else (
                        f"{name} is not repeated automatically: the servo may have executed it "
                        "and only the reply was lost; check its state before trying again.")
                    raise NoStatusError(servo_id, name, timeout, attempts, note)
                status = proto.status_from_packet(pkt)
                if status.error == 3 and attempts <= self.retries:
                    log.info("%s to ID %d: the servo reports a CRC error (attempt %d); retrying",
                             name, servo_id, attempts)
                    continue  # the servo saw a corrupted packet and executed nothing
                if not self._latency_checked:
                    self._check_latency(time.monotonic() - start, len(packet), len(pkt.raw))
                if status.error:
                    log.warning("%s to ID %d: status error %d", name, servo_id, status.error)
                    raise StatusError(servo_id, status.error, name, status)
                if status.alert and check_alert and self.raise_on_alert:
                    alert = self._alert(status)
                    log.warning("ID %d: hardware alert: %s", servo_id, alert)
                    raise alert
                return status

    def _no_reply(self, packet: bytes) -> None:
        with self._lock:
            self._send(packet)

    def _answers(self, servo_id: int, level_needed: int) -> bool:
        """Whether ``servo_id`` sends a status for an instruction that needs ``level_needed``
        (1 for reads, 2 for everything else; broadcasts are never answered)."""
        return (servo_id != BROADCAST_ID
                and self.status_return_levels.get(servo_id, 2) >= level_needed)

    def _command(self, packet: bytes, servo_id: int, name: str, *, idempotent: bool,
                 check_alert: bool = True) -> None:
        """An instruction whose status carries no data: awaited only if the servo sends it."""
        if self._answers(servo_id, 2):
            self._txrx(packet, servo_id, 0, name, idempotent=idempotent, check_alert=check_alert)
        else:
            self._no_reply(packet)

    # ------------------------------------------------------------------ instructions
    def ping(self, servo_id: int) -> PingInfo:
        """Ping one servo (0–252); a servo always answers Ping, whatever its Status Return Level."""
        _check_unicast(servo_id)
        st = self._txrx(proto.ping(servo_id), servo_id, 3, "Ping", idempotent=True,
                        check_alert=False)
        return PingInfo(servo_id, st.params[0] | st.params[1] << 8, st.params[2])

    def read(self, servo_id: int, address: int, length: int, *, check_alert: bool = True
             ) -> bytes:
        """Read ``length`` bytes at ``address`` of one servo.

        ``check_alert=False`` returns the data of a reply that carries the Alert bit instead of
        raising :class:`HardwareAlert` (the data is valid; reading Hardware Error Status (70)
        needs this).
        """
        if not self._answers(servo_id, 1):
            raise DynamixelError(
                f"ID {servo_id} has Status Return Level 0: it answers only Ping, so it cannot "
                "be read; write 2 to its Status Return Level (68)")
        packet = proto.read(servo_id, address, length)
        return self._txrx(packet, servo_id, length, "Read", idempotent=True,
                          check_alert=check_alert).params

    def read_int(self, servo_id: int, address: int, size: int, *, signed: bool = True) -> int:
        """Read a ``size``-byte little-endian integer (signed by default: never 4294963200)."""
        return int.from_bytes(self.read(servo_id, address, size), "little", signed=signed)

    def write(self, servo_id: int, address: int, data: bytes, *, check_alert: bool = True
              ) -> None:
        """Write ``data`` at ``address``; broadcast (254), and a servo at Status Return Level
        0 or 1, send no reply.

        Write is retried after a lost reply: writing the same bytes twice leaves the same state.
        """
        packet = proto.write(servo_id, address, data)
        self._command(packet, servo_id, "Write", idempotent=True, check_alert=check_alert)
        if address <= _STATUS_RETURN_LEVEL < address + len(data):
            # The servo answered (or not) by the level it had when the packet arrived; a
            # broadcast sets every servo's.
            level = data[_STATUS_RETURN_LEVEL - address]
            for sid in (self.status_return_levels if servo_id == BROADCAST_ID else (servo_id,)):
                self.status_return_levels[sid] = level

    def write_int(self, servo_id: int, address: int, size: int, value: int, *,
                  signed: bool = True) -> None:
        """Write a ``size``-byte little-endian integer (``ValueError`` if it does not fit)."""
        try:
            data = value.to_bytes(size, "little", signed=signed)
        except OverflowError:
            raise ValueError(f"value {value} does not fit in {size} "
                             f"{'signed' if signed else 'unsigned'} bytes") from None
        self.write(servo_id, address, data)

    def reg_write(self, servo_id: int, address: int, data: bytes) -> None:
        """Reg Write: stage a write that :meth:`action` executes."""
        self._command(proto.reg_write(servo_id, address, data), servo_id, "Reg Write",
                      idempotent=True)

    def action(self, servo_id: int = BROADCAST_ID) -> None:
        """Action: run the staged writes (broadcast by default, which gets no reply)."""
        self._command(proto.action(servo_id), servo_id, "Action", idempotent=False)

    def reboot(self, servo_id: int) -> None:
        """Reboot one servo. Clears a hardware-error shutdown; loses the multi-turn count."""
        self._command(proto.reboot(servo_id), servo_id, "Reboot", idempotent=False,
                      check_alert=False)
        self.status_return_levels.pop(servo_id, None)  # RAM, back to the factory level 2

    def factory_reset(self, servo_id: int, option: int = 0x02) -> None:
        """Factory Reset (0x02 keeps ID and baud, 0x01 keeps ID, 0xFF resets all), then reboot."""
        self._command(proto.factory_reset(servo_id, option), servo_id, "Factory Reset",
                      idempotent=False, check_alert=False)
        self.status_return_levels.pop(servo_id, None)

    def clear(self, servo_id: int) -> None:
        """Clear the multi-turn count (only while stopped; StatusError Result Fail otherwise)."""
        _check_unicast(servo_id)
        self._command(proto.clear(servo_id), servo_id, "Clear", idempotent=False)

    def sync_write(self, address: int, length: int, data: Mapping[int, bytes]) -> None:
        """Sync Write the same ``length`` bytes at ``address`` of several servos (no reply)."""
        self._no_reply(proto.sync_write(address, length, data))

    def bulk_write(self, requests: Sequence[tuple[int, int, bytes]]) -> None:
        """Bulk Write ``(id, address, data)`` triples (no reply)."""
        self._no_reply(proto.bulk_write(requests))

    def sync_read(self, ids: Sequence[int], address: int, length: int) -> GroupRead:
        """Sync Read ``length`` bytes at ``address`` of every ID; see :class:`GroupRead`.

        Servos that did not answer are asked again (Sync Read of just those) up to ``retries``
        times; the others' replies are kept, not thrown away.
        """
        first = proto.sync_read(ids, address, length)
        return self._group([(i, address, length) for i in ids],
                           lambda req: proto.sync_read([r[0] for r in req], address, length),
                           first)

    def bulk_read(self, requests: Sequence[tuple[int, int, int]]) -> GroupRead:
        """Bulk Read ``(id, address, length)`` triples; see :class:`GroupRead`."""
        return self._group(list(requests), proto.bulk_read, proto.bulk_read(requests))

    def sync_write_read(self, write_address: int, write_length: int,
                        data: Mapping[int, bytes], read_ids: Sequence[int], read_address: int,
                        read_length: int) -> GroupRead:
        """A control cycle: Sync Write, then Sync Read, sent back to back in one ``write()``.

        The bytes on the wire are exactly those of :meth:`sync_write` followed by
        :meth:`sync_read` (Sync Write has no reply, so nothing is lost by not waiting between
        them); sending them together saves a system call and a USB transfer per cycle. A retry
        repeats only the Sync Read, for the servos that did not answer.
        """
        first = (proto.sync_write(write_address, write_length, data)
                 + proto.sync_read(read_ids, read_address, read_length))
        return self._group([(i, read_address, read_length) for i in read_ids],
                           lambda req: proto.sync_read([r[0] for r in req], read_address,
                                                       read_length), first)

    def _group(self, requests: list[tuple[int, int, int]], build: Any, first: bytes
               ) -> GroupRead:
        """Send ``first``; then, while servos are missing, ``build(missing requests)``."""
        data: dict[int, bytes] = {}
        errors: dict[int, DynamixelError] = {}
        alerts: set[int] = set()
        todo = list(requests)
        attempts = 0
        with self._lock:
            for attempt in range(1 + self.retries):
                attempts += 1
                packet = first if attempt == 0 else build(todo)
                rx = sum(_STATUS_OVERHEAD + n for _, _, n in todo)
                timeout = self.timeout_for(len(packet), rx, len(todo))
                try:
                    self._send(packet)
                    found, _ = self._receive({i: n for i, _, n in todo}, timeout)
                except BaseException:
                    self._late_until = time.monotonic() + self._settle_for(timeout)
                    raise
                retry = []
                for req in todo:
                    pkt = found.get(req[0])
                    if pkt is None:
                        retry.append(req)
                        continue
                    self._classify(proto.status_from_packet(pkt), "Sync/Bulk Read", data,
                                   errors, alerts, retry, req)
                todo = retry
                if not todo:
                    break
                log.info("group read: no valid reply from ID %s (attempt %d)",
                         ", ".join(str(i) for i, _, _ in todo), attempts)
                self._late_until = time.monotonic() + self._settle_for(timeout)
        missing = tuple(i for i, _, _ in todo if i not in errors)
        return GroupRead(data, missing, errors, frozenset(alerts), attempts)

    @staticmethod
    def _classify(status: Status, name: str, data: dict[int, bytes],
                  errors: dict[int, DynamixelError], alerts: set[int],
                  retry: list[tuple[int, int, int]], req: tuple[int, int, int]) -> None:
        sid = status.servo_id
        if status.error == 3:
            retry.append(req)  # the servo saw a corrupted request
        elif status.error:
            errors[sid] = StatusError(sid, status.error, name, status)
        else:
            errors.pop(sid, None)
            data[sid] = status.params
            if status.alert:
                alerts.add(sid)

    def fast_sync_read(self, ids: Sequence[int], address: int, length: int) -> GroupRead:
        """Fast Sync Read (one combined reply; X/P series only, MX(2.0) ignores it)."""
        packet = proto.fast_sync_read(ids, address, length)
        return self._fast(packet, {i: length for i in ids})

    def fast_bulk_read(self, requests: Sequence[tuple[int, int, int]]) -> GroupRead:
        """Fast Bulk Read (one combined reply; X/P series only)."""
        packet = proto.fast_bulk_read(requests)
        return self._fast(packet, {i: n for i, _, n in requests})

    def _fast(self, packet: bytes, lengths: dict[int, int]) -> GroupRead:
        rx = 8 + sum(4 + n for n in lengths.values())
        timeout = self.timeout_for(len(packet), rx, len(lengths))
        with self._lock:
            for _ in range(1 + self.retries):
                try:
                    self._send(packet)
                    found, _ = self._receive({BROADCAST_ID: None}, timeout, fast=True)
                except BaseException:
                    self._late_until = time.monotonic() + self._settle_for(timeout)
                    raise
                pkt = found.get(BROADCAST_ID)
                if pkt is not None:
                    try:
                        statuses = proto.parse_fast_status(pkt, lengths)
                    except DynamixelError:
                        self._late_until = time.monotonic() + self._settle_for(timeout)
                        continue
                    data: dict[int, bytes] = {}
                    errors: dict[int, DynamixelError] = {}
                    alerts: set[int] = set()
                    for st in statuses.values():
                        self._classify(st, "Fast Read", data, errors, alerts, [], (0, 0, 0))
                    missing = tuple(i for i in lengths if i not in statuses)
                    return GroupRead(data, missing, errors, frozenset(alerts))
                self._late_until = time.monotonic() + self._settle_for(timeout)
        return GroupRead({}, tuple(lengths))

    # ------------------------------------------------------------------ discovery
    def scan(self, timeout_s: float | None = None, *, expected: int | None = None
             ) -> list[PingInfo]:
        """Broadcast Ping: every servo that answers, sorted by ID.

        Waits ``timeout_s`` (default: the time 253 servos would need) or until ``expected``
        servos have answered.
        """
        packet = proto.ping(BROADCAST_ID)
        if timeout_s is None:
            timeout_s = self.timeout_for(len(packet), 14 * 253, 253)
        with self._lock:
            self._send(packet)
            deadline = time.monotonic() + timeout_s
            found: dict[int, proto.Packet] = {}
            parser = self._parser
            while expected is None or len(found) < expected:
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    break
                for pkt in parser.feed(self._read_chunk(remaining)):
                    if (pkt.instruction == STATUS and len(pkt.params) == 4
                            and pkt.servo_id <= proto.MAX_ID):
                        found.setdefault(pkt.servo_id, pkt)
            if expected is not None and len(found) >= expected:
                # Stopped early: another servo may still be answering; drain its reply.
                self._late_until = min(deadline, time.monotonic() + self.timeout_for(0, 14, 1))
        out = []
        for sid, pkt in sorted(found.items()):
            p = pkt.params
            if len(p) == 4:
                out.append(PingInfo(sid, p[1] | p[2] << 8, p[3]))
        return out

    def scan_ids(self, ids: Iterable[int] = range(proto.MAX_ID + 1), *,
                 timeout_s: float | None = None) -> list[PingInfo]:
        """Ping each ID in turn, once, without retries (for when a broadcast ping is garbled,
        e.g. by two servos sharing an ID: those show up as a CRC error, not as servos)."""
        packet_len = 10
        timeout = self.timeout_for(packet_len, 14, 1) if timeout_s is None else timeout_s
        found = []
        with self._lock:
            for i in ids:
                _check_unicast(i)
                self._send(proto.ping(i))
                pkt = self._receive({i: 3}, timeout)[0].get(i)
                if pkt is not None and pkt.params[0] & 0x7F == 0:
                    p = pkt.params
                    found.append(PingInfo(i, p[1] | p[2] << 8, p[3]))
        return found

    def scan_bauds(self, bauds: Iterable[int] = tuple(BAUD_RATES.values()), *,
                   timeout_s: float = 0.1) -> dict[int, list[PingInfo]]:
        """Broadcast Ping at each baud rate (for "no status packet" situations).

        Returns baud → servos found (only bauds where some servo answered); the port is put back
        to its original baud afterwards.
        """
        original = self._baud
        found: dict[int, list[PingInfo]] = {}
        try:
            for b in bauds:
                try:
                    self.baud = b
                except PortError:
                    continue  # the adapter cannot do this rate
                servos = self.scan(timeout_s)
                if servos:
                    found[b] = servos
        finally:
            self.baud = original
        return found


def _check_unicast(servo_id: int) -> None:
    if not isinstance(servo_id, int) or not 0 <= servo_id <= proto.MAX_ID:
        raise ValueError(f"servo_id must be in 0..252, got {servo_id!r}")
