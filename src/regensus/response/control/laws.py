"""Control laws of the motors, written once for every model: each gives every motor's desired
current as a linear form of the sampled state, optionally switched by a sign condition.

The sampled state is ``z = [q, p, u]``: the coordinates, ``p = q' - M^-1 C_u u`` (the state of
:func:`regensus.model.statespace.statespace_matrices`) and the road height under each wheel, so
that ``q' = p + M^-1 C_u u``. Each motor ``j`` has three velocities that are linear in ``z``:

- its stroke velocity ``v_j = G_j q'`` (body side minus wheel side, the motor's own velocity);
- the body's absolute velocity at its top, ``G_j`` restricted to the coordinates that no tire
  touches (for the half car ``z + a theta``);
- its wheel's absolute velocity, minus ``G_j`` restricted to the coordinates a tire touches.

A motor's force ``F = k_f i`` acts along its stroke, against ``v`` when ``F v > 0`` (the motor
then takes power, as a damper does). A law is therefore a desired force, divided by ``k_f``:

=====================  ====================================================================
law                    desired force along the stroke
=====================  ====================================================================
``open``               none: the coils open, the hydraulic dampers alone (and the base a
                       controller of your own adds its currents to)
``passive``            ``k_e k_f / (R_m + R_L) v``: the motor into a fixed load ``R_L``
``load-matching``      the same with ``R_L = R_m`` (maximum power into the load)
``skyhook``            ``c_sky z_body'`` (Karnopp's continuous skyhook)
``skyhook-onoff``      ``c_on v`` while ``z_body' v > 0``, else ``c_off v``
``groundhook``         ``-c_gnd z_wheel'``
``groundhook-onoff``   ``c_on v`` while ``-z_wheel' v > 0``, else ``c_off v``
``hybrid``             ``c_sky z_body' - c_gnd z_wheel'``
``lqr``                ``-k_f K z``: full-state feedback from :func:`lqr_gain`
=====================  ====================================================================

The converter (:class:`~regensus.response.control.converter.Converter`) then clips the desired
current to what the hardware can realise: in semi-active operation the set of currents that a
load resistance ``R_L >= R_L_min`` gives, which is where the sign conditions of the continuous
laws take effect (a skyhook force that would push is set to zero).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...io.errors import RegensusInputError
from ...io.limits import DAMPING, parse_number, unknown

__all__ = ["LAWS", "Law", "law", "parse_law", "parse_gains", "LawForms", "law_forms", "lqr_gain",
           "LQR_ROAD_CORNER", "output_form", "road_damping_share"]

#: each law's gains: name -> (unit, default, allowed range, what it is); ``None`` as a default
#: means "the model's own value"
LAWS = {
    "open": {},
    "passive": {"R_L": ("Ω", None, (0.0, 1e6), "load resistance of every motor")},
    "load-matching": {},
    "skyhook": {"c_sky": ("N·s/m", 1000.0, DAMPING, "skyhook damping")},
    "skyhook-onoff": {"c_on": ("N·s/m", 1000.0, DAMPING, "damping while the body's velocity "
                                                           "and the stroke's agree"),
                      "c_off": ("N·s/m", 0.0, DAMPING, "damping otherwise")},
    "groundhook": {"c_gnd": ("N·s/m", 1000.0, DAMPING, "groundhook damping")},
    "groundhook-onoff": {"c_on": ("N·s/m", 1000.0, DAMPING, "damping while the wheel's velocity "
                                                              "opposes the stroke's"),
                         "c_off": ("N·s/m", 0.0, DAMPING, "damping otherwise")},
    "hybrid": {"c_sky": ("N·s/m", 500.0, DAMPING, "skyhook damping"),
               "c_gnd": ("N·s/m", 500.0, DAMPING, "groundhook damping")},
    "lqr": {"comfort": ("1", 1.0, (0.0, 1e9), "weight of (comfort acceleration / 1 m/s^2)^2"),
            "road": ("1", 1.0, (0.0, 1e9), "weight of each (tire load / static load)^2"),
            "travel": ("1", 0.0, (0.0, 1e9), "weight of each (stroke / 0.01 m)^2"),
            "power": ("1", 0.0, (0.0, 1e9), "weight of -(electrical power / 100 W)"),
            "current": ("1", 1e-3, (1e-12, 1e9), "weight of each (current / 1 A)^2")},
}

#: the corner frequency of the first-order road model the LQR is designed on [Hz]: each wheel's
#: road ``u' = -2 pi f_c u + w``, so that the road's states are stable (an integrated white
#: noise would leave an uncontrollable mode at zero); the ISO spectra flatten below it
LQR_ROAD_CORNER = 0.5

#: the scales of the LQR's normalised terms: acceleration [m/s^2], stroke [m], power [W],
#: current [A] (the tire load is scaled by each tire's static load)
_SCALES = {"comfort": 1.0, "travel": 0.01, "power": 100.0, "current": 1.0}


@dataclass(frozen=True)
class Law:
    """A control law of the motors and its gains (SI; see :data:`LAWS`)."""

    name: str
    gains: dict = field(default_factory=dict)

    def label(self) -> str:
        """``name`` or ``name:gain=value,...`` as the command line writes it."""
        if not self.gains:
            return self.name
        return self.name + ":" + ",".join(f"{k}={v:g}" for k, v in self.gains.items())

    def to_dict(self) -> dict:
        return {"law": self.name, "gains": dict(self.gains)}


def law(name: str, **gains) -> Law:
    """A control law by name with its gains checked (unknown, negative or NaN ones refused).

    Parameters
    ----------
    name : str
        One of :data:`LAWS`.
    **gains : float
        The law's gains [SI, see :data:`LAWS`]; those not given take their defaults.

    Returns
    -------
    Law
    """
    if isinstance(name, Law):
        return law(name.name, **{**name.gains, **gains})
    if name not in LAWS:
        raise unknown("control law", name, tuple(LAWS))
    spec = LAWS[name]
    out = {}
    for key, value in gains.items():
        if key not in spec:
            raise unknown(f"gain of the {name} law", key, tuple(spec) or ("(none)",))
        unit, _, (lo, hi), _ = spec[key]
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise RegensusInputError(f"{name} gain {key} = {value!r:.40}: a number [{unit}]") \
                from None
        if not (np.isfinite(v) and lo <= v <= hi):
            shown = "" if unit == "1" else f" {unit}"  # a weight needs no unit after it
            raise RegensusInputError(f"{name} gain {key} = {v:g}{shown}: allowed {lo:g} to "
                                     f"{hi:g}{shown}")
        out[key] = v
    for key, (_, default, _, _) in spec.items():
        if key not in out and default is not None:
            out[key] = default
    return Law(name, out)


def parse_law(text) -> Law:
    """A law from its command-line form ``LAW[:GAIN=VALUE,...]``, e.g. ``skyhook:c_sky=2500``."""
    if isinstance(text, Law):
        return text
    name, gains = parse_gains(text)
    return law(name, **gains)


def parse_gains(text) -> tuple[str, dict]:
    """The law's name and the gains written in ``LAW[:GAIN=VALUE,...]``.

    Parameters
    ----------
    text : str
        ``--control``'s form of a law, e.g. ``hybrid:c_gnd=300``.

    Returns
    -------
    name : str
        The law's name (checked by :func:`law`, not here).
    gains : dict
        The gains written, each number read in its unit; the law's others are not filled in.
    """
    name, _, rest = str(text).strip().partition(":")
    gains = {}
    for part in filter(None, (p.strip() for p in rest.split(","))):
        key, eq, value = part.partition("=")
        if not eq:
            raise RegensusInputError(f"control {text!r:.60}: write gains as GAIN=VALUE, e.g. "
                                     "skyhook:c_sky=2500")
        if key.strip() in gains:
            raise RegensusInputError(f"control {text!r:.60}: the gain {key.strip()} is given "
                                     "twice; give it once")
        if name in LAWS and key.strip() in LAWS[name]:
            unit = LAWS[name][key.strip()][0]
            gains[key.strip()] = parse_number(value, f"{name} gain {key.strip()}", unit)
        else:
            gains[key.strip()] = value
    return name, gains


@dataclass(frozen=True)
class LawForms:
    """A law as arrays over the motors, for the stepping kernel: the desired current is
    ``K1 z`` where the motor's gate is off or ``(a z)(b z) > 0``, else ``K2 z``; ``V z`` is each
    motor's stroke velocity [m/s]."""

    K1: np.ndarray  #: (n_motor, n_z) [A per unit of z]
    K2: np.ndarray  #: (n_motor, n_z)
    a: np.ndarray  #: (n_motor, n_z)
    b: np.ndarray  #: (n_motor, n_z)
    gated: np.ndarray  #: (n_motor,) bool
    V: np.ndarray  #: (n_motor, n_z) stroke velocities
    body: np.ndarray  #: (n_motor, n_z) the body's velocity at each motor's top
    wheel: np.ndarray  #: (n_motor, n_z) the wheel's velocity at each motor's bottom
    lqr: object = None  #: the LQR design (:func:`lqr_gain`), for an ``lqr`` law


