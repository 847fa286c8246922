# Sidecar for ../shared/data/kuka_lwr4/measurements_*.npz (read there with
# --sidecar). Positions, velocities and accelerations are logged (filtered at
# 8 Hz by the source); torques are the joint torque sensors (sensed_effort:
# the torque after the drive, so actuator effects cannot show in it).
format: drakeloop-log/1
time: times
columns:
  "positions[0]": {signal: lwr_0_joint/position, unit: "rad", role: measurement}
  "velocities[0]": {signal: lwr_0_joint/velocity, unit: "rad/s", role: measurement}
  "accelerations[0]": {signal: lwr_0_joint/acceleration, unit: "rad/s²", role: measurement}
  "torques[0]": {signal: lwr_0_joint/sensed_effort, unit: "N·m", role: measurement}
  "target_positions[0]": {signal: lwr_0_joint/position_reference, unit: "rad", role: input}
  "positions[1]": {signal: lwr_1_joint/position, unit: "rad", role: measurement}
  "velocities[1]": {signal: lwr_1_joint/velocity, unit: "rad/s", role: measurement}
  "accelerations[1]": {signal: lwr_1_joint/acceleration, unit: "rad/s²", role: measurement}
  "torques[1]": {signal: lwr_1_joint/sensed_effort, unit: "N·m", role: measurement}
  "target_positions[1]": {signal: lwr_1_joint/position_reference, unit: "rad", role: input}
  "positions[2]": {signal: lwr_2_joint/position, unit: "rad", role: measurement}
  "velocities[2]": {signal: lwr_2_joint/velocity, unit: "rad/s", role: measurement}
  "accelerations[2]": {signal: lwr_2_joint/acceleration, unit: "rad/s²", role: measurement}
  "torques[2]": {signal: lwr_2_joint/sensed_effort, unit: "N·m", role: measurement}
  "target_positions[2]": {signal: lwr_2_joint/position_reference, unit: "rad", role: input}
  "positions[3]": {signal: lwr_3_joint/position, unit: "rad", role: measurement}
  "velocities[3]": {signal: lwr_3_joint/velocity, unit: "rad/s", role: measurement}
  "accelerations[3]": {signal: lwr_3_joint/acceleration, unit: "rad/s²", role: measurement}
  "torques[3]": {signal: lwr_3_joint/sensed_effort, unit: "N·m", role: measurement}
  "target_positions[3]": {signal: lwr_3_joint/position_reference, unit: "rad", role: input}
  "positions[4]": {signal: lwr_4_joint/position, unit: "rad", role: measurement}
  "velocities[4]": {signal: lwr_4_joint/velocity, unit: "rad/s", role: measurement}
  "accelerations[4]": {signal: lwr_4_joint/acceleration, unit: "rad/s²", role: measurement}
  "torques[4]": {signal: lwr_4_joint/sensed_effort, unit: "N·m", role: measurement}
  "target_positions[4]": {signal: lwr_4_joint/position_reference, unit: "rad", role: input}
  "positions[5]": {signal: lwr_5_joint/position, unit: "rad", role: measurement}
  "velocities[5]": {signal: lwr_5_joint/velocity, unit: "rad/s", role: measurement}
  "accelerations[5]": {signal: lwr_5_joint/acceleration, unit: "rad/s²", role: measurement}
  "torques[5]": {signal: lwr_5_joint/sensed_effort, unit: "N·m", role: measurement}
  "target_positions[5]": {signal: lwr_5_joint/position_reference, unit: "rad", role: input}
  "positions[6]": {signal: lwr_6_joint/position, unit: "rad", role: measurement}
  "velocities[6]": {signal: lwr_6_joint/velocity, unit: "rad/s", role: measurement}
  "accelerations[6]": {signal: lwr_6_joint/acceleration, unit: "rad/s²", role: measurement}
  "torques[6]": {signal: lwr_6_joint/sensed_effort, unit: "N·m", role: measurement}
  "target_positions[6]": {signal: lwr_6_joint/position_reference, unit: "rad", role: input}
