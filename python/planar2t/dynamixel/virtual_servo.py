"""A virtual Dynamixel servo: the control table with its access rules, and a motion model.

The servo executes decoded instructions (it knows nothing of bytes on a wire; :mod:`.emulator`
does the framing). Time comes from an injectable clock, in seconds.

Motion model (position modes 3 and 4, torque on): a trajectory generator moves the target at no
more than Profile Velocity (or the no-load speed, 63 rpm at 12 V, whichever is lower) with
Profile Acceleration (0 = unlimited), decelerating to stop at the goal; the shaft follows it with
a first-order lag. Optional hard stops (``position_limits``, in shaft pulses) stop the shaft; the
position loop then pushes against them and Present Current rises to the current limit.
Positions are in pulses (1/4096 rev), velocities in pulses/s unless a name says otherwise.

Bus Watchdog (98), as the e-manual specifies it: while Torque Enable is 1 and the watchdog holds
1–127 (× 20 ms), a gap longer than that between two instruction packets the servo hears (any
instruction, to any ID) trips it: the servo stops where it is, Bus Watchdog reads −1, and writes
to the Goal items (PWM, Current, Velocity, Position) return Data Range Error until 0 is written
to Bus Watchdog. The trip happens at the exact model time last packet + period (the motion is
integrated up to it), and is recorded in :attr:`VirtualServo.watchdog_trips`.
"""

from __future__ import annotations

import math
import struct
import time
from collections.abc import Callable
from dataclasses import dataclass

from .control_table import BAUD_RATES, MX64_2, PULSES_PER_REV, Access, Area, ControlTable, Field
from .protocol import CLEAR_MULTI_TURN, Instruction

RESULT_FAIL, INSTRUCTION_ERROR, CRC_ERROR, DATA_RANGE, DATA_LENGTH, DATA_LIMIT, ACCESS = range(1, 8)
OVERLOAD = 0x20  # Hardware Error Status bit 5

_I16, _U16, _I32 = struct.Struct("<h"), struct.Struct("<H"), struct.Struct("<i")
# Realtime Tick, Moving, Moving Status, Present PWM/Current/Velocity/Position, Velocity and
# Position Trajectory: addresses 120–143 of the MX(2.0)/X layout, contiguous.
_PRESENT = struct.Struct("<HBBhhiiii")
_LIMITS = struct.Struct("<HH")  # PWM Limit (36), Current Limit (38)
#: Items whose value may not exceed another item (Data Limit Error otherwise).
_LIMITED_BY = {"goal_velocity": "velocity_limit", "goal_current": "current_limit",
               "goal_pwm": "pwm_limit", "profile_acceleration": "acceleration_limit"}
_SUBSTEP_S = 0.001  # integration step of the motion model
_MAX_SUBSTEPS = 2000


def _sat(value: int, bits: int) -> int:
    """Saturate into a signed ``bits``-bit integer (a present value never wraps)."""
    hi = (1 << (bits - 1)) - 1
    return max(-hi - 1, min(hi, value))


#: The Goal items a tripped Bus Watchdog makes read-only.
_GOAL_ITEMS = frozenset({"goal_pwm", "goal_current", "goal_velocity", "goal_position"})
_WATCHDOG_TRIPPED = 0xFF  # Bus Watchdog (98) reads −1 once tripped
WATCHDOG_UNIT_S = 0.020


@dataclass(frozen=True)
class WatchdogTrip:
    """A Bus Watchdog trip: clock time of the trip (s), of the last instruction heard before it,
    and the shaft position where the servo stopped (pulses)."""

    time: float
    last_heard: float
    shaft: float


@dataclass(frozen=True)
class GoalRecord:
    """One Goal Position the servo received: clock time (s), raw value, whether it was accepted.

    Examples
    --------
    >>> from planar2t.dynamixel import Bus, Emulator, InProcessPort, Servo
    >>> emu = Emulator.with_servos([1])
    >>> with Bus(InProcessPort(emu), 57600) as bus:
    ...     servo = Servo(bus, 1)
    ...     servo.torque_enabled = True
    ...     servo.write("goal_position", 2048)
    >>> [(g.value, g.accepted) for g in emu.servo(1).goal_log]
    [(2048, True)]
    """

    time: float
    value: int
    accepted: bool


