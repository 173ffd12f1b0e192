"""A time history of any model: its samples, its exact energy books and its segments' steady
figures, named as the glossary names them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ...io.glossary import OUTPUTS
from ...io.labelled import Labelled
from ...model.vehicles import VehicleModel

__all__ = ["Simulation"]


@dataclass(repr=False, eq=False)
class Simulation(Labelled):
    """A model's time history on a road.

    Arrays share the time axis ``t`` [s]. The accelerations are the equations of motion's at
    each sample (not differences of the velocities); the powers are instantaneous [W]; the
    energy books (``energy``) are exact integrals for the road as it was solved (exactly for
    sine segments, for the held road of a sampled one), or, with a supercapacitor, integrated
    with the solver's error control.
    """

    model: VehicleModel
    t: np.ndarray  #: [s]
    q: np.ndarray  #: coordinates (n_t, n_dof) [m or rad]
    q_dot: np.ndarray  #: their rates (n_t, n_dof)
    u: np.ndarray  #: road height under each wheel (n_t, n_in) [m]
    u_dot: np.ndarray  #: its velocity (n_t, n_in) [m/s]
    c_t: np.ndarray  #: the tires' damping at each sample (held per segment) [N·s/m]
    energy: dict  #: the books [J] (see :func:`regensus.response.timedomain.hold.finish_books`)
    method: str
    segments: list = field(default_factory=list)  #: each segment's steady figures
    current: np.ndarray | None = None  #: each motor's coil current (n_t, n_motor) [A]
    inductance: float = 0.0  #: every motor's coil inductance [H]
    motor_force: np.ndarray | None = None  #: each motor's force along its stroke, given [N]
    load: object = None  #: the Supercap behind every motor, or None (the motors' R_L)
    v_c: np.ndarray | None = None  #: each capacitor's internal voltage (n_t, n_motor) [V]
    cap_voltage: np.ndarray | None = None  #: each capacitor's terminal voltage [V]
    speed: float | None = None  #: [m/s]
    exact: list = field(default_factory=list)  #: each sine segment's exact solution
    solver: dict = field(default_factory=dict)
    control: dict | None = None  #: a controlled run's law, converter and exact figures
    #: under control, each motor's mean power to the storage over the step from each sample
    #: (n_t, n_motor) [W]
    storage_power: np.ndarray | None = None
    #: a run with nonlinear elements: its events, time in the air, stops, the share of time
    #: outside the linear regime and the linear model's figures on the same road
    nonlinear: dict | None = None
    #: a switched run: the road's push on each tire ``max(0, F0 - k_t delta - c_t delta')``
    #: (n_t, n_tire) [N], and each stop's force along its stroke (n_t,) [N]
    contact_force: np.ndarray | None = None
    stop_force: dict | None = None

    ROWS = ("time",)

    # --- the model's mechanics at every sample --------------------------------------------
    def _groups(self):
        """Sample indices by tire damping, each with the model's mechanics held there."""
        from ...model.loaded import loaded_mechanics

        cache = self.__dict__.setdefault("_mech", {})
        ct = np.broadcast_to(np.asarray(self.c_t, float), self.t.shape)
        single = ct.size and ct.min() == ct.max()  # one damping: every sample, as views
        out = []
        for value in ct[:1] if single else np.unique(ct):
            if value not in cache:
                cache[value] = loaded_mechanics(self.model, c_t=float(value))
            out.append((cache[value], slice(None) if single else np.flatnonzero(ct == value)))
        return out

    def _per_sample(self, fn):
        """``fn(mechanics, q, q', u, u', F)`` at every sample, each group of samples with its
        own tire damping, put back in sample order."""
        groups = self._groups()
        if len(groups) == 1 and isinstance(groups[0][1], slice):
            return fn(groups[0][0], self.q[None], self.q_dot[None], self.u[None],
                      self.u_dot[None], self.forces[None])[0]
        out = None
        for mech, idx in groups:
            res = fn(mech, self.q[None, idx], self.q_dot[None, idx], self.u[None, idx],
                     self.u_dot[None, idx], self.forces[None, idx])[0]
            if out is None:
                out = np.empty((self.t.size,) + res.shape[1:])
            out[idx] = res
        return out

    @cached_property
    def forces(self):
        """Each motor's force along its stroke (n_t, n_motor) [N]: given (a supercapacitor),
        ``k_f i`` with a coil inductance, else ``c_eq`` times its stroke velocity."""
        if self.motor_force is not None:
            return self.motor_force
        m = self.model
        v = m.values
        if self.current is not None:
            kf = np.array([v[e.keys["k_f"]] for e in m.motors()], float)
            return self.current * kf
        G = np.array([m.connection(e)[0] for e in m.motors()]).reshape(-1, len(m.dofs))
        ceq = np.array([m.coefficient(e)[1] for e in m.motors()], float)
        return (self.q_dot @ G.T) * ceq

    @cached_property
    def _acc(self):
        return self._per_sample(lambda m, q, qd, u, ud, F: m.acceleration(q, qd, u, ud, F))

    def acceleration(self, dof: str):
        """Acceleration of a coordinate from the equations of motion [m/s^2 or rad/s^2]."""
        return self._acc[:, self.model.dofs.index(dof)]

    @property
    def body_acc(self):
        """Acceleration at the comfort coordinate [m/s^2]."""
        return self.acceleration(self.model.comfort_dof)

    @property
    def z_g(self):
        """The road under the front (or only) wheel [m]."""
        return self.u[:, 0]

    @property
    def tires(self) -> list:
        return [e.name for e in self.model.tires()]

    @property
    def suspensions(self) -> list:
        return [e.suspension for e in self.model.elements
                if e.kind == "spring" and e.suspension != "seat"]

    @cached_property
    def _coefficients(self):
        """Every element's stiffness and damping at each sample, ``(k, c)``: each (1, n_el)
        under one tire damping, else (n_t, n_el)."""
        groups = self._groups()
        if len(groups) == 1:
            return groups[0][0].k[:1], groups[0][0].c[:1]
        k, c = (np.empty((self.t.size, len(self.model.elements))) for _ in range(2))
        for mech, idx in groups:
            k[idx], c[idx] = mech.k[0], mech.c[0]
        return k, c

    def _tire_indices(self):
        return [i for i, e in enumerate(self.model.elements) if e.kind == "tire"]

    @cached_property
    def tire_load(self):
        """Each tire's dynamic load ``k_t delta`` (n_t, n_tire) [N]."""
        i = self._tire_indices()
        return self._coefficients[0][:, i] * self._delta[:, i]

    @cached_property
    def tire_force(self):
        """Each tire's dynamic force, spring and damping (n_t, n_tire) [N]."""
        i = self._tire_indices()
        k, c = self._coefficients
        return k[:, i] * self._delta[:, i] + c[:, i] * self._rate[:, i]

    def tire_force_at(self, inside) -> np.ndarray:
        """Each tire's dynamic force at the samples ``inside`` (a mask or a slice) (n, n_tire)
        [N]: the same as ``tire_force[inside]``, computed for those samples only."""
        ct = np.broadcast_to(np.asarray(self.c_t, float), self.t.shape)
        if "tire_force" in self.__dict__ or not np.all(np.isfinite(ct[inside])):
            return self.tire_force[inside]
        m = self.model
        G, H = m.stacked()
        ti = self._tire_indices()
        Gt, Ht = G[ti], H[ti]
        k = np.array([m.values[m.elements[i].keys["k"]] for i in ti], float)
        d = self.q[inside] @ Gt.T - self.u[inside] @ Ht.T
        r = self.q_dot[inside] @ Gt.T - self.u_dot[inside] @ Ht.T
        return k * d + ct[inside, None] * r

    @cached_property
    def _delta(self):
        return self._per_sample(lambda m, q, qd, u, ud, F: m.delta(q, u))

    @cached_property
    def _rate(self):
        return self._per_sample(lambda m, q, qd, u, ud, F: m.rate(qd, ud))

    def _springs(self):
        return [i for i, e in enumerate(self.model.elements)
                if e.kind == "spring" and e.suspension != "seat"]

    @property
    def stroke(self):
        """Each suspension's stroke (n_t, n_suspension) [m]."""
        return self._delta[:, self._springs()]

    @property
    def stroke_velocity(self):
        """Each suspension's stroke velocity (n_t, n_suspension) [m/s]."""
        return self._rate[:, self._springs()]

    @cached_property
    def power(self) -> dict:
        """Dissipative element -> instantaneous power (n_t,) [W]: a damper's or tire's ``c``
        times its rate squared, a motor's force times its stroke velocity."""
        out = {}
        motors = [e.name for e in self.model.motors()]
        c = self._coefficients[1]
        for i, e in enumerate(self.model.elements):
            if e.kind == "spring":
                continue
            r = self._rate[:, i]
            out[e.name] = (self.forces[:, motors.index(e.name)] * r if e.kind == "motor"
                           else (c[0, i] if c.shape[0] == 1 else c[:, i]) * r * r)
        return out

    @cached_property
    def p_in(self):
        """The road's instantaneous power (n_t,) [W]."""
        return self._per_sample(lambda m, q, qd, u, ud, F: m.powers(q, qd, u, ud)[0])

    # --- views ---------------------------------------------------------------------------
    def headline(self) -> dict:
        e = self.energy
        return {"model": (self.model.name, ""),
                "duration": (float(self.t[-1] - self.t[0]), "s"), "samples": (self.t.size, ""),
                "e_in": (float(e["e_in"]), "J"), "e_out": (float(e["e_out"]), "J"),
                "balance_residual": (float(e["balance_residual"]), "J")}

    def plot(self, ax=None):
        """Fig. 5: the road, the comfort acceleration and the tire load (see
        :func:`regensus.output.plots.fig5_figure`).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...output.plots import fig5_figure

        return fig5_figure(self, ax=ax)

    def summary(self) -> dict:
        """The run's figures, JSON-ready: the method, the books, each segment's steady figures,
        and over the whole run the RMS comfort acceleration and the worst tire's RMS load."""
        def rms(y):
            return float(np.sqrt(np.trapezoid(y ** 2, self.t) / (self.t[-1] - self.t[0])))

        out = {"model": self.model.name, "method": self.method,
               "duration": float(self.t[-1] - self.t[0]), "samples": int(self.t.size),
               "inductance": self.inductance, "speed": self.speed,
               "energy": {k: float(v) for k, v in self.energy.items()},
               "body_acc_rms": rms(self.body_acc) if self.control is None
               else self.control["body_acc_rms"],  # under control: the run's exact integral
               "tire_load_rms": max(rms(self.tire_load[:, j]) for j in
                                    range(self.tire_load.shape[1])) if self.control is None
               else self.control["tire_load_rms"],
               "segments": [{k: v for k, v in s.items() if not isinstance(v, dict)}
                            for s in self.segments]}
        if self.solver.get("seed") is not None:  # a seeded random road: its seed, recorded
            out["seed"] = self.solver["seed"]
        if self.control is not None:
            out["control"] = dict(self.control)
        if self.nonlinear is not None:  # the switches' log is in the result, not the summary
            out["nonlinear"] = {k: v for k, v in self.nonlinear.items() if k != "switches"}
        if self.load is not None:
            out["supercap"] = self.load.to_dict()
            out["harvested_energy"] = float(self.energy.get("stored_cap", np.nan))
        out["units"] = {k: OUTPUTS[k][0] for k in ("duration", "body_acc_rms", "tire_load_rms",
                                                   "harvested_energy") if k in OUTPUTS}
        out["units"].update(energy="J", duration="s", inductance="H", speed="m/s")
        return out

    def to_dict(self) -> dict:
        """The run's figures (:meth:`summary`)."""
        return self.summary()

    def to_xarray(self):
        """The history as an ``xarray.Dataset`` along ``time``: coordinates, road, every
        element's power, each tire's load and each suspension's stroke, the comfort
        acceleration; the books as scalars [J].

        Returns
        -------
        xarray.Dataset
        """
        from ...io.labelled import dataset, output, stack, var

        m = self.model
        d = ("time",)
        names, power = stack(self.power, self.t.shape)
        variables = {
            "q": var(d + ("dof",), self.q, "m or rad (dof_unit)", "coordinates"),
            "q_dot": var(d + ("dof",), self.q_dot, "m/s or rad/s (dof_unit)", "their rates"),
            "acceleration": output(d + ("dof",), self._acc, "acceleration"),
            "road": var(d + ("wheel",), self.u, "m", "road height under the wheel"),
            "body_acc": var(d, self.body_acc, "m/s^2",
                            f"acceleration at the comfort coordinate {m.comfort_dof}"),
            "tire_load": output(d + ("tire",), self.tire_load, "tire_load"),
            "tire_force": output(d + ("tire",), self.tire_force, "tire_force"),
            "stroke": output(d + ("suspension",), self.stroke, "stroke"),
            "power": output(d + ("element",), power, "power", "instantaneous power of the "
                            "element"),
            "c_t": output(d, np.broadcast_to(self.c_t, self.t.shape), "c_t"),
        }
        if self.current is not None:
            variables["current"] = var(d + ("motor",), self.current, "A", "coil current")
        if self.cap_voltage is not None:
            variables["cap_voltage"] = var(d + ("motor",), self.cap_voltage, "V",
                                           "capacitor terminal voltage")
        for k, v in self.energy.items():
            variables[f"energy[{k}]"] = var((), float(v), "J", f"energy book: {k}")
        coords = {"time": var(d, self.t, "s", "time"), "dof": var(("dof",), list(m.dofs)),
                  "dof_unit": var(("dof",), list(m.dof_units)),
                  "wheel": var(("wheel",), list(m.inputs)), "tire": var(("tire",), self.tires),
                  "suspension": var(("suspension",), [s or "quarter" for s in
                                                      self.suspensions]),
                  "element": var(("element",), names),
                  "motor": var(("motor",), [e.name for e in m.motors()])}
        used = {dim for v in variables.values() for dim in v[0]}
        coords = {k: v for k, v in coords.items() if set(v[0]) <= used}
        return dataset(variables, coords, {
            "title": f"regensus time-domain simulation of the {m.name} model",
            "model": m.name, "preset": m.preset, "method": self.method,
            "inductance_H": float(self.inductance),
            "segments": [{k: v for k, v in s.items() if not isinstance(v, dict)}
                         for s in self.segments],
            **({} if self.nonlinear is None else {"nonlinear": self.summary()["nonlinear"]})})
