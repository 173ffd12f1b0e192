"""The live model view: a model, its parameters on sliders, and what they give, recomputed as
they move: the harmonic response across frequency (harvested power, ``eta``, comfort, tire
load), the numbers on a random road of a chosen class and speed, and the per-element power
split.

The numbers come from :func:`live_figures`, the library's own verbs (``harmonic``,
``random_road``); the view only shows them. A value the model refuses is shown as the CLI's
one-line message, and the last good figures stay.
"""

from __future__ import annotations

import io
import time

import numpy as np

from ..io.errors import RegensusInputError

__all__ = ["SLIDERS", "live_figures", "slider_range", "LiveModel"]

#: the parameters on sliders (every model takes each, a shorthand on the vehicles)
SLIDERS = ("c_s", "R_L", "k_s", "k_t", "k_e", "k_f", "R_m")
#: the harmonic response's frequencies [Hz]
FREQUENCY = np.linspace(0.5, 15.0, 146)
#: the ISO 8608 classes offered
CLASSES = ("A", "B", "C", "D", "E", "F", "G", "H")
#: the road speed's slider [m/s]
SPEED_RANGE = (2.0, 40.0)
#: the pause after a move before the figures are recomputed [s]: the moves within it, or
#: during the computation, are taken together
SETTLE = 0.01
#: a computation this long [s] shows the spinner while the next runs
SLOW = 0.1


def slider_range(model, name: str) -> tuple:
    """A parameter's slider: ``(start, end, value, unit, description)``; the range is the
    base value's 0.2 to 5 times (0 to 5 times for one that may be 0), inside the glossary's
    bounds."""
    from ..model.fields import field_of

    f = field_of(name)
    value = float(model.values[model.keys_of(name)[0]])
    lo, hi = f.bounds
    if value <= 0:
        start, end = lo, max(10.0, lo)
    else:
        start = 0.0 if f.rule == "nonnegative" else 0.2 * value
        end = 5.0 * value
    return max(start, lo), min(end, hi), value, f.unit, f.description


def live_figures(model, road_class: str = "C", *, speed: float = 20.0,
                 frequency=FREQUENCY) -> dict:
    """What the live view shows for ``model``: the harmonic response across ``frequency``
    and the random road's numbers.

    Parameters
    ----------
    model : VehicleModel, str or Params
    road_class : str
        ISO 8608 class of the random road.
    speed : float
        [m/s]: the random road's, and the wheels' delays of the harmonic response.
    frequency : array_like
        [Hz].

    Returns
    -------
    dict
        ``frequency`` [Hz], ``p_load`` [W], ``eta`` [1], ``body_acc_rms`` [m/s^2],
        ``tire_load_rms`` [N] (arrays); ``road``: the random road's ``p_load`` [W], ``eta``,
        ``body_acc_wk_rms`` [m/s^2], ``tire_load_rms`` [N] (floats) and ``power``, each
        element's mean power [W].
    """
    from ..model.catalogue import as_model
    from ..response.harmonic import harmonic
    from ..response.random_road import random_road

    m = as_model(model)
    h = harmonic(m, frequency, speed=speed)
    r = random_road(m, road_class, speed=speed)
    return {"frequency": np.asarray(frequency, float),
            **{k: np.asarray(getattr(h, k), float)
               for k in ("p_load", "eta", "body_acc_rms", "tire_load_rms")},
            "road": {**{k: float(np.asarray(getattr(r, k)))
                        for k in ("p_load", "eta", "body_acc_wk_rms", "tire_load_rms")},
                     "power": {k: float(v) for k, v in r.power.items()}}}


#: the four panels of the harmonic response: key, title, unit
PANELS = (("p_load", "harvested power", "W"), ("eta", "eta", "1"),
          ("body_acc_rms", "comfort (RMS body acceleration)", "m/s^2"),
          ("tire_load_rms", "tire load RMS", "N"))


