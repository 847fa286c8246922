# The crawler seed's 'tether-impulse' variant (section 4.3): on the wall, 40 N tether impulses. The seed gives the
# kinds, not the sizes, of noise and tether forces: ours. Fields not given keep
# the defaults of drakeloop.diagrams.crawler.crawler_loop.CrawlerStation.
setup: !CrawlerStation
  surface: wall
  tether: impulse
  tether_force: 40.0
  tether_anchor: [0.0, 0.0, 0.0]
  noise_std: [0.005, 0.02]  # m/s, rad/s
  bias_amplitude: [0.005, 0.02]
  bias_period: 10.0  # s
