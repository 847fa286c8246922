# Peg-in-hole insertion (issue 22): arm6 with a 20 mm peg on its flange, 2 cm above
# a 0.5 mm-clearance hole in a compliant fixture (hydroelastic contact), under the
# impedance loop; the nominal insertion moves down, presses and searches on a spiral.
# Every field not given here keeps the default of
# drakeloop.diagrams.insertion_station.InsertionStation.
setup: !InsertionStation
  robot: arm6_peg
  hole:
    position: [0.45, 0.13]
    offset: [0.0, 0.0]
    clearance: 0.0005
  start_height: 0.02
  success_depth: 0.02
  force_limit: 40.0
  duration: 12.0
