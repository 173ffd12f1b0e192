"""The exploration spec: model, design space, sampling, analysis, outputs.

A spec is a TOML file (``regensus formats explore``)::

    [model]
    name = "quarter"                # quarter, quarter_seat, half, full
    # preset = "half_midsize"       # the model's preset (default its own)
    # [model.set]                   # changes to the base set, SI units
    # c_s = 800.0

    [space]                         # per design parameter: [low, high] or {values = [...]}
    c_s = [200.0, 3000.0]
    R_L = {values = [0.0, 5.0, 10.0]}

    [sampling]
    method = "lhs"                  # grid, lhs or sobol (scipy.stats.qmc)
    samples = 64                    # lhs: points; sobol: N (a power of two: N (D + 2) points,
    seed = 1                        #   Saltelli's scheme); grid: levels of each range

    [analysis]
    kind = "harmonic"               # harmonic, random_road, timedomain, bench, trip
    frequency = [1.0, 10.0]         # ... and the analysis's own settings

    [outputs]
    keep = ["eta", "p_out", "body_acc_rms"]

    [run]
    chunk = 16                      # points per task (optional; a grid's: whole slabs)
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...io.errors import RegensusInputError
from ...io.limits import check_keys

__all__ = ["Spec", "load_spec", "spec_from_dict", "SAMPLING", "MAX_POINTS"]

#: the sampling methods
SAMPLING = ("grid", "lhs", "sobol")
#: points of one exploration
MAX_POINTS = 10_000_000
_TOP = {"model", "space", "sampling", "analysis", "outputs", "run"}


@dataclass(frozen=True)
class Spec:
    """A validated exploration spec."""

    model: str  #: the vehicle model
    preset: str | None  #: its preset
    changes: dict  #: changes to the base set
    space: dict  #: parameter -> ("range", low, high) or ("values", [..])
    method: str  #: grid, lhs or sobol
    samples: int  #: see the module docstring
    seed: int
    analysis: str  #: the analysis's kind
    settings: dict  #: the analysis's settings
    outputs: tuple  #: the outputs kept
    chunk: int | None = None  #: points per task
    folder: str = "."  #: where relative paths of the spec point from
    raw: dict = field(default_factory=dict)  #: the spec as given (for the store's attributes)

    @property
    def names(self) -> tuple:
        """The design parameters, in the spec's order."""
        return tuple(self.space)

    def digest(self) -> str:
        """A hash of everything that decides the store's content (not the run's chunking)."""
        doc = {k: v for k, v in self.raw.items() if k != "run"}
        return hashlib.sha256(json.dumps(doc, sort_keys=True, default=str).encode()
                              ).hexdigest()[:16]

    def describe(self, name: str) -> tuple:
        """A design variable's unit and meaning: a model parameter's glossary entry, or the
        analysis's own variable (a control law's gain)."""
        from ...model.fields import field_of
        from .analyses import ANALYSES

        own = ANALYSES[self.analysis].variables(self.settings)
        if name in own:
            return own[name][0], own[name][1]
        f = field_of(name)
        return f.unit, f.description

    def base_model(self):
        """The base vehicle model (``regensus.model.model``) with the spec's changes."""
        from ...model import model

        return model(self.model, preset=self.preset, **self.changes)

    def axes(self) -> list | None:
        """A grid's values of each parameter, in the spec's order (None for a sampled design).

        Returns
        -------
        list of numpy.ndarray or None
        """
        if self.method != "grid":
            return None
        return [np.linspace(s[1], s[2], self.samples) if s[0] == "range"
                else np.asarray(s[1], float) for s in self.space.values()]

    def points(self) -> np.ndarray:
        """The design points, shape (points, parameters) [SI units].

        Returns
        -------
        numpy.ndarray

        References
        ----------
        .. [1] SciPy ``scipy.stats.qmc`` (Latin hypercube, Sobol sequences).
        .. [2] A. Saltelli, "Making best use of model evaluations to compute sensitivity
           indices", Comput. Phys. Commun. 145 (2002) 280-297.
        """
        from scipy.stats import qmc

        names = self.names
        ranges = [s for s in self.space.values() if s[0] == "range"]
        if self.method == "grid":
            mesh = np.meshgrid(*self.axes(), indexing="ij")
            return np.stack([m.ravel() for m in mesh], axis=1)
        if len(ranges) != len(names):
            raise RegensusInputError(f"sampling {self.method}: every design parameter needs a "
                                     "range [low, high] (lists of values are for grid)")
        lo = np.array([s[1] for s in self.space.values()])
        hi = np.array([s[2] for s in self.space.values()])
        if self.method == "lhs":
            unit = qmc.LatinHypercube(d=len(names), rng=np.random.default_rng(self.seed)
                                      ).random(self.samples)
            return qmc.scale(unit, lo, hi)
        from SALib.sample import sobol as saltelli

        problem = {"num_vars": len(names), "names": list(names),
                   "bounds": [[a, b] for a, b in zip(lo, hi)]}
        return saltelli.sample(problem, self.samples, calc_second_order=False,
                               seed=np.random.default_rng(self.seed))


