"""The vehicle model layer: every linear vehicle as data, and the physics stated once.

- :mod:`~regensus.model.params`: the glossary of parameters and the quarter car's ``Params``;
- :mod:`~regensus.model.presets`: parameter sets as data (the package's presets, a user's
  vehicle file);
- :mod:`~regensus.model.tire`: the tire law ``c_t = alpha f^beta``, its policy and its fit;
- :mod:`~regensus.model.motor`: the linear motor, ``c_eq = k_e k_f / (R_m + R_L)`` and where
  its power goes;
- :mod:`~regensus.model.vehicles`: a vehicle as degrees of freedom with masses and elements,
  each acting on a relative coordinate of the DOFs and the road; the built-in models
  ``quarter``, ``quarter_seat``, ``half``, ``half_seat`` and ``full`` (:func:`model`,
  :func:`as_model`);
- :mod:`~regensus.model.solve`: the batched harmonic solve ``(K - w^2 M + j w C(f)) X = B U``
  with every element's power book, and the transfer to each wheel's road;
- :mod:`~regensus.model.quarter`: where a model chooses its fast path (the quarter car's
  closed form, :mod:`~regensus.model.closed_form`);
- :mod:`~regensus.model.loaded`: the equations with the motors as force sources, for a
  nonlinear electrical load;
- :mod:`~regensus.model.statespace`: A, B, C, D with named inputs and outputs, python-control
  and MATLAB/NumPy export.
"""

from .catalogue import MODELS, as_model, load_model, model, model_names
from .vehicles import VehicleModel

__all__ = ["MODELS", "VehicleModel", "as_model", "load_model", "model", "model_names"]
