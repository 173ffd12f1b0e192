"""The units of the quantities regensus reports, gathered in one glossary for labelled outputs.

The units themselves live with the quantities (the parameter fields, the result classes'
``UNITS``); :func:`glossary` merges them, and :func:`units_of` gives the ``units`` map of a
JSON document: every key of the document that the glossary knows, with its unit.
"""

from __future__ import annotations

#: units by the ending of a key, for keys no result class lists (``duration_s``, ...)
SUFFIX_UNITS = (("_wh", "Wh"), ("_kmh", "km/h"), ("_km", "km"), ("_hz", "Hz"), ("_s", "s"),
                ("_m", "m"), ("_j", "J"), ("_w", "W"), ("_n", "N"), ("_v", "V"))
#: quantities that appear in several outputs and in no result class's map
EXTRA_UNITS = {
    "eta": "1", "p_motor": "W", "p_damper": "W", "p_tire": "W", "power": "W",
    "road_power": "W", "static_wheel_load": "N", "tire_force_peak": "N", "speed": "m/s",
    "comfort_acceleration": "m/s^2", "comfort_wk_rms": "m/s^2", "c_s_opt": "N·s/m",
    "c_s_exact": "N·s/m", "mean_p_out": "W", "mean_p_load": "W", "energy_balance": "1",
    "violation": "1", "gap": "1", "objective": "1", "x_opt": "SI unit of each variable",
    "body_acc_peak": "m/s^2", "tire_load_peak": "N", "band": "Hz", "lift_off": "bool",
    "lift_off_probability": "1", "e_in": "J", "e_out": "J", "e_cs": "J", "e_ct": "J",
    "harvested_energy": "J", "cap_voltage_rms": "V", "gd0": "m^3", "waviness": "1",
}


def glossary() -> dict:
    """Quantity name -> unit, from every place that defines one.

    Returns
    -------
    dict
        Name -> unit string (``"1"`` for a ratio).
    """
    from ..model.params import FIELDS
    from ..response.bench import BenchResult
    from ..response.harmonic import HarmonicResponse
    from ..response.random_road import ROUTE_UNITS, RandomRoadResponse

    out = {f.name: f.unit for f in FIELDS}
    for table in (HarmonicResponse.UNITS, RandomRoadResponse.UNITS, ROUTE_UNITS,
                  BenchResult.UNITS, EXTRA_UNITS):
        out.update({k: v for k, v in table.items() if v})
    return out


def units_of(document) -> dict:
    """The ``units`` map of a JSON document: each key (at any depth) the glossary or a
    suffix rule knows, with its unit.

    Parameters
    ----------
    document : dict or list
        A JSON-ready document.

    Returns
    -------
    dict
        Key -> unit, sorted by key.
    """
    table = glossary()
    found: dict = {}

    def walk(obj):
        if isinstance(obj, dict):
            for k, v in obj.items():
                if k in ("units", "null_reasons"):
                    continue
                key = str(k)
                unit = table.get(key)
                if unit is None:
                    unit = next((u for s, u in SUFFIX_UNITS if key.lower().endswith(s)), None)
                if unit is not None:
                    found.setdefault(key, unit)
                walk(v)
        elif isinstance(obj, (list, tuple)):
            for v in obj[:50]:
                walk(v)

    walk(document)
    return dict(sorted(found.items()))


def with_units_map(document: dict) -> dict:
    """``document`` with a ``units`` map: :func:`units_of` of its keys, the units the document
    gives itself kept over the glossary's.

    Parameters
    ----------
    document : dict

    Returns
    -------
    dict
        A new dict.
    """
    given = document.get("units") if isinstance(document.get("units"), dict) else {}
    return {**document, "units": {**units_of(document), **given}}
