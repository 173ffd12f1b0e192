"""
Energy efficiency against frequency
===================================

How much of the vibration energy the motor takes, ``eta = P_out / (P_cs + P_ct + P_out)``,
across the excitation frequency, for four hydraulic dampers of the paper's quarter car.
"""

import numpy as np

import regensus

grid = regensus.sweep("quarter", np.linspace(0.5, 15, 300), c_s=[200.0, 400.0, 1000.0, 2000.0])
fig = grid.plot()
