# The magnetic crawler (assets/crawler) on a floor, as the gap workflow's
# diff-drive model sees it: wheels r 2.5 cm, 14 cm apart, 7 kg; gravity normal to
# the plane. Logs: `drakeloop crawler log`.
setup: !DiffDriveBase
  name: crawler_floor
  track: 0.14
  wheel_radius: 0.025
  mass: 7.0
  gravity: [0.0, 0.0]
