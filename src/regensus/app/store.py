"""The store view: an exploration store's points as a scatter of any two figures coloured by
a third, the Pareto set of the two marked, filters on every figure, the main effects and the
Sobol indices where the store has them; a selected point's parameters and figures, and its
design re-run live (each element's power at the store's frequencies, and its random road).
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from ..io.errors import RegensusInputError
from .live import FREQUENCY

__all__ = ["check_store", "StoreView", "store_table", "load_store", "more_is_better",
           "DRAWN"]

#: the most points the scatter draws (an even subsample of those inside the filters; every
#: point counts in the filters and the Pareto set, and any can be picked by its number)
DRAWN = 5000


def check_store(path) -> Path:
    """A store's path, refused in one line if it is not an exploration store."""
    from ..design.explore.store import open_manifest

    p = Path(path)
    if not p.is_dir():
        raise RegensusInputError(f"{p}: not an exploration store (a folder made by "
                                 "regensus explore run)")
    open_manifest(p)  # refuses a folder without one
    return p


def more_is_better(name: str) -> bool:
    """Whether a figure is maximised (an efficiency, a power, an energy)."""
    return name.split("@")[0].startswith(("eta", "p_", "energy", "harvested", "recovery"))


def store_table(path):
    """A store as one table: a column per parameter and per figure (``NAME@F`` at each
    frequency F), one row per point, with the spec and the units.

    Returns
    -------
    (pandas.DataFrame, dict, dict)
        The table, the spec, and the unit of every column.
    """
    import json

    import pandas as pd

    from ..design.explore.store import flat_view, read_store

    ds, _, _ = read_store(check_store(path))
    ds = flat_view(ds)
    spec = json.loads(ds.attrs["spec"]) if isinstance(ds.attrs.get("spec"), str) else {}
    names = list(spec.get("space", {}))
    cols, units = {"point": np.asarray(ds["point"].values)}, {"point": ""}
    for p in names:
        cols[p] = np.asarray(ds[p].values, float)
        units[p] = ds[p].attrs.get("units", "")
    for k, v in ds.data_vars.items():
        unit = v.attrs.get("units", "")
        if "frequency" in v.dims:
            for f in np.asarray(ds["frequency"].values):
                key = f"{k}@{f:g}"
                cols[key] = np.asarray(v.sel(frequency=f).values, float)
                units[key] = unit
        elif v.dims == ("point",):
            cols[k] = np.asarray(v.values, float)
            units[k] = unit
    return pd.DataFrame(cols), spec, units


#: each store's table, summary and main-effects figure, read once per version of the store
_LOADED: dict = {}


def load_store(path) -> dict:
    """A store read for the view, once per version (its manifest's modification time) and
    shared by every browser session: ``table``, ``spec``, ``units``, ``summary`` and
    ``effects`` (the main effects as PNG bytes)."""
    from ..design.explore.summary import summarise
    from ..output.plots import save_bytes

    p = check_store(path).resolve()
    stamp = max((f.stat().st_mtime_ns for f in p.glob("*.json")), default=0)
    hit = _LOADED.get(p)
    if hit is not None and hit["stamp"] == stamp:
        return hit
    table, spec, units = store_table(p)
    summary = summarise(p)
    data = {"stamp": stamp, "table": table, "spec": spec, "units": units, "summary": summary,
            "effects": save_bytes(summary.plot(kind="effects"), dpi=80)}
    _LOADED[p] = data
    return data


