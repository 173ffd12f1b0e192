"""Labelled results: every result type as an xarray Dataset and a tidy pandas frame, with
units; NetCDF and Parquet round trips; pandas.read_csv on the CSV regensus writes; plotting
that leaves the user's matplotlib state alone; the input formats' examples."""

import json

import matplotlib
import numpy as np
import pandas as pd
import pytest
import xarray as xr

import regensus
from regensus import Protocol, Supercap
from regensus.response.measured import load_measured
from regensus.roads.iso8608 import realise
from regensus.roads.profiles import realise_profile

P = regensus.preset("paper")
F = np.array([1.0, 2.0, 5.0, 10.0])
EXAMPLES = __import__("pathlib").Path(__file__).resolve().parents[1] / "examples"


def _small_protocol():
    return Protocol(frequencies=(1.0, 5.0), dampers=(200.0, 1000.0), duration=1.0)


def _some_measurements():
    """Six rows of the example's measurements (two frequencies, three dampers)."""
    import dataclasses

    m = load_measured(EXAMPLES / "synthetic_bench_measurements.csv")
    return dataclasses.replace(m, rows=[r for r in m.rows if r["frequency"] in (1.0, 5.0)])


def _sampled():
    from regensus.roads.signals import check_signal

    t = np.arange(0, 1.0, 1e-3)
    return check_signal(t, 0.01 * np.sin(2 * np.pi * 2.0 * t))


#: name -> builder: one result of every kind, on the quarter car and on the vehicles
BUILDERS = {
    "harmonic": lambda: regensus.harmonic(P, F),
    "sweep": lambda: regensus.sweep(P, F, c_s=[400.0, 1000.0]),
    "harmonic_half": lambda: regensus.harmonic(regensus.model("half").replace(
        c_s_front=np.array([800.0, 1600.0])[:, None]), F, speed=20.0),
    "random_road": lambda: regensus.random_road(
        P.replace(c_s=np.array([500.0, 1000.0])), "C", speed=np.array([10.0, 20.0]),
        lines=2000),
    "random_road_full": lambda: regensus.random_road("full", "C", speed=20.0, lines=2000),
    "route": lambda: regensus.route(P, EXAMPLES / "route.toml"),
    "route_half": lambda: regensus.route("half", regensus.load_route(
        EXAMPLES / "route.toml")[:2]),
    "oat": lambda: regensus.one_at_a_time(P, F),
    "local": lambda: regensus.elasticities(P, F),
    "sobol": lambda: regensus.sobol(P, F[:2], samples=32, seed=3),
    "optimum": lambda: regensus.optimize(P, 1.0, method="exact"),
    "schedule": lambda: regensus.schedule(P, F),
    "pareto": lambda: regensus.pareto_front(P, 1.0, points=201),
    "simulation": lambda: regensus.simulate(P, "sine:1:0.015:2,sine:5:0.005:1"),
    "simulation_half": lambda: regensus.simulate("half", _sampled(), speed=10.0),
    "simulation_lines": lambda: regensus.simulate(
        "half", realise("C", 15.0, 2.0, 400.0, seed=1)),
    "simulation_supercap": lambda: regensus.simulate(P, _sampled(),
                                                     load=Supercap(capacitance=0.5)),
    "bench": lambda: regensus.bench(P, _small_protocol()),
    "comparison": lambda: regensus.compare(P, _some_measurements(), protocol=_small_protocol()),
    "tire_fit": lambda: regensus.fit_tire_damping(F, regensus.tire_damping(F)),
    "profile": lambda: realise_profile("C", 100.0, 0.05, seed=1, tracks=2),
    "classification": lambda: regensus.classify(realise_profile("C", 500.0, 0.1)),
    "trip": lambda: regensus.drive("half", realise_profile("C", 40.0, 0.05, seed=2),
                                   speed=10.0),
}


@pytest.fixture(scope="module")
def results():
    return {}


def _result(results, name):
    if name not in results:
        results[name] = BUILDERS[name]()
    return results[name]


