"""The exact random-road response of a linear time-invariant control law: the closed loop solved
line by line.

When the law is linear and nothing clips it (the motors into a fixed load, or full-state
feedback through an active converter with no current or power limit), the closed loop is linear
and time-invariant in the limit of a fast controller:

``x' = (A + B_i K_x) x + (B_u + B_i K_u) u``,  ``i = K_x x + K_u u``.

Each spectral line of the ISO 8608 road reaches wheel ``j`` after its delay, and every figure
is a sum over the lines: mean squares ``|Y|^2 / 2``, mean powers ``Re(A conj(B)) / 2`` of the
same forms as the time domain's books (:class:`~regensus.response.control.run.ControlPlant`).
The tires' damping is held as in the time domain, so that the two compare like with like; the
time domain's zero-order hold of the currents differs from this limit by a delay of half a
control step.
"""

from __future__ import annotations

import numpy as np

from ...io.errors import RegensusInputError
from ...io.limits import MAX_LINES, SPEED, check_budget, check_count, check_scalar
from ...io.threads import one_blas_thread
from .converter import Converter
from .laws import parse_law
from .run import CONTROL_RATE, ControlPlant

__all__ = ["closed_loop_spectral", "LTI_LAWS"]

#: the laws that are linear and time-invariant when nothing clips them
LTI_LAWS = ("open", "passive", "load-matching", "skyhook", "groundhook", "hybrid", "lqr")


