"""The one table of the names of the quantities planar2t computes.

Every quantity has one *key*, an identifier used as the attribute of a result, the key of its
``to_dict()``, a map field, a CSV or JSON column, a sweep objective and a CLI ``--json`` key; and
one *label*, the paper's typography of the same name, used in text meant for reading (the report's
tables, the CLI's plain output, plot axes). ``LER_TxTy`` is the key and "LER(Tx/Ty)" the label of
the local error ratio of Tx over Ty (eq. 34).

Spellings used before 0.2 (``"LER_Tx/Ty"``, ``GER["Tx/Ty"]``, ``det_JQ`` for the normalised
determinant) are still accepted, with a :class:`DeprecationWarning`, until 0.3.

>>> QUANTITIES["LER_TxTy"].label, QUANTITIES["LER_TxTy"].equation
('LER(Tx/Ty)', 'eq. 34')
>>> import warnings
>>> with warnings.catch_warnings():
...     warnings.simplefilter("ignore", DeprecationWarning)
...     current("LER_Tx/Ty")
'LER_TxTy'
"""

from __future__ import annotations

import sys
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TypeVar

V = TypeVar("V")


@dataclass(frozen=True)
class Quantity:
    """One computed quantity: its key, its label, its unit and where the paper defines it.

    Parameters
    ----------
    key : str
        The identifier (attribute, dict key, column).
    label : str
        The paper's typography, for text meant for reading.
    unit : str
        "mm", "rad", "mm²", "" for a ratio or index.
    meaning : str
        One line saying what it is.
    equation : str
        Where the paper defines it ("eq. 34", "Sec. IV-A"), or "" for a quantity the paper does
        not name.

    Examples
    --------
    >>> q = QUANTITIES["area_mm2"]
    >>> q.label, q.unit
    ('area', 'mm²')
    """

    key: str
    label: str
    unit: str
    meaning: str
    equation: str = ""


def _q(key: str, label: str, unit: str, meaning: str, equation: str = "") -> tuple[str, Quantity]:
    return key, Quantity(key, label, unit, meaning, equation)


