"""Design optimisation, Sec. 4, on any model and excitation: the paper's particle swarm, the
exact optimum, and a schedule.

- :func:`optimize_exact`: for one design variable, a dense scan then bounded refinement gives the
  global constrained minimum to 1e-6 relative (the reference every swarm result is measured
  against);
- :func:`particle_swarm`: a vectorised global-best swarm at the paper's settings (population 100,
  learning factors 2 and 2, inertia 0.8), with Deb's feasibility rule for the constraints; any
  number of design variables;
- :func:`optimize`: either, with the result reporting the gap to the exact optimum;

:func:`regensus.design.schedule.schedule` runs the exact optimum excitation by excitation.

Infeasible problems (no design inside the bounds meets the constraints) are reported as such,
with the least violation found: never a silent bound value.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from ..io.errors import RegensusInputError
from ..io.labelled import Labelled
from ..io.threads import one_blas_thread
from ..model.fields import unit_of
from .excitation import excitation
from .objective import (
    Constraints,
    Objective,
    check_bounds,
    default_bounds,
)

__all__ = [
    "optimize",
    "optimize_exact",
    "particle_swarm",
    "OptimizationResult",
    "on_bound",
    "METHODS",
]


#: the paper's swarm settings (Sec. 4)
PSO_DEFAULTS = dict(particles=100, iterations=100, c1=2.0, c2=2.0, inertia=0.8)
#: the methods of an optimum: the particle swarm (the paper's) or the exact scan
METHODS = ("pso", "exact")


@dataclass(repr=False)
class OptimizationResult(Labelled):
    """Outcome of one optimisation (one frequency or band)."""

    variables: tuple
    x_opt: list  #: optimum found by ``method`` [SI units of the variables]
    x_exact: list | None  #: the exact optimum (one variable) or None
    gap: float | None  #: relative gap of the objective to the exact optimum's [1]
    eta: float
    body_acc_rms: float
    tire_load_rms: float
    body_acc_peak: float
    tire_load_peak: float
    objective: float
    feasible: bool
    violation: float  #: summed relative excess over the constraint limits [1]
    evaluations: int
    method: str
    form: str
    objective_text: str
    weights: tuple
    frequency: list | None  #: the harmonic road's frequencies [Hz] (None on an ISO road)
    amplitude: list | None  #: [m]
    bounds: dict
    constraints: dict
    seed: int | None
    #: per design variable, True where the optimum sits on a bound (the bound may bind)
    at_bound: dict = field(default_factory=dict)
    #: the peak dynamic tire force reaches the static wheel load: the wheel leaves the road
    lift_off: bool = False
    tire_force_peak: float = float("nan")  #: peak dynamic tire force (spring + damping) [N]
    static_wheel_load: float = float("nan")  #: (m_s + m_t) g [N]
    settings: dict = field(default_factory=dict)
    reference: dict = field(default_factory=dict)
    history: list = field(default_factory=list)  #: best objective per swarm iteration
    model: str = "quarter"
    excitation: dict = field(default_factory=dict)  #: the road the design was judged on
    #: the mean power to the motors' loads at the optimum [W] (a band's mean)
    p_load: float = float("nan")

    @property
    def c_s_opt(self):
        return self.x_opt[self.variables.index("c_s")] if "c_s" in self.variables else None

    @property
    def c_s_exact(self):
        if self.x_exact is None or "c_s" not in self.variables:
            return None
        return self.x_exact[self.variables.index("c_s")]

    ROWS = ()

    def to_xarray(self):
        """The optimum as an ``xarray.Dataset``: the design on a ``variable`` axis, its metrics
        as scalars.

        Returns
        -------
        xarray.Dataset
            Method, form, weights, seed and bounds in the dataset's ``attrs``.
        """
        from ..io.labelled import dataset, output, var

        vs = list(self.variables)
        coords = {"variable": var(("variable",), vs),
                  "unit": var(("variable",), [unit_of(v) for v in vs])}
        exact = self.x_exact if self.x_exact is not None else [np.nan] * len(vs)
        variables = {
            "x_opt": var(("variable",), self.x_opt, "unit column", "optimum found"),
            "x_exact": var(("variable",), exact, "unit column", "exact optimum (one variable)"),
            "at_bound": output(("variable",), [bool(self.at_bound.get(v, False)) for v in vs],
                               "at_bound"),
        }
        for k in ("eta", "p_load", "body_acc_rms", "tire_load_rms", "body_acc_peak",
                  "tire_load_peak", "tire_force_peak", "static_wheel_load", "objective",
                  "violation", "feasible", "lift_off"):  # at the optimum
            variables[k] = output((), getattr(self, k), k)
        variables["gap"] = output((), np.nan if self.gap is None else self.gap, "gap")
        return dataset(variables, coords, {
            "title": "regensus damper optimisation", "method": self.method, "form": self.form,
            "objective": self.objective_text, "weights": list(self.weights),
            "seed": self.seed, "evaluations": self.evaluations,
            "model": self.model, "excitation": self.excitation, "bounds": self.bounds,
            "constraints": self.constraints})

    def headline(self) -> dict:
        out = {v: (x, unit_of(v)) for v, x in zip(self.variables, self.x_opt)}
        out.update(eta=(self.eta, "1"), p_load=(self.p_load, "W"),
                   body_acc_rms=(self.body_acc_rms, "m/s^2"),
                   tire_load_rms=(self.tire_load_rms, "N"), feasible=(self.feasible, ""),
                   method=(self.method, ""))
        return out

    def to_dict(self) -> dict:
        d = asdict(self)
        d["variables"] = list(self.variables)
        d["c_s_opt"] = self.c_s_opt
        d["c_s_exact"] = self.c_s_exact
        if any(not np.isfinite(h) for h in self.history):
            d["null_reasons"] = {"history": "null at iterations where no particle of the swarm "
                                            "was feasible yet"}
        return d

    def design_curve(self, points: int = 400) -> dict:
        """Fig. 4's data: ``eta`` and the weighted metric (the comfort acceleration's RMS, or
        the worst tire's load's where road holding weighs more) against the first design
        variable over its bounds, the others at their optimum, on the optimum's road.

        Parameters
        ----------
        points : int
            Values of the variable [1].

        Returns
        -------
        dict
            ``variable`` (its name), the values under that name, ``eta``, ``metric`` (the
            metric's glossary name) and the metric's values under that name, and the road:
            ``road`` (in words) and ``kind`` (``harmonic``, ``random road``, ``profile`` or
            ``route``).
        """
        from ..io.limits import check_count

        obj = getattr(self, "_objective", None)
        if obj is None:
            raise RegensusInputError("this optimum was not computed here (it holds no "
                                     "objective): run regensus.optimize for its design curve")
        points = check_count(points, "points", 2, 100_000)
        v = self.variables[0]
        x = np.linspace(*self.bounds[v], points)
        others = {k: xv for k, xv in zip(self.variables, self.x_opt) if k != v}
        curve = Objective(obj.model.replace(**others), obj.excitation, obj.weights, obj.form,
                          constraints=obj.constraints, variables=(v,), speed=obj.speed,
                          solver=obj.solver, policy=obj.policy)
        values = curve.metrics(x[:, None], count=False)
        key = "tire_load_rms" if self.weights[2] > self.weights[1] else "body_acc_rms"
        return {"variable": v, v: x, "eta": values["eta"], "metric": key, key: values[key],
                "road": obj.excitation.describe(), "kind": obj.excitation.kind}

    def plot(self, ax=None):
        """Fig. 4 of the optimum: its design curve, the optimum and the limit (see
        :func:`regensus.output.plots.optimum_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..output.plots import optimum_figure

        return optimum_figure(self, ax=ax)

    def bound_notes(self) -> list[str]:
        """One line per design variable whose optimum sits on a bound."""
        out = []
        for v, hit in self.at_bound.items():
            if hit:
                lo, hi = self.bounds[v]
                x = self.x_opt[self.variables.index(v)]
                side = "lower" if abs(x - lo) <= abs(x - hi) else "upper"
                out.append(f"{v} = {x:.6g} is on its {side} bound ({lo:g}:{hi:g}); the optimum "
                           "may lie beyond it: widen --bounds")
        return out


def _finish(obj: Objective, x, method, seed, settings, bounds, x_exact=None, J_exact=None,
            history=()):
    m = obj.metrics(np.atleast_2d(x), count=False)
    J = float(obj.value(m)[0])
    viol = float(obj.constraints.violation(m)[0])
    gap = None
    if J_exact is not None:
        gap = abs(J - J_exact) / max(abs(J_exact), 1e-300)
    at_bound = {v: bool(on_bound(xv, *bounds[v])) for v, xv in zip(obj.variables, np.ravel(x))}
    force = float(m["tire_force_peak"][0])
    ratio = float(np.ravel(obj.lift_off_ratio(m))[0])
    static = force / ratio if ratio > 0 else float("nan")
    result = OptimizationResult(
        variables=obj.variables, x_opt=[float(v) for v in np.ravel(x)],
        x_exact=None if x_exact is None else [float(v) for v in np.ravel(x_exact)], gap=gap,
        eta=float(m["eta"][0]), body_acc_rms=float(m["body_acc_rms"][0]),
        tire_load_rms=float(m["tire_load_rms"][0]), body_acc_peak=float(m["body_acc_peak"][0]),
        tire_load_peak=float(m["tire_load_peak"][0]), objective=J, feasible=viol == 0.0,
        violation=viol, evaluations=obj.evaluations, method=method, form=obj.form,
        objective_text=obj.describe(), weights=obj.weights,
        frequency=None if obj.frequency is None else [float(f) for f in obj.frequency],
        amplitude=None if obj.amplitude is None else [float(a) for a in obj.amplitude],
        bounds={k: list(v) for k, v in bounds.items()}, constraints=obj.constraints.to_dict(),
        seed=seed, at_bound=at_bound, lift_off=ratio >= 1.0, tire_force_peak=force,
        static_wheel_load=static, settings=settings, reference=obj.reference,
        history=list(history), model=obj.model.name, excitation=obj.excitation.to_dict(),
        p_load=float(m["p_load"][0]))
    result._objective = obj  # for the design curve; not a field (to_dict leaves it out)
    return result


def on_bound(x, lo, hi, rtol: float = 1e-6):
    """True where ``x`` is within ``rtol`` of the range ``[lo, hi]`` from one of its ends.

    Parameters
    ----------
    x : numeric
        Values.
    lo, hi : numeric
        The range.
    rtol : float
        Tolerance relative to the range's width [1].

    Returns
    -------
    bool or numpy.ndarray

    References
    ----------
    .. [1] The flag of docs/model.md: an optimum on a bound may lie beyond it.
    """
    tol = rtol * (hi - lo)
    return (np.abs(x - lo) <= tol) | (np.abs(x - hi) <= tol)


#: the exact method's scan and refinement: ``(scan points, refinement)``. Where an
#: evaluation is a closed form (the quarter car on a harmonic road) the scan is dense and each
#: refinement scans the bracket again with 101 points, vectorised; where it is a general solve
#: (a vehicle, or an ISO road's spectral integral) a coarser scan is refined by golden-section
#: search, one evaluation a step. Both refine to ``xtol``.
EXACT_SCAN = {"closed form": (2001, 101), "general": (61, "golden")}


def _exact_1d(obj: Objective, lo: float, hi: float, grid: int | None = None,
              xtol: float = 1e-9):
    """Global constrained minimum of a one-variable objective on ``[lo, hi]``.

    A scan (``grid`` points, geometric when the range spans more than a decade; default
    :data:`EXACT_SCAN`), then bounded refinement of the bracket of two grid steps around the
    best point until it is narrower than ``xtol`` relative. Feasible points beat infeasible
    ones; with no feasible point the least violation is minimised instead (the order of
    ``(violation, J)``), and a constrained optimum on a limit converges onto the limit like an
    interior one.
    """
    scan, refine = _scan(obj)
    grid = scan if grid is None else grid
    xs = np.geomspace(lo, hi, grid) if hi / lo > 10 else np.linspace(lo, hi, grid)
    while True:
        J, v = obj(xs[:, None])
        k = int(np.lexsort((J, v))[0])
        best = float(xs[k])
        a, b = xs[max(k - 1, 0)], xs[min(k + 1, xs.size - 1)]
        if b - a <= xtol * max(abs(best), 1.0):
            return best
        if refine == "golden":
            return _golden(obj, float(a), float(b), best, xtol)
        xs = np.linspace(a, b, refine)


def _golden(obj: Objective, a: float, b: float, best: float, xtol: float) -> float:
    """Golden-section search of ``[a, b]`` in the order of ``(violation, J)``: unimodal where
    ``J`` is on the feasible interval and the violation grows away from it."""
    def key(x):
        J, v = obj(np.array([[x]]))
        return (float(v[0]), float(J[0]))

    r = (np.sqrt(5.0) - 1.0) / 2.0
    c, d = b - r * (b - a), a + r * (b - a)
    kc, kd = key(c), key(d)
    while b - a > xtol * max(abs(best), 1.0):
        if kc <= kd:
            b, d, kd = d, c, kc
            c = b - r * (b - a)
            kc = key(c)
        else:
            a, c, kc = c, d, kd
            d = a + r * (b - a)
            kd = key(d)
    return c if kc <= kd else d


def _scan(obj: Objective) -> tuple:
    return EXACT_SCAN["closed form" if obj.closed_form else "general"]


def optimize_exact(obj: Objective, bounds: dict) -> OptimizationResult:
    """The exact constrained optimum of a one-variable objective (see :func:`_exact_1d`).

    Parameters
    ----------
    obj : Objective
        A one-variable objective.
    bounds : dict
        The variable -> ``(low, high)``.

    Returns
    -------
    OptimizationResult

    References
    ----------
    .. [1] R. P. Brent, Algorithms for Minimization without Derivatives, Prentice-Hall (1973)
       (SciPy's bounded scalar minimisation, after a dense scan).
    """
    if len(obj.variables) != 1:
        raise RegensusInputError("the exact method takes one design variable; use pso for more")
    name = obj.variables[0]
    lo, hi = check_bounds(bounds[name], name)
    x = _exact_1d(obj, lo, hi)
    J = float(obj.value(obj.metrics(np.array([[x]]), count=False))[0])
    scan, refine = _scan(obj)
    return _finish(obj, [x], "exact", None, {"grid": scan, "refine": refine, "xtol": 1e-9},
                   bounds, [x], J)


def particle_swarm(obj: Objective, bounds: dict, seed: int = 0, particles: int = 100,
                   iterations: int = 100, c1: float = 2.0, c2: float = 2.0,
                   inertia: float = 0.8, velocity_clamp: float = 0.5, progress: bool = False):
    """Global-best particle swarm over the design variables, vectorised over the swarm.

    Parameters
    ----------
    obj : Objective
    bounds : dict
        ``{variable: (low, high)}`` [SI units].
    seed : int
        Seed of the initial positions and of the random coefficients.
    particles, iterations : int
        Swarm size and iterations (the paper: 100 particles).
    c1, c2 : float
        Cognitive and social learning factors (the paper: 2 and 2).
    inertia : float
        Inertia weight (the paper: 0.8).
    velocity_clamp : float
        Largest step per iteration as a fraction of each variable's range: with w = 0.8 and
        c1 + c2 = 4 the unclamped swarm does not converge (Clerc-Kennedy), so it is clamped.
    progress : bool
        A progress bar of the iterations on stderr, on a terminal only (a design of a vehicle
        on a random road or a measured one costs milliseconds, and the swarm evaluates
        ``particles x (iterations + 1)`` of them).

    Returns
    -------
    (x_best, history)
        Best position and the best objective after each iteration.

    Notes
    -----
    Constraints by Deb's feasibility rule: a feasible point beats an infeasible one, two
    infeasible points compare by violation, two feasible ones by ``J``. Positions leaving the
    bounds are put back on them and their velocity is zeroed.

    References
    ----------
    .. [1] J. Kennedy and R. Eberhart, "Particle swarm optimization", Proc. IEEE ICNN (1995)
       1942-1948.
    .. [2] K. Deb, "An efficient constraint handling method for genetic algorithms", Comput.
       Methods Appl. Mech. Eng. 186 (2000) 311-338.
    """
    from ..io.limits import MAX_ITERATIONS, MAX_PARTICLES, check_count, check_seed

    particles = check_count(particles, "particles", 1, MAX_PARTICLES)
    iterations = check_count(iterations, "iterations", 1, MAX_ITERATIONS)
    rng = np.random.default_rng(check_seed(seed))
    lo = np.array([check_bounds(bounds[v], v)[0] for v in obj.variables])
    hi = np.array([check_bounds(bounds[v], v)[1] for v in obj.variables])
    span = hi - lo
    d = lo.size
    x = lo + rng.random((particles, d)) * span
    vel = (rng.random((particles, d)) - 0.5) * span * 0.1
    J, viol = obj(x)
    pbest, pJ, pv = x.copy(), J.copy(), viol.copy()
    g = np.lexsort((pJ, pv))[0]
    history = [float(pJ[g]) if pv[g] == 0 else float("nan")]
    vmax = velocity_clamp * span
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=int(iterations), unit="iteration", desc="swarm", leave=False,
                   disable=None)  # on a terminal only
    for _ in range(int(iterations)):
        r1 = rng.random((particles, d))
        r2 = rng.random((particles, d))
        vel = inertia * vel + c1 * r1 * (pbest - x) + c2 * r2 * (pbest[g] - x)
        np.clip(vel, -vmax, vmax, out=vel)
        x = x + vel
        out = (x < lo) | (x > hi)
        x = np.clip(x, lo, hi)
        vel[out] = 0.0
        J, viol = obj(x)
        better = (viol < pv) | ((viol == pv) & (J < pJ))
        pbest[better], pJ[better], pv[better] = x[better], J[better], viol[better]
        g = np.lexsort((pJ, pv))[0]
        history.append(float(pJ[g]) if pv[g] == 0 else float("nan"))
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    return pbest[g].copy(), history


@one_blas_thread
def optimize(model, excite, *, variables=("c_s",), weights=(1.0, 1.0, 1.0), form="ratio",
             efficiency="eta", constraints: Constraints | None = None, bounds=None,
             amplitude=0.015, speed=None, speed_trace=None, gd0=None, lines: int = 2000,
             method="pso", seed=0, solver="auto", policy="warn", progress=False,
             **pso_settings) -> OptimizationResult:
    """Optimise design variables of any model under a harmonic road (a frequency or band), an
    ISO 8608 road, a measured profile at a speed or along a speed trace (a trip), or a route.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The base design (a ``Params`` set is the quarter car).
    excite : float, array, str, RoadProfile, path or list of RouteSegment
        A frequency [Hz] or the frequencies of a band (their terms averaged), an ISO 8608
        class ``"A"``-``"H"`` driven at ``speed``, a measured profile (or its ``.crg`` or
        ``.csv`` file) driven at ``speed``, or a route (or its ``.toml`` file); see
        :func:`~regensus.design.excitation.excitation`.
    variables : sequence of str
        The model's parameters to optimise, or shorthands (``c_s`` sets every suspension
        damper of a vehicle; ``c_s.front`` an axle's).
    weights : (r1, r2, r3) or str
        See :mod:`regensus.design.objective`, or a preset of Table 2 by name (``"1hz"``,
        ``"10hz"``; default equal weights on the normalised terms).
    form : str
        Objective form, one of ``objective.FORMS``.
    efficiency : {"eta", "load"}
        The efficiency term: ``eta`` or the share reaching the motors' loads.
    constraints : Constraints, optional
        Peak limits, default Eq. (4.2): 4 m/s² and 3000 N.
    bounds : dict, optional
        ``{variable: (low, high)}``; default :func:`~regensus.design.objective.default_bounds`
        (``c_s`` 50-3000 N·s/m on the paper's set).
    amplitude : float or array
        Road amplitude of a harmonic road [m].
    speed : float, optional
        Vehicle speed [m/s]: the wheels' delays on a harmonic road (half and full cars); the
        speed on an ISO road.
    speed_trace : str, path-like or (time, speed), optional
        A measured profile driven along these times [s] and speeds [m/s], or their file,
        instead of at one speed (a trip, :func:`regensus.response.trip_road.load_speed_trace`):
        judged by the trip's periodic steady state in time.
    gd0 : float, optional
        ``G_d(n0)`` [m^3] of an ISO road instead of its class (``excite`` None).
    lines : int
        Spectral lines of an ISO road.
    method : {"pso", "exact"}
        The swarm (any number of variables; the gap to the exact optimum is reported for one)
        or the exact one-variable optimum.
    seed : int
        Seed of the swarm.
    solver : {"auto", "general"}
        The model's fast path, or the general solve.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    progress : bool
        A progress bar of the swarm's iterations on stderr, on a terminal only.
    **pso_settings
        ``particles``, ``iterations``, ``c1``, ``c2``, ``inertia``, ``velocity_clamp``.

    Returns
    -------
    OptimizationResult
        The optimum found, the exact one and the gap (one variable), its metrics, feasibility,
        the variables on a bound and the settings.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Sec. 4, Eq. (4.1)-(4.2) (docs/model.md, readings 2-4).
    .. [2] J. Kennedy and R. Eberhart, "Particle swarm optimization", Proc. IEEE ICNN (1995)
       1942-1948.

    Examples
    --------
    >>> import regensus
    >>> best = regensus.optimize("quarter", 1.0, weights="1hz", method="exact")
    >>> best.feasible
    True
    """
    from ..io.limits import check_choice

    check_choice(method, "method", METHODS)
    unknown_settings = sorted(set(pso_settings) - set(PSO_DEFAULTS) - {"velocity_clamp"})
    if unknown_settings:
        from ..io.limits import unknown

        raise unknown("swarm setting", unknown_settings[0],
                      list(PSO_DEFAULTS) + ["velocity_clamp"])
    from ..io.limits import check_seed

    seed = check_seed(seed)  # whichever method reads it
    e = excitation(excite, amplitude=amplitude, speed=speed, speed_trace=speed_trace,
                   gd0=gd0, lines=lines)
    obj = Objective(model, e, weights, form, amplitude, constraints, variables, efficiency,
                    speed, solver, policy)
    bounds = default_bounds(obj.model, obj.variables, bounds)
    if method == "exact":
        return optimize_exact(obj, bounds)
    settings = {**PSO_DEFAULTS, **pso_settings}
    from ..io.limits import (
        MAX_ITERATIONS,
        MAX_OPTIMIZE_EVALUATIONS,
        MAX_PARTICLES,
        check_budget,
        check_count,
    )

    n_f = np.size(e.frequency) if e.kind == "harmonic" else 1
    check_budget(float(check_count(settings["particles"], "particles", 1, MAX_PARTICLES))
                 * check_count(settings["iterations"], "iterations", 1, MAX_ITERATIONS) * n_f,
                 MAX_OPTIMIZE_EVALUATIONS, "model evaluations (particles x iterations x "
                 "frequencies)", "lower the particles, the iterations or the frequencies")
    x, history = particle_swarm(obj, bounds, seed=seed, progress=bool(progress), **settings)
    x_exact = J_exact = None
    if len(obj.variables) == 1:
        evaluations = obj.evaluations
        x_exact = _exact_1d(obj, *check_bounds(bounds[obj.variables[0]], obj.variables[0]))
        obj.evaluations = evaluations  # count the swarm's evaluations only
        J_exact = float(obj.value(obj.metrics(np.array([[x_exact]]), count=False))[0])
    return _finish(obj, x, "pso", seed, settings, bounds,
                   None if x_exact is None else [x_exact], J_exact, history)
