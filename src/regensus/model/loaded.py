"""Any vehicle model with its motors as force sources: the equations of motion that a nonlinear
electrical load (a rectifier charging a supercapacitor) acts through.

With the motors taken out of the damping matrix, the model's equations
(:meth:`regensus.model.VehicleModel.matrices`) read

``M q'' + C q' + K q = K_u u + C_u u' - G_m^T F``,

where ``F`` holds each motor's force along its relative coordinate ``G_m q`` (the stroke). The
circuit behind each motor decides ``F`` from the stroke velocity ``v = G_m q'``; the mechanics
here are the same for every circuit. The energy terms follow from the elements as everywhere in
the model layer: element ``i`` with force ``f_i = k_i delta_i + c_i delta_i'`` takes
``f_i delta_i'`` and the road puts in ``-sum_i f_i H_i u'``, so

``road = dampers + tires + motors + d/dt (q'^T M q' / 2 + sum_i k_i delta_i^2 / 2)``.

Every array is batched over a leading axis of cases (parameter sets), so that many cases are
integrated as one system.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from functools import cached_property

import numpy as np

from .vehicles import VehicleModel

__all__ = ["LoadedMechanics", "loaded_mechanics"]


def _apply(A, x):
    """``A x`` per case: ``A`` (cases, m, k) on ``x`` (cases or 1, ..., k), giving
    (cases, ..., m); a matrix product over the samples (the ``einsum`` it replaces is several
    times slower on long records)."""
    lead, k = x.shape[1:-1], x.shape[-1]
    out = np.matmul(x.reshape(x.shape[0], -1, k), np.swapaxes(A, -1, -2))
    return out.reshape(out.shape[:1] + lead + out.shape[-1:])


@dataclass(frozen=True)
class LoadedMechanics:
    """The batched equations of motion of a model whose motors are force sources.

    Arrays have a leading axis of ``cases``; ``q`` and ``q'`` are passed as (cases, n_dof), the
    road heights and velocities as (cases, n_in), motor forces as (cases, n_motor), each with
    any sample axes between the cases and the last axis, (cases, samples, n_dof) and so on
    (:meth:`dynamics`, the integrators' right-hand side, takes none).
    """

    model: VehicleModel
    M: np.ndarray  #: mass matrix (cases, n, n) [kg, kg·m^2]
    Minv: np.ndarray  #: inverse mass matrix (cases, n, n) [1/kg, 1/(kg·m^2)]
    K: np.ndarray  #: stiffness (cases, n, n) [N/m]
    C: np.ndarray  #: damping without the motors (cases, n, n) [N·s/m]
    K_u: np.ndarray  #: road stiffness (cases, n, n_in) [N/m]
    C_u: np.ndarray  #: road damping (cases, n, n_in) [N·s/m]
    G: np.ndarray  #: every element's coefficients on the DOFs (cases, n_el, n) [1]
    H: np.ndarray  #: every element's coefficients on the road inputs (n_el, n_in) [1]
    k: np.ndarray  #: every element's stiffness (cases, n_el) [N/m]
    c: np.ndarray  #: every element's damping, motors 0 (cases, n_el) [N·s/m]
    G_m: np.ndarray  #: the motors' rows of G (cases, n_motor, n) [1]
    k_e: np.ndarray  #: back-EMF constants (cases, n_motor) [V·s/m]
    k_f: np.ndarray  #: force constants (cases, n_motor) [N/A]
    R_m: np.ndarray  #: coil resistances (cases, n_motor) [Ω]

    @property
    def cases(self) -> int:
        return self.K.shape[0]

    @property
    def n_dof(self) -> int:
        return self.K.shape[-1]

    @property
    def n_motor(self) -> int:
        return self.G_m.shape[-2]

    def case(self, j) -> LoadedMechanics:
        """Case ``j`` alone, as a batch of one; or, for a slice, those cases."""
        sl = j if isinstance(j, slice) else slice(j, j + 1)
        return replace(self, **{f.name: getattr(self, f.name)[sl] for f in fields(self)
                                if f.name not in ("model", "H")})

    def indices(self, kind: str) -> list:
        """Positions of the elements of a kind (``damper``, ``tire``, ...) in the element
        order."""
        cached = self._indices
        if kind not in cached:
            cached[kind] = [i for i, e in enumerate(self.model.elements) if e.kind == kind]
        return cached[kind]

    @cached_property
    def _indices(self) -> dict:
        return {}

    def stroke_velocity(self, qd):
        """Each motor's relative velocity ``v = G_m q'`` (cases, ..., n_motor) [m/s]."""
        return _apply(self.G_m, qd)

    @cached_property
    def _drive(self):
        """``M^-1 [-K, -C, K_u, C_u, -G_m^T]`` (cases, n, 2 n + 2 n_in + n_motor)."""
        blocks = [-self.K, -self.C, self.K_u, self.C_u, -np.swapaxes(self.G_m, -1, -2)]
        return np.ascontiguousarray(self.Minv @ np.concatenate(blocks, axis=-1))

    def acceleration(self, q, qd, u, ud, F):
        """``q'' = M^-1 (K_u u + C_u u' - K q - C q' - G_m^T F)`` (cases, ..., n)
        [m/s^2, rad/s^2], with motor forces ``F`` (cases, ..., n_motor) [N] along the
        strokes."""
        x = np.concatenate((q, qd, u, ud, F), axis=-1)
        return _apply(self._drive, x)

    @cached_property
    def _kernel(self):
        """One matrix from ``x = [q, q', u, u', F]`` to the accelerations, every element's
        ``delta`` and every element's rate, (cases, n + 2 n_el, len(x)); the masks of the
        dampers and the tires; and ``H^T``."""
        n, ni, nm = self.n_dof, self.H.shape[1], self.n_motor
        E = self.G.shape[1]
        nc = self.cases
        zE = np.zeros((nc, E, n))
        H = np.broadcast_to(self.H, (nc, E, ni))
        zH, zF = np.zeros((nc, E, ni)), np.zeros((nc, E, nm))
        deltas = np.concatenate([self.G, zE, -H, zH, zF], axis=-1)
        rates = np.concatenate([zE, self.G, zH, -H, zF], axis=-1)
        W = np.ascontiguousarray(np.concatenate([self._drive, deltas, rates], axis=1))
        mask = {kind: np.isin(np.arange(E), self.indices(kind)).astype(float)
                for kind in ("damper", "tire")}
        return W, mask["damper"], mask["tire"], np.ascontiguousarray(self.H.T)

    def dynamics(self, q, qd, u, ud, F):
        """The accelerations (cases, n) and the powers ``(p_road, p_dampers, p_tires)``
        (cases,) [W] at one instant, in one product: the integrators' right-hand side (the same
        as :meth:`acceleration` and :meth:`powers`, for arrays without a sample axis)."""
        W, damper, tire, HT = self._kernel
        n, E = self.n_dof, self.G.shape[1]
        out = np.einsum("cij,cj->ci", W, np.concatenate((q, qd, u, ud, F), axis=-1))
        d, r = out[:, n:n + E], out[:, n + E:]
        cr = self.c * r
        p_road = -np.einsum("ce,ce->c", self.k * d + cr, ud @ HT)
        cr2 = cr * r
        return out[:, :n], p_road, cr2 @ damper, cr2 @ tire

    def delta(self, q, u):
        """Every element's relative coordinate ``G q - H u`` (cases, n_el) [m]."""
        return _apply(self.G, q) - u @ self.H.T

    def rate(self, qd, ud):
        """Every element's relative velocity ``G q' - H u'`` (cases, n_el) [m/s]."""
        return _apply(self.G, qd) - ud @ self.H.T

    @staticmethod
    def _per_sample(a, like):
        """``a`` (cases, n_el) shaped to broadcast against ``like`` (cases, ..., n_el)."""
        return a.reshape(a.shape[:1] + (1,) * (like.ndim - 2) + a.shape[1:])

    def powers(self, q, qd, u, ud):
        """The power the road puts in, and that the hydraulic dampers and the tires dissipate,
        per case ``(p_road, p_dampers, p_tires)`` [W]; ``q`` etc. may have sample axes after
        the cases."""
        d, r = self.delta(q, u), self.rate(qd, ud)
        k, c = self._per_sample(self.k, d), self._per_sample(self.c, d)
        force = k * d + c * r
        p_road = -np.einsum("c...e,c...e->c...", force, ud @ self.H.T)
        cr2 = c * r * r
        return (p_road, cr2[..., self.indices("damper")].sum(axis=-1),
                cr2[..., self.indices("tire")].sum(axis=-1))

    def stored(self, q, qd, u):
        """Kinetic plus elastic energy per case [J]."""
        d = self.delta(q, u)
        return 0.5 * np.sum(_apply(self.M, qd) * qd, axis=-1) + \
            0.5 * np.sum(self._per_sample(self.k, d) * d * d, axis=-1)

    def tire_load(self, q, u):
        """Each tire's dynamic load ``k_t delta`` (cases, n_tire) [N]."""
        i = self.indices("tire")
        d = self.delta(q, u)
        return self._per_sample(self.k, d)[..., i] * d[..., i]

    def tire_force(self, q, qd, u, ud):
        """Each tire's dynamic force ``k_t delta + c_t delta'`` (cases, n_tire) [N]."""
        i = self.indices("tire")
        d, r = self.delta(q, u), self.rate(qd, ud)
        return (self._per_sample(self.k, d) * d + self._per_sample(self.c, r) * r)[..., i]

    def fastest_rate(self, R) -> float:
        """The largest ``|lambda|`` [1/s] of the linear system in which every motor works into a
        resistance ``R`` [Ω] (cases, n_motor) in total, i.e. damps with
        ``k_e k_f / R``: the stiffness that bounds an explicit integrator's step."""
        n = self.n_dof
        ceq = self.k_e * self.k_f / np.asarray(R, float)
        Cm = self.C + np.einsum("cmi,cm,cmj->cij", self.G_m, ceq, self.G_m)
        A = np.zeros((self.cases, 2 * n, 2 * n))
        A[:, :n, n:] = np.eye(n)
        A[:, n:, :n] = -self.Minv @ self.K
        A[:, n:, n:] = -self.Minv @ Cm
        return float(np.max(np.abs(np.linalg.eigvals(A))))


