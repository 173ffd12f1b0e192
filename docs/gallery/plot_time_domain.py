"""
The time domain (Fig. 5)
========================

The exact response of the quarter car to sine segments at 1, 4, 10 and 13 Hz (each with its
own tire damping): road, body acceleration and tire dynamic load.
"""

import regensus
from regensus.roads.signals import parse_road
from regensus.response.timedomain import simulate_segments

sim = simulate_segments(regensus.preset("paper").replace(c_s=400.0),
                        parse_road("sine:1:0.015:5,sine:4:0.015:3,sine:10:0.005:2,"
                                   "sine:13:0.005:2"))
fig = sim.plot()
