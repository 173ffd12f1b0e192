"""
Sensitivity of eta to each parameter (Fig. 3)
=============================================

``eta(f)`` at five levels (-40 % to +40 %) of each structural parameter, the others at
Table 1, and the exact elasticities of ``eta`` to all ten parameters.
"""

import numpy as np

import regensus

p = regensus.preset("paper")
f = np.linspace(0.5, 15, 300)
fig = regensus.one_at_a_time(p, f).plot()

# %%
# The exact elasticities ``(p / eta) d eta / dp`` by the complex-step derivative:
fig_local = regensus.elasticities(p, f).plot()
