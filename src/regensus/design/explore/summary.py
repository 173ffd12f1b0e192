"""Reading an exploration back: the best designs, the Pareto set, main effects, Sobol indices.

Outputs are named as in the store; a harmonic output at one of its frequencies is
``NAME@F`` (``eta@10``), and without ``@F`` its mean over the frequencies. An objective is
``NAME:max`` or ``NAME:min``; a constraint ``NAME<=LIMIT`` or ``NAME>=LIMIT``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from ...io.errors import RegensusInputError
from ...io.labelled import Labelled

__all__ = ["Summary", "summarise", "parse_objective", "parse_constraint"]

_CONSTRAINT = re.compile(r"^\s*([A-Za-z_][\w]*(?:@[-+.\deE]+)?)\s*(<=|>=)\s*([-+.\deE]+)\s*$")
#: bins of a main effect
BINS = 10


def _column(ds, name):
    """An output as a 1-D array over the points (``NAME@F``: at frequency F)."""
    base, _, at = name.partition("@")
    if base not in ds.data_vars:
        raise RegensusInputError(f"output {base!r} is not in the store; outputs: "
                                 f"{', '.join(ds.data_vars)}")
    v = ds[base]
    if "frequency" in v.dims:
        if at:
            try:
                f = float(at)
            except ValueError:
                raise RegensusInputError(f"{name!r}: NAME@F with F a frequency [Hz]") from None
            fs = np.asarray(ds["frequency"].values)
            if not np.any(np.isclose(fs, f)):
                raise RegensusInputError(f"{name!r}: the store has the frequencies "
                                         f"{', '.join(f'{x:g}' for x in fs)} Hz")
            return np.asarray(v.sel(frequency=fs[np.isclose(fs, f)][0]).values, float)
        return np.asarray(v.mean("frequency").values, float)
    if at:
        raise RegensusInputError(f"{name!r}: {base} has no frequency axis")
    return np.asarray(v.values, float)


def parse_objective(text: str):
    """``NAME:max`` or ``NAME:min``.

    Parameters
    ----------
    text : str

    Returns
    -------
    name : str
    sense : {"max", "min"}
    """
    name, sep, sense = text.rpartition(":")
    if not sep or sense not in ("max", "min") or not name:
        raise RegensusInputError(f"objective {text!r}: NAME:max or NAME:min, e.g. eta:max")
    return name, sense


def parse_constraint(text: str):
    """``NAME<=LIMIT`` or ``NAME>=LIMIT``.

    Parameters
    ----------
    text : str

    Returns
    -------
    name : str
    op : {"<=", ">="}
    limit : float
    """
    m = _CONSTRAINT.match(text)
    if not m:
        raise RegensusInputError(f"constraint {text!r}: NAME<=LIMIT or NAME>=LIMIT, e.g. "
                                 "body_acc_rms<=4")
    return m.group(1), m.group(2), float(m.group(3))


@dataclass(repr=False)
class Summary(Labelled):
    """What an exploration found."""

    names: tuple  #: design parameters
    outputs: tuple  #: outputs of the store
    points: int
    complete: bool  #: every chunk is in the store
    failed: dict  #: point -> error
    best: list  #: the best designs under the constraints (dicts), best first
    objective: tuple | None  #: (name, sense)
    constraints: list
    pareto: list  #: the Pareto set (dicts)
    pareto_outputs: tuple  #: its outputs and senses
    effects: dict  #: parameter -> output -> (bin centres, means)
    sobol: dict = field(default_factory=dict)  #: output -> parameter -> {"S1", "ST", ...}
    units: dict = field(default_factory=dict)
    design: object = None  #: the design points, (points, parameters)
    values: dict = field(default_factory=dict)  #: output -> values over the points

    ROWS = ("design",)

    def to_dict(self) -> dict:
        """The summary as a JSON-ready dict."""
        return {"points": self.points, "complete": self.complete,
                "failed_points": len(self.failed),
                "errors": dict(list(self.failed.items())[:20]),
                "objective": list(self.objective) if self.objective else None,
                "constraints": [list(c) for c in self.constraints], "best": self.best,
                "pareto_outputs": [list(p) for p in self.pareto_outputs],
                "pareto": self.pareto, "sobol": self.sobol,
                "main_effects": {p: {o: {"bin_centre": c.tolist(), "mean": m.tolist()}
                                     for o, (c, m) in per.items()}
                                 for p, per in self.effects.items()},
                "units": self.units}

    def to_xarray(self):
        """The design points and the outputs summarised as an ``xarray.Dataset``.

        Returns
        -------
        xarray.Dataset
        """
        from ...io.labelled import dataset, var

        d = ("design",)
        coords = {"design": var(d, np.arange(self.points))}
        for j, p in enumerate(self.names):
            coords[p] = var(d, self.design[:, j], self.units.get(p, ""), p)
        return dataset({k: var(d, v, self.units.get(k.partition("@")[0], ""), k)
                        for k, v in self.values.items()}, coords,
                       {"title": "regensus exploration summary", "points": self.points})

    def headline(self) -> dict:
        out = {"points": (self.points, ""), "failed": (len(self.failed), ""),
               "pareto": (len(self.pareto), "")}
        if self.best:
            out["best"] = (", ".join(f"{p}={self.best[0][p]:.4g}" for p in self.names), "")
        return out

    def plot(self, ax=None, kind: str = "effects"):
        """Main effects (each output's mean over bins of each parameter, see
        :func:`regensus.output.plots.main_effects_figure`), or with ``kind="pareto"`` the
        Pareto set (:func:`regensus.output.plots.exploration_pareto_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...output.plots import exploration_pareto_figure, main_effects_figure

        if kind == "pareto":
            if not self.pareto_outputs:
                raise RegensusInputError("the summary has no Pareto set: summarise with pareto=")
            return exploration_pareto_figure(self, ax=ax)
        if kind != "effects":
            raise RegensusInputError(f"kind {kind!r}: 'effects' or 'pareto'")
        return main_effects_figure(self, ax=ax)


def summarise(store, objective: str | None = None, constraints=(), pareto=None,
              top: int = 10) -> Summary:
    """Summarise an exploration store.

    Parameters
    ----------
    store : str or path-like
    objective : str, optional
        ``NAME:max`` or ``NAME:min`` (default: the first output, maximised if it is an
        efficiency or a power, minimised otherwise).
    constraints : sequence of str
        ``NAME<=LIMIT`` or ``NAME>=LIMIT``.
    pareto : sequence of str, optional
        Two or three objectives (``NAME:max``...) for the Pareto set.
    top : int
        How many best designs.

    Returns
    -------
    Summary

    References
    ----------
    .. [1] A. Saltelli et al., "Variance based sensitivity analysis of model output. Design
       and estimator for the total sensitivity index", Comput. Phys. Commun. 181 (2010)
       259-270 (SALib ``analyze.sobol``).
    .. [2] K. Deb et al., "A fast and elitist multiobjective genetic algorithm: NSGA-II",
       IEEE Trans. Evol. Comput. 6 (2002) 182-197 (non-dominated sorting).
    """
    import json

    from ..pareto import non_dominated
    from .store import flat_view, read_store

    ds, manifest, errors = read_store(store)
    ds = flat_view(ds)
    spec = json.loads(ds.attrs["spec"]) if isinstance(ds.attrs.get("spec"), str) else {}
    names = tuple(spec.get("space", {}))
    keep = spec.get("outputs", {}).get("keep", [])
    outputs = tuple(k for k in keep if k in ds.data_vars) or tuple(ds.data_vars)
    n = ds.sizes["point"]
    complete = len(manifest["done"]) == -(-n // manifest["chunk"])
    design = np.stack([np.asarray(ds[p].values, float) for p in names], axis=1)
    units = {k: ds[k].attrs.get("units", "") for k in list(outputs) + list(names)}
    if objective is None:
        first = outputs[0]
        more_is_better = first.startswith(("eta", "p_", "energy", "harvested", "recovery"))
        objective = f"{first}:{'max' if more_is_better else 'min'}"
    obj_name, sense = parse_objective(objective)
    cons = [parse_constraint(c) for c in constraints]
    columns = {obj_name: _column(ds, obj_name)}
    for c in cons:
        columns[c[0]] = _column(ds, c[0])
    ok = np.isfinite(columns[obj_name])
    for name, op, limit in cons:
        x = columns[name]
        ok &= np.isfinite(x) & ((x <= limit) if op == "<=" else (x >= limit))
    score = columns[obj_name] * (-1.0 if sense == "max" else 1.0)
    idx = np.flatnonzero(ok)
    order = idx[np.argsort(score[idx], kind="stable")][:top]

    def row(i, cols):
        return {"point": int(i), **{p: float(design[i, j]) for j, p in enumerate(names)},
                **{k: float(v[i]) for k, v in cols.items()}}

    best = [row(i, columns) for i in order]
    front, pareto_outputs = [], ()
    if pareto:
        if not 2 <= len(pareto) <= 3:
            raise RegensusInputError("--pareto: two or three objectives, e.g. "
                                     "eta:max,body_acc_rms:min")
        pareto_outputs = tuple(parse_objective(p) for p in pareto)
        pc = {k: _column(ds, k) for k, _ in pareto_outputs}
        costs = np.stack([pc[k] * (-1.0 if s == "max" else 1.0) for k, s in pareto_outputs], 1)
        good = np.all(np.isfinite(costs), axis=1) & ok
        sel = np.flatnonzero(good)
        mask = non_dominated(costs[sel]) if sel.size else np.zeros(0, bool)
        front = [row(i, pc) for i in sel[mask]]
        columns.update(pc)
    effects = {}
    for j, p in enumerate(names):
        x = design[:, j]
        edges = np.unique(np.quantile(x, np.linspace(0, 1, BINS + 1)))
        per = {}
        for k in outputs:
            y = _column(ds, k)
            if edges.size < 3:
                centres = np.unique(x)
                means = np.array([np.nanmean(y[x == c]) if np.any(np.isfinite(y[x == c]))
                                  else np.nan for c in centres])
            else:
                which = np.clip(np.digitize(x, edges[1:-1]), 0, edges.size - 2)
                centres = 0.5 * (edges[:-1] + edges[1:])
                means = np.array([np.nanmean(y[which == b]) if np.any(np.isfinite(y[which == b]))
                                  else np.nan for b in range(edges.size - 1)])
            per[k] = (centres, means)
        effects[p] = per
    sobol = {}
    if spec.get("sampling", {}).get("method") == "sobol" and complete:
        from SALib.analyze import sobol as sobol_analyze

        lo = [spec["space"][p][0] for p in names]
        hi = [spec["space"][p][1] for p in names]
        problem = {"num_vars": len(names), "names": list(names),
                   "bounds": [[a, b] for a, b in zip(lo, hi)]}
        for k in outputs:
            y = _column(ds, k)
            if not np.all(np.isfinite(y)) or np.ptp(y) == 0:
                continue
            si = sobol_analyze.analyze(problem, y, calc_second_order=False,
                                       seed=np.random.default_rng(int(ds.attrs.get("seed", 0))))
            sobol[k] = {p: {"S1": float(si["S1"][j]), "S1_conf": float(si["S1_conf"][j]),
                            "ST": float(si["ST"][j]), "ST_conf": float(si["ST_conf"][j])}
                        for j, p in enumerate(names)}
    values = {k: _column(ds, k) for k in outputs}
    values.update({k: columns[k] for k, _ in pareto_outputs})
    return Summary(names=names, outputs=outputs, points=n, complete=complete,
                   failed=errors, best=best, objective=(obj_name, sense), constraints=cons,
                   pareto=front, pareto_outputs=pareto_outputs, effects=effects, sobol=sobol,
                   units=units, design=design, values=values)
