"""Fuzzing the readers of user files: any design file, sweep config or damaged results file gives
a valid object, or a ValueError/TypeError naming the file (never another exception, never a
changed file)."""

from __future__ import annotations

import datetime as dt
from pathlib import Path

import numpy as np
import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import planar2t as p2t
from planar2t import sweeps as sw
from planar2t.design import DEG_KEYS, KEYS
from planar2t.exploration_cli import SweepConfig, load_config

_numbers = st.one_of(
    st.floats(),  # NaN and ±inf included
    st.integers(-(2**80), 2**80),
    st.sampled_from([0, 1, 22.5, 100, 195, -22.5, 1e-300, 1e300, 2**31, 2**63, 10**400, -(10**400)]),
)
_scalars = st.one_of(_numbers, st.booleans(), st.text(max_size=6), st.dates(min_value=dt.date(2000, 1, 1)))
_values = st.recursive(
    _scalars,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=4), inner, max_size=3),
    max_leaves=8,
)
_pairs = st.lists(_numbers, min_size=2, max_size=2)
_odd = st.one_of(_values, _pairs)  # anything, for any key
_by_kind = {
    "length": _numbers,
    "range": _pairs,
    "planes": st.lists(st.integers(-(2**40), 2**40) | st.sampled_from([0, 1]), min_size=2, max_size=2),
}
# Mostly plausible values for the design's own keys (so that the Design's rules are reached),
# sometimes anything, and unknown keys.
_design_docs = st.tuples(
    st.fixed_dictionaries({}, optional={
        **{k: st.one_of(_by_kind[kind], _by_kind[kind], _odd) for k, kind in KEYS.items()},
        **{k: _pairs | _odd for k in DEG_KEYS},
        "name": st.one_of(st.text(max_size=8), st.text(max_size=8), _odd),
        "description": st.one_of(st.text(max_size=8), st.text(max_size=8), _odd),
    }),
    st.sampled_from([None] * 6 + ["rod_diam", "L7"]),
    _odd,
).map(lambda t: t[0] if t[1] is None else {**t[0], t[1]: t[2]})

def _damage(doc: bytes, data: st.DataObject) -> tuple[str, bytes]:
    """How ``doc`` was damaged, and the result: as it is, cut, a byte changed or random bytes
    inserted."""
    how = data.draw(st.sampled_from(["as is"] * 5 + ["cut", "byte", "insert"]))
    if how == "as is" or not doc:
        return "as is", doc
    at = data.draw(st.integers(0, len(doc) - 1))
    if how == "cut":
        return how, doc[:at]
    if how == "byte":
        return how, doc[:at] + bytes([data.draw(st.integers(0, 255))]) + doc[at + 1:]
    return how, doc[:at] + data.draw(st.binary(max_size=8)) + doc[at:]


def _message_names(e: Exception, path: Path, what: str) -> None:
    msg = str(e)
    assert msg.startswith(f"{what} {str(path)!r}: ") or msg.startswith(f"{what} {str(path)!r} "), msg
    assert "\n" not in msg and len(msg) < 1000, msg


@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(doc=_design_docs, raw=st.binary(max_size=64), data=st.data())
def test_any_design_file_gives_a_design_or_an_error_naming_the_file(tmp_path, doc, raw, data) -> None:
    text = raw if data.draw(st.booleans(), label="random bytes") else _damage(tomli_w.dumps(doc).encode(),
                                                                               data)[1]
    f = tmp_path / "d.toml"
    f.write_bytes(text)
    try:
        d = p2t.load_design(f)
    except (ValueError, TypeError) as e:
        _message_names(e, f, "design file")
        return
    assert isinstance(d, p2t.Design)


_counts = st.one_of(
    st.sampled_from([0, 1, 2, 3, -1, 10**7, 2**63, 2**70]), st.floats(), st.booleans(), st.text(max_size=2))

#: A valid config; each example changes, removes or adds a few of its entries.
_VALID = {
    "sampling": {"method": "grid", "n": 4, "seed": 0},
    "parameters": {"L2": {"range": [90, 130], "num": 3}, "L3": {"values": [15, 22.5]}},
    "constraints": {"L4": "L2", "L5": "L3"},
    "base": {"L1": 195},
    "grid": {"step": 2.0, "x_anchor": 0.5, "y_max": 95},
    "objectives": {"area_mm2": "max", "GEC_Tx": "min"},
    "executor": {"kind": "inprocess", "chunksize": 2, "workers": 2},
}
_replacements = st.one_of(
    _values, _pairs, _counts,
    st.sampled_from(["grid", "lhs", "sobol", "min", "max", "maximum", "processes", "dask", "L2", "-L3",
                     "L2 / 0", "1 / 0", "2 * L2", "L9", "__import__('os')", "((L2", "L4", "local"]),
    st.fixed_dictionaries({}, optional={"values": st.lists(_numbers, max_size=3), "range": _pairs,
                                        "num": _counts}),
)


