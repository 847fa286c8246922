# arm6 in joint space with each joint driven by a series-elastic actuator at
# parameters an actuator net must not be told: the "true" actuator of the
# sim-to-sim fidelity check (`drakeloop actuator-net collect|fidelity --scenario
# arm6_sea`). All six joints carry the same actuator, as ANYmal's twelve joints
# carry one ANYdrive type. Sized to hold arm6 against gravity: PD on the motor
# 400 N·m/rad and 20 N·m·s/rad, spring 2000 N·m/rad, 0.3 kg·m² reflected motor
# inertia, a 30 Hz current loop, 2 N·m gear friction, 5 ms delay, ±150 N·m.
# The SEA runs at the plant's 0.5 ms step (at 2.5 ms its spring, held between
# updates, feeds energy into the light wrist links).
setup: !JointStation
  robot: arm6/arm6.urdf
  actuator:
    kind: sea
    parameters:
      kp: 400.0
      kd: 20.0
      spring_stiffness: 2000.0
      motor_inertia: 0.3
      current_bandwidth: 188.5
      friction: 2.0
      delay: 0.005
      effort_limit: 150.0
  reference:
    offset: [0.0, -1.2, 1.5, -1.5, -1.57, 0.0]
    amplitude: [0.5, 0.4, 0.4, 0.6, 0.6, 0.8]
    frequencies: [0.13, 0.37, 0.83]
  duration: 20.0
  time_step: 0.0005
  controller_period: 0.0005
