"""What `drakeloop actuator-net eval` writes: eval.json and prediction.png."""

import json
from pathlib import Path

import matplotlib.pyplot as plt


def WriteEvaluation(evaluation, out: Path, *, title="") -> list[Path]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    report = out / "eval.json"
    report.write_text(json.dumps(evaluation.rms, indent=2))
    fig, ax = plt.subplots(figsize=(11, 3.8))
    e = evaluation
    ax.plot(e.t, e.measured, color="k", lw=1.2, label="measured")
    ax.plot(e.t, e.net, color="tab:blue", lw=1.0,
            label=f"actuator net (RMS {e.rms['net']:.3g} N·m)")
    ax.plot(e.t, e.linear_pd, color="tab:orange", lw=0.8, alpha=0.8,
            label=f"best-fit linear PD (RMS {e.rms['linear_pd']:.3g} N·m)")
    if e.nominal_pd is not None:
        ax.plot(e.t, e.nominal_pd, color="tab:red", lw=0.8, alpha=0.6,
                label=f"ideal PD, nominal gains (RMS {e.rms['nominal_pd']:.3g} N·m)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("torque (N·m)")
    ax.set_title(title or "predicted against measured torque")
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    plot = out / "prediction.png"
    fig.savefig(plot, dpi=110)
    plt.close(fig)
    return [report, plot]