def _expected(name, r):
    """(variable of the dataset, selection, the array of the result it must equal)."""
    simple = {"harmonic": "eta", "sweep": "p_out", "harmonic_half": "eta",
              "random_road": "p_out", "pareto": "eta", "tire_fit": "beta", "profile": "z",
              "classification": "psd"}
    if name in simple:
        return simple[name], {}, getattr(r, simple[name])
    if name == "random_road_full":
        return "tire_load_rms_by_tire", {"tire": "tire_rl"}, r.tire_load_rms_of("tire_rl")
    if name in ("route", "route_half"):
        return "energy_motor_wh", {}, [s["energy_motor_wh"] for s in r["segments"]]
    if name == "oat":
        return "eta_vs_c_s", {}, r.eta["c_s"]
    if name == "local":
        return "elasticity_eta", {"parameter": "c_s"}, r.elasticity["eta"]["c_s"]
    if name == "sobol":
        return "ST_eta", {}, r.ST["eta"]
    if name == "optimum":
        return "x_opt", {}, r.x_opt
    if name == "schedule":
        return "x_opt", {}, r.x_opt
    if name in ("simulation", "simulation_half", "simulation_lines"):
        return "body_acc", {}, r.body_acc
    if name == "simulation_supercap":
        return "cap_voltage", {}, r.cap_voltage
    if name == "bench":
        return "body_acc_rms", {}, r.array("body_acc_rms")[2]
    if name == "comparison":
        return "body_acc_rms_sim", {}, [row["body_acc_rms_sim"] for row in r["rows"]]
    if name == "trip":
        return "motor_power", {}, r.motor_power()
    raise KeyError(name)


@pytest.mark.parametrize("name", list(BUILDERS))
def test_to_xarray_values_and_units(results, name):
    r = _result(results, name)
    ds = r.to_xarray()
    assert isinstance(ds, xr.Dataset) and ds.data_vars
    for v in list(ds.data_vars) + [c for c in ds.coords if ds[c].dtype.kind in "fiub"]:
        assert "units" in ds[v].attrs, f"{name}: {v} has no units"
    var, sel, expected = _expected(name, r)
    got = ds[var].sel(sel).values if sel else ds[var].values
    np.testing.assert_array_equal(got, np.asarray(expected))  # the same numbers, not a copy
    # the attrs are plain, so the dataset can be saved
    for k, v in ds.attrs.items():
        assert isinstance(v, (str, int, float, np.integer, np.floating)), (name, k)


@pytest.mark.parametrize("name", list(BUILDERS))
def test_datasets_equal_the_public_constructors(results, name, monkeypatch):
    """``io.labelled.dataset`` builds through xarray's internal ``_construct_direct``: every
    result's dataset is identical to the one ``xarray.Dataset(...)`` builds, with the same
    order of variables, the same indexes and a working selection and arithmetic."""
    from regensus.io import labelled

    r = _result(results, name)
    direct = r.to_xarray()
    monkeypatch.setattr(labelled, "_DIRECT", False)
    public = r.to_xarray()
    assert direct.identical(public)
    assert list(direct.variables) == list(public.variables)
    assert list(direct.data_vars) == list(public.data_vars)
    assert dict(direct.sizes) == dict(public.sizes)
    assert set(direct.xindexes) == set(public.xindexes)
    for k in public.xindexes:
        assert direct.xindexes[k].equals(public.xindexes[k])
    xr.testing.assert_identical(direct.copy(deep=True), public)
    v = next(iter(public.data_vars))
    xr.testing.assert_identical(direct[v] * 2, public[v] * 2)
    xr.testing.assert_identical(direct.isel({d: 0 for d in public.dims}),
                                public.isel({d: 0 for d in public.dims}))


def test_a_dataset_does_not_write_into_its_result(results):
    """A result's own arrays go into its dataset as read-only views: writing into the dataset
    raises, and the result keeps its numbers."""
    r = _result(results, "sweep")
    ds = r.to_xarray()
    before = np.array(r.eta, copy=True)
    with pytest.raises(ValueError, match="read-only"):
        ds["eta"].values[0, 0] = -1.0
    np.testing.assert_array_equal(r.eta, before)


def test_text_axes_are_indexes_and_equal_across_results(results):
    """The text axes (element, DOF, tire, ...) are built once per set of labels and shared:
    each dataset can still select by label, and two results of one model give equal axes."""
    r = _result(results, "sweep")
    a, b = r.to_xarray(), r.to_xarray()
    for axis in ("element", "dof", "tire", "suspension", "wheel"):
        assert axis in a.indexes and a.indexes[axis].equals(b.indexes[axis])
        assert a[axis].dtype == b[axis].dtype and a[axis].dtype.kind == "U"
    motor = a["power"].sel(element="motor").values
    np.testing.assert_array_equal(motor, np.broadcast_to(r.power["motor"], motor.shape))


@pytest.mark.parametrize("name", list(BUILDERS))
def test_to_dataframe_is_tidy_with_units(results, name):
    r = _result(results, name)
    frame = r.to_dataframe()
    assert isinstance(frame, pd.DataFrame) and len(frame) > 0
    units = frame.attrs.get("units")
    assert units and set(units) >= {c for c in frame.columns if c not in ("parameter", "unit")}
    assert not frame.columns.duplicated().any()


