"""Parameter sets as data: the package's presets and a user's own vehicle files.

A preset is a TOML file in the package's ``presets`` folder, named by its stem (``paper``,
``half_midsize``, ...); a vehicle file is a user's file of the same form, read only through an
explicit path (``--params FILE``), never by name. Both read::

    model = "full"                      # the model (a vehicle file may leave it to its preset)
    source = "where the values come from"
    preset = "full_midsize"             # a vehicle file only: the values it does not give
    from = { quarter = "paper" }        # a preset only: corners made of a quarter-car preset

    [parameters]
    m_s = 1200.0
    k_s_fl = { value = 25000.0, source = "front corner rate" }

This module checks the form and the values' types; which names a model has, and their ranges,
are checked by :func:`regensus.model.catalogue.model`. Table 1 of the paper is the preset
``paper`` (``presets/paper.toml``) and nowhere else.
"""

from __future__ import annotations

import functools
import os
import re
from pathlib import Path

from ..io.errors import RegensusInputError
from ..io.limits import check_keys, toml_number, unknown
from ..io.reading import read_toml

__all__ = ["PRESET_DIR", "preset_names", "load_preset", "preset_version", "read_vehicle_file",
           "parse_set"]

PRESET_DIR = Path(__file__).with_name("presets")
#: a preset's name: a file stem of the package's presets (no path, no extension)
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_\-]{0,63}")
_TOP_KEYS = ("model", "source", "name", "from", "parameters")
_FILE_KEYS = ("model", "source", "name", "preset", "parameters")


def preset_names(model: str | None = None) -> tuple:
    """Names of the package's presets (of one model, or of all).

    Parameters
    ----------
    model : str, optional
        A model's name; all presets when omitted.

    Returns
    -------
    tuple of str
    """
    out = []
    for path in sorted(PRESET_DIR.glob("*.toml")):
        if model is None or load_preset(path.stem)["model"] == model:
            out.append(path.stem)
    return tuple(out)


def load_preset(name: str, _seen: tuple = ()) -> dict:
    """A package preset by name, as ``{"model", "name", "source", "values", "sources"}``.

    Parameters
    ----------
    name : str
        A preset's name (:func:`preset_names`); a path is not a name (a user's file is read by
        :func:`read_vehicle_file`).

    Returns
    -------
    dict
        ``model``, ``name``, ``source``, ``values`` (parameter -> SI value) and ``sources``
        (parameter -> where its value comes from).
    """
    out = _read_preset(*preset_version(name), name, _seen)
    # a copy of the tables: the caller may change its dict, not the next caller's
    return {**out, "values": dict(out["values"]), "sources": dict(out["sources"])}


def preset_version(name: str) -> tuple:
    """A package preset's file and its version, ``(path, mtime_ns, size)``: what the presets
    read from it are kept by.

    Parameters
    ----------
    name : str
        A preset's name (:func:`preset_names`).

    Returns
    -------
    tuple
    """
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise RegensusInputError(
            f"preset {name!r:.60}: a preset is named by one of the package's ({_names()}); "
            "give your own file with --params FILE.toml")
    path = PRESET_DIR / f"{name}.toml"
    try:
        stat = path.stat()
    except OSError:
        stat = None
    if stat is None or not path.is_file():
        raise unknown("preset", name, [p.stem for p in sorted(PRESET_DIR.glob("*.toml"))])
    return str(path), stat.st_mtime_ns, stat.st_size


@functools.lru_cache(maxsize=64)
def _read_preset(path: str, mtime_ns: int, size: int, name: str, _seen: tuple) -> dict:
    """A preset file read and checked once per version of it (its time and size): a model by
    name, ``regensus.harmonic("quarter", f)``, would read and parse its TOML at every call."""
    doc = read_toml(Path(path), "model preset")
    out = _parse(doc, f"preset {name!r}", _TOP_KEYS)
    if "from" in doc:  # corners made of a quarter-car preset (e.g. four Table 1 corners)
        out["values"] = {**_corners(doc["from"], name, out["model"], _seen + (name,)),
                         **out["values"]}
    out["name"] = name
    return out


def read_vehicle_file(path: str | os.PathLike) -> dict:
    """A user's vehicle file (``--params FILE``), as :func:`load_preset` gives a preset, plus
    ``preset`` (the package preset it starts from, or None).

    Parameters
    ----------
    path : str or path-like
        A TOML file (``regensus formats params``).

    Returns
    -------
    dict
        ``model`` (None: the preset's, else the quarter car), ``preset``, ``name``,
        ``source``, ``values``, ``sources``.
    """
    doc = read_toml(path, "parameter file")
    where = str(path)
    if "parameters" not in doc:  # the flat form: every key a parameter (m_s = 250.0, ...)
        meta = {k: doc[k] for k in _FILE_KEYS if k in doc and k != "parameters"}
        doc = {**meta, "parameters": {k: v for k, v in doc.items() if k not in _FILE_KEYS}}
    out = _parse(doc, where, _FILE_KEYS, model_required=False, folder=Path(path).parent)
    base = doc.get("preset")
    if base is not None and not isinstance(base, str):
        raise RegensusInputError(f"{where}: preset = {base!r:.40} must be a preset's name")
    out["preset"] = base
    out.setdefault("name", Path(path).stem)
    return out


