# The magnetic crawler (assets/crawler) on its steel wall, as the gap workflow's
# diff-drive model sees it: wheels r 2.5 cm, 14 cm apart, 7 kg, gravity down the
# wall (the plane's e1 is up). Logs: `drakeloop crawler log`.
setup: !DiffDriveBase
  name: crawler_wall
  track: 0.14
  wheel_radius: 0.025
  mass: 7.0
  gravity: [-9.81, 0.0]
