# The gear stage (issue 22's stretch variant): arm6 with a sun gear on its flange,
# 2 cm above three planets that turn freely on their pins (pin gears: 10 pins of
# 1.2 mm radius on 10 mm pitch radii, 0.5 mm radial play, compliant hydroelastic
# planets), under the impedance loop; the nominal insertion moves down, presses and
# searches on a spiral about the believed centre, as for the peg, and turns the sun
# to and fro about its axis (±0.05 rad at 2 Hz) so that pins landing on pins walk
# into the gaps and turn the planets into mesh; 20 s for it, as the tight peg has.
# Every field not given here keeps the default of
# drakeloop.diagrams.insertion.insertion_station.InsertionStation.
setup: !InsertionStation
  robot: arm6_gear
  part: sun_gear
  hole:
    position: [0.45, 0.13]
    offset_x: 0.0
    offset_y: 0.0
  gear:
    sun_pitch_radius: 0.010
    sun_pins: 10
    planet_pins: 10
    pin_radius: 0.0012
    clearance: 0.0005
    planet_turn: 0.0
  search:
    wiggle_angle: 0.05
    wiggle_frequency: 2.0
  start_height: 0.02
  success_depth: 0.02
  force_limit: 40.0
  duration: 20.0
# Drawn for each episode of `drakeloop insertion eval` and of training: how the
# planets stand (any phase), and the peg's ranges of the issue: where the carrier
# really is (±2 mm about where the arm believes it), the planets' stiffness (±30 %)
# and friction, the sun's mass (±15 %) and centre of mass (±2 cm; the controller
# keeps the URDF's).
randomise:
  gear.planet_turn: !Uniform {low: 0.0, high: 1.0}
  hole.offset_x: !Uniform {low: -0.002, high: 0.002}
  hole.offset_y: !Uniform {low: -0.002, high: 0.002}
  fixture.hydroelastic_modulus: !Uniform {low: 0.7e+9, high: 1.3e+9}
  fixture.friction: !LogUniform {low: 0.2, high: 0.5}
  peg.mass_scale: !Uniform {low: 0.85, high: 1.15}
  peg.com_offset_x: !Uniform {low: -0.02, high: 0.02}
  peg.com_offset_y: !Uniform {low: -0.02, high: 0.02}
  peg.com_offset_z: !Uniform {low: -0.02, high: 0.02}