def _number(value, where, unit):
    from ...io.limits import toml_number

    return float(toml_number(value, where, unit))


def _variable(k, v, unit, what, bounds):
    """A design variable of the analysis (not of the model): ``[low, high]`` or
    ``{values = [...]}`` inside its allowed range."""
    from ...io.limits import check_range

    where = f"spec [space] {k}"
    if isinstance(v, dict) and set(v) == {"values"} and isinstance(v["values"], list) \
            and v["values"]:
        vals = [_number(x, where, unit) for x in v["values"]]
        if len(set(vals)) != len(vals):
            raise RegensusInputError(f"{where}: a value is given twice")
        check_range(np.array(vals), where, unit, bounds)
        return ("values", vals)
    if isinstance(v, list) and len(v) == 2:
        lo, hi = (_number(x, where, unit) for x in v)
        if not lo < hi:
            raise RegensusInputError(f"{where}: the range [{lo:g}, {hi:g}] {unit} is empty "
                                     "(low must be below high)")
        check_range(np.array([lo, hi]), where, unit, bounds)
        return ("range", lo, hi)
    raise RegensusInputError(f"{where}: give [low, high] or {{values = [...]}} [{unit}] "
                             f"({what})")


def _space_keys(base, key: str, name: str) -> list:
    from ...io.limits import unknown

    try:
        return base.keys_of(key)
    except RegensusInputError:
        raise unknown("parameter", key, list(base.values), f"spec [space] ({name} model)"
                      ) from None


