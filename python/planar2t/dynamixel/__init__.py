"""Dynamixel Protocol 2.0 driver over pyserial, and a servo emulator.

Self-contained: imports nothing else of planar2t. Layers, bottom up:

* :mod:`.protocol` pure bytes: CRC, stuffing, packet builders, status parsers;
  :mod:`.stream` finds frames in a received byte stream (:mod:`.crc_linear` its CRC algebra);
* :mod:`.control_table` control tables as data (MX-64(2.0), X series; registry by model number);
* :mod:`.bus` :class:`Bus`, transactions over a pyserial port; :mod:`.servo` :class:`Servo`;
* :mod:`.virtual_servo`, :mod:`.faults`, :mod:`.emulator` the emulator (loaded on first use,
  so that ``python -m planar2t.dynamixel.emulator`` runs it cleanly).
"""

from __future__ import annotations

import sys
from typing import Any

from .bus import Bus, GroupRead, LatencyWarning, PingInfo
from .control_table import (
    BAUD_RATES,
    MX64_2,
    OPERATING_MODES,
    PULSES_PER_REV,
    XC430_W150,
    XL430_W250,
    XM430_W350,
    XM540_W270,
    Access,
    Area,
    ControlTable,
    Field,
    known_models,
    register,
    table_for,
)
from .errors import (
    CRCError,
    DynamixelError,
    HardwareAlert,
    NoStatusError,
    PortError,
    StatusError,
    decode_hardware_error,
    error_name,
)
from .protocol import BROADCAST_ID, Instruction, Packet, Status, crc16
from .servo import Servo
from .stream import StreamParser

_LAZY = {
    "Emulator": "emulator", "InProcessPort": "emulator", "PtyServer": "emulator",
    "ManualClock": "emulator", "VirtualServo": "virtual_servo", "GoalRecord": "virtual_servo",
    "Fault": "faults", "FaultInjector": "faults",
}

__all__ = [
    "BAUD_RATES",
    "BROADCAST_ID",
    "MX64_2",
    "OPERATING_MODES",
    "PULSES_PER_REV",
    "Access",
    "Area",
    "Bus",
    "CRCError",
    "ControlTable",
    "DynamixelError",
    "Emulator",
    "Fault",
    "FaultInjector",
    "Field",
    "GoalRecord",
    "GroupRead",
    "HardwareAlert",
    "InProcessPort",
    "Instruction",
    "LatencyWarning",
    "ManualClock",
    "NoStatusError",
    "Packet",
    "PingInfo",
    "PortError",
    "PtyServer",
    "Servo",
    "Status",
    "StatusError",
    "StreamParser",
    "VirtualServo",
    "XC430_W150",
    "XL430_W250",
    "XM430_W350",
    "XM540_W270",
    "crc16",
    "decode_hardware_error",
    "error_name",
    "known_models",
    "register",
    "table_for",
]

# pdoc documents the members it finds in the module's namespace, never through __getattr__, so a
# documentation build loads the lazy names up front (the emulator runs nothing on import).
if "pdoc" in sys.modules:
    from .emulator import Emulator, InProcessPort, ManualClock, PtyServer  # noqa: F401
    from .faults import Fault, FaultInjector  # noqa: F401
    from .virtual_servo import GoalRecord, VirtualServo  # noqa: F401


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
