"""What a contact run leaves in its output folder: log, metrics, plot, recording."""

import json
from pathlib import Path

import matplotlib.pyplot as plt

from drakeloop.logs import WriteLog


def PlotForce(run, path: Path, title: str = "1-D contact experiment") -> Path:
    """Normal force and brake factor (QP: joint torques) against time, with the
    metrics marked."""
    log, m = run.log, run.metrics
    fig, (ax, ax_brake) = plt.subplots(
        2, 1, sharex=True, figsize=(9, 5.5), height_ratios=[3, 1])
    ax.plot(log["t"], log["normal_force"], lw=1.2, label="normal force")
    touching = log["normal_force"].abs() > 2.0
    if touching.any():
        t_contact = float(log["t"][touching.idxmax()])
        ax.axvline(t_contact, color="grey", ls=":", label="first contact")
        ax.axvline(t_contact + m.settling_time, color="green", ls="--",
                   label=f"settled (+{m.settling_time:.2f} s)")
    ax.axhline(m.peak_force, color="red", ls=":", lw=0.8,
               label=f"peak {m.peak_force:.1f} N")
    ax.set_ylabel("normal force [N]")
    ax.set_title(f"{title}: cost {run.cost:.1f}")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
    if "brake_factor" in log:
        ax_brake.plot(log["t"], log["brake_factor"], color="purple", lw=1.0)
        ax_brake.set_ylabel("brake α")
    else:  # the QP baseline: its torques instead
        for column in [c for c in log.columns if c.startswith("tau_")]:
            ax_brake.plot(log["t"], log[column], lw=0.8)
        ax_brake.set_ylabel("torque [N·m]")
    ax_brake.set_xlabel("t [s]")
    ax_brake.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def WriteContactOutputs(run, out: Path, *, meshcat=None) -> list[Path]:
    """Writes log.parquet (+ log.yaml), metrics.json, force.png and, if a Meshcat
    recording was made, recording.html (self-contained) into `out`."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = [WriteLog(run.log, out / "log.parquet", run.columns)]
    written.append(out / "log.yaml")
    metrics = out / "metrics.json"
    metrics.write_text(json.dumps(
        run.metrics.AsDict() | {"cost": run.cost}, indent=2) + "\n")
    written.append(metrics)
    written.append(PlotForce(run, out / "force.png"))
    if meshcat is not None:
        html = out / "recording.html"
        html.write_text(meshcat.StaticHtml())
        written.append(html)
    return written
