# The crawler seed's 'noisy' variant (section 4.3): on the floor, the velocity sensor noisy and biased. The seed gives the
# kinds, not the sizes, of noise and tether forces: ours. Fields not given keep
# the defaults of drakeloop.diagrams.crawler.crawler_loop.CrawlerStation.
setup: !CrawlerStation
  noise_std: [0.005, 0.02]  # m/s, rad/s
  bias_amplitude: [0.005, 0.02]
  bias_period: 10.0  # s
