"""Typed exceptions of the Dynamixel driver.

Every failure the driver can detect ends in one of these, so callers can ``except DynamixelError``
and never see a bare pyserial, index or struct error.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .protocol import Status

#: Error numbers of bits 0–6 of a status packet's error byte (Protocol 2.0 e-manual).
ERROR_NAMES: dict[int, str] = {
    1: "Result Fail",
    2: "Instruction Error",
    3: "CRC Error",
    4: "Data Range Error",
    5: "Data Length Error",
    6: "Data Limit Error",
    7: "Access Error",
}

#: Bits of Hardware Error Status (70) and Shutdown (63) on MX(2.0) and X series.
HARDWARE_ERROR_BITS: dict[int, str] = {
    0: "Input Voltage Error",
    2: "Overheating Error",
    3: "Motor Encoder Error",
    4: "Electrical Shock Error",
    5: "Overload Error",
}

NO_STATUS_CAUSES = (
    "baud rate of the port differs from the servo's Baud Rate (8) (try Bus.scan_bauds)",
    "no servo has this ID (try Bus.scan)",
    "the servo speaks Protocol 1.0 (Protocol Type (13) must be 2)",
    "the servo has no power (the U2D2 does not power the bus; check the 12 V supply)",
    "Status Return Level (68) is 0 or 1, so the servo does not reply to this instruction",
    "the port is not the U2D2, or you lack permission (add yourself to the 'dialout' group)",
)


def error_name(number: int) -> str:
    """Name of a status error number (bits 0–6 of the error byte).

    Parameters
    ----------
    number : int
        The error number of a status packet.

    Returns
    -------
    str
        Its name in the protocol's table, or ``"Unknown Error N"``.

    Examples
    --------
    >>> from planar2t.dynamixel import error_name
    >>> error_name(7), error_name(99)
    ('Access Error', 'Unknown Error 99')
    """
    return ERROR_NAMES.get(number, f"Unknown Error {number}")


def decode_hardware_error(value: int) -> tuple[str, ...]:
    """Names of the bits set in a Hardware Error Status (70) value.

    Parameters
    ----------
    value : int
        The register's value (one byte).

    Returns
    -------
    tuple of str
        The named bits in bit order, then ``"bit k"`` for any bit the table does not name.

    Examples
    --------
    >>> from planar2t.dynamixel import decode_hardware_error
    >>> decode_hardware_error(0x24)
    ('Overheating Error', 'Overload Error')
    """
    return tuple(name for bit, name in HARDWARE_ERROR_BITS.items() if value & (1 << bit)) + tuple(
        f"bit {bit}" for bit in range(8) if value & (1 << bit) and bit not in HARDWARE_ERROR_BITS
    )


class DynamixelError(Exception):
    """Base class of every error raised by :mod:`planar2t.dynamixel`."""


class PortError(DynamixelError):
    """The serial port could not be opened, or failed (unplugged, closed, EIO)."""


class NoStatusError(DynamixelError, TimeoutError):
    """No status packet arrived before the deadline.

    Attributes: ``servo_id``, ``instruction`` (name), ``timeout_s`` (seconds waited per attempt),
    ``attempts``.
    """

    def __init__(self, servo_id: int, instruction: str, timeout_s: float, attempts: int = 1,
                 note: str = "") -> None:
        self.servo_id = servo_id
        self.instruction = instruction
        self.timeout_s = timeout_s
        self.attempts = attempts
        causes = "\n".join(f"  - {c}" for c in NO_STATUS_CAUSES)
        extra = f" {note}" if note else ""
        super().__init__(
            f"no status packet from ID {servo_id} for {instruction} after {attempts} attempt(s) "
            f"of {timeout_s * 1e3:.1f} ms.{extra} Likely causes:\n{causes}"
        )


class CRCError(DynamixelError):
    """A status packet arrived but its CRC did not match (noise, wrong baud, collision)."""

    def __init__(self, servo_id: int, instruction: str, attempts: int = 1) -> None:
        self.servo_id = servo_id
        self.instruction = instruction
        self.attempts = attempts
        super().__init__(
            f"corrupted status packet (CRC mismatch) from ID {servo_id} for {instruction} "
            f"after {attempts} attempt(s)"
        )


class StatusError(DynamixelError):
    """The servo answered with a non-zero error number (bits 0–6 of the error byte).

    Attributes: ``servo_id``, ``error`` (1–127), ``name`` (e.g. "Access Error"), ``status``.
    """

    def __init__(self, servo_id: int, error: int, instruction: str = "",
                 status: Status | None = None) -> None:
        self.servo_id = servo_id
        self.error = error
        self.name = error_name(error)
        self.instruction = instruction
        self.status = status
        what = f" to {instruction}" if instruction else ""
        super().__init__(f"ID {servo_id} answered{what} with error {error} ({self.name})")


class HardwareAlert(DynamixelError):  # noqa: N818 (the name the issue asks for)
    """The Alert bit (0x80) is set: a hardware error is latched until the servo is rebooted.

    Attributes: ``servo_id``, ``hardware_error`` (Hardware Error Status (70) value, or ``None``
    when it could not be read), ``bits`` (names of the set bits), ``status`` (the status packet
    that carried the alert; its data is valid).
    """

    def __init__(self, servo_id: int, hardware_error: int | None, status: Status | None = None
                 ) -> None:
        self.servo_id = servo_id
        self.hardware_error = hardware_error
        self.bits = decode_hardware_error(hardware_error) if hardware_error is not None else ()
        self.status = status
        detail = ", ".join(self.bits) if self.bits else "Hardware Error Status unknown"
        super().__init__(
            f"ID {servo_id} reports a hardware alert ({detail}); torque may be off. "
            "Fix the cause, then reboot the servo (Bus.reboot) to clear it."
        )
