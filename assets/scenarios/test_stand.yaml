# The single-joint test stand (assets/test_stand/README.md) under a stiff cascaded
# position controller, tracking a three-tone multisine. Hidden-effect tests and
# actuator-net data collection start from it.
setup: !JointStation
  robot: test_stand/test_stand.urdf
  controller:
    position_gain: [40.0]
    velocity_gain: [8.0]
    effort_gain: [1.0]
    output_limit: [40.0]
    output_unit: N·m
  reference:
    offset: [0.3]
    amplitude: [0.6]
    frequencies: [0.23, 0.61, 1.37]
  duration: 20.0
  time_step: 0.001
  controller_period: 0.001
