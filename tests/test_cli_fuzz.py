"""Random command lines for the quick analysis commands: `main()` always returns a documented
exit code, and a failure is exactly one line on stderr starting with "planar2t: " (issue 13)."""

from __future__ import annotations

import contextlib
import io
import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from planar2t.cli import main

NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-10**30, 10**30).map(str),
    st.sampled_from(["110", "90", "66.4", "-0", "1e308", "-1e308", "5e-324", "nan", "inf", "-inf",
                     "abc", "", " ", "0x10", "1_0", "١٢"]),
)


@pytest.fixture(scope="module")
def design_files(tmp_path_factory: pytest.TempPathFactory) -> list[str]:
    d = tmp_path_factory.mktemp("designs")
    (d / "ok.toml").write_text("L2 = 101\nL4 = 99\n")
    (d / "negative.toml").write_text("L2 = -3\n")
    (d / "empty.toml").write_text("")
    (d / "junk.toml").write_bytes(b"\xff\xfe[[[\n")
    (d / "folder.toml").mkdir()
    return [str(d / n) for n in ("ok.toml", "negative.toml", "empty.toml", "junk.toml", "folder.toml",
                                 "missing.toml")]


def _argv(design_files: list[str]) -> st.SearchStrategy[list[str]]:
    option = st.one_of(
        st.just(["--json"]),
        st.tuples(st.just("--design"), st.sampled_from(design_files)).map(list),
        st.tuples(st.just("--mode"), st.sampled_from(["up", "down", "sideways"])).map(list),
        st.tuples(st.just("--tol"), NUMBERS).map(list),
        st.sampled_from([["--unknown"], ["-x"], ["--"], ["--design"]]),
    )
    command = st.one_of(
        st.tuples(st.sampled_from(["ik", "fk", "singularity"]), st.lists(NUMBERS, max_size=3)),
        st.tuples(st.just("design"), st.lists(st.sampled_from(["show", "check", "list"]), max_size=2)),
    )
    return st.tuples(command, st.lists(option, max_size=3)).map(
        lambda c: [c[0][0], *c[0][1], *(t for o in c[1] for t in o)])


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_every_command_line_gets_a_documented_code_and_one_line(design_files: list[str],
                                                                data: st.DataObject) -> None:
    argv = data.draw(_argv(design_files))
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    assert rc in (0, 2, 3), (argv, rc, err.getvalue())
    if rc == 0:
        assert err.getvalue() == "", (argv, err.getvalue())
    else:
        lines = err.getvalue().splitlines()
        assert len(lines) == 1, (argv, err.getvalue())
        options = argv[:argv.index("--")] if "--" in argv else argv  # after "--": arguments
        if "--json" in options:  # the failure as a JSON object (issue 16), its kind matching the code
            assert json.loads(lines[0])["error"] == {2: "bad_input", 3: "unreachable"}[rc], argv
        else:
            assert lines[0].startswith("planar2t: "), (argv, err.getvalue())
