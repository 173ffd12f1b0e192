"""Write the synthetic example inputs of examples/ (seeded: the same files every run).

    .venv/bin/python examples/make_examples.py

Every file it writes is labelled synthetic in its header: none is a measurement.
"""

from pathlib import Path

import numpy as np

import regensus
from regensus.roads.iso8608 import realise

HERE = Path(__file__).parent
SEED = 1


def tire_csv():
    """Tire damping at 12 frequencies: the Table 1 law times 3 % log-normal noise."""
    rng = np.random.default_rng(SEED)
    f = np.array([0.5, 1, 1.5, 2, 3, 4, 5, 6, 8, 10, 12, 15.0])
    c = regensus.tire_damping(f) * np.exp(rng.normal(0.0, 0.03, f.size))
    lines = [f"# SYNTHETIC tire data (regensus examples/make_examples.py, seed {SEED}): the "
             "Table 1 law c_t = 2283 f^-0.9667 times 3 % log-normal noise; not a measurement",
             "frequency_hz,c_t"]
    lines += [f"{fi:g},{ci:.2f}" for fi, ci in zip(f, c)]
    (HERE / "tire.csv").write_text("\n".join(lines) + "\n")


def road_csv():
    """A seeded ISO 8608 class C road at 20 m/s, 8 s sampled at 400 Hz."""
    r = realise("C", speed=20.0, duration=8.0, sample_rate=400.0, seed=SEED)
    z = np.sum(r.amplitude[:, None] * np.sin(2 * np.pi * r.frequency[:, None] * r.t
                                            + r.phase[:, None]), axis=0)
    lines = [f"# SYNTHETIC road (regensus examples/make_examples.py): a seeded ISO 8608 class C "
             f"realisation at 20 m/s, band 0.5-15 Hz, seed {SEED}; not a measurement",
             "time_s,z_g_m"]
    lines += [f"{t:.4f},{zi:.6e}" for t, zi in zip(r.t, z)]
    (HERE / "road.csv").write_text("\n".join(lines) + "\n")


def profiles():
    """A seeded ISO 8608 class C road, two tracks 1.5 m apart, 300 m at 0.05 m: as an
    OpenCRG file (pycrg's writer) and, its first 100 m on one track, as a CSV profile."""
    from regensus.roads.crg import write_crg
    from regensus.roads.profiles import realise_profile, write_profile_csv

    road = realise_profile("C", length=300.0, spacing=0.05, seed=SEED, tracks=2)
    note = (f"SYNTHETIC road (regensus examples/make_examples.py): a seeded ISO 8608 class C "
            f"realisation, seed {SEED}; not a measurement")
    write_crg(road, HERE / "synthetic_class_c.crg", comment=note)
    short = road.with_heights(road.z, "first 100 m, left track")
    n = int(round(100.0 / road.spacing)) + 1
    from regensus.roads.profiles import RoadProfile

    one = RoadProfile(short.distance[:n], short.z[:n, :1], ("centre",), (0.0,), road.source,
                      short.notes)
    path = write_profile_csv(one, HERE / "synthetic_profile.csv", notes=[note])
    path.write_text(f"# {note}\n" + path.read_text())  # labelled in the file itself too


def speed_trace():
    """A short drive: away from 5 m/s to 15 m/s in 10 s, then 15 m/s."""
    lines = ["time_s,speed_mps"] + [f"{t:g},{min(15.0, 5.0 + t):g}" for t in range(0, 21)]
    (HERE / "speed_trace.csv").write_text("\n".join(lines) + "\n")


def identification_csv():
    """48 harmonic bench points of the paper's quarter car (16 frequencies x 3 settings of
    c_s and R_L), the body acceleration, tire load and coil current each times 1 % normal
    noise: a data set for ``regensus identify`` whose truth is Table 1."""
    from regensus.design.identify import BenchPoints, predict

    f = np.repeat(np.geomspace(0.8, 12.0, 16), 3)
    Z = np.where(f < 5.0, 0.015, 0.005)
    cs = np.tile([200.0, 400.0, 1000.0], 16)
    RL = np.tile([2.0, 5.0, 20.0], 16)
    chans = ("body_acc_rms", "tire_load_rms", "current_rms")
    pts = BenchPoints(f, Z, cs, RL, {c: np.zeros(f.size) for c in chans})
    pred = predict(regensus.model("quarter"), pts, chans)
    rng = np.random.default_rng(SEED)
    note = ("SYNTHETIC (the paper's Table 1 quarter car, harmonic, x (1 + N(0, 0.01)), seed "
            f"{SEED}; not a measurement)")
    lines = [f"# {note}", "frequency_hz,amplitude_m,c_s,R_L," + ",".join(chans) + ",source"]
    noisy = {c: pred[c] * (1 + 0.01 * rng.standard_normal(f.size)) for c in chans}
    for i in range(f.size):
        lines.append(f"{f[i]:.6g},{Z[i]:g},{cs[i]:g},{RL[i]:g},"
                     + ",".join(f"{noisy[c][i]:.8g}" for c in chans) + ",synthetic")
    (HERE / "synthetic_identification.csv").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    identification_csv()
    tire_csv()
    road_csv()
    profiles()
    speed_trace()
