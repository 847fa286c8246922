# The PneuNet soft quadruped of the MBRL walking seed on flat ground, its valves
# switched every 0.35 s: every field keeps the default of
# drakeloop.diagrams.quadruped.soft_quadruped_loop.SoftQuadrupedStation (numbers' sources in
# assets/soft_quadruped/README.md).
setup: !SoftQuadrupedStation
  {}
