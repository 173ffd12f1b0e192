"""Nonlinear suspensions in the time domain: tire lift-off, bump and rebound stops, asymmetric
and digressive dampers (:mod:`regensus.model.nonlinear`), run as switched exact regimes with
located events and exact energy books (:mod:`~regensus.response.nonlinear.run`)."""

from .run import is_nonlinear, run_switched, switched

__all__ = ["switched", "run_switched", "is_nonlinear"]
