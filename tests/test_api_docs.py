"""The API reference renders (pdoc, warnings as errors) and every public name is documented.

A public name is one in the ``__all__`` of planar2t, planar2t.dynamixel or planar2t.synthesis, or a
public function or class defined in one of the modules in ``MODULES``. Its docstring must be
NumPy-style: a summary line, and for a function a Parameters section (when it takes any), a
Returns or Yields section (Raises for a procedure returning None) and an Examples section with a
doctest. The examples themselves run in tests/test_doctests.py.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import re
import shlex
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Any

import pdoc
import pytest

PACKAGES = ["planar2t", "planar2t.dynamixel", "planar2t.synthesis"]
MODULES = [
    "planar2t.family",
    "planar2t.mechanism",
    "planar2t.optimise",
    "planar2t.pose_drawing",
    "planar2t.paper_figures",
    "planar2t.plotting",
    "planar2t.plotting_family",
    "planar2t.plotting_experiment",
    "planar2t.animation",
    "planar2t.names",
    "planar2t.results",
    "planar2t.sweeps",
]

# Names whose docstring cannot follow the pattern; each says why.
EXEMPT: set[str] = set()

STUB = Path(importlib.util.find_spec("planar2t").origin).parent / "_core.pyi"  # type: ignore[arg-type,union-attr]


def _stub_docstrings() -> dict[str, str]:
    """Docstrings of the stub's top-level classes and functions, by name (the extension's own
    docstrings come from Rust; the stub's are the ones pdoc shows)."""
    tree = ast.parse(STUB.read_text(encoding="utf-8"))
    return {n.name: inspect.cleandoc(ast.get_docstring(n) or "")
            for n in tree.body if isinstance(n, ast.ClassDef | ast.FunctionDef)}


def public_objects() -> dict[str, Any]:
    """Every public function and class, by the name a user reaches it under."""
    found: dict[str, Any] = {}
    for name in PACKAGES:
        pkg = importlib.import_module(name)
        for attr in pkg.__all__:
            found[f"{name}.{attr}"] = getattr(pkg, attr)
    for name in MODULES:
        mod = importlib.import_module(name)
        for attr, obj in vars(mod).items():
            if not attr.startswith("_") and getattr(obj, "__module__", None) == name:
                found[f"{name}.{attr}"] = obj
    return {k: v for k, v in found.items() if inspect.isclass(v) or inspect.isroutine(v)}


def _home(obj: Any) -> str:
    return getattr(obj, "__module__", "") or ""


def _section(doc: str, title: str) -> bool:
    return re.search(rf"^{title}\n-{{3,}}$", doc, re.M) is not None


def problems(qualname: str, obj: Any, doc: str) -> list[str]:
    """What the docstring of ``obj`` lacks."""
    if not doc.strip():
        return [f"{qualname}: no docstring"]
    lacks: list[str] = []
    if not doc.splitlines()[0].strip():
        lacks.append("a summary line")
    if inspect.isroutine(obj):
        try:
            sig = inspect.signature(obj)
        except (TypeError, ValueError):
            sig = None
        if sig is not None:
            params = [p for p in sig.parameters if p not in ("self", "cls")]
            if params and not _section(doc, "Parameters"):
                lacks.append("Parameters")
            procedure = sig.return_annotation in (None, "None")
            outcome = ("Returns", "Yields") + (("Raises",) if procedure else ())
            if not any(_section(doc, t) for t in outcome):
                lacks.append("/".join(outcome))
    if inspect.isroutine(obj) or inspect.isclass(obj) and not issubclass(obj, BaseException):
        if not _section(doc, "Examples") or ">>>" not in doc:
            lacks.append("Examples with a doctest")
    return [f"{qualname}: lacks {', '.join(lacks)}"] if lacks else []


def test_public_names_have_numpy_docstrings() -> None:
    stub = _stub_docstrings()
    missing: list[str] = []
    checked = 0
    for qualname, obj in sorted(public_objects().items()):
        name = getattr(obj, "__name__", "")
        # The extension's classes report the package they are re-exported from as their module.
        core = _home(obj) in ("planar2t._core", "planar2t") and name in stub
        if qualname in EXEMPT:
            continue
        doc = stub[name] if core else inspect.getdoc(obj) or ""
        checked += 1
        missing += problems(qualname, obj, doc)
    assert checked >= 100, checked  # the walk must not shrink unnoticed
    assert not missing, f"{len(missing)} of {checked} public names lack docs:\n" + "\n".join(missing)


