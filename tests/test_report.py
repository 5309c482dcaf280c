"""The main job: `planar2t report` on the prototype, on a design off by 0.1 mm (the failing path),
on other designs and on a design without workspace, and its page in a real browser (headless Chromium)."""

from __future__ import annotations

import hashlib
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import planar2t as p2t
from planar2t.report import build_report, prepare_folder

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def prototype_report(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("report")
    r = _cli("report", "--out", str(out), "--json")
    assert r.returncode == 0, r.stdout + r.stderr
    summary = json.loads(r.stdout)
    # Only the numbers printed in the paper count: 21 (Sec. II counts, Sec. IV-B–D, Sec. V).
    assert summary["missed"] == [] and summary["reproduced"] == summary["published"] == 21
    assert summary["compared_with_paper"] is True
    assert "[1/" in r.stderr  # the progress display
    return out


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "planar2t.cli", *args], capture_output=True, text=True,
                          timeout=600)


def _images(html: str) -> list[str]:
    return re.findall(r'<img src="([^"]+)"', html)


def test_every_file_exists_and_every_image_is_valid(prototype_report: Path) -> None:
    html = (prototype_report / "index.html").read_text()
    md = (prototype_report / "report.md").read_text()
    images = _images(html)
    assert len(images) >= 8
    for name in images:
        data = (prototype_report / name).read_bytes()
        assert data.startswith((PNG, b"GIF")) or b"<svg" in data[:3000], name
        assert len(data) > 5000, name
        assert f"]({name})" in md
        if name.endswith(".svg"):  # the page embeds SVG, with a PNG beside it for other uses
            assert (prototype_report / name).with_suffix(".png").read_bytes().startswith(PNG)
    for link in re.findall(r'<a href="([^"#]+)"', html):
        assert (prototype_report / link).exists(), link
    for section in ("Kinematics", "Singularities", "Workspace", "Dexterity", "error indices", "Errata"):
        assert section in html and section in md


def test_the_report_marks_its_folder_and_vouches_for_its_design_toml(prototype_report: Path) -> None:
    marker = json.loads((prototype_report / ".planar2t-report").read_text())
    digest = hashlib.sha256((prototype_report / "design.toml").read_bytes()).hexdigest()
    assert marker["planar2t"] == p2t.__version__ and marker["design.toml"] == [digest]
    assert prepare_folder(prototype_report) == prototype_report  # a later run may write into it


def test_every_key_and_column_is_one_name(prototype_report: Path) -> None:
    # planar2t.names: JSON keys and CSV headers use the keys, never 0.1's spellings ("LER_Tx/Ty").
    from planar2t.names import DEPRECATED

    seen: set[str] = set()

    def keys(o: object) -> None:
        if isinstance(o, dict):
            seen.update(o)
            for v in o.values():
                keys(v)
        elif isinstance(o, list):
            for v in o:
                keys(v)

    for f in prototype_report.rglob("*.json"):
        keys(json.loads(f.read_text(encoding="utf-8")))
    for f in prototype_report.rglob("*.csv"):
        header = next(ln for ln in f.read_text(encoding="utf-8").splitlines() if not ln.startswith("#"))
        seen.update(header.split(","))
    assert "GER_TxTy" in seen and "LER_TxTy" in seen
    assert not seen & set(DEPRECATED), seen & set(DEPRECATED)
    assert not {k for k in seen if "/" in k}


def test_the_headline_counts_only_printed_numbers(prototype_report: Path) -> None:
    md = (prototype_report / "report.md").read_text()
    assert "**21 of 21 published numbers reproduced**" in md
    checks = json.loads((prototype_report / "checks.json").read_text())
    kinds = [c["kind"] for c in checks]
    assert kinds.count("paper") == 21 and {"reference", "consistency", "statement"} <= set(kinds)
    for c in checks:
        assert {"kind", "item", "location", "published", "computed", "tolerance", "within",
                "reading"} <= set(c)
        assert c["within"] is True, c
    # The reference values (pose counts, exact bounds and areas) are not labelled as published.
    ref = {c["item"]: c for c in checks if c["kind"] == "reference"}
    assert ref["area (mm²)"]["published"] is None and round(ref["area (mm²)"]["computed"], 2) == 1251.10
    printed = {c["published"] for c in checks if c["kind"] == "paper"}
    assert not {"1059", "66.1438", "97.4359", "1251.10", "1017.83"} & printed
    # The sides statement of Sec. V comes from the experiment's path.
    assert any(c["kind"] == "statement" and "left and right" in c["item"] for c in checks)
    assert "docs/errata.md" in md and "shared/" not in md


