"""What a model does under an excitation; each result a small labelled object.

- :mod:`~regensus.response.harmonic`: the quarter car's harmonic response (its closed form in
  :mod:`regensus.model`) and sweeps;
- :mod:`~regensus.response.random_road`: ISO 8608 random roads in the frequency domain, maps and
  routes;
- :mod:`~regensus.response.timedomain`, :mod:`~regensus.response.timedomain_vehicle`: the time
  domain, exact for sine segments and sampled roads, on any model;
- :mod:`~regensus.response.harvester`: the rectifier and supercapacitor on every motor;
- :mod:`~regensus.response.bench`, :mod:`~regensus.response.measured`: the bench protocol on
  any model's rig, and measured data against it;
- :mod:`~regensus.response.trip`: a vehicle driving a road profile;
- :mod:`~regensus.response.iso2631`: the ISO 2631-1 weighting, VDV and crest factor.
"""
