# The 1-D contact experiment (contact_1d.yaml) on a surface the controller does not
# know exactly: `drakeloop tune contact-1d --randomise contact_1d_randomised` tunes
# the expected cost over these draws (one per repeat, the same for every point).
# The ranges are ours: the surface's contact stiffness ±30 % (the insertion
# issue's contact-stiffness range), its dissipation ±50 %, its friction.
setup: !ContactStation
  robot: arm6
  world: wood_block_table
  start_height: 0.05
  reference_depth: 0.02
  duration: 15.0
randomise:
  contact.stiffness: !Uniform {low: 0.7e+5, high: 1.3e+5}
  contact.dissipation: !Uniform {low: 5.0, high: 15.0}
  contact.friction: !LogUniform {low: 0.25, high: 0.6}
