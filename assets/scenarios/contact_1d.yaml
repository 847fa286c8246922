# The 1-D contact experiment of the cobot thesis, section 3.2: start 5 cm above the
# wooden block, reference held 2 cm inside it, 15 s. Every field not given here keeps
# the default of drakeloop.diagrams.scenario.Scenario.
setup: !ContactStation
  robot: arm6
  world: wood_block_table
  start_height: 0.05
  reference_depth: 0.02
  duration: 15.0
