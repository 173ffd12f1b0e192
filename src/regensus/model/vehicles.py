"""Linear vehicle models as data: degrees of freedom, masses and elements.

A :class:`VehicleModel` has generalised coordinates ``q`` (heights [m] and angles [rad]), one mass
or inertia each, and road inputs ``u`` (the road height under each wheel [m]). Each
:class:`Element` acts on one relative coordinate ``delta = G q - H u``:

- ``spring``: force ``k delta``;
- ``damper`` (hydraulic): ``c_s d(delta)/dt``;
- ``motor`` (regenerative, :mod:`regensus.model.motor`): ``c_eq d(delta)/dt`` with
  ``c_eq = k_e k_f / (R_m + R_L)``;
- ``tire``: ``k_t delta + c_t(f) d(delta)/dt`` with the law ``c_t = alpha f^beta`` (Eq. 2.1).

So ``M q'' + C(f) q' + K q = C_u(f) u' + K_u u`` with ``K = sum k G^T G``, ``C = sum c G^T G``,
``K_u = sum k G^T H`` and ``C_u = sum c G^T H``. The equations of motion, and every element's
power ``c w^2 |delta|^2 / 2``, are stated here once (:meth:`VehicleModel.matrices`) for every
model and analysis.

Sign conventions: heights up; pitch ``theta`` nose up, so a point ``x`` ahead of the centre of
mass moves by ``z + x theta``; roll ``phi`` left side up, so a point ``y`` to the left moves by
``z + y phi``. The front axle is ``a`` ahead of the centre of mass, the rear axle ``b`` behind.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..io.errors import RegensusInputError
from .fields import check_field, field_of
from .presets import TIRE_LAW

__all__ = ["VehicleModel", "Element"]


@dataclass(frozen=True)
class Element:
    """One force element acting on ``delta = G q - H u`` (see the module docstring)."""

    name: str  #: e.g. ``damper_front``
    kind: str  #: ``spring``, ``damper``, ``motor`` or ``tire``
    suspension: str  #: the suspension or wheel it belongs to (``""`` for the quarter car)
    G: Callable[[dict], Any]  #: parameter values -> coefficients on the DOFs, (..., n_dof)
    H: tuple  #: coefficients on the road inputs (only tires have one)
    keys: dict  #: the parameters it uses, e.g. ``{"c": "c_s_front"}``


@dataclass(frozen=True)
class VehicleModel:
    """A linear vehicle with regenerative dampers (see the module docstring).

    Build one with :func:`model`; ``replace`` returns a copy with parameters changed (any may be
    an array: every analysis broadcasts over them).
    """

    name: str  #: quarter, quarter_seat, half or full
    title: str
    dofs: tuple  #: names of the coordinates
    dof_units: tuple  #: m or rad
    masses: tuple  #: the parameter that is each coordinate's mass or inertia
    inputs: tuple  #: names of the road inputs (one a wheel)
    elements: tuple
    values: dict  #: parameter values [SI]
    comfort_dof: str  #: the coordinate whose acceleration is the comfort measure
    input_position: Callable[[dict], Any] = None  #: distance of each wheel behind the front [m]
    input_lateral: Callable[[dict], Any] = None  #: lateral position of each wheel, left + [m]
    sketch: str = ""
    preset: str = ""
    source: str = ""
    sources: dict = field(default_factory=dict)
    vehicle: str = ""  #: the user's name for the vehicle (a vehicle file's ``name``)
    #: the nonlinear elements' parameters [SI] (:mod:`regensus.model.nonlinear`): stops and
    #: dampers' curves; empty for the linear model
    nonlinear: dict = field(default_factory=dict)

    # --- parameters ------------------------------------------------------------------------
    @property
    def parameter_names(self) -> tuple:
        return tuple(self.values)

    def fields(self) -> dict:
        """Each parameter's glossary entry (unit, description, allowed range), the nonlinear
        elements' given ones included."""
        return {k: field_of(k) for k in (*self.values, *self.nonlinear)}

    def replace(self, **changes) -> VehicleModel:
        """A copy with parameters changed, each validated against its documented range (any
        may be an array: every analysis broadcasts over them).

        A corner parameter's base name sets every corner (``c_s=1500`` on the full car sets
        ``c_s_fl`` ... ``c_s_rr``); ``c_s.front`` or, where the model has no such parameter,
        ``c_s_front`` sets the front suspension(s), ``c_s.rear`` the rear.
        """
        if not changes:
            return self
        from .nonlinear import TABLE, as_table, check_nonlinear, nonlinear_keys

        new, extra = dict(self.values), dict(self.nonlinear)
        optional = nonlinear_keys(self)
        expanded = _expand(self.name, tuple(self.values) + optional, changes,
                           f"model {self.name!r}")
        tables = {}  # a table named by its file is read once for every corner it sets
        for k, v in expanded.items():
            if k.startswith(TABLE):
                key = v if isinstance(v, str) else id(v)
                extra[k] = tables[key] = tables.get(key) or as_table(v, k)
                continue
            (extra if k in optional else new)[k] = check_field(field_of(k), v)
        _check_geometry(self.name, new)
        check_nonlinear(self, extra)
        sources = {k: v for k, v in self.sources.items() if k not in expanded}
        return dataclasses.replace(self, values=new, sources=sources, nonlinear=extra)

    def linearised(self) -> VehicleModel:
        """The model without its nonlinear elements (the linear model)."""
        return dataclasses.replace(self, nonlinear={}) if self.nonlinear else self

    def keys_of(self, name: str) -> list:
        """The parameters a name sets: itself, or those of a shorthand (``c_s`` on the full
        car: ``c_s_fl``, ``c_s_fr``, ``c_s_rl``, ``c_s_rr``; see :meth:`replace`)."""
        from .nonlinear import nonlinear_keys

        return list(_expand(self.name, tuple(self.values) + nonlinear_keys(self),
                            {name: None}, f"model {self.name!r}"))

    def changes(self) -> dict:
        """The parameters whose values differ from the preset the model starts from (an array
        of values always differs): what a vehicle file writes and a report names."""
        from .catalogue import MODELS, _preset_model
        from .presets import preset_names, preset_version

        base = self.preset if self.preset in preset_names(self.name) else MODELS[self.name][2]
        ref = _preset_model(self.name, base, preset_version(base)).values  # read, not changed
        return {**{k: v for k, v in self.values.items()
                   if np.ndim(v) or not np.array_equal(v, ref[k])}, **self.nonlinear}

    def describe(self, most: int = 4) -> str:
        """``"paper"``, or ``"paper, R_L=5, c_s=400"``: the preset and what differs from it
        (at most ``most`` values, an array as ``c_s=[n values]``)."""
        parts = ([f"{self.vehicle}, from {self.preset}"] if self.vehicle
                 else [self.preset or "custom"])
        items = list(self.changes().items())
        for k, v in items[:most]:
            if hasattr(v, "describe"):  # a damper's table
                parts.append(f"{k}={v.describe()}")
                continue
            parts.append(f"{k}=[{np.size(v)} values]" if np.ndim(v) else f"{k}={float(v):g}")
        if len(items) > most:
            parts.append(f"and {len(items) - most} more")
        return ", ".join(parts)

    def motors(self) -> list:
        return [e for e in self.elements if e.kind == "motor"]

    def motor_values(self, key: str) -> np.ndarray:
        """One constant of every motor, in the order of :meth:`motors` (``key`` one of
        ``k_e``, ``k_f``, ``R_m``, ``R_L``), as an array (n_motor,) of a scalar model's values."""
        v = self.values
        return np.array([v[e.keys[key]] for e in self.motors()], float)

    def load_shares(self) -> dict:
        """Each motor's share of its mechanical power that reaches its load R_L [1]: the
        electric share ``k_e / k_f`` times the load share ``R_L / (R_m + R_L)``
        (:mod:`regensus.model.motor`), broadcast over array-valued parameters."""
        from .motor import electric_share, load_share

        v = self.values
        return {m.name: electric_share(v[m.keys["k_e"]], v[m.keys["k_f"]])
                * load_share(v[m.keys["R_m"]], v[m.keys["R_L"]]) for m in self.motors()}

    def tires(self) -> list:
        return [e for e in self.elements if e.kind == "tire"]

    def suspension_dampers(self) -> list:
        """The hydraulic dampers of the suspensions: what a bench protocol's damper, a route
        segment's ``c_s`` and the ``c_s`` shorthand set (a seat's cushion keeps its own)."""
        return [e for e in self.elements if e.kind == "damper" and e.suspension != "seat"]

    # --- the physics, stated once ----------------------------------------------------------
    def coefficient(self, element: Element, frequency=None, policy: str = "warn"):
        """The element's stiffness [N/m] and damping [N·s/m] as ``(k, c)``; a tire's damping
        is the law at ``frequency`` [Hz] (the one place ``c_t(f)`` is evaluated)."""
        from .motor import c_eq
        from .tire import tire_damping

        v = self.values
        keys = element.keys
        if element.kind == "spring":
            return v[keys["k"]], 0.0
        if element.kind == "damper":
            return 0.0, v[keys["c"]]
        if element.kind == "motor":
            return 0.0, c_eq(v[keys["k_e"]], v[keys["k_f"]], v[keys["R_m"]], v[keys["R_L"]])
        ct = tire_damping(frequency, v["alpha"], v["beta"], v["f_min"], v["f_max"],
                          policy=policy)
        return v[keys["k"]], ct

    def connection(self, element: Element):
        """``(G, H)`` of an element: its coefficients on the DOFs (..., n_dof) and the inputs."""
        H = np.asarray(element.H, float) if element.H else np.zeros(len(self.inputs))
        return np.asarray(element.G(self.values), dtype=float), H

    def stacked(self):
        """Every element's ``(G, H)`` at once: ``G`` of shape (..., n_elements, n_dof) and
        ``H`` of shape (n_elements, n_in), in the order of :attr:`elements`. Computed once per
        model (a model's values never change: ``replace`` makes a new one); read-only."""
        cached = self.__dict__.get("_stacked")
        if cached is None:
            rows = [np.asarray(e.G(self.values), dtype=float) for e in self.elements]
            G = np.stack(np.broadcast_arrays(*rows), axis=-2)
            H = np.stack([self.connection(e)[1] for e in self.elements])
            G.flags.writeable = H.flags.writeable = False
            cached = (G, H)
            object.__setattr__(self, "_stacked", cached)
        return cached

    def coefficients(self, frequency=None, policy: str = "warn", c_t=None, without=()):
        """Every element's stiffness and damping, ``(k, c)`` each of shape (..., n_elements).

        ``c_t`` [N·s/m] holds every tire's damping at that value instead of the law; the
        elements of the kinds in ``without`` (e.g. ``("motor",)``) count as absent."""
        pairs = []
        for e in self.elements:
            if e.kind in without:
                pairs.append((0.0, 0.0))
            elif e.kind == "tire" and c_t is not None:
                pairs.append((self.values[e.keys["k"]], c_t))
            else:
                pairs.append(self.coefficient(e, frequency, policy))
        k = np.stack(np.broadcast_arrays(*[np.asarray(a, float) for a, _ in pairs]), axis=-1)
        c = np.stack(np.broadcast_arrays(*[np.asarray(b, float) for _, b in pairs]), axis=-1)
        return k, c

    def mass_vector(self):
        """Each coordinate's mass or inertia, shape (..., n_dof) [kg or kg·m^2]."""
        return np.stack(np.broadcast_arrays(*[np.asarray(self.values[m], float)
                                              for m in self.masses]), axis=-1)

    def matrices(self, frequency=None, policy: str = "warn", c_t=None, without=()) -> dict:
        """``M, K, C, K_u, C_u`` [SI], broadcast over the parameters and ``frequency`` [Hz]
        (the tires' damping depends on it), each with the last two axes the matrix; ``c_t``
        and ``without`` as for :meth:`coefficients`.

        ``K = sum_e k_e G_e^T G_e`` and the like, as one matrix product of the coefficients
        with the elements' outer products when the geometry is scalar.
        """
        n, ni = len(self.dofs), len(self.inputs)
        f = None if frequency is None else np.asarray(frequency, dtype=float)
        M = self.mass_vector()[..., :, None] * np.eye(n)
        G, H = self.stacked()
        k, c = self.coefficients(f, policy, c_t, without)
        if G.ndim == 2:  # scalar geometry: products with the (E, n, n) outer products
            E = G.shape[0]
            GG = (G[:, :, None] * G[:, None, :]).reshape(E, n * n)
            GH = (G[:, :, None] * H[:, None, :]).reshape(E, n * ni)
            lead = k.shape[:-1]
            K, C = (k @ GG).reshape(lead + (n, n)), (c @ GG).reshape(c.shape[:-1] + (n, n))
            Ku = (k @ GH).reshape(lead + (n, ni))
            Cu = (c @ GH).reshape(c.shape[:-1] + (n, ni))
        else:  # geometry that varies over the grid: element by element
            K = C = Ku = Cu = 0.0
            for i in range(G.shape[-2]):
                g = G[..., i, :]
                ki, ci = k[..., i, None, None], c[..., i, None, None]
                gg, gh = g[..., :, None] * g[..., None, :], g[..., :, None] * H[i]
                K, C, Ku, Cu = K + ki * gg, C + ci * gg, Ku + ki * gh, Cu + ci * gh
        return {"M": M, "K": K, "C": C, "K_u": Ku, "C_u": Cu}

    def modes(self, policy: str = "clamp", rtol: float = 1e-10):
        """Natural frequencies [Hz] and damping ratios [1] of the model's modes, sorted by
        frequency; each mode's tires damp with the law at the mode's own frequency (a fixed
        point, iterated until it holds to ``rtol``). Parameters may be arrays: the results then
        have their broadcast shape plus a last axis of the modes."""
        cache = self.__dict__.get("_modes")
        if cache is None:  # the values never change: solved once per model and policy
            cache = {}
            object.__setattr__(self, "_modes", cache)
        if (policy, rtol) not in cache:
            cache[(policy, rtol)] = self._modes_solve(policy, rtol)
        f, zeta = cache[(policy, rtol)]
        return f.copy(), zeta.copy()

    def _modes_solve(self, policy, rtol):
        from ..io.limits import FREQUENCY
        from .tire import tire_damping

        n = len(self.dofs)
        # C(f) = C_0 + c_t(f) C_tires: the tires' damping enters linearly, all by one law
        base = self.matrices(policy=policy, c_t=0.0)
        G, _ = self.stacked()
        Gt = G[..., [i for i, e in enumerate(self.elements) if e.kind == "tire"], :]
        Minv = np.linalg.inv(base["M"])
        # a trailing axis for the modes: each mode gets its own tire damping
        MK = (Minv @ base["K"])[..., None, :, :]
        MC0 = (Minv @ base["C"])[..., None, :, :]
        MCt = (Minv @ np.einsum("...ti,...tj->...ij", Gt, Gt))[..., None, :, :]
        v = {k: np.asarray(self.values[k], float)[..., None] for k in TIRE_LAW}
        lam0 = np.linalg.eigvals(MK)[..., 0, :]  # start at the undamped modes
        f = np.sort(np.sqrt(np.abs(lam0)), axis=-1) / (2 * np.pi)  # (..., n)
        idx = np.minimum(2 * np.arange(n) + 1, 2 * n - 1)
        pick = np.zeros(f.shape, dtype=complex)
        lead = np.broadcast_shapes(MK.shape[:-2], MC0.shape[:-2], MCt.shape[:-2],
                                   f.shape[:-1] + (n,))
        A = np.zeros(lead + (2 * n, 2 * n))
        A[..., :n, n:] = np.eye(n)
        A[..., n:, :n] = -MK
        for _ in range(30):  # the fixed point converges in a few steps; stop when it has
            ct = tire_damping(np.clip(f, *FREQUENCY), v["alpha"], v["beta"], v["f_min"],
                              v["f_max"], policy=policy)
            A[..., n:, n:] = -(MC0 + np.asarray(ct)[..., None, None] * MCt)
            lam = np.linalg.eigvals(A)
            lam = np.take_along_axis(lam, np.argsort(np.abs(lam), axis=-1), axis=-1)
            where = np.broadcast_to(idx[:, None], lam.shape[:-1] + (1,))
            pick = np.take_along_axis(lam, where, axis=-1)[..., 0]  # mode j's pair (..., n)
            new = np.abs(pick) / (2 * np.pi)
            done = np.allclose(new, f, rtol=rtol, atol=0)
            f = new
            if done:
                break
        zeta = np.where(np.abs(pick.imag) > 0, -pick.real / np.abs(pick), 1.0)
        order = np.argsort(f, axis=-1)
        return np.take_along_axis(f, order, -1), np.take_along_axis(zeta, order, -1)

    def input_delays(self, speed):
        """Time each wheel meets the road after the front wheels [s] at ``speed`` [m/s]."""
        from ..io.limits import SPEED, check_range

        speed = check_range(speed, "speed", "m/s", SPEED)
        if self.input_position is None:
            return np.zeros(len(self.inputs))
        pos = np.stack(np.broadcast_arrays(*[np.asarray(x, float) for x in
                                             self.input_position(self.values)]), axis=-1)
        return pos / np.asarray(speed, dtype=float)[..., None]

    def table(self) -> str:
        """The model's parameters with units, values and descriptions."""
        rows = [f"model {self.name}: {self.title}"]
        if self.preset:
            rows.append(f"preset: {self.preset}" + (f" ({self.source})" if self.source else ""))
        if self.vehicle:
            rows.append(f"vehicle: {self.vehicle}")
        rows.append(f"coordinates: {', '.join(self.dofs)}; road inputs: "
                    f"{', '.join(self.inputs)}; comfort at {self.comfort_dof}")
        changed = self.changes()
        for k, fld in self.fields().items():
            v = self.values[k] if k in self.values else self.nonlinear[k]
            shown = (v.describe() if hasattr(v, "describe") else
                     f"{v:.6g}" if np.ndim(v) == 0 else f"array{np.shape(v)}")
            src = self.sources.get(k, "")
            rows.append(f"{'*' if k in changed else ' '} {k:14s} = {shown:>12s}  [{fld.unit}]  "
                        f"{fld.description}" + (f"  ({src})" if src else ""))
        if changed:
            rows.append(f"  * differs from the preset {self.preset!r}")
        return "\n".join(rows)


