"""The docstring examples of the installed pneuseat run as doctests (issue #17), and the main public names keep one.

Every module of the package is walked; each module's examples run in a fresh temporary working directory, on
matplotlib's Agg backend, with ELLIPSIS and NORMALIZE_WHITESPACE, and must leave no file behind. A failure names the
module, the docstring and the example's line.
"""

from __future__ import annotations

import doctest
import importlib
import inspect
import os
import pkgutil

import matplotlib
import pytest

matplotlib.use("Agg")

import pneuseat  # noqa: E402

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE

#: The public names (and methods) whose docstrings must keep an example: the ones a user meets first.
DOCUMENTED = [
    "load_params",
    "ParameterSet.replace",
    "ParameterSet.get",
    "shipped_sets",
    "Sine",
    "Tabulated",
    "simulate",
    "Result",
    "Result.to_dataframe",
    "equilibrium",
    "linearize",
    "transmissibility",
    "random_floor",
    "class_floor",
    "input_class",
    "comfort_metrics",
    "apply_weighting",
    "daily_exposure",
    "comfort_reaction",
    "check_metric",
    "stability_margins",
    "SolverOptions",
    "simulate_streamed",
    "evaluate",
    "read_floor_csv",
    "tune_linear",
]


def _modules(path=pneuseat.__path__, prefix: str = "pneuseat") -> list[str]:
    """Every module of the package, found with pkgutil without importing any (the packages' paths are walked)."""
    names = [prefix]
    for info in pkgutil.iter_modules(path, prefix + "."):
        if info.ispkg:
            names += _modules([os.path.join(p, info.name.rsplit(".", 1)[1]) for p in path], info.name)
        else:
            names.append(info.name)
    return sorted(names)


def _tests(module_name: str) -> list[doctest.DocTest]:
    """The doctests of one module's docstrings (its module, classes, functions, methods, properties)."""
    module = importlib.import_module(module_name)
    found = doctest.DocTestFinder(exclude_empty=True).find(module, module_name)
    return sorted((t for t in found if t.examples), key=lambda t: t.name)


def _describe(test: doctest.DocTest, example: doctest.Example, got: str) -> str:
    line = (test.lineno or 0) + example.lineno + 1
    return (
        f"{test.name} ({test.filename}, line {line}):\n  >>> {example.source.strip()}\n"
        f"  expected: {example.want.strip()!r}\n  got:      {got.strip()!r}"
    )


class _Collecting(doctest.DocTestRunner):
    """A runner that keeps each failure's description instead of printing it."""

    def __init__(self):
        super().__init__(optionflags=FLAGS, verbose=False)
        self.failed: list[str] = []

    def report_failure(self, out, test, example, got):
        self.failed.append(_describe(test, example, got))

    def report_unexpected_exception(self, out, test, example, exc_info):
        kind, value, _ = exc_info
        self.failed.append(_describe(test, example, f"{kind.__name__}: {value}"))


def test_the_walk_finds_every_module():
    """The walk lists the modules of the source tree (an empty or partial walk would pass trivially)."""
    root = os.path.dirname(pneuseat.__file__)
    files = []
    for folder, _dirs, names in os.walk(root):
        rel = os.path.relpath(folder, root)
        files += [os.path.normpath(os.path.join(rel, n)) for n in names if n.endswith(".py")]
    expected = {"pneuseat"} | {
        "pneuseat." + f[:-3].replace(os.sep, ".").removesuffix(".__init__") for f in files if f != "__init__.py"
    }
    assert set(_modules()) == expected


def test_every_docstring_example_runs(tmp_path, monkeypatch):
    """Each module's examples run in a fresh working directory of their own and leave no file in it."""
    monkeypatch.setenv("MPLBACKEND", "Agg")
    failed, littered, count = [], [], 0
    for module_name in _modules():
        tests = _tests(module_name)
        if not tests:
            continue
        cwd = tmp_path / module_name
        cwd.mkdir()
        monkeypatch.chdir(cwd)
        runner = _Collecting()
        for test in tests:
            runner.run(test, out=lambda _text: None, clear_globs=True)
            count += len(test.examples)
        failed += runner.failed
        if any(cwd.iterdir()):
            littered.append(f"{module_name}: {sorted(p.name for p in cwd.iterdir())}")
    assert count >= 50, f"only {count} examples found"
    if failed or littered:
        pytest.fail("\n\n".join(failed + [f"left files behind: {x}" for x in littered]), pytrace=False)


def _resolve(dotted: str):
    """The object a public name (``"Result.to_dataframe"``) stands for, and the module that defines it."""
    head, *rest = dotted.split(".")
    obj = getattr(pneuseat, head)
    owner = obj
    for part in rest:
        obj = inspect.getattr_static(owner, part)
        obj = getattr(owner, part) if not isinstance(obj, property) else obj.fget
    return obj, owner.__module__


@pytest.mark.parametrize("name", DOCUMENTED)
def test_public_name_keeps_an_example(name):
    """Each main public name has at least one example, and the walk above finds and runs it (in its module)."""
    obj, module_name = _resolve(name)
    examples = doctest.DocTestParser().get_examples(inspect.getdoc(obj) or "")
    assert examples, f"pneuseat.{name} has no example (an 'Examples' section with >>> lines) in its docstring"
    qualname = f"{module_name}.{obj.__qualname__}"
    assert qualname in {t.name for t in _tests(module_name)}, f"the doctest walk does not find {qualname}"


def _undocumented() -> list[str]:
    """The names of ``pneuseat.__all__`` (classes, functions) and the public methods and properties their classes
    define, that have no docstring."""
    missing = []
    for name in pneuseat.__all__:
        obj = getattr(pneuseat, name)
        if not (inspect.isclass(obj) or inspect.isfunction(obj)):
            continue  # a constant or a registry: documented where it is defined (#: comments)
        if not obj.__doc__:
            missing.append(name)
        if inspect.isclass(obj):
            for attr, value in vars(obj).items():
                if attr.startswith("_"):
                    continue
                if isinstance(value, property):
                    value = value.fget
                elif isinstance(value, (classmethod, staticmethod)):
                    value = value.__func__
                if inspect.isfunction(value) and not value.__doc__:
                    missing.append(f"{name}.{attr}")
    return missing


def test_public_names_and_their_methods_have_docstrings():
    assert _undocumented() == []