@pytest.mark.parametrize("name", list(BUILDERS))
def test_repr_is_short_and_html_exists(results, name):
    r = _result(results, name)
    text = repr(r)
    assert text.startswith(f"<{type(r).__name__}") and len(text) < 400 and "\n" not in text
    assert "<table>" in r._repr_html_()


@pytest.mark.parametrize("name", sorted(BUILDERS))
def test_every_output_name_has_the_glossarys_unit(results, name):
    """One glossary: a name of :data:`regensus.io.glossary.OUTPUTS` carries its unit in every
    result's ``to_dict`` units map and dataset, whatever the analysis."""
    from regensus.io.glossary import OUTPUTS

    r = _result(results, name)
    fixed = {k: u for k, (u, _) in OUTPUTS.items() if "(" not in u}  # not per coordinate
    found = []

    def walk(d):
        if isinstance(d, dict):
            units = d.get("units")
            if isinstance(units, dict):
                found.extend((k, u) for k, u in units.items() if k in fixed)
            for v in d.values():
                walk(v)
        elif isinstance(d, list) and d:
            walk(d[0])

    d = r.to_dict()  # every result has one
    assert json.loads(json.dumps(d, allow_nan=True)) is not None
    walk(d)
    ds = r.to_xarray()
    found += [(k, v.attrs["units"]) for k, v in {**ds.data_vars, **ds.coords}.items()
              if k in fixed and "units" in v.attrs]
    assert [(k, u) for k, u in found if u != fixed[k]] == []
    # and the glossary's words, but where a result says more of its own, with the reason
    words = {k: v.attrs["long_name"] for k, v in {**ds.data_vars, **ds.coords}.items()
             if k in OUTPUTS and "long_name" in v.attrs}
    assert {k: w for k, w in words.items() if w != OUTPUTS[k][1]
            and (k, w) not in OWN_WORDS} == {}


#: a glossary name whose variable says what its glossary words do not, and why
OWN_WORDS = {
    ("power", "instantaneous power of the element"): "a history: the glossary's is the mean",
    ("frequency", "excitation frequency (or band)"): "Sobol's axis has the band's row too",
}


def test_a_table_of_units_takes_the_glossarys_and_the_parameters():
    """``unit_table(*names, **own)``: a result's table of units names the glossary's outputs and
    the parameters and writes only the units of its own columns, so that a quantity's unit
    has one home; writing a known name's unit again is refused where the table is built."""
    from regensus.model.fields import unit_table

    assert unit_table("eta", "c_s", "f_min", index="") == {"eta": "1", "c_s": "N·s/m",
                                                      "f_min": "Hz", "index": ""}
    for bad in (lambda: unit_table(eta="1"), lambda: unit_table(R_L="Ω"),
                lambda: unit_table("not_a_quantity")):
        with pytest.raises(ValueError, match="unit_table:"):
            bad()


def test_sweep_frame_rows_are_the_grid(results):
    r = _result(results, "sweep")
    frame = r.to_dataframe()
    assert len(frame) == F.size * 2
    row = frame[(frame["frequency"] == 5.0) & (frame["c_s"] == 400.0)].iloc[0]
    ref = regensus.harmonic(P.replace(c_s=400.0), 5.0)
    assert row["eta"] == ref.eta and row["amplitude"] == 0.015


def test_netcdf_and_parquet_round_trips(tmp_path, run_cli):
    nc, pq = tmp_path / "g.nc", tmp_path / "g.parquet"
    for out in (nc, pq):
        status, _, err = run_cli("sweep", "--frequency", "1:10:4", "--cs", "400,1000",
                                 "--vary", "k_s=12000,16000", "--out", out)
        assert status == 0, err
    ref = regensus.sweep(P, np.linspace(1, 10, 4), c_s=[400.0, 1000.0],
                         k_s=[12000.0, 16000.0])
    with xr.open_dataset(nc) as ds:
        assert ds["eta"].dims == ("frequency", "c_s", "k_s")
        np.testing.assert_array_equal(ds["eta"].values, ref.eta)
        assert ds["p_out"].attrs["units"] == "W" and ds["c_s"].attrs["units"] == "N·s/m"
        assert ds["lift_off"].dtype == bool
    frame = pd.read_parquet(pq)
    np.testing.assert_array_equal(frame["eta"].to_numpy(), ref.eta.ravel())
    assert frame.attrs["units"]["tire_load_rms"] == "N"


