"""The built-in vehicle models and the ways to get one: :func:`model` (a name, a preset and
changed values), :func:`load_model` (a vehicle file), :func:`as_model` (what every analysis
takes), and :func:`vehicle_file_text` (the file a model saves as).

Each model is built here from its parameters as masses and :class:`~regensus.model.vehicles.Element`
rows ``G``, ``H``; :mod:`regensus.model.vehicles` states what a model is.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
from typing import Any

import numpy as np

from ..io.errors import RegensusInputError, short
from .fields import check_field, field_of
from .presets import CORNER_KEYS, TIRE_LAW
from .vehicles import Element, VehicleModel, _check_geometry, _expand

__all__ = ["MODELS", "as_model", "load_model", "model", "model_names", "vehicle_file_text"]


def _row(n: int, entries: dict) -> Callable[[dict], Any]:
    """A ``G`` function: ``entries`` maps a DOF index to a constant or to a function of the
    parameter values (a lever arm)."""

    def G(values):
        cols = []
        for i in range(n):
            e = entries.get(i, 0.0)
            cols.append(np.asarray(e(values) if callable(e) else e, dtype=float))
        return np.stack(np.broadcast_arrays(*cols), axis=-1)

    return G


def _suspension(n, name, body: dict, wheel: int, suffix: str, with_tire_input=None):
    """The spring, damper and motor between a body point and a wheel, and the wheel's tire."""
    s = f"_{suffix}" if suffix else ""
    G = _row(n, {**body, wheel: -1.0})
    out = [
        Element(f"spring{s}", "spring", suffix, G, (), {"k": f"k_s{s}"}),
        Element(f"damper{s}", "damper", suffix, G, (), {"c": f"c_s{s}"}),
        Element(f"motor{s}", "motor", suffix, G, (), {"k_e": f"k_e{s}", "k_f": f"k_f{s}",
                                                      "R_m": f"R_m{s}", "R_L": f"R_L{s}"}),
    ]
    if with_tire_input is not None:
        index, count = with_tire_input
        H = tuple(1.0 if i == index else 0.0 for i in range(count))
        out.append(Element(f"tire{s}", "tire", suffix, _row(n, {wheel: 1.0}), H,
                           {"k": f"k_t{s}"}))
    return out


def _quarter(values) -> VehicleModel:
    n = 2
    return VehicleModel(
        name="quarter", title="the paper's 2-DOF quarter car", dofs=("z_s", "z_t"),
        dof_units=("m", "m"), masses=("m_s", "m_t"), inputs=("road",),
        elements=tuple(_suspension(n, "", {0: 1.0}, 1, "", (0, 1))), values=values,
        comfort_dof="z_s", sketch=_SKETCHES["quarter"])


def _quarter_seat(values) -> VehicleModel:
    n = 3  # z_seat, z_s, z_t
    seat = _row(n, {0: 1.0, 1: -1.0})
    elements = [Element("seat_spring", "spring", "seat", seat, (), {"k": "k_seat"}),
                Element("seat_damper", "damper", "seat", seat, (), {"c": "c_seat"})]
    elements += _suspension(n, "", {1: 1.0}, 2, "", (0, 1))
    return VehicleModel(
        name="quarter_seat", title="quarter car with a seat and occupant (3 DOF)",
        dofs=("z_seat", "z_s", "z_t"), dof_units=("m", "m", "m"),
        masses=("m_seat", "m_s", "m_t"), inputs=("road",), elements=tuple(elements),
        values=values, comfort_dof="z_seat", sketch=_SKETCHES["quarter_seat"])


