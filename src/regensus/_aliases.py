"""The module names regensus had before its floors (``regensus.harmonic``, ``regensus.bench``,
...), kept for one release.

Each old name is the moved module itself, the same object: ``import regensus.harmonic`` and
``from regensus import harmonic`` give :mod:`regensus.response.harmonic`, so code written against
the flat layout keeps working, monkeypatching included. New code imports the new names.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys

#: old module (under ``regensus``) -> its module now
MOVED = {
    "errors": "io.errors",
    "limits": "io.limits",
    "fileio": "io.fileio",
    "labelled": "io.labelled",
    "params": "model.params",
    "tire": "model.tire",
    "road": "roads.signals",
    "profile": "roads.profiles",
    "classify": "roads.classify",
    "events": "roads.events",
    "harmonic": "response.harmonic",
    "random_road": "response.random_road",
    "timedomain": "response.timedomain",
    "timedomain_vehicle": "response.timedomain_vehicle",
    "harvester": "response.harvester",
    "bench": "response.bench",
    "measured": "response.measured",
    "trip": "response.trip",
    "iso2631": "response.iso2631",
    "sensitivity": "design.sensitivity",
    "objective": "design.objective",
    "optimize": "design.optimize",
    "pareto": "design.pareto",
    "explore": "design.explore",
    "plots": "output.plots",
    "report": "output.report",
    "reproduce": "output.reproduce",
    "verify": "output.verify",
    "units": "output.units",
    "formats": "output.formats",
}


def _target(name: str):
    parts = name.split(".")
    if len(parts) < 2 or parts[0] != "regensus" or parts[1] not in MOVED:
        return None
    return ".".join(["regensus", MOVED[parts[1]], *parts[2:]])


class _AliasFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds an old name and loads it as the module it now is."""

    def find_spec(self, name, path=None, target=None):
        new = _target(name)
        return None if new is None else importlib.util.spec_from_loader(name, self)

    def create_module(self, spec):
        module = importlib.import_module(_target(spec.name))
        spec.loader_state = module.__spec__  # the import system sets __spec__ to the alias's
        return module

    def exec_module(self, module):
        """Nothing to run (the module is the moved one, already executed): only its own spec
        is put back, so that its relative imports resolve from where it lives."""
        alias = module.__spec__
        if alias is not None and alias.loader is self and alias.loader_state is not None:
            module.__spec__ = alias.loader_state


def install() -> None:
    """Put the finder on ``sys.meta_path`` (once)."""
    if not any(isinstance(f, _AliasFinder) for f in sys.meta_path):
        sys.meta_path.insert(0, _AliasFinder())
