"""A model with piecewise-linear elements as switched linear regimes, each exact over a step.

The augmented state is ``y = [q, q', u, s, i, 1]``: the coordinates and their rates, the road
height under each wheel, its slope over the current step (the first-order hold), under control
each motor's current (held over the step), and the constant 1 that carries the regimes'
offsets (a flying wheel's static load, a stop's preload). Without control a motor is its
``c_eq``; under control it pushes ``k_f i`` against its stroke.
Within a regime every element's force ``psi`` is a row over ``y``
(:class:`regensus.model.nonlinear.PiecewiseLaw`), so ``y' = A_r y`` and a step of any length
``tau`` is ``y(tau) = e^{A_r tau} y(0)``, with no integration error.

The switching instants are located on a binary lattice of the step: ``h / 2^j`` for
``j = 0 .. LEVELS``, each level's transition ``e^{A_r h / 2^j}`` made once per regime (so the
event is bracketed to ``h / 2^LEVELS`` with no matrix exponential at run time). The books use
the same lattice: each level's ``sum y y^T`` of the pieces taken is kept per regime, and the
energies are ``a^T P b`` with ``P = int e^{A t} S e^{A^T t} dt`` (Van Loan), the finer levels
folded into the finest by ``P_2h(S) = P_h(S + Phi_h S Phi_h^T)``.
"""

from __future__ import annotations

import bisect

import numpy as np
from scipy.linalg import expm

from ...io.errors import RegensusInputError
from ...model.nonlinear import piecewise_laws
from ..timedomain.hold import block_weight

__all__ = ["SwitchedPlant", "LEVELS", "MAX_REGIMES"]

#: the lattice's depth: an event is bracketed to the step over 2^LEVELS
LEVELS = 18
#: the regimes a run may visit (each keeps its transitions and books: about 160 kB on the
#: full car)
MAX_REGIMES = 600


class Regime:
    """One regime: every law's segment, the system matrix, the lattice's transitions, the
    intervals of the switching variables that keep it, and its books' accumulators."""

    def __init__(self, plant, key: tuple):
        self.key = key
        m = plant.m
        self.psi = np.array([plant.psi_row(i, s) for i, s in enumerate(key)])  # (laws, m)
        A = np.zeros((m, m))
        n, ni = plant.n, plant.ni
        A[:n, n:2 * n] = np.eye(n)
        A[n:2 * n] = -plant.Minv @ (plant.G.T @ self.psi)  # M q'' = -sum G^T psi
        A[2 * n:2 * n + ni, 2 * n + ni:2 * n + 2 * ni] = np.eye(ni)
        self.A = A
        h = plant.dt
        self.Phi = np.ascontiguousarray(np.stack([expm(A * (h / 2 ** j))
                                                  for j in range(LEVELS + 1)]))
        lo, hi = [], []
        for law, s in zip(plant.switching, (key[i] for i in plant.switching_index)):
            lo.append(law.breaks[s - 1] if s > 0 else -np.inf)
            hi.append(law.breaks[s] if s < len(law.breaks) else np.inf)
        self.lo, self.hi = np.array(lo, float), np.array(hi, float)
        self.S = np.zeros((LEVELS + 1, m, m))

    def P(self, dt: float) -> np.ndarray:
        """``int e^{A t} S e^{A^T t} dt`` over every piece the run took in this regime."""
        S = self.S.copy()
        for j in range(1, LEVELS):  # a piece of level j is two of level j + 1
            Phi = self.Phi[j + 1]
            S[j + 1] += S[j] + Phi @ S[j] @ Phi.T
        out = np.zeros_like(S[0])
        for j in (0, LEVELS):
            if np.any(S[j]):
                out += block_weight(self.A.T, dt / 2 ** j, S[j])
        return out


