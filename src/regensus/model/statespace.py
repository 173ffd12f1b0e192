"""State space of any vehicle model, python-control interop, and export for MATLAB and NumPy.

With ``M q'' + C q' + K q = C_u u' + K_u u`` (:mod:`regensus.model.vehicles`) and the state
``x = [q, p]``, ``p = q' - M^-1 C_u u``, the road's velocity leaves the equations:

``x' = A x + B u``, ``A = [[0, I], [-M^-1 K, -M^-1 C]]``,
``B = [[M^-1 C_u], [M^-1 (K_u - C M^-1 C_u)]]``.

The inputs are the road heights under the wheels [m]. The outputs ``y = C x + D u`` are the
accelerations of the coordinates the tires do not touch (a wheel's acceleration would need the
road's velocity while its tire damps), every coordinate's displacement, each suspension's stroke
and relative velocity (the motor's velocity), and each tire's dynamic load ``k_t delta``.

The tire damping is held at one value, the law at ``frequency`` (a state space has no
frequency-dependent coefficients); the harmonic solver uses each line's own ``c_t(f)``.

With a coil inductance ``L`` every motor's current ``i`` is a state: the motors leave the
damping matrix, each pushes with ``k_f i`` along its stroke ``G_m q`` and its coil obeys
``L di/dt = k_e G_m q' - (R_m + R_L) i``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..io.errors import RegensusInputError
from .vehicles import VehicleModel

__all__ = [
    "statespace_matrices",
    "velocity_form",
    "StateSpaceMatrices",
    "to_statespace",
    "export",
]



@dataclass(frozen=True)
class StateSpaceMatrices:
    """A, B, C, D [SI] and the names of the states, inputs and outputs."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple
    inputs: tuple
    outputs: tuple
    output_units: tuple
    c_t_frequency: float  #: the frequency at which the tires' damping law is held [Hz]
    c_t: float = float("nan")  #: the tires' damping, held [N·s/m]
    inductance: float = 0.0  #: every motor's coil inductance [H] (0: the motors as dampers)

    def to_dict(self) -> dict:
        return {"A": self.A, "B": self.B, "C": self.C, "D": self.D,
                "states": list(self.states), "inputs": list(self.inputs),
                "outputs": list(self.outputs), "output_units": list(self.output_units),
                "c_t_frequency": self.c_t_frequency, "c_t": self.c_t,
                "inductance": self.inductance}