def _half(values) -> VehicleModel:
    n = 4  # z, theta, z_t_front, z_t_rear
    elements = _suspension(n, "", {0: 1.0, 1: lambda v: v["a"]}, 2, "front", (0, 2))
    elements += _suspension(n, "", {0: 1.0, 1: lambda v: -np.asarray(v["b"])}, 3, "rear",
                            (1, 2))
    return VehicleModel(
        name="half", title="half car: bounce and pitch, front and rear wheels (4 DOF)",
        dofs=("z", "theta", "z_t_front", "z_t_rear"), dof_units=("m", "rad", "m", "m"),
        masses=("m_s", "I_pitch", "m_t_front", "m_t_rear"),
        inputs=("road_front", "road_rear"), elements=tuple(elements), values=values,
        comfort_dof="z", input_position=lambda v: (0.0, np.asarray(v["a"]) + v["b"]),
        input_lateral=lambda v: (0.0, 0.0), sketch=_SKETCHES["half"])


def _half_seat(values) -> VehicleModel:
    n = 5  # z_seat, z, theta, z_t_front, z_t_rear
    seat = _row(n, {0: 1.0, 1: -1.0, 2: lambda v: -np.asarray(v["x_seat"])})
    elements = [Element("seat_spring", "spring", "seat", seat, (), {"k": "k_seat"}),
                Element("seat_damper", "damper", "seat", seat, (), {"c": "c_seat"})]
    elements += _suspension(n, "", {1: 1.0, 2: lambda v: v["a"]}, 3, "front", (0, 2))
    elements += _suspension(n, "", {1: 1.0, 2: lambda v: -np.asarray(v["b"])}, 4, "rear",
                            (1, 2))
    return VehicleModel(
        name="half_seat", title="half car with a seat and occupant x_seat ahead of the centre "
        "of mass (5 DOF)",
        dofs=("z_seat", "z", "theta", "z_t_front", "z_t_rear"),
        dof_units=("m", "m", "rad", "m", "m"),
        masses=("m_seat", "m_s", "I_pitch", "m_t_front", "m_t_rear"),
        inputs=("road_front", "road_rear"), elements=tuple(elements), values=values,
        comfort_dof="z_seat", input_position=lambda v: (0.0, np.asarray(v["a"]) + v["b"]),
        input_lateral=lambda v: (0.0, 0.0), sketch=_SKETCHES["half_seat"])


def _full(values) -> VehicleModel:
    n = 7  # z, theta, phi, z_t_fl, z_t_fr, z_t_rl, z_t_rr
    corners = (("fl", lambda v: v["a"], lambda v: 0.5 * np.asarray(v["track_front"])),
               ("fr", lambda v: v["a"], lambda v: -0.5 * np.asarray(v["track_front"])),
               ("rl", lambda v: -np.asarray(v["b"]), lambda v: 0.5 * np.asarray(v["track_rear"])),
               ("rr", lambda v: -np.asarray(v["b"]), lambda v: -0.5 * np.asarray(v["track_rear"])))
    elements = []
    for i, (c, x, y) in enumerate(corners):
        elements += _suspension(n, "", {0: 1.0, 1: x, 2: y}, 3 + i, c, (i, 4))
    return VehicleModel(
        name="full", title="full car: bounce, pitch, roll and four wheels (7 DOF)",
        dofs=("z", "theta", "phi", "z_t_fl", "z_t_fr", "z_t_rl", "z_t_rr"),
        dof_units=("m", "rad", "rad", "m", "m", "m", "m"),
        masses=("m_s", "I_pitch", "I_roll", "m_t_fl", "m_t_fr", "m_t_rl", "m_t_rr"),
        inputs=("road_fl", "road_fr", "road_rl", "road_rr"), elements=tuple(elements),
        values=values, comfort_dof="z",
        input_position=lambda v: (0.0, 0.0, np.asarray(v["a"]) + v["b"],
                                  np.asarray(v["a"]) + v["b"]),
        input_lateral=lambda v: (0.5 * np.asarray(v["track_front"]),
                                 -0.5 * np.asarray(v["track_front"]),
                                 0.5 * np.asarray(v["track_rear"]),
                                 -0.5 * np.asarray(v["track_rear"])),
        sketch=_SKETCHES["full"])


