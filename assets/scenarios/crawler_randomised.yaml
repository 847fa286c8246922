# The 'ideal' floor variant with its wheel-ground contact randomised at each
# episode (ours, not one of the crawler seed's six): wheel friction log-uniform
# over 0.5–1.2 (steel on steel, dry to oily) and the magnets' adhesion ±15 % about
# 135 N per wheel. A curriculum factor narrows both about the nominal
# (`drakeloop crawler train --env randomised --curriculum`).
setup: !CrawlerStation
  {}
randomise:
  friction: !LogUniform {low: 0.5, high: 1.2}
  adhesion: !Uniform {low: 114.75, high: 155.25}