#: Every quantity by key, in the order results list them.
QUANTITIES: dict[str, Quantity] = dict([
    # Joints (eqs. 10-13).
    _q("x_A5", "x_A5", "mm", "slider A's position on the rail", "eq. 10"),
    _q("x_B5", "x_B5", "mm", "slider B's position on the rail", "eq. 10"),
    _q("theta1", "θ1", "rad", "limb A's rod angle from the rail", "eq. 13"),
    _q("theta2", "θ2", "rad", "limb B's rod angle from the rail (obtuse: ERRATA 1)", "eq. 13"),
    _q("x_P", "x_P", "mm", "the platform point's X", "Fig. 4"),
    _q("y_P", "y_P", "mm", "the platform point's Y (height above the rail)", "Fig. 4"),
    # Local indices (Sec. IV-C, IV-D).
    _q("LCI", "LCI", "", "local conditioning index ‖J‖_F ‖J⁻¹‖_F", "eq. 23"),
    _q("LECI", "LECI", "", "local error-coupling index", "eq. 31"),
    _q("LLECI", "LLECI", "", "local linear error-coupling index", "eq. 31"),
    _q("LAECI", "LAECI", "", "local angular error-coupling index", "eq. 31"),
    _q("LEC_Tx", "LEC(Tx)", "", "local error coefficient of Tx", "eq. 32"),
    _q("LEC_Ty", "LEC(Ty)", "", "local error coefficient of Ty", "eq. 32"),
    _q("LEP_Tx", "LEP(Tx)", "", "local error proportion of Tx", "eq. 33"),
    _q("LEP_Ty", "LEP(Ty)", "", "local error proportion of Ty", "eq. 33"),
    _q("LER_TxTy", "LER(Tx/Ty)", "", "local error ratio of Tx over Ty", "eq. 34"),
    _q("LER_TyTx", "LER(Ty/Tx)", "", "local error ratio of Ty over Tx", "eq. 34"),
    _q("margin", "margin", "", "singularity margin: 0 at a singularity, up to 1", "Sec. IV-A"),
    _q("limb_margin", "limb margins", "", "each limb's Hadamard ratio of its Jacobian: 0 at type I",
       "Sec. IV-A"),
    _q("J_X_margin", "J_X margin", "", "the Hadamard ratio of J_X: 0 at type II", "Sec. IV-A"),
    _q("LEC", "LEC", "", "the general model's error coefficient per DOF row, (λ,): LEC_Tx, LEC_Ty…",
       "eq. 32"),
    _q("LEP", "LEP", "", "the general model's error proportion per DOF row, (λ,)", "eq. 33"),
    _q("smallest_margin", "smallest margin", "", "the smallest margin over the workspace nodes"),
    _q("conditioned", "conditioned nodes", "", "workspace nodes whose margin reaches a bound"),
    _q("conditioned_fraction", "sing.-free", "", "conditioned / poses: the singularity-free fraction"),
    _q("det_JQ_normalised", "|det J_Q| / (L2 L4)", "", "type-I measure |cos θ1 cos θ2|",
       "Sec. IV-A"),
    _q("det_JX_normalised", "|det J_X| (normalised)", "",
       "type-II measure |y_P (η₁ − η₂)| / (max(L2, L4) (L2 + L4))", "Sec. IV-A"),
    # Global indices (eqs. 35-37) and the workspace.
    _q("GEC_Tx", "GEC(Tx)", "", "global error coefficient of Tx", "eq. 35"),
    _q("GEC_Ty", "GEC(Ty)", "", "global error coefficient of Ty", "eq. 35"),
    _q("GEP_Tx", "GEP(Tx)", "", "global error proportion of Tx", "eq. 36"),
    _q("GEP_Ty", "GEP(Ty)", "", "global error proportion of Ty", "eq. 36"),
    _q("GER_TxTy", "GER(Tx/Ty)", "", "global error ratio of Tx over Ty", "eq. 37"),
    _q("GER_TyTx", "GER(Ty/Tx)", "", "global error ratio of Ty over Tx", "eq. 37"),
    _q("mean_LCI", "mean LCI", "", "LCI averaged over the workspace nodes", "eq. 35"),
    _q("mean_LECI", "mean LECI", "", "LECI averaged over the workspace nodes", "eq. 35"),
    _q("poses", "SODP", "", "the number of workspace nodes (SODP of eqs. 35-37)", "eq. 35"),
    _q("area_mm2", "area", "mm²", "workspace area on the grid: poses × step²", "Sec. IV-B"),
    _q("exact_area_mm2", "exact area", "mm²",
       "area of the continuous workspace below the grid's top, without a grid (quadrature)"),
    _q("exact_y_range", "exact y_P range", "mm", "lowest and highest y_P of the continuous workspace"),
    _q("LCI_range", "LCI range", "", "the smallest and largest LCI over the workspace nodes (a sweep's "
       "best_LCI, worst_LCI)", "eq. 23"),
    _q("LECI_range", "LECI range", "", "the smallest and largest LECI over the workspace nodes "
       "(a sweep's worst_LECI is its end)", "eq. 31"),
    _q("x_range", "x_P range", "mm", "the workspace nodes' X bounds (a sweep's x_min, x_max)"),
    _q("y_range", "y_P range", "mm", "the workspace nodes' Y bounds (a sweep's y_min, y_max)"),
    _q("y_min", "lowest y_P", "mm", "the lowest workspace node's y_P"),
    _q("y_max", "highest y_P", "mm", "the highest workspace node's y_P"),
    _q("y_span", "y_P span", "mm", "y_max − y_min"),
    _q("x_min", "leftmost x_P", "mm", "the leftmost workspace node's x_P"),
    _q("x_max", "rightmost x_P", "mm", "the rightmost workspace node's x_P"),
    _q("best_LCI", "best LCI", "", "the smallest LCI over the workspace nodes", "eq. 23"),
    _q("worst_LCI", "worst LCI", "", "the largest LCI over the workspace nodes", "eq. 23"),
    _q("worst_LECI", "worst LECI", "", "the largest LECI over the workspace nodes", "eq. 31"),
    _q("LECI_best_y", "best-LECI height", "mm", "y_P of the node with the smallest LECI", "Sec. IV-D"),
])

#: The global error indices of eqs. 35–37, Tx's then Ty's, in the order the paper prints them.
GLOBAL_ERROR_INDICES: tuple[str, ...] = ("GEC_Tx", "GEP_Tx", "GER_TxTy", "GEC_Ty", "GEP_Ty", "GER_TyTx")

#: Spellings of 0.1, each with its key. Accepted with a DeprecationWarning until 0.3.
DEPRECATED: dict[str, str] = {
    "LER_Tx/Ty": "LER_TxTy",
    "LER_Ty/Tx": "LER_TyTx",
    "GER_Tx/Ty": "GER_TxTy",
    "GER_Ty/Tx": "GER_TyTx",
    "det_JQ": "det_JQ_normalised",
    "det_JX": "det_JX_normalised",
}