def test_vehicle_sweep_to_netcdf_and_parquet(tmp_path, run_cli):
    nc, pq = tmp_path / "h.nc", tmp_path / "h.parquet"
    for out in (nc, pq):
        status, _, err = run_cli("sweep", "--model", "half", "--frequency", "1:5:3",
                                 "--speed", "20", "--vary", "c_s_front=1000,2000", "--out", out)
        assert status == 0, err
    ref = regensus.harmonic(regensus.model("half", c_s_front=np.array([1000.0, 2000.0])),
                            np.linspace(1, 5, 3)[:, None], speed=20.0)
    with xr.open_dataset(nc) as ds:
        assert ds["eta"].dims == ("frequency", "c_s_front")
        # the file holds the computed float64 values (NetCDF is lossless): rounding 0; the sweep's
        # chunked evaluation differs from one call by <= a few eps; 1e-12 leaves >= 1e3x
        np.testing.assert_allclose(ds["eta"].values, ref.eta, rtol=1e-12)
        assert ds["power"].sel(element="motor_rear").attrs["units"] == "W"
    frame = pd.read_parquet(pq)
    assert len(frame) == 6 and "power[motor_front]" in frame.columns


def test_labelled_sweep_has_its_own_budget(run_cli, tmp_path):
    status, _, err = run_cli("sweep", "--frequency", "1:10:2000", "--cs", "100:3000:1000",
                             "--out", tmp_path / "big.nc")
    assert status == 2 and "NetCDF or Parquet" in err and not (tmp_path / "big.nc").exists()


@pytest.mark.slow
def test_every_csv_regensus_writes_reads_with_plain_pandas(tmp_path, run_cli):
    """The outputs of the commands that write CSV (reproduce's: tests/test_reproduce.py)."""
    runs = [
        ("sweep", "--frequency", "1:10:3", "--cs", "400,1000", "--out", tmp_path / "s.csv"),
        ("sweep", "--model", "half", "--frequency", "1,2", "--speed", "20", "--out",
         tmp_path / "h.csv"),
        ("simulate", "--road", "sine:1:0.01:2", "--out", tmp_path / "sim"),
        ("simulate", "--model", "half", "--road-class", "C", "--speed", "20", "--duration",
         "2", "--out", tmp_path / "simh"),
        ("route", str(EXAMPLES / "route.toml"), "--out", tmp_path / "route"),
        ("optimize", "--schedule", "1:10:4", "--out", tmp_path / "opt"),
        ("bench", "--protocol", str(EXAMPLES / "protocol.toml"), "--dampers", "400",
         "--duration", "1", "--out", tmp_path / "b", "--synthetic", tmp_path / "syn.csv"),
    ]
    for args in runs:
        status, _, err = run_cli(*args)
        assert status == 0, (args, err)
    csvs = sorted(tmp_path.rglob("*.csv"))
    assert len(csvs) >= 8
    for path in csvs:
        frame = pd.read_csv(path)
        assert len(frame.columns) > 1 and len(frame) > 0, path
        assert not any(str(c).startswith("#") for c in frame.columns), path
        meta = json.loads(path.with_name(path.name + ".json").read_text())
        assert meta["columns"] == list(frame.columns)
        assert "regensus_version" in meta and "units" in meta
    assert json.loads((tmp_path / "syn.csv.json").read_text())["synthetic"] is True


def test_json_output_has_a_units_map(run_cli):
    status, out, _ = run_cli("harmonic", "--frequency", "2", "--json")
    assert status == 0
    doc = json.loads(out)
    assert doc["units"]["p_out"] == "W" and doc["units"]["eta"] == "1"
    status, out, _ = run_cli("random-road", "--road-class", "C", "--speed", "20", "--json")
    assert json.loads(out)["units"]["body_acc_wk_rms"] == "m/s^2"


# --- plotting etiquette ------------------------------------------------------------------------
def test_plots_leave_the_users_backend_and_pyplot_alone(results):
    import matplotlib.pyplot as plt

    from regensus.output import plots

    before = matplotlib.get_backend()
    matplotlib.use("svg")  # the user's choice
    try:
        open_before = plt.get_fignums()
        figures = [
            plots.tire_damping_figure(F, regensus.tire_damping(F)),
            plots.oat_figure(_result(results, "oat")),
            plots.elasticity_heatmap(_result(results, "local")),
            plots.sobol_figure(_result(results, "sobol")),
            plots.schedule_figure(_result(results, "schedule")),
            plots.pareto_figure(_result(results, "pareto")),
            plots.fig5_figure(_result(results, "simulation")),
            plots.fig7_figure(_result(results, "bench")),
            plots.fig8_figure(_result(results, "bench").fig8_rows()),
            plots.power_vs_speed_figure(np.array([36.0, 72.0]), np.ones((2, 2)), "CD"),
            plots.random_road_cs_figure(np.array([400.0, 1000.0]), np.array([0.3, 0.2]),
                                        np.ones((1, 2)), "C", 72.0),
            plots.harmonic_figure(_result(results, "sweep")),
            plots.fig4_figure([dict(c_s=np.array([400.0, 1000.0]), eta=np.array([0.5, 0.3]),
                                    metric=np.array([1.0, 2.0]), metric_label="a")]),
        ]
        assert all(isinstance(f, matplotlib.figure.Figure) for f in figures)
        assert matplotlib.get_backend() == "svg"
        assert plt.get_fignums() == open_before  # nothing left in pyplot's global state
    finally:
        matplotlib.use(before)


