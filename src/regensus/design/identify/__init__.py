"""Parameter identification from bench measurements: the model's named parameters fitted to
harmonic bench points, with their uncertainty and what the data cannot separate.

Each bench point is a sine of frequency ``f`` and amplitude ``Z`` at the rig's input, with the
damper ``c_s`` and the motor's load ``R_L`` it was run at, and the harmonic steady-state RMS
values measured there (``regensus formats measured``; any of ``body_acc_rms`` [m/s^2],
``tire_load_rms`` [N], ``stroke_rms`` [m], ``current_rms`` [A], ``voltage_rms`` [V] across the
load and ``power_mean`` [W] to it). The model's prediction of each is the harmonic response's
(the quarter car's closed form); the motor's current is ``k_e`` times the stroke velocity over
``R_m + R_L``.

The fit minimises ``sum ((prediction - measurement) / sigma)^2`` over the fitted parameters
(in their logarithms, within the glossary's ranges) by SciPy's trust-region least squares from
several seeded starts, ``sigma`` each channel's noise, given or estimated from repeated points.
Its uncertainty is the linearised one, ``cov = (J^T J)^-1`` of the weighted residuals' Jacobian
``J`` (scaled by the reduced chi-square when the noise was estimated), with 95 % intervals; the
profile likelihood's intervals (every other parameter re-fitted along each) stand beside them.
Identifiability is the rank of ``J`` in the logarithms: a singular direction is a combination
of parameters the data cannot see, named where the physics names it (``k_e k_f / (R_m +
R_L)``), and the candidate measurements that would raise the rank are tried and listed.
"""

from ...response.rig import CHANNELS, BenchPoints, load_bench_points, predict, unit_of
from .fit import identify
from .result import Identification

__all__ = ["BenchPoints", "load_bench_points", "identify", "Identification", "CHANNELS",
           "predict", "unit_of"]
