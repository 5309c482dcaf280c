"""Every path of the core gives the same answer: batch and scalar kinematics to the bit, rows and
nodes on every node (exact constraint ties included), `out=` and fresh outputs, one thread and
many; and a map too large for memory is a MemoryError, not an abort."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import planar2t as p2t

DESIGNS = {
    "paper": p2t.Design.paper(),
    "asymmetric-coplanar": p2t.Design(L1=220, L2=90, L3=15, L4=120, L5=25, L6=7, limb_planes=(0, 0)),
    "interfering": p2t.Design(L1=300, L2=100, L3=20, L4=100, L5=20, L6=3.0, limb_planes=(0, 0)),
}


def _points(d: p2t.Design, n: int, seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-5, d.L1 + 5, n), rng.uniform(-5, max(d.L2, d.L4) + 5, n)])


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal to the bit, NaN equal to NaN."""
    return bool(np.array_equal(a, b, equal_nan=True))


@pytest.mark.parametrize("name", DESIGNS)
@pytest.mark.parametrize("check_limits", [True, False])
def test_batch_ik_equals_scalar_ik_to_the_bit(name, check_limits):
    d = DESIGNS[name]
    pts = _points(d, 30000)  # above the parallel threshold
    b = p2t.ik_batch(d, pts, check_limits=check_limits)
    assert b.ok.sum() > 50
    for k in np.flatnonzero(b.ok)[:400]:
        s = p2t.ik(d, *pts[k], check_limits=check_limits)
        assert (s.x_A5, s.x_B5, s.theta1, s.theta2) == (b.x_A5[k], b.x_B5[k], b.theta1[k], b.theta2[k])
    for k in np.flatnonzero(~b.ok)[:200]:
        with pytest.raises(p2t.UnreachableError) as e:
            p2t.ik(d, *pts[k], check_limits=check_limits)
        assert e.value.reason == b.reason[k]


@pytest.mark.parametrize("name", DESIGNS)
def test_batch_fk_equals_scalar_fk_to_the_bit(name):
    d = DESIGNS[name]
    ik = p2t.ik_batch(d, _points(d, 6000), check_limits=False)
    q = np.column_stack([ik.x_A5, ik.x_B5])[ik.ok]
    for mode in ("up", "down"):
        b = p2t.fk_batch(d, q, mode=mode, check_limits=False)
        assert b.ok.all()
        for k in range(0, len(q), 37):
            s = p2t.fk(d, *q[k], mode=mode, check_limits=False)
            assert (s.x_P, s.y_P, s.theta1, s.theta2) == (b.x_P[k], b.y_P[k], b.theta1[k], b.theta2[k])


def test_out_is_filled_in_place():
    d = p2t.Design.paper()
    pts = _points(d, 10000)
    fresh = p2t.ik_batch(d, pts)
    out = p2t.ik_batch(d, pts[::-1].copy())
    again = p2t.ik_batch(d, pts, out=out)
    assert again is out
    for f in ("x_A5", "x_B5", "theta1", "theta2", "reason"):
        assert _same(getattr(out, f), getattr(fresh, f))
    fk = p2t.fk_batch(d, np.column_stack([fresh.x_A5, fresh.x_B5])[fresh.ok])
    assert p2t.fk_batch(d, np.column_stack([fresh.x_A5, fresh.x_B5])[fresh.ok], out=fk) is fk


def test_bad_out_is_refused_by_name():
    d = p2t.Design.paper()
    pts = _points(d, 100)
    short = p2t.ik_batch(d, pts[:50])
    with pytest.raises(ValueError, match="out: arrays of lengths"):
        p2t.ik_batch(d, pts, out=short)
    with pytest.raises(TypeError, match="out must be an IKBatch"):
        p2t.ik_batch(d, pts, out=p2t.fk_batch(d, np.array([[66.4, 153.6]])))
    ro = p2t.ik_batch(d, pts)
    ro.x_A5.flags.writeable = False
    with pytest.raises(ValueError, match="out:"):
        p2t.ik_batch(d, pts, out=ro)
    twice = p2t.ik_batch(d, pts)
    shared = type(twice)(twice.x_A5, twice.x_A5, twice.theta1, twice.theta2, twice.reason)
    with pytest.raises(ValueError, match="distinct"):
        p2t.ik_batch(d, pts, out=shared)