def _velocities(model, MCu):
    """Each motor's stroke, body and wheel velocity as forms on ``z = [q, p, u]``."""
    n, ni = len(model.dofs), len(model.inputs)
    motors = model.motors()
    touched = np.zeros(n, bool)
    for e in model.tires():
        touched |= model.connection(e)[0] != 0
    forms = {}
    for key, mask in (("V", np.ones(n, bool)), ("body", ~touched), ("wheel", touched)):
        rows = np.zeros((len(motors), 2 * n + ni))
        for j, e in enumerate(motors):
            g = np.where(mask, model.connection(e)[0], 0.0)
            if key == "wheel":
                g = -g
            rows[j, n:2 * n] = g
            rows[j, 2 * n:] = g @ MCu
        forms[key] = rows
    return forms


def python_control(what: str):
    """python-control, or one line saying how to install it (it is the ``control`` extra)."""
    try:
        import control
    except ImportError:  # pragma: no cover - the extra is installed with the dev tools
        raise RegensusInputError(f"{what} needs python-control: pip install "
                                 "'regensus[control]'") from None
    return control


def road_damping_share(model, ss, policy: str = "warn") -> np.ndarray:
    """``M^-1 C_u`` (n_dof, n_in) of the plant ``ss``'s tire damping: ``q' = p + M^-1 C_u u``."""
    mats = model.matrices(ss.c_t_frequency, policy, c_t=ss.c_t, without=("motor",))
    return np.linalg.solve(mats["M"], mats["C_u"])