def _paths(cfg: dict, prefix: tuple = ()) -> list[tuple]:
    out = []
    for k, v in cfg.items():
        out.append((*prefix, k))
        if isinstance(v, dict):
            out.extend(_paths(v, (*prefix, k)))
    return out


def _mutated(data: st.DataObject) -> dict:
    cfg = {k: {kk: (dict(vv) if isinstance(vv, dict) else vv) for kk, vv in v.items()}
           for k, v in _VALID.items()}
    for _ in range(data.draw(st.integers(1, 3), label="changes")):
        path = data.draw(st.sampled_from(_paths(cfg)), label="where")
        *parents, key = path
        node = cfg
        for p in parents:
            node = node[p]
        how = data.draw(st.sampled_from(["replace", "remove", "add"]), label="how")
        if how == "replace":
            node[key] = data.draw(_replacements, label="value")
        elif how == "remove":
            del node[key]
        elif isinstance(node, dict):
            new = data.draw(st.sampled_from(["L1", "L6", "rod_diameter", "mean_LCI", "nmu", "stpe",
                                             "objective", "address", "connect_timeout", "x"]), label="key")
            node[new] = data.draw(_replacements, label="new value")
        if not isinstance(node, dict):
            break
    return cfg

@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(raw=st.binary(max_size=64), data=st.data())
def test_any_sweep_config_gives_a_config_or_an_error_naming_the_file(tmp_path, raw, data) -> None:
    text = raw if data.draw(st.integers(0, 9), label="random bytes") == 0 else _damage(
        tomli_w.dumps(_mutated(data)).encode(), data)[1]
    f = tmp_path / "sweep.toml"
    f.write_bytes(text)
    try:
        c = load_config(f)
    except (ValueError, TypeError) as e:
        _message_names(e, f, "config file")
        return
    assert isinstance(c, SweepConfig) and 1 <= len(c.samples) <= sw.MAX_DESIGNS


_GRID = sw.GridSpec(step=2.0, y_max=95.0)
_SAMPLES = sw.grid_designs({"L2": [90.0, 110.0, 130.0], "L3": [15.0, 22.5]}, constraints={"L4": "L2"})


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> tuple[bytes, dict[str, np.ndarray]]:
    f = tmp_path_factory.mktemp("results") / "r.jsonl"
    table = sw.sweep(_SAMPLES, _GRID, ["poses", "GEC_Tx", "mean_LCI"], chunksize=2, results_file=f)
    return f.read_bytes(), table


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_a_damaged_results_file_resumes_to_the_same_table_or_is_refused_untouched(tmp_path, finished,
                                                                                 data) -> None:
    text, reference = finished
    lines = text.splitlines(keepends=True)
    how = data.draw(st.sampled_from(["damage", "drop line", "repeat line", "swap lines"]))
    if how == "damage":
        how, damaged = _damage(text, data)
    else:
        k = data.draw(st.integers(0, len(lines) - 1))
        j = data.draw(st.integers(0, len(lines) - 1))
        if how == "drop line":
            damaged = b"".join(lines[:k] + lines[k + 1:])
        elif how == "repeat line":
            damaged = b"".join(lines[:k] + [lines[k]] + lines[k:])
        else:
            lines[k], lines[j] = lines[j], lines[k]
            damaged = b"".join(lines)
    f = tmp_path / "r.jsonl"
    f.write_bytes(damaged)
    try:
        table = sw.sweep(_SAMPLES, _GRID, ["poses", "GEC_Tx", "mean_LCI"], chunksize=2, results_file=f)
    except (ValueError, TypeError) as e:
        _message_names(e, f, "results file")
        assert f.read_bytes() == damaged
        return
    # Only a last line without its newline (a cut write) may go; every whole line stays.
    assert f.read_bytes().startswith(damaged[: damaged.rfind(b"\n") + 1])
    # A changed digit still parses (the file has no checksums): then only the shape is known.
    same = how not in ("byte", "insert")
    for k, col in reference.items():
        assert table[k].shape == col.shape
        if same:
            np.testing.assert_array_equal(table[k], col, err_msg=k)
    assert f.read_bytes().endswith(b"\n")
    again = sw.sweep(_SAMPLES, _GRID, ["poses", "GEC_Tx", "mean_LCI"], chunksize=2, results_file=f)
    for k, col in table.items():
        np.testing.assert_array_equal(again[k], col, err_msg=k)