def test_any_real_n_by_2_array_is_taken():
    d = p2t.Design.paper()
    pts = _points(d, 5000)
    ref = p2t.ik_batch(d, pts)
    variants = (np.asfortranarray(pts), np.repeat(pts, 2, axis=0)[::2], pts.astype(np.float32).astype(float))
    for variant in variants:
        v = p2t.ik_batch(d, variant)
        assert _same(v.x_A5, p2t.ik_batch(d, np.ascontiguousarray(variant)).x_A5)
    assert _same(p2t.ik_batch(d, np.asfortranarray(pts)).theta2, ref.theta2)
    ints = np.array([[110, 90], [97, 80]])
    assert _same(p2t.ik_batch(d, ints).x_B5, p2t.ik_batch(d, ints.astype(float)).x_B5)


def test_a_nan_input_is_named_with_its_row():
    d = p2t.Design.paper()
    pts = _points(d, 9000)
    pts[8191, 1] = np.nan
    with pytest.raises(ValueError, match=r"points\[8191, 1\] = NaN"):
        p2t.ik_batch(d, pts)


def test_solutions_are_small_immutable_values():
    d = p2t.Design.paper()
    s = p2t.ik(d, 110.0, 90.0)
    assert repr(s).startswith("IKSolution(x_A5=66.411")
    assert s == p2t.IKSolution(**s.to_dict()) and hash(s) == hash(p2t.IKSolution(**s.to_dict()))
    assert pickle.loads(pickle.dumps(s)) == s
    with pytest.raises(AttributeError):
        s.x_A5 = 0.0  # type: ignore[misc]
    f = p2t.fk(d, s.x_A5, s.x_B5)
    assert (f.x_P, f.y_P) == pytest.approx((110.0, 90.0), abs=1e-12)
    assert set(f.to_dict()) == {"x_P", "y_P", "theta1", "theta2"}
    assert p2t.ik(d, 110, 90) == s  # integers are taken as floats


def _tie_designs():
    """Designs built on exact ties (ERRATA-free geometry): capsules touching (2·L6 = D), a base
    gap of exactly L3 + L5, x_A5 = x_P — each at a height that is a node of the grid below."""

    @st.composite
    def build(draw):
        L = float(draw(st.integers(60, 140)))
        L3 = float(draw(st.integers(5, 30)))
        y = float(draw(st.integers(10, int(L) - 10)))
        c = float(np.sqrt((L - y) * (L + y)))
        kind = draw(st.sampled_from(["touch", "gap", "order"]))
        if kind == "touch":
            L6 = float(draw(st.integers(1, 4)))
            return p2t.Design(L1=3 * L + 4 * L3, L2=L, L3=L3, L6=L6, rod_diameter=2 * L6, limb_planes=(0, 0))
        L6 = -c if kind == "gap" else -L3 - c
        return p2t.Design(L1=3 * L + 4 * L3, L2=L, L3=L3, L6=L6, theta1_range=(0.0, np.pi),
                          theta2_range=(0.0, np.pi))

    return build()


@settings(max_examples=60, deadline=None)
@given(_tie_designs())
def test_rows_nodes_batch_and_scalar_agree_on_ties(d):
    g = p2t.Grid((0.0, d.L1), (0.0, d.L2), 1.0, 0.0, 0.0)
    rows = p2t.workspace(d, g, path="rows")
    nodes = p2t.workspace(d, g, path="nodes")
    assert np.array_equal(rows.reason, nodes.reason)
    for k, v in rows.maps.items():
        assert np.allclose(v, nodes.maps[k], rtol=1e-12, equal_nan=True), k
    X, Y = np.meshgrid(g.x, g.y)
    b = p2t.ik_batch(d, np.column_stack([X.ravel(), Y.ravel()]))
    assert np.array_equal(b.reason.reshape(rows.reason.shape), rows.reason)
    gr, gn = p2t.global_indices(d, g), p2t.global_indices(d, g, path="nodes")
    assert gr.poses == gn.poses == rows.poses


