"""Trajectories and the joint-space PID of Sec. V (eqs. 40–43). Units: mm, s.

A :class:`Trajectory` is the platform path sampled on the run's schedule; its joint-space image
comes from :func:`planar2t.ik_batch`. The paper's path is :func:`paper_circle`:
X = [110 + sin t, 90 + (cos t − 1)] mm in the model frame, t over 2π s in 73 steps of π/36 s.

How the controller output enters (the paper does not say): u has units of mm and is a
correction of the position goal. At step k (t_k = k·dt) the sliders are measured (y_k), the error
is e_k = q_d(t_k) − y_k (eq. 41), and the goal sent is q_d(t_{k+1}) + u_k: the path point where
the slider should be at the next sample, plus the correction. With no controller u = 0.

Discrete PID (eq. 42), sample time dt = the step (π/36 s for the paper's path)::

    I_k = clamp(I_{k−1} + e_k·dt, ±u_max / K_I)              (integral clamp: anti-windup)
    D_k = q̇_d(t_k) − (y_k − y_{k−1}) / dt                   (derivative on the measurement)
    u_k = clamp(K_P·e_k + K_I·I_k + K_D·D_k, ±u_max)         (clamp of the total correction)

The derivative acts on the measured position: a jump in the reference never kicks it; the
reference's own rate q̇_d is the path's (a central difference of the joint trajectory), so on a
smooth path D_k = ė. At k = 0 there is no previous measurement and D_0 = 0.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np
import numpy.typing as npt

from ._core import Design
from .kinematics import ik_batch, reason_names
from .results import Result

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Trajectory(Result):
    """A platform path on a schedule: N points at equally spaced times.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Sample times (s), N >= 2, increasing in equal steps; stored shifted to start at 0.
    xy : ndarray, shape (N, 2)
        Platform points x_P, y_P (mm) in the model frame, one per time.
    name : str, optional
        Labels logs and figures.

    Raises
    ------
    ValueError
        Wrong shapes, non-finite values, or times that do not increase in equal steps.

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t import Trajectory
    >>> line = Trajectory(np.array([1.0, 1.5, 2.0]), [[100, 90], [105, 90], [110, 90]], "line")
    >>> line.t, line.dt, line.steps
    (array([0. , 0.5, 1. ]), 0.5, 3)
    """

    t: FloatArray
    xy: FloatArray
    name: str = "path"

    def __post_init__(self) -> None:
        t = np.ascontiguousarray(self.t, dtype=np.float64)
        xy = np.ascontiguousarray(self.xy, dtype=np.float64)
        if t.ndim != 1 or t.size < 2 or xy.shape != (t.size, 2):
            raise ValueError(f"t must be (N,) with N >= 2 and xy (N, 2); got {t.shape}, {xy.shape}")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(xy))):
            raise ValueError("t and xy must be finite")
        steps = np.diff(t)
        if not np.all(steps > 0) or not np.allclose(steps, steps[0], rtol=1e-6, atol=1e-9):
            raise ValueError("t must increase in equal steps (the run's schedule)")
        object.__setattr__(self, "t", t - t[0])
        object.__setattr__(self, "xy", xy)

    @property
    def dt(self) -> float:
        """The step (s)."""
        return float(self.t[1] - self.t[0])

    @property
    def steps(self) -> int:
        """The number of samples N."""
        return int(self.t.size)

    @classmethod
    def from_function(cls, f: Callable[[FloatArray], tuple[FloatArray, FloatArray]],
                      duration: float, steps: int, name: str = "path") -> Trajectory:
        """Samples ``f(t) -> (x, y)`` (arrays, mm) at ``steps`` times from 0 to ``duration`` s."""
        if steps < 2 or not duration > 0:
            raise ValueError(f"need steps >= 2 and duration > 0, got {steps}, {duration}")
        t = np.linspace(0.0, duration, steps)
        x, y = f(t)
        return cls(t, np.column_stack([np.broadcast_to(x, t.shape), np.broadcast_to(y, t.shape)]),
                   name)

    @classmethod
    def from_csv(cls, path: str | Path) -> Trajectory:
        """Reads rows ``t, x, y`` (s, mm, mm); a header row and ``#`` comments are skipped."""
        rows = []
        with open(path, newline="", encoding="utf-8") as fh:
            for row in csv.reader(fh):
                if not row or row[0].lstrip().startswith("#"):
                    continue
                try:
                    rows.append([float(v) for v in row[:3]])
                except ValueError:
                    if rows:
                        raise ValueError(f"{path}: not a number in row {row}") from None
        if len(rows) < 2 or any(len(r) != 3 for r in rows):
            raise ValueError(f"{path}: need at least two rows of t, x, y")
        a = np.array(rows)
        return cls(a[:, 0], a[:, 1:], Path(path).stem)

    def to_csv(self, path: str | Path) -> None:
        """Writes rows ``t, x, y`` (s, mm, mm) under a header; :meth:`from_csv` reads them back."""
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(["t", "x", "y"])
            for t, (x, y) in zip(self.t, self.xy):
                w.writerow([repr(float(t)), repr(float(x)), repr(float(y))])