#: the built-in models: name -> (builder, parameter names, default preset)
MODELS = {
    "quarter": (_quarter, ("m_s", "m_t", "k_s", "k_t", "c_s", "k_e", "k_f", "R_m", "R_L")
                + TIRE_LAW, "paper"),
    "quarter_seat": (_quarter_seat, ("m_seat", "k_seat", "c_seat", "m_s", "m_t", "k_s", "k_t",
                                     "c_s", "k_e", "k_f", "R_m", "R_L") + TIRE_LAW,
                     "quarter_seat_paper"),
    "half": (_half, ("m_s", "I_pitch", "a", "b")
             + tuple(f"{k}_{s}" for s in ("front", "rear") for k in CORNER_KEYS) + TIRE_LAW,
             "half_midsize"),
    "half_seat": (_half_seat, ("m_seat", "k_seat", "c_seat", "x_seat", "m_s", "I_pitch", "a",
                               "b")
                  + tuple(f"{k}_{s}" for s in ("front", "rear") for k in CORNER_KEYS)
                  + TIRE_LAW, "half_seat_midsize"),
    "full": (_full, ("m_s", "I_pitch", "I_roll", "a", "b", "track_front", "track_rear")
             + tuple(f"{k}_{c}" for c in ("fl", "fr", "rl", "rr") for k in CORNER_KEYS)
             + TIRE_LAW, "full_midsize"),
}


def model_names() -> tuple:
    """Names of the built-in vehicle models.

    Returns
    -------
    tuple of str
    """
    return tuple(MODELS)


def _check_name(name) -> str:
    from ..io.limits import unknown

    if not isinstance(name, str):
        raise RegensusInputError(f"model {name!r:.60}: give a model's name "
                                 f"({', '.join(MODELS)}), a VehicleModel or a Params set")
    if name not in MODELS:
        raise unknown("model", name, MODELS)
    return name


def model(name: str = "quarter", preset: str | None = None, **values) -> VehicleModel:
    """A built-in vehicle model with the values of a preset and ``values`` changed.

    Parameters
    ----------
    name : {"quarter", "quarter_seat", "half", "half_seat", "full"}
        The model.
    preset : str, optional
        A preset of that model (``regensus model list``); default the model's own:
        ``paper`` (quarter, Table 1), ``quarter_seat_paper``, ``half_midsize``,
        ``half_seat_midsize``, ``full_midsize``. ``paper_vehicle`` is the full car made of four
        Table 1 corners.
    **values :
        Parameters [SI] to change, validated; a corner parameter's base name sets every corner
        (``c_s=1500``), and ``c_s_front`` / ``c_s_rear`` an axle of the full car (see
        :meth:`VehicleModel.replace`).

    Returns
    -------
    VehicleModel

    Examples
    --------
    >>> import regensus
    >>> car = regensus.model("full", c_s=1800.0)
    >>> car.values["c_s_rl"]
    1800.0
    """
    from .presets import preset_version

    name = _check_name(name)
    chosen = MODELS[name][2] if preset is None else preset
    base = _preset_model(name, chosen, preset_version(chosen))
    # the caller's own tables: a change to its values leaves the next caller's model alone
    own = dataclasses.replace(base, values=dict(base.values), sources=dict(base.sources),
                              nonlinear=dict(base.nonlinear))
    return own.replace(**values)


@functools.lru_cache(maxsize=64)
def _preset_model(name: str, chosen: str, version: tuple) -> VehicleModel:
    """The model ``name`` with a preset's values, built and checked once per version of the
    preset's file (a verb given a model's name builds it at every call)."""
    from .presets import load_preset

    doc = load_preset(chosen)
    if doc["model"] != name:
        raise RegensusInputError(f"preset {chosen!r} is for the model {doc['model']!r}, not "
                                 f"{name!r}; presets of {name}: "
                                 f"{', '.join(_presets_of(name))}")
    return _build(name, doc, chosen, MODELS[name][1])


def _presets_of(name):
    from .presets import preset_names

    return preset_names(name)


