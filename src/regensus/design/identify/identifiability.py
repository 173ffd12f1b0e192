"""What bench data can separate: the rank of the fit's Jacobian in the parameters'
logarithms, the combinations that are determined, and the measurements that would help."""

from __future__ import annotations

import dataclasses

import numpy as np

from ...response.rig import CHANNELS, ELECTRICAL, predict

__all__ = ["RANK_TOLERANCE", "identifiability"]

#: relative singular value below which a direction of the parameters is not identified
RANK_TOLERANCE = 1e-6


def _combinations(model, values: dict) -> list:
    """The physical combinations a bench sees at each motor, each ``(name, formula, gradient
    of its logarithm in the parameters' logarithms, value, unit)``."""
    out = []
    several = len(model.motors()) > 1
    dampers = {e.suspension: e for e in model.suspension_dampers()}
    for e in model.motors():
        k = e.keys
        ke, kf, Rm, RL = (float(values[k[x]]) for x in ("k_e", "k_f", "R_m", "R_L"))
        c_key = dampers[e.suspension].keys["c"] if e.suspension in dampers else None
        cs = float(values[c_key]) if c_key else 0.0
        ceq = ke * kf / (Rm + RL)
        share = Rm / (Rm + RL)
        total = cs + ceq
        at = f" ({e.name})" if several else ""

        def f(text, e=e, c_key=c_key):
            return text.replace("k_e", e.keys["k_e"]).replace("k_f", e.keys["k_f"]).replace(
                "R_m", e.keys["R_m"]).replace("R_L", e.keys["R_L"]).replace(
                "c_s", c_key or "c_s") if several else text

        out += [
            (f"c_eq{at}", f("k_e k_f / (R_m + R_L)"),
             {k["k_e"]: 1.0, k["k_f"]: 1.0, k["R_m"]: -share}, ceq, "N·s/m"),
            (f"the total damping{at}", f("c_s + k_e k_f / (R_m + R_L)"),
             {**({c_key: cs / total} if c_key else {}), k["k_e"]: ceq / total,
              k["k_f"]: ceq / total, k["R_m"]: -share * ceq / total}, total, "N·s/m"),
            (f"the current per stroke velocity{at}", f("k_e / (R_m + R_L)"),
             {k["k_e"]: 1.0, k["R_m"]: -share}, ke / (Rm + RL), "A·s/m"),
            (f"the motor's constants' product{at}", f("k_e k_f"), {k["k_e"]: 1.0, k["k_f"]: 1.0},
             ke * kf, "V·N·s/(m·A)"),
        ]
    return out


def _log_jacobian(m, pts, chans, names, logx, rel=0.01):
    """The predictions' Jacobian in the parameters' logarithms, each row over 1 % of its
    value (dimensionless: only its rank is used)."""
    h = 1e-6
    p = len(names)
    X = np.repeat(np.asarray(logx, float)[None], 2 * p, axis=0)
    for j in range(p):
        X[2 * j, j] += h
        X[2 * j + 1, j] -= h
    vals = {k: np.exp(X[:, j:j + 1]) for j, k in enumerate(names)}
    pred = predict(m, pts, chans, vals)
    P = np.concatenate([pred[c] for c in chans], axis=-1)
    base = np.abs(P[0::2] + P[1::2]) / 2
    return ((P[0::2] - P[1::2]) / (2 * h) / (rel * np.maximum(base, 1e-300))).T


def identifiability(m, pts, chans, names, J, s, rank, logx, sigma, model_at) -> dict:
    """Rank and condition of the fit, the directions the data cannot see, the combinations
    that are determined, and which added measurement would raise the rank."""
    p = len(names)
    _, sv, Vt = np.linalg.svd(J, full_matrices=True)
    sv = np.concatenate([sv, np.zeros(p - sv.size)])
    null = Vt[sv <= RANK_TOLERANCE * max(sv[0], 1e-300)]
    free = sorted({names[j] for v in null for j in range(p) if abs(v[j]) > 1e-3})
    out = {"rank": rank, "parameters": p, "singular_values": [float(x) for x in sv],
           "condition": float(sv[0] / sv[-1]) if sv[-1] > 0 else None, "free": free,
           "unseparated": [], "determined": [], "would_separate": []}
    if not free:
        return out
    for v in null:
        out["unseparated"].append({names[j]: round(float(v[j]), 4) for j in range(p)
                                   if abs(v[j]) > 1e-3})
    values = dict(m.values)
    values.update({k: float(np.exp(logx[j])) for j, k in enumerate(names)})
    for label, formula, grad, value, unit in _combinations(m, values):
        involved = [k for k in grad if k in names]
        if not any(k in free for k in involved):
            continue
        if any(k not in names for k, w in grad.items() if w != 0):
            continue  # a combination of the fitted parameters only
        g = np.array([grad.get(k, 0.0) for k in names])
        if np.all(np.abs(null @ g) < 1e-6 * np.linalg.norm(g)):
            out["determined"].append({"combination": label, "formula": formula,
                                      "value": value, "unit": unit})
    # what would separate them: each channel not measured, and the points at another load
    extra = []
    places = {"tire_load_rms": [e.name for e in m.tires()],
              "stroke_rms": [e.suspension for e in m.suspension_dampers()],
              **{c: [e.name for e in m.motors()] for c in ELECTRICAL}, "body_acc_rms": [""]}
    no_load = pts.R_L is None and np.any(m.motor_values("R_L") == 0)
    for c in ("current_rms", "voltage_rms", "power_mean", "stroke_rms", "body_acc_rms",
              "tire_load_rms"):
        where = [c if len(places[c]) == 1 else f"{c}.{p}" for p in places[c]]
        if any(w in chans for w in where) or (c in ("voltage_rms", "power_mean") and no_load):
            continue
        extra.append((f"measure {c} [{CHANNELS[c]}]" + ("" if len(where) == 1 else
                                                         " at every element"), pts, where))
    RL = pts.R_L if pts.R_L is not None else np.full(pts.size, float(m.motor_values("R_L")[0]))
    other = np.where(RL > 0, 2 * RL, float(m.motor_values("R_m")[0]))
    extra.append(("repeat the points at a second load R_L (e.g. twice it)",
                  dataclasses.replace(pts, R_L=other), chans))
    Jlog = _log_jacobian(m, pts, chans, names, logx)
    for text, where, cs in extra:
        Jx = np.vstack([Jlog, _log_jacobian(m, where, cs, names, logx)])
        sx = np.linalg.svd(Jx, compute_uv=False)
        if int(np.sum(sx > RANK_TOLERANCE * sx[0])) > rank:
            out["would_separate"].append(text)
    return out
