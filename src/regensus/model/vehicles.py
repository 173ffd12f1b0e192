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
from .presets import CORNER_KEYS, TIRE_LAW

__all__ = [
    "VehicleModel",
    "Element",
    "model",
    "as_model",
    "load_model",
    "model_names",
    "MODELS",
]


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

    # --- parameters ------------------------------------------------------------------------
    @property
    def parameter_names(self) -> tuple:
        return tuple(self.values)

    def fields(self) -> dict:
        """Each parameter's glossary entry (unit, description, allowed range)."""
        return {k: field_of(k) for k in self.values}

    def replace(self, **changes) -> VehicleModel:
        """A copy with parameters changed, each validated against its documented range (any
        may be an array: every analysis broadcasts over them).

        A corner parameter's base name sets every corner (``c_s=1500`` on the full car sets
        ``c_s_fl`` ... ``c_s_rr``); ``c_s.front`` or, where the model has no such parameter,
        ``c_s_front`` sets the front suspension(s), ``c_s.rear`` the rear.
        """
        if not changes:
            return self
        new = dict(self.values)
        expanded = _expand(self.name, tuple(self.values), changes, f"model {self.name!r}")
        for k, v in expanded.items():
            new[k] = check_field(field_of(k), v)
        _check_geometry(self.name, new)
        sources = {k: v for k, v in self.sources.items() if k not in expanded}
        return dataclasses.replace(self, values=new, sources=sources)

    def keys_of(self, name: str) -> list:
        """The parameters a name sets: itself, or those of a shorthand (``c_s`` on the full
        car: ``c_s_fl``, ``c_s_fr``, ``c_s_rl``, ``c_s_rr``; see :meth:`replace`)."""
        return list(_expand(self.name, tuple(self.values), {name: None},
                            f"model {self.name!r}"))

    def changes(self) -> dict:
        """The parameters whose values differ from the preset the model starts from (an array
        of values always differs): what a vehicle file writes and a report names."""
        from .presets import load_preset, preset_names

        base = self.preset if self.preset in preset_names(self.name) else MODELS[self.name][2]
        ref = _build(self.name, load_preset(base), base, MODELS[self.name][1]).values
        return {k: v for k, v in self.values.items()
                if np.ndim(v) or not np.array_equal(v, ref[k])}

    def describe(self, most: int = 4) -> str:
        """``"paper"``, or ``"paper, R_L=5, c_s=400"``: the preset and what differs from it
        (at most ``most`` values, an array as ``c_s=[n values]``)."""
        parts = ([f"{self.vehicle}, from {self.preset}"] if self.vehicle
                 else [self.preset or "custom"])
        items = list(self.changes().items())
        for k, v in items[:most]:
            parts.append(f"{k}=[{np.size(v)} values]" if np.ndim(v) else f"{k}={float(v):g}")
        if len(items) > most:
            parts.append(f"and {len(items) - most} more")
        return ", ".join(parts)

    def motors(self) -> list:
        return [e for e in self.elements if e.kind == "motor"]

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
        v = {k: np.asarray(self.values[k], float)[..., None] for k in _TIRE_LAW}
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
            v = self.values[k]
            shown = f"{v:.6g}" if np.ndim(v) == 0 else f"array{np.shape(v)}"
            src = self.sources.get(k, "")
            rows.append(f"{'*' if k in changed else ' '} {k:14s} = {shown:>12s}  [{fld.unit}]  "
                        f"{fld.description}" + (f"  ({src})" if src else ""))
        if changed:
            rows.append(f"  * differs from the preset {self.preset!r}")
        return "\n".join(rows)


def _row(n: int, entries: dict) -> Callable[[dict], Any]:
    """A ``G`` function: ``entries`` maps a DOF index to a constant or to a function of the
    parameter values (a lever arm)."""

    def G(values):
        cols = []
        for i in range(n):
            e = entries.get(i, 0.0)
            cols.append(np.asarray(e(values) if callable(e) else e, dtype=float))
        return np.stack(np.broadcast_arrays(*cols), axis=-1)

    return G


