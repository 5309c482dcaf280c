"""One name per quantity (planar2t.names) and one kind of result (planar2t.results.Result)."""

from __future__ import annotations

import dataclasses
import functools
import inspect
import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import planar2t as p2t
from planar2t import mechanism as pm
from planar2t.names import DEPRECATED, GLOBAL_ERROR_INDICES, QUANTITIES, Columns, label
from planar2t.results import Result

ROOT = Path(__file__).resolve().parents[1]
PAPER = p2t.Design.paper()


def cli(*args: str) -> Any:
    r = subprocess.run([sys.executable, "-m", "planar2t", *args, "--json"], capture_output=True,
                       text=True, check=True)
    return json.loads(r.stdout)


# -- the table --------------------------------------------------------------------------


def test_every_map_field_and_index_field_is_a_quantity() -> None:
    # The core's own field names (Rust) are the table's keys, for the 2-PPa and the engine.
    from planar2t.workspace import MAP_FIELDS
    assert set(MAP_FIELDS) <= set(QUANTITIES)
    assert set(pm.FIELDS) - {"q_A", "q_B"} <= set(QUANTITIES)
    for cls in (p2t.ErrorIndices, p2t.ErrorIndicesBatch, p2t.LCIBatch):
        assert {f.name for f in dataclasses.fields(cls)} - {"reason"} <= set(QUANTITIES), cls
    floats = {f.name for f in dataclasses.fields(p2t.GlobalIndices) if f.type in ("float", "int")}
    assert floats - {"LECI_best_y"} <= set(QUANTITIES)
    assert set(GLOBAL_ERROR_INDICES) <= set(QUANTITIES)


def test_every_old_spelling_names_a_current_key_and_no_key_holds_a_slash() -> None:
    assert set(DEPRECATED.values()) <= set(QUANTITIES)
    assert not set(DEPRECATED) & set(QUANTITIES)
    for key, q in QUANTITIES.items():
        assert re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", key), key
        assert q.key == key and q.label and q.meaning


def test_labels_are_the_papers_typography() -> None:
    assert label("LER_TxTy") == "LER(Tx/Ty)" and label("GEC_Ty") == "GEC(Ty)"
    assert label("not a key") == "not a key"


def test_the_published_global_indices_use_the_keys() -> None:
    from planar2t.published import PRINTED
    assert set(GLOBAL_ERROR_INDICES) <= set(PRINTED)
    assert not set(DEPRECATED) & set(PRINTED)


def test_cli_json_uses_the_keys() -> None:
    d = cli("indices")
    assert set(GLOBAL_ERROR_INDICES) <= set(d) and not set(DEPRECATED) & set(d)
    s = cli("singularity", "97.5", "80")
    assert {"det_JQ_normalised", "det_JX_normalised"} <= set(s) and "det_JQ" not in s
    # The normalised determinant is |cos θ1 cos θ2|, not det J_Q (mm²): a different quantity.
    j = p2t.jacobians(PAPER, 97.5, 80.0)
    q = p2t.ik(PAPER, 97.5, 80.0)
    assert s["det_JQ_normalised"] == pytest.approx(abs(np.cos(q.theta1) * np.cos(q.theta2)))
    assert abs(np.linalg.det(j.J_Q)) == pytest.approx(s["det_JQ_normalised"] * PAPER.L2 * PAPER.L4)


def test_the_synthesis_docs_count_what_the_enumeration_finds() -> None:
    one_dof = sum(1 for e in p2t.synthesize().excluded if e.dof == 1)
    text = (ROOT / "docs" / "synthesis.md").read_text(encoding="utf-8")
    assert f"those {one_dof} candidates" in text
    two_joint_r = sorted({lb for e in p2t.synthesize().excluded if e.dof == 1 for lb in e.limbs
                          if len(lb.replace("Pa", "A")) == 2 and "R" in lb})
    assert two_joint_r == ["PR", "RPa", "RR"]
    assert "(RR, PR, RPa give" in text and "PP-RP:" not in text


# -- the old spellings, for one release ---------------------------------------------------


