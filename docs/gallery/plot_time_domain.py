"""
The time domain (Fig. 5)
========================

The exact response of the quarter car to sine segments at 1, 4, 10 and 13 Hz (each with its
own tire damping): road, body acceleration and tire dynamic load.
"""

import regensus

sim = regensus.simulate(regensus.model("quarter", c_s=400.0),
                        "sine:1:0.015:5,sine:4:0.015:3,sine:10:0.005:2,sine:13:0.005:2")
fig = sim.plot()