def _suspension(n, name, body: dict, wheel: int, suffix: str, with_tire_input=None):
    """The spring, damper and motor between a body point and a wheel, and the wheel's tire."""
    s = f"_{suffix}" if suffix else ""
    G = _row(n, {**body, wheel: -1.0})
    out = [
        Element(f"spring{s}", "spring", suffix, G, (), {"k": f"k_s{s}"}),
        Element(f"damper{s}", "damper", suffix, G, (), {"c": f"c_s{s}"}),
        Element(f"motor{s}", "motor", suffix, G, (), {"k_e": f"k_e{s}", "k_f": f"k_f{s}",
                                                      "R_m": f"R_m{s}", "R_L": f"R_L{s}"}),
    ]
    if with_tire_input is not None:
        index, count = with_tire_input
        H = tuple(1.0 if i == index else 0.0 for i in range(count))
        out.append(Element(f"tire{s}", "tire", suffix, _row(n, {wheel: 1.0}), H,
                           {"k": f"k_t{s}"}))
    return out


_CORNER_KEYS = CORNER_KEYS
_TIRE_LAW = TIRE_LAW


def _quarter(values) -> VehicleModel:
    n = 2
    return VehicleModel(
        name="quarter", title="the paper's 2-DOF quarter car", dofs=("z_s", "z_t"),
        dof_units=("m", "m"), masses=("m_s", "m_t"), inputs=("road",),
        elements=tuple(_suspension(n, "", {0: 1.0}, 1, "", (0, 1))), values=values,
        comfort_dof="z_s", sketch=_SKETCHES["quarter"])


def _quarter_seat(values) -> VehicleModel:
    n = 3  # z_seat, z_s, z_t
    seat = _row(n, {0: 1.0, 1: -1.0})
    elements = [Element("seat_spring", "spring", "seat", seat, (), {"k": "k_seat"}),
                Element("seat_damper", "damper", "seat", seat, (), {"c": "c_seat"})]
    elements += _suspension(n, "", {1: 1.0}, 2, "", (0, 1))
    return VehicleModel(
        name="quarter_seat", title="quarter car with a seat and occupant (3 DOF)",
        dofs=("z_seat", "z_s", "z_t"), dof_units=("m", "m", "m"),
        masses=("m_seat", "m_s", "m_t"), inputs=("road",), elements=tuple(elements),
        values=values, comfort_dof="z_seat", sketch=_SKETCHES["quarter_seat"])


def _half(values) -> VehicleModel:
    n = 4  # z, theta, z_t_front, z_t_rear
    elements = _suspension(n, "", {0: 1.0, 1: lambda v: v["a"]}, 2, "front", (0, 2))
    elements += _suspension(n, "", {0: 1.0, 1: lambda v: -np.asarray(v["b"])}, 3, "rear",
                            (1, 2))
    return VehicleModel(
        name="half", title="half car: bounce and pitch, front and rear wheels (4 DOF)",
        dofs=("z", "theta", "z_t_front", "z_t_rear"), dof_units=("m", "rad", "m", "m"),
        masses=("m_s", "I_pitch", "m_t_front", "m_t_rear"),
        inputs=("road_front", "road_rear"), elements=tuple(elements), values=values,
        comfort_dof="z", input_position=lambda v: (0.0, np.asarray(v["a"]) + v["b"]),
        input_lateral=lambda v: (0.0, 0.0), sketch=_SKETCHES["half"])


def _half_seat(values) -> VehicleModel:
    n = 5  # z_seat, z, theta, z_t_front, z_t_rear
    seat = _row(n, {0: 1.0, 1: -1.0, 2: lambda v: -np.asarray(v["x_seat"])})
    elements = [Element("seat_spring", "spring", "seat", seat, (), {"k": "k_seat"}),
                Element("seat_damper", "damper", "seat", seat, (), {"c": "c_seat"})]
    elements += _suspension(n, "", {1: 1.0, 2: lambda v: v["a"]}, 3, "front", (0, 2))
    elements += _suspension(n, "", {1: 1.0, 2: lambda v: -np.asarray(v["b"])}, 4, "rear",
                            (1, 2))
    return VehicleModel(
        name="half_seat", title="half car with a seat and occupant x_seat ahead of the centre "
        "of mass (5 DOF)",
        dofs=("z_seat", "z", "theta", "z_t_front", "z_t_rear"),
        dof_units=("m", "m", "rad", "m", "m"),
        masses=("m_seat", "m_s", "I_pitch", "m_t_front", "m_t_rear"),
        inputs=("road_front", "road_rear"), elements=tuple(elements), values=values,
        comfort_dof="z_seat", input_position=lambda v: (0.0, np.asarray(v["a"]) + v["b"]),
        input_lateral=lambda v: (0.0, 0.0), sketch=_SKETCHES["half_seat"])


