"""
Identifying a motor and a tire from rig data
============================================

The synthetic rig points shipped in ``examples/`` (the paper's quarter car shaken at 16
frequencies, with three damper and load settings, and 1 % noise; labelled synthetic) fitted for
the motor's constants, its coil resistance and the tire's stiffness. The figure shows each
channel measured against fitted, and the residuals over their noise; the printout gives each
estimate with its 95 % interval and the harvested power on a class C road with the interval the
fit's uncertainty carries into it.
"""

from pathlib import Path

import regensus

root = Path(regensus.__file__).resolve().parents[2]
rig = regensus.model("quarter", R_L=5.0)  # the rows set c_s and R_L; 5 Ω for the prediction
r = regensus.identify(rig, root / "examples" / "synthetic_identification.csv",
                      fit=("k_e", "k_f", "R_m", "k_t"), noise="1%", profile=False)
for name, e in r.estimates.items():
    print(f"{name:4s} {e['value']:10.5g} {e['unit']:6s} 95 % [{e['ci95'][0]:.5g}, "
          f"{e['ci95'][1]:.5g}]")
p = r.propagate("C", speed=20.0, output="p_load", samples=200, seed=0)
print(f"p_load on class C at 20 m/s: {p['value']:.4g} W, 95 % [{p['sampled']['ci95'][0]:.4g}, "
      f"{p['sampled']['ci95'][1]:.4g}] W")
fig = r.plot()
