# EMPS axis, the nominal model of the gap workflow (see assets/emps/README.md).
# Controller constants are the scalars stored in ../shared/data/emps/DATA_EMPS.mat
# (kp, kv, gtau; tests/optimisation/test_gap_emps.py checks they agree), the
# saturation is the ±10 V of EMPS_Description.pdf.
setup: !JointStation
  robot: emps/emps.urdf
  gravity: [0.0, 0.0, -9.81]
  controller:
    position_gain: [160.18]
    velocity_gain: [243.45]
    effort_gain: [35.15065188248547]
    output_limit: [10.0]
    output_unit: V
  duration: 24.84
  time_step: 0.001
  controller_period: 0.001