def spec_from_dict(doc: dict, folder: str = ".") -> Spec:
    """Validate a spec given as a dict (as read from TOML).

    Parameters
    ----------
    doc : dict
    folder : str
        Where relative file paths of the spec point from.

    Returns
    -------
    Spec
    """
    from ...io.limits import SEED, check_count
    from ...model import model_names
    from ...model.fields import field_of
    from .analyses import ANALYSES, check_settings

    if not isinstance(doc, dict):
        raise RegensusInputError("an exploration spec is a TOML table")
    unknown = sorted(set(doc) - _TOP)
    if unknown:
        raise RegensusInputError(f"spec: unknown table [{unknown[0]}]; the tables are "
                                 f"{', '.join(sorted(_TOP))}")
    for key in ("space", "sampling", "analysis", "outputs"):
        if not isinstance(doc.get(key), dict):
            raise RegensusInputError(f"spec: the table [{key}] is missing")
    m = doc.get("model", {}) or {}
    if not isinstance(m, dict):
        raise RegensusInputError("spec: [model] is a table")
    check_keys(m, ("name", "preset", "set"), "spec [model]")
    name = m.get("name", "quarter")
    if name not in model_names():
        raise RegensusInputError(f"spec [model] name = {name!r}: one of "
                                 f"{', '.join(model_names())}")
    from ...model import model

    if m.get("preset") is not None and not isinstance(m.get("preset"), str):
        raise RegensusInputError("spec [model] preset = \"NAME\": a preset's name")
    base = model(name, preset=m.get("preset"))
    sets = m.get("set") or {}
    if not isinstance(sets, dict):
        raise RegensusInputError("spec [model.set]: a table of parameter = value")
    changes = {}
    for k, v in sets.items():
        keys = base.keys_of(k)  # a parameter of the model (or a shorthand), or refused
        changes[k] = _number(v, f"spec [model.set] {k}", field_of(keys[0]).unit)
    base = base.replace(**changes)
    a = dict(doc["analysis"])
    kind = a.pop("kind", None)
    if kind not in ANALYSES:
        raise RegensusInputError(f"spec [analysis] kind = {kind!r}: one of "
                                 f"{', '.join(ANALYSES)}")
    settings = check_settings(kind, a, base, folder)
    variables = ANALYSES[kind].variables(settings)  # the analysis's own design variables
    space = {}
    if not doc["space"]:
        raise RegensusInputError("spec [space]: no design parameter")
    fixed = {p for k in changes for p in base.keys_of(k)}
    explored: dict = {}
    for k, v in doc["space"].items():
        if k not in base.values and k in variables:  # e.g. a control law's gain
            space[k] = _variable(k, v, *variables[k])
            continue
        # a parameter of the model, or a shorthand for several (c_s: every corner's)
        keys = base.keys_of(k) if k in base.values else _space_keys(base, k, name)
        if set(keys) & fixed:
            raise RegensusInputError(f"spec: {k} is both set ([model.set]) and explored "
                                     "([space]); give it in one of them")
        for p in keys:
            if p in explored:
                raise RegensusInputError(f"spec [space]: {k} and {explored[p]} both explore "
                                         f"{p}; give one")
            explored[p] = k
        unit = field_of(keys[0]).unit
        where = f"spec [space] {k}"
        if isinstance(v, dict):
            if set(v) != {"values"} or not isinstance(v["values"], list):
                raise RegensusInputError(f"{where}: a list is {{values = [a, b, ...]}} [{unit}]")
            if not v["values"]:
                raise RegensusInputError(f"{where}: the list of values is empty")
            vals = [_number(x, where, unit) for x in v["values"]]
            if len(set(vals)) != len(vals):
                raise RegensusInputError(f"{where}: a value is given twice")
            base.replace(**{k: np.array(vals)})  # each value inside the parameter's range
            space[k] = ("values", vals)
        elif isinstance(v, list):
            if len(v) != 2:
                raise RegensusInputError(f"{where}: a range is [low, high] [{unit}]")
            lo, hi = (_number(x, where, unit) for x in v)
            if not lo < hi:
                raise RegensusInputError(f"{where}: the range [{lo:g}, {hi:g}] {unit} is empty "
                                         "(low must be below high)")
            base.replace(**{k: np.array([lo, hi])})
            space[k] = ("range", lo, hi)
        else:
            raise RegensusInputError(f"{where}: give [low, high] or {{values = [...]}} [{unit}]")
    s = doc["sampling"]
    check_keys(s, ("method", "samples", "seed"), "spec [sampling]")
    method = s.get("method", "lhs")
    if method not in SAMPLING:
        raise RegensusInputError(f"spec [sampling] method = {method!r}: one of "
                                 f"{', '.join(SAMPLING)}")
    samples = s.get("samples", 2 if method == "grid" else 64)
    if isinstance(samples, bool) or not isinstance(samples, int):
        raise RegensusInputError(f"spec [sampling] samples = {samples!r}: a whole number")
    check_count(samples, "spec [sampling] samples", 1, MAX_POINTS)
    if method == "sobol" and samples & (samples - 1):
        raise RegensusInputError(f"spec [sampling] samples = {samples}: Sobol sampling needs a "
                                 f"power of two (e.g. {2 ** int(np.round(np.log2(samples)))})")
    seed = s.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or not SEED[0] <= seed <= SEED[1]:
        raise RegensusInputError(f"spec [sampling] seed = {seed!r}: a whole number in "
                                 f"[{SEED[0]}, {SEED[1]}]")
    o = doc["outputs"]
    keep = o.get("keep")
    if set(o) != {"keep"} or not isinstance(keep, list) or not keep:
        raise RegensusInputError("spec [outputs]: keep = [names of outputs]")
    available = ANALYSES[kind].outputs(base, settings)
    for k in keep:
        if k not in available:
            raise RegensusInputError(f"spec [outputs]: unknown output {k!r} of the {kind} "
                                     f"analysis; outputs: {', '.join(available)}")
    if len(set(keep)) != len(keep):
        raise RegensusInputError("spec [outputs]: an output is named twice")
    r = doc.get("run", {}) or {}
    check_keys(r, ("chunk",), "spec [run]")
    chunk = r.get("chunk")
    if chunk is not None:
        if isinstance(chunk, bool) or not isinstance(chunk, int):
            raise RegensusInputError(f"spec [run] chunk = {chunk!r}: a whole number")
        check_count(chunk, "spec [run] chunk", 1, 1_000_000)
    spec = Spec(model=name, preset=m.get("preset"), changes=changes, space=space,
                method=method, samples=samples, seed=seed, analysis=kind, settings=settings,
                outputs=tuple(keep), chunk=chunk, folder=str(folder), raw=doc)
    n = _count(spec)
    check_count(n, "design points", 1, MAX_POINTS)
    return spec


def _count(spec: Spec) -> int:
    d = len(spec.space)
    if spec.method == "grid":
        return int(np.prod([spec.samples if s[0] == "range" else len(s[1])
                            for s in spec.space.values()]))
    if spec.method == "sobol":
        return spec.samples * (d + 2)
    return spec.samples


def load_spec(path) -> Spec:
    """Read and validate an exploration spec (TOML).

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    Spec
    """
    from ...io.reading import read_toml

    doc = read_toml(path, "exploration spec")
    return spec_from_dict(doc, str(Path(path).resolve().parent))
