# The Neato runs of ../shared/data/neato_diffdrive/data_nov12_milli.mat, commanded
# wheel speeds (each held until the next command): `drakeloop gap --scenario neato
# --log .../data_nov12_milli.mat --sidecar <this>`. The pose (a motion-capture
# fix) only at the start and end.
format: drakeloop-log/1
record: dataCommVel
time: tArray
columns:
  vlArray: {signal: left_wheel/ground_speed, unit: m/s, role: input}
  vrArray: {signal: right_wheel/ground_speed, unit: m/s, role: input}
  startPose[0]: {signal: base/x, unit: m, role: measurement, at: first}
  startPose[1]: {signal: base/y, unit: m, role: measurement, at: first}
  startPose[2]: {signal: base/yaw, unit: rad, role: measurement, at: first}
  finalPose[0]: {signal: base/x, unit: m, role: measurement, at: last}
  finalPose[1]: {signal: base/y, unit: m, role: measurement, at: last}
  finalPose[2]: {signal: base/yaw, unit: rad, role: measurement, at: last}
