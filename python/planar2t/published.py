"""The numbers printed in the paper, as printed, with where they are printed and their unit.

This is the one place in the package where a published number is typed. Everything else reads it
from :data:`PRINTED`: the report's "paper" rows (whose tolerance, half a unit of the last printed
digit, comes from the printed string by :func:`half_unit`), the errata's arithmetic on the
paper's own numbers, and Table 3 beside the experiment. Values derived by planar2t or by any
other re-implementation (pose counts, exact workspace bounds and areas) are *not* here: they are
reference values, computed at report time.
"""

from __future__ import annotations

from dataclasses import dataclass
from decimal import Decimal


@dataclass(frozen=True)
class Printed:
    """One printed number: ``text`` exactly as printed, its ``location`` in the paper (section,
    equation, figure or table), its ``unit`` ("" for a pure number) and the ``quote`` it sits in."""

    key: str
    text: str
    location: str
    unit: str
    quote: str

    @property
    def value(self) -> float:
        return float(self.text)

    @property
    def tolerance(self) -> float:
        """Half a unit of the last printed digit: "1.8565" → 0.00005, "77" → 0.5."""
        return half_unit(self.text)


def half_unit(text: str) -> float:
    """Half a unit of the last digit of a printed number (its rounding interval's half width)."""
    exponent = Decimal(text).as_tuple().exponent
    if not isinstance(exponent, int):
        raise ValueError(f"text = {text!r}: not a finite printed number")
    return 0.5 * 10.0**exponent


_SEC_V = "Sec. V, text after eq. 40"
_FIG12 = "Sec. IV-C, text on Fig. 12"
_FIG13 = "Sec. IV-D, text on Fig. 13"
_TABLE3 = "Table 3"

