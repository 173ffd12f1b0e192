"""A bad-input campaign over the command line, in-process: every value-taking option of a
fast base command of each subcommand, given each of ``BAD``.

    .venv/bin/python tools/campaign.py [files | SUBCOMMAND ...]

and every input file format (``FILES``), each copy mutated: truncated, a line dropped or
doubled, a number replaced by each of ``TOKENS``, bytes appended, emptied.

Each case is classified: ``refused`` (exit 2, one line on stderr, nothing written),
``traceback``, ``multi-line``, ``wrote`` (a refusal that left a file), ``hang`` (over the
60 s guard), ``nan`` (exit 0 with a NaN in the output), another exit status, or ``accepted``
(exit 0; these are listed for a reader to judge: ``0`` is a valid damper, ``' 5'`` a valid
number). Every case but the refused and accepted ones is printed; all of them are written to
``campaign.json`` in the working folder, a temporary one with a fresh store."""
import argparse
import contextlib
import io
import json
import os
import shutil
import signal
import sys
import tempfile
import time
import traceback
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
from regensus.cli import build_parser, main

EX = Path(__file__).resolve().parents[1] / "examples"
BAD = ["nan", "inf", "-inf", "-1", "0", "1e300", "-1e300", "1e-300", "abc", "", "1_0",
       "0x10", "[1]", "1,2,", ":", "1:2:3:4:5", "é", "1e400", " 5", "5 ", "true", "None",
       "-0", "1e-9", "999999999999"]
BASE = {
    "harmonic": ["harmonic", "--frequency", "2"],
    "sweep": ["sweep", "--frequency", "1,10", "--cs", "500,1000", "--out", "g.csv"],
    "sensitivity": ["sensitivity", "--method", "local", "--frequency", "1"],
    "optimize": ["optimize", "--frequency", "1", "--particles", "8", "--iterations", "3"],
    "identify": ["identify", "--measured", str(EX / "synthetic_identification.csv"),
                 "--fit", "k_e,R_m", "--noise", "1%", "--set", "R_L=5", "--starts", "1"],
    "simulate": ["simulate", "--road", "sine:2:0.01:1"],
    "bench": ["bench", "--dampers", "1500", "--duration", "0.5"],
    "compare": ["compare", "--measured", str(EX / "synthetic_identification.csv"),
                "--set", "R_L=5"],
    "random-road": ["random-road", "--road-class", "C", "--speed", "20", "--lines", "200"],
    "route": ["route", str(EX / "route.toml")],
    "drive": ["drive", "--road", str(EX / "synthetic_profile.csv"), "--speed", "15"],
    "tire-fit": ["tire-fit", str(EX / "tire.csv")],
    "model show": ["model", "show", "half"],
    "model save": ["model", "save", "half", "m.toml"],
    "model export": ["model", "export", "half", "--out", "m.mat"],
    "road classify": ["road", "classify", str(EX / "synthetic_profile.csv")],
    "road realise": ["road", "realise", "r.crg", "--road-class", "C", "--length", "50"],
    "control compare": ["control", "compare", "--road-class", "C", "--speed", "20",
                        "--laws", "passive,skyhook", "--duration", "1", "--seeds", "1"],
    "explore summarise": ["explore", "summarise", "STORE", "--objective", "eta@1:max"],
    "formats": ["formats", "road"],
}
SKIP = {"--out", "--help", "--params", "--json"}


def options(parser, words):
    """The value-taking options of the subparser that ``words`` name."""
    p = parser
    for w in words:
        sub = [a for a in p._actions if isinstance(a, argparse._SubParsersAction)]
        if not sub or w not in sub[0].choices:
            break
        p = sub[0].choices[w]
    return [a.option_strings[-1] for a in p._actions
            if a.option_strings and a.nargs != 0 and a.option_strings[-1] not in SKIP]


class Hang(Exception):
    pass


def _alarm(*_):
    raise Hang()


def run(argv, cwd, guard=60):
    before = {p: p.stat().st_mtime_ns for p in cwd.rglob("*")}
    out, err = io.StringIO(), io.StringIO()
    signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(guard)
    t = time.perf_counter()
    rc, exc = None, None
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = main(argv)
    except Hang:
        exc = "hang"
    except SystemExit as e:
        rc = e.code
    except BaseException as e:  # noqa: BLE001 (what the campaign looks for)
        exc = "".join(traceback.format_exception_only(type(e), e)).strip()
    finally:
        signal.alarm(0)
    dt = time.perf_counter() - t
    after = {p: p.stat().st_mtime_ns for p in cwd.rglob("*")}
    wrote = [str(p.relative_to(cwd)) for p in after if before.get(p) != after[p]]
    e = err.getvalue().strip()
    o = out.getvalue()
    if exc == "hang":
        kind = "hang"
    elif exc:
        kind = "traceback"
    elif "Traceback" in e or "Traceback" in o:
        kind = "traceback"
    elif rc == 2:
        kind = "multi-line" if len(e.splitlines()) != 1 else ("wrote" if wrote else "refused")
    elif rc == 0:
        low = o.lower()
        nan = " nan" in low or "nan," in low or ":nan" in low.replace(" ", "")
        kind = "nan" if nan else "accepted"
    else:
        kind = f"exit {rc}"
    for p in wrote:  # keep the folder as it was
        q = cwd / p
        if q.is_dir():
            shutil.rmtree(q, ignore_errors=True)
        elif q.exists() and q not in before:
            q.unlink()
    return dict(argv=argv, kind=kind, rc=rc, exc=exc, err=e[:300], wrote=wrote, s=round(dt, 2))


