"""
The optimal damper frequency by frequency
=========================================

The exact optimum ``c_s*(f)`` of the ratio objective at each frequency, at the bench
protocol's amplitudes (15 mm up to 7 Hz, 5 mm above), with ``eta``, comfort and road holding
along it.
"""

import numpy as np

import regensus

schedule = regensus.schedule("quarter", np.linspace(0.5, 15, 60), weights="1hz")
fig = schedule.plot()
