"""The vehicle model layer: every linear vehicle as data, and the physics stated once.

- :mod:`~regensus.model.motor`: the linear motor, ``c_eq = k_e k_f / (R_m + R_L)`` and where its
  power goes;
- :mod:`~regensus.model.vehicles`: a vehicle as degrees of freedom with masses and elements
  (springs, hydraulic dampers, regenerative motors, tires with ``c_t = alpha f^beta``), each
  acting on a relative coordinate of the DOFs and the road; the built-in models ``quarter``,
  ``quarter_seat``, ``half`` and ``full`` and their presets;
- :mod:`~regensus.model.params`: the quarter car's parameter set ``Params`` and the glossary;
- :mod:`~regensus.model.tire`: the tire law ``c_t = alpha f^beta``, its policy and its fit;
- :mod:`~regensus.model.general`: the batched harmonic solve ``(K - w^2 M + j w C(f)) X = B U``
  with every element's power book, and the transfer to each wheel's road;
- :mod:`~regensus.model.loaded`: the equations with the motors as force sources, for a
  nonlinear electrical load;
- :mod:`~regensus.model.statespace`: A, B, C, D with named inputs and outputs, python-control
  and MATLAB/NumPy export.

The quarter car's closed form (:mod:`regensus.model.closed_form`) is its fast path and is
checked against the general solver. The response of any model to a random road is
:func:`regensus.response.random_road_vehicle.random_road_general` (also importable from here).
"""

from .general import GeneralResponse, harmonic_general
from .vehicles import MODELS, VehicleModel, model, model_names

__all__ = ["MODELS", "GeneralResponse", "VehicleModel", "harmonic_general", "model",
           "model_names"]


def __getattr__(name):
    """``random_road_general`` and its result, as in earlier releases: they live in the
    response floor (:mod:`regensus.response.random_road_vehicle`), imported on first use."""
    if name in ("random_road_general", "GeneralRandomResponse"):
        from ..response import random_road_vehicle

        return getattr(random_road_vehicle, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