class LiveModel:
    """The live model view (a Panel layout as ``.panel``): a model, sliders for
    :data:`SLIDERS`, the road class and speed; the harmonic response, the road's numbers, the
    power split, the last error, and the exports (the design as a vehicle TOML, the figure
    as PNG or SVG)."""

    def __init__(self, model="quarter", road_class: str = "C", speed: float = 20.0):
        import panel as pn
        from bokeh.models import ColumnDataSource
        from bokeh.plotting import figure

        from ..model.catalogue import as_model, model_names

        self.pn = pn
        self.base = as_model(model)
        self.model = self.base
        self.choice = pn.widgets.Select(label="model", options=list(model_names()),
                                        value=self.base.name, width=160)
        self.preset = pn.widgets.Select(label="preset", options=self._presets(self.base),
                                        value=self._presets(self.base)[0], width=160)
        self.road = pn.widgets.Select(label="ISO 8608 class", options=list(CLASSES),
                                      value=road_class, width=90)
        self.speed = pn.widgets.EditableFloatSlider(label="speed [m/s]", start=SPEED_RANGE[0],
                                                    end=SPEED_RANGE[1], step=0.5, value=speed,
                                                    width=260, css_classes=["slider-speed"])
        self.sliders: dict = {}
        self.slider_box = pn.Column()
        self.error = pn.pane.Alert("", alert_type="danger", visible=False,
                                   css_classes=["live-error"])
        self.numbers = pn.pane.Markdown("", css_classes=["regensus-numbers"])
        self.source = ColumnDataSource({"f": [], **{k: [] for k, _, _ in PANELS}})
        self.figures = []
        for key, title, unit in PANELS:
            p = figure(height=220, width=340, title=title, x_axis_label="frequency [Hz]",
                       y_axis_label=f"{key} [{unit}]", tools="pan,wheel_zoom,reset,save")
            p.line("f", key, source=self.source, line_width=2)
            self.figures.append(p)
        self.split = ColumnDataSource({"element": [], "power": []})
        bars = figure(height=220, width=340, title="power per element on the road [W]",
                      x_range=[], tools="save")
        bars.vbar(x="element", top="power", source=self.split, width=0.8)
        bars.xaxis.major_label_orientation = 0.8
        self.bars = bars
        self.last = None
        self.toml = pn.widgets.FileDownload(callback=self._toml, filename="design.toml",
                                            label="design (TOML)",
                                            width=120)
        self.png = pn.widgets.FileDownload(callback=lambda: self._figure("png"),
                                           filename="harmonic.png", label="PNG",
                                           width=110)
        self.svg = pn.widgets.FileDownload(callback=lambda: self._figure("svg"),
                                           filename="harmonic.svg", label="SVG",
                                           width=110)
        # the spinner turns while a slow model computes; only its value changes (a change of
        # its visibility or its label would lay the whole page out again: 0.1 to 0.4 s)
        self.busy = pn.indicators.LoadingSpinner(value=False, size=22)
        self._scheduled, self._took = False, 0.0  # the last computation's time [s]
        self.choice.param.watch(self._new_model, "value")
        self.preset.param.watch(self._new_preset, "value")
        self.road.param.watch(lambda e: self.request(), "value")
        self.speed.param.watch(lambda e: self.request(), "value")
        self._make_sliders()
        grid = pn.GridBox(*[pn.pane.Bokeh(p) for p in self.figures], ncols=2)
        self.panel = pn.Row(
            pn.Column("## regensus: live model", pn.Row(self.choice, self.preset),
                      self.road,
                      self.speed, self.slider_box, pn.Row(self.toml, self.png, self.svg),
                      self.error, width=380),
            pn.Column(grid, pn.Row(pn.pane.Bokeh(bars), pn.Column(
                pn.Row(self.busy, css_classes=["live-busy"], height=30), self.numbers))))
        self.update()

    # --- the controls --------------------------------------------------------------------
    def _make_sliders(self):
        pn = self.pn
        self.sliders, self.initial = {}, {}
        for name in SLIDERS:
            start, end, value, unit, _ = slider_range(self.base, name)
            self.initial[name] = value
            if len(self.base.keys_of(name)) > 1:
                unit += ", every corner"
            w = pn.widgets.EditableFloatSlider(label=f"{name} [{unit}]", start=start, end=end,
                                               value=value, step=(end - start) / 200,
                                               format="0[.]000000", width=340,
                                               css_classes=[f"slider-{name}"])
            w.param.watch(lambda e: self.request(), "value")
            self.sliders[name] = w
        self.slider_box.objects = list(self.sliders.values())

    @staticmethod
    def _presets(m) -> list:
        """The presets of ``m``'s model, its own first (a model of the user's own: its
        source)."""
        from ..model.presets import preset_names

        own = m.preset or "(this model)"
        return [own] + [p for p in preset_names(m.name) if p != own]

    def _new_model(self, event):
        from ..model.catalogue import model

        self._rebase(model(event.new))

    def _new_preset(self, event):
        from ..model.catalogue import model
        from ..model.presets import preset_names

        if event.new in preset_names(self.base.name) and event.new != self.base.preset:
            self._rebase(model(self.base.name, preset=event.new))

    def _rebase(self, m):
        """A new base model: its sliders from its values, its presets offered."""
        self.base = m
        self.preset.param.update(options=self._presets(m), value=self._presets(m)[0])
        self._make_sliders()
        self.request()

    def values(self) -> dict:
        """The values of the sliders moved from the model's own (a shorthand sets every
        corner: one left alone keeps the model's corners as they are)."""
        return {k: float(w.value) for k, w in self.sliders.items()
                if float(w.value) != self.initial[k]}

    # --- the figures -----------------------------------------------------------------------
    def request(self):
        """A control moved. In a served page the figures are recomputed on the page's event
        loop a moment later (:data:`SETTLE` s), with the spinner on: the moves that arrive
        meanwhile, or while a computation runs, are coalesced into one computation with the
        controls' latest values (a full car's 0.3 s never queues up behind a dragged
        slider); the spinner shows where the last computation took more than :data:`SLOW`
        s (the vehicles; the quarter car's figures come faster than a spinner would show).
        Elsewhere (a notebook) it is :meth:`update`, at once."""
        doc = self.pn.state.curdoc
        if doc is None or doc.session_context is None:
            self.update()
            return
        if self._scheduled:
            return
        self._scheduled = True
        if self._took > SLOW:
            self.busy.value = True
        doc.add_timeout_callback(self._tick, int(1e3 * SETTLE))

    def _tick(self):
        self._scheduled = False
        start = time.perf_counter()
        self.update()
        self._took = time.perf_counter() - start
        if not self._scheduled:  # no move came in during the computation
            self.busy.value = False

    def _inputs(self) -> tuple:
        return self.base, self.values(), self.road.value, float(self.speed.value)

    @staticmethod
    def _compute(base, values, road, speed) -> tuple:
        """``(model, figures, None)``, or ``(None, None, message)`` for a refused value."""
        try:
            model = base.replace(**values)
            return model, {**live_figures(model, road, speed=speed), "at": (road, speed)}, None
        except RegensusInputError as exc:
            return None, None, str(exc)
        except Exception as exc:  # a bug of ours: one line in the page, the server goes on
            return None, None, f"unexpected error ({type(exc).__name__}): {exc}"

    def update(self):
        """Recompute and redraw now; a refused value shows its message and keeps the last
        figures."""
        self._show(*self._compute(*self._inputs()))

    def _show(self, model, out, message):
        if message is not None:
            self.error.object = message
            self.error.visible = True
            return
        self.model = model
        self.error.visible = False
        self.last = out
        self.source.data = {"f": out["frequency"], **{k: out[k] for k, _, _ in PANELS}}
        names = list(out["road"]["power"])
        self.bars.x_range.factors = names
        self.split.data = {"element": names, "power": [out["road"]["power"][k] for k in names]}
        r = out["road"]
        self.numbers.object = (
            f"**{out['at'][0]} road at {out['at'][1]:g} m/s**\n\n"
            f"harvested power p_load = <span class='p-load'>{r['p_load']:.12g}</span> W\n\n"
            f"eta = {r['eta']:.6g}\n\n"
            f"comfort body_acc_wk_rms = {r['body_acc_wk_rms']:.6g} m/s^2\n\n"
            f"tire load RMS = {r['tire_load_rms']:.6g} N")

    # --- the exports -------------------------------------------------------------------------
    def _toml(self):
        from ..model.catalogue import vehicle_file_text

        return io.BytesIO(vehicle_file_text(self.model).encode("utf-8"))

    def _figure(self, fmt: str):
        from ..output.plots import save_bytes
        from ..response.harmonic import harmonic

        fig = harmonic(self.model, FREQUENCY, speed=float(self.speed.value)).plot()
        return io.BytesIO(save_bytes(fig, fmt=fmt))