def _full(values) -> VehicleModel:
    n = 7  # z, theta, phi, z_t_fl, z_t_fr, z_t_rl, z_t_rr
    corners = (("fl", lambda v: v["a"], lambda v: 0.5 * np.asarray(v["track_front"])),
               ("fr", lambda v: v["a"], lambda v: -0.5 * np.asarray(v["track_front"])),
               ("rl", lambda v: -np.asarray(v["b"]), lambda v: 0.5 * np.asarray(v["track_rear"])),
               ("rr", lambda v: -np.asarray(v["b"]), lambda v: -0.5 * np.asarray(v["track_rear"])))
    elements = []
    for i, (c, x, y) in enumerate(corners):
        elements += _suspension(n, "", {0: 1.0, 1: x, 2: y}, 3 + i, c, (i, 4))
    return VehicleModel(
        name="full", title="full car: bounce, pitch, roll and four wheels (7 DOF)",
        dofs=("z", "theta", "phi", "z_t_fl", "z_t_fr", "z_t_rl", "z_t_rr"),
        dof_units=("m", "rad", "rad", "m", "m", "m", "m"),
        masses=("m_s", "I_pitch", "I_roll", "m_t_fl", "m_t_fr", "m_t_rl", "m_t_rr"),
        inputs=("road_fl", "road_fr", "road_rl", "road_rr"), elements=tuple(elements),
        values=values, comfort_dof="z",
        input_position=lambda v: (0.0, 0.0, np.asarray(v["a"]) + v["b"],
                                  np.asarray(v["a"]) + v["b"]),
        input_lateral=lambda v: (0.5 * np.asarray(v["track_front"]),
                                 -0.5 * np.asarray(v["track_front"]),
                                 0.5 * np.asarray(v["track_rear"]),
                                 -0.5 * np.asarray(v["track_rear"])),
        sketch=_SKETCHES["full"])


#: the built-in models: name -> (builder, parameter names, default preset)
MODELS = {
    "quarter": (_quarter, ("m_s", "m_t", "k_s", "k_t", "c_s", "k_e", "k_f", "R_m", "R_L")
                + _TIRE_LAW, "paper"),
    "quarter_seat": (_quarter_seat, ("m_seat", "k_seat", "c_seat", "m_s", "m_t", "k_s", "k_t",
                                     "c_s", "k_e", "k_f", "R_m", "R_L") + _TIRE_LAW,
                     "quarter_seat_paper"),
    "half": (_half, ("m_s", "I_pitch", "a", "b")
             + tuple(f"{k}_{s}" for s in ("front", "rear") for k in _CORNER_KEYS) + _TIRE_LAW,
             "half_midsize"),
    "half_seat": (_half_seat, ("m_seat", "k_seat", "c_seat", "x_seat", "m_s", "I_pitch", "a",
                               "b")
                  + tuple(f"{k}_{s}" for s in ("front", "rear") for k in _CORNER_KEYS)
                  + _TIRE_LAW, "half_seat_midsize"),
    "full": (_full, ("m_s", "I_pitch", "I_roll", "a", "b", "track_front", "track_rear")
             + tuple(f"{k}_{c}" for c in ("fl", "fr", "rl", "rr") for k in _CORNER_KEYS)
             + _TIRE_LAW, "full_midsize"),
}


def model_names() -> tuple:
    """Names of the built-in vehicle models.

    Returns
    -------
    tuple of str
    """
    return tuple(MODELS)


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


def _check_name(name) -> str:
    from ..io.limits import unknown

    if not isinstance(name, str):
        raise RegensusInputError(f"model {name!r:.60}: give a model's name "
                                 f"({', '.join(MODELS)}), a VehicleModel or a Params set")
    if name not in MODELS:
        raise unknown("model", name, MODELS)
    return name


