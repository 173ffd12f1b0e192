"""Pareto fronts of (efficiency, comfort, road holding) over the design variables.

Instead of guessing weights, a user picks a trade-off from the non-dominated set of
(``eta`` high, RMS body acceleration low, RMS tire dynamic load low):

- :func:`pareto_front_1d`: for ``c_s`` alone, computed exactly on a dense grid (every
  non-dominated grid point is kept);
- :func:`pareto_front_nsga2`: for several variables (``c_s``, ``k_s``, ``R_L`` or ``c_eq``), by
  pymoo's NSGA-II, seeded.

Constraints (peak limits) are applied in both: infeasible designs never enter the front.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.labelled import Labelled
from .objective import Constraints, Objective

__all__ = [
    "pareto_front_1d",
    "pareto_front_nsga2",
    "pareto_front_vehicle",
    "ParetoFront",
    "non_dominated",
]


OBJECTIVES = ("eta", "body_acc_rms", "tire_load_rms")


@dataclass(repr=False)
class ParetoFront(Labelled):
    """Non-dominated designs, sorted by the first variable."""

    variables: tuple
    x: np.ndarray  #: (n, variables) [SI units]
    eta: np.ndarray  #: [1] (band mean when a band is given)
    body_acc_rms: np.ndarray  #: [m/s^2]
    tire_load_rms: np.ndarray  #: [N]
    frequency: np.ndarray  #: [Hz]
    method: str
    seed: int | None
    candidates: int  #: designs evaluated

    def to_xarray(self):
        """The front as an ``xarray.Dataset`` along ``design``: the variables as
        coordinates, the three metrics as variables.

        Returns
        -------
        xarray.Dataset
        """
        from ..io.labelled import dataset, var
        from .optimize import _unit_of

        d = ("design",)
        coords = {"design": var(d, np.arange(self.eta.size))}
        for i, v in enumerate(self.variables):
            coords[v] = var(d, self.x[:, i], _unit_of(v), f"design variable {v}")
        return dataset({
            "eta": var(d, self.eta, "1", "energy efficiency"),
            "body_acc_rms": var(d, self.body_acc_rms, "m/s^2", "RMS body acceleration"),
            "tire_load_rms": var(d, self.tire_load_rms, "N", "RMS tire dynamic load"),
        }, coords, {"title": "regensus Pareto front", "method": self.method, "seed": self.seed,
                    "candidates": self.candidates, "frequency_Hz": list(self.frequency)})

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
                "frequency": self.frequency.tolist(), "method": self.method, "seed": self.seed,
                "candidates": self.candidates, "size": int(self.eta.size)}

    def columns(self) -> dict:
        from ..model.params import FIELD_BY_NAME

        units = {v: FIELD_BY_NAME[v].unit if v in FIELD_BY_NAME else "N·s/m"
                 for v in self.variables}  # the one non-parameter variable is c_eq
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
                       frequency=obj.frequency, method=method, seed=seed, candidates=candidates)


def pareto_front_1d(params, frequency, bounds=(50.0, 3000.0), points: int = 2001,
                    amplitude=0.015, constraints: Constraints | None = None,
                    policy="warn") -> ParetoFront:
    """The exact front over ``c_s`` alone at a frequency or band (band means of each metric).

    Parameters
    ----------
    frequency : float or array
        Frequency [Hz], or the frequencies of a band.
    bounds : (low, high)
        Range of ``c_s`` [N·s/m].
    points : int
        Grid points; every non-dominated one is kept.

    Returns
    -------
    ParetoFront
        The non-dominated dampers, with ``eta`` [1], RMS body acceleration [m/s^2] and RMS
        tire load [N].

    References
    ----------
    .. [1] K. Miettinen, Nonlinear Multiobjective Optimization, Kluwer (1999), ch. 2
       (Pareto optimality).
    """
    from ..io.limits import MAX_VALUES, check_count
    from .objective import check_bounds

    lo, hi = check_bounds(bounds, "c_s")
    points = check_count(points, "points", 2, MAX_VALUES // 10)
    obj = Objective(params, frequency, (1.0, 1.0, 1.0), "ratio", amplitude, constraints,
                    ("c_s",), policy=policy)
    x = np.linspace(lo, hi, points)[:, None]
    return _front(obj, x, "exact-grid", None, int(points))


def pareto_front_nsga2(params, frequency, variables=("c_s", "k_s", "R_L"), bounds=None,
                       population: int = 100, generations: int = 100, seed: int = 0,
                       amplitude=0.015, constraints: Constraints | None = None,
                       policy="warn", speed=None) -> ParetoFront:
    """The front over several design variables by NSGA-II (pymoo), seeded; of the quarter car
    (a ``Params``) or of any vehicle model (a ``VehicleModel``: its ``eta``, comfort
    acceleration and worst tire's load, as :func:`pareto_front_vehicle`).

    The constraints enter NSGA-II as inequality constraints ``violation <= 0``.

    Parameters
    ----------
    params : Params or VehicleModel
        Base set, or base model.
    frequency : float or array
        Frequency [Hz] or band.
    variables : sequence of str
        Design variables (a vehicle model's parameter names, e.g. ``c_s_front``).
    bounds : dict, optional
        Name -> ``(low, high)``.
    population, generations : int
        NSGA-II's sizes.
    seed : int
        Seed of the run.
    amplitude : float or array
        Road amplitude [m].
    constraints : Constraints, optional
        Limits of Eq. (4.2).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    speed : float, optional
        Vehicle speed [m/s] (a half or full car's wheels meet the road at different times).

    Returns
    -------
    ParetoFront

    References
    ----------
    .. [1] K. Deb, A. Pratap, S. Agarwal and T. Meyarivan, "A fast and elitist multiobjective
       genetic algorithm: NSGA-II", IEEE Trans. Evol. Comput. 6 (2002) 182-197.
    .. [2] J. Blank and K. Deb, "pymoo: Multi-objective optimization in Python", IEEE Access 8
       (2020) 89497-89509.
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    from ..io.limits import (
        MAX_ITERATIONS,
        MAX_OPTIMIZE_EVALUATIONS,
        MAX_PARTICLES,
        check_budget,
        check_count,
        check_seed,
    )
    from .optimize import default_bounds

    population = check_count(population, "population", 4, MAX_PARTICLES)
    generations = check_count(generations, "generations", 1, MAX_ITERATIONS)
    seed = check_seed(seed)
    check_budget(float(population) * generations, MAX_OPTIMIZE_EVALUATIONS,
                 "NSGA-II evaluations (population x generations)")
    from ..model import VehicleModel

    if isinstance(params, VehicleModel):
        from .objective import VehicleObjective

        obj = VehicleObjective(params, frequency, (1.0, 1.0, 1.0), "ratio", amplitude,
                               constraints, tuple(variables), speed=speed, policy=policy)
    else:
        obj = Objective(params, frequency, (1.0, 1.0, 1.0), "ratio", amplitude, constraints,
                        variables, policy=policy)
    b = default_bounds(params, variables, bounds)
    xl = np.array([b[v][0] for v in variables])
    xu = np.array([b[v][1] for v in variables])

    class _Problem(Problem):
        def __init__(self):
            super().__init__(n_var=len(variables), n_obj=3, n_ieq_constr=1, xl=xl, xu=xu)

        def _evaluate(self, X, out, *args, **kwargs):
            m = obj.metrics(X)
            out["F"] = np.column_stack([-m["eta"], m["body_acc_rms"], m["tire_load_rms"]])
            out["G"] = obj.constraints.violation(m)[:, None]

    res = minimize(_Problem(), NSGA2(pop_size=int(population)), ("n_gen", int(generations)),
                   seed=int(seed), verbose=False)
    X = np.atleast_2d(res.X) if res.X is not None else np.zeros((0, len(variables)))
    return _front(obj, X, "nsga2", seed, obj.evaluations)


def pareto_front_vehicle(model, frequency, variable: str, bounds=None, points: int = 2001,
                         amplitude=0.015, constraints: Constraints | None = None, speed=None,
                         policy="warn") -> ParetoFront:
    """The exact front over one parameter of any vehicle model (band means of each metric):
    the vehicle's ``eta``, its comfort acceleration and its worst tire's load.

    Parameters
    ----------
    model : VehicleModel
        The base vehicle.
    frequency : float or array
        Frequency [Hz], or the frequencies of a band.
    variable : str
        The model parameter (e.g. ``c_s_rear``).
    bounds : (low, high), optional
        Its range (default 0.1 to 4 times its base value).
    points : int
        Grid points; every non-dominated one is kept.
    speed : float, optional
        Vehicle speed [m/s] (half and full cars).

    Returns
    -------
    ParetoFront

    References
    ----------
    .. [1] K. Miettinen, Nonlinear Multiobjective Optimization, Kluwer (1999), ch. 2.
    """
    from ..io.limits import MAX_VALUES, check_count
    from .objective import VehicleObjective
    from .optimize import default_bounds

    points = check_count(points, "points", 2, MAX_VALUES // 100)
    lo, hi = default_bounds(model, (variable,), None if bounds is None else
                            {variable: bounds})[variable]
    obj = VehicleObjective(model, frequency, (1.0, 1.0, 1.0), "ratio", amplitude, constraints,
                           (variable,), speed, policy)
    return _front(obj, np.linspace(lo, hi, points)[:, None], "exact-grid", None, points)
