"""Figures of one model's responses: harmonic sweeps, road profiles and their classification,
and trips."""

from __future__ import annotations

import numpy as np

from ._canvas import _axes

__all__ = ["harmonic_figure", "profile_figure", "classification_figure", "trip_figure"]


def harmonic_figure(response, ax=None, max_lines: int = 12):
    """``eta`` and the motor's mean power against frequency, one line per other grid point.

    Parameters
    ----------
    response : regensus.response.harmonic.HarmonicResponse
        A response over frequencies (and possibly a parameter grid).
    ax : sequence of two matplotlib.axes.Axes, optional
    max_lines : int
        At most this many lines per panel, evenly picked from the other grid points.

    Returns
    -------
    matplotlib.figure.Figure
    """
    ds = response.to_xarray()
    power = "p_out"
    fig, axes = _axes(ax, 1, 2, figsize=(11, 4.2))
    axes = axes[0]
    eta = ds["eta"]
    if "frequency" not in eta.dims:
        from ...io.errors import RegensusInputError

        raise RegensusInputError("plot: the response has no frequency axis; give several "
                                 "frequencies")
    others = [d for d in eta.dims if d != "frequency"]
    stacked_eta = eta.transpose(*others, "frequency").values.reshape(-1, ds.sizes["frequency"])
    stacked_p = ds[power].transpose(*others, "frequency").values.reshape(
        -1, ds.sizes["frequency"])
    labels = [""] * stacked_eta.shape[0]
    if others:
        grids = np.meshgrid(*[np.asarray(ds[d].values) for d in others], indexing="ij")
        units = [ds[d].attrs.get("units", "") for d in others]
        labels = [", ".join(f"{d} = {g.ravel()[i]:g} {u}".rstrip()
                            for d, g, u in zip(others, grids, units))
                  for i in range(stacked_eta.shape[0])]
    pick = np.unique(np.linspace(0, stacked_eta.shape[0] - 1,
                                 min(max_lines, stacked_eta.shape[0])).round().astype(int))
    f = np.asarray(ds["frequency"].values)
    for i in pick:
        axes[0].plot(f, 100 * stacked_eta[i], label=labels[i] or None)
        axes[1].plot(f, stacked_p[i], label=labels[i] or None)
    axes[0].set_ylabel(r"energy efficiency $\eta$ [%]")
    axes[1].set_ylabel(f"mean motor power {power} [W]")
    axes[1].set_yscale("log")
    for a in axes:
        a.set_xlabel("excitation frequency [Hz]")
        a.grid(True, which="both", alpha=0.3)
        if others:
            a.legend(fontsize=7)
    fig.suptitle(ds.attrs.get("title", "harmonic response"))
    return fig


def profile_figure(profile, ax=None):
    """A road profile: the height of each track along the distance.

    Parameters
    ----------
    profile : regensus.roads.profiles.RoadProfile
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, figsize=(9, 3.6))
    ax = axes[0, 0]
    for j, name in enumerate(profile.tracks):
        ax.plot(profile.distance, 1000 * profile.z[:, j], lw=0.7, label=name)
    ax.set_xlabel("distance [m]")
    ax.set_ylabel("road height [mm]")
    ax.grid(alpha=0.3)
    if len(profile.tracks) > 1:
        ax.legend(fontsize=8)
    ax.set_title(profile.source + (f"\n{'; '.join(profile.notes[-2:])}" if profile.notes else ""),
                 fontsize=8)
    return fig


def classification_figure(result, ax=None):
    """ISO 8608 classification: the PSD, its band averages, the fitted line and the class
    limits.

    Parameters
    ----------
    result : regensus.roads.classify.Classification
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ...roads.iso8608 import N0, class_limits

    fig, axes = _axes(ax, figsize=(7.2, 5.0))
    ax = axes[0, 0]
    keep = result.n > 0
    ax.loglog(result.n[keep], result.psd[keep], color="0.75", lw=0.6, label="PSD (Welch)")
    ax.loglog(result.band_n, result.band_psd, "o", ms=4, color="C0",
              label=f"{result.smoothing} band means")
    n = np.geomspace(*result.spatial_band, 50)
    ax.loglog(n, result.line(n), "C3-", lw=2,
              label=f"fit: G_d(n0) = {result.gd0:.3g} m³, w = {result.waviness:.2f}")
    lim = class_limits()
    span = np.geomspace(result.n[keep].min(), result.n[keep].max(), 20)
    for c, (lo, hi) in lim.items():
        if lo > 0:
            ax.loglog(span, lo * (span / N0) ** -2.0, color="0.4", lw=0.6, ls="--")
        mid = (lo * hi) ** 0.5 if np.isfinite(hi) and lo > 0 else (hi / 2 if lo == 0 else 2 * lo)
        ax.annotate(c, (span[-1], mid * (span[-1] / N0) ** -2.0), fontsize=8, color="0.3",
                    xytext=(2, 0), textcoords="offset points")
    ax.axvspan(*result.spatial_band, color="C0", alpha=0.06, zorder=0, label="fitted band")
    ax.set_ylim(result.psd[keep].min() / 10, result.psd[keep].max() * 10)
    ax.set_xlabel("spatial frequency n [cycles/m]")
    ax.set_ylabel("displacement PSD G_d(n) [m³]")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=7, loc="lower left")
    ax.set_title(f"ISO 8608 class {result.road_class}: {result.source}", fontsize=9)
    return fig