def cases(store):
    parser = build_parser()
    for name, base in BASE.items():
        base = [store if w == "STORE" else w for w in base]
        words = name.split()
        for opt in options(parser, words):
            for v in BAD:
                argv = list(base)
                if opt in argv:
                    argv[argv.index(opt) + 1] = v
                else:
                    argv += [opt, v]
                yield name, argv


# --- files: each input format, mutated ------------------------------------------------------
#: a command reading each file, ``FILE`` standing for the mutated copy
FILES = {
    "road.csv": ["simulate", "--road-file", "FILE"],
    "synthetic_profile.csv": ["drive", "--road", "FILE", "--speed", "15"],
    "synthetic_class_c.crg": ["road", "classify", "FILE"],
    "speed_trace.csv": ["drive", "--road", str(EX / "synthetic_profile.csv"),
                        "--speed-trace", "FILE"],
    "tire.csv": ["tire-fit", "FILE"],
    "synthetic_identification.csv": ["identify", "--measured", "FILE", "--fit", "k_e,R_m",
                                     "--noise", "1%", "--starts", "1", "--no-profile"],
    "synthetic_bench_measurements.csv": ["compare", "--measured", "FILE", "--protocol",
                                         "PROTOCOL"],
    "route.toml": ["route", "FILE"],
    "ranges.toml": ["sensitivity", "--method", "sobol", "--ranges", "FILE", "--frequency", "1",
                    "--samples", "8"],
    "protocol.toml": ["bench", "--protocol", "FILE", "--dampers", "1500", "--duration", "0.5"],
    "explore_quarter.toml": ["explore", "run", "FILE", "--out", "x.zarr", "--workers", "1"],
    "vehicle.toml": ["harmonic", "--frequency", "2", "--params", "FILE"],
}
#: what replaces a number of the file
TOKENS = ["nan", "inf", "-1", "0", "1e300", "-1e300", "", "abc", "1_0", "1e-300"]


def mutations(text: str, rng):
    """Mutated copies of a text file: truncated, lines dropped or doubled, each of
    ``TOKENS`` in place of some number, bytes appended, emptied, header only."""
    import re

    lines = text.splitlines(keepends=True)
    yield "empty", ""
    yield "first line only", "".join(lines[:1])
    for share in (0.3, 0.7, 0.97):
        yield f"truncated at {share:.0%}", text[: int(len(text) * share)]
    for k in rng.choice(len(lines), size=min(4, len(lines)), replace=False):
        yield f"line {k} dropped", "".join(lines[:k] + lines[k + 1:])
        yield f"line {k} doubled", "".join(lines[:k + 1] + lines[k:])
    numbers = list(re.finditer(r"(?<![\w.])[-+]?\d+\.?\d*(?:[eE][-+]?\d+)?", text))
    for tok in TOKENS:
        for m in rng.choice(numbers, size=min(3, len(numbers)), replace=False):
            yield (f"number at {m.start()} -> {tok!r}",
                   text[: m.start()] + tok + text[m.end():])
    yield "bytes appended", text + "\x00\xff garbage"
    yield "a line of 200 000 characters", text + "9" * 200_000 + "\n"


def file_cases(cwd: Path):
    """``(name, argv, mutated text)`` for every file of :data:`FILES`."""
    import numpy as np

    rng = np.random.default_rng(1)
    with contextlib.redirect_stdout(io.StringIO()):
        main(["model", "save", "full", str(cwd / "vehicle.toml"), "--set", "c_s=1500"])
    shutil.copy(EX / "protocol.toml", cwd / "protocol.toml")
    for name, template in FILES.items():
        source = cwd / name if name == "vehicle.toml" else EX / name
        text = source.read_text(encoding="utf-8", errors="surrogateescape")
        for what, mutated in mutations(text, rng):
            argv = [str(cwd / ("m_" + name)) if w == "FILE" else
                    str(cwd / "protocol.toml") if w == "PROTOCOL" else w for w in template]
            yield f"{name}: {what}", argv, mutated


def run_files(cwd: Path) -> list:
    results = []
    for label, argv, text in file_cases(cwd):
        target = Path(argv[argv.index(next(w for w in argv if "/m_" in w))])
        target.write_text(text, encoding="utf-8", errors="surrogateescape")
        r = run(argv, cwd)
        target.unlink()
        r["wrote"] = [w for w in r["wrote"] if w != target.name]
        if r["kind"] == "wrote" and not r["wrote"]:
            r["kind"] = "refused"
        r["case"] = label
        results.append(r)
        if r["kind"] not in ("refused", "accepted"):
            print(r["kind"], label, "|", (r["exc"] or r["err"])[:200], flush=True)
    return results


if __name__ == "__main__":
    only = sys.argv[1:] or None
    cwd = Path(tempfile.mkdtemp(prefix="regensus-campaign-"))
    os.chdir(cwd)
    with contextlib.redirect_stdout(io.StringIO()):
        main(["explore", "run", str(EX / "explore_quarter.toml"), "--out", "study.zarr",
              "--workers", "1"])
    results = [] if only and only != ["files"] else run_files(cwd)
    for name, argv in cases(str(cwd / "study.zarr")):
        if only and name not in only:
            continue
        r = run(argv, cwd)
        results.append(r)
        if r["kind"] not in ("refused", "accepted"):
            print(r["kind"], " ".join(repr(a) if (" " in a or not a) else a for a in argv),
                  "|", (r["exc"] or r["err"])[:200], flush=True)
    (cwd / "campaign.json").write_text(json.dumps(results, indent=1))
    from collections import Counter

    print(dict(Counter(r["kind"] for r in results)), f"of {len(results)} cases; "
          f"each in {cwd / 'campaign.json'}")
