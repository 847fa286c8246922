# Franka Emika Panda (assets/panda): Franka's kinematics with the inertial
# parameters Gaz et al. (RA-L 2019) identified, and no friction: the nominal model
# the gap workflow compares with the exciting trajectory in ../shared/data/panda
# (sidecar assets/sidecars/panda.yaml). Only the inverse comparison is possible
# (the log has no controller to replay).
setup: !JointStation
  robot: ../panda/panda.urdf
  gravity: [0.0, 0.0, -9.81]
  duration: 21.0
  time_step: 0.001
  controller_period: 0.001
