"""
A full car over a speed bump on a measured road
===============================================

The mid-size full car driven at 15 m/s along the synthetic class C OpenCRG road shipped in
``examples/``, over a round-top bump 8 cm high and 0.5 m long: the road under each wheel, the
motors' power and the cumulative energy.
"""

from pathlib import Path

import regensus
from regensus.roads.events import parse_event

root = Path(regensus.__file__).resolve().parents[2]
road = regensus.read_road(root / "examples" / "synthetic_class_c.crg", lateral=(0.775, -0.775))
trip = regensus.drive("full", road, speed=15.0, events=[parse_event("round:0.08:0.5@120")])
fig = trip.plot()