def output_form(ss, name: str, n_in: int):
    """The plant's output ``name`` as a form on ``z = [x, u]`` and one on the currents."""
    k = list(ss.outputs).index(name)
    return np.concatenate([ss.C[k], ss.D[k, :n_in]]), ss.D[k, n_in:]


def law_forms(model, the_law: Law, ss, MCu=None, policy: str = "warn") -> LawForms:
    """The law's arrays on the model (see :class:`LawForms`).

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    the_law : Law
    ss : StateSpaceMatrices
        The plant with the motors' currents as inputs (``inputs="road+motor"``).
    MCu : numpy.ndarray, optional
        Its :func:`road_damping_share`, when the caller has it.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    """
    if MCu is None:
        MCu = road_damping_share(model, ss, policy)
    f = _velocities(model, MCu)
    motors = model.motors()
    ke, kf, Rm = (model.motor_values(k) for k in ("k_e", "k_f", "R_m"))
    g = the_law.gains
    V, body, wheel = f["V"], f["body"], f["wheel"]
    zero = np.zeros_like(V)
    gated = np.zeros(len(motors), bool)
    a = b = K2 = zero
    design = None
    name = the_law.name
    if name == "open":
        K1 = zero
    elif name in ("passive", "load-matching"):
        if name == "load-matching":
            RL = Rm
        elif "R_L" in g:
            RL = np.full(len(motors), g["R_L"])
        else:
            RL = model.motor_values("R_L")
        K1 = (ke / (Rm + RL))[:, None] * V
    elif name == "skyhook":
        K1 = (g["c_sky"] / kf)[:, None] * body
    elif name == "groundhook":
        K1 = -(g["c_gnd"] / kf)[:, None] * wheel
    elif name == "hybrid":
        K1 = (g["c_sky"] / kf)[:, None] * body - (g["c_gnd"] / kf)[:, None] * wheel
    elif name in ("skyhook-onoff", "groundhook-onoff"):
        K1 = (g["c_on"] / kf)[:, None] * V
        K2 = (g["c_off"] / kf)[:, None] * V
        gated = np.ones(len(motors), bool)
        a, b = (body, V) if name == "skyhook-onoff" else (-wheel, V)
    elif name == "lqr":
        design = lqr_gain(model, ss, the_law, policy, V=V)
        K1 = -design["K"]
    else:  # pragma: no cover - law() admits only the names above
        raise unknown("control law", name, tuple(LAWS))
    return LawForms(K1=np.ascontiguousarray(K1), K2=np.ascontiguousarray(K2),
                    a=np.ascontiguousarray(a), b=np.ascontiguousarray(b), gated=gated,
                    V=np.ascontiguousarray(V), body=body, wheel=wheel, lqr=design)


