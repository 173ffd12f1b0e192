"""
The optimal damper frequency by frequency
=========================================

The exact optimum ``c_s*(f)`` of the ratio objective at each frequency, at the bench
protocol's amplitudes (15 mm up to 7 Hz, 5 mm above), with ``eta``, comfort and road holding
along it.
"""

import numpy as np

import regensus
from regensus.design.optimize import damping_schedule

schedule = damping_schedule(regensus.preset("paper"), np.linspace(0.5, 15, 60))
fig = schedule.plot()
