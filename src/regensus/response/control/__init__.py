"""Controlled regenerative suspensions: the motors' currents set by a control law through a
converter, on any model, exact between the control samples and with exact energy books.

- :mod:`~regensus.response.control.laws`: passive, load matching, skyhook, groundhook, hybrid
  (continuous and on-off) and LQR, each a linear form of the sampled state;
- :mod:`~regensus.response.control.converter`: the semi-active or active converter's limits and
  losses;
- :mod:`~regensus.response.control.run`: the run, one matrix exponential per control step;
- :mod:`~regensus.response.control.compare`: the laws side by side on the same roads.
"""

from .converter import Converter
from .laws import LAWS, Law, law, parse_law
from .run import CONTROL_RATE, controlled

__all__ = ["CONTROL_RATE", "Converter", "LAWS", "Law", "controlled", "law", "parse_law"]
