"""What the vehicle drives on.

- :mod:`~regensus.roads.signals`: sine segments, sweeps, bumps and sampled CSV roads in time;
- :mod:`~regensus.roads.profiles`: road profiles along the way (OpenCRG through pycrg, CSV
  tracks) and their seeded ISO 8608 realisations;
- :mod:`~regensus.roads.classify`: the ISO 8608 class of a measured profile;
- :mod:`~regensus.roads.events`: discrete events (bumps, potholes) on a profile.
"""
