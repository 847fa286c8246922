# The arm6 cobot in joint space: each joint under a cascaded position controller
# (u = kv·(kp·(q_ref − q) − v), effort = u, clipped at the joint's effort limit),
# tracking a three-tone multisine about a working pose. The gap demo hides
# friction in it and lets `drakeloop gap` find it.
setup: !JointStation
  robot: arm6/arm6.urdf
  controller:
    position_gain: [20.0, 20.0, 20.0, 20.0, 20.0, 20.0]
    velocity_gain: [100.0, 100.0, 60.0, 10.0, 10.0, 10.0]
    effort_gain: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    output_limit: [150.0, 150.0, 150.0, 28.0, 28.0, 28.0]
    output_unit: N·m
  reference:
    offset: [0.0, -1.2, 1.5, -1.5, -1.57, 0.0]
    amplitude: [0.5, 0.4, 0.4, 0.6, 0.6, 0.8]
    frequencies: [0.13, 0.37, 0.83]
  duration: 20.0
  time_step: 0.001
  controller_period: 0.001
