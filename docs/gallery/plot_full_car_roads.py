"""
A full car on ISO 8608 roads
============================

The mean power of the four motors of the mid-size full car against speed, for road classes A
to D, from the spectral solution with the front-rear delay and the left-right coherence of an
isotropic road.
"""

import numpy as np
from matplotlib.figure import Figure

import regensus

car = regensus.model("full")
speeds = np.linspace(5, 35, 7)
fig = Figure(figsize=(6.4, 4.2))
ax = fig.subplots()
for road_class in "ABCD":
    power = regensus.random_road(car, road_class, speed=speeds, lines=1000).p_out
    ax.plot(3.6 * speeds, power, "o-", label=f"class {road_class}")
ax.set_yscale("log")
ax.set_xlabel("speed [km/h]")
ax.set_ylabel("mean power of the four motors [W]")
ax.grid(True, which="both", alpha=0.3)
ax.legend()
