"""
A peg-in-hole insertion episode
===============================

arm6 holds a 20 mm peg 2 cm above a hole of 0.5 mm radial clearance in a compliant
fixture (Drake's hydroelastic contact), under the impedance loop. The hole is not
where the arm believes it: the scenario's ``randomise`` draws its offset (±2 mm),
the fixture's stiffness and friction and the peg's mass for each episode. The
nominal insertion searches on a spiral and pushes in; a trained residual policy
(``drakeloop insertion train``) adds to it. One episode of the nominal, recorded in
Meshcat.
"""

# %%
from pathlib import Path

from pydrake.geometry import Meshcat, MeshcatParams

from drakeloop.diagrams.scenario import LoadScenario
from drakeloop.learning.insertion.evaluation import (
    EvaluationSetups,
    PolicyFunction,
    RunEpisode,
)
from drakeloop.learning.insertion.plots import PlotEpisodes

scenario = LoadScenario("insertion")
[(setup, drawn)] = EvaluationSetups(scenario, episodes=1, seed=1000)
print({k: round(v, 4) for k, v in drawn.items()})
meshcat = Meshcat(MeshcatParams(host="localhost"))
row, log = RunEpisode(setup, PolicyFunction("nominal"), meshcat)
print(f"in: {row['success']}, after {row['time']:.2f} s; peak force "
      f"{row['peak_force']:.1f} N over {1e3 * setup.force_window:g} ms")

# %%
# The recording (open it in a browser), and the plot ``drakeloop insertion eval``
# makes of its episodes: the tip's path about the true hole and the force.
out = Path("out/gallery/insertion")
out.mkdir(parents=True, exist_ok=True)
(out / "episode.html").write_text(meshcat.StaticHtml())
print(f"Meshcat recording: {(out / 'episode.html').resolve()}")
figure = PlotEpisodes([(setup, row, log)])
