"""The bench with nonlinear elements (#21): the rig's rectifier and supercapacitor on the
elements' piecewise-linear laws, against the linear bench it reduces to and an independent
quarter car with the bridge written out.

Error estimates behind the tolerances:

- the bench is integrated by RK45 at the given ``rtol`` (the nonlinear bench point by point,
  the linear one all points as one system); their figures differ as the integration error
  does (measured on the half car: 1e-6 at ``rtol = 1e-7``, 9e-8 at ``1e-9``, 5e-9 at
  ``1e-10``, relative), so at ``1e-10`` the reduction holds to ``1e-7``, a margin of 20;
- the reference (DOP853, ``rtol = 1e-12``, ``atol = 1e-14``, its step at most 1 ms) is good to
  about 1e-10 relative; the bench at ``rtol = 1e-9`` agrees with it to about 1e-7 (measured
  5e-8 to 1e-7 over the figures), so the tolerance 1e-5 has a margin of 100;
- the compiled RK45 is scipy's, step for step: on a smooth system they take the same steps and
  differ by rounding (measured 2e-15 relative), checked at 1e-12;
- the books are integrated with the state, so their residual is RK45's error, about ``rtol``
  of the throughput (measured 4e-10 at ``1e-9``): checked at ``1e-7``.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import regensus
from regensus import RegensusInputError
from regensus.cli import main
from regensus.model.solve import static_wheel_load
from regensus.model.tire import tire_damping
from regensus.response.bench import bench_points, grid
from regensus.response.harvester import window_mean
from regensus.response.protocol import Protocol

pytestmark = pytest.mark.filterwarnings("ignore::regensus.model.tire.ExtrapolationWarning")

FIGURES = ("body_acc_rms", "tire_load_rms", "cap_voltage_rms", "harvested_energy",
           "tire_force_peak")


@pytest.mark.parametrize("name", ["quarter", "half", "full"])
def test_with_nothing_engaged_the_bench_is_the_linear_bench(name):
    proto = Protocol(frequencies=(1.5, 9.0), dampers=(500.0,), duration=1.5)
    f, cs = grid(proto)
    m = regensus.model(name)
    # both at rtol 1e-10, where they differ by their integration error, 5e-9 (module docstring)
    linear = bench_points(m, f, proto.amplitude(f), cs, proto, rtol=1e-10)
    # a stop far beyond the stroke and a rebound coefficient equal to c_s: every law linear
    laws = bench_points(m.replace(stop_gap=0.5, k_stop=1e5, c_s_rebound=500.0), f,
                        proto.amplitude(f), cs, proto, rtol=1e-10)
    assert laws["solver"]["method"].endswith("piecewise-linear laws")
    assert np.all(laws["nonlinear_share"] == 0) and np.all(laws["air_time"] == 0)
    for key in FIGURES:
        a, b = np.asarray(linear[key]), np.asarray(laws[key])
        assert np.max(np.abs(a - b)) < 1e-7 * np.max(np.abs(a)), key
    assert laws["energy_balance"] < 1e-7


def test_the_compiled_integrator_is_scipys_rk45_step_for_step():
    """On a point whose capacitor starts above every EMF (so the bridge never conducts and the
    right-hand side is smooth) the compiled RK45 and ``solve_ivp``'s take the same steps."""
    from regensus.response.bench import check_bench
    from regensus.response.harvester import Supercap
    from regensus.response.nonlinear.bridge import (
        _rhs,
        bench_laws,
        integrate_bridge_laws,
        point_system,
    )

    m = regensus.model("quarter", R_L=1.0, stop_gap=0.5, k_stop=2e5)
    proto = Protocol(frequencies=(11.0,), dampers=(600.0,), duration=1.5,
                     supercap=Supercap(v0=1000.0))
    f, cs = np.array([11.0]), np.array([600.0])
    mech = check_bench(m, f, cs, proto)
    laws = bench_laws(m, f, cs, mech, "linear")
    road = (np.array([0.012]), 2 * np.pi * f, np.zeros(1))
    t = np.linspace(0, 1.5, 601)
    y0, atol, args = point_system(laws, mech, road, proto.supercap, 1e-9)
    x, fb = np.empty(2 * laws.n + 2 * laws.ni + 1), np.empty(laws.n)

    def rhs(tk, y):
        out = np.empty_like(y)
        _rhs(tk, y, 0, *args, x, fb, out)
        return out

    ref = solve_ivp(rhs, (0, 1.5), y0, method="RK45", t_eval=t, rtol=1e-9, atol=atol,
                    max_step=0.25 / 11)
    got = integrate_bridge_laws(laws, mech, road, proto.supercap, 1.5, t, rtol=1e-9,
                                max_step=0.25 / 11)
    assert got["solver"]["nfev"] == ref.nfev
    q = got["q"][0]
    assert np.max(np.abs(q - ref.y[:laws.n].T)) < 1e-12 * np.max(np.abs(q))


