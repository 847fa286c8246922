# The crawler seed's 'tether-constant' variant (section 4.3): on the wall, a constant 20 N tether to the origin. The seed gives the
# kinds, not the sizes, of noise and tether forces: ours. Fields not given keep
# the defaults of drakeloop.diagrams.crawler.crawler_loop.CrawlerStation.
setup: !CrawlerStation
  surface: wall
  tether: constant
  tether_force: 20.0
  tether_anchor: [0.0, 0.0, 0.0]
  noise_std: [0.005, 0.02]  # m/s, rad/s
  bias_amplitude: [0.005, 0.02]
  bias_period: 10.0  # s