class VirtualServo:
    """One emulated servo.

    Parameters: ``servo_id`` (0–252); ``table`` (control table, MX-64(2.0) by default; any
    registered model, e.g. :data:`~.control_table.XM430_W350`);
    ``clock`` (seconds, ``time.monotonic`` by default); ``initial_position`` (shaft angle at
    power-on, pulses; the turn count at power-on is this angle's turn, so Present Position
    starts within one turn); ``position_limits`` (hard stops ``(low, high)`` in shaft pulses, or
    ``None``); ``firmware`` (Firmware Version reported; default the table's); ``no_load_rpm``
    (speed cap, rpm; default the model's no-load speed);
    ``lag_s`` (time constant of the position loop, s); ``stall_current`` (Present Current raw
    units per pulse of following error); ``fast_read`` (accept Fast Sync/Bulk Read; defaults to
    the table's ``fast_read``).

    Examples
    --------
    >>> from planar2t.dynamixel import XM430_W350, VirtualServo
    >>> vs = VirtualServo(3, table=XM430_W350, initial_position=1000)
    >>> vs.get("model_number"), vs.present_position, vs.get("operating_mode")
    (1020, 1000, 3)
    """

    def __init__(self, servo_id: int = 1, *, table: ControlTable = MX64_2,
                 clock: Callable[[], float] = time.monotonic, initial_position: float = 0.0,
                 position_limits: tuple[float, float] | None = None,
                 firmware: int | None = None, no_load_rpm: float | None = None,
                 lag_s: float = 0.005, stall_current: float = 4.0,
                 fast_read: bool | None = None) -> None:
        if not 0 <= servo_id <= 252:
            raise ValueError(f"servo_id must be in 0..252, got {servo_id}")
        if position_limits is not None and not position_limits[0] < position_limits[1]:
            raise ValueError(f"position_limits must be (low, high) with low < high, "
                             f"got {position_limits}")
        if not math.isfinite(initial_position):
            raise ValueError(f"initial_position must be finite, got {initial_position}")
        self.table = table
        self.clock = clock
        self.firmware = firmware if firmware is not None else (
            table["firmware_version"].default or 0)
        self.no_load_rpm = no_load_rpm if no_load_rpm is not None else table.no_load_rpm
        self.lag_s = lag_s
        self.stall_current = stall_current
        self.fast_read = table.fast_read if fast_read is None else fast_read
        self.position_limits = position_limits
        self.mem = table.defaults()
        self._eeprom_defaults = bytes(self.mem[:64])
        self.mem[7] = servo_id
        self.mem[6] = self.firmware
        self.shaft = float(initial_position)
        if position_limits is not None:
            self.shaft = min(max(self.shaft, position_limits[0]), position_limits[1])
        #: Every Goal Position received, in order (see :class:`GoalRecord`); if
        #: :attr:`goal_log_max` is set, only that many of the newest are kept.
        self.goal_log: list[GoalRecord] = []
        self.goal_log_max: int | None = None
        #: Number of reboots (power-on counts as none).
        self.reboots = 0
        #: Every Bus Watchdog trip, in order (see :class:`WatchdogTrip`).
        self.watchdog_trips: list[WatchdogTrip] = []
        #: The Bus Watchdog's unit on this servo's clock (20 ms). Under a clock that runs faster
        #: than real time it is widened by the same factor, so that it counts host time: a host
        #: that stalls, stalls in real time.
        self.watchdog_unit_s = WATCHDOG_UNIT_S
        self._power_on()

    # ----------------------------------------------------------------- memory helpers
    def _f(self, name: str) -> Field:
        return self.table[name]

    def get(self, name: str) -> int:
        """Raw value of a field as stored (present values are refreshed by :meth:`update`)."""
        f = self._f(name)
        return f.decode(bytes(self.mem[f.address:f.address + f.size]))

    def _set(self, name: str, value: int) -> None:
        f = self._f(name)
        bits = 8 * f.size
        if f.signed:  # saturate present values into the item's range instead of overflowing
            value = max(-(1 << (bits - 1)), min((1 << (bits - 1)) - 1, value))
        else:
            value = max(0, min((1 << bits) - 1, value))
        self.mem[f.address:f.address + f.size] = f.encode(value)

    @property
    def servo_id(self) -> int:
        """Current ID (7); it changes when ID is written."""
        return self.mem[7]

    @property
    def baud(self) -> int:
        """Bits per second selected by Baud Rate (8)."""
        return BAUD_RATES.get(self.mem[8], 57600)

    @property
    def return_delay_s(self) -> float:
        """Return Delay Time (9) in seconds (2 µs per unit)."""
        return self.mem[9] * 2e-6

    @property
    def status_return_level(self) -> int:
        """Status Return Level (68): 0 ping only, 1 ping and read, 2 everything."""
        return self.mem[68]

    @property
    def torque(self) -> bool:
        """Torque Enable (64)."""
        return bool(self.mem[64])

    @property
    def hardware_error(self) -> int:
        """Hardware Error Status (70); non-zero sets the Alert bit of every reply."""
        return self.mem[70]

    @property
    def present_position(self) -> int:
        """Present Position (132) in pulses after an update."""
        self.update()
        return self.get("present_position")

    # ----------------------------------------------------------------- power and reboot
    def _power_on(self) -> None:
        eeprom = bytes(self.mem[:64])
        self.mem[:] = self.table.defaults()
        self.mem[:64] = eeprom
        self._boot_time = self.clock()
        self._last = self._boot_time
        self._heard = self._boot_time
        # The multi-turn count is volatile: Present Position restarts within one turn.
        self._turn_offset = math.floor(self.shaft / PULSES_PER_REV) * PULSES_PER_REV
        self._traj = self.shaft
        self._traj_vel = 0.0
        self._vel = 0.0
        self._registered: tuple[int, bytes] | None = None
        self._refresh()
        self._set("goal_position", self._shaft_to_present(self.shaft))

    def reboot(self) -> None:
        """Reboot: RAM back to defaults, hardware error cleared, turn count lost, torque off."""
        self.update()
        self.reboots += 1
        self._power_on()

    def factory_reset(self, option: int) -> None:
        """Factory Reset then reboot; 0xFF resets all, 0x01 keeps ID, 0x02 keeps ID and baud."""
        keep_id, keep_baud = self.mem[7], self.mem[8]
        self.mem[:64] = self._eeprom_defaults
        self.mem[6] = self.firmware
        if option in (0x01, 0x02):
            self.mem[7] = keep_id
        if option == 0x02:
            self.mem[8] = keep_baud
        self.reboot()

    def trip(self, bits: int = OVERLOAD) -> None:
        """Latch a hardware error (e.g. overload); torque goes off if Shutdown (63) says so."""
        self.update()
        self.mem[70] |= bits
        if self.mem[63] & bits:
            self.mem[64] = 0
            self._traj, self._traj_vel = self.shaft, 0.0

    # ----------------------------------------------------------------- position frames
    def _shaft_to_present(self, shaft: float) -> int:
        homing: int = _I32.unpack_from(self.mem, 20)[0]
        return round(shaft) - self._turn_offset + homing

    def _goal_to_shaft(self, goal: int) -> float:
        return float(goal - _I32.unpack_from(self.mem, 20)[0] + self._turn_offset)

    def _reset_turns(self) -> None:
        self._turn_offset = math.floor(self.shaft / PULSES_PER_REV) * PULSES_PER_REV

    # ----------------------------------------------------------------- motion model
    def _speed_cap(self) -> float:
        """Highest trajectory speed in pulses/s: Profile Velocity, Velocity Limit, no-load."""
        per_unit = 0.229 / 60.0 * PULSES_PER_REV
        cap = self.no_load_rpm / 60.0 * PULSES_PER_REV
        limit = self.get("velocity_limit")
        if limit:
            cap = min(cap, limit * per_unit)
        profile = self.get("profile_velocity")
        if profile:
            cap = min(cap, profile * per_unit)
        return cap

    def _accel_cap(self) -> float:
        """Trajectory acceleration in pulses/s² (inf when Profile Acceleration is 0)."""
        profile = self.get("profile_acceleration")
        return profile * 214.577 / 3600.0 * PULSES_PER_REV if profile else math.inf

    def update(self) -> None:
        """Advance the motion model to ``clock()`` and refresh the present values."""
        self._advance()
        self._refresh()

    @property
    def watchdog_tripped(self) -> bool:
        """Whether Bus Watchdog has tripped (it reads −1 until 0 is written)."""
        return self.mem[98] == _WATCHDOG_TRIPPED

    def hear(self) -> None:
        """An instruction packet arrived (for any ID): it restarts the Bus Watchdog interval."""
        self._advance()
        self._heard = self.clock()

    def _advance(self) -> None:
        now = self.clock()
        units = self.mem[98]
        if self.mem[64] and 1 <= units <= 127:
            trip_at = self._heard + units * self.watchdog_unit_s
            if now > trip_at:
                self._move_until(trip_at)  # the old goal applies up to the trip, no further
                self.mem[98] = _WATCHDOG_TRIPPED
                self._traj, self._traj_vel, self._vel = self.shaft, 0.0, 0.0
                self._set("goal_position", self._shaft_to_present(self.shaft))
                self.watchdog_trips.append(WatchdogTrip(trip_at, self._heard, self.shaft))
        self._move_until(now)

    def _move_until(self, now: float) -> None:
        dt = now - self._last
        if dt <= 0:
            return
        self._last = now
        mode = self.mem[11]
        if self.torque and mode in (3, 4, 5):
            n = min(_MAX_SUBSTEPS, max(1, math.ceil(dt / _SUBSTEP_S)))
            h = dt / n
            target = self._goal_to_shaft(self.get("goal_position"))
            vmax, amax = self._speed_cap(), self._accel_cap()
            shaft_cap = self.no_load_rpm / 60.0 * PULSES_PER_REV * h
            follow = 1.0 - math.exp(-h / self.lag_s)
            for _ in range(n):
                self._step_trajectory(target, vmax, amax, h)
                before = self.shaft
                move = (self._traj - self.shaft) * follow
                self.shaft += max(-shaft_cap, min(shaft_cap, move))
                if self.position_limits is not None:
                    self.shaft = min(max(self.shaft, self.position_limits[0]),
                                     self.position_limits[1])
            # Present Velocity is the speed now (the last step), not the mean since last read.
            self._vel = (self.shaft - before) / h
        else:
            self._traj, self._traj_vel = self.shaft, 0.0
            self._vel = 0.0

    def _step_trajectory(self, target: float, vmax: float, amax: float, h: float) -> None:
        err = target - self._traj
        if err == 0.0 and self._traj_vel == 0.0:
            return
        if math.isinf(amax):
            v = math.copysign(min(vmax, abs(err) / h), err)
        else:
            # Fastest speed from which we can still stop at the target: v² = 2·a·|err|.
            v_des = math.copysign(min(vmax, math.sqrt(2.0 * amax * abs(err))), err)
            dv = max(-amax * h, min(amax * h, v_des - self._traj_vel))
            v = self._traj_vel + dv
        if abs(v * h) >= abs(err) and (v == 0 or (v > 0) == (err > 0)):
            self._traj, self._traj_vel = target, 0.0
        else:
            self._traj += v * h
            self._traj_vel = v

    def _refresh(self) -> None:
        """Write the present values (120–143) from the motion state, in one struct pack."""
        mem = self.mem
        rpm_unit = 0.229 / 60.0 * PULSES_PER_REV  # pulses/s per velocity unit
        tick = int((self.clock() - self._boot_time) * 1000) % 32768
        pwm_limit, current_limit = _LIMITS.unpack_from(mem, 36)
        shaft, traj = self.shaft, self._traj
        current = 0
        if mem[64]:
            limit = min(current_limit, abs(_I16.unpack_from(mem, 102)[0]))
            current = round(max(-limit, min(limit, (traj - shaft) * self.stall_current)))
        pwm = round(current / (current_limit or 1) * pwm_limit)
        profiling = self._traj_vel != 0.0
        moving = abs(self._vel) / rpm_unit > _I32.unpack_from(mem, 24)[0] or profiling
        offset = _I32.unpack_from(mem, 20)[0] - self._turn_offset  # homing offset, turn count
        goal_shaft = _I32.unpack_from(mem, 116)[0] - offset
        status = int(abs(goal_shaft - shaft) <= 1.0) | (int(profiling) << 1)
        lo, hi = -0x8000_0000, 0x7FFF_FFFF  # present values saturate, they never wrap
        _PRESENT.pack_into(mem, 120, tick, int(moving), status, _sat(pwm, 16), _sat(current, 16),
                           max(lo, min(hi, round(self._vel / rpm_unit))),
                           max(lo, min(hi, round(shaft) + offset)),
                           max(lo, min(hi, round(self._traj_vel / rpm_unit))),
                           max(lo, min(hi, round(traj) + offset)))

    # ----------------------------------------------------------------- instructions
    def read(self, address: int, length: int) -> tuple[int, bytes]:
        """Execute Read: ``(error, data)``; Access Error and no data outside the table."""
        if address + length > len(self.mem) or length == 0:
            return ACCESS, b""
        self.update()
        return 0, bytes(self.mem[address:address + length])

    def _fields_in(self, address: int, length: int) -> list[Field] | None:
        fields = []
        a = address
        while a < address + length:
            f = self.table.by_address.get(a)
            if f is None:
                return None
            fields.append(f)
            a += f.size
        return fields

    def check_write(self, address: int, data: bytes) -> int:
        """Error number a Write of ``data`` at ``address`` would get (0 if it is accepted)."""
        if address + len(data) > len(self.mem) or not data:
            return ACCESS
        fields = self._fields_in(address, len(data))
        if fields is None:  # starts inside an item or covers an undefined address
            return ACCESS
        if sum(f.size for f in fields) != len(data):  # ends inside an item
            return DATA_LENGTH
        pos = 0
        for f in fields:
            value = f.decode(bytes(data[pos:pos + f.size]))
            pos += f.size
            if f.access is not Access.RW:
                return ACCESS
            if f.area is Area.EEPROM and self.torque:
                return ACCESS
            if f.name == "torque_enable" and value and self.hardware_error & self.mem[63]:
                return RESULT_FAIL  # a latched shutdown keeps torque off until a reboot
            if self.watchdog_tripped and (f.name in _GOAL_ITEMS
                                          or (f.name == "bus_watchdog" and value != 0)):
                return DATA_RANGE  # Goal items are read-only until 0 clears the trip
            if not self._in_range(f, value):
                return DATA_RANGE
            limit_error = self._limit_error(f, value)
            if limit_error:
                return limit_error
        return 0

    def _in_range(self, f: Field, value: int) -> bool:
        if f.name == "goal_position" and self.mem[11] != 4:
            return 0 <= value <= 4095
        return f.in_range(value)

    def _limit_error(self, f: Field, value: int) -> int:
        if f.name == "goal_position" and self.mem[11] == 3:
            lo, hi = self.get("min_position_limit"), self.get("max_position_limit")
            return DATA_LIMIT if not lo <= value <= hi else 0
        limit = _LIMITED_BY.get(f.name)
        if limit is not None and limit in self.table and abs(value) > self.get(limit):
            return DATA_LIMIT
        return 0

    def write(self, address: int, data: bytes) -> int:
        """Execute Write; returns the error number (0 on success). Goal Positions are logged."""
        self._advance()  # the old goal applies up to now
        error = self.check_write(address, data)
        goal = self.table["goal_position"]
        off = goal.address - address
        if 0 <= off and off + goal.size <= len(data):
            value = goal.decode(bytes(data[off:off + goal.size]))
            self.goal_log.append(GoalRecord(self.clock(), value, error == 0))
            if self.goal_log_max is not None and len(self.goal_log) > 2 * self.goal_log_max:
                del self.goal_log[:-self.goal_log_max]  # trim in batches: amortised O(1)
        if error:
            return error
        self._apply(address, bytes(data))
        return 0

    def _apply(self, address: int, data: bytes) -> None:
        old_mode, old_torque = self.mem[11], self.mem[64]
        self.mem[address:address + len(data)] = data
        touched = range(address, address + len(data))
        if 11 in touched and self.mem[11] != old_mode:
            # Changing the mode resets the profile and the goal PWM/current (e-manual).
            for name in ("profile_acceleration", "profile_velocity"):
                self._set(name, 0)
            self._set("goal_pwm", self.get("pwm_limit"))
            if "goal_current" in self.table:  # XL430/XC430 have no current items
                self._set("goal_current", self.get("current_limit"))
            if self.mem[11] == 3:
                self._reset_turns()
        if 64 in touched and self.mem[64] and not old_torque:
            if self.mem[11] == 3:
                self._reset_turns()
            # Torque on holds the present position instead of jumping to a stale goal.
            self._traj, self._traj_vel = self.shaft, 0.0
            self._set("goal_position", self._shaft_to_present(self.shaft))

    def reg_write(self, address: int, data: bytes) -> int:
        """Execute Reg Write: check now, apply on Action."""
        error = self.check_write(address, data)
        if not error:
            self._registered = (address, bytes(data))
            self.mem[69] = 1
        return error

    def action(self) -> int:
        """Execute Action: apply the registered write (Instruction Error if there is none)."""
        if self._registered is None:
            return INSTRUCTION_ERROR
        address, data = self._registered
        self._registered = None
        self.mem[69] = 0
        return self.write(address, data)

    def clear(self, params: bytes) -> int:
        """Execute Clear option 1: reset the multi-turn count, only while stopped."""
        if params != CLEAR_MULTI_TURN:
            return DATA_RANGE
        self.update()
        if self.mem[122]:
            return RESULT_FAIL
        self._reset_turns()
        self._traj = self.shaft
        self._set("goal_position", self._shaft_to_present(self.shaft))
        self._refresh()
        return 0

    def ping_data(self) -> bytes:
        """Ping status parameters: model number (LE) and firmware version."""
        return bytes(self.mem[0:2]) + bytes([self.mem[6]])

    def replies_to(self, instruction: int) -> bool:
        """Whether Status Return Level lets this servo answer ``instruction``."""
        level = self.status_return_level
        if instruction == Instruction.PING:
            return True
        if instruction in (Instruction.READ, Instruction.SYNC_READ, Instruction.BULK_READ,
                           Instruction.FAST_SYNC_READ, Instruction.FAST_BULK_READ):
            return level >= 1
        return level >= 2
