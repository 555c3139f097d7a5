"""The examples in the package's docstrings run and print what they show (doctest).

Every module of ``bearingdiag`` is imported and its examples are executed with the standard
library's :mod:`doctest`, so a docstring example that drifts from the code fails the test command.
"""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import bearingdiag

MODULES = sorted(
    m.name
    for m in pkgutil.walk_packages(bearingdiag.__path__, prefix="bearingdiag.")
    if not m.name.endswith("__main__")
)


def _examples(name: str) -> list[doctest.DocTest]:
    module = importlib.import_module(name)
    return [t for t in doctest.DocTestFinder().find(module, name) if t.examples]


WITH_EXAMPLES = [name for name in MODULES if _examples(name)]


def test_the_package_has_runnable_examples():
    # the finder really sees the examples (a silent zero would make the test below vacuous)
    assert len(WITH_EXAMPLES) >= 8, WITH_EXAMPLES


@pytest.mark.parametrize("name", WITH_EXAMPLES)
def test_docstring_examples_run(name):
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    report: list[str] = []
    for test in _examples(name):
        runner.run(test, out=report.append)
    result = runner.summarize(verbose=False)
    assert result.failed == 0, "".join(report)
