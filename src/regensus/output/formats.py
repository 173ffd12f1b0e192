"""The input file formats regensus reads: what each holds, and a minimal valid example.

One home for the formats' documentation: ``regensus formats`` prints it, the docs site
includes it, and the tests read every example back through the reader that the commands use
(:func:`check_example`), so that the text cannot drift from the code.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Format:
    """One input file format."""

    name: str  #: short name, as given to ``regensus formats NAME``
    title: str  #: what the file is
    suffix: str  #: file extension of the example, e.g. ``.toml``
    used_by: str  #: the commands (and options) that read it
    description: str  #: the keys or columns, their units and rules
    example: str  #: a minimal valid file
    shipped: str = ""  #: a fuller example under ``examples/``, if any

    def text(self) -> str:
        """The format's documentation with its example, as ``regensus formats NAME`` prints."""
        lines = [f"{self.name}: {self.title}", f"read by: {self.used_by}", "",
                 self.description.strip(), "", f"minimal example ({self.suffix}):", ""]
        lines += [f"    {line}" if line else "" for line in self.example.strip("\n").split("\n")]
        if self.shipped:
            lines += ["", f"a fuller example ships as {self.shipped}"]
        return "\n".join(lines)


FORMATS = {f.name: f for f in (
    Format(
        name="params", title="your vehicle: a vehicle file of any model (TOML)", suffix=".toml",
        used_by="every command's --params FILE.toml; regensus model show|save|diff",
        description="""
model = "NAME" (quarter, quarter_seat, half, half_seat, full; default quarter), preset =
"NAME" (regensus model list; default the model's own, for the quarter car the paper's Table
1), optional name and source (text), and a [parameters] table of the values that differ from
the preset, in SI units (regensus model show NAME lists them with units and allowed ranges).
A value may be a number or {value = ..., source = "..."}, the source then shown by model
show. On a vehicle a corner parameter's base name sets every corner (c_s = 1500), "c_s.front"
or "c_s.rear" an axle's. For the quarter car the flat form (every key at the top level, or
preset = "paper" plus the keys that differ) is read too. Unknown keys, text or booleans where
a number belongs, NaN and values outside the physical range are errors naming the key and
its unit. regensus model save NAME FILE.toml writes one.""",
        example="""
model = "half"
preset = "half_midsize"
name = "my hatchback"

[parameters]
m_s = 1150.0
c_s = {value = 1800.0, source = "damper data sheet, 0.5 m/s"}
"k_s.rear" = 21000.0
""", shipped="regensus model save NAME FILE.toml"),
    Format(
        name="route", title="a route of ISO 8608 random-road segments (TOML)", suffix=".toml",
        used_by="regensus route FILE.toml [--model NAME]",
        description="""
A list of [[segment]] tables (at most 10 000) and an optional top-level name. Each segment has
the road: class = "A".."H" or gd0 = G_d(n0) [m^3] (optional waviness w [1], default 2); the
speed: speed [m/s] or speed_kmh [km/h]; the length: duration_s [s], duration_h [h],
distance_m [m] or distance_km [km]; optionally name and c_s [N·s/m] (the quarter car's
damper on that segment). A segment on a measured road gives profile = "FILE.csv|FILE.crg"
(relative to the route file) and the speed instead of the road and the length: it is driven
in the time domain (regensus drive), its length the profile's.""",
        example="""
[[segment]]
name = "city"
class = "C"
speed_kmh = 40
duration_s = 900
""", shipped="examples/route.toml"),
    Format(
        name="protocol", title="a sine bench-test protocol (TOML)", suffix=".toml",
        used_by="regensus bench --protocol FILE.toml",
        description="""
All keys optional (defaults: the paper's Sec. 5 protocol): frequencies [Hz] (list, no
repeats), dampers [N·s/m] (list), low_amplitude_up_to [Hz] (the highest frequency run at
amplitude_low), amplitude_low [m], amplitude_high [m], duration [s] per point, window [1] (the
share at the end of each point over which RMS values are taken), coil_inductance [H] (0: none);
and a [supercap] table: capacitance [F] (> 0), esr [Ω], v0 [V], diode_drop [V] per diode,
leakage [Ω] (a parallel resistance; omit for none) and v_max [V] (a shunt's limit; omit for
none).""",
        example="""
frequencies = [1.0, 2.0, 5.0]
dampers = [200.0, 1000.0]
duration = 4.0

[supercap]
capacitance = 1.0
esr = 0.05
""", shipped="examples/protocol.toml"),
    Format(
        name="ranges", title="parameter ranges of a Sobol study (TOML)", suffix=".toml",
        used_by="regensus sensitivity --method sobol --ranges FILE.toml [--model NAME]",
        description="""
A [ranges] table of name = [low, high] in the parameter's SI unit, low < high, both inside the
parameter's physical range. Names are the quarter car's parameters (m_s, c_s, ...) or, with
--model, the model's (c_s_front, k_t_rl, ...: regensus model show NAME).""",
        example="""
[ranges]
c_s = [300.0, 1500.0]
k_s = [12000.0, 20000.0]
""", shipped="examples/ranges.toml"),
    Format(
        name="measured", title="measured bench results (CSV)", suffix=".csv",
        used_by="regensus compare --measured FILE.csv; regensus reproduce --measured FILE.csv",
        description="""
A results table: one header row, then one row per bench point, comma-separated, lines
starting with # ignored. Columns frequency_hz [Hz] and c_s [N·s/m] are required;
amplitude_m [m] (default: the protocol's amplitude at that frequency), body_acc_rms [m/s^2],
tire_load_rms [N] and cap_voltage_rms [V] are optional (at least one of the three). Or a raw
time series of one point: columns time_s [s] and any of body_acc, tire_load, cap_voltage, with
comment lines # frequency_hz = F, # amplitude_m = Z and # c_s = C; RMS values are taken over
the last half. An optional text column source says where each row comes from (regensus
writes SYNTHETIC there for the synthetic data of bench --synthetic).

regensus identify reads the results table with more columns, as harmonic steady-state values
at each point: frequency_hz and amplitude_m required, c_s [N·s/m] and R_L [Ω] per row
optional (else the model's), and any of body_acc_rms [m/s^2], tire_load_rms [N], stroke_rms
[m], current_rms [A], voltage_rms [V] across the load and power_mean [W] to it (not
cap_voltage_rms, which the harmonic model cannot predict). Repeated points are allowed: they
estimate each channel's noise. It also reads raw time series of one point each: time_s and
any of body_acc, tire_load, stroke, current, voltage, power (a vehicle's at an element:
tire_load.tire_front), with # frequency_hz, # amplitude_m (and # c_s, # R_L) comment lines;
the RMS values (the power's mean) are taken over the last half. Several files are one set.""",
        example="""
frequency_hz,amplitude_m,c_s,body_acc_rms,tire_load_rms,cap_voltage_rms
1.0,0.015,400.0,0.98,263.0,2.1
2.0,0.015,400.0,1.42,350.0,3.0
""", shipped="examples/synthetic_bench_measurements.csv and, for identify, "
               "examples/synthetic_identification.csv (synthetic)"),
    Format(
        name="road", title="a sampled road profile in time (CSV)", suffix=".csv",
        used_by="regensus simulate --road-file FILE.csv [--model NAME --speed V]",
        description="""
One header row with the columns time_s [s] and z_g_m [m] (the road height under the front
wheel), then the samples: times uniform and increasing from 0, at least 20 samples per period
of the fastest content; lines starting with # are ignored.""",
        example="""
time_s,z_g_m
0.00,0.000
0.01,0.001
0.02,0.002
0.03,0.003
""", shipped="examples/road.csv (synthetic)"),
    Format(
        name="profile", title="a measured road profile along the distance (CSV)",
        suffix=".csv",
        used_by="regensus drive --road FILE.csv; regensus road classify FILE.csv",
        description="""
One header row with the columns distance_m [m] and z_m [m] (one track), or distance_m,
z_left_m and z_right_m [m] (the left and right wheel tracks, --track-width apart), then the
samples; lines starting with # are ignored. Distances must increase strictly; unevenly
spaced ones are resampled linearly onto the median spacing, with a warning. Heights are in
metres about a reference (a linear trend, a grade, is allowed). An OpenCRG file (.crg, any of
the KRBI, KDBI, LRFI and LDFI data formats) is read instead through pycrg, sampled along each
wheel path with the file's modifiers applied.""",
        example="""
distance_m,z_m
0.00,0.0000
0.05,0.0004
0.10,0.0009
0.15,0.0011
0.20,0.0010
""", shipped="examples/synthetic_profile.csv and examples/synthetic_class_c.crg (synthetic)"),
    Format(
        name="speed-trace", title="a speed trace of a drive (CSV)", suffix=".csv",
        used_by="regensus drive --speed-trace FILE.csv, regensus optimize --road FILE "
                "--speed-trace FILE.csv",
        description="""
One header row with the columns time_s [s] and speed_mps [m/s], then the samples: times
strictly increasing, speeds >= 0 (not all 0); lines starting with # are ignored. The vehicle
starts at the beginning of the road; the drive ends when the trace ends or the front wheels
reach the end of the road.""",
        example="""
time_s,speed_mps
0.0,5.0
10.0,15.0
20.0,15.0
""", shipped="examples/speed_trace.csv"),
    Format(
        name="damper", title="a damper's force-velocity table (CSV)", suffix=".csv",
        used_by="regensus simulate|drive --damper-table FILE.csv; a vehicle file's "
                "damper_table = \"FILE.csv\" (per corner: damper_table_fl, ...)",
        description="""
One header row with the columns velocity_mps [m/s] and force_n [N], then the points: the stroke
velocity with extension (rebound) positive, and the damper's force resisting it (so of the
velocity's sign). Velocities increase strictly and include 0, where the force is 0; the force
never falls as the velocity rises (a passive damper); at most 200 points. The curve is linear
between the points and beyond the ends (the end segments' slopes), and replaces c_s (and
c_s_rebound, v_knee, knee_slope) in the time domain; the linear analyses keep c_s. Lines
starting with # are ignored.""",
        example="""
velocity_mps,force_n
-1.0,-1500
-0.1,-300
0.0,0
0.1,700
1.0,2600
"""),
    Format(
        name="explore", title="a design-space exploration spec (TOML)", suffix=".toml",
        used_by="regensus explore SPEC.toml --out STORE.zarr",
        description="""
Tables: [model] name (quarter, quarter_seat, half, full), optional preset and a [model.set]
table of changes (SI units); [space] one design parameter per key, a range [low, high] or a
list {values = [...]} in the parameter's SI unit; [sampling] method (grid: every range at
samples levels, times every list; lhs: samples points of a seeded Latin hypercube; sobol: N =
samples, a power of two, gives N (D + 2) points of Saltelli's scheme on a seeded Sobol
sequence, so that explore summarise gives Sobol indices), seed; [analysis] kind and its
settings, named as the verb's options and with the verb's defaults: harmonic (frequency [Hz]
list, required; amplitude [m]; speed [m/s] for half and full cars), random_road (road_class or
gd0 [m^3]; speed [m/s], required; lines; coherence), timedomain (road, required: sine segments
"sine:F:Z:T,..." or a road file FILE.csv (time_s, z_g_m); load resistor (each motor on its
R_L, the default) or supercap, with a supercap table; inductance [H]; dt [s]; ct_at; speed
[m/s] for half and full cars; the supercapacitor on a road file only for them; the figures
over the whole run), bench (any model's rig: protocol file; speed [m/s] to drive a vehicle's
wheels as a sine road), trip (profile file; speed [m/s], required), control (law, an
[analysis.fixed] table of its held gains, road_class, speed [m/s] (required), duration [s],
seeds (a count or a list), control_rate [Hz], an [analysis.converter] table; the law's gains,
e.g. c_sky [N·s/m], may be [space] keys beside the model's parameters); policy (the tire
law's; default clamp, not the verbs' warn: a design space reaches past the law's band, and a
warning at every point would bury the run) for each; [outputs] keep = [names] (an unknown
name is refused with the list); optional [run] chunk (points per task; a grid's chunks are
whole slabs of its first parameter, so the number is rounded to a multiple of the other
parameters' points). A grid's store has one dimension per parameter, a sampled design's one
point dimension. Paths are relative to the spec file.""",
        example="""
[model]
name = "quarter"

[space]
c_s = [200.0, 3000.0]

[sampling]
method = "lhs"
samples = 16
seed = 1

[analysis]
kind = "harmonic"
frequency = [1.0, 10.0]

[outputs]
keep = ["eta", "body_acc_rms"]
""", shipped="examples/explore_quarter.toml, examples/explore_supercap.toml, "
                "examples/explore_control.toml"),
    Format(
        name="control", title="a control benchmark case: laws, converter, vehicles, roads "
        "and a bump (TOML)", suffix=".toml",
        used_by="regensus control benchmark FILE.toml",
        description="""
laws = a list of control laws (regensus control laws; default passive, skyhook, groundhook,
lqr); gains = gains per law (1-1000, default 6); seeds = road realisations per comparison
(1-1000, default 2); duration = seconds per realisation (default 30); control_rate [Hz]
(default 1000); optional name. [converter]: mode ("semi-active" or "active"), i_max [A],
R_L_min [Ω], efficiency [1, in (0, 1]], power_max [W]. One [[vehicle]] table per vehicle:
model and preset, or params = a vehicle file (relative to the case file), and an optional
[vehicle.set] table of parameter = value [SI]. [roads]: classes (ISO 8608, A-H) and speeds
[m/s]; every vehicle is compared on every class at every speed. An optional [bump]: shape
(round, default), height [m], length [m], at [m], speed [m/s], each law run over it at its
default gains. Unknown keys and values outside their ranges are errors naming the key.""",
        example="""
laws = ["skyhook"]
gains = 2
seeds = 1
duration = 2.0

[converter]
R_L_min = 2.0

[[vehicle]]
model = "quarter"

[roads]
classes = ["C"]
speeds = [20.0]
""", shipped="examples/control_benchmark.toml"),
    Format(
        name="tire", title="measured tire damping against frequency (CSV)", suffix=".csv",
        used_by="regensus tire-fit FILE.csv",
        description="""
One header row with the columns frequency_hz [Hz] (or 'frequency [Hz]') and c_t [N·s/m],
then at least three rows with positive values; lines starting with # are ignored. The fit is
c_t = alpha f^beta in log-log coordinates.""",
        example="""
frequency_hz,c_t
1.0,2283.0
5.0,482.0
10.0,246.5
""", shipped="examples/tire.csv (synthetic)"),
)}