def _written_out(m, f: float, Z: float, c_j: float, c_r: float, gap: float, k_stop: float,
                 c_stop: float, proto: Protocol):
    """The quarter car on the rig from its free-body diagram: a unilateral tire, a damped bump
    stop, an asymmetric damper, and the motor's bridge into the capacitor."""
    v = m.values
    ms, mt, ks, kt, ke, kf, Rm = (v[k] for k in ("m_s", "m_t", "k_s", "k_t", "k_e", "k_f",
                                                  "R_m"))
    ct = float(tire_damping(f, v["alpha"], v["beta"], v["f_min"], v["f_max"]))
    F0 = float(static_wheel_load(m, m.tires()[0]))
    cap = proto.supercap
    R, w = Rm + cap.esr, 2 * np.pi * f

    def parts(t, y):
        zs, zt, vs, vt, vc = y
        u, ud = Z * np.sin(w * t), Z * w * np.cos(w * t)
        d, dd = zs - zt, vs - vt  # the stroke, extension positive
        F_s = ks * d + (c_j if dd < 0 else c_r) * dd
        F_stop = k_stop * (d + gap) + c_stop * dd if d < -gap else 0.0
        i = max(0.0, ke * abs(dd) - 2 * cap.diode_drop - vc) / R
        F_m = kf * i * np.sign(dd)
        N = max(0.0, F0 - kt * (zt - u) - ct * (vt - ud))  # the road only pushes
        return F_s + F_stop + F_m, N, i

    def rhs(t, y):
        F, N, i = parts(t, y)
        return [y[2], y[3], -F / ms, (F + N - F0) / mt, i / cap.capacitance]

    T = proto.duration
    t = np.linspace(0, T, int(round(T * max(400, 20 * f))) + 1)
    # the reference's error, about 1e-10 relative, is far below the bench's (module docstring)
    sol = solve_ivp(rhs, (0, T), np.zeros(5), method="DOP853", rtol=1e-12, atol=1e-14,
                    t_eval=t, max_step=1e-3)
    acc = np.array([-parts(tk, y)[0] / ms for tk, y in zip(t, sol.y.T)])
    i = np.array([parts(tk, y)[2] for tk, y in zip(t, sol.y.T)])
    vc = sol.y[4]

    def rms(y):
        return float(np.sqrt(window_mean(t, y[None] ** 2, proto.window))[0])

    return {"body_acc_rms": rms(acc), "cap_voltage_rms": rms(vc + cap.esr * i),
            "harvested_energy": 0.5 * cap.capacitance * vc[-1] ** 2}


def test_lift_off_a_damped_stop_and_an_asymmetric_damper_as_the_written_out_quarter_car():
    f, Z, c_j, c_r, gap, k_stop, c_stop = 11.0, 0.012, 600.0, 1600.0, 0.012, 2e5, 800.0
    m = regensus.model("quarter", R_L=1.0, stop_gap=gap, k_stop=k_stop, c_stop=c_stop,
                       c_s_rebound=c_r)
    proto = Protocol(frequencies=(f,), dampers=(c_j,), duration=1.5)
    # at rtol 1e-9 the bench's error is about 1e-7 (module docstring), the tolerance's 1/100
    b = bench_points(m, f, Z, c_j, proto, rtol=1e-9, tire_contact="unilateral")
    # the case exercises every element: the wheel leaves the rig within the window
    assert b["air_time"][0, 0] > 0 and b["lift_off"][0, 0] and b["nonlinear_share"][0] > 0.1
    ref = _written_out(m, f, Z, c_j, c_r, gap, k_stop, c_stop, proto)
    for key, value in ref.items():
        assert abs(float(np.ravel(b[key])[0]) / value - 1) < 1e-5, key
    assert b["energy_balance"] < 1e-7
    # the linear tire on the same rig pulls the wheel back: an answer that differs by far more
    # than either's error (measured 6e-4 in the comfort figure)
    lin = bench_points(m, f, Z, c_j, proto, rtol=1e-9)
    assert abs(lin["body_acc_rms"][0] / b["body_acc_rms"][0] - 1) > 1e-4


def test_the_cli_bench_reports_the_time_in_the_air_and_refuses_what_it_cannot_run(tmp_path,
                                                                                  capsys):
    args = ["bench", "--model", "half", "--dampers", "400", "--duration", "1", "--set",
            "R_L=1", "--tire-contact", "unilateral", "--set", "stop_gap=0.02", "--set",
            "k_stop=1e5"]
    assert main(args + ["--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert {"air_time", "nonlinear_share", "air_time.tire_front"} <= set(rows[0])
    assert max(r["air_time"] for r in rows) > 0  # the half car lifts near its wheel hop
    out = tmp_path / "b"
    table = tmp_path / "table.csv"
    table.write_text("velocity_mps,force_n\n-1,-1500\n0,0\n1,2600\n")
    car = tmp_path / "car.toml"
    car.write_text('model = "half"\n[parameters]\ndamper_table = "table.csv"\n')
    for extra, fragment in (
            (["--params", str(car)], "a damper table fixes the damper"),
            (["--protocol", str(_protocol(tmp_path))], "no coil inductance yet")):
        assert main(args + extra + ["--out", str(out)]) == 2
        err = capsys.readouterr().err.strip()
        assert fragment in err and len(err.splitlines()) == 1, err
        assert not out.exists()
    with pytest.raises(RegensusInputError, match="a damper table fixes"):
        regensus.bench(regensus.model("quarter", damper_table=str(table)))


def _protocol(tmp_path):
    p = tmp_path / "coil.toml"
    p.write_text("frequencies = [2.0]\ndampers = [400.0]\nduration = 1.0\n"
                 "coil_inductance = 0.002\n")
    return p
