# The machine neither locomotion policy trained on (the ANYmal slides' test, from
# simulation to another simulation): ANYmal C on the actuator net, its links' masses
# 15-25 % off (the training drew within 15 %), centres of mass 2.4-4 cm off (2 cm),
# joint origins 2.4-4 cm off (2 cm), and the state sensed 5 ms late (none in training).
# Give the net: --set actuator_model=DIR (`drakeloop actuator-net train --anymal ...`).
setup: !QuadrupedStation
  actuator: actuator_net
  actuator_model: ""
  mass_spread: 0.25
  com_spread: 0.04
  joint_spread: 0.04
  spread_floor: 0.6
  sensing_delay: 0.005
