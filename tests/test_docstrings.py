"""Every public function documents its parameters, what it returns and, where it implements a
published model or method, its references (numpydoc sections), as python-control's docstring
test does. The public functions are those in each module's ``__all__``.

The test lists every function that lacks a section, so that a new function without one fails.
"""

import ast
import importlib
import inspect
import textwrap
import warnings

import pytest
from numpydoc.docscrape import NumpyDocString

#: the modules of the public API, floor by floor
MODULES = ("model.params", "model.presets", "model.tire", "model.motor", "model.vehicles",
           "model.catalogue",
           "model.solve", "model.quarter", "model.closed_form", "model.loaded",
           "model.statespace",
           "roads.iso8608", "roads.signals", "roads.profiles", "roads.crg", "roads.classify",
           "roads.events",
           "response.books", "response.harmonic", "response.random_road", "response.spectral",
           "response.multi_input",
           "response.route",
           "response.timedomain", "response.timedomain.exact", "response.timedomain.hold",
           "response.timedomain.multisine", "response.timedomain.result",
           "response.timedomain.roads", "response.timedomain.summary", "response.harvester",
           "response.bench", "response.protocol", "response.measured", "response.trip",
           "response.trip_road",
           "response.periodic", "response.iso2631",
           "design.sensitivity", "design.sensitivity.oat", "design.sensitivity.local",
           "design.sensitivity.sobol", "design.objective", "design.optimize", "design.schedule",
           "design.pareto",
           "design.explore", "design.explore.spec", "design.explore.analyses",
           "design.explore.store", "design.explore.runner", "design.explore.summary",
           "output.verify", "output.reproduce", "output.plots", "output.plots.paper",
           "output.plots.design", "output.plots.vehicle")
#: modules that implement the model and the analyses: their functions cite their sources
#: (the paper's equations, ISO 8608, ISO 2631-1, the methods' papers) under References
REFERENCED = {"model.tire", "model.motor", "model.solve", "model.quarter", "model.closed_form",
              "model.loaded", "model.statespace", "roads.iso8608", "roads.classify",
              "response.harmonic", "response.random_road", "response.multi_input",
              "response.timedomain",
              "response.timedomain.exact", "response.timedomain.hold",
              "response.timedomain.multisine", "response.harvester", "response.bench",
              "response.trip", "response.iso2631", "design.sensitivity.oat",
              "design.sensitivity.local", "design.sensitivity.sobol", "design.optimize",
              "design.schedule",
              "design.pareto", "output.verify"}


def public_functions():
    for name in MODULES:
        mod = importlib.import_module(f"regensus.{name}")
        for attr in mod.__all__:
            obj = getattr(mod, attr)
            if inspect.isfunction(obj):
                yield name, attr, obj


def _returns_value(func) -> bool:
    tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    body = tree.body[0]
    for node in ast.walk(body):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)) and \
                node is not body:
            continue
        if isinstance(node, ast.Return) and node.value is not None:
            return True
    return False


def _takes_parameters(func) -> bool:
    return any(p.name not in ("self", "cls") for p in inspect.signature(func).parameters.values())


def missing_sections(module, func) -> list[str]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        doc = NumpyDocString(inspect.getdoc(func) or "")
    out = []
    if _takes_parameters(func) and not doc["Parameters"]:
        out.append("Parameters")
    if _returns_value(func) and not (doc["Returns"] or doc["Yields"]):
        out.append("Returns")
    if module in REFERENCED and not doc["References"]:
        out.append("References")
    return out


def test_public_functions_are_found():
    found = list(public_functions())
    assert len(found) > 80


def test_every_public_function_has_its_sections():
    missing = {f"regensus.{m}.{n}": missing_sections(m, f) for m, n, f in public_functions()}
    missing = {k: v for k, v in missing.items() if v}
    report = "\n".join(f"  {k}: no {', '.join(v)}" for k, v in sorted(missing.items()))
    assert not missing, f"{len(missing)} public functions lack docstring sections:\n{report}"


@pytest.mark.parametrize("name", MODULES)
def test_all_names_exist(name):
    mod = importlib.import_module(f"regensus.{name}")
    for attr in mod.__all__:
        assert hasattr(mod, attr), attr