def _build(name, doc, preset_name, keys, where=None) -> VehicleModel:
    """The model ``name`` with every one of its ``keys`` from ``doc["values"]``."""
    from ..io.limits import unknown

    where = where or f"preset {preset_name!r}"
    for k in doc["values"]:
        if k not in keys:
            raise unknown("parameter", k, keys, where)
    missing = [k for k in keys if k not in doc["values"]]
    if missing:
        raise RegensusInputError(f"{where} lacks {missing[0]!r}")
    builder = MODELS[name][0]
    m = dataclasses.replace(builder({}), preset=preset_name, source=doc.get("source", ""),
                            sources=dict(doc.get("sources", {})))
    try:
        return _with_values(m, {k: doc["values"][k] for k in keys})
    except RegensusInputError as exc:
        raise RegensusInputError(f"{where}: {exc}") from None


def load_model(path) -> VehicleModel:
    """A vehicle from a user's file (``--params FILE``): its model, a preset to start from and
    the values that differ (``regensus formats params``; ``regensus model save`` writes one).

    Parameters
    ----------
    path : str or path-like
        A TOML file.

    Returns
    -------
    VehicleModel
    """
    from .presets import load_preset, read_vehicle_file

    doc = read_vehicle_file(path)
    name = doc["model"]
    if doc["preset"] is None:  # the values the file leaves out are its model's own preset's
        base = MODELS[_check_name(name or "quarter")][2]
    else:
        base = doc["preset"]
    start = load_preset(base)
    name = _check_name(name or start["model"])
    if start["model"] != name:
        raise RegensusInputError(f"{path}: preset {base!r} is for the {start['model']} model, "
                                 f"not {name}")
    from .nonlinear import nonlinear_keys

    keys = MODELS[name][1]
    optional = nonlinear_keys(MODELS[name][0]({}))  # the stops' and dampers' curves'
    given = _expand(name, keys + optional, doc["values"], str(path))
    elements = {k: given.pop(k) for k in list(given) if k in optional}
    # a preset's source describes the preset's value: a value the file changes has its own
    # source, or none
    sources = {k: v for k, v in start.get("sources", {}).items() if k not in given}
    for key, text in doc["sources"].items():
        sources.update({k: text for k in _expand(name, keys + optional, {key: None},
                                                 str(path))})
    merged = {"values": {**start["values"], **given}, "sources": sources,
              "source": doc["source"] or start.get("source", "")}
    m = _build(name, merged, base, keys, where=str(path))
    if elements:
        try:
            m = dataclasses.replace(m.replace(**elements), sources=m.sources)
        except RegensusInputError as exc:
            raise RegensusInputError(f"{path}: {exc}") from None
    return dataclasses.replace(m, vehicle=doc.get("name") or "")


def _build_from_params(p):
    return dataclasses.replace(_quarter(p.values()), preset=p.name, source=p.source)


#: the quarter car of a (scalar) Params set, built once: both are immutable, and the model keeps
#: what is solved once per set (its rest position, its modes for the spectral grid)
_from_params = functools.lru_cache(maxsize=64)(_build_from_params)


def as_model(model, where: str = "model") -> VehicleModel:
    """What every analysis takes as its model: a :class:`VehicleModel` as it is, a model's
    name (its default preset), or a quarter car's :class:`~regensus.Params` set.

    Parameters
    ----------
    model : VehicleModel, str or Params
        The vehicle.
    where : str
        How an error names the argument.

    Returns
    -------
    VehicleModel
    """
    from .params import Params

    if isinstance(model, VehicleModel):
        return model
    if isinstance(model, Params):
        try:
            return _from_params(model)
        except TypeError:  # array parameters: not hashable, built each time
            return _build_from_params(model)
    if isinstance(model, str):
        return globals()["model"](model)  # the function, which the argument's name hides
    raise RegensusInputError(f"{where} = {short(model)}: give a VehicleModel (regensus.model), "
                             f"a model's name ({', '.join(MODELS)}) or a Params set")


def _with_values(m: VehicleModel, values: dict) -> VehicleModel:
    checked = {k: check_field(field_of(k), v) for k, v in values.items()}
    _check_geometry(m.name, checked)
    return dataclasses.replace(m, values=checked)