#: Each key with a spelling of 0.1, that spelling (results files of 0.1 hash it).
OLD_SPELLING: dict[str, str] = {new: old for old, new in DEPRECATED.items()}

#: The per-DOF suffixes of 0.1's ``GEC``/``GEP``/``GER`` dicts, each with its key's suffix.
_DOF_SUFFIX = {"Tx": "Tx", "Ty": "Ty", "Tx/Ty": "TxTy", "Ty/Tx": "TyTx"}


def label(key: str) -> str:
    """The label of a key, for text meant for reading; the key itself when the table lacks it.

    Parameters
    ----------
    key : str
        A key of :data:`QUANTITIES`.

    Returns
    -------
    str
        Its label.

    Examples
    --------
    >>> label("GER_TxTy")
    'GER(Tx/Ty)'
    """
    q = QUANTITIES.get(key)
    return q.label if q is not None else key


def _caller_level() -> int:
    """The ``stacklevel`` of the first frame outside planar2t: the user's line, which Python's
    default filters show (a warning blamed on planar2t's own code would be hidden)."""
    frame, level = sys._getframe(1), 1
    while frame is not None and str(frame.f_globals.get("__name__", "")).partition(".")[0] == "planar2t":
        frame, level = frame.f_back, level + 1  # type: ignore[assignment]
    return level


def deprecated(old: str, new: str) -> None:
    """Warns that ``old`` is 0.1's spelling of ``new`` (a :class:`DeprecationWarning`).

    The warning names the first line outside planar2t, the user's (however deep inside
    planar2t the old spelling was read), so Python's default filters show it.

    Parameters
    ----------
    old, new : str
        The two spellings.

    Returns
    -------
    None

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     deprecated("GER_Tx/Ty", "GER_TxTy")
    >>> str(w[0].message)
    "'GER_Tx/Ty' is the old spelling of 'GER_TxTy' (planar2t 0.1); it will be removed in 0.3"
    """
    warnings.warn(f"{old!r} is the old spelling of {new!r} (planar2t 0.1); it will be removed in 0.3",
                  DeprecationWarning, stacklevel=_caller_level())


def current(name: V) -> V:
    """The key of a name: itself, or, for a spelling of 0.1, its key with a DeprecationWarning.
    Anything else is returned as it is, for the caller's own check to refuse.

    Parameters
    ----------
    name : str or anything
        A key, an old spelling, or a value to pass on.

    Returns
    -------
    str or the value
        The key of an old spelling, else ``name``.

    Examples
    --------
    >>> current("LCI")
    'LCI'
    """
    new = DEPRECATED.get(name) if isinstance(name, str) else None
    if new is None:
        return name
    deprecated(str(name), new)
    return new  # type: ignore[return-value]


class Columns(dict[str, V]):
    """A dict keyed by quantity keys that still answers 0.1's spellings, with a warning.

    Maps, ``to_dict()`` results and sweep tables are of this type, so ``maps["LER_Tx/Ty"]``
    keeps working for one more release.

    Examples
    --------
    >>> import warnings
    >>> c = Columns({"LER_TxTy": 1.5})
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     c["LER_Tx/Ty"], w[0].category.__name__
    (1.5, 'DeprecationWarning')
    """

    def _renamed(self, key: object) -> str | None:
        """The key of an old spelling this dict holds, with a warning; None otherwise."""
        new = DEPRECATED.get(key) if isinstance(key, str) else None
        if new is None or not dict.__contains__(self, new):
            return None
        deprecated(str(key), new)
        return new

    def __missing__(self, key: str) -> V:
        new = self._renamed(key)
        if new is None:
            raise KeyError(key)
        return self[new]

    def __contains__(self, key: object) -> bool:
        return dict.__contains__(self, key) or self._renamed(key) is not None

    def get(self, key: str, default: V | None = None) -> V | None:  # type: ignore[override]
        """``self[key]`` (an old spelling with a warning), or ``default``."""
        if dict.__contains__(self, key):
            return dict.__getitem__(self, key)
        new = self._renamed(key)
        return default if new is None else dict.__getitem__(self, new)


def _dof_dict(values: Mapping[str, float], prefix: str) -> dict[str, float]:
    """0.1's ``GEC``/``GEP``/``GER`` dict ({"Tx": …, "Ty": …} or {"Tx/Ty": …, "Ty/Tx": …}) from
    the flat keys ``{prefix}_Tx`` …, for the deprecated properties."""
    return {dof: values[f"{prefix}_{suffix}"] for dof, suffix in _DOF_SUFFIX.items()
            if f"{prefix}_{suffix}" in values}