def lqr_gain(model, ss, the_law: Law, policy: str = "warn", V=None) -> dict:
    """The LQR gain of the motors' currents on ``z = [q, p, u]`` (python-control's ``lqr``,
    with the cross term).

    The design model is the plant ``x' = A x + B_u u + B_i i`` with each wheel's road a
    first-order process ``u' = -2 pi f_c u + w`` (:data:`LQR_ROAD_CORNER`). The cost is
    ``int z_c^T W z_c - w_power p_e / 100 W dt`` over the normalised outputs ``z_c``: the comfort
    acceleration (which depends on the currents, so the cost has a cross term), each tire's load
    over its static load, each stroke over 1 cm and each current over 1 A; ``p_e`` is the motors'
    electrical power ``sum k_e v i - R_m i^2``, a quadratic form in the state and the currents,
    so harvesting enters the cost exactly.

    Returns
    -------
    dict
        ``K`` (n_motor, n_z) [A per unit of z], the design matrices ``A``, ``B``, ``Q``, ``R``,
        ``N`` and the closed loop's eigenvalues ``poles``.

    References
    ----------
    .. [1] python-control, ``control.lqr`` (https://python-control.readthedocs.io).
    .. [2] L. Tesso Woafo et al., an LQR whose cost maximises the harvested electrical power
       under a ride bound, ISA Transactions (2025).
    """
    from ...model.solve import static_wheel_load

    control = python_control("the lqr law")

    ni = len(model.inputs)
    nm = len(model.motors())
    A, B = ss.A, ss.B
    nx = A.shape[0]
    nz = nx + ni
    Ad = np.zeros((nz, nz))
    Ad[:nx, :nx] = A
    Ad[:nx, nx:] = B[:, :ni]
    Ad[nx:, nx:] = -2 * np.pi * LQR_ROAD_CORNER * np.eye(ni)
    Bd = np.zeros((nz, nm))
    Bd[:nx] = B[:, ni:]
    g = the_law.gains
    rows, drows = [], []  # the normalised outputs, z_c = C z + D i, with their weights
    weights = []
    terms = [(f"acc_{model.comfort_dof}", _SCALES["comfort"], g["comfort"])]
    terms += [(f"tire_load_{e.suspension or 'tire'}", float(static_wheel_load(model, e)),
               g["road"]) for e in model.tires()]
    terms += [(name, _SCALES["travel"], g["travel"]) for name in ss.outputs
              if name.startswith("stroke_")]
    for name, scale, weight in terms:
        row, drow = output_form(ss, name, ni)
        rows.append(row / scale)
        drows.append(drow / scale)
        weights.append(weight)
    Cz, Dz, W = np.array(rows), np.array(drows), np.diag(weights)
    Q = Cz.T @ W @ Cz
    N = Cz.T @ W @ Dz
    R = Dz.T @ W @ Dz + g["current"] / _SCALES["current"] ** 2 * np.eye(nm)
    if g["power"]:  # -w p_e / P: p_e = sum_j k_e v_j i_j - R_m i_j^2
        if V is None:
            V = _velocities(model, road_damping_share(model, ss, policy))["V"]
        w = g["power"] / _SCALES["power"]
        N = N - 0.5 * w * (V.T * model.motor_values("k_e"))
        R = R + w * np.diag(model.motor_values("R_m"))
    Q, R = 0.5 * (Q + Q.T), 0.5 * (R + R.T)
    try:
        K, _, poles = control.lqr(Ad, Bd, Q, R, N)
    except Exception as exc:  # python-control's own errors, in one line
        raise RegensusInputError(f"lqr: no stabilising solution for these weights "
                                 f"({str(exc).splitlines()[0][:80]})") from None
    return {"K": np.asarray(K, float), "A": Ad, "B": Bd, "Q": Q, "R": R, "N": N,
            "poles": np.asarray(poles)}
