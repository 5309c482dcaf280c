"""Monte-Carlo check of the first-order error model (eq. 38, Sec. IV-D).

The error indices predict the platform error linearly: δX = J_E δs with the seven sources
δs = [δx_A5, δx_B5, δL2, δL3, δL4, δL5, δL6] of eq. 39. For independent errors with standard
deviations σ_j, the predicted standard deviation along DOF i is sqrt(Σ_j (J_E,ij σ_j)²) — with one σ
for all sources, σ·LEC(i) of eq. 32. Here every sample is a perturbed mechanism whose platform
point comes from the exact forward kinematics (eqs. 17–18, in Rust: ``_core.fk_perturbed``), so the
sampled spread holds every order of the perturbation and shows where the linear model stops being
a good description. Units: mm.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from . import _core
from ._arrays import as_pairs
from ._core import Design
from .indices import error_jacobian_batch
from .kinematics import ik_batch
from .results import OldDict, Result
from .workspace import workspace

FloatArray = npt.NDArray[np.float64]
Mode = Literal["up", "down"]

#: The error sources of eq. 39, in the columns' order of the error Jacobian.
ERROR_SOURCES: tuple[str, ...] = tuple(_core.ERROR_SOURCES)
DOFS: tuple[str, str] = ("Tx", "Ty")

#: Samples per call into the core; bounds the memory of one batch (~100 MB of draws).
_BATCH_SAMPLES = 1_500_000


def sigma_vector(sigma: float | Sequence[float] | Mapping[str, float]) -> FloatArray:
    """The per-source standard deviations (mm) as a (7,) array, in the order of
    :data:`ERROR_SOURCES`: one number for all sources, seven numbers, or a mapping of source
    names (missing sources have σ = 0)."""
    if isinstance(sigma, Mapping):
        unknown = sorted(set(sigma) - set(ERROR_SOURCES))
        if unknown:
            raise ValueError(
                f"sigma: unknown error source {unknown[0]!r}; the sources are {', '.join(ERROR_SOURCES)}"
            )
        s = np.array([float(sigma.get(k, 0.0)) for k in ERROR_SOURCES])
    elif np.ndim(sigma) == 0:
        s = np.full(7, float(sigma))  # type: ignore[arg-type]
    else:
        s = np.asarray(sigma, dtype=np.float64)
        if s.shape != (7,):
            raise ValueError(f"sigma must be a number, 7 numbers or a mapping; got shape {s.shape}")
    for name, v in zip(ERROR_SOURCES, s, strict=True):
        if not (np.isfinite(v) and v >= 0.0):
            raise ValueError(f"sigma[{name}] = {v}: must be a finite number >= 0 mm")
    if not np.any(s > 0.0):
        raise ValueError("sigma: every source has sigma = 0; give at least one positive sigma (mm)")
    return s


@dataclass(frozen=True)
class MonteCarloResult(Result):
    """Sampled against predicted pose-error spread at each pose; (P, 2) arrays have columns Tx, Ty.

    ``sample_std`` is the standard deviation of the exact pose error over the samples that
    assemble, ``predicted_std`` the first-order sqrt(Σ_j (J_E,ij σ_j)²), ``linear_std`` the standard
    deviation of J_E δs over the *same* draws (so ``sample_std / linear_std`` isolates the
    nonlinearity from the sampling noise), ``bias`` the mean pose error (zero to first order),
    ``failed`` the samples per pose whose perturbed mechanism does not assemble. Rows of poses
    outside the workspace are NaN.

    Parameters
    ----------
    design : Design
        The nominal design.
    poses : ndarray, shape (P, 2)
        The poses (x_P, y_P), mm.
    sigma : ndarray, shape (7,)
        Standard deviation of each error source of eq. 39 (mm), in :data:`ERROR_SOURCES` order.
    n : int
        Samples per pose.
    seed : int
        Seed of the draws.
    predicted_std, sample_std, linear_std, bias : ndarray, shape (P, 2)
        As above, mm; columns Tx, Ty.
    failed : ndarray of int, shape (P,)
        Samples per pose that do not assemble.

    Examples
    --------
    At one σ for all sources the prediction is σ·LEC (eq. 32; LEC = 1.906 and 1.042 at this pose):

    >>> import planar2t as p2t
    >>> r = p2t.montecarlo(p2t.Design.paper(), [[110.0, 90.0]], sigma=0.01, n=500, seed=1)
    >>> r.predicted_std.round(5).tolist(), r.failed.tolist()
    ([[0.01906, 0.01042]], [0])
    """

    design: Design
    poses: FloatArray
    sigma: FloatArray
    n: int
    seed: int
    predicted_std: FloatArray = field(repr=False)
    sample_std: FloatArray = field(repr=False)
    linear_std: FloatArray = field(repr=False)
    bias: FloatArray = field(repr=False)
    failed: npt.NDArray[np.int64] = field(repr=False)

    @property
    def ratio(self) -> FloatArray:
        """sample_std / predicted_std per pose and DOF, (P, 2); → 1 as σ → 0."""
        return self.sample_std / self.predicted_std

    @property
    def nonlinearity(self) -> FloatArray:
        """sample_std / linear_std, (P, 2): the ratio without the sampling noise of the std."""
        return self.sample_std / self.linear_std

    @property
    def sampling_error(self) -> float:
        """The relative standard error of a sample std of n normal draws, 1/sqrt(2(n − 1))."""
        return float(1.0 / np.sqrt(2.0 * (self.n - 1)))

    def summary(self) -> MonteCarloSummary:
        """Workspace statistics of the agreement, per DOF (ignoring poses outside it).

        Returns
        -------
        MonteCarloSummary
            The sources' sigma, the counts, and per DOF the ratio and nonlinearity statistics.

        Examples
        --------
        >>> r = montecarlo(Design.paper(), [[97.5, 80.0]], n=200)
        >>> s = r.summary()
        >>> s.poses, 0.8 < s.Tx.ratio_mean < 1.2
        (1, True)
        """
        def dof(i: int) -> DofAgreement:
            r, nl = self.ratio[:, i], self.nonlinearity[:, i]
            rel_bias = self.bias[:, i] / self.predicted_std[:, i]
            return DofAgreement(float(np.nanmean(r)), float(np.nanmin(r)), float(np.nanmax(r)),
                                float(np.nanmax(np.abs(nl - 1.0))), float(np.nanmax(np.abs(rel_bias))))

        return MonteCarloSummary(
            sigma=dict(zip(ERROR_SOURCES, self.sigma.tolist(), strict=True)),
            n=self.n,
            poses=int(np.count_nonzero(np.isfinite(self.predicted_std[:, 0]))),
            sampling_error=self.sampling_error,
            failed_fraction=float(np.sum(self.failed) / (self.n * max(len(self.failed), 1))),
            Tx=dof(0),
            Ty=dof(1),
        )


@dataclass(frozen=True)
class DofAgreement(OldDict):
    """Sampled against predicted spread of one DOF over the workspace poses.

    Attributes
    ----------
    ratio_mean, ratio_min, ratio_max : float
        sample_std / predicted_std: its mean, smallest and largest value.
    nonlinearity_max_dev : float
        The largest |sample_std / linear_std − 1|.
    bias_max_rel : float
        The largest |bias| / predicted_std.

    Examples
    --------
    >>> DofAgreement(1.0, 0.9, 1.1, 0.01, 0.02).ratio_max
    1.1
    """

    ratio_mean: float
    ratio_min: float
    ratio_max: float
    nonlinearity_max_dev: float
    bias_max_rel: float

    _OLD_CALL = "summary()[dof]"


@dataclass(frozen=True)
class MonteCarloSummary(OldDict):
    """:meth:`MonteCarloResult.summary`: the agreement of the error model over the poses.

    Attributes
    ----------
    sigma : dict of str to float
        The standard deviation of each error source of eq. 39 (mm).
    n : int
        Samples per pose.
    poses : int
        Poses inside the workspace.
    sampling_error : float
        1/sqrt(2(n − 1)), the relative standard error of a sample std.
    failed_fraction : float
        The samples whose perturbed mechanism did not assemble, as a fraction.
    Tx, Ty : DofAgreement
        The statistics per DOF.

    Examples
    --------
    >>> s = montecarlo(Design.paper(), [[97.5, 80.0]], n=200).summary()
    >>> s.n, round(s.sampling_error, 4), s.failed_fraction
    (200, 0.0501, 0.0)
    """

    sigma: dict[str, float]
    n: int
    poses: int
    sampling_error: float
    failed_fraction: float
    Tx: DofAgreement
    Ty: DofAgreement

    _OLD_CALL = "summary()"


def montecarlo(
    design: Design,
    poses: Any = None,
    sigma: float | Sequence[float] | Mapping[str, float] = 0.01,
    n: int = 1000,
    *,
    seed: int = 0,
    mode: Mode = "up",
) -> MonteCarloResult:
    """Monte-Carlo check of the first-order error model (eq. 38) at each pose.

    Perturbs the seven error sources of eq. 39 with independent normal errors ``n`` times at
    each pose, solves the exact FK of every perturbed mechanism and compares the spread of the
    pose error per DOF with the first-order prediction. Draws come from
    ``np.random.default_rng(seed)``, pose by pose, so a result is reproducible.

    Parameters
    ----------
    design : Design
        The nominal design.
    poses : array_like, shape (N, 2), optional
        Poses (x_P, y_P), mm; default: the workspace nodes of :func:`planar2t.design_grid`.
    sigma : float, sequence of 7 float, or mapping of str to float, optional
        Standard deviations (mm, >= 0, not all 0): one for every source, one per source in
        :data:`ERROR_SOURCES` order, or by source name (missing sources 0).
    n : int, optional
        Samples per pose, >= 2.
    seed : int, optional
        Seed of the generator.
    mode : {"up", "down"}, optional
        Assembly mode of the FK.

    Returns
    -------
    MonteCarloResult
        Sampled, linear and predicted standard deviations (N, 2) mm, bias and failures.

    Raises
    ------
    ValueError
        A bad ``n`` or ``sigma`` (naming the source), bad ``poses``, or no workspace to default to.

    Examples
    --------
    >>> import planar2t as p2t
    >>> r = p2t.montecarlo(p2t.Design.paper(), [[97.5, 80.0]], sigma=1e-3, n=4000, seed=1)
    >>> bool(abs(r.nonlinearity[0, 0] - 1.0) < 1e-3)
    True
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
        raise ValueError(f"n = {n!r}: must be an integer >= 2 (samples per pose)")
    n = int(n)
    s = sigma_vector(sigma)
    if poses is None:
        pts = workspace(design, indices=False).points()
        if len(pts) == 0:
            raise ValueError("poses: the design has no workspace on its default grid; give poses")
    else:
        pts = as_pairs("poses", poses)
    P = len(pts)
    q = ik_batch(design, pts)
    xa5, xb5, reason = q.x_A5, q.x_B5, q.reason
    predicted = np.full((P, 2), np.nan)
    sample_std = np.full((P, 2), np.nan)
    linear_std = np.full((P, 2), np.nan)
    bias = np.full((P, 2), np.nan)
    failed = np.zeros(P, dtype=np.int64)
    ok = np.flatnonzero(reason == 0)
    je = np.full((P, 2, 7), np.nan)
    if len(ok):
        # A type-II singular pose has no first-order prediction: its row is NaN, and it is dropped.
        batch = error_jacobian_batch(design, pts[ok])
        je[ok] = batch.J_E
        ok = ok[batch.ok]
    predicted[ok] = np.sqrt(np.sum((je[ok] * s) ** 2, axis=2))
    rng = np.random.default_rng(seed)
    per_batch = max(1, _BATCH_SAMPLES // n)
    for start in range(0, len(ok), per_batch):
        idx = ok[start : start + per_batch]
        joints = np.column_stack([xa5[idx], xb5[idx]])
        nominal_x, nominal_y, _ = _core.fk_perturbed(design, joints, np.zeros((len(idx), 7)), mode)
        delta = rng.standard_normal((len(idx), n, 7)) * s
        x, y, _ = _core.fk_perturbed(
            design, np.repeat(joints, n, axis=0), np.ascontiguousarray(delta.reshape(-1, 7)), mode
        )
        err = np.stack([x.reshape(-1, n) - nominal_x[:, None], y.reshape(-1, n) - nominal_y[:, None]], axis=2)
        linear = np.einsum("pij,psj->psi", je[idx], delta)
        assembled = np.asarray(np.isfinite(err).all(axis=2), dtype=bool)
        failed[idx] = n - assembled.sum(axis=1)
        err = np.where(assembled[:, :, None], err, np.nan)
        linear = np.where(assembled[:, :, None], linear, np.nan)
        enough = failed[idx] <= n - 2
        with np.errstate(invalid="ignore"):
            sample_std[idx] = np.where(enough[:, None], np.nanstd(err, axis=1, ddof=1), np.nan)
            linear_std[idx] = np.where(enough[:, None], np.nanstd(linear, axis=1, ddof=1), np.nan)
            bias[idx] = np.where(enough[:, None], np.nanmean(err, axis=1), np.nan)
    return MonteCarloResult(design, pts, s, n, int(seed), predicted, sample_std, linear_std, bias, failed)


def montecarlo_scan(
    design: Design,
    poses: Any,
    sigmas: Sequence[float],
    n: int = 1000,
    *,
    seed: int = 0,
) -> list[MonteCarloResult]:
    """:func:`montecarlo` with one σ (mm, all sources) after another, same poses and seed.

    Parameters
    ----------
    design : Design
        The nominal design.
    poses : array_like, shape (N, 2) or None
        Poses (x_P, y_P), mm; None for the workspace nodes.
    sigmas : sequence of float
        The σ values (mm), at least one.
    n : int, optional
        Samples per pose.
    seed : int, optional
        Seed of every run.

    Returns
    -------
    list of MonteCarloResult
        One per σ, in order.

    Raises
    ------
    ValueError
        ``sigmas`` empty, or as :func:`montecarlo`.

    Examples
    --------
    The first-order model holds better as σ shrinks:

    >>> import planar2t as p2t
    >>> runs = p2t.montecarlo_scan(p2t.Design.paper(), [[110.0, 90.0]], [0.001, 0.1], n=200)
    >>> [float(r.sigma[0]) for r in runs]
    [0.001, 0.1]
    """
    if len(sigmas) == 0:
        raise ValueError("sigmas is empty: give at least one sigma (mm)")
    return [montecarlo(design, poses, float(sg), n, seed=seed) for sg in sigmas]


def montecarlo_figure(result: MonteCarloResult) -> Any:
    """Maps of the ratio sampled/predicted std over the poses for Tx and Ty, and their
    histogram with the ±2 standard-error band of the sampling.

    Parameters
    ----------
    result : MonteCarloResult
        A run of :func:`montecarlo`.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels (Tx map, Ty map, histogram), drawn without pyplot (Agg).

    Examples
    --------
    >>> import planar2t as p2t
    >>> r = p2t.montecarlo(p2t.Design.paper(), [[110.0, 90.0], [100.0, 80.0]], n=100)
    >>> len(p2t.montecarlo_figure(r).axes)  # three panels and two colour bars
    5
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(13, 4), layout="constrained")
    axes = fig.subplots(1, 3)
    r = result.ratio
    lim = max(float(np.nanmax(np.abs(r - 1.0))), 2 * result.sampling_error)
    for i, dof in enumerate(DOFS):
        ax = axes[i]
        sc = ax.scatter(result.poses[:, 0], result.poses[:, 1], c=r[:, i], s=9, cmap="coolwarm",
                        vmin=1 - lim, vmax=1 + lim)
        fig.colorbar(sc, ax=ax, label="sampled / predicted std")
        ax.set_title(f"{dof}: σ = {_sigma_label(result.sigma)} mm, n = {result.n}")
        ax.set_xlabel("x_P (mm)")
        ax.set_ylabel("y_P (mm)")
        ax.set_aspect("equal")
    ax = axes[2]
    for i, dof in enumerate(DOFS):
        v = r[:, i][np.isfinite(r[:, i])]
        ax.hist(v, bins=40, alpha=0.6, label=dof)
    se = result.sampling_error
    ax.axvspan(1 - 2 * se, 1 + 2 * se, color="grey", alpha=0.2, label="±2 sampling s.e.")
    ax.axvline(1.0, color="k", lw=0.8)
    ax.set_xlabel("sampled / predicted std")
    ax.set_ylabel("poses")
    ax.legend()
    return fig


def montecarlo_scan_figure(results: Sequence[MonteCarloResult]) -> Any:
    """Agreement against σ: the workspace mean and range of sampled/predicted std per DOF, and
    the largest deviation of sampled/linear std (same draws) from 1.

    Parameters
    ----------
    results : sequence of MonteCarloResult
        Runs at increasing σ, as :func:`montecarlo_scan` returns them; at least one.

    Returns
    -------
    matplotlib.figure.Figure
        Two panels over σ (mm, log scale), drawn without pyplot (Agg).

    Raises
    ------
    ValueError
        ``results`` empty.

    Examples
    --------
    >>> import planar2t as p2t
    >>> runs = p2t.montecarlo_scan(p2t.Design.paper(), [[110.0, 90.0]], [0.001, 0.1], n=100)
    >>> len(p2t.montecarlo_scan_figure(runs).axes)
    2
    """
    from matplotlib.figure import Figure

    if len(results) == 0:
        raise ValueError("results is empty: give at least one MonteCarloResult")
    sig = np.array([float(np.max(r.sigma)) for r in results])
    fig = Figure(figsize=(11, 4), layout="constrained")
    a, b = fig.subplots(1, 2)
    for i, dof in enumerate(DOFS):
        mean = np.array([np.nanmean(r.ratio[:, i]) for r in results])
        lo = np.array([np.nanmin(r.ratio[:, i]) for r in results])
        hi = np.array([np.nanmax(r.ratio[:, i]) for r in results])
        a.plot(sig, mean, "o-", label=f"{dof} mean")
        a.fill_between(sig, lo, hi, alpha=0.2, label=f"{dof} min–max")
        dev = np.array([np.nanmax(np.abs(r.nonlinearity[:, i] - 1.0)) for r in results])
        b.loglog(sig, np.maximum(dev, 1e-17), "o-", label=dof)
    a.axhline(1.0, color="k", lw=0.8)
    a.set_xscale("log")
    a.set_xlabel("σ of every source (mm)")
    a.set_ylabel("sampled / first-order std")
    a.legend()
    b.set_xlabel("σ of every source (mm)")
    b.set_ylabel("max |sampled / linear std − 1| (same draws)")
    b.legend()
    return fig


def _sigma_label(s: FloatArray) -> str:
    return f"{s[0]:g}" if np.all(s == s[0]) else "[" + ", ".join(f"{v:g}" for v in s) + "]"