class SwitchedPlant:
    """A model's regimes at one step ``dt`` (see the module docstring)."""

    def __init__(self, model, dt: float, tire_contact: str = "linear", c_t: float = 0.0,
                 currents: bool = False):
        self.model = model
        self.dt = float(dt)
        self.laws = piecewise_laws(model, tire_contact, c_t)
        self.n, self.ni = n, ni = len(model.dofs), len(model.inputs)
        self.nm = len(model.motors()) if currents else 0
        self.currents = currents
        self.base = 2 * n  # where the road's heights start in y
        self.ci = 2 * n + 2 * ni  # where the currents start
        self.m = m = 2 * n + 2 * ni + self.nm + 1
        self.G = np.array([law.G for law in self.laws])  # (laws, n)
        M = np.diag(model.mass_vector())
        self.M = M
        self.Minv = np.linalg.inv(M)
        self.delta = np.zeros((len(self.laws), m))  # each law's delta = G q - H u over y
        self.rate = np.zeros((len(self.laws), m))  # and delta' = G q' - H s
        for i, law in enumerate(self.laws):
            self.delta[i, :n] = law.G
            self.delta[i, 2 * n:2 * n + ni] = -law.H
            self.rate[i, n:2 * n] = law.G
            self.rate[i, 2 * n + ni:2 * n + 2 * ni] = -law.H
        self.switching_index = [i for i, law in enumerate(self.laws) if law.variable != "none"]
        self.switching = [self.laws[i] for i in self.switching_index]
        self.variables = np.ascontiguousarray(np.array(
            [self.laws[i].variable_row(self.delta[i], self.rate[i])
             for i in self.switching_index]).reshape(-1, m))
        self._breaks = [list(law.breaks) for law in self.switching]
        self.regimes: list = []
        self.index: dict = {}

    def psi_row(self, i: int, segment: int) -> np.ndarray:
        """Law ``i``'s force on ``segment`` as a row over ``y`` (under control a motor's is
        ``k_f i``)."""
        if self.currents and self.laws[i].kind == "motor":
            j = [law.name for law in self.laws if law.kind == "motor"].index(self.laws[i].name)
            row = np.zeros(self.m)
            row[self.ci + j] = self.model.motor_values("k_f")[j]
            return row
        seg = self.laws[i].segments[segment]
        row = seg.k * self.delta[i] + seg.c * self.rate[i]
        row[-1] += seg.f0
        return row

    def key_of(self, y) -> tuple:
        """Every law's segment at the state ``y``."""
        from .stepping import variables

        key = [0] * len(self.laws)
        w = np.empty(len(self.switching_index))
        variables(self.variables, np.ascontiguousarray(y, dtype=float), w)
        for j, (i, breaks) in enumerate(zip(self.switching_index, self._breaks)):
            key[i] = bisect.bisect_right(breaks, float(w[j]))  # the segment holding w
        return tuple(key)

    def regime(self, key: tuple) -> int:
        """The index of the regime ``key``, made on its first visit."""
        r = self.index.get(key)
        if r is None:
            if len(self.regimes) >= MAX_REGIMES:
                raise RegensusInputError(
                    f"the run visits more than {MAX_REGIMES} regimes (combinations of contact, "
                    "stops and damper segments): its work budget; shorten the road or give "
                    "the elements fewer segments")
            r = len(self.regimes)
            self.regimes.append(Regime(self, key))
            self.index[key] = r
        return r

    def ends(self) -> np.ndarray:
        """Each law's index among the switching ones, or -1."""
        out = -np.ones(len(self.laws), int)
        out[self.switching_index] = np.arange(len(self.switching_index))
        return out

    def stored(self, y, key) -> dict:
        """The stored energies at a state (physical, from the static rest): kinetic, each
        spring's and stop's elastic energy, each tire's elastic energy while in contact, and
        the weight's potential ``sum F0 z_t`` [J]."""
        n = self.n
        v = y[n:2 * n]
        out = {"kinetic": 0.5 * float(v @ self.M @ v)}
        for i, law in enumerate(self.laws):
            if law.kind in ("spring", "stop", "tire"):
                out[law.name] = self.elastic(i, y, key[i])
            if law.kind == "tire":
                out[f"gravity_{law.name}"] = self.static[i] * float(law.G @ y[:n])
        return out

    def elastic(self, i: int, y, segment: int) -> float:
        """Law ``i``'s elastic energy at ``y`` on ``segment`` [J]: a spring's ``k delta^2 / 2``,
        a stop's from its engagement, a tire's ``k_t s^2 / 2`` of its compression ``s`` while
        in contact (none in the air)."""
        law = self.laws[i]
        seg = law.segments[segment]
        d = float(self.delta[i] @ y)
        if seg.k <= 0:
            return 0.0
        if law.kind == "stop":
            return 0.5 * seg.f0 ** 2 / seg.k + seg.f0 * d + 0.5 * seg.k * d * d
        if law.kind == "tire":
            s = self.static[i] / seg.k - d  # the compression
            return 0.5 * seg.k * s * s
        return 0.5 * seg.k * d * d

    @property
    def static(self) -> np.ndarray:
        """Each law's static load (a tire's F0, from the model's statics) [N]."""
        cached = self.__dict__.get("_static")
        if cached is None:
            from ...model.solve import static_wheel_load

            cached = np.array([float(static_wheel_load(self.model, self.model.elements[i]))
                               if law.kind == "tire" else 0.0
                               for i, law in enumerate(self.laws)])
            self.__dict__["_static"] = cached
        return cached