@one_blas_thread
def closed_loop_spectral(model, road_class="C", *, speed=None, control="passive",
                         converter=None, band=None, lines: int = 10_000,
                         ct_at="wheel-hop", policy: str = "warn") -> dict:
    """The mean figures of an LTI control law on an ISO 8608 road, exactly, by spectral lines.

    Parameters
    ----------
    model : VehicleModel, str or Params
    road_class : str
        ISO 8608 class.
    speed : float
        Vehicle speed [m/s], required.
    control : str or Law
        A law of :data:`LTI_LAWS`. A passive law (``open``, ``passive``, ``load-matching``)
        stays inside the semi-active set; the others need ``Converter(mode="active")``.
    converter : Converter, optional
        With no current or power limit (those would clip the law).
    band : (low, high), optional
        Temporal band [Hz] (default the realisations' :data:`regensus.roads.iso8608.
        DEFAULT_BAND`).
    lines : int
        Lines across the band (midpoints of equal widths) [1].
    ct_at : str or float
        The tires' damping held (``wheel-hop`` or ``frequency:F`` / ``value:C``).
    policy : {"warn", "error", "clamp"}
        Tire-law policy.

    Returns
    -------
    dict
        ``p_electric`` (the motors' mean terminal power, which reaches the storage through a
        lossless converter), ``p_out``, ``p_cs``, ``p_ct``, ``p_in``, ``body_acc_rms``,
        ``body_acc_wk_rms``, ``tire_load_rms`` (worst tire), ``stroke_rms`` (largest) and
        ``current_rms`` (largest) [SI].

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data.
    .. [2] ISO 2631-1:1997, Annex A (the W_k weighting).
    """
    from ...model.catalogue import as_model
    from ...model.solve import wheel_delays
    from ...roads.iso8608 import DEFAULT_BAND, check_band, class_gd0, need_speed, road_psd
    from ..iso2631 import wk_response
    from ..timedomain.roads import ct_rule

    m = as_model(model)
    the_law = parse_law(control)
    conv = Converter() if converter is None else converter
    if the_law.name not in LTI_LAWS:
        raise RegensusInputError(f"control {the_law.name}: a switching law is not linear; "
                                 f"the spectral solution takes {', '.join(LTI_LAWS)}")
    passive = the_law.name in ("open", "passive", "load-matching")
    if not passive and conv.mode != "active":
        raise RegensusInputError(f"control {the_law.name}: the semi-active set clips it (not "
                                 "linear); give Converter(mode='active') for its spectral "
                                 "solution")
    if np.isfinite(conv.i_max) or np.isfinite(conv.power_max):
        raise RegensusInputError("a current or power limit clips the law (not linear): the "
                                 "spectral solution takes a converter without them")
    if passive and the_law.name == "passive" and "R_L" in the_law.gains \
            and the_law.gains["R_L"] < conv.R_L_min:
        raise RegensusInputError(f"passive R_L = {the_law.gains['R_L']:g} Ω is below the "
                                 f"converter's R_L_min = {conv.R_L_min:g} Ω (it would clip)")
    speed = check_scalar(need_speed(speed, "closed_loop_spectral"), "speed", "m/s", SPEED)
    lo, hi = check_band(DEFAULT_BAND if band is None else band)
    lines = check_count(lines, "lines", 1, MAX_LINES, "spectral lines")
    check_budget(float(lines) * (2 * len(m.dofs)) ** 2, 2e8, "lines x states^2 of the "
                 "closed-loop solve")
    f_hold, c_t, _ = ct_rule(m, None, ct_at, policy)
    fn, _ = m.modes(policy="clamp")
    # the plant's discrete step is not used here (its stability is checked below, in continuous
    # time); any rate the plant admits will do
    plant = ControlPlant(m, the_law, max(CONTROL_RATE, 2 * float(np.max(fn))), conv, f_hold,
                         c_t, policy, unstable="run")
    d, ni = plant.d, plant.ni
    K = plant.forms.K1
    Kx, Ku = K[:, :d], K[:, d:]
    A, B = plant.ss.A, plant.ss.B
    Bu, Bi = B[:, :ni], B[:, ni:]
    Acl = A + Bi @ Kx
    lam = np.linalg.eigvals(Acl)
    if np.max(lam.real) >= 0:
        worst = lam[np.argmax(lam.real)]
        raise RegensusInputError(f"the closed loop is unstable: eigenvalue {worst.real:.4g}"
                                 f"{worst.imag:+.4g}j 1/s")
    df = (hi - lo) / lines
    f = lo + df * (np.arange(lines) + 0.5)
    w = 2 * np.pi * f
    Z = np.sqrt(2 * road_psd(f, speed, class_gd0(road_class)) * df)  # line amplitudes [m]
    tau = wheel_delays(m, speed)
    U = Z[:, None] * np.exp(-1j * w[:, None] * tau[None, :])  # (lines, n_in)
    rhs = U @ (Bu + Bi @ Ku).T  # (lines, d)
    lam, V = np.linalg.eig(Acl)
    if np.linalg.cond(V) < 1e8:  # modal: (j w - A) X = r line by line in O(d^2) a line
        X = ((rhs @ np.linalg.inv(V).T) / (1j * w[:, None] - lam[None, :])) @ V.T
    else:  # (nearly) defective: a dense solve per line
        D = 1j * w[:, None, None] * np.eye(d) - Acl
        X = np.linalg.solve(D, rhs[..., None])[..., 0]
    I = X @ Kx.T + U @ Ku.T  # (lines, n_motor)
    Y = np.concatenate([X, U, 1j * w[:, None] * U, I], axis=1)  # the y of the books

    forms, index = [], {}

    def want(key, form):
        index[key] = len(forms)
        forms.append(form)

    for i, e in enumerate(m.elements):
        if e.kind in ("motor", "damper", "tire"):
            want(("rate", i), plant.rate_form(i))
        if e.kind in ("tire", "spring"):
            want(("coordinate", i), plant.coordinate_form(i))
    want("acc", plant.acceleration_forms()[m.dofs.index(m.comfort_dof)])
    amplitudes = Y @ np.array(forms).T

    def amp(key):
        return amplitudes[:, index[key]]

    def mean(a, b=None):
        return float(0.5 * np.sum((a * np.conj(a if b is None else b)).real))

    G, H = m.stacked()
    k, c = m.coefficients(f_hold, policy, c_t=plant.ss.c_t, without=("motor",))
    k = np.broadcast_to(k, (len(m.elements),))
    c = np.broadcast_to(c, (len(m.elements),))
    out = {"p_cs": 0.0, "p_ct": 0.0, "p_out": 0.0, "p_electric": 0.0, "p_in": 0.0}
    tire_rms, stroke_rms = [], []
    j = 0
    _, ps, _ = plant._positions()
    for i, e in enumerate(m.elements):
        r = amp(("rate", i)) if e.kind != "spring" else None
        if e.kind == "motor":
            cur = I[:, j]
            out["p_out"] += plant.k_f[j] * mean(cur, r)
            out["p_electric"] += plant.k_e[j] * mean(cur, r) - plant.R_m[j] * mean(cur)
            j += 1
        elif e.kind == "damper":
            out["p_cs"] += c[i] * mean(r)
        elif e.kind == "tire":
            out["p_ct"] += c[i] * mean(r)
            force = k[i] * amp(("coordinate", i)) + c[i] * r
            out["p_in"] -= mean(force, Y[:, ps.start + int(np.argmax(H[i]))])
            tire_rms.append(np.sqrt(mean(k[i] * amp(("coordinate", i)))))
        elif e.kind == "spring" and e.suspension != "seat":
            stroke_rms.append(np.sqrt(mean(amp(("coordinate", i)))))
    acc = amp("acc")
    out.update(body_acc_rms=np.sqrt(mean(acc)),
               body_acc_wk_rms=np.sqrt(mean(acc * wk_response(f))),
               tire_load_rms=float(max(tire_rms)), stroke_rms=float(max(stroke_rms)),
               current_rms=float(max(np.sqrt(0.5 * np.sum(np.abs(I) ** 2, axis=0)))),
               lines=lines, band=[lo, hi], c_t=plant.ss.c_t, law=the_law.label())
    return {k: (float(v) if isinstance(v, (float, np.floating)) else v) for k, v in out.items()}