def model(name: str = "quarter", preset: str | None = None, **values) -> VehicleModel:
    """A built-in vehicle model with the values of a preset and ``values`` changed.

    Parameters
    ----------
    name : {"quarter", "quarter_seat", "half", "half_seat", "full"}
        The model.
    preset : str, optional
        A preset of that model (``regensus model list``); default the model's own:
        ``paper`` (quarter, Table 1), ``quarter_seat_paper``, ``half_midsize``,
        ``half_seat_midsize``, ``full_midsize``. ``paper_vehicle`` is the full car made of four
        Table 1 corners.
    **values :
        Parameters [SI] to change, validated; a corner parameter's base name sets every corner
        (``c_s=1500``), and ``c_s_front`` / ``c_s_rear`` an axle of the full car (see
        :meth:`VehicleModel.replace`).

    Returns
    -------
    VehicleModel

    Examples
    --------
    >>> import regensus
    >>> car = regensus.model("full", c_s=1800.0)
    >>> car.values["c_s_rl"]
    1800.0
    """
    from .presets import load_preset

    name = _check_name(name)
    builder, keys, default = MODELS[name]
    chosen = default if preset is None else preset
    doc = load_preset(chosen)
    if doc["model"] != name:
        raise RegensusInputError(f"preset {chosen!r} is for the model {doc['model']!r}, not "
                                 f"{name!r}; presets of {name}: "
                                 f"{', '.join(_presets_of(name))}")
    return _build(name, doc, chosen, keys).replace(**values)


def _presets_of(name):
    from .presets import preset_names

    return preset_names(name)


def _build(name, doc, preset_name, keys, where=None) -> VehicleModel:
    """The model ``name`` with every one of its ``keys`` from ``doc["values"]``."""
    from ..io.limits import unknown

    where = where or f"preset {preset_name!r}"
    for k in doc["values"]:
        if k not in keys:
            raise unknown("parameter", k, keys, where)
    missing = [k for k in keys if k not in doc["values"]]
    if missing:
        raise RegensusInputError(f"{where} lacks {missing[0]!r}")
    builder = MODELS[name][0]
    m = dataclasses.replace(builder({}), preset=preset_name, source=doc.get("source", ""),
                            sources=dict(doc.get("sources", {})))
    try:
        return _with_values(m, {k: doc["values"][k] for k in keys})
    except RegensusInputError as exc:
        raise RegensusInputError(f"{where}: {exc}") from None


def load_model(path) -> VehicleModel:
    """A vehicle from a user's file (``--params FILE``): its model, a preset to start from and
    the values that differ (``regensus formats params``; ``regensus model save`` writes one).

    Parameters
    ----------
    path : str or path-like
        A TOML file.

    Returns
    -------
    VehicleModel
    """
    from .presets import load_preset, read_vehicle_file

    doc = read_vehicle_file(path)
    name = doc["model"]
    if doc["preset"] is None:  # the values the file leaves out are its model's own preset's
        base = MODELS[_check_name(name or "quarter")][2]
    else:
        base = doc["preset"]
    start = load_preset(base)
    name = _check_name(name or start["model"])
    if start["model"] != name:
        raise RegensusInputError(f"{path}: preset {base!r} is for the {start['model']} model, "
                                 f"not {name}")
    keys = MODELS[name][1]
    given = _expand(name, keys, doc["values"], str(path))
    # a preset's source describes the preset's value: a value the file changes has its own
    # source, or none
    sources = {k: v for k, v in start.get("sources", {}).items() if k not in given}
    for key, text in doc["sources"].items():
        sources.update({k: text for k in _expand(name, keys, {key: None}, str(path))})
    merged = {"values": {**start["values"], **given}, "sources": sources,
              "source": doc["source"] or start.get("source", "")}
    m = _build(name, merged, base, keys, where=str(path))
    return dataclasses.replace(m, vehicle=doc.get("name") or "")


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


def as_model(model, where: str = "model") -> VehicleModel:
    """What every analysis takes as its model: a :class:`VehicleModel` as it is, a model's
    name (its default preset), or a quarter car's :class:`~regensus.Params` set.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle.
    where : str
        How an error names the argument.

    Returns
    -------
    VehicleModel
    """
    from .params import Params

    if isinstance(model, VehicleModel):
        return model
    if isinstance(model, Params):
        m = dataclasses.replace(_quarter(model.values()), preset=model.name,
                                source=model.source)
        return m
    if isinstance(model, str):
        return globals()["model"](model)
    raise RegensusInputError(f"{where} = {model!r:.60}: give a VehicleModel (regensus.model), "
                             f"a model's name ({', '.join(MODELS)}) or a Params set")


