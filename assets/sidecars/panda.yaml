# Sidecar for the Panda's exciting trajectory, the folder ../shared/data/panda
# (read there with --sidecar). Text files, one value a line, seven a sample
# (joint 1 first); stamps jitter around 1 ms. Positions and velocities are
# libfranka's q and dq, measured on the link (link_position: the gear's twist
# cannot show in them; the motor's are theta, not logged); the torques are the
# joint torque sensors' tau_J (sensed_effort: after the drive, so actuator effects
# cannot show in them either). Gaz et al., RA-L 2019.
format: drakeloop-log/1
time: time
text:
  time: {file: exciting_traj_time.txt}
  positions: {file: exciting_traj_positions.txt, per_sample: 7}
  velocities: {file: exciting_traj_velocity.txt, per_sample: 7}
  torques: {file: exciting_traj_torques.txt, per_sample: 7}
columns:
  "positions[0]": {signal: panda_joint1/link_position, unit: "rad", role: measurement}
  "velocities[0]": {signal: panda_joint1/link_velocity, unit: "rad/s", role: measurement}
  "torques[0]": {signal: panda_joint1/sensed_effort, unit: "N·m", role: measurement}
  "positions[1]": {signal: panda_joint2/link_position, unit: "rad", role: measurement}
  "velocities[1]": {signal: panda_joint2/link_velocity, unit: "rad/s", role: measurement}
  "torques[1]": {signal: panda_joint2/sensed_effort, unit: "N·m", role: measurement}
  "positions[2]": {signal: panda_joint3/link_position, unit: "rad", role: measurement}
  "velocities[2]": {signal: panda_joint3/link_velocity, unit: "rad/s", role: measurement}
  "torques[2]": {signal: panda_joint3/sensed_effort, unit: "N·m", role: measurement}
  "positions[3]": {signal: panda_joint4/link_position, unit: "rad", role: measurement}
  "velocities[3]": {signal: panda_joint4/link_velocity, unit: "rad/s", role: measurement}
  "torques[3]": {signal: panda_joint4/sensed_effort, unit: "N·m", role: measurement}
  "positions[4]": {signal: panda_joint5/link_position, unit: "rad", role: measurement}
  "velocities[4]": {signal: panda_joint5/link_velocity, unit: "rad/s", role: measurement}
  "torques[4]": {signal: panda_joint5/sensed_effort, unit: "N·m", role: measurement}
  "positions[5]": {signal: panda_joint6/link_position, unit: "rad", role: measurement}
  "velocities[5]": {signal: panda_joint6/link_velocity, unit: "rad/s", role: measurement}
  "torques[5]": {signal: panda_joint6/sensed_effort, unit: "N·m", role: measurement}
  "positions[6]": {signal: panda_joint7/link_position, unit: "rad", role: measurement}
  "velocities[6]": {signal: panda_joint7/link_velocity, unit: "rad/s", role: measurement}
  "torques[6]": {signal: panda_joint7/sensed_effort, unit: "N·m", role: measurement}