class StoreView:
    """One store's view (a Panel layout as ``.panel``)."""

    def __init__(self, path, road_class: str = "C", speed: float = 20.0):
        import panel as pn
        from bokeh.models import ColumnDataSource
        from bokeh.plotting import figure

        from ..design.explore.spec import spec_from_dict

        self.pn = pn
        self.path = check_store(path)
        self.title = self.path.name
        data = load_store(self.path)
        self.table, self.spec, self.units = data["table"], data["spec"], data["units"]
        self.parsed = spec_from_dict(self.spec)  # its analysis and settings, read once
        self.base = self.parsed.base_model()  # its model with the spec's changes
        self.road_class, self.speed = road_class, speed
        self.names = list(self.spec.get("space", {}))
        figures = [c for c in self.table.columns if c not in self.names and c != "point"]
        self.figures_names = figures
        self.x = pn.widgets.Select(label="x", options=figures, value=figures[0], width=160)
        self.y = pn.widgets.Select(label="y", options=figures,
                                   value=figures[min(3, len(figures) - 1)], width=160)
        self.c = pn.widgets.Select(label="colour", options=self.names + figures,
                                   value=self.names[0] if self.names else figures[0], width=160)
        self.filters = {}
        for k in figures:
            v = self.table[k].to_numpy()
            ok = v[np.isfinite(v)]
            if ok.size == 0 or ok.min() == ok.max():
                continue
            w = pn.widgets.RangeSlider(label=f"{k} [{self.units[k]}]", start=float(ok.min()),
                                       end=float(ok.max()),
                                       value=(float(ok.min()), float(ok.max())),
                                       step=float(ok.max() - ok.min()) / 200, width=300)
            w.param.watch(lambda e: self.redraw(), "value_throttled")
            self.filters[k] = w
        self.source = ColumnDataSource({"x": [], "y": [], "c": [], "point": []})
        self.front = ColumnDataSource({"x": [], "y": []})
        p = figure(height=420, width=560, tools="tap,pan,wheel_zoom,box_zoom,reset,save",
                   title=f"{self.title}: {len(self.table)} points", output_backend="canvas")
        from bokeh.models import LinearColorMapper

        self.mapper = LinearColorMapper(palette="Viridis256")
        self.dots = p.scatter("x", "y", source=self.source, size=6,
                              color={"field": "c", "transform": self.mapper})
        p.line("x", "y", source=self.front, color="red", line_width=2,
               legend_label="Pareto set")
        p.scatter("x", "y", source=self.front, color="red", size=8)
        self.picked = ColumnDataSource({"x": [], "y": []})  # the selected point, ringed
        p.scatter("x", "y", source=self.picked, size=18, fill_alpha=0.0, line_color="black",
                  line_width=3, legend_label="selected")
        p.legend.location = "top_left"
        self.scatter = p
        self.source.selected.on_change("indices", self._selected)
        for w in (self.x, self.y, self.c):
            w.param.watch(lambda e: self.redraw(), "value")
        self.detail = pn.pane.Markdown("select a point", css_classes=["regensus-point"])
        self.error = pn.pane.Alert("", alert_type="danger", visible=False,
                                   css_classes=["store-error"])
        self.books = ColumnDataSource({"element": [], "power": []})
        bars = figure(height=240, width=420, x_range=[], tools="save",
                      title="the selected design's power per element [W]")
        bars.vbar(x="element", top="power", source=self.books, width=0.8)
        bars.xaxis.major_label_orientation = 0.8
        self.bars = bars
        # the selected design's harmonic response across the live view's frequencies
        self.curve = ColumnDataSource({"f": [], "p_load": [], "eta": []})
        self.curves = []
        for key, title, unit in (("p_load", "the selected design's harvested power", "W"),
                                 ("eta", "its eta", "1")):
            c = figure(height=200, width=420, title=title, x_axis_label="frequency [Hz]",
                       y_axis_label=f"{key} [{unit}]", tools="pan,wheel_zoom,reset,save")
            c.line("f", key, source=self.curve, line_width=2)
            self.curves.append(c)
        summary = data["summary"]
        extras = [pn.pane.PNG(data["effects"], width=560)]
        if summary.sobol:
            rows = [{"output": o, "parameter": k, "S1": v["S1"], "ST": v["ST"]}
                    for o, per in summary.sobol.items() for k, v in per.items()]
            import pandas as pd

            extras.append(pn.pane.DataFrame(pd.DataFrame(rows), width=420))
        self.csv = pn.widgets.FileDownload(callback=lambda: self._points("csv"),
                                           filename=f"{self.title}.csv", width=130,
                                           label="points (CSV)")
        self.parquet = pn.widgets.FileDownload(callback=lambda: self._points("parquet"),
                                               filename=f"{self.title}.parquet", width=150,
                                               label="points (Parquet)")
        self.selected_point = None
        self.pick = pn.widgets.IntInput(label="point (or tap one)", value=None, start=0,
                                        end=int(self.table["point"].max()), width=150,
                                        css_classes=["regensus-pick"])
        self.pick.param.watch(lambda e: None if e.new is None else self.select(int(e.new)),
                              "value")
        self.toml = pn.widgets.FileDownload(callback=self._toml, filename="design.toml",
                                            label="design (TOML)", width=130)
        def later(*objects):  # drawn once the page has loaded: the scatter comes first
            return pn.panel(lambda: pn.Column(*objects), defer_load=True)

        self.panel = pn.Row(
            pn.Column(pn.Row(self.x, self.y, self.c), pn.pane.Bokeh(p),
                      pn.Row(self.csv, self.parquet), later(*extras)),
            pn.Column(pn.Row(self.pick, self.toml), self.error, self.detail,
                      later(pn.Tabs(("per element", pn.pane.Bokeh(bars)),
                                    ("across frequency",
                                     pn.Column(*[pn.pane.Bokeh(c) for c in self.curves])),
                                    dynamic=True),  # a tab is drawn once opened
                            pn.Card(*self.filters.values(), title="filters",
                                    collapsed=False))))
        self.redraw()

    def shown(self):
        """The points inside every filter (a boolean mask over the table)."""
        keep = np.ones(len(self.table), bool)
        for k, w in self.filters.items():
            lo, hi = w.value
            v = self.table[k].to_numpy()
            keep &= np.isfinite(v) & (v >= lo) & (v <= hi)
        return keep

    def redraw(self):
        from ..design.pareto import non_dominated

        t = self.table[self.shown()]
        x, y = t[self.x.value].to_numpy(), t[self.y.value].to_numpy()
        c = t[self.c.value].to_numpy()
        step = max(1, -(-len(t) // DRAWN))
        self.source.selected.indices = []
        self.source.data = {"x": x[::step], "y": y[::step], "c": c[::step],
                            "point": t["point"].to_numpy()[::step]}
        self.scatter.title.text = (f"{self.title}: {len(t)} of {len(self.table)} points"
                                   + (f" (every {step}th drawn)" if step > 1 else ""))
        if c.size:
            self.mapper.low, self.mapper.high = float(np.nanmin(c)), float(np.nanmax(c))
        cost = np.stack([x * (-1 if more_is_better(self.x.value) else 1),
                         y * (-1 if more_is_better(self.y.value) else 1)], axis=1)
        good = np.all(np.isfinite(cost), axis=1)
        idx = np.flatnonzero(good)
        mask = non_dominated(cost[idx]) if idx.size else np.zeros(0, bool)
        order = idx[mask][np.argsort(x[idx[mask]])]
        self.front.data = {"x": x[order], "y": y[order]}
        self._ring()
        self.scatter.xaxis.axis_label = f"{self.x.value} [{self.units[self.x.value]}]"
        self.scatter.yaxis.axis_label = f"{self.y.value} [{self.units[self.y.value]}]"

    def _ring(self):
        """Ring the selected point at the current axes (whether drawn or filtered out)."""
        rows = self.table[self.table["point"] == self.selected_point]
        self.picked.data = ({"x": [], "y": []} if rows.empty else
                            {"x": [float(rows.iloc[0][self.x.value])],
                             "y": [float(rows.iloc[0][self.y.value])]})

    def _selected(self, attr, old, new):
        if new:
            self.select(int(self.source.data["point"][new[0]]))

    def select(self, point: int):
        """Show a point: its parameters and the store's figures, and its design re-run."""
        from ..response.harmonic import harmonic
        from ..response.random_road import random_road

        rows = self.table[self.table["point"] == point]
        if rows.empty:
            self.error.object = (f"point {point}: the store has the points 0 to "
                                 f"{int(self.table['point'].max())}")
            self.error.visible = True
            return
        row = rows.iloc[0]
        self.selected_point = point
        self._ring()
        params = {k: float(row[k]) for k in self.names}
        lines = [f"**point {point}**", ""]
        lines += [f"- {k} = {v:.12g} {self.units[k]}" for k, v in params.items()]
        lines += [f"- {k} = <span class='store-{k.replace('@', '-at-')}'>{float(row[k]):.12g}"
                  f"</span> {self.units[k]}" for k in self.figures_names]
        try:
            m = self.design(params)
            spec = self.parsed
            s = spec.settings
            speed = float(s.get("speed") or self.speed)
            amplitude = float(s.get("amplitude", 0.015))
            # a harmonic store's frequencies again (none for the other analyses)
            f = np.atleast_1d(np.asarray(s["frequency"], float)).ravel() \
                if spec.analysis == "harmonic" else np.zeros(0)
            policy = {"policy": s["policy"]} if "policy" in s else {}
            h = harmonic(m, f, amplitude=amplitude, speed=speed, **policy) if f.size else None
            across = harmonic(m, FREQUENCY, amplitude=amplitude, speed=speed, **policy)
            if spec.analysis == "random_road":  # the store's own road: its numbers again
                r = random_road(m, s.get("road_class"), speed=speed, gd0=s.get("gd0"),
                                lines=s["lines"], coherence=s["coherence"], **policy)
                road = f"the store's road at {speed:g} m/s"
            else:
                r = random_road(m, self.road_class, speed=speed)
                road = f"a class {self.road_class} road at {speed:g} m/s"
        except RegensusInputError as exc:
            self.error.object, self.error.visible = str(exc), True
            return
        except Exception as exc:  # a bug of ours: one line in the page, the server goes on
            self.error.object = f"unexpected error ({type(exc).__name__}): {exc}"
            self.error.visible = True
            return
        self.error.visible = False
        lines += ["", "re-run live:"]
        if h is not None:
            lines += [f"- p_load@{fk:g} = <span class='live-p_load-at-{fk:g}'>{pv:.12g}"
                      f"</span> W" for fk, pv in zip(f, np.ravel(h.p_load))]
        lines += [f"- on {road}: p_load <span class='live-p_load-road'>{float(r.p_load):.12g}"
                  f"</span> W, comfort {float(r.body_acc_wk_rms):.4g} m/s^2"]
        self.detail.object = "\n".join(lines)
        self.curve.data = {"f": FREQUENCY, "p_load": np.ravel(across.p_load),
                           "eta": np.ravel(across.eta)}
        if h is not None:  # each element's power at the store's frequencies
            keys = [(k, j) for j in range(f.size) for k in h.power]
            labels = [f"{k}@{f[j]:g}" for k, j in keys]
            power = [float(np.ravel(h.power[k])[j]) for k, j in keys]
            self.bars.title.text = "the selected design's power per element [W]"
        else:  # on the road
            labels = list(r.power)
            power = [float(r.power[k]) for k in labels]
            self.bars.title.text = f"the selected design's power per element on {road} [W]"
        self.bars.x_range.factors = labels
        self.books.data = {"element": labels, "power": power}

    def design(self, params: dict):
        """The store's model (its spec's, with the spec's changes) with a point's
        parameters."""
        return self.base.replace(**params)

    def _toml(self):
        from ..model.catalogue import vehicle_file_text

        if self.selected_point is None:
            m = self.base
        else:
            row = self.table[self.table["point"] == self.selected_point].iloc[0]
            m = self.design({k: float(row[k]) for k in self.names})
        return io.BytesIO(vehicle_file_text(m).encode("utf-8"))

    def _points(self, fmt: str):
        t = self.table[self.shown()]
        buf = io.BytesIO()
        if fmt == "csv":
            buf.write(t.to_csv(index=False).encode("utf-8"))
        else:
            t.to_parquet(buf, index=False)
        buf.seek(0)
        return buf
