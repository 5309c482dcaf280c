"""Fault injection for the emulator: each fault on a schedule or at random with a seed.

A fault acts on the status packets the emulator sends, counted from 0 in the order they are
produced (one count per servo reply; the combined Fast Read status counts once). ``at`` lists the
counts it fires on; ``probability`` fires it at random, drawn from a ``random.Random(seed)`` so a
run is reproducible.
"""

from __future__ import annotations

import random
from collections.abc import Collection, Iterable
from dataclasses import dataclass, field

FAULT_KINDS = ("drop", "corrupt", "delay", "garbage", "alert", "disconnect")


@dataclass(frozen=True)
class Fault:
    """One fault.

    ``kind``: ``"drop"`` (the reply is not sent), ``"corrupt"`` (one byte of it is changed),
    ``"delay"`` (sent ``delay_s`` seconds late), ``"garbage"`` (random bytes before it),
    ``"alert"`` (the servo latches an overload hardware error before replying), ``"disconnect"``
    (the port goes dead). ``servo_id`` restricts it to one servo's replies. ``garbage``: the
    bytes a ``"garbage"`` fault inserts (random when ``None``).

    Examples
    --------
    >>> from planar2t.dynamixel import Bus, Emulator, Fault, InProcessPort, NoStatusError
    >>> emu = Emulator.with_servos([1], faults=[Fault("drop", at=[0, 1])])
    >>> with Bus(InProcessPort(emu), 57600, retries=0) as bus:
    ...     try:
    ...         bus.ping(1)
    ...     except NoStatusError as e:
    ...         print(e.attempts)
    1
    """

    kind: str
    at: Collection[int] = ()
    probability: float = 0.0
    servo_id: int | None = None
    delay_s: float = 0.05
    garbage: bytes | None = None

    def __post_init__(self) -> None:
        if self.kind not in FAULT_KINDS:
            raise ValueError(f"kind must be one of {FAULT_KINDS}, got {self.kind!r}")
        if not 0.0 <= self.probability <= 1.0:
            raise ValueError(f"probability must be in 0..1, got {self.probability}")
        if self.delay_s < 0:
            raise ValueError(f"delay_s must be >= 0, got {self.delay_s}")


@dataclass
class FaultInjector:
    """Decides, reply by reply, which faults fire; keeps a log of what it did.

    Examples
    --------
    >>> from planar2t.dynamixel import Fault, FaultInjector
    >>> faults = FaultInjector([Fault("corrupt", at=[1])])
    >>> [[f.kind for f in faults.decide(1)] for _ in range(3)]  # replies 0, 1, 2
    [[], ['corrupt'], []]
    """

    faults: list[Fault] = field(default_factory=list)
    seed: int = 0
    #: ``(reply count, servo id, kind)`` of every fault that fired.
    log: list[tuple[int, int, str]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._rng = random.Random(self.seed)
        self.count = 0

    def add(self, *faults: Fault) -> None:
        """Adds faults to those that may fire."""
        self.faults.extend(faults)

    def decide(self, servo_id: int) -> list[Fault]:
        """Faults that fire on the next reply (from ``servo_id``); advances the count."""
        n = self.count
        self.count += 1
        fired = []
        for f in self.faults:
            if f.servo_id is not None and f.servo_id != servo_id:
                continue
            # Draw for every random fault every time so the sequence does not depend on `at`.
            hit = f.probability > 0 and self._rng.random() < f.probability
            if n in f.at or hit:
                fired.append(f)
                self.log.append((n, servo_id, f.kind))
        return fired

    def corrupt(self, data: bytes) -> bytes:
        """``data`` with one byte changed (never to its own value)."""
        i = self._rng.randrange(len(data))
        out = bytearray(data)
        out[i] ^= self._rng.randrange(1, 256)
        return bytes(out)

    def garbage(self) -> bytes:
        """1–24 random bytes, sometimes with a false header in them."""
        junk = bytes(self._rng.randrange(256) for _ in range(self._rng.randrange(1, 25)))
        if self._rng.random() < 0.5:
            junk = junk[: len(junk) // 2] + b"\xff\xff\xfd\x00" + junk[len(junk) // 2:]
        return junk


def as_injector(faults: FaultInjector | Iterable[Fault] | None, seed: int = 0) -> FaultInjector:
    """A :class:`FaultInjector` from an injector, a list of faults, or ``None``."""
    if isinstance(faults, FaultInjector):
        return faults
    return FaultInjector(list(faults or ()), seed=seed)
