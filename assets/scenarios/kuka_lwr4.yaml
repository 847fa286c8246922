# KUKA LWR4+ from ../shared/data/kuka_lwr4 (read there, never copied): its URDF
# with the <dynamics damping/friction> tags stripped in memory is the nominal
# model; the loader needs no meshes. Only the inverse comparison is possible (the
# log has no controller to replay).
setup: !JointStation
  robot: ../../../shared/data/kuka_lwr4/kuka_lwr4.urdf
  strip_joint_dynamics: true
  gravity: [0.0, 0.0, -9.81]
  duration: 25.0
  time_step: 0.001
  controller_period: 0.001
