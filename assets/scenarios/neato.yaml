# The Neato robot of ../shared/data/neato_diffdrive (robotModel.m: wheelbase
# 0.235 m). Its logs give the wheels' ground speeds (m/s), so no wheel radius; no
# drive force is logged, so no mass. Sidecars: assets/sidecars/neato_*.yaml.
setup: !DiffDriveBase
  name: neato
  track: 0.235
  max_wheel_speed: 0.3  # robotModel.m VMax
