# arm6 on a 0.5 m pedestal swings a paddle on its flange through a ball on a tee
# ("hit ball precisely", Schaal's slides 30 and 39). The swing is a joint-space
# movement primitive imitated from a minimum-jerk demonstration from `start` to
# `swing_end`; that demonstration lands the ball 0.22 m from the target, and
# `drakeloop dmp improve --task strike` varies the weights of the pan (0) and
# wrist 3 (5) joints until it lands there.
setup: !StrikeStation
  robot: arm6/arm6.urdf
  pedestal_height: 0.5
  tee: [-0.62, -0.24, 0.66]
  target: [-0.33, -1.1]
  start: [-0.7, -1.2, 1.5, -1.9, -1.57, 0.0]
  swing_end: [0.6, -1.2, 1.5, -1.9, -1.57, 0.0]
  swing_duration: 0.8
  weights_per_joint: 8
  improved_joints: [0, 5]
  exploration: 0.1
