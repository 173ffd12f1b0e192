"""The vehicle model layer: every linear vehicle as data, and the physics stated once.

- :mod:`~regensus.model.motor`: the linear motor, ``c_eq = k_e k_f / (R_m + R_L)`` and where its
  power goes;
- :mod:`~regensus.model.vehicles`: a vehicle as degrees of freedom with masses and elements
  (springs, hydraulic dampers, regenerative motors, tires with ``c_t = alpha f^beta``), each
  acting on a relative coordinate of the DOFs and the road; the built-in models ``quarter``,
  ``quarter_seat``, ``half`` and ``full`` and their presets;
- :mod:`~regensus.model.general`: the batched harmonic solve ``(K - w^2 M + j w C(f)) X = B U``
  with every element's power book, and the multi-input spectral response to a random road;
- :mod:`~regensus.model.statespace`: A, B, C, D with named inputs and outputs, python-control
  and MATLAB/NumPy export.

The quarter car's closed form (:mod:`regensus.harmonic`) is its fast path and is checked against
the general solver.
"""

from .general import GeneralResponse, harmonic_general, random_road_general
from .vehicles import MODELS, VehicleModel, model, model_names

__all__ = ["MODELS", "GeneralResponse", "VehicleModel", "harmonic_general", "model",
           "model_names", "random_road_general"]
