# The crawler seed's 'ideal' variant (section 4.3): the crawler on the floor, no
# noise, no tether: every field keeps the default of
# drakeloop.diagrams.crawler.crawler_loop.CrawlerStation.
setup: !CrawlerStation
  {}