def test_old_map_fields_are_accepted_with_a_warning() -> None:
    grid = p2t.design_grid(PAPER, step=4.0)
    with pytest.deprecated_call(match="LER_Tx/Ty"):
        w = p2t.workspace(PAPER, grid, fields=["LER_Tx/Ty"])
    assert list(w.maps) == ["LER_TxTy"]
    with pytest.deprecated_call(match="LER_Tx/Ty"):
        old = w.maps["LER_Tx/Ty"]
    np.testing.assert_array_equal(old, w.maps["LER_TxTy"])
    with pytest.raises(KeyError):
        w.maps["LER_Tx-Ty"]


def test_old_global_index_dicts_are_accepted_with_a_warning() -> None:
    gi = p2t.global_indices()
    with pytest.deprecated_call(match="GER"):
        assert gi.GER == {"Tx/Ty": gi.GER_TxTy, "Ty/Tx": gi.GER_TyTx}
    with pytest.deprecated_call(match="GEC"):
        assert gi.GEC == {"Tx": gi.GEC_Tx, "Ty": gi.GEC_Ty}
    m = pm.global_indices(pm.Mechanism.from_design(PAPER), p2t.Grid.paper())
    with pytest.deprecated_call():
        assert m.GEP["Ty"] == m.GEP_Ty


def test_old_result_spellings_are_accepted_with_a_warning() -> None:
    ex = p2t.exact_workspace(PAPER)
    with pytest.deprecated_call(match="exact_area_mm2"):
        assert ex.area_mm2 == ex.exact_area_mm2
    with pytest.deprecated_call(match="exact_y_range"):
        assert ex.y_range == ex.exact_y_range
    s = p2t.singularity(PAPER, 97.5, 80.0)
    with pytest.deprecated_call(match="det_JQ"):
        assert s.det_JQ == s.det_JQ_normalised
    b = p2t.singularity_batch(PAPER, [[97.5, 80.0]])
    with pytest.deprecated_call(match="det_JX"):
        assert b.det_JX[0] == s.det_JX_normalised
    e = p2t.error_indices(PAPER, 97.5, 80.0).to_dict()
    with pytest.deprecated_call(match="LER_Ty/Tx"):
        assert e["LER_Ty/Tx"] == e["LER_TyTx"]
    m = p2t.error_model(np.eye(2), np.eye(2))
    with pytest.deprecated_call(match="J_E"):
        np.testing.assert_array_equal(m["J_E"], m.J_E)
    with pytest.deprecated_call(match="ik_batch"):
        act, reason = pm.ik_batch(pm.Mechanism.from_design(PAPER), [[97.5, 80.0]])
    assert act.shape == (1, 2) and reason.tolist() == [0]


def test_columns_answers_only_old_spellings_of_keys_it_holds() -> None:
    c = Columns({"LCI": 1.0})
    with pytest.raises(KeyError):
        c["LER_Tx/Ty"]  # an old spelling, but of a key that is not there
    assert c.get("LER_Tx/Ty") is None


# -- every result is a frozen Result with to_dict() ----------------------------------------


@functools.cache  # computed once for the parametrised test, not once per result
def _results() -> dict[str, Any]:
    pts = [[97.5, 80.0], [97.5, 200.0]]
    mech = pm.Mechanism.from_design(PAPER)
    grid = p2t.design_grid(PAPER, step=4.0)
    q = p2t.ik(PAPER, 97.5, 80.0)
    mq = pm.ik(mech, 97.5, 80.0).actuated
    return {
        "ik_batch": p2t.ik_batch(PAPER, pts),
        "fk_batch": p2t.fk_batch(PAPER, [[q.x_A5, q.x_B5]]),
        "jacobians": p2t.jacobians(PAPER, 97.5, 80.0),
        "jacobians_batch": p2t.jacobians_batch(PAPER, pts),
        "singularity": p2t.singularity(PAPER, 97.5, 80.0),
        "singularity_batch": p2t.singularity_batch(PAPER, pts),
        "rod_clearance": p2t.rod_clearance(PAPER, 97.5, 80.0),
        "rod_clearance_batch": p2t.rod_clearance_batch(PAPER, pts),
        "error_indices": p2t.error_indices(PAPER, 97.5, 80.0),
        "error_indices_batch": p2t.error_indices_batch(PAPER, pts),
        "error_jacobian_batch": p2t.error_jacobian_batch(PAPER, pts),
        "lci_batch": p2t.lci_batch(PAPER, pts),
        "error_model": p2t.error_model(np.eye(2), np.eye(2)),
        "workspace": p2t.workspace(PAPER, grid, fields="LCI"),
        "global_indices": p2t.global_indices(PAPER, grid),
        "exact_workspace": p2t.exact_workspace(PAPER),
        "mechanism.ik": pm.ik(mech, 97.5, 80.0),
        "mechanism.ik_batch": pm.ik_batch(mech, pts),
        "mechanism.fk": pm.fk(mech, *mq)[0],
        "mechanism.jacobians": pm.jacobians(mech, 97.5, 80.0),
        "mechanism.workspace": pm.workspace(mech, grid),
        "mechanism.global_indices": pm.global_indices(mech, grid),
    }


