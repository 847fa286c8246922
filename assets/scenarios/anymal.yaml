# ANYmal C (assets/anymal_c, the maker's URDF) on flat ground, its twelve joints
# driven to the policy's position targets by the ideal actuator: every field keeps
# the default of drakeloop.diagrams.quadruped.quadruped_station.QuadrupedStation.
# `--set actuator=actuator_net --set actuator_model=DIR` puts the actuator net in
# (DIR from `drakeloop actuator-net train --anymal ../shared/data/anymal_actuator`).
setup: !QuadrupedStation
  {}
