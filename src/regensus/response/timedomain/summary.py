"""The steady figures of each segment of a run: RMS values and mean powers over a window at
its end, exact where the segment's solution is (a sum of exponentials), from the samples
otherwise.

A linear run's window is whole periods of the segment's frequency after its transients have
decayed to ``exp(-12)`` of their size (or, if the segment is shorter, its second half); a run
with a supercapacitor, which charges and never settles, takes the last ``window`` share of each
segment.
"""

from __future__ import annotations

import numpy as np

from ...model.solve import static_wheel_load

__all__ = ["segment_figures", "SETTLE_DECAY"]

#: transients are taken as gone after exp(-12) ~ 6e-6 of their size
SETTLE_DECAY = 12.0


def _window(t0, t1, frequency, settle):
    """``[ta, tb]``: whole periods after the transients, ending at ``t1``."""
    start = t0 + min(settle, 0.5 * (t1 - t0))
    if frequency:
        periods = np.floor((t1 - start) * frequency)
        if periods < 1:
            periods = max(1.0, np.floor((t1 - t0) * frequency))
        return t1 - periods / frequency, t1
    return start, t1


def _integral(t, y, ta, tb):
    """Trapezoidal integral of samples ``y(t)`` over ``[ta, tb]``, the ends interpolated."""
    inside = (t > ta) & (t < tb)
    tt = np.concatenate([[ta], t[inside], [tb]])
    yy = np.concatenate([[np.interp(ta, t, y)], y[inside], [np.interp(tb, t, y)]])
    return float(np.trapezoid(yy, tt))


def segment_figures(sim, t0: float, t1: float, frequency=None, decay=None, exact=None,
                    fraction=None) -> dict:
    """The steady figures of the run ``sim`` over ``[t0, t1]``.

    Parameters
    ----------
    sim : Simulation
        The run.
    t0, t1 : float
        The segment [s].
    frequency : float, optional
        Its frequency [Hz]: the window is then whole periods.
    decay : float, optional
        The slowest decay rate of the model's modes [1/s]: where the transients end.
    exact : ExactSegment, optional
        The segment's exact solution.
    fraction : float, optional
        Take the last ``fraction`` of the segment instead (a supercapacitor's run).

    Returns
    -------
    dict
        The window [s], whether it settled, the RMS comfort acceleration [m/s^2] and the worst
        tire's load [N], the largest RMS stroke [m] and stroke velocity [m/s], the mean powers
        [W] (``p_cs``, ``p_ct``, ``p_out``, ``p_in``, ``p_load``), the peak tire force [N], the
        lift-off flag, ``eta`` and the load's share of the road's power; with a supercapacitor
        the RMS and final capacitor voltage [V] and the mean power into the capacitors [W].

    References
    ----------
    .. [1] Parameter sensitivity analysis and optimization of vibration energy of a hybrid
       energy-regenerative suspension, Eq. (4.1) (a time mean; docs/model.md, reading 3).
    """
    if fraction is not None:
        ta, tb = t1 - fraction * (t1 - t0), t1
        settle = 0.0
    else:
        settle = SETTLE_DECAY / decay if decay else 0.0
        ta, tb = _window(t0, t1, frequency, settle)
    span = tb - ta
    m = sim.model
    tires, susp = sim.tires, sim.suspensions
    if exact is not None:
        a, b = ta - exact.t_start, tb - exact.t_start

        def mean(key):
            return exact.integral(key, a, b) / span

        sq = {"body_acc": mean("body_acc_sq"),
              "tire_load": max(mean(f"tire_load_sq:{x}") for x in tires),
              "stroke": max(mean(f"stroke_sq:{x}") for x in susp),
              "stroke_velocity": max(mean(f"stroke_velocity_sq:{x}") for x in susp)}
        powers = {k: mean(k) for k in ("p_cs", "p_ct", "p_out", "p_in", "p_load")}
    else:
        def mean(y):
            return _integral(sim.t, y, ta, tb) / span

        sq = {"body_acc": mean(sim.body_acc ** 2),
              "tire_load": max(mean(sim.tire_load[:, j] ** 2) for j in range(len(tires))),
              "stroke": max(mean(sim.stroke[:, j] ** 2) for j in range(len(susp))),
              "stroke_velocity": max(mean(sim.stroke_velocity[:, j] ** 2)
                                     for j in range(len(susp)))}
        kinds = {e.name: e.kind for e in m.elements}
        p = sim.power
        powers = {key: mean(sum(p[e] for e in p if kinds[e] == kind))
                  for key, kind in (("p_cs", "damper"), ("p_ct", "tire"), ("p_out", "motor"))}
        powers["p_in"] = mean(sim.p_in)
        powers["p_load"] = _load_power(sim, mean)
    inside = slice(int(np.searchsorted(sim.t, ta, "left")),
                   int(np.searchsorted(sim.t, tb, "right")))  # the samples in [ta, tb]
    force = np.abs(sim.tire_force_at(inside))
    peaks = force.max(axis=0) if force.size else np.zeros(len(tires))
    static = [static_wheel_load(m, t) for t in m.tires()]
    total = powers["p_cs"] + powers["p_ct"] + powers["p_out"]
    out = {"window_s": [float(ta), float(tb)], "settled": bool(ta - t0 >= settle),
           **{f"{k}_rms": float(np.sqrt(max(v, 0.0))) for k, v in sq.items()},
           **{k: float(v) for k, v in powers.items()},
           "tire_force_peak": float(np.max(peaks)),
           "lift_off": bool(any(pk >= s for pk, s in zip(peaks, static))),
           "load_recovery": powers["p_load"] / powers["p_in"] if powers["p_in"] > 0 else None,
           "eta": powers["p_out"] / total if total > 0 else None}
    if sim.cap_voltage is not None:
        out["cap_voltage_rms"] = float(np.sqrt(np.mean([
            _integral(sim.t, sim.cap_voltage[:, j] ** 2, ta, tb) / span
            for j in range(sim.cap_voltage.shape[1])])))
        out["cap_voltage_end"] = float(np.mean(sim.v_c[inside][-1]))
        out["p_cap"] = float(sum(_integral(sim.t, sim.cap_voltage[:, j] * sim.current[:, j],
                                           ta, tb) / span
                                 for j in range(sim.current.shape[1])))
    return out


def _load_power(sim, mean) -> float:
    """The mean power into the motors' loads ``R_L`` over the window [W]: each coil current's
    ``R_L i^2`` with an inductance, else each motor's electrical share times its load share of
    its power."""
    from ...model.motor import electric_share, load_share

    m = sim.model
    v = m.values
    if sim.load is not None:
        return 0.0  # the loads are the capacitors (p_cap)
    total = 0.0
    for j, e in enumerate(m.motors()):
        if sim.current is not None:
            total += mean(v[e.keys["R_L"]] * sim.current[:, j] ** 2)
        else:
            share = electric_share(v[e.keys["k_e"]], v[e.keys["k_f"]]) * \
                load_share(v[e.keys["R_m"]], v[e.keys["R_L"]])
            total += float(share) * mean(sim.power[e.name])
    return total