def paper_circle() -> Trajectory:
    """The circle of Sec. V in the model frame.

    X(t) = [110 + sin t, 90 + (cos t − 1)] mm, a circle of radius 1 mm through (110, 90), at
    t = k·π/36 s for k = 0..72 (73 steps over 2π s): eq. 40 minus the frame offsets (ERRATA
    reading 9).

    Returns
    -------
    Trajectory
        ``t`` (73,) s and ``xy`` (73, 2) mm, named ``"circle"``.

    Examples
    --------
    >>> import planar2t as p2t
    >>> c = p2t.paper_circle()
    >>> c.steps, round(c.dt, 6), c.xy[18].round(6).tolist()
    (73, 0.087266, [111.0, 89.0])
    """
    t = np.arange(73, dtype=np.float64) * (math.pi / 36.0)
    xy = np.column_stack([110.0 + np.sin(t), 90.0 + (np.cos(t) - 1.0)])
    return Trajectory(t.astype(np.float64), xy.astype(np.float64), "circle")


@dataclass(frozen=True)
class JointPath(Result):
    """The joint-space image of a trajectory: ``q`` (N, 2) x_A5, x_B5 mm and its rate ``q_dot``
    (N, 2) mm/s (central differences, one-sided at the ends)."""

    q: FloatArray
    q_dot: FloatArray


def joint_path(design: Design, trajectory: Trajectory) -> JointPath:
    """IK of every point (all Sec. IV-B constraints); ``ValueError`` naming the first infeasible
    step and its constraints."""
    b = ik_batch(design, trajectory.xy)
    bad = np.flatnonzero(b.reason)
    if bad.size:
        k = int(bad[0])
        x, y = trajectory.xy[k]
        raise ValueError(f"step {k} of {trajectory.name!r}, ({x:.4f}, {y:.4f}) mm, is not reachable: "
                         f"{', '.join(reason_names(int(b.reason[k])))}")
    q = np.column_stack([b.x_A5, b.x_B5])
    return JointPath(q, np.gradient(q, trajectory.dt, axis=0))


@dataclass(frozen=True)
class PIDGains:
    """Gains of one joint's PID (eq. 42), for a correction u in mm from an error e in mm.

    Parameters
    ----------
    kp : float
        Proportional gain K_P (dimensionless).
    ki : float, optional
        Integral gain K_I (1/s).
    kd : float, optional
        Derivative gain K_D (s).

    Examples
    --------
    >>> from planar2t import PAPER_GAINS
    >>> PAPER_GAINS[1]
    PIDGains(kp=9.01, ki=18.34, kd=5.45)
    """

    kp: float
    ki: float = 0.0
    kd: float = 0.0


#: The gains of eq. 43 (motor 1 drives x_A5, motor 2 drives x_B5).
PAPER_GAINS: tuple[PIDGains, PIDGains] = (PIDGains(9.0, 0.0, 4.5), PIDGains(9.01, 18.34, 5.45))


