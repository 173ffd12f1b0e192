"""A bad-input campaign over the Python API: every public verb, from a fast base call, with its
model, its excitation and each of its keyword options in turn replaced by each of ``BAD``.

    .venv/bin/python tools/campaign_api.py [VERB ...]

Each case is classified: ``refused`` (``RegensusInputError`` with one line), ``multi-line``
(a refusal of several lines), ``raw`` (any other exception: its type and message), ``hang``
(over the 30 s guard), ``nan`` (a result whose ``to_dict`` holds a NaN or an infinity),
``repr`` (a result whose ``repr`` raises), or ``accepted`` (a result; listed for a reader to
judge: ``0`` is a valid amplitude of nothing, ``-0.0`` a zero). Every case but the refused and
accepted ones is printed; all of them are written to ``campaign_api.json`` in the folder it is
started from (the verbs run in a temporary one)."""
import json
import os
import signal
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

os.environ.setdefault("MPLBACKEND", "Agg")
import regensus  # noqa: E402
from regensus.io.errors import RegensusInputError  # noqa: E402

EX = Path(__file__).resolve().parents[1] / "examples"
#: the hostile values; the last is a 1e8-point view that costs nothing until it is copied
BAD = [None, "abc", "", float("nan"), float("inf"), -1, 0, 1e300, -1e300, 1e-300, True,
       1 + 1j, [], [float("nan")], np.array([]), np.ones((2, 2, 2)), object(), {"x": 1},
       -0.0, "C", np.broadcast_to(1.0, (10 ** 8,))]
TRACE = (np.array([0.0, 5.0]), np.array([10.0, 10.0]))
#: a bench protocol of one short point
FAST = regensus.Protocol(frequencies=(2.0,), dampers=(300.0,), duration=0.5)
#: verb -> (positional arguments of a fast base call, its keywords)
BASE = {
    "model": (("half",), {"preset": None}),
    "harmonic": (("half", 2.0), {"speed": 20.0}),
    "sweep": (("quarter", [1.0, 2.0]), {"c_s": [500.0, 900.0]}),
    "random_road": (("half", "C"), {"speed": 20.0, "lines": 200}),
    "route": (("quarter", str(EX / "route.toml")), {"lines": 200}),
    "simulate": (("quarter", "sine:2:0.01:1"), {}),
    "drive": (("quarter", str(EX / "synthetic_profile.csv")), {"speed": 15.0}),
    "optimize": (("quarter", 1.0), {"particles": 6, "iterations": 3}),
    "schedule": (("quarter", [1.0, 2.0]), {}),
    "pareto_front": (("quarter", 1.0), {"points": 51}),
    "one_at_a_time": (("quarter", [1.0, 2.0]), {}),
    "elasticities": (("quarter", [1.0, 2.0]), {}),
    "sobol": (("quarter", [1.0, 2.0]), {"samples": 32, "num_resamples": 10}),
    "read_road": ((str(EX / "synthetic_profile.csv"),), {}),
    "read_road (crg)": ((str(EX / "synthetic_class_c.crg"),), {}),
    "classify": ((str(EX / "synthetic_class_c.crg"),), {}),
    "to_statespace": (("half",), {}),
    "tire_damping": (([1.0, 2.0],), {}),
    "fit_tire_damping": (([1.0, 2.0, 4.0], [2000.0, 1100.0, 600.0]), {}),
    "load_route": ((str(EX / "route.toml"),), {}),
    "load_speed_trace": ((str(EX / "speed_trace.csv"),), {}),
    "drive (trace)": (("quarter", str(EX / "synthetic_profile.csv")), {"speed_trace": TRACE}),
    "optimize (trip)": (("quarter", str(EX / "synthetic_profile.csv")),
                        {"speed_trace": TRACE, "method": "exact"}),
    "bench": (("quarter",), {"protocol": FAST}),
    "compare": (("quarter", str(EX / "synthetic_bench_measurements.csv")), {"protocol": FAST}),
    "control": (("quarter", "C"), {"speed": 20.0, "laws": ("passive", "skyhook"), "gains": 2,
                                   "seeds": 1, "duration": 2.0}),
    "identify": (("quarter", str(EX / "synthetic_identification.csv")),
                 {"fit": ("k_e", "k_f", "R_m"), "noise": "1%", "starts": 1,
                  "profile": False}),
}
#: keywords left out: progress bars, and a keyword that takes any Python callable
SKIP = {"progress", "controller"}


