"""The Python API reference (``bash scripts/python-api-docs.sh``, pdoc) is generated from the
docstrings, so every public name documents itself in numpydoc sections: a ``Parameters``
section wherever it takes arguments and a ``Returns`` section wherever it returns something.

What "takes arguments" and "returns something" mean comes from the signatures: the stub
``_satrise.pyi`` for the native module (stubtest checks it against the extension), and
``inspect.signature`` for the Python functions. A class's constructor is documented in the
class docstring (numpydoc's convention; pyo3 shows it as ``help(cls)``); properties, dunders
and exceptions (whose only argument is the message) are skipped.
"""

from __future__ import annotations

import ast
import inspect
import os
import pathlib
import shutil
import subprocess
import sys
import types
from typing import Any

import pytest

import satrise

PKG = pathlib.Path(satrise.__file__).parent
REPO = pathlib.Path(__file__).resolve().parents[3]
STUB = pathlib.Path(__file__).resolve().parents[1] / "python" / "satrise" / "_satrise.pyi"


def _stub_defs() -> dict[str, ast.FunctionDef]:
    """`name` / `Class.name` -> its definition in the stub."""
    tree = ast.parse(STUB.read_text())
    defs: dict[str, ast.FunctionDef] = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            defs[node.name] = node
        elif isinstance(node, ast.ClassDef):
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    defs[f"{node.name}.{item.name}"] = item
    return defs


STUB_DEFS = _stub_defs()


def _stub_takes_and_returns(fn: ast.FunctionDef) -> tuple[bool, bool]:
    a = fn.args
    names = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs]
    takes = any(n not in ("self", "cls") for n in names) or a.vararg is not None or a.kwarg is not None
    is_property = any(isinstance(d, ast.Name) and d.id == "property" for d in fn.decorator_list)
    returns = not (isinstance(fn.returns, ast.Constant) and fn.returns.value is None) and not is_property
    return takes, returns


def _py_takes_and_returns(fn: Any) -> tuple[bool, bool]:
    sig = inspect.signature(fn)
    takes = any(p.name not in ("self", "cls") for p in sig.parameters.values())
    returns = sig.return_annotation not in (None, "None", inspect.Signature.empty)
    return takes, returns


def _documented() -> list[tuple[str, Any, bool, bool]]:
    """(name, object, takes arguments, returns something) for every public callable."""
    out: list[tuple[str, Any, bool, bool]] = []
    for name in satrise.__all__:
        obj = getattr(satrise, name)
        if isinstance(obj, types.ModuleType):  # satrise.plot: its public functions
            for sub in obj.__all__:
                f = getattr(obj, sub)
                out.append((f"{name}.{sub}", f, *_py_takes_and_returns(f)))
        elif isinstance(obj, type):
            if issubclass(obj, BaseException):
                continue
            ctor = STUB_DEFS.get(f"{name}.__new__") or STUB_DEFS.get(f"{name}.__init__")
            if ctor is not None:
                out.append((name, obj, _stub_takes_and_returns(ctor)[0], False))
            for attr, value in vars(obj).items():
                if attr.startswith("_") or isinstance(value, (property, types.GetSetDescriptorType)):
                    continue
                stub = STUB_DEFS.get(f"{name}.{attr}")
                if stub is None:
                    takes, returns = _py_takes_and_returns(getattr(obj, attr))
                else:
                    takes, returns = _stub_takes_and_returns(stub)
                out.append((f"{name}.{attr}", getattr(obj, attr), takes, returns))
        elif callable(obj):
            stub = STUB_DEFS.get(name)
            if stub is not None and getattr(obj, "__module__", "") == "satrise._satrise":
                takes, returns = _stub_takes_and_returns(stub)
            else:
                takes, returns = _py_takes_and_returns(obj)
            out.append((name, obj, takes, returns))
    return out


DOCUMENTED = _documented()


def _section(doc: str, title: str) -> bool:
    return f"\n{title}\n{'-' * len(title)}\n" in f"\n{doc}"


def test_every_public_name_is_checked() -> None:
    names = {n for n, *_ in DOCUMENTED}
    # Spot checks that the walk reaches functions, constructors, methods and plot helpers.
    assert {"simulate", "has_sdp", "Gains", "Controller.update_into", "UrdfRobot.rnea",
            "UrdfRobot.from_file", "Plant.mass_matrix", "plot.tracking", "SimResult.to_pandas"} <= names


@pytest.mark.parametrize("name,obj,takes,returns", DOCUMENTED, ids=[d[0] for d in DOCUMENTED])
def test_numpydoc_sections(name: str, obj: Any, takes: bool, returns: bool) -> None:
    doc = inspect.getdoc(obj) or ""
    assert doc.strip(), f"{name} has no docstring"
    if takes:
        assert _section(doc, "Parameters"), f"{name} takes arguments but has no Parameters section"
    if returns:
        assert _section(doc, "Returns"), f"{name} returns a value but has no Returns section"
    assert "# Errors" not in doc, f"{name}: a Rust heading in a Python docstring"


def test_the_reference_generator_runs(tmp_path: pathlib.Path) -> None:
    try:
        import pdoc  # noqa: F401
    except ImportError:
        pytest.skip("pdoc is missing (pip install pdoc, or -r scripts/test-requirements.txt)")
    if shutil.which("bash") is None:
        pytest.skip("bash is missing")
    env = dict(os.environ, PYTHON=sys.executable)
    out = subprocess.run(["bash", str(REPO / "scripts" / "python-api-docs.sh"), str(tmp_path)],
                         env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    page = (tmp_path / "satrise.html").read_text()
    # numpydoc sections rendered as sections, and the native classes and methods documented.
    for needle in ("UrdfRobot", "mass_matrix", "update_into", "Parameters", "Returns", "Raises"):
        assert needle in page, needle
    assert (tmp_path / "satrise" / "plot.html").exists()