def test_plot_into_the_users_axes(results):
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.subplots()
    assert _result(results, "pareto").plot(ax=ax) is fig
    fig2 = Figure()
    axes = fig2.subplots(1, 2)
    assert _result(results, "sweep").plot(ax=axes) is fig2
    assert len(axes[0].lines) == 2  # one line per c_s
    with pytest.raises(regensus.RegensusInputError, match="give 3 Axes"):
        _result(results, "simulation").plot(ax=ax)


@pytest.mark.parametrize("name", ["harmonic", "harmonic_half", "route", "route_half", "oat",
                                  "local", "sobol", "optimum", "schedule", "pareto", "simulation",
                                  "simulation_half", "bench", "comparison", "tire_fit",
                                  "profile", "classification", "trip"])
def test_results_plot_themselves(results, name):
    fig = _result(results, name).plot()
    assert isinstance(fig, matplotlib.figure.Figure) and fig.axes


def test_a_rig_comparison_plots_each_channel_against_the_model(tmp_path, run_cli):
    """A resistive rig's comparison draws one panel per channel measured, each point at its
    measured and modelled value; ``compare --out`` writes it beside the table."""
    c = regensus.compare("quarter", EXAMPLES / "synthetic_identification.csv")
    fig = c.plot()
    assert [a.get_title() for a in fig.axes] == c["channels"]
    line = fig.axes[0].lines[0]
    x, y = line.get_data()
    rows = [r for r in c["rows"] if r[c["channels"][0]] is not None]
    np.testing.assert_array_equal(y, [r[c["channels"][0]] for r in rows])
    np.testing.assert_array_equal(x, [r[c["channels"][0] + "_sim"] for r in rows])
    status, _, err = run_cli("compare", "--measured", EXAMPLES / "synthetic_identification.csv",
                             "--out", tmp_path / "c")
    assert status == 0, err
    assert (tmp_path / "c" / "comparison.png").is_file()


def test_an_optimums_design_curve_holds_it(results):
    """Fig. 4's curve is the objective's metrics along the variable: at the exact optimum the
    curve's eta is the optimum's own (the same closed form at the same c_s; the curve's
    points straddle it, so linear interpolation errs by at most h^2 |eta''| / 8, 2.5e-7 of
    eta here with h = 1.5 N·s/m; 1e-5 leaves a margin of 40)."""
    r = _result(results, "optimum")
    curve = r.design_curve(points=2001)
    assert curve["variable"] == "c_s" and curve["metric"] == "body_acc_rms"
    x = curve["c_s"]
    assert (x[0], x[-1]) == tuple(r.bounds["c_s"])
    np.testing.assert_allclose(np.interp(r.x_exact[0], x, curve["eta"]), r.eta, rtol=1e-5)
    hand = __import__("dataclasses").replace(r)  # a copy without the objective
    with pytest.raises(regensus.RegensusInputError, match="holds no objective"):
        hand.design_curve()


# --- formats -----------------------------------------------------------------------------------
def test_every_format_example_reads(run_cli, tmp_path):
    from regensus.output.formats import FORMATS, check_example, read

    for name, fmt in FORMATS.items():
        assert check_example(name) is not None
        status, out, _ = run_cli("formats", name)
        assert status == 0 and fmt.title in out
        status, out, _ = run_cli("formats", name, "--example")
        path = tmp_path / f"{name}{fmt.suffix}"
        path.write_text(out)
        assert read(name, path) is not None
    for shipped in ("tire.csv", "ranges.toml", "protocol.toml", "road.csv", "route.toml"):
        assert (EXAMPLES / shipped).is_file()
    assert read("ranges", EXAMPLES / "ranges.toml")["c_s"] == (300.0, 1500.0)
    assert read("protocol", EXAMPLES / "protocol.toml").duration == 4.0
