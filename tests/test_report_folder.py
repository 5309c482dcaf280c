"""Where the report may write (`planar2t.report.prepare_folder`): a new or empty folder, one it
marked before, another only with force; never over its design input or a design.toml it did not
write; nothing of the user's is ever changed or deleted (issue 13)."""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import planar2t as p2t
from planar2t.design import design_to_toml
from planar2t.report import MARKER, ReportFolderError, _write_design, build_report, prepare_folder


def _files(root: Path) -> dict[Path, bytes]:
    return {p: p.read_bytes() for p in root.rglob("*") if p.is_file() and not p.is_symlink()}


def test_a_new_folder_is_made_and_marked_with_the_version(tmp_path: Path) -> None:
    out = prepare_folder(tmp_path / "a" / "report")
    marker = json.loads((out / MARKER).read_text())
    assert marker == {"planar2t": p2t.__version__, "design.toml": []}
    assert prepare_folder(out) == out  # its own: accepted again, without force


def test_a_folder_with_files_and_no_marker_needs_force_and_keeps_them(tmp_path: Path) -> None:
    (tmp_path / "index.html").write_text("mine")
    with pytest.raises(ReportFolderError, match="not empty.*--force"):
        prepare_folder(tmp_path)
    assert not (tmp_path / MARKER).exists()
    prepare_folder(tmp_path, force=True)
    assert (tmp_path / MARKER).exists() and (tmp_path / "index.html").read_text() == "mine"


def test_its_own_design_toml_is_vouched_for_and_an_edited_one_refused(tmp_path: Path) -> None:
    out = prepare_folder(tmp_path / "r")
    _write_design(out, design_to_toml(p2t.Design.paper()))
    prepare_folder(out)  # the design.toml it wrote
    (out / "design.toml").write_text("# my prototype, as built\nL2 = 100.1\n")
    for force in (False, True):
        with pytest.raises(ReportFolderError, match="design.toml.*not a design file the report wrote"):
            prepare_folder(out, force=force)
    assert (out / "design.toml").read_text().startswith("# my prototype")


def test_writing_design_toml_replaces_a_link_rather_than_writing_through_it(tmp_path: Path) -> None:
    out = prepare_folder(tmp_path / "r")
    _write_design(out, "L2 = 100.0\n")
    mine = tmp_path / "mine.toml"
    os.link(out / "design.toml", mine)  # the user keeps a hard link to the report's copy
    _write_design(out, "L2 = 120.0\n")
    assert mine.read_text() == "L2 = 100.0\n" and (out / "design.toml").read_text() == "L2 = 120.0\n"


@pytest.mark.parametrize("how", ["inside", "deep-inside", "hard-link", "symlink"])
def test_a_folder_holding_the_design_input_is_refused_even_with_force(tmp_path: Path, how: str) -> None:
    out = prepare_folder(tmp_path / "r")
    design = tmp_path / "mine.toml"
    if how == "inside":
        design = out / "mine.toml"
    elif how == "deep-inside":
        (out / "family" / "mechanisms").mkdir(parents=True)
        design = out / "family" / "mechanisms" / "mine.toml"
    design.write_text("L2 = 101  # mine\n")
    if how == "hard-link":
        os.link(design, out / "index.html")
    elif how == "symlink":
        (out / "report.md").symlink_to(design)
    with pytest.raises(ReportFolderError, match="holds the design file"):
        prepare_folder(out, force=True, design_file=design)
    assert design.read_text() == "L2 = 101  # mine\n"


def test_build_report_refuses_before_computing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import planar2t.report

    def computed(*args: object) -> None:
        raise AssertionError("computed before refusing")

    monkeypatch.setattr(planar2t.report, "place_circle", computed)
    monkeypatch.chdir(tmp_path)
    for out in ("", "  "):
        with pytest.raises(ReportFolderError, match="--out"):
            build_report(out)
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------------------------
# Fuzz: random folders against the rules

NAMES = ["index.html", "report.md", "notes.txt", "design.toml", "mine.toml", "family/compare.md",
         "family/mechanisms/PPa-PPa.toml", "synthesis/fig2.svg", "deep/a/b/c.toml"]


@settings(max_examples=150, deadline=None)
@given(
    kind=st.sampled_from(["absent", "empty", "marked", "foreign"]),
    names=st.sets(st.sampled_from(NAMES), max_size=5),
    design_at=st.sampled_from(["none", "outside", "in-folder", "hard-link", "symlink"]),
    vouched=st.booleans(),
    force=st.booleans(),
)
def test_random_folders_follow_the_rules(kind: str, names: set[str], design_at: str, vouched: bool,
                                         force: bool) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        out = root / "out"
        design: Path | None = None if design_at == "none" else root / "user.toml"
        if design is not None:
            design.write_text("L2 = 101  # mine\n")
        if kind != "absent":
            out.mkdir()
            for n in names if kind in ("marked", "foreign") else ():
                (out / n).parent.mkdir(parents=True, exist_ok=True)
                (out / n).write_text(f"the user's {n}")
        if kind == "marked":
            h = hashlib.sha256((out / "design.toml").read_bytes()).hexdigest() if (
                "design.toml" in names and vouched) else "0" * 64
            (out / MARKER).write_text(json.dumps({"planar2t": "0", "design.toml": [h]}))
        held = None
        if design is not None and design_at != "outside" and kind != "absent":
            held = out / "deep" / "a" / "user.toml" if design_at == "in-folder" else out / "held.toml"
            held.parent.mkdir(parents=True, exist_ok=True)
            if design_at == "in-folder":
                design.replace(held)
                design = held
            elif design_at == "hard-link":
                os.link(design, held)
            else:
                held.symlink_to(design)
        before = _files(root)
        populated = any(out.iterdir()) if out.is_dir() else False
        must_refuse = (
            (kind == "foreign" and populated and not force)
            or held is not None
            or ("design.toml" in names and kind in ("marked", "foreign")
                and not (kind == "marked" and vouched))
        )
        try:
            prepare_folder(out, force=force, design_file=design)
            refused = False
        except ReportFolderError:
            refused = True
        assert refused == must_refuse
        after = _files(root)
        # Nothing of the user's changed or went away; only the marker may have appeared.
        assert {p: b for p, b in after.items() if p.name != MARKER} == {
            p: b for p, b in before.items() if p.name != MARKER}
        if kind == "marked":
            assert after[out / MARKER] == before[out / MARKER]
        if not refused:
            assert (out / MARKER).is_file()