class Hang(BaseException):
    """The guard's alarm: not an Exception, so that no verb's own handler takes it."""


def _alarm(*_):
    raise Hang()


def _verb(name):
    return getattr(regensus, name.split(" ")[0])


def keywords(name) -> list:
    """The keyword options of a verb, from its signature (the base call's first)."""
    import inspect

    args, kw = BASE[name]
    sig = inspect.signature(_verb(name))
    names = list(kw) + [p.name for p in sig.parameters.values()
                        if p.kind is p.KEYWORD_ONLY and p.name not in kw]
    return [k for k in names if k not in SKIP]


def _call(name, args, kw):
    """``(outcome, detail)`` of one call (a hang is raised, as ``Hang``, by the alarm)."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            result = _verb(name)(*args, **kw)
    except RegensusInputError as e:
        text = str(e).strip()
        return ("refused" if len(text.splitlines()) == 1 else "multi-line"), text
    except Hang:
        raise
    except Exception as e:  # noqa: BLE001 - what the campaign looks for
        return "raw", f"{type(e).__name__}: {e}"[:200]
    try:
        repr(result)
    except Hang:
        raise
    except Exception as e:  # noqa: BLE001 - what the campaign looks for
        return "repr", f"{type(e).__name__}: {e}"[:200]
    if hasattr(result, "to_dict"):
        try:
            json.dumps(result.to_dict(), allow_nan=False, default=str)
        except ValueError:
            return "nan", "a NaN or an infinity in to_dict()"
    return "accepted", type(result).__name__


def run(name, args, kw, guard=30) -> dict:
    signal.signal(signal.SIGALRM, _alarm)
    start = time.perf_counter()
    try:
        signal.alarm(guard)
        try:
            outcome, detail = _call(name, args, kw)
        finally:
            signal.alarm(0)
    except Hang:  # wherever the alarm found the call, its cleanup included
        outcome, detail = "hang", f"over {guard} s"
    return {"outcome": outcome, "detail": detail, "seconds": time.perf_counter() - start}


def _show(value) -> str:
    if isinstance(value, np.ndarray):
        return f"array{value.shape}"
    return repr(value)[:30]


def cases(names):
    for name in names:
        args, kw = BASE[name]
        for i in range(len(args)):
            for bad in BAD:
                yield name, f"arg {i}", _show(bad), args[:i] + (bad,) + args[i + 1:], kw
        for key in keywords(name):
            for bad in BAD:
                yield name, key, _show(bad), args, {**kw, key: bad}


def main(argv):
    names = argv or list(BASE)
    unknown = [n for n in names if n not in BASE]
    if unknown:
        print(f"unknown verb {unknown[0]!r}; verbs: {', '.join(BASE)}")
        return 2
    for name in names:  # the base calls themselves must work
        r = run(name, *BASE[name])
        if r["outcome"] != "accepted":
            print(f"BASE {name}: {r['outcome']} {r['detail']}")
            return 1
    rows, counts = [], {}
    report = Path.cwd() / "campaign_api.json"
    with tempfile.TemporaryDirectory() as tmp:
        os.chdir(tmp)  # whatever a verb writes goes here
        for name, where, value, args, kw in cases(names):
            r = run(name, args, kw)
            rows.append({"verb": name, "where": where, "value": value, **r})
            counts[r["outcome"]] = counts.get(r["outcome"], 0) + 1
            if r["outcome"] not in ("refused", "accepted"):
                print(f"{r['outcome']:9s} {name} {where}={value}: {r['detail']}", flush=True)
        os.chdir(report.parent)
    report.write_text(json.dumps(rows, indent=1, default=str))
    print(f"{len(rows)} cases: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    slow = [r for r in rows if r["seconds"] > 5]
    if slow:
        print(f"{len(slow)} cases took over 5 s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