def statespace_matrices(model: VehicleModel, frequency: float = 10.0,
                        policy: str = "warn", c_t=None,
                        inductance: float = 0.0, inputs: str = "road") -> StateSpaceMatrices:
    """The state space of ``model`` with the tires' damping held at the law at ``frequency``.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    frequency : float
        Frequency at which the tire law ``c_t = alpha f^beta`` is evaluated and held [Hz].
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    c_t : float, optional
        The tires' damping [N·s/m] instead of the law at ``frequency``.
    inductance : float
        Every motor's coil inductance [H]; with one each motor's current is a state.
    inputs : {"road", "road+motor"}
        ``road+motor``: each motor's current [A] is an input after the road heights (the
        motors leave the damping matrix and push with ``k_f i`` along their strokes), the
        plant a controller of the motors is designed on.

    Returns
    -------
    StateSpaceMatrices

    References
    ----------
    .. [1] G. F. Franklin, J. D. Powell and A. Emami-Naeini, Feedback Control of Dynamic
       Systems, Pearson: the state space of second-order systems.
    """
    from .nonlinear import warn_linearised

    warn_linearised(model)
    from ..io.limits import FREQUENCY, check_choice, check_inductance, check_scalar
    from .catalogue import as_model

    model = as_model(model)
    f = check_scalar(frequency, "frequency", "Hz", FREQUENCY)
    L = check_inductance(inductance)
    check_choice(inputs, "inputs", ("road", "road+motor"))
    driven = inputs == "road+motor"
    if driven and L > 0:
        raise RegensusInputError("inputs 'road+motor': the motors' currents are the inputs, so "
                                 "there is no coil inductance to give (it is the converter's "
                                 "current loop)")
    if any(np.ndim(v) for v in model.values.values()):
        raise RegensusInputError("a state space takes scalar parameters")
    mats = model.matrices(f, policy, c_t=c_t, without=("motor",) if L > 0 or driven else ())
    M, K, Cm, Ku, Cu = (mats[k] for k in ("M", "K", "C", "K_u", "C_u"))
    n, ni = M.shape[0], Ku.shape[1]
    Minv = np.linalg.inv(M)
    MCu = Minv @ Cu
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ Cm]])
    B = np.vstack([MCu, Minv @ (Ku - Cm @ MCu)])
    motors = model.motors()
    if L > 0:  # the coil currents as states: k_f i on the strokes, L i' = k_e v - R i
        Gm = np.array([model.connection(e)[0] for e in motors])  # (n_motor, n)
        kf, ke = model.motor_values("k_f"), model.motor_values("k_e")
        R = model.motor_values("R_m") + model.motor_values("R_L")
        nm = len(motors)
        A = np.block([[A, np.zeros((2 * n, nm))],
                      [np.zeros((nm, n)), ke[:, None] * Gm / L, -np.diag(R) / L]])
        A[n:2 * n, 2 * n:] = -Minv @ Gm.T * kf
        B = np.vstack([B, ke[:, None] * (Gm @ MCu) / L])
    input_names = tuple(model.inputs)
    if driven:  # each current pushes k_f i against its stroke
        Gm = np.array([model.connection(e)[0] for e in motors]).reshape(-1, n)
        B = np.hstack([B, np.vstack([np.zeros((n, len(motors))),
                                     -Minv @ Gm.T * model.motor_values("k_f")])])
        input_names += tuple(f"i_{e.name}" for e in motors)
        ni = B.shape[1]
        MCu = np.hstack([MCu, np.zeros((n, len(motors)))])
    rows, drows, names, units = [], [], [], []
    for i, dof in enumerate(model.dofs):
        if np.allclose(MCu[i], 0.0):
            rows.append(A[n + i])
            drows.append(B[n + i])
            names.append(f"acc_{dof}")
            units.append(f"{model.dof_units[i]}/s^2")
    nx = A.shape[0]
    for i, dof in enumerate(model.dofs):
        r = np.zeros(nx)
        r[i] = 1.0
        rows.append(r)
        drows.append(np.zeros(ni))
        names.append(f"{dof}")
        units.append(model.dof_units[i])
    for e in model.elements:
        G, H = model.connection(e)
        if e.kind == "spring" and e.suspension != "seat":
            tag = e.suspension or "suspension"
            rows.append(np.concatenate([G, np.zeros(nx - n)]))
            drows.append(np.zeros(ni))
            names.append(f"stroke_{tag}")
            units.append("m")
            rows.append(np.concatenate([np.zeros(n), G, np.zeros(nx - 2 * n)]))
            drows.append(G @ MCu)
            names.append(f"velocity_{tag}")
            units.append("m/s")
        if e.kind == "tire":
            k = float(model.coefficient(e, f, policy)[0])
            rows.append(np.concatenate([k * G, np.zeros(nx - n)]))
            drows.append(-k * np.concatenate([H, np.zeros(ni - H.size)]))
            names.append(f"tire_load_{e.suspension or 'tire'}")
            units.append("N")
    states = tuple(model.dofs) + tuple(f"p_{d}" for d in model.dofs)
    if L > 0:
        states += tuple(f"i_{e.name}" for e in motors)
    tires = [i for i, e in enumerate(model.elements) if e.kind == "tire"]
    ct = float(np.ravel(model.coefficients(f, policy, c_t=c_t)[1])[tires[0]]) if tires \
        else float("nan")
    return StateSpaceMatrices(A=A, B=B, C=np.array(rows), D=np.array(drows), states=states,
                              inputs=input_names, outputs=tuple(names),
                              output_units=tuple(units), c_t_frequency=f, c_t=ct,
                              inductance=L)


