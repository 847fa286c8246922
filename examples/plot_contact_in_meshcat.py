"""
Simulate the arm's contact experiment and look at it in Meshcat
===============================================================

The UR5e-class arm (``assets/arm6``) starts 5 cm above a wooden block, its Cartesian
reference held 2 cm inside the block, under the cobot thesis' impedance controller.
One call builds the Drake diagram from the scenario ``contact_1d``, runs it, and
records it in Meshcat; the recording is a self-contained HTML file a browser opens.
"""

# %%
# Load the scenario, shorten it to 2 s of simulated time, and run it with a Meshcat
# server on localhost recording every frame.
from pathlib import Path

import matplotlib.pyplot as plt
from pydrake.geometry import Meshcat, MeshcatParams

from drakeloop.diagrams.contact.contact_experiment import RunContact1d
from drakeloop.diagrams.scenario import LoadSetup

station = LoadSetup("contact_1d", overrides=["duration=2.0"])
meshcat = Meshcat(MeshcatParams(host="localhost"))
run = RunContact1d(station, meshcat=meshcat)
print(f"peak force {run.metrics.peak_force:.1f} N, cost (eq. 3.1) {run.cost:.0f}")

# %%
# The recording: open ``out/gallery/contact/recording.html`` in a browser and play it.
out = Path("out/gallery/contact")
out.mkdir(parents=True, exist_ok=True)
(out / "recording.html").write_text(meshcat.StaticHtml())
print(f"Meshcat recording: {(out / 'recording.html').resolve()}")

# %%
# The normal force: the impact, then the settled force the impedance law predicts,
# 0.02 m · K k / (K + k) = 95.2 N for K = 5000 N/m against a 1e5 N/m block.
log = run.log
figure, axis = plt.subplots(figsize=(7, 3.5))
axis.plot(log.t, log["normal_force"], label="normal force")
axis.axhline(0.02 * 5000 * 1e5 / (5000 + 1e5), ls="--", color="k",
             label="impedance law's settled force")
axis.set(xlabel="t (s)", ylabel="force (N)", title="contact_1d, default gains")
axis.legend()
figure.tight_layout()