def _check_geometry(name, values):
    """The checks across parameters: arrays that broadcast together (a grid of designs) and a
    wheelbase."""
    try:
        np.broadcast_shapes(*(np.shape(v) for v in values.values()))
    except ValueError:
        shapes = ", ".join(f"{k} {np.shape(v)}" for k, v in values.items() if np.ndim(v))
        raise RegensusInputError(f"model {name!r}: parameter arrays do not broadcast "
                                 f"together: {shapes}") from None
    for k in ("a", "b"):
        if k in values and np.any(np.asarray(values[k]) <= 0):
            raise RegensusInputError(f"model {name!r}: {k} must be > 0 m (a + b is the "
                                     "wheelbase)")


_AXLES = {"front": ("front", "fl", "fr"), "rear": ("rear", "rl", "rr")}
_PLACES = ("front", "rear", "fl", "fr", "rl", "rr")


def _expand(name: str, keys, changes: dict, where: str) -> dict:
    """``changes`` with the shorthands of corner parameters made explicit: a corner
    parameter's base name sets every corner (``c_s`` -> ``c_s_fl``, ..., ``c_s_rr``), and
    ``c_s.front`` (or ``c_s_front`` where the model has no such parameter) the front
    suspension(s), ``c_s.rear`` the rear."""
    from ..io.limits import unknown

    out: dict = {}
    for key, v in changes.items():
        if key in keys:
            targets = [key]
        else:
            base, part = key, None
            if "." in key:
                base, _, part = key.partition(".")
            elif key.endswith(("_front", "_rear")):
                base, _, part = key.rpartition("_")
            places = _PLACES if part is None else _AXLES.get(part, ())
            targets = [f"{base}_{p}" for p in places if f"{base}_{p}" in keys]
            if not targets:
                shorthands = sorted({k.rsplit("_", 1)[0] for k in keys
                                     if k.endswith(tuple(f"_{p}" for p in _PLACES))})
                raise unknown("parameter", key, list(keys) + shorthands, where)
        for k in targets:
            if k in out:
                raise RegensusInputError(f"{where}: {k} is set twice (by {key} and another "
                                         "key); give it once")
            out[k] = v
    return out


