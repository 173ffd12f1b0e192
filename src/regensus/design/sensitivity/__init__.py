"""Sensitivity of the energy efficiency (and comfort, road holding) to the parameters, on any
model: Sec. 3.2 and Fig. 3 of the paper and beyond.

- :func:`one_at_a_time`: ``eta(f)`` at several levels of one parameter, the others held
  (Fig. 3; :mod:`~regensus.design.sensitivity.oat`);
- :func:`elasticities`: local elasticities ``S_p(f) = (p / y) dy/dp``, exact by the complex
  step on the quarter car's closed form, by central differences of the general solve on every
  other model (:mod:`~regensus.design.sensitivity.local`);
- :func:`sobol`: global first-order and total Sobol indices over parameter ranges, with
  SALib's Saltelli sampling and bootstrap confidence intervals
  (:mod:`~regensus.design.sensitivity.sobol`);
- :func:`paper_claims`: the paper's statements about Fig. 3, computed true or false
  (:mod:`~regensus.design.sensitivity.claims`).
"""

from .claims import paper_claims
from .local import LocalSensitivity, elasticities
from .oat import OATResult, default_parameters, one_at_a_time
from .sobol import (
    SobolResult,
    check_ranges,
    default_ranges,
    load_ranges,
    sobol,
    sobol_analyze,
    sobol_sample,
)

__all__ = ["LocalSensitivity", "OATResult", "SobolResult", "check_ranges", "default_parameters",
           "default_ranges", "elasticities", "load_ranges", "one_at_a_time", "paper_claims",
           "sobol", "sobol_analyze", "sobol_sample"]
