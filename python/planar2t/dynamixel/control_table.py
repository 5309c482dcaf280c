"""Control tables as data: a :class:`Field` per item, a table per model, a registry by model.

MX-64(2.0) (model number 311) and the X series XM430-W350 (1020), XL430-W250 (1060),
XM540-W270 (1120) and XC430-W150 (1070) share one layout (:func:`_protocol2_table`) and differ in
their defaults, current units and whether they sense current; each follows the ROBOTIS
e-manual. Another model is one more :class:`ControlTable` passed to :func:`register`.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any


class Access(enum.Enum):
    """Who may touch an item over the bus.

    Examples
    --------
    >>> from planar2t.dynamixel import MX64_2, Access
    >>> MX64_2["present_position"].access is Access.R
    True
    """

    R = "R"
    RW = "RW"


class Area(enum.Enum):
    """EEPROM items survive power-off and are writable only while Torque Enable is 0.

    Examples
    --------
    >>> from planar2t.dynamixel import MX64_2, Area
    >>> MX64_2["operating_mode"].area, MX64_2["goal_position"].area
    (<Area.EEPROM: 'EEPROM'>, <Area.RAM: 'RAM'>)
    """

    EEPROM = "EEPROM"
    RAM = "RAM"


@dataclass(frozen=True)
class Field:
    """One control-table item.

    ``scale`` converts raw to physical: physical = raw × scale, in ``unit``. ``low``/``high`` are
    the raw range the servo accepts on write (``None`` where the limit is another item's value).

    Examples
    --------
    >>> from planar2t.dynamixel import MX64_2
    >>> f = MX64_2["goal_position"]
    >>> f.address, f.size, f.signed, f.unit, f.scale * 4096  # 4096 pulses per revolution
    (116, 4, True, 'rev', 1.0)
    """

    name: str
    address: int
    size: int
    access: Access
    area: Area
    default: int | None = None
    signed: bool = False
    low: int | None = None
    high: int | None = None
    unit: str = ""
    scale: float = 1.0

    def decode(self, data: bytes) -> int:
        """Raw integer from little-endian bytes (two's complement when ``signed``)."""
        if len(data) != self.size:
            raise ValueError(f"{self.name} needs {self.size} bytes, got {len(data)}")
        return int.from_bytes(data, "little", signed=self.signed)

    def encode(self, value: int) -> bytes:
        """Little-endian bytes of a raw integer; ``ValueError`` if it does not fit the item."""
        if not isinstance(value, int) or isinstance(value, bool):
            raise TypeError(f"{self.name} value must be an int, got {value!r}")
        bits = 8 * self.size
        if self.signed:
            lo, hi = -(1 << (bits - 1)), (1 << (bits - 1)) - 1
        else:
            lo, hi = 0, (1 << bits) - 1
        if not lo <= value <= hi:
            raise ValueError(f"{self.name} value must be in {lo}..{hi}, got {value}")
        return value.to_bytes(self.size, "little", signed=self.signed)

    def in_range(self, value: int) -> bool:
        """Whether ``value`` is inside the item's own range (what the servo checks on write)."""
        return (self.low is None or value >= self.low) and (self.high is None or value <= self.high)

    def to_physical(self, raw: int) -> float:
        """Physical value in ``unit`` (raw × scale)."""
        return raw * self.scale

    def from_physical(self, value: float) -> int:
        """Nearest raw value of a physical value in ``unit``."""
        if not math.isfinite(value):
            raise ValueError(f"{self.name} value must be finite, got {value}")
        return round(value / self.scale)


@dataclass(frozen=True)
class ControlTable:
    """All fields of one model, looked up by name.

    Parameters
    ----------
    model_number : int
        As reported by Ping (311 = MX-64(2.0)).
    model_name : str
        The model's name.
    fields : mapping of str to Field
        The items by name.
    fast_read : bool, optional
        Whether the model answers Fast Sync/Bulk Read.
    no_load_rpm : float, optional
        The motor's no-load speed (rpm).

    Examples
    --------
    >>> from planar2t.dynamixel import table_for
    >>> t = table_for(311)
    >>> t.model_name, t["goal_position"].address, t["goal_position"].size
    ('MX-64(2.0)', 116, 4)
    """

    model_number: int
    model_name: str
    fields: Mapping[str, Field]
    #: Whether the firmware implements Fast Sync/Bulk Read (0x8A/0x9A).
    fast_read: bool = False
    #: Output-shaft speed without load at the recommended voltage (rpm, datasheet); the
    #: emulator's speed cap.
    no_load_rpm: float = 63.0
    by_address: Mapping[int, Field] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "by_address", {f.address: f for f in self.fields.values()})

    def __getitem__(self, name: str) -> Field:
        try:
            return self.fields[name]
        except KeyError:
            raise KeyError(f"{self.model_name} has no field {name!r}") from None

    def __contains__(self, name: object) -> bool:
        return name in self.fields

    @property
    def size(self) -> int:
        """One past the highest address of the table."""
        return max(f.address + f.size for f in self.fields.values())

    def defaults(self) -> bytearray:
        """Memory image at power-on (0 where a default is unknown)."""
        mem = bytearray(self.size)
        for f in self.fields.values():
            if f.default is not None:
                mem[f.address:f.address + f.size] = f.encode(f.default)
        return mem


def _table(entries: Iterable[tuple[Any, ...]], area: Area) -> dict[str, Field]:
    out = {}
    for name, address, size, access, default, signed, low, high, unit, scale in entries:
        out[name] = Field(name, address, size, Access(access), area, default, signed, low, high,
                          unit, scale)
    return out


_PULSE_REV = 1.0 / 4096.0  # rev per pulse
_RPM = 0.229
_RPM2 = 214.577
_PWM = 100.0 / 885.0


def _protocol2_table(model_number: int, model_name: str, *, current_ma: float | None,
                     current_limit: int, velocity_limit: int, no_load_rpm: float,
                     position_p_gain: int, velocity_i_gain: int = 1920,
                     position_d_gain: int = 0, temperature_limit: int = 80,
                     voltage_limits: tuple[int, int] = (95, 160), moving_threshold: int = 10,
                     acceleration_limit: bool = False, external_ports: bool = False,
                     firmware: int = 46,
                     fast_read: bool = True) -> ControlTable:
    """The MX(2.0)/X-series layout (Torque Enable 64, Goal Position 116, Present Position 132)
    with one model's defaults.

    ``current_ma``: unit of the current items in mA, or ``None`` for models without current
    sensing (XL430, XC430: no Current Limit (38) or Goal Current (102), and 126 is Present Load
    in 0.1 %). ``acceleration_limit``: whether the model has Acceleration Limit (40) (MX(2.0)).
    ``external_ports``: External Port Mode 1–3 (56–58) and Data 1–3 (152–157) (X540).
    """
    v_lo, v_hi = voltage_limits
    eeprom: list[tuple[Any, ...]] = [
        ("model_number", 0, 2, "R", model_number, False, None, None, "", 1.0),
        ("model_information", 2, 4, "R", 0, False, None, None, "", 1.0),
        ("firmware_version", 6, 1, "R", firmware, False, None, None, "", 1.0),
        ("id", 7, 1, "RW", 1, False, 0, 252, "", 1.0),
        ("baud_rate", 8, 1, "RW", 1, False, 0, 7, "", 1.0),
        ("return_delay_time", 9, 1, "RW", 250, False, 0, 254, "us", 2.0),
        ("drive_mode", 10, 1, "RW", 0, False, 0, 5, "", 1.0),
        ("operating_mode", 11, 1, "RW", 3, False, 0, 16, "", 1.0),
        ("secondary_id", 12, 1, "RW", 255, False, 0, 255, "", 1.0),
        ("protocol_type", 13, 1, "RW", 2, False, 1, 2, "", 1.0),
        ("homing_offset", 20, 4, "RW", 0, True, -1044479, 1044479, "rev", _PULSE_REV),
        ("moving_threshold", 24, 4, "RW", moving_threshold, False, 0, 1023, "rpm", _RPM),
        ("temperature_limit", 31, 1, "RW", temperature_limit, False, 0, 100, "degC", 1.0),
        ("max_voltage_limit", 32, 2, "RW", v_hi, False, v_lo, v_hi, "V", 0.1),
        ("min_voltage_limit", 34, 2, "RW", v_lo, False, v_lo, v_hi, "V", 0.1),
        ("pwm_limit", 36, 2, "RW", 885, False, 0, 885, "%", _PWM),
        ("velocity_limit", 44, 4, "RW", velocity_limit, False, 0, 1023, "rpm", _RPM),
        ("max_position_limit", 48, 4, "RW", 4095, False, 0, 4095, "rev", _PULSE_REV),
        ("min_position_limit", 52, 4, "RW", 0, False, 0, 4095, "rev", _PULSE_REV),
        ("shutdown", 63, 1, "RW", 0x34, False, 0, 255, "", 1.0),
    ]
    ram: list[tuple[Any, ...]] = [
        ("torque_enable", 64, 1, "RW", 0, False, 0, 1, "", 1.0),
        ("led", 65, 1, "RW", 0, False, 0, 1, "", 1.0),
        ("status_return_level", 68, 1, "RW", 2, False, 0, 2, "", 1.0),
        ("registered_instruction", 69, 1, "R", 0, False, None, None, "", 1.0),
        ("hardware_error_status", 70, 1, "R", 0, False, None, None, "", 1.0),
        ("velocity_i_gain", 76, 2, "RW", velocity_i_gain, False, 0, 16383, "", 1.0 / 65536),
        ("velocity_p_gain", 78, 2, "RW", 100, False, 0, 16383, "", 1.0 / 128),
        ("position_d_gain", 80, 2, "RW", position_d_gain, False, 0, 16383, "", 1.0 / 16),
        ("position_i_gain", 82, 2, "RW", 0, False, 0, 16383, "", 1.0 / 65536),
        ("position_p_gain", 84, 2, "RW", position_p_gain, False, 0, 16383, "", 1.0 / 128),
        ("feedforward_2nd_gain", 88, 2, "RW", 0, False, 0, 16383, "", 0.25),
        ("feedforward_1st_gain", 90, 2, "RW", 0, False, 0, 16383, "", 0.25),
        # 1–127 × 20 ms arms it, 0 disarms and clears a trip; reads −1 once tripped.
        ("bus_watchdog", 98, 1, "RW", 0, True, 0, 127, "ms", 20.0),
        ("goal_pwm", 100, 2, "RW", 885, True, -885, 885, "%", _PWM),
        ("goal_velocity", 104, 4, "RW", 0, True, -1023, 1023, "rpm", _RPM),
        ("profile_acceleration", 108, 4, "RW", 0, False, 0, 32767, "rev/min^2", _RPM2),
        ("profile_velocity", 112, 4, "RW", 0, False, 0, 32767, "rpm", _RPM),
        ("goal_position", 116, 4, "RW", 0, True, -1048575, 1048575, "rev", _PULSE_REV),
        ("realtime_tick", 120, 2, "R", 0, False, None, None, "ms", 1.0),
        ("moving", 122, 1, "R", 0, False, None, None, "", 1.0),
        ("moving_status", 123, 1, "R", 0, False, None, None, "", 1.0),
        ("present_pwm", 124, 2, "R", 0, True, None, None, "%", _PWM),
        ("present_velocity", 128, 4, "R", 0, True, None, None, "rpm", _RPM),
        ("present_position", 132, 4, "R", 0, True, None, None, "rev", _PULSE_REV),
        ("velocity_trajectory", 136, 4, "R", 0, True, None, None, "rpm", _RPM),
        ("position_trajectory", 140, 4, "R", 0, True, None, None, "rev", _PULSE_REV),
        ("present_input_voltage", 144, 2, "R", 120, False, None, None, "V", 0.1),
        ("present_temperature", 146, 1, "R", 30, False, None, None, "degC", 1.0),
    ]
    if current_ma is None:
        ram.append(("present_load", 126, 2, "R", 0, True, None, None, "%", 0.1))
    else:
        eeprom.append(("current_limit", 38, 2, "RW", current_limit, False, 0, current_limit,
                       "mA", current_ma))
        ram += [("goal_current", 102, 2, "RW", current_limit, True, -current_limit,
                 current_limit, "mA", current_ma),
                ("present_current", 126, 2, "R", 0, True, None, None, "mA", current_ma)]
    if acceleration_limit:
        eeprom.append(("acceleration_limit", 40, 4, "RW", 32767, False, 0, 32767, "rev/min^2",
                       _RPM2))
    if external_ports:
        for n in (1, 2, 3):
            eeprom.append((f"external_port_mode_{n}", 55 + n, 1, "RW", 3, False, 0, 3, "", 1.0))
            ram.append((f"external_port_data_{n}", 150 + 2 * n, 2, "RW", 0, False, 0, 4095, "",
                        1.0))
    # Indirect Address n points at Indirect Data n by default, so Indirect Data is plain RAM
    # until someone remaps it (the robot keeps its homing token there: a reboot clears it).
    for first, addr_base, data_base in ((1, 168, 224), (29, 578, 634)):
        for n in range(first, first + 28):
            k = n - first
            ram.append((f"indirect_address_{n}", addr_base + 2 * k, 2, "RW", data_base + k,
                        False, 64, 661, "", 1.0))
            ram.append((f"indirect_data_{n}", data_base + k, 1, "RW", 0, False, 0, 255, "", 1.0))
    return ControlTable(model_number, model_name,
                        {**_table(eeprom, Area.EEPROM), **_table(ram, Area.RAM)},
                        fast_read=fast_read, no_load_rpm=no_load_rpm)


# Defaults from the ROBOTIS e-manual pages of each model (ROBOTIS-GIT/emanual, docs/en/dxl/);
# no-load speeds at 12 V (XL430-W250: at 11.1 V, its rated voltage).
MX64_2 = _protocol2_table(311, "MX-64(2.0)", current_ma=3.36, current_limit=1941,
                          velocity_limit=435, no_load_rpm=63.0, position_p_gain=850,
                          acceleration_limit=True, firmware=42, fast_read=False)
XM430_W350 = _protocol2_table(1020, "XM430-W350", current_ma=2.69, current_limit=1193,
                              velocity_limit=350, no_load_rpm=46.0, position_p_gain=800)
XL430_W250 = _protocol2_table(1060, "XL430-W250", current_ma=None, current_limit=0,
                              velocity_limit=265, no_load_rpm=57.0, position_p_gain=640,
                              velocity_i_gain=1000, position_d_gain=4000, temperature_limit=72,
                              voltage_limits=(60, 140))
XM540_W270 = _protocol2_table(1120, "XM540-W270", current_ma=2.69, current_limit=2047,
                              velocity_limit=128, no_load_rpm=30.0, position_p_gain=800,
                              external_ports=True)
XC430_W150 = _protocol2_table(1070, "XC430-W150", current_ma=None, current_limit=0,
                              velocity_limit=460, no_load_rpm=106.0, position_p_gain=460,
                              voltage_limits=(60, 160), moving_threshold=20)

#: Baud Rate (8) value → bits per second (MX(2.0) and X series).
BAUD_RATES = {0: 9600, 1: 57600, 2: 115200, 3: 1_000_000, 4: 2_000_000, 5: 3_000_000,
              6: 4_000_000, 7: 4_500_000}
#: Encoder pulses per output-shaft revolution (the unit of the position items).
PULSES_PER_REV = 4096

#: Operating Mode (11) values.
OPERATING_MODES = {0: "current", 1: "velocity", 3: "position", 4: "extended position",
                   5: "current-based position", 16: "PWM"}

_REGISTRY: dict[int, ControlTable] = {
    t.model_number: t for t in (MX64_2, XM430_W350, XL430_W250, XM540_W270, XC430_W150)}


def register(table: ControlTable) -> None:
    """Add (or replace) the table of a model number.

    Parameters
    ----------
    table : ControlTable
        The table; its ``model_number`` is the key.

    Returns
    -------
    None
        :func:`table_for` returns the table from now on.

    Examples
    --------
    Registering a table again replaces it (here with itself, so that nothing changes):

    >>> from planar2t.dynamixel import MX64_2, register, table_for
    >>> register(MX64_2)
    >>> table_for(311) is MX64_2
    True
    """
    _REGISTRY[table.model_number] = table


def table_for(model_number: int) -> ControlTable:
    """The control table of a model number (as reported by Ping).

    Parameters
    ----------
    model_number : int
        E.g. 311 for the MX-64(2.0).

    Returns
    -------
    ControlTable
        The registered table.

    Raises
    ------
    KeyError
        An unknown model number; the message lists the known ones.

    Examples
    --------
    >>> from planar2t.dynamixel import table_for
    >>> table_for(1020).model_name
    'XM430-W350'
    """
    try:
        return _REGISTRY[model_number]
    except KeyError:
        known = ", ".join(f"{k} ({t.model_name})" for k, t in sorted(_REGISTRY.items()))
        raise KeyError(f"no control table for model number {model_number}; known: {known}"
                       ) from None


def known_models() -> dict[int, str]:
    """Model number → model name of every registered table.

    Returns
    -------
    dict of int to str
        One entry per table :func:`register` has added (the built-in ones included).

    Examples
    --------
    >>> from planar2t.dynamixel import known_models
    >>> known_models()[311], known_models()[1020]
    ('MX-64(2.0)', 'XM430-W350')
    """
    return {k: t.model_name for k, t in _REGISTRY.items()}