_ROWS: tuple[Printed, ...] = (
    # Sec. II: how many mechanisms each figure and table shows (counted entries, as printed).
    Printed("fig3_mechanisms", "6", "Fig. 3, panels (a)–(f)", "",
            "Illustrations of planar parallel manipulators"),
    Printed("fig5_mechanisms", "10", "Fig. 5, its panels", "",
            "Reliable parallel mechanisms with six joints"),
    Printed("table1_mechanisms", "12", "Table 1, its entries", "", "The third group of parallel mechanisms"),
    Printed("table2_mechanisms", "42", "Table 2, its entries", "",
            "The fourth classes of parallel mechanisms"),
    # Sec. IV-B: the prototype.
    Printed("L1", "195", "Sec. IV-B", "mm", "L1 = 195 mm"),
    Printed("L2", "100", "Sec. IV-B", "mm", "L2 = 100 mm"),
    Printed("L3", "22.5", "Sec. IV-B", "mm", "L3 = 22.5 mm"),
    Printed("symmetry_x", "97.5", "Sec. IV-B, text on Fig. 11", "mm",
            "The reachable workspace owns a symmetric shape about X = 97.5 mm"),
    # Sec. IV-C, Fig. 12.
    Printed("fig12a_L2", "100", _FIG12, "mm", "In Fig. 12(a), L2 is a constant of 100 mm"),
    Printed("fig12a_turn_y", "71", _FIG12, "mm",
            "LCI gets smaller as y_P increases and then shows an upward trend since y_P is 71 mm"),
    Printed("fig12a_lci_min", "2.0001", _FIG12, "", "the smallest and largest LCI are 2.0001 and 3.3711"),
    Printed("fig12a_lci_max", "3.3711", _FIG12, "", "the smallest and largest LCI are 2.0001 and 3.3711"),
    Printed("fig12b_y", "95", _FIG12, "mm", "y_P remains 95 mm for Fig. 12(b)"),
    Printed("fig12b_lci_min", "2.0675", _FIG12, "", "LCI ranges from 2.0675 to 3.3711 in this scenario"),
    Printed("fig12b_lci_max", "3.3711", _FIG12, "", "LCI ranges from 2.0675 to 3.3711 in this scenario"),
    Printed("fig12c_lci_min", "2", _FIG12, "", "The range of LCI in this 3D plot is [2, 3.3711]"),
    Printed("fig12c_lci_max", "3.3711", _FIG12, "", "The range of LCI in this 3D plot is [2, 3.3711]"),
    # Sec. IV-D, Fig. 13 and eqs. 35–37.
    Printed("best_leci_y", "77", _FIG13, "mm",
            "This parallel mechanism has its best LECI when the Y value is 77 mm"),
    Printed("similar_errors_y", "77", _FIG13, "mm",
            "the error along Tx is similar to that along Ty when Y component of mobile platform is "
            "around 77 mm"),
    Printed("GEC_Tx", "1.8565", "Sec. IV-D, eq. 35", "",
            "global indices along Tx are 1.8565, 0.8336 and 1.7093"),
    Printed("GEP_Tx", "0.8336", "Sec. IV-D, eq. 36", "",
            "global indices along Tx are 1.8565, 0.8336 and 1.7093"),
    Printed("GER_TxTy", "1.7093", "Sec. IV-D, eq. 37", "",
            "global indices along Tx are 1.8565, 0.8336 and 1.7093"),
    Printed("GEC_Ty", "1.1585", "Sec. IV-D, eq. 35", "",
            "along Ty movement are separately 1.1585, 0.5305 and 0.6606"),
    Printed("GEP_Ty", "0.5305", "Sec. IV-D, eq. 36", "",
            "along Ty movement are separately 1.1585, 0.5305 and 0.6606"),
    Printed("GER_TyTx", "0.6606", "Sec. IV-D, eq. 37", "",
            "along Ty movement are separately 1.1585, 0.5305 and 0.6606"),
    # Sec. V: the circle experiment.
    Printed("circle_x", "110", "Sec. V, after eq. 40", "mm", "[110 + sin t, 90 + (cos t − 1)] mm"),
    Printed("circle_y", "90", "Sec. V, after eq. 40", "mm", "[110 + sin t, 90 + (cos t − 1)] mm"),
    Printed("offset_x", "17.5", "Sec. V, after eq. 40", "mm",
            "The mobile platform offsets are 17.5 mm for the X axis"),
    Printed("offset_y", "50.95", "Sec. V, after eq. 40", "mm", "and 50.95 mm for the Y direction"),
    Printed("start_X", "127.5", "Sec. V, eq. 40", "mm", "X = [127.5 + sin t, 152.95 + (cos t − 1)]"),
    Printed("start_Y", "152.95", "Sec. V, eq. 40", "mm", "X = [127.5 + sin t, 152.95 + (cos t − 1)]"),
    Printed("start_x_A5", "83.911", _SEC_V, "mm",
            "X-components of two active prismatic joints are generated as 83.911 mm and 171.09 mm"),
    Printed("start_x_B5", "171.09", _SEC_V, "mm",
            "X-components of two active prismatic joints are generated as 83.911 mm and 171.09 mm"),
    Printed("ler_band_low", "89", "Sec. V, on Fig. 15", "mm",
            "LER(Tx/Ty) is larger than 1 ... when the Y component ranges from 89 mm to 91 mm"),
    Printed("ler_band_high", "91", "Sec. V, on Fig. 15", "mm",
            "LER(Tx/Ty) is larger than 1 ... when the Y component ranges from 89 mm to 91 mm"),
    Printed("circle_steps", "73", "Sec. V", "", "There are 73 steps in experiments"),
    *(
        Printed(f"table3_{case}_{col}", text, f"{_TABLE3}, row '{label}', column '{head}'", "mm",
                f"{label}: {head} RMSE")
        for case, label, texts in (
            ("open", "No controller", ("0.0588", "0.0305", "0.0662", "0.0469", "0.1087")),
            ("pid", "PID control", ("0.0422", "0.0246", "0.0489", "0.0289", "0.0857")),
        )
        for (col, head), text in zip(
            (("rmse_x", "X-axis"), ("rmse_y", "Y-axis"), ("rmse_xy", "Overall position"),
             ("rmse_motor1", "Motor 1"), ("rmse_motor2", "Motor 2")),
            texts,
        )
    ),
)

#: Every printed number by key.
PRINTED: dict[str, Printed] = {p.key: p for p in _ROWS}

#: Table 3's columns, in its order.
TABLE3_COLUMNS = ("rmse_x", "rmse_y", "rmse_xy", "rmse_motor1", "rmse_motor2")


def printed(key: str) -> Printed:
    """The printed number ``key``; a KeyError names the unknown key."""
    try:
        return PRINTED[key]
    except KeyError:
        raise KeyError(f"no printed number {key!r}; the keys are {', '.join(PRINTED)}") from None


def table3() -> dict[str, dict[str, float]]:
    """Table 3 as numbers (mm): ``{"open" | "pid": {column: value}}``."""
    return {case: {col: PRINTED[f"table3_{case}_{col}"].value for col in TABLE3_COLUMNS}
            for case in ("open", "pid")}
