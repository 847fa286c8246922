# Sidecar for ../shared/data/emps/DATA_EMPS.mat and DATA_EMPS_PULSES.mat (read
# there with --sidecar; the data is never copied). The drive logs its controller
# output vir (V); the force is gtau·vir, gtau stored in the same file.
format: drakeloop-log/1
time: t
columns:
  qm: {signal: cart_joint/position, unit: m, role: measurement}
  qg: {signal: cart_joint/position_reference, unit: m, role: input}
  vir: {signal: cart_joint/effort, unit: N, role: measurement, scale: gtau}