@pytest.mark.parametrize("name", list(_results()))
def test_each_result_is_frozen_and_gives_its_fields_by_key(name: str) -> None:
    r = _results()[name]
    assert isinstance(r, Result) and dataclasses.is_dataclass(r), name
    d = r.to_dict()
    names = [f.name for f in dataclasses.fields(r)]
    assert list(d)[: len(names)] == names
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(r, names[0], None)
    for v in d.values():
        assert not isinstance(v, tuple), (name, v)  # tuples become lists
        if isinstance(v, np.ndarray):
            assert v.ndim >= 1  # a 0-d array would be a number in disguise


def test_empty_workspace_ranges_are_none_in_both_engines() -> None:
    grid = p2t.Grid((0.0, 10.0), (500.0, 510.0), 5.0, 0.5, 0.0)
    for gi in (p2t.global_indices(PAPER, grid),
               pm.global_indices(pm.Mechanism.from_design(PAPER), grid)):
        assert gi.poses == 0 and gi.LCI_range is None and gi.x_range is None
        assert np.isnan(gi.GEC_Tx)


def test_no_public_function_returns_a_bare_dict() -> None:
    # Mappings that are a table by name (reason counts, branches) are documented as such.
    allowed = {"ik_branches", "reason_counts", "known_models", "table3", "scan_bauds"}
    offenders = []
    for mod in (p2t, pm):
        for n in getattr(mod, "__all__", dir(mod)):
            f = getattr(mod, n)
            if (inspect.isfunction(f) and f.__module__.startswith("planar2t") and not n.startswith("_")
                    and n not in allowed):
                ret = str(inspect.signature(f).return_annotation)
                if ret.startswith(("dict", "tuple")):
                    offenders.append(f"{mod.__name__}.{n} -> {ret}")
    assert not offenders, offenders


def test_a_users_script_sees_every_old_spelling_warned_with_default_filters(tmp_path: Path) -> None:
    # Python shows a DeprecationWarning by default only when it names a line of __main__: each
    # warning must name the user's line, however deep inside planar2t the old spelling is read.
    script = tmp_path / "old.py"
    script.write_text(
        "import planar2t as p, planar2t.mechanism as pm\n"
        "d = p.Design.paper()\n"
        "gi = p.global_indices()\n"
        "gi.GEC['Tx']\n"
        "w = p.workspace(d, p.design_grid(d, step=8.0), fields=['LER_Tx/Ty'])\n"
        "'LER_Tx/Ty' in w.maps\n"
        "w.maps.get('LER_Tx/Ty')\n"
        "p.singularity(d, 97.5, 80.0).det_JQ\n"
        "pm.global_indices(pm.Mechanism.from_design(d), p.Grid.paper()).GER\n"
        "p.sweep([d], p.GridSpec(step=8.0), ['GER_Tx/Ty'])\n",
        encoding="utf-8")
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, check=True)
    lines = [ln for ln in r.stderr.splitlines() if "DeprecationWarning" in ln]
    assert len(lines) == 7, r.stderr
    assert all(ln.startswith(f"{script}:") for ln in lines), r.stderr
    assert [int(ln.split(":")[1]) for ln in lines] == [4, 5, 6, 7, 8, 9, 10]