def _with_values(m: VehicleModel, values: dict) -> VehicleModel:
    checked = {k: check_field(field_of(k), v) for k, v in values.items()}
    _check_geometry(m.name, checked)
    return dataclasses.replace(m, values=checked)


_SKETCHES = {
    "quarter": """
        [ m_s ]  z_s          body (a quarter of it)
         |  |  |
        k_s c_s motor         spring, hydraulic damper, regenerative motor
         |  |  |
        [ m_t ]  z_t          wheel and axle
         |    |
        k_t  c_t(f)           tire
        ~~~~~~~~ z_g          road""",
    "quarter_seat": """
        [ m_seat ]  z_seat    seat and occupant: comfort is taken here
          |    |
        k_seat c_seat
        [  m_s   ]  z_s       body
         |  |  |
        k_s c_s motor
        [  m_t   ]  z_t       wheel
         |    |
        k_t  c_t(f)
        ~~~~~~~~~~ z_g""",
    "half": """
          front  <--- a --->  CoM  <--- b --->  rear
        [=============== m_s, I_pitch ===============]  z, theta (nose up)
           |  |  |                        |  |  |
          k_s c_s motor (front)          k_s c_s motor (rear)
         [m_t_front]                      [m_t_rear]
           |    |                           |    |
          k_t  c_t(f)                      k_t  c_t(f)
        ~~~~ road_front ~~~~~~~~~~~~~~~~~~~~ road_rear (delayed (a + b) / v)""",
    "half_seat": """
                     [ m_seat ] z_seat   seat and occupant, x_seat ahead of the CoM
                       k_seat c_seat
          front  <--- a --->  CoM  <--- b --->  rear
        [=============== m_s, I_pitch ===============]  z, theta (nose up)
           |  |  |                        |  |  |
          k_s c_s motor (front)          k_s c_s motor (rear)
         [m_t_front]                      [m_t_rear]
           |    |                           |    |
          k_t  c_t(f)                      k_t  c_t(f)
        ~~~~ road_front ~~~~~~~~~~~~~~~~~~~~ road_rear (delayed (a + b) / v)""",
    "full": """
              left               right
        fl [m_t]--susp--+-------+--susp--[m_t] fr      front axle, a ahead of the CoM
                        | m_s   |                      bounce z, pitch theta, roll phi
                        | I_p   |                      track_front, track_rear wide
                        | I_r   |
        rl [m_t]--susp--+-------+--susp--[m_t] rr      rear axle, b behind the CoM
        each susp: k_s, c_s, motor; each wheel: k_t, c_t(f) on its own road input;
        the rear wheels see the front wheels' road (a + b) / v later; left and right
        tracks are related by the road's coherence""",
}


def vehicle_file_text(m: VehicleModel) -> str:
    """A vehicle file of ``m`` (read back by :func:`load_model`): its model, the preset it
    starts from, and every value that differs from that preset's, each with its unit and what
    it is in a comment.

    Parameters
    ----------
    m : VehicleModel
        Scalar parameters.

    Returns
    -------
    str
        TOML text.
    """
    from .presets import preset_names

    if any(np.ndim(v) for v in m.values.values()):
        raise RegensusInputError("a vehicle file holds scalar parameters")
    base = m.preset if m.preset in preset_names(m.name) else MODELS[m.name][2]
    lines = [f"# regensus vehicle file: the {m.name} model ({m.title})",
             f'model = "{m.name}"', f'preset = "{base}"']
    if m.source:
        lines.append("source = " + _toml_string(m.source))
    lines += ["", "# the values that differ from the preset (SI units)", "[parameters]"]
    for k, v in m.changes().items():
        f = field_of(k)
        lines.append(f"{k} = {float(v)!r}  # [{f.unit}] {f.description}")
    return "\n".join(lines) + "\n"


def _toml_string(text: str) -> str:
    import json

    return json.dumps(text, ensure_ascii=False)
