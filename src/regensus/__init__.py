"""regensus: hybrid energy-regenerative vehicle suspensions, analysed and optimised.

A hydraulic damper and a linear electromagnetic motor/generator in parallel, in a quarter car
(the paper's) and in whole vehicles (a seat, a half car, a full car), on harmonic, ISO 8608 and
measured roads. Every analysis is one function of a model and an excitation, with its options
keyword-only, named as the command line's::

    import regensus

    car = regensus.model("full", c_s=1800.0)            # a model, a name or a Params set
    r = regensus.random_road(car, "C", speed=22.0)       # any model, any analysis
    r.p_load, r.eta, r.body_acc_wk_rms

The model chooses its fast path (the quarter car's closed form); ``solver="general"`` forces
the general solve. The package is built in floors, each importing only from those below:
``io``, ``model`` and ``roads``, ``response``, ``design``, ``output``, ``cli``.
"""

from .io.errors import ExtrapolationWarning, LinearisedWarning, RegensusInputError
from .io.version import __version__ as __version__  # pyproject.toml's, installed

# ``regensus.model`` is the function (the subpackage stays ``regensus.model`` to the importer):
# bound here, after the subpackage has loaded, so that no later import rebinds it
from .model.catalogue import as_model, load_model, model, model_names
from .model.vehicles import VehicleModel

#: the public names and the module each comes from, imported on first use (``import regensus``
#: stays light: SciPy's integrators and optimisers load with the verb that needs them)
_HOMES = {
    ".design.objective": ("Constraints",),
    ".design.optimize": ("optimize",),
    ".design.explore": ("explore",),
    ".design.identify": ("identify",),
    ".design.schedule": ("schedule",),
    ".design.pareto": ("pareto_front",),
    ".design.sensitivity": ("elasticities", "one_at_a_time", "sobol"),
    ".model.params": ("FIELDS", "Params", "load", "preset", "preset_names"),
    ".model.statespace": ("to_statespace",),
    ".model.tire": ("TireFit", "fit_tire_damping", "tire_damping"),
    ".response.bench": ("bench",),
    ".response.protocol": ("Protocol",),
    ".response.control": ("Converter",),
    ".response.control.compare": ("control",),
    ".response.harmonic": ("HarmonicResponse", "harmonic", "sweep"),
    ".response.harvester": ("Supercap",),
    ".response.measured": ("compare",),
    ".response.random_road": ("RandomRoadResponse", "random_road"),
    ".response.route": ("load_route", "route"),
    ".response.timedomain": ("Simulation", "simulate"),
    ".response.trip": ("drive",),
    ".response.trip_road": ("load_speed_trace",),
    ".roads.classify": ("classify",),
    ".roads.profiles": ("read_road",),
}
_HOME_OF = {name: module for module, names in _HOMES.items() for name in names}


def __getattr__(name: str):
    module = _HOME_OF.get(name)
    if module is None:
        raise AttributeError(f"module 'regensus' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value  # the next lookup is a plain attribute
    return value


def __dir__():
    return sorted(set(globals()) | set(_HOME_OF))


__all__ = [
    "FIELDS",
    "Constraints",
    "ExtrapolationWarning",
    "LinearisedWarning",
    "HarmonicResponse",
    "Params",
    "Protocol",
    "RandomRoadResponse",
    "RegensusInputError",
    "Simulation",
    "Supercap",
    "TireFit",
    "VehicleModel",
    "as_model",
    "bench",
    "classify",
    "compare",
    "control",
    "Converter",
    "drive",
    "elasticities",
    "explore",
    "fit_tire_damping",
    "harmonic",
    "identify",
    "load",
    "load_model",
    "load_route",
    "load_speed_trace",
    "model",
    "model_names",
    "one_at_a_time",
    "optimize",
    "pareto_front",
    "preset",
    "preset_names",
    "random_road",
    "read_road",
    "route",
    "schedule",
    "simulate",
    "sobol",
    "sweep",
    "tire_damping",
    "to_statespace",
]
