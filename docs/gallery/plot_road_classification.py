"""
ISO 8608 classification of a road profile
=========================================

A seeded class C realisation on two wheel tracks, written to OpenCRG and read back through
pycrg, then classified: the spatial PSD (Welch), its third-octave band means, the fitted
line ``G_d(n0) (n / n0)^-w`` and the class limits.
"""

import tempfile
from pathlib import Path

from regensus.roads.classify import classify
from regensus.roads.crg import read_crg, write_crg
from regensus.roads.profiles import realise_profile

road = realise_profile("C", length=1000.0, spacing=0.1, seed=1, tracks=2)
with tempfile.TemporaryDirectory() as tmp:
    path = Path(tmp) / "synthetic_class_c.crg"
    write_crg(road, path, comment="SYNTHETIC ISO 8608 class C road")
    back = read_crg(path, lateral=(0.75, -0.75))
result = classify(back)
fig = result.plot()
