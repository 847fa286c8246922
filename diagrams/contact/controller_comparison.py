"""The seed's impedance loop against the QP baseline, on equal terms: the 1-D
contact experiment (the five metrics and the cost of eq. 3.1) and the free-space
tracking task (tool position RMSE), with peak joint torques and, for the QP, its
solve times. `WriteComparison` writes the table (JSON and Markdown, with the
velocity-level IK comparison of `velocity_ik_comparison` when given) and the
overlaid force and tracking plots."""

import json
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

import numpy as np

from drakeloop.diagrams.contact.contact_experiment import (
    CONTROLLERS,
    Contact1dRun,
    RunContact1d,
)
from drakeloop.diagrams.contact.contact_station import ContactStation
from drakeloop.diagrams.contact.tracking_experiment import RunTracking, TrackingRun
from drakeloop.errors import InputError


class ControllerResult(NamedTuple):
    contact: Contact1dRun
    tracking: TrackingRun

    def Row(self) -> dict:
        log = self.contact.log
        effort = log[[c for c in log.columns if c.startswith("tau_")]].to_numpy()
        row = dict(self.contact.metrics.AsDict(), cost=self.contact.cost,
                   tracking_rmse=self.tracking.rmse,
                   contact_peak_torque=float(np.max(np.abs(effort))),
                   tracking_peak_torque=float(np.max(self.tracking.peak_torque)))
        if "qp_solve_time" in log:
            row.update(solve_time_median=float(log["qp_solve_time"].median()),
                       solve_time_p95=float(log["qp_solve_time"].quantile(0.95)),
                       fallbacks=int(log["qp_status"].sum()))
        return row


def CompareControllers(scenario: ContactStation, controllers=CONTROLLERS, *,
                       progress: Callable[[str], None] | None = None
                       ) -> dict[str, ControllerResult]:
    unknown = [c for c in controllers if c not in CONTROLLERS]
    if unknown:
        raise InputError(f"--controllers: unknown {unknown}; known are {CONTROLLERS}")
    results = {}
    for name in controllers:
        if progress is not None:
            progress(f"{name}: contact experiment")
        contact = RunContact1d(scenario, controller=name)
        if progress is not None:
            progress(f"{name}: tracking task")
        results[name] = ControllerResult(contact, RunTracking(scenario, name))
    return results


COLUMNS = (("peak_force", "peak force (N)", "{:.1f}"),
           ("settling_time", "settling time (s)", "{:.3f}"),
           ("contact_loss_time", "contact loss (s)", "{:.3f}"),
           ("transient_quality", "transient quality (N²)", "{:.3g}"),
           ("settling_quality", "settling quality (N²)", "{:.3g}"),
           ("cost", "cost (eq. 3.1)", "{:.1f}"),
           ("tracking_rmse", "tracking RMSE (mm)", None),
           ("contact_peak_torque", "peak torque, contact (N·m)", "{:.1f}"),
           ("tracking_peak_torque", "peak torque, tracking (N·m)", "{:.1f}"),
           ("solve_time_median", "QP solve median (µs)", None),
           ("solve_time_p95", "QP solve p95 (µs)", None),
           ("fallbacks", "QP fallbacks", "{:d}"))


def _Cell(key, fmt, row):
    if key not in row:
        return "–"
    value = row[key]
    if key == "tracking_rmse":
        return f"{1e3 * value:.2f}"
    if key.startswith("solve_time"):
        return f"{1e6 * value:.0f}"
    return fmt.format(value)


def MarkdownTable(rows: dict[str, dict]) -> str:
    names = list(rows)
    lines = ["| | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
    for key, label, fmt in COLUMNS:
        lines.append(f"| {label} | " + " | ".join(_Cell(key, fmt, rows[n])
                                                  for n in names) + " |")
    return "\n".join(lines) + "\n"


def IkTable(runs: dict) -> str:
    """Markdown table of `velocity_ik_comparison.CompareVelocityIk`."""
    lines = ["| velocity IK | progress (mm) | off the line (mm) | twist error RMS | "
             "max q̇ / limit | step (µs) |", "|---|---|---|---|---|---|"]
    for name, r in runs.items():
        lines.append(f"| {name} | {1e3 * r.progress:.1f} | {1e3 * r.deviation:.2f} | "
                     f"{r.twist_error:.3f} | {r.speed_ratio:.3f} | "
                     f"{1e6 * r.step_time:.0f} |")
    return "\n".join(lines) + "\n"


def WriteComparison(results: dict[str, ControllerResult], out: Path,
                    ik: dict | None = None) -> list[Path]:
    """Writes comparison.json and .md (with the velocity-IK table when `ik` is
    given), contact_force.png and tracking.png."""
    import matplotlib.pyplot as plt
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = {name: r.Row() for name, r in results.items()}
    written = [out / "comparison.json", out / "comparison.md",
               out / "contact_force.png", out / "tracking.png"]
    document = dict(rows)
    table = MarkdownTable(rows)
    if ik is not None:
        document["velocity_ik"] = {name: dict(
            progress=r.progress, deviation=r.deviation, twist_error=r.twist_error,
            speed_ratio=r.speed_ratio, step_time=r.step_time)
            for name, r in ik.items()}
        table += "\n" + IkTable(ik)
    written[0].write_text(json.dumps(document, indent=2))
    written[1].write_text(table)
    fig, (ax, ax_zoom) = plt.subplots(1, 2, figsize=(11, 4),
                                      gridspec_kw=dict(width_ratios=(3, 2)))
    touch = min(float(r.contact.log["t"][r.contact.log["normal_force"] > 2.0].min())
                for r in results.values())
    for name, r in results.items():
        for axis in (ax, ax_zoom):
            axis.plot(r.contact.log["t"], r.contact.log["normal_force"], lw=1.0,
                      label=f"{name} (cost {r.contact.cost:.0f})")
    ax_zoom.set_xlim(touch - 0.1, touch + 1.5)
    ax.set_title("1-D contact experiment")
    ax_zoom.set_title("first contact")
    for axis in (ax, ax_zoom):
        axis.set_xlabel("t (s)")
        axis.grid(alpha=0.3)
    ax.set_ylabel("normal force (N)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(written[2], dpi=110)
    plt.close(fig)
    fig, (ax_z, ax_e) = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    first = next(iter(results.values())).tracking.log
    for axis, style in (("x", ":"), ("y", "--"), ("z", "-")):
        ax_z.plot(first["t"], first[f"ref_{axis}"], "k" + style, lw=1.2,
                  label=f"reference {axis}")
    for name, r in results.items():
        log = r.tracking.log
        line, = ax_e.plot(log["t"], 1e3 * log["error"], lw=1.0,
                          label=f"{name} (RMSE {1e3 * r.tracking.rmse:.2f} mm)")
        for axis in "xyz":
            ax_z.plot(log["t"], log[f"tcp_{axis}"], color=line.get_color(), lw=0.8)
    ax_z.set_ylabel("tool position (m)")
    ax_z.legend(fontsize=8, ncol=3)
    ax_z.grid(alpha=0.3)
    ax_z.set_title(f"free-space tracking of a toppra-timed path "
                   f"({first['t'].iloc[-1]:.2f} s)")
    ax_e.set_ylabel("position error (mm)")
    ax_e.set_xlabel("t (s)")
    ax_e.legend(fontsize=8)
    ax_e.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(written[3], dpi=110)
    plt.close(fig)
    return written