def test_the_issues_touching_capsules_agree():
    d = p2t.Design(L1=300, L2=100, L3=20, L4=100, L5=20, L6=2.0, limb_planes=(0, 0))
    g = p2t.Grid((0, 300), (0, 100), 0.7, 0.1, 0)
    r, n = p2t.workspace(d, g, path="rows"), p2t.workspace(d, g, path="nodes")
    assert np.array_equal(r.reason, n.reason) and r.poses > 0
    assert p2t.global_indices(d, g).poses == p2t.global_indices(d, g, path="nodes").poses == r.poses


@settings(max_examples=60, deadline=None)
@given(st.floats(1e-3, 1.0), st.floats(0.02, 0.5), st.floats(0.0, 1.0), st.booleans())
def test_tiny_designs_agree_node_for_node(scale, step, anchor, coplanar):
    # Issue 13: Design(L1=60, L2=L3=L4=L5=0.01, L6=-0.01) on a 0.2 step lost base_collision on
    # 211 nodes of the rows path; designs of millimetre fractions, on grids far coarser than them.
    d = p2t.Design(L1=60 * scale, L2=scale, L3=scale, L4=scale, L5=scale, L6=-scale,
                   rod_diameter=scale / 10, limb_planes=(0, 0 if coplanar else 1))
    g = p2t.design_grid(d, step=step * scale, x_anchor=anchor)
    r, n = p2t.workspace(d, g, path="rows"), p2t.workspace(d, g, path="nodes")
    assert np.array_equal(r.reason, n.reason)
    issue = p2t.Design(L1=60, L2=0.01, L3=0.01, L4=0.01, L5=0.01, L6=-0.01)
    g = p2t.design_grid(issue, step=0.2)
    assert np.array_equal(p2t.workspace(issue, g, path="rows").reason,
                          p2t.workspace(issue, g, path="nodes").reason)


def _run(code: str, **env: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          env={**os.environ, **env}, timeout=300)


def test_results_do_not_depend_on_the_thread_count():
    code = """
        import planar2t as p2t
        d = p2t.Design(L1=220, L2=90, L3=15, L4=120, L5=25, L6=7, limb_planes=(0, 1))
        for path in ("rows", "nodes"):
            g = p2t.global_indices(d, p2t.Grid((0, 220), (0, 90), 0.013), path=path)
            print(repr(g.to_dict()))
    """
    one, two = _run(code, RAYON_NUM_THREADS="1"), _run(code, RAYON_NUM_THREADS="2")
    assert one.returncode == 0 and two.returncode == 0, one.stderr + two.stderr
    assert one.stdout == two.stdout and one.stdout.count("poses") == 2


@pytest.mark.skipif(sys.platform != "linux", reason="RLIMIT_AS as Linux has it")
def test_a_map_beyond_memory_is_a_memory_error():
    # Under a 3 GiB address-space limit, a 13-field map at 0.01 mm (~21 GB) must be refused with
    # a MemoryError that names the bytes and what to do, and the interpreter must live on.
    code = """
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))
        import planar2t as p2t
        try:
            p2t.workspace(p2t.Design.paper(), p2t.Grid((0, 195), (0, 100), 0.01))
        except MemoryError as e:
            print("MemoryError:", e)
        print("alive", p2t.global_indices().poses)
    """
    r = _run(code, RAYON_NUM_THREADS="2")
    assert r.returncode == 0, r.stderr
    assert "MemoryError: could not allocate 21" in r.stdout and "coarser step" in r.stdout
    assert "global_indices()" in r.stdout and "alive 1059" in r.stdout