def test_a_design_off_by_a_tenth_fails_the_report(tmp_path: Path) -> None:
    # The failing path: the prototype with its rods 0.1 mm long, compared with the paper.
    f = tmp_path / "off.toml"
    p2t.save_design(p2t.Design.paper().replace(L2=100.1, L4=100.1), f)
    out = tmp_path / "report"
    r = _cli("report", "--design", str(f), "--compare-with-paper", "--out", str(out), "--quiet")
    assert r.returncode == 1, r.stdout + r.stderr
    assert "Traceback" not in r.stderr
    missed = [line for line in r.stderr.splitlines() if line.startswith("MISSED")]
    assert any("GEC(Tx)" in line and "Sec. IV-D, eq. 35" in line for line in missed), r.stderr
    assert re.search(r"\d+ of 21 published numbers reproduced", r.stdout)
    md = (out / "report.md").read_text()
    assert "**Missed**" in md and "| NO |" in md
    checks = json.loads((out / "checks.json").read_text())
    assert {c["item"] for c in checks if c["within"] is False} >= {"GEC(Tx)", "GER(Tx/Ty)"}


def test_report_for_the_design_with_longer_rods(tmp_path: Path) -> None:
    # L2 = L4 = 110: `design check` accepts it; the paper's circle start (110, 90) lies outside its
    # workspace, so the circle is placed inside it.
    f = tmp_path / "long.toml"
    f.write_text("L2 = 110\nL4 = 110\n")
    assert _cli("design", "check", str(f)).returncode == 0
    out = tmp_path / "report"
    r = _cli("report", "--design", str(f), "--out", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    assert "no published numbers for this design" in r.stdout
    md = (out / "report.md").read_text()
    assert "**No published numbers for this design**" in md and "of 7" not in md
    assert "best-LECI height" in md  # the circle's placement is printed
    exp = json.loads((out / "experiment.json").read_text())
    d = p2t.load_design(out / "design.toml")
    assert d == p2t.Design(L2=110.0, L4=110.0)
    x0, y0 = exp["circle"]["start"]
    assert p2t.ik(d, x0, y0 - exp["circle"]["radius"]).x_A5 > 0  # the centre is reachable


@pytest.mark.parametrize(
    "design",
    [
        p2t.Design(L1=200.0, L2=100.0, L3=22.5, L4=110.0, L5=20.0, L6=-21.0),
        p2t.Design(L1=250.0, L2=110.0, L4=95.0, L3=20.0, L5=18.0, L6=4.0, limb_planes=(0, 0)),
        p2t.Design(L1=220.0, L2=90.0, L4=130.0),
    ],
    ids=["asymmetric", "coplanar-short-L4", "L2-90-L4-130"],
)
def test_report_for_asymmetric_designs(tmp_path: Path, design: p2t.Design) -> None:
    r = build_report(tmp_path, design, quiet=True, time_scale=5.0)
    assert not r.compared and r.published == 4 and not r.missed
    paper = [c for c in r.checks if c.kind == "paper" and c.published is None]
    assert paper and all(c.within is None for c in paper)
    html = (tmp_path / "index.html").read_text()
    assert "No published numbers for this design" in html and "n/a" in html
    assert "Traceback" not in html
    assert p2t.load_design(tmp_path / "design.toml") == design
    exp = json.loads((tmp_path / "experiment.json").read_text())
    assert 0 < exp["circle"]["radius"] <= 1.0 and exp["open"]["steps"] == 73


def test_a_design_without_workspace_is_a_clear_error(tmp_path: Path) -> None:
    f = tmp_path / "none.toml"
    f.write_text("L2 = 20\n")  # c = sqrt(L2² − y²) ≤ 20 < L3: the sliders would collide everywhere
    r = _cli("report", "--design", str(f), "--out", str(tmp_path / "r"))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.count("\n") == 1 and "no pose" in r.stderr


def test_page_renders_in_a_real_browser(prototype_report: Path, tmp_path: Path, browser: str) -> None:
    exe = browser
    # A copy of the page beside its images, with a script that records every image's natural size.
    probe = prototype_report / "_probe.html"
    probe.write_text((prototype_report / "index.html").read_text().replace(
        "</body>",
        "<script>window.addEventListener('load', () => { const d = document.createElement('pre');"
        " d.id = 'probe'; d.textContent = JSON.stringify([...document.images].map("
        "i => [i.getAttribute('src'), i.naturalWidth])); document.body.appendChild(d); });</script></body>"))
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files"]
    dom = subprocess.run([exe, *flags, "--virtual-time-budget=10000", "--dump-dom", probe.as_uri()],
                         capture_output=True, text=True, timeout=120).stdout
    probe.unlink()
    m = re.search(r'<pre id="probe">(.*?)</pre>', dom, re.S)
    assert m, dom[-2000:]
    sizes = json.loads(m.group(1).replace("&quot;", '"'))
    assert len(sizes) >= 8 and all(w > 0 for _, w in sizes), sizes
    shot = tmp_path / "page.png"
    subprocess.run([exe, *flags, f"--screenshot={shot}", "--window-size=1200,2400",
                    (prototype_report / "index.html").as_uri()], capture_output=True, timeout=120)
    import matplotlib.image as mpimg

    pixels = mpimg.imread(shot)
    assert pixels.shape[0] > 1000 and float(np.std(pixels)) > 0.05, "the screenshot is blank"


def test_an_unwritable_folder_is_one_line_and_exit_2(tmp_path: Path) -> None:
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    r = _cli("report", "--out", str(blocker / "report"), "--quiet")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.startswith(f"planar2t: error: cannot write {blocker / 'report'}: ")
    assert r.stderr.count("\n") == 1
