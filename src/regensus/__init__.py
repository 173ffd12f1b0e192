"""regensus: analysis and optimisation of hybrid energy-regenerative suspensions.

A quarter car with a hydraulic damper and a linear electromagnetic motor/generator in parallel,
after the paper "Parameter sensitivity analysis and optimization of vibration energy of a hybrid
energy-regenerative suspension", and beyond it (the README states the model and every reading
of the paper).
"""

from .errors import ExtrapolationWarning, RegensusInputError
from .harmonic import HarmonicResponse, harmonic_response
from .params import FIELDS, Params, load, preset, preset_names
from .tire import TireFit, fit_tire_damping, tire_damping

try:  # one home for the version: pyproject.toml, read from the installed metadata
    from importlib.metadata import PackageNotFoundError, version

    __version__ = version("regensus")
except PackageNotFoundError:  # pragma: no cover - run from a source tree without installing
    __version__ = "0+unknown"



def to_statespace(model, frequency: float = 10.0, policy: str = "warn"):
    """The vehicle model as a ``control.StateSpace`` with named inputs and outputs (see
    :func:`regensus.model.statespace.to_statespace`; needs ``regensus[control]``)."""
    from .model.statespace import to_statespace as _to_statespace

    return _to_statespace(model, frequency, policy)


__all__ = [
    "FIELDS",
    "ExtrapolationWarning",
    "HarmonicResponse",
    "Params",
    "RegensusInputError",
    "TireFit",
    "fit_tire_damping",
    "harmonic_response",
    "load",
    "preset",
    "preset_names",
    "tire_damping",
    "to_statespace",
]