def velocity_form(model: VehicleModel, c_t: float, inductance: float = 0.0):
    """``x' = A x + B [u, u']`` with the state ``x = [q, q']`` (and each motor's coil current
    with an inductance) and the road's heights and velocities as inputs: the form in which a
    road of known velocity (a sine) is solved exactly.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    c_t : float
        The tires' damping, held [N·s/m].
    inductance : float
        Every motor's coil inductance [H] (0: the motors as their ``c_eq``).

    Returns
    -------
    A, B : numpy.ndarray
        ``(nx, nx)`` and ``(nx, 2 n_in)``.

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (2.2) (the quarter car's).
    """
    from ..io.limits import check_inductance

    L = check_inductance(inductance)
    mats = model.matrices(c_t=c_t, without=("motor",) if L > 0 else ())
    M, K, C, Ku, Cu = (mats[k] for k in ("M", "K", "C", "K_u", "C_u"))
    Minv = np.linalg.inv(M)
    n, ni = M.shape[0], Ku.shape[1]
    motors = model.motors() if L > 0 else []
    nm = len(motors)
    A = np.zeros((2 * n + nm, 2 * n + nm))
    A[:n, n:2 * n] = np.eye(n)
    A[n:2 * n, :n] = -Minv @ K
    A[n:2 * n, n:2 * n] = -Minv @ C
    B = np.zeros((2 * n + nm, 2 * ni))
    B[n:2 * n, :ni] = Minv @ Ku
    B[n:2 * n, ni:] = Minv @ Cu
    if nm:  # the force k_f i opposes each stroke; L di/dt = k_e v - (R_m + R_L) i
        v = model.values
        for j, e in enumerate(motors):
            g = model.connection(e)[0]
            A[n:2 * n, 2 * n + j] = -Minv @ g * v[e.keys["k_f"]]
            A[2 * n + j, n:2 * n] = v[e.keys["k_e"]] * g / L
            A[2 * n + j, 2 * n + j] = -(v[e.keys["R_m"]] + v[e.keys["R_L"]]) / L
    return A, B


def to_statespace(model, *, frequency: float = 10.0, inputs: str = "road",
                  policy: str = "warn"):
    """The vehicle model as a ``control.StateSpace`` with named inputs, outputs and states
    (``regensus model export`` writes its matrices).

    Needs python-control (``pip install regensus[control]``).

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle (scalar parameters).
    frequency : float
        Frequency at which the tire damping law is held [Hz].
    inputs : {"road", "road+motor"}
        ``road+motor``: each motor's current ``i_<motor>`` [A] is an input too (the motors as
        force sources ``k_f i``), the plant to design a controller of the motors on
        (:func:`regensus.control`).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    control.StateSpace

    References
    ----------
    .. [1] python-control, https://python-control.readthedocs.io (``control.StateSpace``).
    """
    try:
        import control
    except ImportError:  # pragma: no cover - the extra is installed with the dev tools
        raise RegensusInputError("to_statespace needs python-control: pip install "
                                 "'regensus[control]'") from None
    from .catalogue import as_model

    model = as_model(model)
    m = statespace_matrices(model, frequency, policy, inputs=inputs)
    return control.ss(m.A, m.B, m.C, m.D, inputs=list(m.inputs), outputs=list(m.outputs),
                      states=list(m.states), name=f"regensus_{model.name}")


def export(model: VehicleModel, path, fmt: str | None = None, *, frequency: float = 10.0,
           inputs: str = "road", policy: str = "warn"):
    """Write A, B, C, D and the names to ``path`` as ``.npz`` (NumPy) or ``.mat`` (MATLAB),
    atomically; ``fmt`` defaults to the file's extension.

    Parameters
    ----------
    model : VehicleModel
        Scalar parameters.
    path : str or path-like
        Output file, ``.npz`` or ``.mat``.
    fmt : {"npz", "mat"}, optional
        The format; by default the extension's.
    frequency : float
        Frequency at which the tire damping law is held [Hz].
    inputs : {"road", "road+motor"}
        As :func:`to_statespace`'s.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    pathlib.Path
        The file written.

    References
    ----------
    .. [1] SciPy ``scipy.io.savemat`` (MATLAB 5 format) and NumPy ``savez``.
    """
    import io
    from pathlib import Path

    from ..io.fileio import write_bytes

    fmt = (fmt or Path(path).suffix.lstrip(".")).lower()
    if not isinstance(fmt, str) or fmt not in ("npz", "mat"):
        raise RegensusInputError(f"export format {fmt!r}: use npz or mat")
    m = statespace_matrices(model, frequency, policy, inputs=inputs)
    data = {"A": m.A, "B": m.B, "C": m.C, "D": m.D, "states": np.array(m.states),
            "inputs": np.array(m.inputs), "outputs": np.array(m.outputs),
            "output_units": np.array(m.output_units), "c_t_frequency": m.c_t_frequency,
            "model": model.name}
    buf = io.BytesIO()
    if fmt == "npz":
        np.savez(buf, **data)
    else:
        from scipy.io import savemat

        savemat(buf, {k: (np.array(v, dtype=object) if isinstance(v, np.ndarray)
                          and v.dtype.kind == "U" else v) for k, v in data.items()})
    return write_bytes(path, buf.getvalue())
