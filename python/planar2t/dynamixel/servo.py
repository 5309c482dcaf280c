"""One servo on a :class:`Bus`, addressed by field name, in raw and physical units.

Positions are signed pulses (1/4096 rev) or radians; the multi-turn count is volatile, so a
:class:`Servo` tracks whether its position can be trusted (:attr:`Servo.needs_homing`).
"""

from __future__ import annotations

import math
import time

from .bus import Bus, PingInfo
from .control_table import OPERATING_MODES, PULSES_PER_REV, Access, Area, ControlTable, Field, table_for
from .errors import NoStatusError

RAD_PER_PULSE = 2.0 * math.pi / PULSES_PER_REV


class Servo:
    """A servo ``servo_id`` (0–252) on ``bus``; ``table`` defaults to the model Ping reports.

    :attr:`needs_homing` starts True (the turn count at power-on is only the angle within one
    turn) and becomes True again after anything that resets the count: :meth:`reboot`,
    :meth:`factory_reset`, :meth:`clear_multi_turn`, an operating-mode change, or a power cycle
    noticed by :meth:`check_reboot`. :meth:`mark_homed` clears it once the caller has homed.

    Examples
    --------
    >>> from planar2t.dynamixel import Bus, Emulator, InProcessPort, Servo
    >>> with Bus(InProcessPort(Emulator.with_servos([2])), 57600) as bus:
    ...     servo = Servo(bus, 2)
    ...     servo.table.model_name, servo.operating_mode, servo.needs_homing
    ('MX-64(2.0)', 3, True)
    """

    def __init__(self, bus: Bus, servo_id: int, table: ControlTable | None = None) -> None:
        if not isinstance(servo_id, int) or not 0 <= servo_id <= 252:
            raise ValueError(f"servo_id must be in 0..252, got {servo_id!r}")
        self.bus = bus
        self.id = servo_id
        self.table = table if table is not None else table_for(bus.ping(servo_id).model_number)
        self._read_status_return_level()
        self.needs_homing = True
        self._torque_expected: bool | None = None

    def __repr__(self) -> str:
        return f"Servo(id={self.id}, model={self.table.model_name!r})"

    def _read_status_return_level(self) -> None:
        """Tell the bus which instructions this servo answers (Status Return Level (68))."""
        f = self.table["status_return_level"]
        self.bus.status_return_levels.pop(self.id, None)  # ask as if it were at level 2
        try:
            level = self.bus.read(self.id, f.address, 1, check_alert=False)[0]
        except NoStatusError:
            level = 0  # it answered Ping but not Read: only level 0 does that
        self.bus.status_return_levels[self.id] = level

    # ------------------------------------------------------------------ raw access by name
    def field(self, name: str) -> Field:
        """The control-table item ``name`` of this servo's model."""
        return self.table[name]

    def read(self, name: str, *, check_alert: bool = True) -> int:
        """Raw value of a field (signed fields come back signed). ``check_alert=False``: the
        value even when the reply carries the Alert bit (see :meth:`Bus.read`)."""
        f = self.table[name]
        return f.decode(self.bus.read(self.id, f.address, f.size, check_alert=check_alert))

    def write(self, name: str, value: int, *, check_alert: bool = True) -> None:
        """Write a raw value; ``ValueError`` if the field is read-only or the value out of range.

        EEPROM fields need torque off; use :meth:`write_eeprom` to have that handled.
        """
        f = self.table[name]
        if f.access is not Access.RW:
            raise ValueError(f"{name} is read-only")
        if not f.in_range(value):
            raise ValueError(f"{name} must be in {f.low}..{f.high}, got {value}")
        self.bus.write(self.id, f.address, f.encode(value), check_alert=check_alert)
        if name == "torque_enable":
            self._torque_expected = bool(value)

    def read_physical(self, name: str) -> float:
        """Field value in its physical unit (``self.field(name).unit``)."""
        f = self.table[name]
        return f.to_physical(self.read(name))

    def write_physical(self, name: str, value: float) -> None:
        """Write a value given in the field's physical unit (rounded to the nearest raw unit)."""
        self.write(name, self.table[name].from_physical(value))

    def write_eeprom(self, name: str, value: int) -> None:
        """Write an EEPROM field: torque off first (EEPROM is locked while it is on), then put
        torque back as it was."""
        f = self.table[name]
        if f.area is not Area.EEPROM:
            raise ValueError(f"{name} is not an EEPROM field; use write()")
        was_on = self.torque_enabled
        if was_on:
            self.torque_enabled = False
        self.write(name, value)
        if was_on:
            self.torque_enabled = True

    # ------------------------------------------------------------------ typed accessors
    def ping(self) -> PingInfo:
        """Pings the servo: ID, model number and firmware."""
        return self.bus.ping(self.id)

    @property
    def torque_enabled(self) -> bool:
        """Torque Enable (64); True also locks the EEPROM."""
        return bool(self.read("torque_enable"))

    @torque_enabled.setter
    def torque_enabled(self, on: bool) -> None:
        self.write("torque_enable", int(bool(on)))

    @property
    def operating_mode(self) -> int:
        """Operating Mode (11): 3 position, 4 extended position, …"""
        return self.read("operating_mode")

    def set_operating_mode(self, mode: int) -> None:
        """Change Operating Mode. Turns torque off (the mode is EEPROM) and leaves it off:
        the servo resets Profile Velocity/Acceleration on a mode change, so set them again,
        then enable torque. The turn count is no longer trusted (:attr:`needs_homing`)."""
        if mode not in OPERATING_MODES:
            raise ValueError(f"mode must be one of {sorted(OPERATING_MODES)}, got {mode!r}")
        if self.torque_enabled:
            self.torque_enabled = False
        if self.operating_mode != mode:
            self.write("operating_mode", mode)
            self.needs_homing = True

    @property
    def present_position(self) -> int:
        """Present Position (132), signed pulses (multi-turn in mode 4)."""
        return self.read("present_position")

    @property
    def goal_position(self) -> int:
        """Goal Position (116), signed pulses."""
        return self.read("goal_position")

    @goal_position.setter
    def goal_position(self, pulses: int) -> None:
        self.write("goal_position", pulses)

    @property
    def present_position_rad(self) -> float:
        """Present Position in radians of the output shaft."""
        return self.present_position * RAD_PER_PULSE

    def set_goal_position_rad(self, angle: float) -> None:
        """Goal Position from radians of the output shaft (rounded to the nearest pulse)."""
        if not math.isfinite(angle):
            raise ValueError(f"angle must be finite, got {angle}")
        self.goal_position = round(angle / RAD_PER_PULSE)

    @property
    def present_velocity(self) -> int:
        """Present Velocity (128), signed, 0.229 rpm per unit."""
        return self.read("present_velocity")

    @property
    def present_velocity_rad_s(self) -> float:
        """Present Velocity in rad/s."""
        return self.present_velocity * 0.229 * 2.0 * math.pi / 60.0

    @property
    def senses_current(self) -> bool:
        """Whether the model reports Present Current (XL430 and XC430 report load instead)."""
        return "present_current" in self.table

    @property
    def present_current(self) -> int:
        """Present Current (126), signed raw units (3.36 mA on MX-64, 2.69 mA on XM)."""
        return self.read("present_current")

    @property
    def present_current_a(self) -> float:
        """Present Current in amperes (the model's unit)."""
        return self.table["present_current"].to_physical(self.present_current) * 1e-3

    @property
    def moving(self) -> bool:
        """Moving (122): whether the servo is moving towards its goal."""
        return bool(self.read("moving"))

    @property
    def hardware_error_status(self) -> int:
        """Hardware Error Status (70) bits (see :func:`errors.decode_hardware_error`); read
        even though the reply carries the Alert bit that these bits explain."""
        return self.read("hardware_error_status", check_alert=False)

    def set_profile(self, velocity: int, acceleration: int = 0) -> None:
        """Profile Velocity (0.229 rpm units, 0 = no limit) and Acceleration (214.577 rev/min²
        units, 0 = no limit)."""
        self.write("profile_acceleration", acceleration)
        self.write("profile_velocity", velocity)

    # ------------------------------------------------------------------ turn count
    def reboot(self, *, wait_s: float = 2.0) -> None:
        """Reboot (clears a hardware-error shutdown) and wait until it answers Ping again.
        The turn count is lost, so :attr:`needs_homing` becomes True."""
        self.bus.reboot(self.id)
        self.needs_homing = True
        self._torque_expected = False
        self._wait_alive(wait_s)

    def factory_reset(self, option: int = 0x02, *, wait_s: float = 2.0) -> None:
        """Factory Reset (0x02 keeps ID and baud) and wait for the servo to come back."""
        self.bus.factory_reset(self.id, option)
        self.needs_homing = True
        self._torque_expected = False
        self._wait_alive(wait_s)

    def _wait_alive(self, wait_s: float) -> None:
        deadline = time.monotonic() + wait_s
        while True:
            try:
                self.bus.ping(self.id)
                return
            except NoStatusError:
                if time.monotonic() >= deadline:
                    raise

    def clear_multi_turn(self) -> None:
        """Clear: Present Position back to within one turn (only while stopped)."""
        self.bus.clear(self.id)
        self.needs_homing = True

    def mark_homed(self) -> None:
        """Declare the position trustworthy (after homing against a switch or hard stop)."""
        self.needs_homing = False
        self._torque_expected = self.torque_enabled

    def check_reboot(self) -> bool:
        """Whether the servo seems to have restarted since :meth:`mark_homed`.

        Heuristic: torque was on when we last set it, and now it is off without a hardware
        error (a shutdown also turns torque off, but latches Hardware Error Status). Sets
        :attr:`needs_homing` when it returns True.
        """
        if not self._torque_expected:
            return False
        torque = self.torque_enabled
        hw = self.hardware_error_status
        if not torque and not hw:
            self.needs_homing = True
            self._torque_expected = False
            return True
        return False
