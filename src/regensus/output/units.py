"""The units of the quantities regensus reports, for the ``units`` map of a JSON document.

The output names and their units are the one glossary's (:mod:`regensus.io.glossary`), the
parameters' their fields'; :func:`units_of` gives the ``units`` map of a JSON document: every
key of the document that they know, with its unit.
"""

from __future__ import annotations

#: units by the ending of a key, for keys no result class lists (``duration_s``, ...)
SUFFIX_UNITS = (("_wh", "Wh"), ("_kmh", "km/h"), ("_km", "km"), ("_hz", "Hz"), ("_s", "s"),
                ("_m", "m"), ("_j", "J"), ("_w", "W"), ("_n", "N"), ("_v", "V"))
#: keys of the reports that are not outputs of an analysis
EXTRA_UNITS = {
    "c_s_opt": "N·s/m", "c_s_exact": "N·s/m", "mean_p_out": "W", "mean_p_load": "W",
    "x_opt": "SI unit of each variable", "energy_motor_wh": "Wh", "energy_load_wh": "Wh",
    "duration_s": "s", "distance_km": "km", "speed_kmh": "km/h",
}


def glossary() -> dict:
    """Quantity name -> unit: the glossary's outputs, the parameters and the reports' keys.

    Returns
    -------
    dict
        Name -> unit string (``"1"`` for a ratio).
    """
    from ..io.glossary import OUTPUTS
    from ..model.params import FIELDS

    out = {f.name: f.unit for f in FIELDS}
    out.update({k: v[0] for k, v in OUTPUTS.items() if v[0]})
    out.update(EXTRA_UNITS)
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
