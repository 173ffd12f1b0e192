"""Pareto fronts of (efficiency, comfort, road holding) over the design variables.

Instead of guessing weights, a user picks a trade-off from the non-dominated set of
(``eta`` high, RMS body acceleration low, RMS tire dynamic load low):

- one design variable: computed exactly on a dense grid (every non-dominated grid point is
  kept);
- several (``c_s``, ``k_s``, ``R_L``, any of a model's parameters): by pymoo's NSGA-II, seeded.

On any model and excitation (a harmonic road or an ISO 8608 road at a speed), with the terms of
the objective (:mod:`regensus.design.objective`).

Constraints (peak limits) are applied in both: infeasible designs never enter the front.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError
from ..io.labelled import Labelled
from ..io.threads import one_blas_thread
from .excitation import excitation
from .objective import Constraints, Objective, default_bounds

__all__ = ["pareto_front", "ParetoFront", "non_dominated", "METHODS"]

#: the methods of a front: ``grid`` for one design variable, ``nsga2`` for more, ``auto``
#: choosing so
METHODS = ("auto", "grid", "nsga2")


OBJECTIVES = ("eta", "body_acc_rms", "tire_load_rms")


@dataclass(repr=False)
class ParetoFront(Labelled):
    """Non-dominated designs, sorted by the first variable."""

    variables: tuple
    x: np.ndarray  #: (n, variables) [SI units]
    eta: np.ndarray  #: [1] (band mean when a band is given)
    body_acc_rms: np.ndarray  #: [m/s^2]
    tire_load_rms: np.ndarray  #: [N]
    frequency: np.ndarray | None  #: [Hz] (None on an ISO road)
    method: str
    seed: int | None
    candidates: int  #: designs evaluated
    model: str = "quarter"
    excitation: dict = None  #: the road the designs were judged on

    def to_xarray(self):
        """The front as an ``xarray.Dataset`` along ``design``: the variables as
        coordinates, the three metrics as variables.

        Returns
        -------
        xarray.Dataset
        """
        from ..io.labelled import dataset, output, var
        from ..model.fields import unit_of

        d = ("design",)
        coords = {"design": var(d, np.arange(self.eta.size))}
        for i, v in enumerate(self.variables):
            coords[v] = var(d, self.x[:, i], unit_of(v), f"design variable {v}")
        return dataset({
            **{k: output(d, getattr(self, k), k) for k in ("eta", "body_acc_rms",
                                                            "tire_load_rms")},
        }, coords, {"title": "regensus Pareto front", "method": self.method, "seed": self.seed,
                    "candidates": self.candidates, "model": self.model,
                    "excitation": self.excitation})

    def headline(self) -> dict:
        return {"designs": (int(self.eta.size), ""), "variables": (", ".join(self.variables), ""),
                "eta": (np.asarray(self.eta), "1"), "method": (self.method, "")}

    def plot(self, ax=None):
        """The front (see :func:`regensus.output.plots.pareto_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import pareto_figure

        return pareto_figure(self, ax=ax)

    def to_dict(self) -> dict:
        return {"variables": list(self.variables),
                "x": {v: self.x[:, i].tolist() for i, v in enumerate(self.variables)},
                "eta": self.eta.tolist(), "body_acc_rms": self.body_acc_rms.tolist(),
                "tire_load_rms": self.tire_load_rms.tolist(),
                "model": self.model, "excitation": self.excitation, "method": self.method,
                "seed": self.seed, "candidates": self.candidates, "size": int(self.eta.size)}

    def columns(self) -> dict:
        from ..model.fields import unit_of

        units = {v: unit_of(v) for v in self.variables}
        cols = {f"{v} [{units[v]}]": self.x[:, i] for i, v in enumerate(self.variables)}
        cols.update({"eta [1]": self.eta, "body_acc_rms [m/s^2]": self.body_acc_rms,
                     "tire_load_rms [N]": self.tire_load_rms})
        return cols


def non_dominated(costs: np.ndarray) -> np.ndarray:
    """Mask of the rows of ``costs`` (all minimised) that no other row dominates.

    pymoo's non-dominated sorting, first front only.

    Parameters
    ----------
    costs : numpy.ndarray
        Shape (n, objectives), every objective minimised.

    Returns
    -------
    numpy.ndarray of bool
        Shape (n,).

    References
    ----------
    .. [1] K. Deb, A. Pratap, S. Agarwal and T. Meyarivan, "A fast and elitist multiobjective
       genetic algorithm: NSGA-II", IEEE Trans. Evol. Comput. 6 (2002) 182-197.
    """
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

    costs = np.asarray(costs, dtype=float)
    keep = np.zeros(costs.shape[0], dtype=bool)
    if costs.shape[0]:
        keep[NonDominatedSorting().do(costs, only_non_dominated_front=True)] = True
    return keep


def _front(obj: Objective, x: np.ndarray, method, seed, candidates) -> ParetoFront:
    m = obj.metrics(x, count=False)
    feasible = obj.constraints.violation(m) == 0
    x, m = x[feasible], {k: v[feasible] for k, v in m.items()}
    costs = np.column_stack([-m["eta"], m["body_acc_rms"], m["tire_load_rms"]])
    keep = non_dominated(costs) if len(costs) else np.zeros(0, bool)
    order = np.argsort(x[keep][:, 0])
    return ParetoFront(variables=obj.variables, x=x[keep][order], eta=m["eta"][keep][order],
                       body_acc_rms=m["body_acc_rms"][keep][order],
                       tire_load_rms=m["tire_load_rms"][keep][order],
                       frequency=obj.frequency, method=method, seed=seed, candidates=candidates,
                       model=obj.model.name, excitation=obj.excitation.to_dict())


@one_blas_thread
def pareto_front(model, excite, *, variables=("c_s",), constraints: Constraints | None = None,
                 bounds=None, amplitude=0.015, speed=None, speed_trace=None, gd0=None,
                 lines: int = 2000, method: str = "auto", points: int = 2001, population: int = 100,
                 generations: int = 100, seed: int = 0, solver="auto",
                 policy="warn", progress=False) -> ParetoFront:
    """The designs no other design beats in all of (``eta`` high, RMS comfort acceleration
    low, RMS load of the worst tire low), on any model and excitation.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The base design.
    excite : float, array, str, RoadProfile, path or list of RouteSegment
        A frequency [Hz] or band (band means of each term), an ISO 8608 class at ``speed``, a
        measured profile at ``speed``, or a route (see
        :func:`~regensus.design.excitation.excitation`).
    variables : sequence of str
        The design variables (the model's parameters or their shorthands).
    constraints : Constraints, optional
        Peak limits of Eq. (4.2): infeasible designs never enter the front.
    bounds : dict, optional
        Name -> ``(low, high)`` (default :func:`~regensus.design.objective.default_bounds`).
    amplitude : float or array
        Road amplitude of a harmonic road [m].
    speed : float, optional
        Vehicle speed [m/s] (half and full cars; an ISO road).
    speed_trace : str, path-like or (time, speed), optional
        A measured profile driven along these times [s] and speeds [m/s], or their file,
        instead of at one speed (a trip, :func:`regensus.response.trip_road.load_speed_trace`):
        judged by the trip's periodic steady state in time.
    gd0 : float, optional
        ``G_d(n0)`` [m^3] of an ISO road instead of its class.
    lines : int
        Spectral lines of an ISO road.
    method : {"auto", "grid", "nsga2"}
        ``grid``: every non-dominated point of a dense grid of one variable (exact);
        ``nsga2``: pymoo's NSGA-II, seeded, for any number; ``auto``: the grid for one
        variable, NSGA-II for more.
    points : int
        Grid points of ``grid``.
    population, generations : int
        NSGA-II's sizes.
    seed : int
        Seed of NSGA-II.
    solver : {"auto", "general"}
        The model's fast path, or the general solve.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    progress : bool
        A progress bar of NSGA-II's generations on stderr, on a terminal only.

    Returns
    -------
    ParetoFront

    References
    ----------
    .. [1] K. Miettinen, Nonlinear Multiobjective Optimization, Kluwer (1999), ch. 2
       (Pareto optimality).
    .. [2] K. Deb, A. Pratap, S. Agarwal and T. Meyarivan, "A fast and elitist multiobjective
       genetic algorithm: NSGA-II", IEEE Trans. Evol. Comput. 6 (2002) 182-197.
    .. [3] J. Blank and K. Deb, "pymoo: Multi-objective optimization in Python", IEEE Access 8
       (2020) 89497-89509.
    """
    from ..io.limits import (
        MAX_ITERATIONS,
        MAX_OPTIMIZE_EVALUATIONS,
        MAX_PARTICLES,
        MAX_VALUES,
        check_budget,
        check_choice,
        check_count,
        check_seed,
    )

    check_choice(method, "method", METHODS)
    # every setting checked, whichever method reads it
    points = check_count(points, "points", 2, MAX_VALUES // 10)
    population = check_count(population, "population", 4, MAX_PARTICLES)
    generations = check_count(generations, "generations", 1, MAX_ITERATIONS)
    seed = check_seed(seed)
    e = excitation(excite, amplitude=amplitude, speed=speed, speed_trace=speed_trace,
                   gd0=gd0, lines=lines)
    obj = Objective(model, e, (1.0, 1.0, 1.0), "ratio", amplitude, constraints, variables,
                    "eta", speed, solver, policy)
    b = default_bounds(obj.model, obj.variables, bounds)
    if method == "auto":
        method = "grid" if len(obj.variables) == 1 else "nsga2"
    if method == "grid":
        if len(obj.variables) != 1:
            raise RegensusInputError("the grid front takes one design variable; use nsga2 "
                                     "for more")
        lo, hi = b[obj.variables[0]]
        return _front(obj, np.linspace(lo, hi, points)[:, None], "grid", None, points)
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    check_budget(float(population) * generations, MAX_OPTIMIZE_EVALUATIONS,
                 "NSGA-II evaluations (population x generations)")
    xl = np.array([b[v][0] for v in obj.variables])
    xu = np.array([b[v][1] for v in obj.variables])

    class _Problem(Problem):
        def __init__(self):
            super().__init__(n_var=len(xl), n_obj=3, n_ieq_constr=1, xl=xl, xu=xu)

        def _evaluate(self, X, out, *args, **kwargs):
            m = obj.metrics(X)
            out["F"] = np.column_stack([-m["eta"], m["body_acc_rms"], m["tire_load_rms"]])
            out["G"] = obj.constraints.violation(m)[:, None]

    callback = None
    if progress:
        from pymoo.core.callback import Callback
        from tqdm import tqdm

        class _Bar(Callback):  # one step a generation
            def __init__(self):
                super().__init__()
                self.bar = tqdm(total=int(generations), unit="generation", desc="NSGA-II",
                                leave=False, disable=None)  # on a terminal only

            def notify(self, algorithm):
                self.bar.update(1)

        callback = _Bar()
    try:
        res = minimize(_Problem(), NSGA2(pop_size=int(population)), ("n_gen", int(generations)),
                       seed=int(seed), verbose=False,
                       **({} if callback is None else {"callback": callback}))
    finally:
        if callback is not None:
            callback.bar.close()
    X = np.atleast_2d(res.X) if res.X is not None else np.zeros((0, len(xl)))
    return _front(obj, X, "nsga2", seed, obj.evaluations)