def _parse(doc, where: str, keys, model_required: bool = True, folder=None) -> dict:
    check_keys(doc, keys, where)
    model = doc.get("model")
    if model is None and model_required:
        raise RegensusInputError(f"{where}: lacks model = \"NAME\" (quarter, half, full, ...)")
    if model is not None and not isinstance(model, str):
        raise RegensusInputError(f"{where}: model = {model!r:.40} must be a model's name")
    for key in ("source", "name"):
        if key in doc and not isinstance(doc[key], str):
            raise RegensusInputError(f"{where}: {key} = {doc[key]!r:.40} must be text")
    table = doc.get("parameters", {})
    if not isinstance(table, dict):
        raise RegensusInputError(f"{where}: [parameters] must be a table of name = value")
    values, sources = {}, {}
    for k, v in table.items():
        if _is_table(k):  # a damper's curve: a CSV file's path, or velocity and force lists
            values[k] = _damper_table(v, f"{where}: {k}", folder)
            continue
        if isinstance(v, dict):
            check_keys(v, ("value", "source"), f"{where}: {k}")
            if "value" not in v:
                raise RegensusInputError(f"{where}: {k} = {{...}} lacks its value")
            if "source" in v:
                if not isinstance(v["source"], str):
                    raise RegensusInputError(f"{where}: {k}.source must be text")
                sources[k] = v["source"]
            v = v["value"]
        values[k] = toml_number(v, f"{where}: {k}", _unit(k))
    out = {"model": model, "source": doc.get("source", ""), "values": values,
           "sources": sources}
    if "name" in doc:
        out["name"] = doc["name"]
    return out


def _is_table(key: str) -> bool:
    from .nonlinear import TABLE

    return key == TABLE or any(key == f"{TABLE}_{c}" for c in _CORNERS)


def _damper_table(value, where: str, folder):
    """A vehicle file's damper table: ``"front.csv"`` (beside the file) or
    ``{ velocity = [...], force = [...] }`` [m/s, N]."""
    from .nonlinear import DamperTable, as_table

    if folder is None:
        raise RegensusInputError(f"{where}: a damper table belongs in a vehicle file")
    if isinstance(value, dict):
        check_keys(value, ("velocity", "force"), where)
        if not {"velocity", "force"} <= set(value):
            raise RegensusInputError(f"{where}: give velocity = [...] (m/s) and force = [...] "
                                     "(N)")
        try:
            return DamperTable(value["velocity"], value["force"], source=where)
        except RegensusInputError as exc:
            raise RegensusInputError(str(exc)) from None
    if isinstance(value, str):
        try:
            return as_table(value, where, folder)
        except RegensusInputError as exc:
            raise RegensusInputError(f"{where}: {exc}") from None
    raise RegensusInputError(f"{where}: a damper table is a CSV file's name (regensus formats "
                             "damper) or {{ velocity = [...], force = [...] }}")


def _unit(key: str) -> str:
    """The SI unit of a parameter, for a message (``SI`` for a key no model has: that key's
    own error, naming the valid ones, follows)."""
    from .fields import field_of

    try:
        return field_of(key).unit
    except (KeyError, RegensusInputError):
        return "SI"


_CORNERS = ("fl", "fr", "rl", "rr", "front", "rear")
#: the corners a quarter-car preset makes of each model by default ("": the unsuffixed keys)
_DEFAULT_CORNERS = {"full": ["fl", "fr", "rl", "rr"], "half": ["front", "rear"],
                    "half_seat": ["front", "rear"]}
#: a corner's parameters in a quarter-car preset (the tire law is the vehicle's)
CORNER_KEYS = ("k_s", "c_s", "k_e", "k_f", "R_m", "R_L", "m_t", "k_t")
TIRE_LAW = ("alpha", "beta", "f_min", "f_max")


def _corners(spec, name: str, model, seen: tuple) -> dict:
    """Corner values of a vehicle from a quarter-car preset (``from = {quarter = "paper"}``)."""
    where = f"preset {name!r}: from"
    check_keys(spec, ("quarter", "corners"), where)
    base = spec.get("quarter")
    if not isinstance(base, str):
        raise RegensusInputError(f"{where}: quarter = \"NAME\" names a quarter-car preset")
    if base in seen:
        raise RegensusInputError(f"{where}: preset {base!r} is made from itself")
    q = load_preset(base, seen)
    if q["model"] != "quarter":
        raise RegensusInputError(f"{where}: {base!r} is a preset of the {q['model']} model, "
                                 "not of the quarter car")
    corners = spec.get("corners", _DEFAULT_CORNERS.get(model, [""]))
    if not isinstance(corners, list) or not all(c in _CORNERS + ("",) for c in corners):
        raise RegensusInputError(f"{where}: corners must be a list of {', '.join(_CORNERS)}")
    out = {k: q["values"][k] for k in TIRE_LAW}
    for c in corners:
        out.update({f"{k}_{c}" if c else k: q["values"][k] for k in CORNER_KEYS})
    return out


def _names() -> str:
    return ", ".join(p.stem for p in sorted(PRESET_DIR.glob("*.toml")))


def parse_set(text: str) -> tuple[str, float]:
    """``KEY=VALUE`` as given to ``--set``: the key (checked by the model) and a finite float
    [the key's SI unit].

    Parameters
    ----------
    text : str
        ``KEY=VALUE``.

    Returns
    -------
    key : str
    value : float
    """
    key, sep, raw = str(text).partition("=")
    key = key.strip()
    if not sep or not key:
        raise RegensusInputError(f"--set {text!r}: expected KEY=VALUE, e.g. c_s=400")
    from ..io.limits import parse_number

    return key, parse_number(raw, f"--set {key}", "SI")