def trip_figure(trip, ax=None):
    """A trip: the road under each wheel, the motors' power and the cumulative energy over
    time.

    Parameters
    ----------
    trip : regensus.response.trip.Trip
    ax : sequence of three matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, 3, 1, figsize=(9, 7.2), sharex=True)
    axes = axes[:, 0]
    # the wheels follow one another over the same road: each trace below the one before, by
    # a round step of more than the road's range, so that none hides another
    z = 1000 * np.asarray(trip.road, float)
    spread = float(np.nanmax(z) - np.nanmin(z)) if z.size else 0.0
    step = float(10 ** np.ceil(np.log10(1.2 * spread))) if spread > 0 else 1.0
    step = next((m * step / 10 for m in (2, 5, 10) if m * step / 10 >= 1.2 * spread), step)
    for j, w in enumerate(trip.model.inputs):
        shift = -j * step if len(trip.model.inputs) > 1 else 0.0
        axes[0].plot(trip.t, z[:, j] + shift, lw=0.7,
                     label=w + (f" ({shift:+g} mm)" if shift else ""))
    axes[0].set_ylabel("road under the wheels [mm]")
    below = len(trip.model.inputs) > 2  # four wheels' legend: under the panel, off the data
    axes[0].legend(fontsize=7, ncol=4, **({"loc": "upper center", "frameon": False,
                                           "bbox_to_anchor": (0.5, -0.04)} if below else {}))
    pm, pl = trip.motor_power(), trip.harvested_power()
    axes[1].plot(trip.t, pm, lw=0.7, label="motors (mechanical)")
    axes[1].plot(trip.t, pl, lw=0.7, label="to the loads R_L")
    axes[1].set_ylabel("power [W]")
    axes[1].legend(fontsize=7)
    dt = float(trip.t[1] - trip.t[0])
    axes[2].plot(trip.t, np.cumsum(pm) * dt, label="motors")
    axes[2].plot(trip.t, np.cumsum(pl) * dt, label="to the loads")
    axes[2].set_ylabel("cumulative energy [J]")
    axes[2].set_xlabel("time [s]")
    axes[2].legend(fontsize=7)
    for a in axes:
        a.grid(alpha=0.3)
    s = trip.summary()
    fig.suptitle(f"{trip.model.name} car, {s['distance']:.0f} m in {s['duration']:.1f} s: "
                 f"{s['energy_load']:.3g} J to the loads, VDV {s['vdv']:.3g} m/s^1.75",
                 fontsize=10)
    return fig


def route_figure(route, ax=None):
    """A route, segment by segment: (a) the energy the motors take and the loads receive
    [Wh], (b) the W_k-weighted RMS comfort acceleration and the worst tire's RMS dynamic
    load over its static load.

    Parameters
    ----------
    route : regensus.response.route.Route
    ax : sequence of 2 matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    rows = route["segments"]
    names = [r["name"] for r in rows]
    x = np.arange(len(rows))
    fig, axes = _axes(ax, 1, 2, figsize=(max(7.0, 1.3 * len(rows) + 4.0), 3.8))
    energy, comfort = axes[0, 0], axes[0, 1]
    energy.bar(x - 0.2, [r["energy_motor_wh"] for r in rows], 0.4, label="to the motors")
    energy.bar(x + 0.2, [r["energy_load_wh"] for r in rows], 0.4, label="to the loads")
    energy.set_ylabel("energy [Wh]")
    energy.set_title("(a) energy per segment", fontsize=9)
    energy.legend(fontsize=8)
    comfort.bar(x - 0.2, [r["body_acc_wk_rms"] for r in rows], 0.4, color="C2")
    comfort.set_ylabel("W_k-weighted RMS acceleration [m/s²]", color="C2")
    load = comfort.twinx()
    load.bar(x + 0.2, [100 * r["tire_load_ratio"] for r in rows], 0.4, color="C3")
    load.set_ylabel("worst tire's RMS load / static [%]", color="C3")
    comfort.set_title("(b) comfort and road holding", fontsize=9)
    for a in (energy, comfort):
        a.set_xticks(x, names, rotation=20, ha="right", fontsize=8)
        a.grid(alpha=0.3, axis="y")
    t = route["total"]
    fig.suptitle(f"the {route['model']} model over {t['distance_km']:g} km: "
                 f"{t['energy_motor_wh']:.3g} Wh to the motors, {t['energy_load_wh']:.3g} Wh "
                 "to the loads", fontsize=9)
    fig.tight_layout()
    return fig
