"""The spectral solution of any model on an ISO 8608 road at its wheels: the general path of
:func:`regensus.response.random_road.random_road` (the quarter car's closed form is its fast
path).

The wheels' inputs are one road seen at each wheel's delay, the left and right tracks with
their coherence; every element's relative coordinate and every coordinate responds through the
model's transfer ``T(f)``; the mean squares and powers are their spectra integrated on the
spectral grid of :mod:`regensus.response.spectral`, refined where a lightly damped mode needs
it.
"""

from __future__ import annotations

import numpy as np

from ..model.solve import transfer
from ..roads.iso8608 import road_psd, track_coherence
from .iso2631 import wk_weighting
from .spectral import refinement_modes, spectral_grid

__all__ = ["spectral_integrals", "design_integrals", "DESIGN_BLOCK"]

#: designs x spectral nodes of the multi-input solution solved at once (memory: ~2.5 kB each
#: for the full car, so some 80 MB)
DESIGN_BLOCK = 32_000


def design_integrals(m, grid, speeds, wav, band, lines, coherence, policy) -> dict:
    """:func:`spectral_integrals` of every design of a grid at every speed.

    Each design is on the base grid refined at its own modes, as alone. The designs that share
    a geometry and whose grids have as many nodes (all those that need no refinement, and
    designs close to one another) are solved together, in blocks of :data:`DESIGN_BLOCK`
    nodes, each on its own grid: each design's integrals are what it gives alone (one grid
    refined at all their modes would be larger, and would change them).

    Parameters
    ----------
    m : VehicleModel
        The designs: parameters of shape ``grid``.
    grid : tuple of int
        The designs' shape.
    speeds : numpy.ndarray
        Speeds [m/s], 1-D.
    wav, band, lines, coherence, policy
        As for :func:`spectral_integrals`.

    Returns
    -------
    dict
        Key -> array (designs, speeds), the designs flattened.

    References
    ----------
    .. [1] ISO 8608:2016, Annex C (see :func:`spectral_integrals`).
    """
    designs = int(np.prod(grid))
    flat = {k: np.broadcast_to(x, grid).ravel() for k, x in m.values.items() if np.ndim(x)}
    groups: dict = {}  # (geometry, nodes) -> the designs and their modes (not their grids:
    for i in range(designs):  # those are made again a block at a time, to bound the memory)
        one = m.replace(**{k: float(x[i]) for k, x in flat.items()})
        modes = refinement_modes(one, band, lines)
        lateral = () if one.input_lateral is None else one.input_lateral(one.values)
        key = (tuple(np.ravel([one.input_delays(s) for s in speeds]))
               + tuple(np.ravel(np.asarray(lateral, float))),
               spectral_grid(band, lines, *modes)[0].size)
        groups.setdefault(key, []).append((i, modes))
    out: dict = {}
    for (_, nodes), members in groups.items():
        step = max(1, DESIGN_BLOCK // nodes)
        for start in range(0, len(members), step):
            part = members[start:start + step]
            idx = np.array([i for i, _ in part])
            block = m.replace(**{k: x[idx][:, None] for k, x in flat.items()})
            own = [spectral_grid(band, lines, *modes) for _, modes in part]
            nodes_of = (np.stack([f for f, _ in own]), np.stack([w for _, w in own]))
            for j, s in enumerate(speeds):
                res = spectral_integrals(block, float(s), wav, band, lines, coherence, policy,
                                         grid=nodes_of)
                for key, x in res.items():
                    out.setdefault(key, np.empty((designs, speeds.size)))[idx, j] = np.ravel(x)
    return out


def spectral_integrals(model, v, wav, band, lines, coherence, policy, grid=None) -> dict:
    """The spectral integrals of a model at one speed, per unit ``G_d(n0)``.

    Each element's power, each coordinate's mean square acceleration, each tire's and
    suspension's mean squares, the road's power and the W_k-weighted comfort acceleration:
    ``S_x = A S_u A^H`` for each element's relative coordinate and each DOF, with ``S_u`` the
    inputs' cross-spectral density (each wheel's delay, the tracks' coherence), integrated on
    the spectral grid.

    Parameters
    ----------
    model : VehicleModel
        One design, or a block of designs sharing the geometry (their parameters of shape
        (designs, 1)): each integral then has the designs' shape.
    v : float
        Speed [m/s].
    wav : float
        Waviness ``w`` of the road's PSD [1].
    band : (low, high)
        Temporal frequency band [Hz].
    lines : int
        Nodes of the base spectral grid.
    coherence : "isotropic", float or "independent"
        Coherence of the left and right tracks.
    policy : {"warn", "error", "clamp"}
        Tire-law policy.
    grid : (nodes, weights), optional
        The spectral grid [Hz, Hz], or one per design of a block (shape (designs, nodes));
        default the model's own, refined at its modes.

    Returns
    -------
    dict
        ``power:ELEMENT``, ``load:TIRE``, ``force:TIRE``, ``stroke:SUSPENSION``, ``acc:DOF``,
        ``p_in`` and ``wk``, per unit ``G_d(n0)`` [SI].

    References
    ----------
    .. [1] ISO 8608:2016, Mechanical vibration - Road surface profiles - Reporting of measured
       data, Annex C (the displacement PSD); the cross-spectra of the wheels' inputs by their
       delays and the tracks' coherence (docs/model.md).
    """
    f, wts = spectral_grid(band, lines, *refinement_modes(model, band, lines)) \
        if grid is None else grid
    w = 2 * np.pi * f
    n_in = len(model.inputs)
    tau = model.input_delays(v) if n_in > 1 else np.zeros(1)
    lat = (np.stack(np.broadcast_arrays(*[np.asarray(x, float) for x in
                                          model.input_lateral(model.values)]))
           if model.input_lateral is not None else np.zeros(n_in))
    tau, lat = np.ravel(tau), np.ravel(lat)  # the geometry is shared by a block's designs
    Gz = road_psd(f, v, 1.0, wav)
    # cross-spectral matrix of the inputs (..., n_f, n_in, n_in)
    sep = np.abs(lat[:, None] - lat[None, :])
    track = 0.0 if coherence == "independent" else coherence
    coh = np.ones(f.shape + sep.shape)
    for s_ in np.unique(sep[sep > 0]):  # one coherence per distinct track spacing
        coh[..., sep == s_] = track_coherence(f, v, s_, wav, track)[..., None]
    if isinstance(coherence, str) and coherence == "independent":
        coh = np.broadcast_to(np.eye(n_in), coh.shape)  # a check of theory, not a road
    e = np.exp(-1j * w[..., None] * tau)  # each wheel's delay, then every pair's from it
    phase = e[..., :, None] * np.conj(e[..., None, :])
    S = Gz[..., None, None] * coh * phase
    T = transfer(model, f, policy)  # (..., n_f, n_dof, n_in)
    lead = T.shape[:-2]  # (designs..., n_f)
    G, H = model.stacked()
    k, c = model.coefficients(f, policy)
    k, c = (np.broadcast_to(x, lead + (len(model.elements),)) for x in (k, c))  # (..., E)
    # the spring, damper and motor of a suspension share one relative coordinate: its
    # spectrum is computed once per distinct (G, H) row. Each row's response to the inputs,
    # Au = row_G T - row_H, is kept with the rows last, (..., n_f, n_in, rows), so that the
    # rows' product is one 2-D product and S^T Au one batched product of the inputs
    rows, which = np.unique(np.hstack([G, H]), axis=0, return_inverse=True)
    which = np.ravel(which)
    nd = G.shape[1]
    Tsw = np.swapaxes(T, -1, -2)  # (..., n_f, n_in, n_dof)
    Au = (Tsw.reshape(-1, nd) @ rows[:, :nd].T).reshape(Tsw.shape[:-1] + (-1,))
    Au -= rows[:, nd:].T  # in place: a new array of this size costs more than the product
    SAu = np.swapaxes(S, -1, -2) @ Au  # (S^T Au)[j, r] = sum_i S_ij Au_ir

    def re_inner(spec, a, b):  # Re(sum a conj(b)) over an axis, in real arithmetic
        return np.einsum(spec, a.real, b.real) + np.einsum(spec, a.imag, b.imag)

    S_delta = re_inner("...jr,...jr->...r", SAu, Au)[..., which]  # Re(Au^H S Au), (..., E)
    S_q = re_inner("...di,...di->...d", T @ S, T)  # each DOF's density

    def integral(x):
        return np.sum(wts * x, axis=-1)

    out = {"p_in": 0.0}
    for i, el in enumerate(model.elements):
        Sd = S_delta[..., i]
        if el.kind != "spring":
            out[f"power:{el.name}"] = integral(c[..., i] * w ** 2 * Sd)
        if el.kind == "tire":
            kf, cf = k[..., i], c[..., i]
            out[f"load:{el.name}"] = integral(kf ** 2 * Sd)
            out[f"force:{el.name}"] = integral((kf ** 2 + (w * cf) ** 2) * Sd)
            # road power at this wheel: E[F_road u'] with F_road = -(k + j w c) delta
            j = int(np.argmax(H[i]))
            out["p_in"] = out["p_in"] + integral(np.real(-(kf + 1j * w * cf)
                                                         * SAu[..., j, which[i]]
                                                         * np.conj(1j * w)))
        if el.kind == "spring" and el.suspension != "seat":
            out[f"stroke:{el.suspension}"] = integral(Sd)
    wk = wk_weighting(f)
    for i, dof in enumerate(model.dofs):
        out[f"acc:{dof}"] = integral(w ** 4 * S_q[..., i])
        if dof == model.comfort_dof:
            out["wk"] = integral((wk * w ** 2) ** 2 * S_q[..., i])
    return out
