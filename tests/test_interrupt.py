"""Ctrl-C stops the long Rust loops (issue 13): a map, a reduction, a batch, the general engine.

Each case runs in a child interpreter that starts a call which would take minutes to hours and
sends itself SIGINT once the call is under way; the call must raise ``KeyboardInterrupt`` (the
child prints what it caught). A loop that deferred Ctrl-C until it returned would run into the
subprocess timeout instead, so a regression fails rather than hangs.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

CHILD = textwrap.dedent("""
    import os, signal, sys, threading, time
    import numpy as np
    import planar2t as p2t
    from planar2t import family, mechanism
    d = p2t.Design.paper()
    calls = {{
        "nodes": lambda: p2t.global_indices(d, p2t.Grid((0, 195), (0, 100), 2e-4), path="nodes"),
        "map": lambda: p2t.workspace(d, p2t.Grid((0, 195), (0, 100), 0.0128)),
        "batch": lambda: [p2t.ik_batch(d, pts, out=out) for _ in range(10**6)],
        "per_pose": lambda: [p2t.lci_batch(d, pts).ok.all() for _ in range(10**6)],
        "mechanism": lambda: mechanism.global_indices(
            family.dimension(family.topologies("fig3")[1]), p2t.Grid((0, 195), (0, 100), 0.01)),
    }}
    if "{case}" in ("batch", "per_pose"):
        pts = np.column_stack([np.full(2**22, 97.5), np.full(2**22, 80.0)])
        out = p2t.ik_batch(d, pts)
    started = threading.Event()

    def interrupt():
        started.wait()
        time.sleep(0.3)  # into the call
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt, daemon=True).start()
    try:
        started.set()
        calls["{case}"]()
    except KeyboardInterrupt:
        print("KeyboardInterrupt")
        sys.exit(0)
    print("the call ran to completion")
""")


@pytest.mark.parametrize("case", ["nodes", "map", "batch", "per_pose", "mechanism"])
def test_ctrl_c_stops_a_long_call(case: str) -> None:
    r = subprocess.run([sys.executable, "-c", CHILD.format(case=case)], capture_output=True,
                       text=True, timeout=300)
    assert (r.returncode, r.stdout.strip()) == (0, "KeyboardInterrupt"), r.stderr
    assert "PanicException" not in r.stderr


def test_absurd_reductions_are_refused_up_front() -> None:
    import planar2t as p2t

    d = p2t.Design.paper()
    with pytest.raises(ValueError, match=r"reduction over every node .* path=\"rows\""):
        p2t.global_indices(d, p2t.Grid((0, 195), (0, 100), 1e-5), path="nodes")
    # The same grid by rows is one evaluation per row: accepted.
    assert p2t.global_indices(d, p2t.Grid((0, 195), (0, 100), 1e-5)).poses > 0


def test_ctrl_c_in_a_long_cli_computation_is_130_and_one_line() -> None:
    # The case: a map of 1.2e8 nodes; Ctrl-C once the command has started.
    import signal
    import time

    launch = ("import signal, sys\n"
              "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
              "from planar2t.cli import main\n"
              "print('ready', file=sys.stderr, flush=True)\n"
              "sys.exit(main(sys.argv[1:]))\n")
    proc = subprocess.Popen([sys.executable, "-c", launch, "workspace", "--step", "0.0128"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stderr is not None and proc.stderr.readline() == "ready\n"  # in main() now
        time.sleep(0.5)  # where the signal lands, not whether the test passes: any moment is 130
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=300)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert (proc.returncode, err.strip().splitlines()) == (130, ["planar2t: interrupted by SIGINT"])
