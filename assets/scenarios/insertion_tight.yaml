# Peg-in-hole insertion, the harder variant (issue 22): insertion.yaml with 0.1 mm
# radial clearance instead of 0.5 mm and 20 s for the search (the same arm, peg,
# fixture, nominal insertion and randomisation).
# Every field not given here keeps the default of
# drakeloop.diagrams.insertion.insertion_station.InsertionStation.
setup: !InsertionStation
  robot: arm6_peg
  hole:
    position: [0.45, 0.13]
    offset_x: 0.0
    offset_y: 0.0
    clearance: 0.0001
  start_height: 0.02
  success_depth: 0.02
  force_limit: 40.0
  duration: 20.0
# Drawn for each episode of `drakeloop insertion eval` and of training (the issue's
# ranges): where the hole really is (±2 mm about where the arm believes it), the
# fixture's stiffness (±30 %) and its friction, the peg's mass (±15 %) and centre of
# mass (±2 cm; the controller keeps the URDF's).
randomise:
  hole.offset_x: !Uniform {low: -0.002, high: 0.002}
  hole.offset_y: !Uniform {low: -0.002, high: 0.002}
  fixture.hydroelastic_modulus: !Uniform {low: 0.7e+9, high: 1.3e+9}
  fixture.friction: !LogUniform {low: 0.2, high: 0.5}
  peg.mass_scale: !Uniform {low: 0.85, high: 1.15}
  peg.com_offset_x: !Uniform {low: -0.02, high: 0.02}
  peg.com_offset_y: !Uniform {low: -0.02, high: 0.02}
  peg.com_offset_z: !Uniform {low: -0.02, high: 0.02}