_SKETCHES = {
    "quarter": """
        [ m_s ]  z_s          body (a quarter of it)
         |  |  |
        k_s c_s motor         spring, hydraulic damper, regenerative motor
         |  |  |
        [ m_t ]  z_t          wheel and axle
         |    |
        k_t  c_t(f)           tire
        ~~~~~~~~ z_g          road""",
    "quarter_seat": """
        [ m_seat ]  z_seat    seat and occupant: comfort is taken here
          |    |
        k_seat c_seat
        [  m_s   ]  z_s       body
         |  |  |
        k_s c_s motor
        [  m_t   ]  z_t       wheel
         |    |
        k_t  c_t(f)
        ~~~~~~~~~~ z_g""",
    "half": """
          front  <--- a --->  CoM  <--- b --->  rear
        [=============== m_s, I_pitch ===============]  z, theta (nose up)
           |  |  |                        |  |  |
          k_s c_s motor (front)          k_s c_s motor (rear)
         [m_t_front]                      [m_t_rear]
           |    |                           |    |
          k_t  c_t(f)                      k_t  c_t(f)
        ~~~~ road_front ~~~~~~~~~~~~~~~~~~~~ road_rear (delayed (a + b) / v)""",
    "half_seat": """
                     [ m_seat ] z_seat   seat and occupant, x_seat ahead of the CoM
                       k_seat c_seat
          front  <--- a --->  CoM  <--- b --->  rear
        [=============== m_s, I_pitch ===============]  z, theta (nose up)
           |  |  |                        |  |  |
          k_s c_s motor (front)          k_s c_s motor (rear)
         [m_t_front]                      [m_t_rear]
           |    |                           |    |
          k_t  c_t(f)                      k_t  c_t(f)
        ~~~~ road_front ~~~~~~~~~~~~~~~~~~~~ road_rear (delayed (a + b) / v)""",
    "full": """
              left               right
        fl [m_t]--susp--+-------+--susp--[m_t] fr      front axle, a ahead of the CoM
                        | m_s   |                      bounce z, pitch theta, roll phi
                        | I_p   |                      track_front, track_rear wide
                        | I_r   |
        rl [m_t]--susp--+-------+--susp--[m_t] rr      rear axle, b behind the CoM
        each susp: k_s, c_s, motor; each wheel: k_t, c_t(f) on its own road input;
        the rear wheels see the front wheels' road (a + b) / v later; left and right
        tracks are related by the road's coherence""",
}


def vehicle_file_text(m: VehicleModel) -> str:
    """A vehicle file of ``m`` (read back by :func:`load_model`): its model, the preset it
    starts from, and every value that differs from that preset's, each with its unit and what
    it is in a comment.

    Parameters
    ----------
    m : VehicleModel
        Scalar parameters.

    Returns
    -------
    str
        TOML text.
    """
    from .presets import preset_names

    if any(np.ndim(v) for v in m.values.values()):
        raise RegensusInputError("a vehicle file holds scalar parameters")
    base = m.preset if m.preset in preset_names(m.name) else MODELS[m.name][2]
    lines = [f"# regensus vehicle file: the {m.name} model ({m.title})",
             f'model = "{m.name}"', f'preset = "{base}"']
    if m.source:
        lines.append("source = " + _toml_string(m.source))
    lines += ["", "# the values that differ from the preset (SI units)", "[parameters]"]
    for k, v in m.changes().items():
        f = field_of(k)
        if hasattr(v, "velocity"):  # a damper's table, written out: the file stands alone
            lines.append(f"{k} = {{ velocity = {list(v.velocity)!r}, force = "
                         f"{list(v.force)!r} }}  # [m/s, N] {f.description}")
            continue
        lines.append(f"{k} = {float(v)!r}  # [{f.unit}] {f.description}")
    return "\n".join(lines) + "\n"


def _toml_string(text: str) -> str:
    import json

    return json.dumps(text, ensure_ascii=False)