def test_public_methods_have_a_summary() -> None:
    # Methods and properties of the checked classes: a summary line at least (their class's
    # docstring carries the example).
    stub = _stub_docstrings()
    missing, checked = [], 0
    for qualname, cls in sorted(public_objects().items()):
        home = _home(cls)
        core = home in ("planar2t._core", "planar2t") and cls.__name__ in stub
        if not inspect.isclass(cls) or core:
            continue
        for attr, member in vars(cls).items():
            f = member.fget if isinstance(member, property) else getattr(member, "__func__", member)
            if attr.startswith("_") or not inspect.isfunction(f):
                continue
            checked += 1
            if not (f.__doc__ or "").strip():
                missing.append(f"{qualname}.{attr}")
    assert checked >= 150, checked
    assert not missing, "public methods without a docstring: " + ", ".join(missing)


def test_stub_docstrings_cover_every_public_stub_name() -> None:
    missing = [n for n, d in _stub_docstrings().items() if not n.startswith("_") and not d]
    assert not missing, "_core.pyi names without a docstring: " + ", ".join(missing)


def test_problems_reports_a_bare_function() -> None:
    def bare(x: float) -> float:
        """Double x."""
        return 2 * x

    assert problems("bare", bare, inspect.getdoc(bare) or "") == [
        "bare: lacks Parameters, Returns/Yields, Examples with a doctest"]


# --- the rendered reference -------------------------------------------------------------------

# The extension's page is built from its stub (pdoc reads the stub's docstrings for the module it
# documents, not for the names planar2t re-exports); the modules planar2t's __all__ does not name
# are given one by one.
PDOC_SPECS = ["planar2t", "planar2t.dynamixel", "planar2t._core", "planar2t.names", "planar2t.sweeps",
              "planar2t.optimise", "planar2t.plotting", "planar2t.plotting_family",
              "planar2t.plotting_experiment", "planar2t.animation", "planar2t.pose_drawing",
              "planar2t.paper_figures"]


def build_reference(out: Path, specs: list[str]) -> None:
    """Render the API reference like CI does, with every pdoc warning an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pdoc.render.configure(docformat="numpy")
        pdoc.pdoc(*specs, output_directory=out)


def test_a_pdoc_warning_fails_the_build(tmp_path: Path) -> None:
    # A name in __all__ that pdoc cannot resolve is only a warning in pdoc; the build must stop.
    (tmp_path / "broken_p2t_doc.py").write_text('"""Broken."""\n__all__ = ["missing"]\n')
    sys.path.insert(0, str(tmp_path))
    try:
        with pytest.raises(UserWarning, match="'missing' in broken_p2t_doc.__all__"):
            build_reference(tmp_path / "out", ["broken_p2t_doc"])
    finally:
        sys.path.remove(str(tmp_path))
        sys.modules.pop("broken_p2t_doc", None)


def readme_pdoc_command() -> list[str]:
    """The build command of README's "API reference" (the one .ci/run runs), as arguments."""
    readme = Path(__file__).resolve().parents[1] / "README.md"
    lines = [ln for ln in readme.read_text(encoding="utf-8").splitlines()
             if ln.startswith("python -W error -m pdoc ")]
    assert len(lines) == 1, lines
    return shlex.split(lines[0])


def test_readme_command_documents_the_packages() -> None:
    args = readme_pdoc_command()
    assert args[args.index("-d") + 1] == "numpy"
    assert args[args.index("-o") + 2:] == PDOC_SPECS


def test_reference_builds_with_warnings_as_errors(tmp_path: Path) -> None:
    # README's command as written, but into a temporary directory.
    args = readme_pdoc_command()
    args[args.index("-o") + 1] = str(tmp_path)
    r = subprocess.run([sys.executable, *args[1:]], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    pages = {
        "planar2t.html": ["ik_batch", "Design", "run_trajectory", "emulator_session"],
        "planar2t/dynamixel.html": ["Bus", "Emulator", "crc16"],
        "planar2t/synthesis.html": ["synthesize", "qualify_joint"],
        "planar2t/family.html": ["Footprint"],
        "planar2t/_core.html": ["Design", "Grid", "ik_batch"],
        "planar2t/optimise.html": ["optimise", "Front"],
        "planar2t/pose_drawing.html": ["draw_pose", "Pose"],
        "planar2t/paper_figures.html": ["fig9_singularities"],
        "planar2t/names.html": ["QUANTITIES", "label"],
        "planar2t/sweeps.html": ["sweep", "grid_designs"],
        "planar2t/plotting.html": ["fig_workspace"],
    }
    for page, names in pages.items():
        text = (tmp_path / page).read_text(encoding="utf-8")
        for name in names:
            assert f'id="{name}"' in text, (page, name)
    core = (tmp_path / "planar2t/_core.html").read_text(encoding="utf-8")
    assert "Rod lengths of the parallelograms" in core  # Design's docstring, from the stub
