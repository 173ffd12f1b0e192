"""What a model does under an excitation; each result a small labelled object.

- :mod:`~regensus.response.harmonic`: the steady response of any model to a harmonic road (the
  quarter car's closed form in :mod:`regensus.model`), and sweeps;
- :mod:`~regensus.response.random_road`: ISO 8608 random roads in the frequency domain, with
  :mod:`~regensus.response.spectral` (the spectral grid and its refinement) and
  :mod:`~regensus.response.multi_input` (the general path's integrals, designs in blocks);
- :mod:`~regensus.response.route`: segments of road driven one after the other;
- :mod:`~regensus.response.periodic`: a measured profile's periodic steady state, line by line;
- :mod:`~regensus.response.books`: the power books every response keeps;
- :mod:`~regensus.response.timedomain`: the time domain, exact for sine segments and sampled
  roads, on any model;
- :mod:`~regensus.response.harvester` (and its compiled right-hand side
  :mod:`~regensus.response.bridge_compiled`): the rectifier and supercapacitor on every motor;
- :mod:`~regensus.response.protocol`, :mod:`~regensus.response.bench`,
  :mod:`~regensus.response.measured`, :mod:`~regensus.response.rig`: the bench protocol as data,
  run on any model's rig, measured data against it, and harmonic rig points;
- :mod:`~regensus.response.trip`, :mod:`~regensus.response.trip_road`: a vehicle driving a road
  profile, and the road it meets;
- :mod:`~regensus.response.iso2631`: the ISO 2631-1 weighting, VDV and crest factor;
- :mod:`~regensus.response.control`: the motors' currents set by a control law;
- :mod:`~regensus.response.nonlinear`: tire lift-off, stops and nonlinear dampers as switched
  exact regimes.
"""
