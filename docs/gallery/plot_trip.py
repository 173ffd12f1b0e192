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
from regensus.model import model
from regensus.roads.profiles import read_road
from regensus.response.trip import drive

root = Path(regensus.__file__).resolve().parents[2]
car = model("full")
road = read_road(root / "examples" / "synthetic_class_c.crg", lateral=(0.775, -0.775))
trip = drive(car, road, speed=15.0, events=[parse_event("round:0.08:0.5@120")])
fig = trip.plot()
