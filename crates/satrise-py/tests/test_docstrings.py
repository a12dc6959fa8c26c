"""The Python-facing functions document themselves in numpydoc sections (Parameters,
Returns, Raises, Examples), which ``help()`` and IDEs show, and their examples run."""

from __future__ import annotations

import doctest
import io
import pydoc
from typing import Any

import numpy as np
import pytest

import satrise

DOCUMENTED: list[Any] = [
    satrise.simulate,
    satrise._satrise.simulate,
    satrise._satrise.simulate_model,
    satrise.sweep,
    satrise.compare,
    satrise.check_conditions,
    satrise.design_gains,
    satrise.lyapunov_origin_rate,
    satrise.Controller.update,
    satrise.Controller.update_into,
    # Its example needs the SDP solver.
    *([satrise.certify] if satrise.has_sdp() else []),
]


def test_help_of_simulate_shows_its_parameters() -> None:
    text = pydoc.render_doc(satrise.simulate, renderer=pydoc.plaintext)
    assert "Parameters" in text and "gains : Gains" in text and "Raises" in text


@pytest.mark.parametrize("obj", DOCUMENTED, ids=lambda o: getattr(o, "__qualname__", repr(o)))
def test_numpydoc_sections_and_no_rust_headings(obj: Any) -> None:
    doc = obj.__doc__ or ""
    for section in ("Parameters", "Returns", "Raises", "Examples"):
        assert f"{section}\n" in doc and "-" * len(section) in doc, (section, doc)
    assert "# Errors" not in doc


@pytest.mark.parametrize("obj", DOCUMENTED, ids=lambda o: getattr(o, "__qualname__", repr(o)))
def test_the_examples_run(obj: Any) -> None:
    out = io.StringIO()
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    finder = doctest.DocTestFinder(recurse=False)
    tests = finder.find(obj, name=getattr(obj, "__qualname__", "obj"), globs={"satrise": satrise, "np": np})
    if not tests:  # builtins: DocTestFinder needs a module; parse the docstring directly
        parser = doctest.DocTestParser()
        tests = [parser.get_doctest(obj.__doc__ or "", {"satrise": satrise, "np": np}, "obj", None, 0)]
    assert sum(len(t.examples) for t in tests) > 0
    for t in tests:
        runner.run(t, out=out.write)
    assert runner.failures == 0, out.getvalue()
