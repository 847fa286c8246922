# Sidecar for ../shared/data/hej90_actuator/*_exp.csv (Maxon HEJ-90 bench, 1 kHz;
# read there with --sidecar). Positions in rad, torques in N·m (the source's
# README_repo.md); posDes is the commanded position.
format: drakeloop-log/1
time: t
# The stamps of these files repeat and skip by rounding (261 times in PLC); the
# samples themselves are uniform at 1 kHz.
sample_period: 0.001
columns:
  posDes: {signal: hej90_joint/position_command, unit: rad, role: input}
  posAct: {signal: hej90_joint/position, unit: rad, role: measurement}
  velAct: {signal: hej90_joint/velocity, unit: rad/s, role: measurement}
  torAct: {signal: hej90_joint/effort, unit: N·m, role: measurement}