class Controller(Protocol):
    """What the experiment asks of a controller at each step."""

    name: str

    def reset(self) -> None: ...

    def correction(self, e: FloatArray, y: FloatArray, q_dot: FloatArray) -> FloatArray:
        """The position correction u_k (mm, shape (2,)) from the error e_k, the measurement y_k
        and the reference rate q̇_d(t_k)."""
        ...


class OpenLoop:
    """No controller: the IK goals alone (u = 0).

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t import OpenLoop
    >>> OpenLoop().correction(np.array([0.1, -0.1]), np.zeros(2), np.zeros(2))
    array([0., 0.])
    """

    name = "open"

    def reset(self) -> None:
        """Nothing to reset."""

    def correction(self, e: FloatArray, y: FloatArray, q_dot: FloatArray) -> FloatArray:
        """Zero (mm, shape (2,)) whatever the error."""
        return np.zeros(2)


@dataclass
class JointPID:
    """Two joint-space PIDs (eqs. 41–43), one per slider, in the discrete form of the module
    docstring (integral clamp, derivative on the measurement).

    Parameters
    ----------
    dt : float
        Sample time (s), > 0: the trajectory's step.
    gains : tuple of two PIDGains, optional
        For x_A5 (motor 1) and x_B5 (motor 2); the paper's eq. 43 by default.
    u_max : float, optional
        Bound (mm, >= 0) on the total correction and on K_I·I.
    name : str, optional
        Labels logs and figures.

    Raises
    ------
    ValueError
        ``dt`` not > 0 or ``u_max`` negative.

    Examples
    --------
    >>> import numpy as np
    >>> from planar2t import JointPID, PIDGains
    >>> pid = JointPID(dt=0.1, gains=(PIDGains(2.0), PIDGains(2.0)), u_max=1.0)
    >>> pid.correction(np.array([0.1, -0.2]), np.array([60.0, 150.0]), np.zeros(2))
    array([ 0.2, -0.4])
    """

    dt: float
    gains: tuple[PIDGains, PIDGains] = PAPER_GAINS
    u_max: float = 0.05
    name: str = "pid"
    _integral: FloatArray = field(default_factory=lambda: np.zeros(2), repr=False)
    _previous: FloatArray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if not self.dt > 0 or not self.u_max >= 0:
            raise ValueError(f"need dt > 0 and u_max >= 0, got {self.dt}, {self.u_max}")

    def reset(self) -> None:
        """Forgets the integral and the previous measurement (before a new run)."""
        self._integral = np.zeros(2)
        self._previous = None

    def correction(self, e: FloatArray, y: FloatArray, q_dot: FloatArray) -> FloatArray:
        """The correction u_k (mm, shape (2,)) from the error e_k (mm), the measurement y_k (mm)
        and the reference rate q̇_d(t_k) (mm/s), each of shape (2,); advances the state."""
        kp = np.array([g.kp for g in self.gains])
        ki = np.array([g.ki for g in self.gains])
        kd = np.array([g.kd for g in self.gains])
        i_max = np.where(ki > 0, self.u_max / np.where(ki > 0, ki, 1.0), 0.0)
        self._integral = np.clip(self._integral + e * self.dt, -i_max, i_max)
        if self._previous is None:
            d = np.zeros(2)
        else:
            d = q_dot - (y - self._previous) / self.dt
        self._previous = np.array(y, dtype=np.float64)
        u = kp * e + ki * self._integral + kd * d
        return np.clip(u, -self.u_max, self.u_max)


def correction_bound(q: FloatArray, dt: float, max_joint_speed: float) -> float:
    """The largest u_max (mm) that keeps every goal step inside ``max_joint_speed``.

    Consecutive goals differ by the path step plus at most 2·u_max, so u_max = (v·dt − max |Δq|)/2,
    less 10 % margin; 0 when the path alone uses the whole speed.
    """
    step = float(np.abs(np.diff(q, axis=0)).max()) if len(q) > 1 else 0.0
    return max(0.0, 0.45 * (max_joint_speed * dt - step))
