"""A crawler evaluation written out: its JSON summary and RMSE heat maps."""

import json
from pathlib import Path

import numpy as np


def WriteEvaluation(result: dict, out, title: str, about=None) -> list[Path]:
    """evaluation.json (`about`, the grid RMSEs and every cell) and heatmaps.png."""
    import matplotlib.pyplot as plt
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    summary = dict(title=title, **(about or {}),
                   rmse_v=float(np.sqrt(np.mean(result["rmse_v"] ** 2))),
                   rmse_w=float(np.sqrt(np.mean(result["rmse_w"] ** 2))),
                   grid={k: np.asarray(v).tolist() for k, v in result.items()})
    (out / "evaluation.json").write_text(json.dumps(summary, indent=2))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    extent = [result["w"][0], result["w"][-1], result["v"][0], result["v"][-1]]
    for ax, key, label in ((axes[0], "rmse_v", "linear RMSE (m/s)"),
                           (axes[1], "rmse_w", "angular RMSE (rad/s)")):
        image = ax.imshow(result[key], origin="lower", extent=extent, aspect="auto")
        fig.colorbar(image, ax=ax, label=label)
        ax.set_xlabel("commanded ω (rad/s)")
        ax.set_ylabel("commanded v (m/s)")
        ax.set_title(f"{title}: {label.split()[0]} {summary[key]:.3g}")
    fig.tight_layout()
    fig.savefig(out / "heatmaps.png", dpi=110)
    plt.close(fig)
    return [out / "evaluation.json", out / "heatmaps.png"]


def WriteComparison(evaluations: list[dict], out) -> Path:
    """comparison.png: the RMSE heat maps of several `evaluation.json` contents,
    one row each, on shared colour scales."""
    import matplotlib.pyplot as plt
    keys = (("rmse_v", "linear RMSE (m/s)"), ("rmse_w", "angular RMSE (rad/s)"))
    top = {k: max(np.max(e["grid"][k]) for e in evaluations) for k, _ in keys}
    fig, axes = plt.subplots(len(evaluations), 2, figsize=(10, 3.9 * len(evaluations)),
                             squeeze=False)
    for row, e in zip(axes, evaluations):
        g = e["grid"]
        extent = [g["w"][0], g["w"][-1], g["v"][0], g["v"][-1]]
        for ax, (key, label) in zip(row, keys):
            image = ax.imshow(np.asarray(g[key]), origin="lower", extent=extent,
                              aspect="auto", vmin=0.0, vmax=top[key])
            fig.colorbar(image, ax=ax, label=label)
            ax.set_xlabel("commanded ω (rad/s)")
            ax.set_ylabel("commanded v (m/s)")
            ax.set_title(f"{e['title']}: {e[key]:.4g}", fontsize=9)
    fig.tight_layout()
    path = Path(out) / "comparison.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
