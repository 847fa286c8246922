"""The insertion episodes' plot: tip paths about the hole and forces over time."""

import matplotlib.pyplot as plt
import numpy as np

from drakeloop.diagrams.insertion.insertion_station import PEG_RADIUS


def PlotEpisodes(paths, path=None):
    """The tip's path about the true hole (or gear carrier) centre (mm) and the
    interaction force over time, one line per episode, green if it succeeded;
    for a variable-impedance policy, the stiffness' factor on each axis over
    time. `paths`: (setup, row, log) per episode (`RunEpisode`'s). Saved to
    `path` (and closed) if given, else the figure is returned."""
    variable = "stiffness_scale_z" in paths[0][2]
    figure, axes = plt.subplots(1, 3 if variable else 2,
                                figsize=(16 if variable else 11, 4.5))
    top, force = axes[:2]
    for setup, row, log in paths:
        hole = setup.hole
        centre = np.asarray(hole.position) + [hole.offset_x, hole.offset_y]
        colour = "tab:green" if row["success"] else "tab:red"
        top.plot(1e3 * (log.tip_x - centre[0]), 1e3 * (log.tip_y - centre[1]),
                 color=colour, lw=0.8)
        force.plot(log.t, log.force, color=colour, lw=0.8)
        if variable:
            for axis, style in zip("xyz", ("-", "--", ":")):
                axes[2].plot(log.t, log[f"stiffness_scale_{axis}"], color=colour,
                             ls=style, lw=0.8)
    setup = paths[0][0]
    if setup.part == "sun_gear":
        gear, centre = setup.gear, "carrier"
        clearance = gear.clearance
        title = (f"sun's tip paths (pins of {1e3 * gear.pin_radius:g} mm on "
                 f"{1e3 * gear.sun_pitch_radius:g} mm)")
    else:
        clearance, centre = setup.hole.clearance, "hole"
        title = f"tip paths (peg radius {1e3 * PEG_RADIUS:g} mm)"
    top.add_patch(plt.Circle((0, 0), 1e3 * clearance, fill=False, ls="--",
                             label=f"the tip's centre fits: {1e3 * clearance:g} mm"))
    top.set(xlabel=f"tip x − {centre} x (mm)", ylabel=f"tip y − {centre} y (mm)",
            aspect="equal", title=title)
    top.legend(loc="upper right", fontsize=8)
    force.set(xlabel="t (s)", ylabel="interaction force (N)",
              title="force every 0.1 s (green: in, red: not in)")
    if variable:
        axes[2].set(xlabel="t (s)", ylabel="factor on the stiffness",
                    title="stiffness: x solid, y dashed, z dotted")
    figure.tight_layout()
    if path is None:
        return figure
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return None