def check_example(name: str):
    """Read the minimal example of format ``name`` through the reader the commands use.

    Parameters
    ----------
    name : str
        A key of :data:`FORMATS`.

    Returns
    -------
    object
        What the reader returns (a ``Params``, a list of route segments, a ``Protocol``, ...).

    Raises
    ------
    regensus.RegensusInputError
        If the example does not read: the documentation and the code disagree.
    """
    fmt = FORMATS[name]
    fd, tmp = tempfile.mkstemp(suffix=fmt.suffix)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(fmt.example.lstrip("\n"))
        return read(name, Path(tmp))
    finally:
        os.unlink(tmp)


def read(name: str, path: str | os.PathLike):
    """Read ``path`` as a file of format ``name``, with the reader the commands use.

    Parameters
    ----------
    name : str
        A key of :data:`FORMATS`.
    path : str or path-like

    Returns
    -------
    object
        What the format's reader returns.
    """
    if name == "params":
        from ..model.catalogue import load_model as load

        return load(path)
    if name == "route":
        from ..response.route import load_route

        return load_route(path)
    if name == "protocol":
        from ..response.protocol import load_protocol

        return load_protocol(path)
    if name == "ranges":
        from ..design.sensitivity import load_ranges

        return load_ranges(path)
    if name == "measured":
        from ..response.measured import load_measured

        return load_measured(path)
    if name == "road":
        from ..roads.signals import load_road_csv

        return load_road_csv(path)
    if name == "tire":
        from ..model.tire import load_tire_data

        return load_tire_data(path)
    if name == "profile":
        from ..roads.profiles import read_road

        return read_road(path)
    if name == "speed-trace":
        from ..response.trip_road import load_speed_trace

        return load_speed_trace(path)
    if name == "damper":
        from ..model.nonlinear import read_damper_table

        return read_damper_table(path)
    if name == "explore":
        from ..design.explore import load_spec

        return load_spec(path)
    if name == "control":
        from ..response.control.benchmark import load_case

        return load_case(path)
    raise KeyError(name)