def loaded_mechanics(model: VehicleModel, frequency=None, c_t=None, cases: int = 1,
                     policy: str = "warn") -> LoadedMechanics:
    """The model's equations with its motors as force sources, batched over ``cases``.

    Parameters
    ----------
    model : VehicleModel
        Its parameters scalar, or arrays of shape (cases,).
    frequency : float or array_like, optional
        Frequency [Hz] at which the tires' damping law is held, per case.
    c_t : float or array_like, optional
        The tires' damping [N·s/m] per case instead of the law.
    cases : int
        Number of cases the arrays are broadcast to [1].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    LoadedMechanics

    References
    ----------
    .. [1] L. Zuo and P.-S. Zhang, "Energy harvesting, ride comfort, and road handling of
       regenerative vehicle suspensions", J. Vib. Acoust. 135 (2013) 011002 (the motor as a
       force source on the suspension's relative motion).
    """
    f = None if frequency is None else np.asarray(frequency, float)
    ct = None if c_t is None else np.asarray(c_t, float)
    mats = model.matrices(f, policy, c_t=ct, without=("motor",))
    n, ni = len(model.dofs), len(model.inputs)

    def per_case(a, tail):
        return np.ascontiguousarray(np.broadcast_to(a, (cases,) + tail))

    G, H = model.stacked()
    k, c = model.coefficients(f, policy, c_t=ct, without=("motor",))
    E = len(model.elements)
    im = [i for i, e in enumerate(model.elements) if e.kind == "motor"]
    v = model.values
    motors = model.motors()

    def motor_values(key):
        return per_case(np.stack(np.broadcast_arrays(
            *[np.asarray(v[e.keys[key]], float) for e in motors]), axis=-1), (len(motors),))

    Gc = per_case(G, (E, n))
    return LoadedMechanics(
        model=model, M=per_case(mats["M"], (n, n)),
        Minv=per_case(np.linalg.inv(mats["M"]), (n, n)),
        K=per_case(mats["K"], (n, n)), C=per_case(mats["C"], (n, n)),
        K_u=per_case(mats["K_u"], (n, ni)), C_u=per_case(mats["C_u"], (n, ni)),
        G=Gc, H=np.asarray(H, float), k=per_case(k, (E,)), c=per_case(c, (E,)),
        G_m=np.ascontiguousarray(Gc[:, im, :]), k_e=motor_values("k_e"),
        k_f=motor_values("k_f"), R_m=motor_values("R_m"))
