"""regensus: analysis and optimisation of hybrid energy-regenerative suspensions.

A quarter car with a hydraulic damper and a linear electromagnetic motor/generator in parallel,
after the paper "Parameter sensitivity analysis and optimization of vibration energy of a hybrid
energy-regenerative suspension", and beyond it (the README states the model and every reading
of the paper).

The package is built in floors, each importing only from those below it: ``io`` (errors, work
limits, files, the labelled result base), ``model`` (parameters, the tire law, the motor, the
vehicle models and their solvers), ``roads``, ``response`` (what a model does under an
excitation), ``design`` (sensitivity, optimisation, exploration), ``output`` (figures, reports,
the paper's study) and ``cli``. The flat names of earlier releases (``regensus.harmonic``, ...)
still import, as the moved modules themselves (:mod:`regensus._aliases`).
"""

from . import _aliases
from .io.errors import ExtrapolationWarning, RegensusInputError
from .model.params import FIELDS, Params, load, preset, preset_names
from .model.tire import TireFit, fit_tire_damping, tire_damping
from .response.harmonic import HarmonicResponse, harmonic_response

try:  # one home for the version: pyproject.toml, read from the installed metadata
    from importlib.metadata import PackageNotFoundError, version

    __version__ = version("regensus")
except PackageNotFoundError:  # pragma: no cover - run from a source tree without installing
    __version__ = "0+unknown"

_aliases.install()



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
